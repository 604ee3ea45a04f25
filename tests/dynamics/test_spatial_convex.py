"""The general convex narrow phase (dynamics/spatial_convex.py): GJK distances, EPA depths
and clipped manifolds against configurations whose answer is known by construction, the box
pair it must agree with, and its invariants.

Closed forms (elementary geometry): a capsule of radius r lying at height z0 over a face
touches it at the two ends of its segment with phi = z0 - r; a cylinder standing on a face
touches it along its cap's rim; two crossed segments at right angles are |gap| apart; a
point at distance d from a cylinder's axis beside its side is d - rho from it, and one
beyond a cap's rim is the distance to the rim circle; a cube turned by a multiple of 90
degrees is the same cube, so a mesh cube has the contacts of the box–box separating axes
(Gottschalk, Lin and Manocha 1996, as box_box implements them).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.spatial_bodies import SpatialShape
from contactmech.dynamics.spatial_collision import box_box, collide_pair
from contactmech.dynamics.spatial_convex import Core, convex_pair, gjk
from contactmech.dynamics.spatial_manifold import Placed3
from contactmech.spatial import quaternion_to_matrix, rotvec_to_quaternion

I3 = np.eye(3)
UP = np.array([0.0, 0.0, 1.0])
CUBE = SpatialShape.box([0.1, 0.1, 0.1])
SLAB = SpatialShape.box([0.6, 0.6, 0.1])  # top face at z = 0.05
MESH_CUBE = SpatialShape.mesh(
    [[x, y, z] for x in (-0.05, 0.05) for y in (-0.05, 0.05) for z in (-0.05, 0.05)]
)
CAPSULE = SpatialShape.capsule(0.02, 0.2)
CYLINDER = SpatialShape.cylinder(0.03, 0.1)
PRISM = SpatialShape.mesh(
    [
        [0.05 * math.cos(a), 0.05 * math.sin(a), z]
        for a in np.linspace(0, 2 * math.pi, 7)[:-1]
        for z in (-0.02, 0.02)
    ]
)
LYING = quaternion_to_matrix(rotvec_to_quaternion([0.0, math.pi / 2, 0.0]))  # z axis to x


def _rot(v) -> np.ndarray:
    return quaternion_to_matrix(rotvec_to_quaternion(np.asarray(v, dtype=float)))


@pytest.mark.parametrize("gap", [2e-4, 0.0, -3e-5])
def test_a_capsule_lying_on_a_box_touches_at_its_two_segment_ends(gap: float) -> None:
    rod = Placed3(CAPSULE, np.array([0.01, 0.02, 0.05 + 0.02 + gap]), LYING)
    rows = collide_pair(rod, Placed3(SLAB, np.zeros(3), I3), reach=1e-3)
    assert len(rows) == 2
    xs = sorted(float(p[0]) for p, _, _ in rows)
    assert xs == pytest.approx([0.01 - 0.1, 0.01 + 0.1], abs=1e-12)
    for p, n, phi in rows:
        np.testing.assert_allclose(n, UP, atol=1e-12)
        assert phi == pytest.approx(gap, abs=1e-12)
        assert p[2] == pytest.approx(0.05 + gap / 2, abs=1e-12)  # midway between surfaces


@pytest.mark.parametrize("gap", [1e-4, -2e-6])
def test_a_cylinder_standing_on_a_box_rests_on_four_rim_points(gap: float) -> None:
    can = Placed3(CYLINDER, np.array([0.0, 0.0, 0.05 + 0.05 + gap]), _rot([0, 0, 0.4]))
    rows = collide_pair(can, Placed3(SLAB, np.zeros(3), I3), reach=1e-3)
    assert len(rows) == 4
    for p, n, phi in rows:
        np.testing.assert_allclose(n, UP, atol=1e-9)
        assert phi == pytest.approx(gap, abs=1e-10)
        assert math.hypot(p[0], p[1]) == pytest.approx(0.03, abs=1e-12)  # on the rim
    # the four points span the cap: their polygon is the inscribed square (area 2 rho^2)
    pts = np.array([p[:2] for p, _, _ in rows])
    order = np.argsort(np.arctan2(pts[:, 1], pts[:, 0]))
    x, y = pts[order, 0], pts[order, 1]
    area = 0.5 * abs(x @ np.roll(y, -1) - y @ np.roll(x, -1))
    assert area == pytest.approx(2 * 0.03**2, rel=1e-9)


def test_a_cylinder_lying_on_a_box_touches_along_its_side_line() -> None:
    can = Placed3(CYLINDER, np.array([0.0, 0.0, 0.05 + 0.03 - 1e-6]), LYING)
    rows = collide_pair(can, Placed3(SLAB, np.zeros(3), I3), reach=1e-3)
    assert sorted(round(float(p[0]), 9) for p, _, _ in rows) == [-0.05, 0.05]
    assert all(phi == pytest.approx(-1e-6, abs=1e-9) for _, _, phi in rows)


@pytest.mark.parametrize("gap", [1e-4, -5e-5])
def test_a_mesh_cube_has_the_contacts_of_the_box_cube(gap: float) -> None:
    spin = _rot([0, 0, 0.3])
    center = np.array([0.02, 0.01, 0.1 + gap])
    mesh_rows = collide_pair(Placed3(MESH_CUBE, center, spin), Placed3(CUBE, np.zeros(3), I3), 1e-3)
    box_rows = box_box(Placed3(CUBE, center, spin), Placed3(CUBE, np.zeros(3), I3), 1e-3)
    assert len(mesh_rows) == len(box_rows) == 4
    for p, n, phi in box_rows:
        # box_box reports the incident point, the general method the midpoint: |phi| / 2 apart
        twin = [r for r in mesh_rows if np.abs(r[0][:2] - p[:2]).max() < 1e-12]
        assert len(twin) == 1
        np.testing.assert_allclose(twin[0][1], n, atol=1e-12)
        assert twin[0][2] == pytest.approx(phi, abs=1e-12)
        assert abs(twin[0][0][2] - p[2]) <= abs(gap) / 2 + 1e-12


def test_gjk_distances_match_closed_forms() -> None:
    ball = SpatialShape.sphere(0.01)
    # a ball beside the cylinder's side, and one beyond a cap's rim (distance to the circle)
    side = convex_pair(
        Placed3(ball, np.array([0.07, 0.0, 0.01]), I3), Placed3(CYLINDER, np.zeros(3), I3), 1.0
    )
    assert side[0][2] == pytest.approx(0.07 - 0.03 - 0.01, abs=1e-10)
    np.testing.assert_allclose(side[0][1], [1, 0, 0], atol=1e-9)
    rim = np.array([0.06, 0.0, 0.09])
    [(_, n, phi)] = convex_pair(Placed3(ball, rim, I3), Placed3(CYLINDER, np.zeros(3), I3), 1.0)
    to_rim = rim - np.array([0.03, 0.0, 0.05])
    assert phi == pytest.approx(np.linalg.norm(to_rim) - 0.01, abs=1e-10)
    np.testing.assert_allclose(n, to_rim / np.linalg.norm(to_rim), atol=1e-8)
    # two capsules crossed at right angles, one above the other
    a = Placed3(CAPSULE, np.array([0.0, 0.0, 0.05]), LYING)
    b = Placed3(CAPSULE, np.zeros(3), _rot([math.pi / 2, 0, 0]))
    [(p, n, phi)] = convex_pair(a, b, 1.0)
    assert phi == pytest.approx(0.05 - 0.04, abs=1e-12) and p == pytest.approx([0, 0, 0.025])
    # a prism face 3 mm from a box face: GJK's distance on two polytopes
    dist, _, _, _ = gjk(
        Core(Placed3(PRISM, np.array([0.0, 0.0, 0.02 + 0.05 + 0.003]), I3)),
        Core(Placed3(SLAB, np.zeros(3), I3)),
    )
    assert dist == pytest.approx(0.003, abs=1e-12)


def test_epa_finds_the_least_penetration_of_overlapping_polytopes() -> None:
    # the prism sunk 4 mm into the slab: the least way out is up, by 4 mm
    rows = convex_pair(
        Placed3(PRISM, np.array([0.1, 0.0, 0.02 + 0.05 - 0.004]), _rot([0, 0, 0.2])),
        Placed3(SLAB, np.zeros(3), I3),
        reach=1e-3,
    )
    assert len(rows) == 4
    for _, n, phi in rows:
        np.testing.assert_allclose(n, UP, atol=1e-9)
        assert phi == pytest.approx(-0.004, abs=1e-10)


def test_parallel_capsules_touch_along_the_overlap_of_their_segments() -> None:
    a = Placed3(CAPSULE, np.array([0.05, 0.0, 0.04 - 1e-5]), LYING)
    b = Placed3(CAPSULE, np.zeros(3), LYING)
    rows = convex_pair(a, b, 1e-3)
    assert sorted(round(float(p[0]), 12) for p, _, _ in rows) == [-0.05, 0.1]
    assert all(phi == pytest.approx(-1e-5, abs=1e-12) for _, _, phi in rows)


PAIRS_TO_MOVE = [
    (CAPSULE, np.array([0.02, 0.01, 0.07 - 1e-4]), _rot([0.01, math.pi / 2, 0]), SLAB),
    (CYLINDER, np.array([0.01, 0.0, 0.1 - 1e-5]), _rot([0.02, 0.0, 0.3]), SLAB),
    (PRISM, np.array([0.0, 0.03, 0.07 + 1e-5]), _rot([0.0, 0.0, 0.1]), MESH_CUBE),
    (CYLINDER, np.array([0.0, 0.0, 0.1 + 2e-4]), _rot([0.0, 0.0, 0.1]), CYLINDER),
    (CAPSULE, np.array([0.0, 0.0, 0.07 - 1e-4]), _rot([0.3, 0.4, 0.0]), PRISM),
]


@settings(max_examples=25, deadline=None)
@given(
    case=st.integers(0, len(PAIRS_TO_MOVE) - 1),
    rotation=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    shift=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_contacts_move_with_a_rigid_motion_and_flip_with_the_order(
    case: int, rotation: list[float], shift: list[float]
) -> None:
    shape, center, turn, other = PAIRS_TO_MOVE[case]
    R, t = _rot(rotation), np.array(shift)
    here = convex_pair(Placed3(shape, center, turn), Placed3(other, np.zeros(3), I3), 1e-3)
    moved = convex_pair(Placed3(shape, R @ center + t, R @ turn), Placed3(other, t, R), 1e-3)
    swapped = convex_pair(Placed3(other, t, R), Placed3(shape, R @ center + t, R @ turn), 1e-3)
    assert len(here) == len(moved) == len(swapped) > 0
    # EPA stops within 1e-10 of the size in depth; on a curved rim that leaves the deepest
    # point's place (flat to first order) known to ~1e-6 of the size
    for point, normal, phi in here:  # each contact has its moved twin
        twin = [(n, f) for p, n, f in moved if np.abs(p - (R @ point + t)).max() < 1e-6]
        assert len(twin) == 1
        np.testing.assert_allclose(twin[0][0], R @ normal, atol=1e-5)
        assert twin[0][1] == pytest.approx(phi, abs=1e-10)
    # exchanged bodies: the same patch with flipped normals (where a patch has more than
    # four corners of equal depth, which four are kept may differ)
    assert sorted(f for _, _, f in swapped) == pytest.approx(
        sorted(f for _, _, f in here), abs=1e-10
    )
    depth = max(abs(f) for _, _, f in here)
    for p, n, _ in swapped:  # on the contact plane (within the patch's spread of depths)
        np.testing.assert_allclose(-n, R @ here[0][1], atol=1e-5)
        assert abs(float(n @ (p - (R @ here[0][0] + t)))) <= depth + 1e-9
