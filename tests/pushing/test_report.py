"""The pushing domain layer: PushSetup -> analyze_push -> PushReport, force
control, the PushMode name and InputError at every public entry (docs/api/pushing.md)."""

from __future__ import annotations

import importlib.resources
import json
import math

import numpy as np
import pytest

import contactmech
import contactmech.pushing as pushing
from contactmech.cli._common import jsonable
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files.push_file import load_push, parse_push
from contactmech.pushing import (
    PushMode,
    PushReport,
    PushSetup,
    analyze_push,
    box_support,
    disk_support,
    limit_surface,
)
from contactmech.pushing.motion_cone import ContactMode

EXAMPLES = importlib.resources.files("contactmech") / "examples"
BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 10.33)


def _setup(**kw):
    base = {"velocity": [0.05, 0.0]}
    base.update(kw)
    return PushSetup(BOX, LS, (Contact([-0.045, 0.02], [1.0, 0.0], mu=0.3),), **base)


def test_names_are_exported_and_the_old_mode_name_stays():
    for name in ("PushSetup", "PushReport", "analyze_push"):
        assert getattr(contactmech, name) is getattr(pushing, name)
    assert ContactMode is PushMode and pushing.ContactMode is PushMode


@pytest.mark.parametrize("name", ["push_square.yaml", "push_line.yaml", "push_disk.yaml"])
def test_report_of_a_file_is_frozen_and_json_ready(name):
    with importlib.resources.as_file(EXAMPLES / name) as path:
        report = analyze_push(load_push(path).setup)
    assert isinstance(report, PushReport)
    with pytest.raises(AttributeError):
        report.mode = "x"  # type: ignore[misc]
    data = json.loads(json.dumps(jsonable(report.to_dict())))
    assert {"limit_surface", "mode", "twist", "motion_cone", "trajectory"} <= set(data)
    assert data["file"] == str(path) and data["mode"] == report.mode


def test_report_twist_is_the_lynch_closed_form():
    """Sticking twist of Lynch, Salisbury & Mason (1992) at r = (-0.045, 0.02) for v = (0.05, 0)."""
    c, (x, y) = LS.c, (-0.045, 0.02)
    den = c * c + x * x + y * y
    vx, vy = (c * c + x * x) * 0.05 / den, x * y * 0.05 / den
    report = analyze_push(_setup())
    assert report.twist == pytest.approx([vx, vy, (x * vy - y * vx) / c**2], rel=1e-12)
    assert report.trajectory is None and report.to_dict()["trajectory"] == []


def test_setup_validation_names_the_field():
    with pytest.raises(InputError) as err:
        _setup(velocity=None)
    assert err.value.field == "velocity"
    with pytest.raises(InputError) as err:
        _setup(force=[1.0, 0.0])  # both
    assert err.value.field == "velocity"
    with pytest.raises(InputError) as err:
        _setup(velocity=None, force=[1.0, 0.0], duration=1.0)
    assert err.value.field == "force"
    with pytest.raises(InputError) as err:
        PushSetup(BOX, LS, (), velocity=[0.05, 0.0])
    assert err.value.field == "contacts"
    with pytest.raises(InputError) as err:
        _setup(timestep=0.0)
    assert err.value.field == "timestep"


DISK = disk_support(0.05)
DISK_LS = limit_surface(DISK, 0.4, 0.5 * 9.81, "exact")


def _disk_force(force):
    contact = Contact([-0.05, 0.0], [1.0, 0.0], mu=0.5)
    return analyze_push(PushSetup(DISK, DISK_LS, (contact,), force=force))


def test_force_through_the_centre_of_a_disk_translates_it():
    """By symmetry a force through the centre translates the disk (exact surface); the load
    factor is |f| / (μ m g) = 3 / (0.4 · 0.5 · 9.81)."""
    report = _disk_force([3.0, 0.0])
    assert report.mode == "sticking" and report.push.moves
    assert report.twist == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    assert report.push.load_factor == pytest.approx(3.0 / (0.4 * 0.5 * 9.81), rel=1e-9)
    data = report.to_dict()
    assert data["applied_force"].tolist() == data["contact_force"].tolist() == [3.0, 0.0]


def test_weak_force_does_not_move_the_slider():
    report = _disk_force([1.0, 0.0])  # 1 N < μ m g = 1.962 N
    assert report.mode == "sticking" and not report.push.moves
    assert report.twist.tolist() == [0.0, 0.0, 0.0]
    assert report.push.load_factor == pytest.approx(1.0 / 1.962, rel=1e-9)


def test_force_outside_the_friction_cone_slides_on_its_edge():
    """f = (2, 1.5) with μ = 0.5: f_t > μ f_n, the pusher slides towards +t and transmits
    the left edge with the same normal force, (2, 1)."""
    report = _disk_force([2.0, 1.5])
    assert report.mode == "sliding_left"
    assert report.contact_force == pytest.approx([2.0, 1.0], abs=1e-12)
    report = _disk_force([2.0, -1.5])
    assert report.mode == "sliding_right"
    assert report.contact_force == pytest.approx([2.0, -1.0], abs=1e-12)


def test_pulling_force_separates():
    report = _disk_force([-1.0, 0.2])
    assert report.mode == "separating" and report.twist.tolist() == [0.0, 0.0, 0.0]


def test_force_on_the_ellipsoid_follows_the_closed_form():
    """Ellipsoid: v ∝ (f_x / f_max², f_y / f_max², τ / τ_max²) (Lynch et al. 1992), τ = r × f."""
    contact = Contact([-0.045, 0.02], [1.0, 0.0], mu=0.3)
    f = np.array([5.0, 0.5])
    report = analyze_push(PushSetup(BOX, LS, (contact,), force=f))
    tau = -0.045 * f[1] - 0.02 * f[0]
    v = np.array([f[0] / LS.f_max**2, f[1] / LS.f_max**2, tau / LS.tau_max**2])
    v /= np.linalg.norm(v * np.array([1.0, 1.0, LS.c]))
    assert report.mode == "sticking" and report.twist == pytest.approx(v, rel=1e-12)


def test_push_file_force_key():
    doc = {
        "slider": {"shape": {"type": "circle", "radius": 0.05}, "mass": 0.5, "mu_ground": 0.4},
        "limit_surface": "exact",
        "pusher": {"mu": 0.5, "contacts": [[-0.05, 0.0]], "force": [3.0, 0.0]},
    }
    problem = parse_push(doc)
    assert problem.velocity is None and problem.force.tolist() == [3.0, 0.0]
    assert analyze_push(problem.setup).twist == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    for key, value in (("velocity", [0.05, 0.0]), ("path", [[0, 0, 0], [1, 0.1, 0]])):
        bad = json.loads(json.dumps(doc))
        bad["pusher"][key] = value
        with pytest.raises(InputError) as err:
            parse_push(bad)
        assert err.value.field == key
    bad = json.loads(json.dumps(doc))
    bad["duration"] = 1.0
    with pytest.raises(InputError) as err:
        parse_push(bad)
    assert err.value.field == "duration"


POINT, NORMAL, VEL = [-0.045, 0.02], [1.0, 0.0], [0.05, 0.0]
TWO = ([[-0.045, -0.02], [-0.045, 0.02]], [[1.0, 0.0], [1.0, 0.0]])


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda mu: pushing.push_twist(LS, POINT, NORMAL, mu, VEL), "mu"),
        (lambda mu: pushing.motion_cone(LS, POINT, NORMAL, mu), "mu"),
        (lambda mu: pushing.stable_pushing(LS, *TWO, mu, [0.05, 0.0, 0.0]), "mu"),
        (lambda mu: pushing.composite_wrench_cone(LS, *TWO, mu), "mu"),
        (lambda mu: pushing.stable_translation_range(LS, *TWO, mu), "mu"),
        (lambda mu: pushing.simulate_push(LS, BOX, [POINT], mu, VEL, 0.1, 0.01), "mu"),
        (lambda mu: pushing.limit_surface(BOX, mu, 1.0), "mu"),
    ],
)
@pytest.mark.parametrize("mu", [None, "x", math.nan, -0.1, math.inf])
def test_bad_mu_is_an_input_error_naming_it(call, field, mu):
    with pytest.raises(InputError) as err:
        call(mu)
    assert err.value.field == field


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: pushing.push_twist(LS, None, NORMAL, 0.3, VEL), "point"),
        (lambda: pushing.push_twist(LS, POINT, [0.0, 0.0], 0.3, VEL), "normal"),
        (lambda: pushing.push_twist(LS, POINT, NORMAL, 0.3, [math.nan, 0.0]), "pusher_velocity"),
        (lambda: pushing.force_push(LS, POINT, [1.0]), "force"),
        (lambda: pushing.twist_from_wrench(LS, [1.0, None, 0.0]), "wrench"),
        (lambda: pushing.stable_pushing(LS, *TWO, 0.3, [0.0, 0.0, 0.0]), "pusher_twist"),
        (lambda: pushing.simulate_push(LS, BOX, [POINT], 0.3, VEL, -1.0, 0.01), "duration"),
        (lambda: pushing.simulate_push(LS, BOX, [POINT], 0.3, VEL, 1.0, 0.0), "timestep"),
        (lambda: pushing.simulate_push(LS, BOX, [POINT], 0.3, [1.0], 1.0, 0.1), "velocity"),
    ],
)
def test_bad_arguments_name_the_argument(call, field):
    with pytest.raises(InputError) as err:
        call()
    assert err.value.field == field
