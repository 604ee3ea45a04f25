"""Primitive solids and soft-finger parallel jaws in 3-D (notes §2.2.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.grasp.solids import box_solid, cylinder_solid, sphere_solid
from contactmech.grasp.synthesis import (
    PAD_RADIUS,
    antipodal_mask,
    cone_directions,
    plan_grasps,
    sample_antipodal_grasps,
    score_grasps,
)

SOLIDS = {
    "box": box_solid([0.1, 0.06, 0.04]),
    "sphere": sphere_solid(0.04),
    "cylinder": cylinder_solid(0.03, 0.12),
}


def _inside(name, q):
    if name == "box":
        return np.all(np.abs(q) < SOLIDS["box"].size / 2, axis=1)
    if name == "sphere":
        return np.linalg.norm(q, axis=1) < 0.04
    return (np.linalg.norm(q[:, :2], axis=1) < 0.03) & (np.abs(q[:, 2]) < 0.06)


@pytest.mark.parametrize("name", SOLIDS)
def test_samples_on_the_surface_with_unit_inward_normals(name):
    solid = SOLIDS[name]
    p, n = solid.sample_boundary(3000, np.random.default_rng(1))
    assert np.all(solid.boundary_distance(p) < 1e-12)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    assert np.all(_inside(name, p + 1e-7 * n)) and not np.any(_inside(name, p - 1e-7 * n))


def test_box_faces_are_sampled_by_area():
    box = SOLIDS["box"]
    count = 60_000
    _, n = box.sample_boundary(count, np.random.default_rng(2))
    s = box.size
    areas = np.array([s[1] * s[2], s[0] * s[2], s[0] * s[1]])
    expected = areas / areas.sum()
    share = np.abs(n).argmax(axis=1)
    got = np.bincount(share, minlength=3) / count
    assert np.all(np.abs(got - expected) < 4 * np.sqrt(expected * (1 - expected) / count))


def test_cylinder_side_and_caps_by_area():
    """Side 2 pi r h against two caps pi r^2: the side holds h / (h + r) = 4/5 here."""
    cyl = SOLIDS["cylinder"]
    _, n = cyl.sample_boundary(40_000, np.random.default_rng(3))
    side = np.mean(np.abs(n[:, 2]) < 0.5)
    assert abs(side - 0.8) < 4 * math.sqrt(0.8 * 0.2 / 40_000)


@pytest.mark.parametrize(
    "name, width",
    [("sphere", {0.08}), ("cylinder", {0.06, 0.12}), ("box", {0.1, 0.06, 0.04})],
)
def test_vanishing_mu_pairs_are_across_parallel_faces_or_diameters(name, width):
    """mu -> 0: the jaw closes along the normal; flat faces give the box's three sizes, the
    cylinder's diameter or height, and a sphere's every pair is a diameter."""
    _, n, w = sample_antipodal_grasps(SOLIDS[name], 2000, 1e-12, None, np.random.default_rng(4))
    assert len(w) > 1900
    assert np.allclose(n[:, 1], -n[:, 0], atol=1e-9)
    nearest = np.array([min(width, key=lambda x: abs(x - v)) for v in w])
    assert np.allclose(w, nearest, atol=1e-9)


def test_box_edge_hits_are_refused():
    box = box_solid([2.0, 2.0, 2.0])
    _, _, ok = box.first_exit([[-1.0, 0.0, 0.0]], [[2.0, 1.0, 1.0]])  # to the edge x = y = z
    assert not ok.any()


@settings(max_examples=40)
@given(st.floats(0.01, 2.0), st.integers(0, 2**32 - 1))
def test_cone_directions_are_unit_and_inside_the_cone(mu, seed):
    rng = np.random.default_rng(seed)
    n = rng.standard_normal((50, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = cone_directions(n, mu, rng)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.all((d * n).sum(axis=1) >= math.cos(math.atan(mu)) - 1e-12)


def test_soft_pinch_closure_is_between_the_inscribed_and_the_exact_cone():
    """Two soft fingers (torsion (2/3) mu a) close the object iff the jaw line is inside both
    (8-edge, inscribed) friction cones: the exact antipodal test is then necessary, and a line
    inside the inscribed cone, tan(angle) < mu cos(pi/8), is sufficient."""
    mu = 0.5
    sphere = SOLIDS["sphere"]
    p, n, _ = sample_antipodal_grasps(sphere, 400, 1.0, None, np.random.default_rng(5))
    closed = score_grasps(p, n, mu, np.zeros(3), torsion=2 / 3 * mu * PAD_RADIUS)["force_closure"]
    assert not np.any(closed & ~antipodal_mask(p, n, mu))
    inner = antipodal_mask(p, n, mu * math.cos(math.pi / 8) * 0.999)
    assert inner.sum() > 50 and np.all(closed[inner])


def test_planned_cylinder_grasp_is_closed_soft_and_on_the_surface():
    cyl = SOLIDS["cylinder"]
    plan = plan_grasps(cyl, mu=0.5, max_width=0.1, samples=200, top=3, seed=2)
    assert plan.grasps and all(g.force_closure and g.antipodal for g in plan.grasps)
    for g in plan.grasps:
        assert g.points.shape == (2, 3) and g.width <= 0.1
        assert np.all(cyl.boundary_distance(g.points) < 1e-12)


def test_bad_solids_are_input_errors():
    with pytest.raises(InputError, match="size"):
        box_solid([1.0, 0.0, 1.0])
    with pytest.raises(InputError, match="radius"):
        sphere_solid(-1.0)
    with pytest.raises(InputError, match="height"):
        cylinder_solid(1.0, 0.0)
