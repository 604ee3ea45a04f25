"""The compiled scene loop (packing, broad phase, pair order, margins, materials) equals the
reference detection.

Both call the same narrow-phase kernels (``test_narrow_phase_kernels.py`` checks those
against a numpy oracle); what is compared here is everything around them, on random
placements of circle, box and convex polygon bodies against each other, against half-planes
at any angle and against static convex polygons: the contact lists must agree row by row
(same order, same bodies, points, normals, phi, mu, e) to 1e-12.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.detection import ContactSet, detect_contacts
from contactmech.dynamics.detection_kernels import detect_contacts_compiled

HEXAGON = [[0.06, 0], [0.03, 0.052], [-0.03, 0.052], [-0.06, 0], [-0.03, -0.052], [0.03, -0.052]]
TRIANGLE = [[0.0, 0.0], [0.12, 0.0], [0.03, 0.09]]


def shapes() -> st.SearchStrategy[Shape]:
    return st.one_of(
        st.floats(0.02, 0.1).map(Shape.circle),
        st.tuples(st.floats(0.03, 0.3), st.floats(0.03, 0.3)).map(lambda s: Shape.box(*s)),
        st.sampled_from([Shape.polygon(HEXAGON), Shape.polygon(TRIANGLE)]),
    )


@st.composite
def scenes(draw: st.DrawFn) -> tuple[list[Body], list[StaticGeometry], np.ndarray, np.ndarray]:
    n = draw(st.integers(1, 6))
    bodies = [
        Body(
            f"b{i}",
            draw(shapes()),
            1.0,
            mu=draw(st.sampled_from([0.0, 0.3, 0.5])),
            restitution=draw(st.sampled_from([0.0, 0.4])),
        )
        for i in range(n)
    ]
    # packed near each other and near the ground so that most pairs touch or overlap
    xy = np.array([[draw(st.floats(-0.2, 0.2)), draw(st.floats(-0.05, 0.3))] for _ in range(n)])
    theta = np.array([draw(st.floats(-math.pi, math.pi)) for _ in range(n)])
    poses = np.column_stack([xy, theta])
    margins = np.array([draw(st.sampled_from([0.0, 1e-3, 0.02])) for _ in range(n)])
    tilt = draw(st.floats(-0.6, 0.6))
    statics = [
        StaticGeometry.halfplane([0, 0], [-math.sin(tilt), math.cos(tilt)], mu=0.5),
        StaticGeometry.polygon(
            [[0.05, 0.0], [0.25, 0.0], [0.25, 0.12], [0.1, 0.15]], mu=0.3, restitution=0.2
        ),
    ]
    return bodies, statics, poses, margins


def assert_same(a: ContactSet, b: ContactSet) -> None:
    assert len(a) == len(b)
    for field in ("body_a", "body_b", "static"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    for field in ("point", "normal", "phi", "mu", "restitution"):
        np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0, atol=1e-12)


@settings(max_examples=150, deadline=None)
@given(scenes())
def test_compiled_detection_equals_reference(scene) -> None:
    """Random scenes over every compiled shape pair: identical contact lists."""
    bodies, statics, poses, margins = scene
    # Two bodies with the same centre have no contact normal (every face of the polygon ties
    # in exact arithmetic, and the two paths' roundings may pick different ones).
    centres = poses[:, :2]
    gaps = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    assume(np.all(gaps[np.triu_indices(len(bodies), 1)] > 1e-9))
    ref = detect_contacts(bodies, statics, poses, margins, 1e-4)
    fast = detect_contacts_compiled(bodies, statics, poses, margins, 1e-4)
    assert_same(fast, ref)


@pytest.mark.parametrize(
    "a, b, kinds",
    [
        (Shape.circle(0.05), Shape.circle(0.07), "circle-circle"),
        (Shape.circle(0.05), Shape.box(0.2, 0.1), "circle-polygon"),
        (Shape.box(0.2, 0.1), Shape.circle(0.05), "polygon-circle"),
        (Shape.box(0.2, 0.1), Shape.polygon(HEXAGON), "polygon-polygon"),
    ],
)
def test_each_body_pair_on_a_grid_of_placements(a: Shape, b: Shape, kinds: str) -> None:
    """Body ``b`` swept around body ``a`` (apart, touching, overlapping, coincident)."""
    bodies = [Body("a", a, 1.0, mu=0.4), Body("b", b, 2.0, mu=0.9, restitution=0.5)]
    found = 0
    for x in np.linspace(-0.3, 0.3, 13):
        for y in np.linspace(-0.3, 0.3, 13):
            for theta in (0.0, 0.4, -1.9):
                poses = np.array([[0.0, 0.0, 0.3], [x, y, theta]])
                margins = np.array([0.0, 0.01])
                ref = detect_contacts(bodies, [], poses, margins, 1e-4)
                assert_same(detect_contacts_compiled(bodies, [], poses, margins, 1e-4), ref)
                found += len(ref)
    assert found > 50, kinds  # the sweep really produced contacts


def test_broad_phase_of_a_hundred_spread_bodies() -> None:
    """A hundred circles on a grid with neighbours just touching: same pairs as the
    reference sort and sweep (including the distant ones it prunes)."""
    rng = np.random.default_rng(3)
    bodies = [Body(f"c{i}", Shape.circle(0.05), 1.0) for i in range(100)]
    grid = np.array([[0.1 * (i % 10), 0.1 * (i // 10)] for i in range(100)])
    poses = np.column_stack([grid + rng.normal(0, 1e-3, grid.shape), np.zeros(100)])
    ref = detect_contacts(bodies, [], poses, np.zeros(100), 1e-3)
    assert len(ref) > 60
    assert_same(detect_contacts_compiled(bodies, [], poses, np.zeros(100), 1e-3), ref)
