"""Contact between any two convex shapes in space: GJK, EPA and face clipping.

Every shape is a *core* swept by a ball of radius ``r`` (van den Bergen, Collision Detection
in Interactive 3D Environments, 2003, §4.3.3): a sphere is a point with ``r`` its radius, a
capsule a segment with ``r`` its radius; a box, a convex mesh and a cylinder are their own
cores (``r = 0``). Each core has a support function ``s(d) = argmax_{x in core} d . x``:

* point ``c``: ``c``; segment ``c +- (L / 2) a``: the end with ``a . d >= 0``;
* cylinder (radius ``rho``, axis ``a``, length ``L``): ``c + sign(a . d) (L / 2) a + rho u``
  with ``u`` the unit part of ``d`` normal to ``a``;
* polytope (box, mesh): the vertex of largest ``d . v``.

The distance of two cores is the distance of the origin from their Minkowski difference
``M = A - B`` (support ``s_A(d) - s_B(-d)``): GJK (Gilbert, Johnson and Keerthi 1988; the
closest point of each simplex by Ericson, Real-Time Collision Detection, 2005, §5.1) while
they are apart, and the expanding polytope algorithm (EPA; van den Bergen 2001) for the
depth and direction of least penetration when the cores overlap or touch. Two point or
segment cores (capsules) meet in closed form (closest points of two segments, Ericson
§5.1.9), whose difference has no volume for EPA. The contact normal ``n`` points into the
first body, ``phi = |p_A - p_B| - r_A - r_B`` (or minus the penetration depth).

Manifold (as Jolt Physics and Box2D build it): the *supporting features* of the two shapes
along the normal — a polytope's face whose outward normal is most aligned, a cylinder's cap
(``CAP_POINTS`` rim points) or its side line, a capsule's segment — are clipped: the
incident feature against the side planes (edges extruded along ``n``) of the reference
polygon (the better-aligned one; ties go to the first body), each clipped point's ``phi``
measured along ``n`` to the reference plane. Points with ``phi < reach`` are kept, with the
exact GJK/EPA point when it is deeper than every clipped one (a tilted cylinder's rim); at
most four remain (:func:`~.spatial_manifold.reduce_manifold`). Parallel capsules give the
overlap of their segments. The contact point reported is midway between the two surfaces,
so exchanging the bodies only flips the normals.

>>> from contactmech.dynamics.spatial_bodies import SpatialShape
>>> from contactmech.dynamics.spatial_manifold import Placed3
>>> rod = SpatialShape.capsule(0.02, 0.2)
>>> lying = np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # axis along x
>>> a = Placed3(rod, np.array([0.0, 0.0, 0.07]), lying)
>>> b = Placed3(SpatialShape.box([0.4, 0.4, 0.1]), np.zeros(3), np.eye(3))
>>> rows = convex_pair(a, b, reach=0.1)
>>> sorted(round(float(p[0]), 9) for p, _, _ in rows), [round(f, 12) for _, _, f in rows]
([-0.1, 0.1], [0.0, 0.0])
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from contactmech.dynamics.spatial_bodies import SpatialShapeType
from contactmech.dynamics.spatial_manifold import (
    Placed3,
    Rows,
    clip_polygon,
    dedupe_rows,
    reduce_manifold,
)

__all__ = ["CAP_POINTS", "Core", "closest_segment_points", "convex_pair", "epa", "gjk"]

#: Rim points of a cylinder's cap in its manifold polygon (on the body's x and y axes, as on
#: a plane: a standing cylinder rests on four points).
CAP_POINTS = 4
#: GJK and EPA iteration caps (a polytope pair converges in far fewer).
MAX_ITERATIONS = 96
#: Relative tolerance of EPA's convergence test (times the pair's size).
RELATIVE_TOLERANCE = 1e-10
#: GJK stops when the distance is known within this fraction of the pair's size (a curved
#: face nearly parallel to a flat one converges only linearly).
GJK_TOLERANCE = 1e-9
#: A cylinder offers its cap when ``|a . d|`` exceeds this, its side line otherwise.
CAP_ALIGNMENT = 0.7071067811865476

_POINT, _SEGMENT, _CYLINDER, _POLYTOPE = range(4)
_EPS = float(np.finfo(float).eps)

_BOX_CORNERS = np.array(
    [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
)
#: The six faces of a box (counter-clockwise seen from outside) and their outward normals.
_BOX_FACES = np.array(
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
)
_BOX_NORMALS = np.array([[-1.0, 0, 0], [1, 0, 0], [0, -1.0, 0], [0, 1, 0], [0, 0, -1.0], [0, 0, 1]])


class Core:
    """A placed shape as its core: ``kind``, ``center (3,)``, rotation ``frame (3, 3)``,
    ``axis (3,)`` (its ``z``: segment and cylinder), ``half`` (half length), ``rho``
    (cylinder radius), ``radius`` (the swept ball), world ``vertices (V, 3)``,
    ``face_normals (F, 3)`` and ``faces`` (vertex index rows, padded with ``-1``) of a
    polytope, and ``size`` (its bounding radius)."""

    __slots__ = (
        "axis",
        "center",
        "face_normals",
        "faces",
        "frame",
        "half",
        "kind",
        "radius",
        "rho",
        "size",
        "vertices",
    )

    def __init__(self, body: Placed3) -> None:
        shape, c, R = body.shape, body.center, body.R
        self.center, self.frame, self.axis, self.size = c, R, R[:, 2], shape.bounding_radius
        self.half = 0.5 * shape.length
        self.radius = self.rho = 0.0
        self.vertices = np.zeros((0, 3))
        self.face_normals = np.zeros((0, 3))
        self.faces = np.zeros((0, 4), dtype=int)
        kind = shape.type
        if kind is SpatialShapeType.SPHERE:
            self.kind, self.radius = _POINT, shape.radius
        elif kind is SpatialShapeType.CAPSULE:
            self.kind, self.radius = _SEGMENT, shape.radius
        elif kind is SpatialShapeType.CYLINDER:
            self.kind, self.rho = _CYLINDER, shape.radius
        elif kind is SpatialShapeType.BOX:
            self.kind = _POLYTOPE
            self.vertices = c + (_BOX_CORNERS * (0.5 * shape.size)) @ R.T
            self.face_normals, self.faces = _BOX_NORMALS @ R.T, _BOX_FACES
        elif kind is SpatialShapeType.MESH:
            self.kind = _POLYTOPE
            self.vertices = c + shape.vertices @ R.T
            self.face_normals, self.faces = shape.face_normals @ R.T, shape.faces
        else:  # pragma: no cover - planes are statics, compounds are split before
            raise AssertionError(kind)

    def support(self, d: np.ndarray) -> np.ndarray:
        """The core's point farthest along ``d`` (module docstring)."""
        if self.kind == _POINT:
            return self.center
        along = float(self.axis @ d) if self.kind != _POLYTOPE else 0.0
        if self.kind == _SEGMENT:
            return self.center + (self.half if along >= 0 else -self.half) * self.axis
        if self.kind == _CYLINDER:
            radial = d - along * self.axis
            size = float(np.linalg.norm(radial))
            out = self.center + (self.half if along >= 0 else -self.half) * self.axis
            return out + (self.rho / size) * radial if size > 1e-12 * np.abs(d).max() else out
        return self.vertices[int(np.argmax(self.vertices @ d))]

    def feature(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """The supporting feature along ``d``: points ``(m, 3)`` (a polygon in order, a
        segment or one point) and the polygon's outward normal (``None`` otherwise)."""
        if self.kind == _POINT:
            return self.center[None], None
        if self.kind == _SEGMENT:
            a = self.half * self.axis
            return np.array([self.center - a, self.center + a]), None
        if self.kind == _CYLINDER:
            along = float(self.axis @ d)
            if abs(along) >= CAP_ALIGNMENT:
                n = self.axis if along > 0 else -self.axis
                e = self.center + self.half * n
                u, v = self.frame[:, 0], self.frame[:, 1]  # the body's: moves with it
                t = 2.0 * np.pi * np.arange(CAP_POINTS) / CAP_POINTS
                rim = e + self.rho * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
                return rim, n
            radial = d - along * self.axis
            side = self.center + self.rho * radial / np.linalg.norm(radial)
            a = self.half * self.axis
            return np.array([side - a, side + a]), None
        k = int(np.argmax(self.face_normals @ d))
        index = self.faces[k]
        return self.vertices[index[index >= 0]], self.face_normals[k]


def _cross(p: Any, q: Any) -> np.ndarray:
    """``p x q`` of two 3-vectors (without :func:`numpy.cross`'s broadcasting overhead)."""
    return np.array(
        [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]
    )


def _plane_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit ``u, v`` with ``(u, v, n)`` right-handed."""
    u = _cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    return u, _cross(n, u)


Vertex = tuple[np.ndarray, np.ndarray, np.ndarray]  # (a - b, a, b)


def _minkowski(a: Core, b: Core, d: np.ndarray) -> Vertex:
    pa, pb = a.support(d), b.support(-d)
    return pa - pb, pa, pb


def gjk(
    a: Core, b: Core, limit: float = np.inf
) -> tuple[float, np.ndarray, np.ndarray, list[Vertex]]:
    """Distance of two cores and their closest points ``(dist, p_a, p_b, simplex)``;
    ``dist = 0`` when they touch or overlap, with the last simplex (for :func:`epa`). Stops
    early with ``dist = inf`` once a support plane separates them by more than ``limit``."""
    scale = a.size + b.size
    v = a.center - b.center
    simplex: list[Vertex] = []
    pa, pb = a.center, b.center
    for _ in range(MAX_ITERATIONS):
        vv = float(v @ v)
        if vv <= (RELATIVE_TOLERANCE * scale) ** 2:
            return 0.0, pa, pb, simplex
        w = _minkowski(a, b, -v)
        vw = float(v @ w[0])
        if vw > limit * np.sqrt(vv):  # the plane normal to v through w separates by more
            return np.inf, pa, pb, simplex
        if vv - vw <= GJK_TOLERANCE * scale * np.sqrt(vv) + 8 * _EPS * scale * scale:
            break  # no support point gets closer (beyond rounding): v is the closest point
        if any(np.array_equal(w[0], s[0]) for s in simplex):
            break  # a repeated support point: rounding keeps v from reaching the test
        simplex.append(w)
        v, simplex, pa, pb = _closest_on_simplex(simplex)
        if len(simplex) == 4:
            return 0.0, pa, pb, simplex
    return float(np.linalg.norm(v)), pa, pb, simplex


def _closest_on_simplex(
    simplex: list[Vertex],
) -> tuple[np.ndarray, list[Vertex], np.ndarray, np.ndarray]:
    """The point of the simplex nearest the origin, the smallest sub-simplex holding it and
    the matching points of the two cores (barycentric weights; Ericson §5.1)."""
    pts = [s[0] for s in simplex]
    if len(simplex) == 4 and _contains_origin(pts):
        return np.zeros(3), simplex, *_mix(simplex, [0.25] * 4)
    candidates: list[tuple[float, list[int], list[float]]] = []
    if len(simplex) == 4:
        for skip in range(4):
            idx = [i for i in range(4) if i != skip]
            w, used = _triangle(*(pts[i] for i in idx))
            candidates.append(_candidate(pts, [idx[i] for i in used], w))
    elif len(simplex) == 3:
        w, used = _triangle(*pts)
        candidates.append(_candidate(pts, used, w))
    elif len(simplex) == 2:
        w, used = _segment(pts[0], pts[1])
        candidates.append(_candidate(pts, used, w))
    else:
        candidates.append((float(pts[0] @ pts[0]), [0], [1.0]))
    _, used, weights = min(candidates, key=lambda c: c[0])
    sub = [simplex[i] for i in used]
    point = sum(wt * s[0] for wt, s in zip(weights, sub, strict=True))
    return np.asarray(point), sub, *_mix(sub, weights)


def _candidate(
    pts: list[np.ndarray], used: list[int], weights: list[float]
) -> tuple[float, list[int], list[float]]:
    p = sum(w * pts[i] for w, i in zip(weights, used, strict=True))
    return float(np.asarray(p) @ p), used, weights


def _mix(simplex: list[Vertex], weights: list[float]) -> tuple[np.ndarray, np.ndarray]:
    pa = sum(w * s[1] for w, s in zip(weights, simplex, strict=True))
    pb = sum(w * s[2] for w, s in zip(weights, simplex, strict=True))
    return np.asarray(pa, dtype=float), np.asarray(pb, dtype=float)


def _segment(p: np.ndarray, q: np.ndarray) -> tuple[list[float], list[int]]:
    """Weights of the point of segment ``pq`` nearest the origin and the vertices used."""
    e = q - p
    ee = float(e @ e)
    t = -float(p @ e) / ee if ee > 0 else 0.0
    if t <= 0.0:
        return [1.0], [0]
    if t >= 1.0:
        return [1.0], [1]
    return [1.0 - t, t], [0, 1]


def _triangle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[list[float], list[int]]:
    """Weights of the point of triangle ``abc`` nearest the origin (Ericson §5.1.5)."""
    ab, ac, ap = b - a, c - a, -a
    d1, d2 = float(ab @ ap), float(ac @ ap)
    if d1 <= 0 and d2 <= 0:
        return [1.0], [0]
    bp = -b
    d3, d4 = float(ab @ bp), float(ac @ bp)
    if d3 >= 0 and d4 <= d3:
        return [1.0], [1]
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        t = d1 / (d1 - d3)
        return [1.0 - t, t], [0, 1]
    cp = -c
    d5, d6 = float(ab @ cp), float(ac @ cp)
    if d6 >= 0 and d5 <= d6:
        return [1.0], [2]
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        t = d2 / (d2 - d6)
        return [1.0 - t, t], [0, 2]
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return [1.0 - t, t], [1, 2]
    den = va + vb + vc
    if den <= 0:  # degenerate (flat) triangle: its best edge
        best = min(_edge_params(a, b, c), key=lambda e: _dist2([a, b, c], e[0], [1 - e[1], e[1]]))
        return [1.0 - best[1], best[1]], best[0]
    v, w = vb / den, vc / den
    return [1.0 - v - w, v, w], [0, 1, 2]


def _edge_params(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> list[tuple[list[int], float]]:
    out = []
    for i, j in ((0, 1), (0, 2), (1, 2)):
        p, q = (a, b, c)[i], (a, b, c)[j]
        e = q - p
        ee = float(e @ e)
        t = min(1.0, max(0.0, -float(p @ e) / ee)) if ee > 0 else 0.0
        out.append(([i, j], t))
    return out


def _dist2(pts: list[np.ndarray], used: list[int], weights: list[float]) -> float:
    p = sum(w * pts[i] for w, i in zip(weights, used, strict=True))
    return float(np.asarray(p) @ p)


def _contains_origin(pts: list[np.ndarray]) -> bool:
    """Whether the tetrahedron holds the origin (each face's plane has it on the inside)."""
    for skip in range(4):
        i, j, k = (m for m in range(4) if m != skip)
        n = _cross(pts[j] - pts[i], pts[k] - pts[i])
        side_other = float(n @ (pts[skip] - pts[i]))
        side_origin = float(n @ (-pts[i]))
        if side_other * side_origin < 0:
            return False
    return True


def epa(
    a: Core, b: Core, simplex: list[Vertex]
) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Least penetration of two touching or overlapping cores: ``(depth, n, p_a, p_b)``
    with ``n`` the outward normal of ``M`` there (``A`` must move along ``-n``)."""
    scale = a.size + b.size
    tol = RELATIVE_TOLERANCE * scale
    verts = _tetrahedron(a, b, list(simplex), tol)
    inside = sum(v[0] for v in verts) / 4.0
    faces: list[tuple[int, int, int]] = []
    for skip in range(4):
        i, j, k = (m for m in range(4) if m != skip)
        n = _cross(verts[j][0] - verts[i][0], verts[k][0] - verts[i][0])
        faces.append((i, j, k) if n @ (verts[i][0] - inside) > 0 else (i, k, j))
    best: tuple[float, np.ndarray, tuple[int, int, int]] | None = None
    for _ in range(MAX_ITERATIONS):
        planes = [_plane(verts, f) for f in faces]
        k = min(range(len(faces)), key=lambda m: planes[m][0])
        dist, n = planes[k]
        best = (dist, n, faces[k])
        w = _minkowski(a, b, n)
        if float(n @ w[0]) - dist <= tol:
            break
        verts.append(w)
        new = len(verts) - 1
        visible = [
            f for f, (_, nf) in zip(faces, planes, strict=True) if nf @ (w[0] - verts[f[0]][0]) > 0
        ]
        edges: dict[tuple[int, int], int] = {}
        for f in visible:
            for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
                if (e[1], e[0]) in edges:
                    del edges[(e[1], e[0])]
                else:
                    edges[e] = 1
        faces = [f for f in faces if f not in visible] + [(i, j, new) for i, j in edges]
    assert best is not None
    dist, n, f = best
    tri = [verts[i] for i in f]
    weights = _barycentric(tri[0][0], tri[1][0], tri[2][0], dist * n)
    pa, pb = _mix(tri, weights)
    return max(dist, 0.0), n, pa, pb


def _plane(verts: list[Vertex], f: tuple[int, int, int]) -> tuple[float, np.ndarray]:
    p, q, r = (verts[i][0] for i in f)
    n = _cross(q - p, r - p)
    size = float(np.linalg.norm(n))
    if size == 0.0:
        return np.inf, np.array([0.0, 0.0, 1.0])
    n = n / size
    return float(n @ p), n


def _barycentric(p: np.ndarray, q: np.ndarray, r: np.ndarray, x: np.ndarray) -> list[float]:
    e0, e1, e2 = q - p, r - p, x - p
    d00, d01, d11 = e0 @ e0, e0 @ e1, e1 @ e1
    d20, d21 = e2 @ e0, e2 @ e1
    den = d00 * d11 - d01 * d01
    if den <= 0:
        return [1.0, 0.0, 0.0]
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    return [1.0 - v - w, v, w]


def _tetrahedron(a: Core, b: Core, verts: list[Vertex], tol: float) -> list[Vertex]:
    """Grow GJK's last simplex to a tetrahedron of ``M`` with volume."""
    if not verts:
        verts = [_minkowski(a, b, np.array([1.0, 0.0, 0.0]))]
    axes = np.vstack([np.eye(3), -np.eye(3)])
    while len(verts) < 4:
        pts = [v[0] for v in verts]
        if len(verts) == 1:
            dirs = list(axes)
        elif len(verts) == 2:
            e = pts[1] - pts[0]
            u, v = (
                _plane_basis(e / np.linalg.norm(e)) if np.linalg.norm(e) > 0 else (axes[0], axes[1])
            )
            dirs = [u, -u, v, -v, u + v, -u - v]
        else:
            n = _cross(pts[1] - pts[0], pts[2] - pts[0])
            n = n / np.linalg.norm(n) if np.linalg.norm(n) > 0 else axes[2]
            dirs = [n, -n]
        best, gain = None, tol
        for d in dirs:
            w = _minkowski(a, b, d)
            g = _off(pts, w[0])
            if g > gain:
                best, gain = w, g
        if best is None:  # M is flat here: no volume to expand (never for a solid pair)
            best = _minkowski(a, b, axes[len(verts) % 3])
        verts.append(best)
    return verts


def _off(pts: list[np.ndarray], w: np.ndarray) -> float:
    """How far ``w`` lies from the affine hull of ``pts``."""
    if len(pts) == 1:
        return float(np.linalg.norm(w - pts[0]))
    if len(pts) == 2:
        e = pts[1] - pts[0]
        return float(np.linalg.norm(_cross(e, w - pts[0])) / max(np.linalg.norm(e), 1e-300))
    n = _cross(pts[1] - pts[0], pts[2] - pts[0])
    return float(abs(n @ (w - pts[0])) / max(np.linalg.norm(n), 1e-300))


def _segments(a: Core, b: Core) -> tuple[np.ndarray, np.ndarray]:
    """Closest points of two point or segment cores
    (:func:`~.spatial_collision_kernels.closest_segment_points`, Ericson §5.1.9)."""
    p1, d1 = a.center - a.half * a.axis, 2 * a.half * a.axis if a.kind == _SEGMENT else np.zeros(3)
    p2, d2 = b.center - b.half * b.axis, 2 * b.half * b.axis if b.kind == _SEGMENT else np.zeros(3)
    if a.kind == _POINT:
        p1 = a.center
    if b.kind == _POINT:
        p2 = b.center
    as_array = np.ascontiguousarray
    return closest_segment_points(
        as_array(p1, float), as_array(d1, float), as_array(p2, float), as_array(d2, float)
    )


@njit(cache=True)
def _dot3(a: np.ndarray, b: np.ndarray) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def closest_segment_points(
    pa0: np.ndarray, d1: np.ndarray, pb0: np.ndarray, d2: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Closest points of the segments ``p + s d`` (``s`` in [0, 1]; ``d = 0`` a point; all
    ``(3,)`` float arrays), Ericson, *Real-Time Collision Detection*, §5.1.9; the readable
    convex method and the compiled narrow phase both call it."""
    r = pa0 - pb0
    aa, ee, f = _dot3(d1, d1), _dot3(d2, d2), _dot3(d2, r)
    if aa <= 0 and ee <= 0:
        return pa0, pb0
    if aa <= 0:
        return pa0, pb0 + min(1.0, max(0.0, f / ee)) * d2
    c = _dot3(d1, r)
    if ee <= 0:
        return pa0 + min(1.0, max(0.0, -c / aa)) * d1, pb0
    bb = _dot3(d1, d2)
    den = aa * ee - bb * bb
    s = min(1.0, max(0.0, (bb * f - c * ee) / den)) if den > 1e-12 * aa * ee else 0.0
    t = (bb * s + f) / ee
    if t < 0:
        t, s = 0.0, min(1.0, max(0.0, -c / aa))
    elif t > 1:
        t, s = 1.0, min(1.0, max(0.0, (bb - c) / aa))
    return pa0 + s * d1, pb0 + t * d2


def closest_contact(
    a: Core, b: Core, limit: float = np.inf
) -> tuple[np.ndarray, float, np.ndarray, np.ndarray]:
    """The one deepest contact of two cores: normal into ``a``, core ``phi`` (without the
    radii; ``inf`` beyond ``limit``) and the core points ``p_a``, ``p_b``."""
    if a.kind in (_POINT, _SEGMENT) and b.kind in (_POINT, _SEGMENT):
        pa, pb = _segments(a, b)
        d = pa - pb
        dist = float(np.linalg.norm(d))
        if dist > 1e-12 * (a.size + b.size):
            return d / dist, dist, pa, pb
        n = _cross(a.axis, b.axis)
        if np.linalg.norm(n) < 1e-9:
            n = _cross(a.axis, [1.0, 0.0, 0.0] if abs(a.axis[0]) < 0.9 else [0.0, 1.0, 0.0])
        n = n / np.linalg.norm(n)
        return (n if n @ (a.center - b.center) >= 0 else -n), 0.0, pa, pb
    dist, pa, pb, simplex = gjk(a, b, limit)
    if dist == np.inf:
        return a.axis, dist, pa, pb
    if dist > 0.0:
        return (pa - pb) / dist, dist, pa, pb
    depth, n, pa, pb = epa(a, b, simplex)
    return -n, -depth, pa, pb


def convex_pair(a: Placed3, b: Placed3, reach: float) -> Rows:
    """Contacts of two placed convex shapes (module docstring); normals into ``a``."""
    ca, cb = Core(a), Core(b)
    bound = float(np.linalg.norm(a.center - b.center)) - a.shape.bounding_radius
    if bound - b.shape.bounding_radius >= reach:
        return []
    n, phi_core, pa, pb = closest_contact(ca, cb, reach + ca.radius + cb.radius)
    phi = phi_core - ca.radius - cb.radius
    if phi >= reach:
        return []
    exact = (0.5 * ((pa - ca.radius * n) + (pb + cb.radius * n)), n, phi)
    rows = _manifold(ca, cb, n, reach)
    scale = ca.size + cb.size
    if not rows or phi < min(r[2] for r in rows) - 1e-6 * scale:
        rows.append(exact)
    return dedupe_rows(reduce_manifold(rows))


def _manifold(a: Core, b: Core, n: np.ndarray, reach: float) -> Rows:
    """Clipped supporting features (module docstring); empty for point features."""
    fa, na = a.feature(-n)
    fb, nb = b.feature(n)
    if len(fa) == 1 or len(fb) == 1:
        return []
    radii = a.radius + b.radius
    if na is None and nb is None:  # two segments: their overlap when parallel
        return _parallel_segments(a, b, fa, fb, n, reach)
    # the reference polygon: the better aligned one, ties to a
    a_ref = nb is None or (na is not None and -(na @ n) >= (nb @ n) - 1e-9)
    ref, ref_n, inc = (fa, na, fb) if a_ref else (fb, nb, fa)
    assert ref_n is not None
    if abs(float(ref_n @ n)) < 1e-6:
        return []
    poly = [p for p in inc] if len(inc) > 2 else [inc[0], inc[1]]
    centroid = ref.mean(axis=0)
    for i in range(len(ref)):
        q0, q1 = ref[i], ref[(i + 1) % len(ref)]
        side = _cross(q1 - q0, n)
        size = float(np.linalg.norm(side))
        if size == 0.0:
            continue
        side = side / size
        if side @ (centroid - q0) > 0:
            side = -side
        poly = clip_polygon(poly, side, float(side @ q0))
        if not poly:
            return []
    rows: Rows = []
    q0 = ref[0]
    for p in poly:
        if a_ref:  # p on b: a's plane lies at p + phi n
            phi = float(ref_n @ (q0 - p)) / float(ref_n @ n)
            surf_b = p + b.radius * n
        else:  # p on a: b's plane lies at p - phi n
            phi = float(ref_n @ (p - q0)) / float(ref_n @ n)
            surf_b = p - phi * n + b.radius * n
        phi -= radii
        if phi < reach:
            rows.append((surf_b + 0.5 * phi * n, n, phi))
    return rows


def _parallel_segments(
    a: Core, b: Core, fa: np.ndarray, fb: np.ndarray, n: np.ndarray, reach: float
) -> Rows:
    """Two parallel segment features: the ends of their overlap (else nothing)."""
    da, db = fa[1] - fa[0], fb[1] - fb[0]
    la, lb = float(np.linalg.norm(da)), float(np.linalg.norm(db))
    if la == 0 or lb == 0 or abs(float(da @ db)) < (1 - 1e-6) * la * lb:
        return []
    u = da / la
    s = sorted(float(u @ (p - fa[0])) for p in fb)
    lo, hi = max(0.0, s[0]), min(la, s[1])
    if hi <= lo:
        return []
    rows: Rows = []
    for t in (lo, hi):
        pa = fa[0] + t * u
        pb = fb[0] + (float((pa - fb[0]) @ db) / (lb * lb)) * db
        phi = float(n @ (pa - pb)) - a.radius - b.radius
        if phi < reach:
            rows.append((pb + (b.radius + 0.5 * phi) * n, n, phi))
    return rows
