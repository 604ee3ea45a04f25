"""Narrow phase (signed distances, points, normals) and broad phase (dynamics.collision)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.broadphase import aabbs, brute_force_pairs, sweep_and_prune
from contactmech.dynamics.collision import collide, place, place_static
from contactmech.dynamics.detection import detect_contacts


def pose(x: float, y: float, theta: float = 0.0) -> np.ndarray:
    return np.array([x, y, theta])


def test_circle_circle_penetrating() -> None:
    """Centres 1.2 apart, radii 1 and 0.5: phi = -0.3, normal from b to a."""
    pts, nrm, phi = collide(
        place(Shape.circle(1.0), pose(1.2, 0)), place(Shape.circle(0.5), pose(0, 0)), 0.0
    )
    assert phi == pytest.approx([-0.3])
    assert nrm[0] == pytest.approx([1.0, 0.0])
    assert pts[0] == pytest.approx([0.35, 0.0])  # midpoint of the surfaces at 0.2 and 0.5


def test_circle_polygon_outside_corner_and_inside() -> None:
    square = place(Shape.box(2.0, 2.0), pose(0, 0))
    # near the corner (1, 1), centre at (2, 2): distance sqrt 2, phi = sqrt 2 - 0.5
    pts, nrm, phi = collide(place(Shape.circle(0.5), pose(2, 2)), square, 1.0)
    # the point is midway between the corner and the circle: corner + n phi / 2
    assert pts[0] == pytest.approx(np.array([1.0, 1.0]) + nrm[0] * phi[0] / 2)
    assert phi == pytest.approx([math.sqrt(2) - 0.5])
    assert nrm[0] == pytest.approx([1 / math.sqrt(2)] * 2)
    # centre inside, 0.2 below the top face: phi = -0.2 - r
    _, nrm, phi = collide(place(Shape.circle(0.5), pose(0.1, 0.8)), square, 0.0)
    assert phi == pytest.approx([-0.7]) and nrm[0] == pytest.approx([0.0, 1.0])
    # polygon-circle flips the normal (into the polygon)
    _, nrm2, phi2 = collide(square, place(Shape.circle(0.5), pose(0.1, 0.8)), 0.0)
    assert phi2 == pytest.approx(phi) and nrm2[0] == pytest.approx([0.0, -1.0])


def test_box_on_box_face_contact_gives_two_points() -> None:
    """A 1 x 1 box resting 0.01 into a 2 x 1 box: two points at the overlap's ends."""
    top = place(Shape.box(1.0, 1.0), pose(0.2, 0.99))
    bottom = place(Shape.box(2.0, 1.0), pose(0, 0))
    pts, nrm, phi = collide(top, bottom, 1e-3)
    assert phi == pytest.approx([-0.01, -0.01])
    assert nrm == pytest.approx(np.array([[0, 1.0], [0, 1.0]]))
    assert sorted(pts[:, 0]) == pytest.approx([-0.3, 0.7])
    assert pts[:, 1] == pytest.approx([0.495, 0.495])
    # the same pair the other way round: normals into the bottom box
    _, nrm_b, phi_b = collide(bottom, top, 1e-3)
    assert phi_b == pytest.approx([-0.01, -0.01]) and nrm_b[:, 1] == pytest.approx([-1, -1])


def test_polygon_corner_on_face_and_separated() -> None:
    """A diamond (square at 45 deg) 0.1 above a box's face: one point, phi = 0.1."""
    diamond = place(Shape.box(1.0, 1.0), pose(0, 0.5 + math.sqrt(0.5) + 0.1, math.pi / 4))
    base = place(Shape.box(4.0, 1.0), pose(0, 0))
    pts, nrm, phi = collide(diamond, base, 0.2)
    assert phi == pytest.approx([0.1]) and nrm[0] == pytest.approx([0, 1])
    assert pts[0] == pytest.approx([0.0, 0.55])
    assert len(collide(diamond, base, 0.05)[2]) == 0  # beyond the margin: nothing


@pytest.mark.parametrize("theta", [0.0, 0.3, -1.1])
def test_halfplane_any_normal(theta: float) -> None:
    """An incline at angle theta: a circle at height d above it has phi = d - r."""
    n = np.array([-math.sin(theta), math.cos(theta)])
    plane = place_static(StaticGeometry.halfplane([1.0, 2.0], n))
    center = np.array([1.0, 2.0]) + 0.7 * n
    pts, nrm, phi = collide(place(Shape.circle(0.5), np.append(center, 0.0)), plane, 0.5)
    assert phi == pytest.approx([0.2]) and nrm[0] == pytest.approx(n)
    assert pts[0] == pytest.approx(center - 0.6 * n)
    # a box lying on it (rotated by theta) touches with its two bottom corners at phi = 0
    box_center = np.array([1.0, 2.0]) + 0.25 * n
    _, nrm, phi = collide(place(Shape.box(1.0, 0.5), np.append(box_center, theta)), plane, 1e-9)
    assert phi == pytest.approx([0.0, 0.0], abs=1e-12) and nrm == pytest.approx(np.array([n, n]))


def test_static_polygon_against_bodies() -> None:
    wedge = StaticGeometry.polygon([[0, 0], [2, 0], [2, 1]])
    ball = Body("ball", Shape.circle(0.1), 1.0, position=[1.0, 0.5 + 0.1 * math.sqrt(5) / 2])
    cs = detect_contacts([ball], [wedge], np.array([ball.pose]), np.zeros(1), 0.01)
    # the wedge's slope y = x / 2 has outward unit normal (-1, 2) / sqrt 5 through (1, 0.5):
    # phi = distance of the centre from that line minus the radius
    slope_n = np.array([-1.0, 2.0]) / math.sqrt(5)
    expected = (ball.position - [1.0, 0.5]) @ slope_n - 0.1
    assert cs.phi == pytest.approx([expected]) and cs.normal[0] == pytest.approx(slope_n)
    assert cs.body_b.tolist() == [-1] and cs.static.tolist() == [0]


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 120))
def test_sweep_and_prune_equals_brute_force(seed: int, n: int) -> None:
    """The broad phase returns exactly the overlapping pairs found by testing every pair."""
    rng = np.random.default_rng(seed)
    boxes = aabbs(rng.uniform(0, 10, (n, 2)), rng.uniform(0.05, 1.0, n), rng.uniform(0, 0.1, n))
    assert sweep_and_prune(boxes) == brute_force_pairs(boxes)


def test_broad_phase_prunes_a_hundred_bodies() -> None:
    """100 spread bodies: far fewer candidate pairs than the 4950 of all pairs."""
    rng = np.random.default_rng(3)
    boxes = aabbs(rng.uniform(0, 20, (100, 2)), np.full(100, 0.2), np.zeros(100))
    pairs = sweep_and_prune(boxes)
    assert pairs == brute_force_pairs(boxes) and len(pairs) < 100


def test_place_dispatches_on_the_shape_type() -> None:
    """place() looks the shape type up in PLACE (boxes as polygons) instead of
    treating every non-circle as a polygon; a type with no row is refused, not misdrawn."""
    from contactmech.dynamics.bodies import ShapeType
    from contactmech.dynamics.collision import PLACE
    from contactmech.errors import InputError

    assert set(PLACE) == {ShapeType.CIRCLE, ShapeType.BOX, ShapeType.POLYGON}
    assert place(Shape.box(0.2, 0.1), np.zeros(3)).type is ShapeType.POLYGON
    with pytest.raises(InputError, match="shape"):
        place(Shape(ShapeType.HALFPLANE, 1.0), np.zeros(3))
