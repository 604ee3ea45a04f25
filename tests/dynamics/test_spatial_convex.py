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
from contactmech.dynamics.spatial_convex import Core, convex_pair, epa, gjk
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


# Oracles that are not GJK/EPA: the distance of two disjoint convex polytopes is the least
# distance between a vertex of one and a face of the other or between two edges (their
# closest points lie on such a pair of features); the penetration depth of two overlapping
# ones is the least overlap of their projections on the face normals of either and the
# cross products of an edge of each (the separating axis theorem, Gottschalk, Lin and
# Manocha 1996).
POLYTOPES = [
    SpatialShape.mesh(
        [[x, y, z] for x in (-0.03, 0.03) for y in (-0.02, 0.02) for z in (-0.025, 0.025)]
    ),
    PRISM,
    SpatialShape.mesh(np.random.default_rng(5).normal(size=(16, 3)) * 0.02),
]


def _world(shape: SpatialShape, c: np.ndarray, R: np.ndarray) -> np.ndarray:
    return c + shape.vertices @ R.T


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    e = b - a
    t = min(1.0, max(0.0, float((p - a) @ e) / float(e @ e)))
    return float(np.linalg.norm(p - (a + t * e)))


def _segment_segment(p0, p1, q0, q1) -> float:
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, b = d1 @ d1, d2 @ d2, d1 @ d2
    den = a * e - b * b
    best = min(_point_segment(p0, q0, q1), _point_segment(p1, q0, q1))
    best = min(best, _point_segment(q0, p0, p1), _point_segment(q1, p0, p1))
    if den > 1e-14 * a * e:  # the stationary point of |p(s) - q(t)|^2, if inside the square
        s = (b * (d2 @ r) - e * (d1 @ r)) / den
        t = (a * (d2 @ r) - b * (d1 @ r)) / den
        if 0 <= s <= 1 and 0 <= t <= 1:
            best = min(best, float(np.linalg.norm(p0 + s * d1 - q0 - t * d2)))
    return best


def _point_polygon(p: np.ndarray, poly: np.ndarray, n: np.ndarray) -> float:
    h = float(n @ (p - poly[0]))
    foot = p - h * n
    inside = all(
        float(np.cross(poly[(i + 1) % len(poly)] - poly[i], foot - poly[i]) @ n) >= 0
        for i in range(len(poly))
    )
    if inside:
        return abs(h)
    return min(_point_segment(p, poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly)))


def _feature_distance(sa, va, ra, sb, vb, rb) -> float:
    best = np.inf
    for shape, verts, R, other in ((sa, va, ra, vb), (sb, vb, rb, va)):
        for row, n in zip(shape.faces, shape.face_normals, strict=True):
            poly = verts[row[row >= 0]]
            for p in other:
                best = min(best, _point_polygon(p, poly, R @ n))
    for i, j in sa.edges:
        for k, m in sb.edges:
            best = min(best, _segment_segment(va[i], va[j], vb[k], vb[m]))
    return best


def _sat_depth(sa, va, ra, sb, vb, rb) -> float:
    axes = [ra @ n for n in sa.face_normals] + [rb @ n for n in sb.face_normals]
    for i, j in sa.edges:
        for k, m in sb.edges:
            u = np.cross(va[j] - va[i], vb[m] - vb[k])
            if np.linalg.norm(u) > 1e-9:
                axes.append(u / np.linalg.norm(u))
    depth = np.inf
    for u in axes:
        pa, pb = va @ u, vb @ u
        depth = min(depth, pa.max() - pb.min(), pb.max() - pa.min())
    return float(depth)


@settings(max_examples=40, deadline=None)
@given(
    pair=st.tuples(st.integers(0, 2), st.integers(0, 2)),
    turns=st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6),
    direction=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).filter(
        lambda v: np.linalg.norm(v) > 0.1
    ),
    gap=st.floats(-0.004, 0.004),
)
def test_gjk_and_epa_agree_with_the_feature_and_axis_oracles(pair, turns, direction, gap) -> None:
    sa, sb = POLYTOPES[pair[0]], POLYTOPES[pair[1]]
    ra, rb = _rot(turns[:3]), _rot(turns[3:])
    u = np.array(direction) / np.linalg.norm(direction)
    # b along u, moved towards a until their projections on u overlap by -gap
    va0, vb0 = _world(sa, np.zeros(3), ra), _world(sb, np.zeros(3), rb)
    shift = float((va0 @ u).max() - (vb0 @ u).min()) + gap
    cb = shift * u
    va, vb = va0, vb0 + cb
    ca_, cb_ = Core(Placed3(sa, np.zeros(3), ra)), Core(Placed3(sb, cb, rb))
    dist, pa, pb, simplex = gjk(ca_, cb_)
    if dist > 0:
        assert dist == pytest.approx(_feature_distance(sa, va, ra, sb, vb, rb), abs=1e-9)
        assert np.linalg.norm(pa - pb) == pytest.approx(dist, abs=1e-12)
    else:
        depth, n, _, _ = epa(ca_, cb_, simplex)
        assert depth == pytest.approx(_sat_depth(sa, va, ra, sb, vb, rb), abs=1e-9)
        # moving a by the depth along -n (out of b) leaves them touching, no deeper
        moved = Core(Placed3(sa, -(depth + 1e-7) * n, ra))
        assert gjk(moved, cb_)[0] > 0


def test_a_cylinder_pressed_into_a_prism_has_the_depth_it_was_pressed() -> None:
    # a tilted cylinder and a hexagonal prism placed touching (GJK's closest points) and
    # then pressed 53.8 um together along that line: the depth is the press (the pair's
    # closest features are a rim point and a side face, so pressing along the line of their
    # closest points sinks the one into the other by exactly that much). EPA used to run
    # out of rounds on the curved rim and answer depth 0 with an arbitrary normal.
    can = SpatialShape.cylinder(0.025, 0.05)
    prism = SpatialShape.mesh(
        [
            [0.03 * math.cos(a), 0.03 * math.sin(a), z]
            for a in np.linspace(0, 2 * math.pi, 7)[:-1]
            for z in (-0.02, 0.02)
        ]
    )
    ra = np.array(
        [
            [0.6344611321587326, -0.7066914180446423, -0.3131234763506431],
            [0.12480924949364214, 0.4934476272215914, -0.860774122769856],
            [0.7628117218689635, 0.5070470183833389, 0.40127496573780064],
        ]
    )
    c, s = 0.8085350289326644, 0.5884480495242171
    rb = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    centre = np.array([0.05540157750635169, 0.03404089418573183, 0.00343509424435627])
    rows = convex_pair(Placed3(can, np.zeros(3), ra), Placed3(prism, centre, rb), 1e-3)
    phi = min(f for _, _, f in rows)
    assert phi == pytest.approx(-5.380158313222916e-05, abs=1e-9)
    n = next(nrm for _, nrm, f in rows if f == phi)
    np.testing.assert_allclose(n, [-0.9407, -0.3392, 0.0], atol=1e-3)  # a rim: known to ~1e-4
