"""Mass properties, shape validation and material combination (dynamics.bodies)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import (
    Body,
    Shape,
    StaticGeometry,
    combine_friction,
    combine_restitution,
    polygon_mass_properties,
)
from contactmech.errors import InputError


def test_circle_and_box_inertia_closed_form() -> None:
    """Disk I = m r^2 / 2, rectangle I = m (w^2 + h^2) / 12 (any dynamics textbook)."""
    assert Body("c", Shape.circle(0.3), mass=2.0).inertia == pytest.approx(2.0 * 0.09 / 2)
    assert Body("b", Shape.box(0.4, 0.1), mass=3.0).inertia == pytest.approx(
        3.0 * (0.16 + 0.01) / 12, rel=1e-14
    )


def test_polygon_triangle_inertia() -> None:
    """Right triangle with legs a, b: I_centroid = m (a^2 + b^2) / 18 (standard table)."""
    a, b, m = 0.3, 0.2, 1.5
    body = Body("t", Shape.polygon([[0, 0], [a, 0], [0, b]]), mass=m)
    assert body.inertia == pytest.approx(m * (a * a + b * b) / 18, rel=1e-12)
    # the position is the centroid: vertices are re-centred on (a/3, b/3)
    assert body.shape.offset == pytest.approx([a / 3, b / 3])
    assert body.shape.vertices.mean(axis=0) == pytest.approx([0.0, 0.0], abs=1e-15)


@settings(max_examples=60, deadline=None)
@given(
    st.floats(0.05, 3.0),
    st.floats(0.05, 3.0),
    st.floats(-3.0, 3.0),
    st.floats(-5.0, 5.0),
    st.floats(-5.0, 5.0),
)
def test_polygon_of_a_rotated_shifted_rectangle_matches_box(
    w: float, h: float, angle: float, dx: float, dy: float
) -> None:
    """The triangle-fan formula reproduces the rectangle's closed form at any pose."""
    corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    c, s = math.cos(angle), math.sin(angle)
    moved = corners @ np.array([[c, -s], [s, c]]).T + [dx, dy]
    area, centroid, k = polygon_mass_properties(moved)
    assert area == pytest.approx(w * h, rel=1e-9)
    assert centroid == pytest.approx([dx, dy], abs=1e-9)
    assert k == pytest.approx((w * w + h * h) / 12, rel=1e-7)


def test_clockwise_polygon_is_reoriented_and_collinear_vertex_dropped() -> None:
    shape = Shape.polygon([[0, 0], [0, 1], [1, 1], [1, 0.5], [1, 0]])  # clockwise, collinear
    assert len(shape.vertices) == 4
    area, _, _ = polygon_mass_properties(shape.vertices)
    assert area == pytest.approx(1.0)
    # outward normals of a CCW square
    assert np.abs(shape.normals).sum(axis=1) == pytest.approx(np.ones(4))


@pytest.mark.parametrize(
    "vertices, reason",
    [
        ([[0, 0], [2, 0], [1, 0.5], [2, 2], [0, 2]], "not convex"),
        ([[0, 0], [1, 1], [2, 2]], "zero area"),
        ([[0, 0], [1, 0]], "at least 3"),
        ([[0, 0], [1, 0], [float("nan"), 1]], "finite"),
        # a pentagram: every turn is a left turn but it winds twice
        ([[math.cos(a), math.sin(a)] for a in np.arange(5) * 4 * math.pi / 5], "winds twice"),
    ],
)
def test_bad_polygons_are_rejected(vertices: list, reason: str) -> None:
    with pytest.raises(InputError, match=reason):
        Shape.polygon(vertices, where="body 'p', shape")


def test_body_validation_names_body_and_field() -> None:
    with pytest.raises(InputError, match=r"body 'x': field 'mass': must be > 0"):
        Body("x", Shape.circle(1.0), mass=-1.0)
    with pytest.raises(InputError, match=r"field 'velocity': must be finite"):
        Body("x", Shape.circle(1.0), mass=1.0, velocity=[float("nan"), 0])
    with pytest.raises(InputError, match=r"field 'restitution': must be <= 1"):
        Body("x", Shape.circle(1.0), mass=1.0, restitution=1.5)
    with pytest.raises(InputError, match=r"field 'normal': must be nonzero"):
        StaticGeometry.halfplane([0, 0], [0, 0])


def test_material_combination() -> None:
    """mu = sqrt(mu_a mu_b) (exact for equal values), e = max(e_a, e_b)."""
    for mu in (0.1, 0.3, 0.5, 0.7, 1.0 / 3.0, math.tan(math.radians(25))):
        assert combine_friction(mu, mu) == mu
    assert combine_friction(0.25, 1.0) == pytest.approx(0.5)
    assert combine_friction(0.0, 0.8) == 0.0
    assert combine_restitution(0.0, 0.6) == 0.6


@pytest.mark.parametrize(
    "make",
    [
        lambda: Body("x", Shape.circle(1.0), 1.0, position=[1e200, 0.0]),
        lambda: Body("x", Shape.box(1e300, 1.0), 1.0),
        lambda: Body("x", Shape.circle(1.0), 1e160),
        lambda: Shape.polygon([[0, 0], [1e200, 0], [0, 1]]),
    ],
)
def test_values_beyond_physical_ranges_are_refused(make) -> None:
    """Found by tests/cli/test_fuzz.py: sizes and positions near 1e308 overflowed to NaN angles; now
    refused."""
    with pytest.raises(InputError, match="beyond the accepted magnitude"):
        make()
