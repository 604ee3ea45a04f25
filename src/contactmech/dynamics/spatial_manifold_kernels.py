"""Compiled contact patches: the Sutherland–Hodgman clip and the reduction of a patch to a
manifold of at most four points, as :func:`~.spatial_manifold.clip_polygon`,
:func:`~.spatial_manifold.reduce_manifold` and :func:`~.spatial_manifold.dedupe_rows` do on
lists (``tests/dynamics/test_spatial_kernels.py`` compares the narrow phases built on them
row for row), and the manifold of two convex cores: their supporting features along the
GJK/EPA normal of :mod:`.spatial_convex_kernels`, clipped (:func:`convex_pair_kernel`; the
method is stated in :mod:`.spatial_convex`, whose :func:`~.spatial_convex.convex_pair` is its
Python front).

Rows are ``(point (3), normal (3), phi)`` in ``(N, 7)`` arrays. numba caches a kernel by its
own file: after editing this module, clear ``__pycache__/*.nbi`` of its callers
(:mod:`.spatial_collision_kernels`, :mod:`.spatial_kernels`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.dynamics.spatial_convex_kernels import (
    CAP_ALIGNMENT,
    CAP_POINTS,
    CORE_CYLINDER,
    CORE_POINT,
    CORE_SEGMENT,
    Core,
    _cross,
    _dot,
    _norm,
    closest_contact_kernel,
)

__all__ = ["convex_pair_kernel"]


@njit(cache=True)
def _in_plane(points: np.ndarray, m: int, normal: np.ndarray) -> np.ndarray:
    """Coordinates ``(m, 2)`` of the first ``m`` points in the plane of ``normal``."""
    u = _cross(normal, np.array([1.0, 0.0, 0.0]))
    if _norm(u) < 0.5:
        u = _cross(normal, np.array([0.0, 1.0, 0.0]))
    u = u / _norm(u)
    v = _cross(normal, u)
    xy = np.empty((m, 2))
    for i in range(m):
        xy[i, 0] = _dot(points[i], u)
        xy[i, 1] = _dot(points[i], v)
    return xy


@njit(cache=True)
def _cross2(p0: float, p1: float, q0: float, q1: float) -> float:
    return p0 * q1 - p1 * q0


@njit(cache=True)
def _shoelace4(xy: np.ndarray, idx: np.ndarray) -> float:
    total = 0.0
    for k in range(4):
        p, q = idx[k], idx[(k + 1) % 4]
        total = total + _cross2(xy[p, 0], xy[p, 1], xy[q, 0], xy[q, 1])
    return 0.5 * total


@njit(cache=True)
def _first_at_least(values: np.ndarray, level: float) -> int:
    for i in range(values.shape[0]):
        if values[i] >= level:
            return i
    return 0


@njit(cache=True)
def _reduce(rows: np.ndarray, m: int) -> np.ndarray:
    """Indices of at most four of the first ``m`` rows (``(m, 7)``), in the order of
    :func:`~.spatial_manifold.reduce_manifold`."""
    if m <= 4:
        return np.arange(m)
    pts = rows[:m, :3]
    phi = rows[:m, 6]
    size = 0.0
    for d in range(3):
        size = max(size, pts[:, d].max() - pts[:, d].min())
    chosen = np.full(4, -1)
    low = phi.min() + 1e-12 * max(size, 1e-300)
    for i in range(m):
        if phi[i] <= low:
            chosen[0] = i
            break
    dist = np.empty(m)
    for i in range(m):
        dist[i] = _norm(pts[i] - pts[chosen[0]])
    chosen[1] = _first_at_least(dist, dist.max() * (1 - 1e-9))
    n = rows[chosen[0], 3:6].copy()
    xy = _in_plane(pts, m, n)
    a, b = chosen[0], chosen[1]
    bx, by = xy[b, 0] - xy[a, 0], xy[b, 1] - xy[a, 1]
    area = np.empty(m)
    for i in range(m):
        area[i] = 0.5 * abs(_cross2(bx, by, xy[i, 0] - xy[a, 0], xy[i, 1] - xy[a, 1]))
    count = 2
    for _ in range(2):
        for c in range(count):
            area[chosen[c]] = -1.0
        if area.max() <= 1e-300:
            break
        chosen[count] = _first_at_least(area, area.max() * (1 - 1e-9))
        count += 1
        if count == 3:
            c = chosen[2]
            tri = 0.5 * abs(_cross2(bx, by, xy[c, 0] - xy[a, 0], xy[c, 1] - xy[a, 1]))
            quad = np.empty(4, dtype=np.int64)
            for i in range(m):
                best = 0.0
                for order in range(3):
                    quad[0] = a
                    if order == 0:
                        quad[1], quad[2], quad[3] = b, c, i
                    elif order == 1:
                        quad[1], quad[2], quad[3] = b, i, c
                    else:
                        quad[1], quad[2], quad[3] = i, b, c
                    best = max(best, abs(_shoelace4(xy, quad)))
                area[i] = max(tri, best)
                if area[i] <= tri * (1 + 1e-9):
                    area[i] = 0.0
    return chosen[:count].copy()


@njit(cache=True)
def _emit(rows: np.ndarray, m: int, out: np.ndarray, k: int) -> int:
    """Reduce the first ``m`` rows to a manifold, drop repeated points, write them at ``k``."""
    start = k
    for i in _reduce(rows, m):
        p = rows[i, :3]
        scale = 1e-12 * (1.0 + np.abs(p).max())
        fresh = True
        for s in range(start, k):
            if np.abs(p - out[s, :3]).max() <= scale:
                fresh = False
                break
        if fresh:
            out[k] = rows[i]
            k += 1
    return k


@njit(cache=True)
def _row(rows: np.ndarray, m: int, p: np.ndarray, n: np.ndarray, phi: float) -> int:
    rows[m, :3] = p
    rows[m, 3:6] = n
    rows[m, 6] = phi
    return m + 1


@njit(cache=True)
def _clip(poly: np.ndarray, m: int, n: np.ndarray, offset: float) -> tuple[np.ndarray, int]:
    """Sutherland–Hodgman as :func:`~.spatial_manifold.clip_polygon` (first ``m`` points)."""
    d = np.empty(m)
    for i in range(m):
        d[i] = _dot(poly[i], n) - offset
    if d.max() <= 0:
        return poly, m
    if d.min() > 0:
        return poly, 0
    out = np.empty((2 * m + 1, 3))
    count = 0
    for i in range(m if m > 2 else 1):
        j = (i + 1) % m
        dp, dq = d[i], d[j]
        if dp <= 0:
            out[count] = poly[i]
            count += 1
        if (dp < 0 < dq) or (dq < 0 < dp):
            out[count] = poly[i] + (poly[j] - poly[i]) * (dp / (dp - dq))
            count += 1
    if m == 2 and d[1] <= 0:
        out[count] = poly[1]
        count += 1
    return out, count


@njit(cache=True)
def _feature(core: Core, d: np.ndarray) -> tuple[np.ndarray, bool, np.ndarray]:
    """The supporting feature along ``d``: points ``(m, 3)`` (a polygon in order, a segment
    or one point), whether it is a polygon, and the polygon's outward normal."""
    kind, c, R, half, rho = core[0], core[1], core[2], core[3], core[4]
    axis = R[:, 2].copy()
    if kind == CORE_POINT:
        return c.copy().reshape(1, 3), False, axis
    if kind == CORE_SEGMENT:
        return np.vstack((c - half * axis, c + half * axis)).reshape(2, 3), False, axis
    if kind == CORE_CYLINDER:
        along = _dot(axis, d)
        if abs(along) >= CAP_ALIGNMENT:
            n = axis if along > 0 else -axis
            e = c + half * n
            rim = np.empty((CAP_POINTS, 3))
            for i in range(CAP_POINTS):
                t = 2.0 * np.pi * i / CAP_POINTS
                rim[i] = e + rho * (math.cos(t) * R[:, 0] + math.sin(t) * R[:, 1])
            return rim, True, n
        radial = d - along * axis
        side = c + rho * radial / _norm(radial)
        return np.vstack((side - half * axis, side + half * axis)).reshape(2, 3), False, axis
    verts, normals, faces = core[7], core[8], core[9]
    k, top = 0, -np.inf
    for f in range(normals.shape[0]):
        s = _dot(normals[f], d)
        if s > top:
            k, top = f, s
    m = 0
    while m < faces.shape[1] and faces[k, m] >= 0:
        m += 1
    pts = np.empty((m, 3))
    for i in range(m):
        pts[i] = verts[faces[k, i]]
    return pts, True, normals[k].copy()


@njit(cache=True)
def _parallel_segments(
    ra: float, rb: float, fa: np.ndarray, fb: np.ndarray, n: np.ndarray, reach: float
) -> tuple[np.ndarray, int]:
    """Two parallel segment features: the ends of their overlap (else nothing)."""
    rows = np.empty((3, 7))
    da, db = fa[1] - fa[0], fb[1] - fb[0]
    la, lb = _norm(da), _norm(db)
    if la == 0 or lb == 0 or abs(_dot(da, db)) < (1 - 1e-6) * la * lb:
        return rows, 0
    u = da / la
    s0, s1 = _dot(u, fb[0] - fa[0]), _dot(u, fb[1] - fa[0])
    lo, hi = max(0.0, min(s0, s1)), min(la, max(s0, s1))
    if hi <= lo:
        return rows, 0
    m = 0
    for t in (lo, hi):
        pa = fa[0] + t * u
        pb = fb[0] + (_dot(pa - fb[0], db) / (lb * lb)) * db
        phi = _dot(n, pa - pb) - ra - rb
        if phi < reach:
            m = _row(rows, m, pb + (rb + 0.5 * phi) * n, n, phi)
    return rows, m


@njit(cache=True)
def _manifold(a: Core, b: Core, n: np.ndarray, reach: float) -> tuple[np.ndarray, int]:
    """Clipped supporting features (:mod:`.spatial_convex`); no rows for point features.
    The buffer has a spare row for the exact contact."""
    fa, poly_a, na = _feature(a, -n)
    fb, poly_b, nb = _feature(b, n)
    if fa.shape[0] == 1 or fb.shape[0] == 1:
        return np.empty((1, 7)), 0
    ra, rb = a[5], b[5]
    if not poly_a and not poly_b:  # two segments: their overlap when parallel
        return _parallel_segments(ra, rb, fa, fb, n, reach)
    # the reference polygon: the better aligned one, ties to a
    a_ref = not poly_b or (poly_a and -_dot(na, n) >= _dot(nb, n) - 1e-9)
    ref, ref_n, inc = (fa, na, fb) if a_ref else (fb, nb, fa)
    if abs(_dot(ref_n, n)) < 1e-6:
        return np.empty((1, 7)), 0
    poly, m = inc.copy(), inc.shape[0]
    centroid = np.zeros(3)
    for i in range(ref.shape[0]):
        centroid = centroid + ref[i]
    centroid = centroid / ref.shape[0]
    for i in range(ref.shape[0]):
        q0, q1 = ref[i], ref[(i + 1) % ref.shape[0]]
        side = _cross(q1 - q0, n)
        size = _norm(side)
        if size == 0.0:
            continue
        side = side / size
        if _dot(side, centroid - q0) > 0:
            side = -side
        poly, m = _clip(poly, m, side, _dot(side, q0))
        if m == 0:
            return np.empty((1, 7)), 0
    rows = np.empty((m + 1, 7))
    count = 0
    q0 = ref[0]
    along = _dot(ref_n, n)
    for i in range(m):
        p = poly[i]
        if a_ref:  # p on b: a's plane lies at p + phi n
            phi = _dot(ref_n, q0 - p) / along
            surf_b = p + rb * n
        else:  # p on a: b's plane lies at p - phi n
            phi = _dot(ref_n, p - q0) / along
            surf_b = p - phi * n + rb * n
        phi -= ra + rb
        if phi < reach:
            count = _row(rows, count, surf_b + 0.5 * phi * n, n, phi)
    return rows, count


@njit(cache=True)
def convex_pair_kernel(a: Core, b: Core, reach: float, out: np.ndarray, k: int) -> int:
    """Rows of two cores (normals into ``a``) from row ``k`` of ``out (N, 7)``; returns the
    next free row: the clipped manifold, with the exact GJK/EPA contact when it is deeper
    than every clipped point, reduced to at most four (:mod:`.spatial_convex`)."""
    if _norm(a[1] - b[1]) - a[6] - b[6] >= reach:
        return k
    ra, rb = a[5], b[5]
    n, phi_core, pa, pb = closest_contact_kernel(a, b, reach + ra + rb)
    phi = phi_core - ra - rb
    if phi >= reach:
        return k
    rows, m = _manifold(a, b, n, reach)
    if m == 0 or phi < rows[:m, 6].min() - 1e-6 * (a[6] + b[6]):
        m = _row(rows, m, 0.5 * ((pa - ra * n) + (pb + rb * n)), n, phi)
    return _emit(rows, m, out, k)
