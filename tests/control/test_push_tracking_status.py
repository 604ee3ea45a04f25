"""A closed-loop push says whether it tracked: :class:`TrackingStatus` and its criteria.

Sources: the sticking nominal input of a flat-point path (Lynch & Mason 1996; the module
docstring of :mod:`contactmech.control.push_reference`: ``v_n = V``, ``v_t = ω (c² + ξ²)/ξ``,
``ω = V/r`` on a circle of radius ``r``) against the MPC's input box ``0 <= v_n <= v_max``,
``|v_t| <= v_max`` (Hogan & Rodriguez, WAFR 2016); the tolerances of :func:`track_push`.
"""

from __future__ import annotations

import math

import pytest
from contactmech.control.push_loop import TrackingStatus, check_reference, track_push
from contactmech.control.push_mpc import MPCSettings
from contactmech.control.push_reference import Figure8Reference, LineReference

from contactmech.errors import InputError
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import pusher_slider

BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 1.053 * 9.81)
MODEL = pusher_slider(LS, BOX, "left", 0.3)


def test_a_run_that_ends_far_from_the_reference_is_lost_not_tracked():
    """1 m and 3 rad off the line after 0.6 s: the run ran to its end but did not track."""
    ref = LineReference(MODEL, 0.05, 0.0)
    run = track_push(MODEL, LS, BOX, ref, duration=0.6, initial_offset=[1.0, 1.0, 3.0, 0.0])
    assert run.status is TrackingStatus.LOST and not run.success
    assert run.tracking.final_position_error > run.position_tolerance
    assert "lost the reference" in run.message and "tolerance" in run.message
    out = run.to_dict()
    assert (out["status"], out["success"]) == ("lost", False)
    assert out["tracking"]["position_tolerance"] == pytest.approx(0.2 * 0.09)


def test_a_run_on_the_reference_is_tracked_and_the_tolerance_decides():
    """No model mismatch, no offset: the plant follows the reference (error ~0)."""
    ref = LineReference(MODEL, 0.05, 0.0)
    offset = [0.0, 0.005, 0.0, 0.0]  # 5 mm beside the line: within 18 mm, not within 1 mm
    run = track_push(MODEL, LS, BOX, ref, duration=0.3, initial_offset=offset)
    assert run.status is TrackingStatus.COMPLETED and run.success
    assert run.position_tolerance == pytest.approx(0.018)
    assert run.angle_tolerance == pytest.approx(math.radians(10.0))
    tight = track_push(
        MODEL, LS, BOX, ref, duration=0.3, initial_offset=offset, position_tolerance=1e-3
    )
    assert tight.status is TrackingStatus.LOST


@pytest.mark.parametrize(
    ("reference", "needs"),
    [
        (LineReference(MODEL, 1.0, 0.0), "v_n = 1 m/s"),  # ten times the 0.1 m/s bound
        (Figure8Reference(MODEL, 0.001, 0.05), "|v_t|"),  # ω = 50 rad/s on a 1 mm circle
    ],
    ids=["line-too-fast", "figure8-too-tight"],
)
def test_references_the_bounds_make_impossible_are_refused(reference, needs):
    with pytest.raises(InputError, match="reference") as info:
        track_push(MODEL, LS, BOX, reference, duration=1.0)
    assert needs in str(info.value) and "v_max = 0.1" in str(info.value)


def test_the_bound_is_the_nominal_input_of_the_path():
    """A circle of radius r needs |v_t| = (V/r)(c² + ξ²)/|ξ|: just inside and just outside."""
    speed, settings = 0.05, MPCSettings()
    xi, c = MODEL.xi, MODEL.ls.c
    r_min = speed * (c * c + xi * xi) / abs(xi) / settings.v_max
    check_reference(MODEL, Figure8Reference(MODEL, 1.01 * r_min, speed), settings, 40.0)
    with pytest.raises(InputError, match="v_t"):
        check_reference(MODEL, Figure8Reference(MODEL, 0.99 * r_min, speed), settings, 40.0)
    faster = MPCSettings(v_max=2.0)
    check_reference(MODEL, LineReference(MODEL, 1.0, 0.0), faster, 1.0)
