"""Intrinsic contact sensing (Bicchi, Salisbury & Brock 1993): truth from the contact
equation ``m = r × f + t n`` itself, on random surface points and in-cone forces."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import Ellipsoid, Plane, Sphere, contact_from_wrench
from contactmech.spatial import spatial_tangents

MU = 0.5


def _tips() -> dict[str, Ellipsoid]:
    return {
        "sphere": Sphere([0.01, -0.02, 0.03], 0.012),
        "ellipsoid": Ellipsoid([0.0, 0.005, 0.04], [0.01, 0.015, 0.02]),
    }


def _random_contact(tip: Ellipsoid, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A surface point of the upper half and a force inside the friction cone, pushing in."""
    d = rng.normal(size=3)
    d[2] = abs(d[2]) + 0.2
    r = tip.project(tip.center + d)
    n_in = -tip.outward_normal(r)
    t1, t2 = spatial_tangents(n_in)
    ang, frac = rng.uniform(0, 2 * np.pi), MU * np.sqrt(rng.uniform(0, 0.95))
    f = rng.uniform(0.5, 5.0) * (n_in + frac * (np.cos(ang) * t1 + np.sin(ang) * t2))
    return r, f


@pytest.mark.parametrize("name", ["sphere", "ellipsoid"])
@pytest.mark.parametrize("soft", [False, True])
def test_noiseless_point_is_exact(name: str, soft: bool) -> None:
    tip = _tips()[name]
    rng = np.random.default_rng(1)
    for _ in range(50):
        r, f = _random_contact(tip, rng)
        torsion = 0.2 * tip.size * np.linalg.norm(f) * rng.uniform(-1, 1) if soft else 0.0
        n_in = -tip.outward_normal(r)
        m = np.cross(r, f) + torsion * n_in
        est = contact_from_wrench(f, m, tip, soft=soft)
        assert est.success, est.message
        assert np.linalg.norm(est.point - r) < 1e-10 * tip.size
        assert np.allclose(est.normal, n_in, atol=1e-9)
        assert est.torsion == pytest.approx(torsion, abs=1e-10 * tip.size * np.linalg.norm(f))
        assert est.normal_force > 0


def test_plane_hard_and_soft() -> None:
    face = Plane([0.0, 0.0, 0.02], [0.1, 0.0, 1.0], size=0.02)
    rng = np.random.default_rng(2)
    for soft in (False, True):
        for _ in range(20):
            u = rng.normal(size=3)
            r = face.point + 0.01 * (u - (u @ face.normal) * face.normal)
            t1, t2 = spatial_tangents(-face.normal)
            f = 2.0 * (-face.normal + 0.3 * rng.uniform(-1, 1) * t1 + 0.2 * t2)
            t = 0.001 * rng.uniform(-1, 1) if soft else 0.0
            est = contact_from_wrench(f, np.cross(r, f) - t * face.normal, face, soft=soft)
            assert np.linalg.norm(est.point - r) < 1e-10 * face.size
            assert est.torsion == pytest.approx(t, abs=1e-12)


def test_one_percent_noise_gives_about_one_percent_point_error() -> None:
    """Over 400 random in-cone forces, 1 % Gaussian noise on the force and on the moment
    (relative to |f| and |f| R): the RMS point error is about 1 % of the radius."""
    tip = _tips()["sphere"]
    rng = np.random.default_rng(3)
    errors = []
    for _ in range(400):
        r, f = _random_contact(tip, rng)
        m = np.cross(r - tip.center, f)  # moment about the centre (the fingertip's own scale)
        scale = np.linalg.norm(f)
        f_meas = f + 0.01 * scale * rng.normal(size=3)
        m_meas = m + 0.01 * scale * tip.size * rng.normal(size=3)
        m_meas = m_meas + np.cross(tip.center, f_meas)
        est = contact_from_wrench(f_meas, m_meas, tip, tolerance=0.1)
        assert est.success, est.message
        errors.append(np.linalg.norm(est.point - r) / tip.size)
    rms = float(np.sqrt(np.mean(np.square(errors))))
    assert 0.003 < rms < 0.03, rms


def test_degenerate_and_bad_readings() -> None:
    tip = Sphere([0, 0, 0], 0.01)
    assert contact_from_wrench([0, 0, 0], [0, 0, 0], tip).status.value == "degenerate"
    below = contact_from_wrench([0, 0, 1.0], [0, 0, 0], tip)  # an upward push enters below
    assert below.success and below.point.round(12).tolist() == [0, 0, -0.01]
    face = Plane([0, 0, 0], [0, 0, 1.0])
    pulled = contact_from_wrench([0, 0, 1.0], [0, 0, 0], face)  # pulls the face outwards
    assert not pulled.success and "tensile" in pulled.message
    missed = contact_from_wrench([0, 0, -1.0], [0.1, 0, 0], tip)  # line 10 cm away
    assert not missed.success and missed.residual > 1
    with pytest.raises(InputError, match="force"):
        contact_from_wrench([np.nan, 0, 0], [0, 0, 0], tip)
    with pytest.raises(InputError, match="radius"):
        Sphere([0, 0, 0], -1.0)
    with pytest.raises(InputError, match="normal"):
        Plane([0, 0, 0], [0, 0, 0])
