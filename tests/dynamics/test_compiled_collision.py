"""The scene kernel (packing, pair filters, pair order, margins, materials) equals the
readable scene loop kept here as its oracle, ``reference_detect``.

``detect_contacts`` (both steps) runs ``detection_kernels.detect_kernel``; the oracle is the
plain Python loop it replaced (numpy broad phase ``broadphase.brute_force_pairs`` would do
too; the sweep and prune it uses is tested against that in ``test_collision.py``), and it
calls the same narrow-phase kernels (``test_narrow_phase_kernels.py`` checks those against a
numpy oracle); what is compared here is everything around them, on random
placements of circle, box and convex polygon bodies against each other, against half-planes
at any angle and against static convex polygons: the contact lists must agree row by row
(same order, same bodies, points, normals, phi, mu, e) to 1e-12.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import (
    Body,
    Shape,
    ShapeType,
    StaticGeometry,
    combine_friction,
    combine_restitution,
)
from contactmech.dynamics.broadphase import aabbs, overlaps, sweep_and_prune
from contactmech.dynamics.collision import Placed, collide, place, place_static
from contactmech.dynamics.detection import ContactSet, detect_contacts
from contactmech.dynamics.detection_kernels import detect_contacts_packed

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


def _bounds(placed: Placed) -> np.ndarray:
    v = placed.vertices
    return np.concatenate([v.min(axis=0), v.max(axis=0)])


def reference_detect(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    groups: np.ndarray | None = None,
) -> ContactSet:
    """The readable scene loop (the oracle): broad phase, pair filters, margins, materials,
    then the narrow phase per pair, in the order of ``detection.py``'s docstring."""
    placed = [place(b.shape, p) for b, p in zip(bodies, poses, strict=True)]
    radii = np.array([b.shape.radius for b in bodies])
    rows: list[tuple[int, int, int, np.ndarray, np.ndarray, np.ndarray, float, float]] = []

    def add(
        a: int,
        b: int,
        s: int,
        found: tuple[np.ndarray, np.ndarray, np.ndarray],
        mu: float,
        e: float,
    ) -> None:
        points, normals, phi = found
        if len(phi):
            rows.append((a, b, s, points, normals, phi, mu, e))

    boxes = aabbs(poses[:, :2], radii, margins)
    kinematic = np.array([b.kinematic for b in bodies], dtype=bool)
    for i, j in sweep_and_prune(boxes):
        if kinematic[i] and kinematic[j]:
            continue  # both motions prescribed: nothing to resolve
        if groups is not None and groups[i] >= 0 and groups[i] == groups[j]:
            continue
        margin = contact_distance + margins[i] + margins[j]
        bi, bj = bodies[i], bodies[j]
        add(
            i,
            j,
            -1,
            collide(placed[i], placed[j], margin),
            combine_friction(bi.mu, bj.mu),
            combine_restitution(bi.restitution, bj.restitution),
        )
    for s, geometry in enumerate(statics):
        other = place_static(geometry)
        if geometry.type is ShapeType.HALFPLANE:
            reach = (poses[:, :2] - geometry.point) @ geometry.normal - radii - margins
            near = np.flatnonzero(reach < contact_distance)
        else:
            near = np.flatnonzero(overlaps(boxes, _bounds(other)[None, :]))
        for i in near[~kinematic[near]].tolist():
            body = bodies[i]
            add(
                i,
                -1,
                s,
                collide(placed[i], other, contact_distance + margins[i]),
                combine_friction(body.mu, geometry.mu),
                combine_restitution(body.restitution, geometry.restitution),
            )
    if not rows:
        return ContactSet.empty()
    counts = [len(r[5]) for r in rows]

    def column(k: int, dtype: type = float) -> np.ndarray:
        return np.repeat(np.array([r[k] for r in rows], dtype=dtype), counts)

    return ContactSet(
        body_a=column(0, int),
        body_b=column(1, int),
        static=column(2, int),
        point=np.vstack([r[3] for r in rows]),
        normal=np.vstack([r[4] for r in rows]),
        phi=np.concatenate([r[5] for r in rows]),
        mu=column(6),
        restitution=column(7),
    )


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
    ref = reference_detect(bodies, statics, poses, margins, 1e-4)
    assert_same(detect_contacts(bodies, statics, poses, margins, 1e-4), ref)
    assert_same(detect_contacts_packed(bodies, statics, poses, margins, 1e-4), ref)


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
                ref = reference_detect(bodies, [], poses, margins, 1e-4)
                assert_same(detect_contacts(bodies, [], poses, margins, 1e-4), ref)
                found += len(ref)
    assert found > 50, kinds  # the sweep really produced contacts


def test_broad_phase_of_a_hundred_spread_bodies() -> None:
    """A hundred circles on a grid with neighbours just touching: same pairs as the
    reference sort and sweep (including the distant ones it prunes)."""
    rng = np.random.default_rng(3)
    bodies = [Body(f"c{i}", Shape.circle(0.05), 1.0) for i in range(100)]
    grid = np.array([[0.1 * (i % 10), 0.1 * (i // 10)] for i in range(100)])
    poses = np.column_stack([grid + rng.normal(0, 1e-3, grid.shape), np.zeros(100)])
    ref = reference_detect(bodies, [], poses, np.zeros(100), 1e-3)
    assert len(ref) > 60
    assert_same(detect_contacts_packed(bodies, [], poses, np.zeros(100), 1e-3), ref)


def test_kinematic_bodies_and_groups_are_filtered_as_the_oracle_does() -> None:
    """Two kinematic bodies never meet each other nor static geometry; bodies of one group
    (one arm's links) never meet each other; everything else does."""
    shape = Shape.box(0.2, 0.1)
    bodies = [
        Body("k0", shape, 1.0, kinematic=True),
        Body("k1", shape, 1.0, kinematic=True),
        Body("a", shape, 1.0),
        Body("b", shape, 1.0),
        Body("c", shape, 1.0),
    ]
    poses = np.array(
        [[0.0, 0.04, 0.0], [0.1, 0.05, 0.0], [0.05, 0.06, 0.1], [0.12, 0.07, 0], [0.0, 0.1, 0.2]]
    )
    statics = [StaticGeometry.halfplane([0, 0], [0, 1])]
    groups = np.array([-1, -1, 0, 0, -1])
    margins = np.full(5, 0.01)
    ref = reference_detect(bodies, statics, poses, margins, 1e-4, groups)
    found = detect_contacts(bodies, statics, poses, margins, 1e-4, groups)
    assert_same(found, ref)
    pairs = set(zip(found.body_a.tolist(), found.body_b.tolist(), strict=True))
    assert (0, 1) not in pairs and (2, 3) not in pairs and (0, -1) not in pairs
    assert (0, 2) in pairs and (2, 4) in pairs and (2, -1) in pairs
