"""Narrow phase in space (dynamics/spatial_collision.py): manifolds and distances by
construction (axis-aligned boxes whose overlap is known), and rigid-motion invariance."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.spatial_bodies import SpatialShape
from contactmech.dynamics.spatial_collision import (
    Placed3,
    box_box,
    shape_plane,
    sphere_box,
    sphere_sphere,
)
from contactmech.spatial import quaternion_to_matrix, rotvec_to_quaternion

CUBE = SpatialShape.box([0.1, 0.1, 0.1])
I3 = np.eye(3)


def test_a_cube_resting_on_a_cube_touches_at_four_corners() -> None:
    top = Placed3(CUBE, np.array([0.0, 0.0, 0.1 + 1e-4]), I3)
    bottom = Placed3(CUBE, np.zeros(3), I3)
    rows = box_box(top, bottom, reach=1e-3)
    assert len(rows) == 4
    for point, normal, phi in rows:
        np.testing.assert_allclose(normal, [0, 0, 1], atol=1e-15)  # into the first body
        assert phi == pytest.approx(1e-4, abs=1e-15)
        np.testing.assert_allclose(np.abs(point[:2]), [0.05, 0.05], atol=1e-15)


def test_offset_boxes_touch_at_the_corners_of_their_overlap() -> None:
    top = Placed3(CUBE, np.array([0.06, 0.03, 0.1]), I3)
    bottom = Placed3(CUBE, np.zeros(3), I3)
    pts = np.array([p for p, _, _ in box_box(top, bottom, reach=1e-3)])
    xs, ys = sorted(set(np.round(pts[:, 0], 12))), sorted(set(np.round(pts[:, 1], 12)))
    assert xs == [0.01, 0.05] and ys == [-0.02, 0.05]


def test_crossed_edges_give_one_contact_along_the_edge_normal() -> None:
    # two long bars crossing at right angles, each turned 45 deg about its own axis so that
    # they meet edge to edge; the gap along z is known by construction
    bar = SpatialShape.box([1.0, 0.1, 0.1])
    turn_x = quaternion_to_matrix(rotvec_to_quaternion([np.pi / 4, 0, 0]))
    turn_y = quaternion_to_matrix(rotvec_to_quaternion([0, 0, np.pi / 2])) @ turn_x
    half_diagonal = 0.05 * np.sqrt(2)
    gap = 2e-4
    low = Placed3(bar, np.zeros(3), turn_x)
    high = Placed3(bar, np.array([0, 0, 2 * half_diagonal + gap]), turn_y)
    rows = box_box(high, low, reach=1e-3)
    assert len(rows) == 1
    point, normal, phi = rows[0]
    np.testing.assert_allclose(normal, [0, 0, 1], atol=1e-12)
    assert phi == pytest.approx(gap, abs=1e-12)
    np.testing.assert_allclose(point, [0, 0, half_diagonal + gap / 2], atol=1e-12)


def test_sphere_contacts_with_spheres_boxes_and_planes() -> None:
    ball = SpatialShape.sphere(0.05)
    a = Placed3(ball, np.array([0.0, 0.0, 0.2]), I3)
    b = Placed3(ball, np.array([0.0, 0.0, 0.1 - 1e-3]), I3)
    [(p, n, phi)] = sphere_sphere(a, b, reach=1e-2)
    np.testing.assert_allclose(n, [0, 0, 1])
    assert phi == pytest.approx(1e-3, abs=1e-15)
    # a ball over a cube's edge: the closest point is on the edge, the normal diagonal
    over_edge = Placed3(ball, np.array([0.05 + 0.04, 0.0, 0.05 + 0.04]), I3)
    [(p, n, phi)] = sphere_box(over_edge, Placed3(CUBE, np.zeros(3), I3), reach=1e-1)
    np.testing.assert_allclose(p, [0.05, 0.0, 0.05], atol=1e-15)
    np.testing.assert_allclose(n, [np.sqrt(0.5), 0, np.sqrt(0.5)], atol=1e-15)
    assert phi == pytest.approx(0.04 * np.sqrt(2) - 0.05, abs=1e-15)
    [(p, n, phi)] = shape_plane(a, np.zeros(3), np.array([0, 0, 1.0]), reach=1.0)
    assert phi == pytest.approx(0.15) and p[2] == pytest.approx(0.15)


def test_a_standing_cylinder_rests_on_four_rim_points_and_a_lying_one_on_two() -> None:
    can = SpatialShape.cylinder(0.03, 0.1)
    up = Placed3(can, np.array([0, 0, 0.05]), I3)
    rows = shape_plane(up, np.zeros(3), np.array([0, 0, 1.0]), reach=1e-6)
    assert len(rows) == 4 and all(abs(phi) < 1e-15 for _, _, phi in rows)
    lying = Placed3(
        can, np.array([0, 0, 0.03]), quaternion_to_matrix(rotvec_to_quaternion([np.pi / 2, 0, 0]))
    )
    rows = shape_plane(lying, np.zeros(3), np.array([0, 0, 1.0]), reach=1e-6)
    assert len(rows) == 2 and all(abs(phi) < 1e-15 for _, _, phi in rows)


@settings(max_examples=30, deadline=None)
@given(
    rotation=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    shift=st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_box_box_contacts_move_with_a_rigid_motion(
    rotation: list[float], shift: list[float]
) -> None:
    R = quaternion_to_matrix(rotvec_to_quaternion(np.array(rotation)))
    t = np.array(shift)
    top_c, top_R = (
        np.array([0.02, -0.01, 0.1 - 2e-4]),
        quaternion_to_matrix(rotvec_to_quaternion([0, 0, 0.3])),
    )
    here = box_box(Placed3(CUBE, top_c, top_R), Placed3(CUBE, np.zeros(3), I3), reach=1e-3)
    moved = box_box(Placed3(CUBE, R @ top_c + t, R @ top_R), Placed3(CUBE, t, R), reach=1e-3)
    assert len(here) == len(moved) > 0
    for point, normal, phi in here:  # each contact has its moved twin
        twin = [(n, f) for p, n, f in moved if np.abs(p - (R @ point + t)).max() < 1e-9]
        assert len(twin) == 1
        np.testing.assert_allclose(twin[0][0], R @ normal, atol=1e-9)
        assert twin[0][1] == pytest.approx(phi, abs=1e-12)
