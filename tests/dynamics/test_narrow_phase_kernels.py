"""The narrow-phase kernels against a readable numpy oracle, and the compiled dispatch
against the reference table.

The kernels of ``dynamics/collision_kernels.py`` are the only implementation the library
runs (``collide`` and the compiled detection both call them). The oracle below is the plain
numpy version of the same formulas (separating axes and reference-face clipping as in
Ericson, *Real-Time Collision Detection*, §5.2 and §7; the module docstring of
``dynamics/collision.py`` states each formula): written independently of the kernels'
scalar loops, so a slip in either shows up here. The closed-form cases themselves are in
``test_collision.py``.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import Shape, ShapeType, StaticGeometry
from contactmech.dynamics.collision import NARROW_PHASE, Placed, collide, place, place_static
from contactmech.dynamics.collision_kernels import (
    KIND_OF,
    REFERENCE_BIAS,
    narrow_phase_kernel,
)
from contactmech.spatial import rot2

Contacts = tuple[np.ndarray, np.ndarray, np.ndarray]
HEXAGON = [[0.06, 0], [0.03, 0.052], [-0.03, 0.052], [-0.06, 0], [-0.03, -0.052], [0.03, -0.052]]
TRIANGLE = [[0.0, 0.0], [0.12, 0.0], [0.03, 0.09]]


def ref_place(shape: Shape, pose: np.ndarray) -> Placed:
    """``R(theta) v + c`` and ``R(theta) n`` by matrix products."""
    center = np.asarray(pose[:2], dtype=float)
    if shape.type is ShapeType.CIRCLE:
        return Placed(ShapeType.CIRCLE, center, shape.radius, np.zeros((0, 4)))
    rot = rot2(float(pose[2]))
    rows = np.hstack([shape.vertices @ rot.T + center, shape.normals @ rot.T])
    return Placed(ShapeType.POLYGON, center, shape.radius, rows)


def ref_pack(points: list[np.ndarray], normals: list[np.ndarray], phi: list[float]) -> Contacts:
    if not phi:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
    return np.array(points), np.array(normals), np.array(phi, dtype=float)


def ref_circle_circle(a: Placed, b: Placed, margin: float) -> Contacts:
    """``phi = |c_a - c_b| - r_a - r_b``, normal along the centre line (``+y`` if coincident)."""
    d = a.center - b.center
    dist = float(np.hypot(d[0], d[1]))
    n = d / dist if dist > 0.0 else np.array([0.0, 1.0])
    phi = dist - a.radius - b.radius
    if phi >= margin:
        return ref_pack([], [], [])
    point = b.center + n * (b.radius + phi / 2.0)
    return ref_pack([point], [n], [phi])


def ref_point_polygon(c: np.ndarray, poly: Placed) -> tuple[float, np.ndarray]:
    """Signed distance of point ``c`` to a convex polygon and the outward unit direction."""
    v, n = poly.vertices, poly.normals
    s = ((c - v) * n).sum(axis=1)
    i = int(np.argmax(s))
    if s[i] <= 0.0:  # inside: the least-penetrated face
        return float(s[i]), n[i]
    e = np.roll(v, -1, axis=0) - v
    t = np.clip(((c - v) * e).sum(axis=1) / (e * e).sum(axis=1), 0.0, 1.0)
    closest = v + t[:, None] * e
    d = c - closest
    dist = np.hypot(d[:, 0], d[:, 1])
    j = int(np.argmin(dist))
    return float(dist[j]), d[j] / dist[j]


def ref_circle_polygon(a: Placed, b: Placed, margin: float) -> Contacts:
    """Circle ``a`` against convex polygon ``b``: ``phi = dist(c_a, b) - r_a``."""
    dist, n = ref_point_polygon(a.center, b)
    phi = dist - a.radius
    if phi >= margin:
        return ref_pack([], [], [])
    point = a.center - n * (a.radius + phi / 2.0)
    return ref_pack([point], [n], [phi])


def ref_polygon_circle(a: Placed, b: Placed, margin: float) -> Contacts:
    """Polygon ``a`` against circle ``b`` (the circle-polygon routine with the normal flipped)."""
    points, normals, phi = ref_circle_polygon(b, a, margin)
    return points, -normals + 0.0, phi


def ref_max_separation(p: Placed, q: Placed) -> tuple[float, int]:
    """Largest separation of ``q`` from the face lines of ``p``, and that face's index."""
    sep = ((q.vertices[None, :, :] - p.vertices[:, None, :]) * p.normals[:, None, :]).sum(2)
    worst = sep.min(axis=1)
    i = int(np.argmax(worst))
    return float(worst[i]), i


def ref_polygon_polygon(a: Placed, b: Placed, margin: float) -> Contacts:
    """Convex polygons by the separating-axis test and reference-face clipping."""
    sep_a, face_a = ref_max_separation(a, b)
    sep_b, face_b = ref_max_separation(b, a)
    if max(sep_a, sep_b) >= margin:
        return ref_pack([], [], [])
    scale = max(a.radius, b.radius)
    if sep_b >= sep_a - REFERENCE_BIAS * scale:
        ref, inc, face, sign = b, a, face_b, 1.0
    else:
        ref, inc, face, sign = a, b, face_a, -1.0
    n_ref = ref.normals[face]
    r1 = ref.vertices[face]
    r2 = ref.vertices[(face + 1) % len(ref.vertices)]
    j = int(np.argmin(inc.normals @ n_ref))  # the incident face is the most anti-parallel
    incident = np.array([inc.vertices[j], inc.vertices[(j + 1) % len(inc.vertices)]])
    tangent = (r2 - r1) / np.linalg.norm(r2 - r1)
    half = ref_clip(incident, -tangent, -float(tangent @ r1))
    seg = None if half is None else ref_clip(half, tangent, float(tangent @ r2))
    if seg is None:
        return ref_pack([], [], [])
    points, normals, phis = [], [], []
    for x in seg:
        s = float(n_ref @ (x - r1))
        if s < margin:
            points.append(x - n_ref * (s / 2.0))
            normals.append(sign * n_ref + 0.0)
            phis.append(s)
    return ref_pack(points, normals, phis)


def ref_clip(seg: np.ndarray, direction: np.ndarray, offset: float) -> np.ndarray | None:
    """Keep the part of segment ``seg`` ``(2, 2)`` where ``direction . x <= offset``."""
    d = seg @ direction - offset
    if d[0] > 0.0 and d[1] > 0.0:
        return None
    if d[0] <= 0.0 and d[1] <= 0.0:
        return seg
    x = seg[0] + (seg[1] - seg[0]) * (d[0] / (d[0] - d[1]))
    return np.array([seg[0], x]) if d[0] <= 0.0 else np.array([x, seg[1]])


def ref_circle_halfplane(a: Placed, b: Placed, margin: float) -> Contacts:
    """``phi = (c - p) . n - r`` for the half-plane through ``p`` with normal ``n``."""
    n = b.normals[0]
    s = float((a.center - b.center) @ n)
    phi = s - a.radius
    if phi >= margin:
        return ref_pack([], [], [])
    return ref_pack([a.center - n * ((a.radius + s) / 2.0)], [n], [phi])


def ref_polygon_halfplane(a: Placed, b: Placed, margin: float) -> Contacts:
    """One contact per polygon vertex with ``(v - p) . n`` below the margin."""
    n = b.normals[0]
    s = (a.vertices - b.center) @ n
    below = s < margin
    points = a.vertices[below] - np.outer(s[below] / 2.0, n)
    return points, np.tile(n, (int(below.sum()), 1)), s[below]


ORACLE = {
    (ShapeType.CIRCLE, ShapeType.CIRCLE): ref_circle_circle,
    (ShapeType.CIRCLE, ShapeType.POLYGON): ref_circle_polygon,
    (ShapeType.POLYGON, ShapeType.CIRCLE): ref_polygon_circle,
    (ShapeType.POLYGON, ShapeType.POLYGON): ref_polygon_polygon,
    (ShapeType.CIRCLE, ShapeType.HALFPLANE): ref_circle_halfplane,
    (ShapeType.POLYGON, ShapeType.HALFPLANE): ref_polygon_halfplane,
}

SHAPES = st.one_of(
    st.floats(0.02, 0.1).map(Shape.circle),
    st.tuples(st.floats(0.03, 0.3), st.floats(0.03, 0.3)).map(lambda s: Shape.box(*s)),
    st.sampled_from([Shape.polygon(HEXAGON), Shape.polygon(TRIANGLE)]),
)
POSES = st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-math.pi, math.pi))


def assert_same(found: Contacts, expected: Contacts) -> None:
    assert found[2].shape == expected[2].shape
    for f, e in zip(found, expected, strict=True):
        np.testing.assert_allclose(f, e, rtol=0, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(SHAPES, SHAPES, POSES, POSES, st.sampled_from([0.0, 1e-3, 0.05]))
def test_body_pairs_equal_the_oracle(a: Shape, b: Shape, pa, pb, margin: float) -> None:
    """Placement and every body-body pair kernel against the numpy oracle."""
    pa, pb = np.array(pa), np.array(pb)
    assume_apart = np.hypot(*(pa[:2] - pb[:2])) > 1e-9  # coincident centres: no normal
    if not assume_apart:
        return
    placed_a, placed_b = place(a, pa), place(b, pb)
    np.testing.assert_allclose(placed_a.rows, ref_place(a, pa).rows, rtol=0, atol=1e-15)
    expected = ORACLE[(placed_a.type, placed_b.type)](ref_place(a, pa), ref_place(b, pb), margin)
    assert_same(collide(placed_a, placed_b, margin), expected)


@settings(max_examples=100, deadline=None)
@given(SHAPES, POSES, st.floats(-0.8, 0.8), st.booleans())
def test_static_pairs_equal_the_oracle(a: Shape, pose, tilt: float, halfplane: bool) -> None:
    """Bodies against a tilted half-plane and a static polygon."""
    pose = np.array(pose)
    if halfplane:
        other = place_static(StaticGeometry.halfplane([0, 0.05], [-math.sin(tilt), math.cos(tilt)]))
    else:
        other = place_static(StaticGeometry.polygon([[0.05, 0.0], [0.25, 0.0], [0.1, 0.15]]))
    placed = place(a, pose)
    expected = ORACLE[(placed.type, other.type)](ref_place(a, pose), other, 0.02)
    assert_same(collide(placed, other, 0.02), expected)


def test_compiled_dispatch_covers_exactly_the_reference_table() -> None:
    """The compiled if-chain ``narrow_phase_kernel`` runs a kernel for a pair of kinds exactly
    when ``NARROW_PHASE`` has that pair, and it is the same kernel (same contacts)."""
    samples = {
        ShapeType.CIRCLE: place(Shape.circle(0.05), np.array([0.0, 0.04, 0.0])),
        ShapeType.POLYGON: place(Shape.box(0.1, 0.08), np.array([0.01, 0.03, 0.2])),
        ShapeType.HALFPLANE: place_static(StaticGeometry.halfplane([0, 0], [0, 1])),
    }
    assert set(KIND_OF) == set(samples)
    covered = set()
    for ta, tb in itertools.product(samples, repeat=2):
        a, b = samples[ta], samples[tb]
        out = np.empty((8, 5))
        k = narrow_phase_kernel(
            KIND_OF[ta], a.center, a.radius, a.rows, KIND_OF[tb], b.center, b.radius, b.rows,
            0.1, out,
        )  # fmt: skip
        if k < 0:
            continue
        covered.add((ta, tb))
        expected = collide(a, b, 0.1)
        assert k == len(expected[2]) > 0
        assert_same((out[:k, 0:2], out[:k, 2:4], out[:k, 4]), expected)
    assert covered == set(NARROW_PHASE)
