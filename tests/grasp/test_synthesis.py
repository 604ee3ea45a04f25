"""Grasp synthesis (notes §2.2.4): samplers, antipodal test, force-closure filter, ranking."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import Contact
from contactmech.errors import InputError
from contactmech.grasp.antipodal import is_antipodal
from contactmech.grasp.model import Grasp
from contactmech.grasp.objects import box_object, disk_object, polygon_object
from contactmech.grasp.quality import min_singular_value
from contactmech.grasp.synthesis import (
    antipodal_mask,
    min_singular_batch,
    plan_grasps,
    sample_antipodal_grasps,
    sample_point_grasps,
    score_grasps,
)

L_SHAPE = [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]]


def test_square_pairs_with_vanishing_mu_are_exactly_across_parallel_faces():
    """With mu -> 0 the cone is the normal: a jaw closes along it and meets the opposite,
    parallel face head-on (the flat-face case Dex-Net's sampler gets wrong)."""
    square = box_object(1.0, 1.0)
    mu = 1e-9
    p, n, width = sample_antipodal_grasps(square, 3000, mu, None, np.random.default_rng(1))
    assert len(p) == 3000  # no corner hit with probability 1
    assert np.allclose(n[:, 1], -n[:, 0], atol=1e-12)  # opposite faces
    chord = (p[:, 1] - p[:, 0]) / width[:, None]
    assert np.allclose(chord, n[:, 0], atol=1e-8)  # across, perpendicular to both faces
    assert np.allclose(width, 1.0, atol=1e-8)
    # and every such pair is antipodal for any mu > 0 (here 0.01)
    assert antipodal_mask(p, n, 0.01).all()


def test_every_diametral_pair_of_a_disk_is_antipodal():
    a = np.random.default_rng(2).uniform(0, 2 * math.pi, 500)
    u = np.stack([np.cos(a), np.sin(a)], axis=1)
    points = np.stack([1.5 * u, -1.5 * u], axis=1)
    normals = np.stack([-u, u], axis=1)
    for mu in (1e-6, 0.1, 1.0):
        assert antipodal_mask(points, normals, mu).all()
    assert not antipodal_mask(points, normals, 0.0).any()  # a ray has no interior


def test_disk_sampler_widths_follow_the_chord_law():
    """A ray at angle b off the normal leaves the disk after 2 r cos b; with mu -> 0 every
    pair is a diameter."""
    disk = disk_object(0.05)
    _, _, w = sample_antipodal_grasps(disk, 500, 1e-12, None, np.random.default_rng(3))
    assert np.allclose(w, 0.1, rtol=1e-12)
    mu = 0.5
    _, _, w = sample_antipodal_grasps(disk, 500, mu, None, np.random.default_rng(3))
    assert w.min() >= 0.1 * math.cos(math.atan(mu)) - 1e-15 and w.max() <= 0.1 + 1e-15


@settings(max_examples=60)
@given(
    st.lists(st.floats(-2, 2), min_size=4, max_size=4),
    st.floats(0, 2 * math.pi),
    st.floats(0, 2 * math.pi),
    st.floats(0, 1.5),
)
def test_antipodal_mask_matches_is_antipodal(xy, a1, a2, mu):
    p = np.array([xy[:2], xy[2:]])
    n = np.array([[math.cos(a1), math.sin(a1)], [math.cos(a2), math.sin(a2)]])
    expected = is_antipodal(Contact(p[0], n[0], mu=mu), Contact(p[1], n[1], mu=mu))
    assert antipodal_mask(p[None], n[None], mu)[0] == expected


def test_two_contact_filter_agrees_with_the_antipodal_test():
    """Two hard planar contacts close the object iff the pair is strictly antipodal
    (Nguyen 1988), so the filter and the test must agree on the sampled pairs."""
    obj = polygon_object(L_SHAPE)
    p, n, _ = sample_antipodal_grasps(obj, 1500, 0.4, None, np.random.default_rng(4))
    scores = score_grasps(p, n, 0.4, obj.centroid)
    assert np.array_equal(scores["force_closure"], antipodal_mask(p, n, 0.4))


def test_top_box_grasp_by_ferrari_canny_is_the_symmetric_pinch():
    """About the centroid, a pinch across two faces at (+-L, 0) with lambda = 1/L has the
    scaled primitive wrenches (1, mu, -mu), (1, -mu, mu), (-1, mu, mu), (-1, -mu, -mu), a
    tetrahedron centred on the origin whose facets lie at mu / sqrt(mu^2 + 2): that is its
    epsilon. Moving the jaw line off the centroid by delta adds a torque of one sign to both
    normal forces, so torques of the other sign need more friction and epsilon drops; tilting
    the line inside the cones spends friction on squeezing. The best sampled grasp must
    therefore pass near the centroid, across the faces, with epsilon near the closed form."""
    mu = 0.3
    closed_form = mu / math.sqrt(mu * mu + 2)
    box = box_object(0.1, 0.06)
    for seed in range(3):
        best = plan_grasps(box, mu=mu, samples=2000, seed=seed, metric="ferrari_canny").grasps[0]
        p, n = best.points, best.normals
        assert np.allclose(n[1], -n[0])
        chord = (p[1] - p[0]) / best.width
        offset = abs(chord[0] * p[0][1] - chord[1] * p[0][0])  # line's distance to (0, 0)
        assert offset < 0.005
        assert closed_form * 0.97 < best.quality["ferrari_canny"] <= closed_form + 1e-12


def test_top_box_grasp_by_d_star_is_perpendicular_but_not_necessarily_centred():
    """d* is a margin of the LP (W p = 0, p >= d 1, 1^T p <= N), not a quality measure. A
    pinch perpendicular to two parallel faces balances with equal normal forces and no
    friction, p = (1/2, 1/2, 1/2, 1/2) on the four cone edges: d* = 1/2 whatever the offset of
    the jaw line (the LP never asks for a torque). Tilting the line inside the cones forces
    unequal edge forces and lowers d*. So the top grasp by d* is the mirror-symmetric
    (perpendicular) pinch, but d* cannot tell a centred pinch from an off-centre one; the
    Ferrari-Canny test above can."""
    offsets = np.linspace(0.0, 0.029, 6)
    p = np.stack(
        [np.stack([np.full(6, -0.05), offsets], 1), np.stack([np.full(6, 0.05), offsets], 1)], 1
    )
    n = np.tile(np.array([[[1.0, 0], [-1, 0]]]), (6, 1, 1))
    scores = score_grasps(p, n, 0.3, np.zeros(2))
    assert np.allclose(scores["d_star"], 0.5, atol=1e-9)
    assert np.all(np.diff(scores["ferrari_canny"]) < 0)  # epsilon does see the offset
    box = box_object(0.1, 0.06)
    for seed in range(3):
        best = plan_grasps(box, mu=0.3, samples=2000, seed=seed, metric="d_star").grasps[0]
        chord = (best.points[1] - best.points[0]) / best.width
        assert abs(chord @ best.normals[0]) > math.cos(0.01)  # within 0.01 rad of the normal
        assert best.quality["d_star"] == pytest.approx(0.5, abs=2e-3)


def test_planned_contacts_lie_on_the_boundary_with_inward_unit_normals():
    obj = polygon_object(L_SHAPE)
    for gripper, k in (("parallel-jaw", 2), ("points", 3)):
        plan = plan_grasps(obj, gripper=gripper, contacts=k, mu=0.5, samples=500, top=20)
        assert plan.grasps
        for g in plan.grasps:
            assert np.all(obj.boundary_distance(g.points) < 1e-12)
            assert np.allclose(np.linalg.norm(g.normals, axis=1), 1.0)
            inside = g.points + 1e-6 * g.normals
            assert np.all(inside[:, 0] > 0) and np.all(inside[:, 1] > 0)


def test_l_shape_jaws_close_on_the_near_wall():
    """Every pair started on the bottom face of the horizontal leg (x > 0.01) with mu -> 0
    ends on the leg's top at y = 0.01 (1 cm wide), not across the far side of the L."""
    obj = polygon_object(L_SHAPE)
    p, _, w = sample_antipodal_grasps(obj, 2000, 1e-9, None, np.random.default_rng(5))
    bottom = (np.abs(p[:, 0, 1]) < 1e-15) & (p[:, 0, 0] > 0.01)
    assert bottom.sum() > 100
    assert np.allclose(p[bottom, 1, 1], 0.01) and np.allclose(w[bottom], 0.01)
    # the width limit then keeps the walls only: at most the 1 cm thickness
    p, _, w = sample_antipodal_grasps(obj, 2000, 0.3, 0.0105, np.random.default_rng(5))
    assert len(w) > 0 and w.max() <= 0.0105


def test_three_frictionless_disk_contacts_never_close():
    """Every normal of a disk passes through its centre: no torque, no force closure."""
    plan = plan_grasps(disk_object(0.05), gripper="points", contacts=3, mu=0.0, samples=300)
    assert plan.grasps == () and plan.closed == 0


def test_min_singular_batch_matches_the_per_grasp_metric():
    obj = box_object(0.1, 0.06)
    p, n = sample_point_grasps(obj, 20, 3, np.random.default_rng(6))
    got = min_singular_batch(p, n, obj.centroid)
    for i in range(20):
        grasp = Grasp([Contact(p[i, j], n[i, j], mu=0.5) for j in range(3)])
        assert got[i] == pytest.approx(min_singular_value(grasp), rel=1e-12, abs=1e-15)


def test_same_seed_same_plan_other_seed_other_plan():
    obj = polygon_object(L_SHAPE)
    a = plan_grasps(obj, mu=0.4, samples=300, seed=7).to_dict()
    b = plan_grasps(obj, mu=0.4, samples=300, seed=7).to_dict()
    c = plan_grasps(obj, mu=0.4, samples=300, seed=8).to_dict()
    assert a == b and a != c


@settings(max_examples=15, deadline=None)
@given(st.floats(-math.pi, math.pi), st.floats(-1, 1), st.floats(-1, 1))
def test_rigid_motion_moves_the_grasps_with_the_object(angle, x, y):
    """Same seed: the sampler draws the same arc-length positions and cone angles, so every
    contact moves with the object and every metric (taken about the moved centroid) stays."""
    obj = polygon_object(L_SHAPE)
    moved = obj.transformed(angle, [x, y])
    c, s = math.cos(angle), math.sin(angle)
    r = np.array([[c, -s], [s, c]])
    p0, n0, w0 = sample_antipodal_grasps(obj, 200, 0.4, None, np.random.default_rng(9))
    p1, n1, w1 = sample_antipodal_grasps(moved, 200, 0.4, None, np.random.default_rng(9))
    assert p0.shape == p1.shape
    assert np.allclose(p0 @ r.T + [x, y], p1, atol=1e-12)
    assert np.allclose(n0 @ r.T, n1, atol=1e-12)
    assert np.allclose(w0, w1, atol=1e-12)
    s0, s1 = score_grasps(p0, n0, 0.4, obj.centroid), score_grasps(p1, n1, 0.4, moved.centroid)
    for key in ("ferrari_canny", "min_singular"):
        assert np.allclose(s0[key], s1[key], atol=1e-9)


def test_bad_arguments_are_input_errors():
    box = box_object(1.0, 1.0)
    for kwargs, field in (
        ({"gripper": "hand"}, "gripper"),
        ({"metric": "volume"}, "metric"),
        ({"mu": -0.1}, "mu"),
        ({"contacts": 3}, "contacts"),
        ({"gripper": "points", "max_width": 1.0}, "max_width"),
        ({"max_width": 0.0}, "max_width"),
        ({"top": 0}, "top"),
        ({"samples": 0}, "samples"),
        ({"seed": -1}, "seed"),
    ):
        with pytest.raises(InputError, match=field):
            plan_grasps(box, **kwargs)
