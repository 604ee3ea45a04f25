"""The narrow phase of :mod:`.spatial_collision` compiled: the exact pairs, written again as
kernels on plain arrays and tested against the readable functions row for row.

A placed shape is ``(kind, dims (3,), center (3,), R (3, 3))`` with ``kind`` one of
:data:`KIND_SPHERE` (``dims[0]`` the radius), :data:`KIND_BOX` (``dims`` the half sizes),
:data:`KIND_CAPSULE` and :data:`KIND_CYLINDER` (``dims = (radius, length, 0)``). Rows go to
``out (N, 7)`` as ``(point (3), normal (3), phi)`` from row ``k`` on; each kernel returns the
next free row. The algorithms, their tie-breaking and their constants are those of the
readable module (its docstring: shape–plane support points, closest points of balls and
boxes, box–box separating axes after Gottschalk, Lin and Manocha 1996 with Sutherland–Hodgman
face clipping; capsules with balls and capsules by the closest points of their segments, as
:func:`~.spatial_convex.convex_pair` meets them) and of :func:`~.spatial_manifold.reduce_manifold` /
:func:`~.spatial_manifold.dedupe_rows`; ``tests/dynamics/test_spatial_kernels.py`` compares
them on random placements.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.dynamics.spatial_collision import EDGE_PREFERENCE, RIM_POINTS
from contactmech.dynamics.spatial_convex import closest_segment_points

__all__ = [
    "KIND_BOX",
    "KIND_CAPSULE",
    "KIND_CYLINDER",
    "KIND_OTHER",
    "KIND_SPHERE",
    "boxes_apart_kernel",
    "pair_kernel",
    "shape_plane_kernel",
]

KIND_SPHERE = 0
KIND_BOX = 1
KIND_CAPSULE = 2
KIND_CYLINDER = 3
#: Meshes and compounds: the readable narrow phase only.
KIND_OTHER = 4


@njit(cache=True)
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def _norm(a: np.ndarray) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@njit(cache=True)
def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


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
def shape_plane_kernel(
    kind: int,
    dims: np.ndarray,
    c: np.ndarray,
    R: np.ndarray,
    point: np.ndarray,
    normal: np.ndarray,
    reach: float,
    out: np.ndarray,
    k: int,
) -> int:
    """Rows of a placed shape with the half-space below the plane (``normal`` outward), as
    :func:`~.spatial_collision.shape_plane`."""
    rows = np.empty((2 * (RIM_POINTS + 1), 7))
    m = 0
    if kind == KIND_SPHERE:
        phi = _dot(normal, c - point) - dims[0]
        if phi < reach:
            m = _row(rows, m, c - dims[0] * normal, normal, phi)
    elif kind == KIND_BOX:
        rows = np.empty((8, 7))
        for sx in (-1.0, 1.0):
            for sy in (-1.0, 1.0):
                for sz in (-1.0, 1.0):
                    lx, ly, lz = sx * dims[0], sy * dims[1], sz * dims[2]
                    v = np.empty(3)
                    for d in range(3):
                        v[d] = lx * R[d, 0] + ly * R[d, 1] + lz * R[d, 2]
                    v = c + v
                    phi = _dot(normal, v - point)
                    if phi < reach:
                        m = _row(rows, m, v, normal, phi)
    elif kind == KIND_CAPSULE:
        a = R[:, 2] * (0.5 * dims[1])
        for sign in (-1.0, 1.0):
            e = c - a if sign < 0 else c + a
            phi = _dot(normal, e - point) - dims[0]
            if phi < reach:
                m = _row(rows, m, e - dims[0] * normal, normal, phi)
    elif kind == KIND_CYLINDER:
        a = R[:, 2].copy()
        radial = -(normal - _dot(normal, a) * a)
        size = _norm(radial)
        for sign in (-1.0, 1.0):
            e = c - 0.5 * dims[1] * a if sign < 0 else c + 0.5 * dims[1] * a
            for j in range(RIM_POINTS + 1):
                if j < RIM_POINTS:
                    t = 2.0 * np.pi * j / RIM_POINTS
                    p = e + dims[0] * (np.cos(t) * R[:, 0] + np.sin(t) * R[:, 1])
                elif size > 1e-9:
                    p = e + dims[0] * radial / size
                else:
                    continue
                phi = _dot(normal, p - point)
                if phi < reach:
                    m = _row(rows, m, p, normal, phi)
    return _emit(rows, m, out, k)


@njit(cache=True)
def _sphere_sphere(
    ra: float, ca: np.ndarray, rb: float, cb: np.ndarray, reach: float, out: np.ndarray, k: int
) -> int:
    d = ca - cb
    dist = _norm(d)
    phi = dist - ra - rb
    if phi >= reach:
        return k
    n = d / dist if dist > 0 else np.array([0.0, 0.0, 1.0])
    out[k, :3] = cb + rb * n
    out[k, 3:6] = n
    out[k, 6] = phi
    return k + 1


@njit(cache=True)
def _sphere_box(
    r: float,
    ca: np.ndarray,
    half: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    reach: float,
    flip: float,
    out: np.ndarray,
    k: int,
) -> int:
    """A ball and a box (normal into the ball, times ``flip``)."""
    local = Rb.T @ (ca - cb)
    closest = np.minimum(np.maximum(local, -half), half)
    d = local - closest
    dist = _norm(d)
    n_local = np.zeros(3)
    if dist > 0.0:
        n_local = d / dist
        phi = dist - r
    else:
        gaps = half - np.abs(local)
        i = int(np.argmin(gaps))
        n_local[i] = 1.0 if local[i] >= 0 else -1.0
        closest = local.copy()
        closest[i] = half[i] * n_local[i]
        phi = -gaps[i] - r
    if phi >= reach:
        return k
    out[k, :3] = cb + Rb @ closest
    out[k, 3:6] = flip * (Rb @ n_local)
    out[k, 6] = phi
    return k + 1


@njit(cache=True)
def _separation(
    u: np.ndarray, t: np.ndarray, Ra: np.ndarray, ha: np.ndarray, Rb: np.ndarray, hb: np.ndarray
) -> float:
    sa = 0.0
    sb = 0.0
    for i in range(3):
        sa += abs(u[0] * Ra[0, i] + u[1] * Ra[1, i] + u[2] * Ra[2, i]) * ha[i]
    for i in range(3):
        sb += abs(u[0] * Rb[0, i] + u[1] * Rb[1, i] + u[2] * Rb[2, i]) * hb[i]
    return abs(_dot(u, t)) - sa - sb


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
def _clip_faces(
    c_ref: np.ndarray,
    R_ref: np.ndarray,
    h_ref: np.ndarray,
    face: int,
    n_ref: np.ndarray,
    c_inc: np.ndarray,
    R_inc: np.ndarray,
    h_inc: np.ndarray,
    reach: float,
    flip: float,
    out: np.ndarray,
    k: int,
) -> int:
    """The incident face clipped to the reference face (``spatial_collision._clip_faces``);
    normals ``flip * n_ref``."""
    face_center = c_ref + n_ref * h_ref[face]
    dots = R_inc.T @ n_ref
    j = int(np.argmax(np.abs(dots)))
    sign = -1.0 if dots[j] > 0 else 1.0
    u, v = (1, 2) if j == 0 else ((0, 2) if j == 1 else (0, 1))
    center = c_inc + sign * h_inc[j] * R_inc[:, j]
    poly = np.empty((4, 3))
    signs = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0))
    for q in range(4):
        su, sv = signs[q]
        poly[q] = center + su * h_inc[u] * R_inc[:, u] + sv * h_inc[v] * R_inc[:, v]
    m = 4
    for axis in range(3):
        if axis == face:
            continue
        side = R_ref[:, axis].copy()
        for s in (1.0, -1.0):
            poly, m = _clip(poly, m, s * side, _dot(s * side, c_ref) + h_ref[axis])
            if m == 0:
                return k
    rows = np.empty((m, 7))
    count = 0
    for q in range(m):
        phi = _dot(n_ref, poly[q] - face_center)
        if phi < reach:
            count = _row(rows, count, poly[q], n_ref, phi)
    start = k
    k = _emit(rows, count, out, k)
    for r in range(start, k):
        out[r, 3:6] = flip * out[r, 3:6]
    return k


@njit(cache=True)
def _box_box(
    ca: np.ndarray,
    Ra: np.ndarray,
    ha: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    hb: np.ndarray,
    reach: float,
    out: np.ndarray,
    k: int,
) -> int:
    """Two boxes by separating axes (``spatial_collision.box_box``); normals into ``a``."""
    t = cb - ca
    scale = max(ha.max(), hb.max())
    seps = np.empty(6)
    for f in range(6):
        u = Ra[:, f].copy() if f < 3 else Rb[:, f - 3].copy()
        seps[f] = _separation(u, t, Ra, ha, Rb, hb)
    ka = int(np.argmax(seps[:3]))
    kb = 3 + int(np.argmax(seps[3:]))
    k_face = kb if seps[kb] > seps[ka] + 1e-9 * scale else ka
    face_sep = seps[k_face]
    edge_sep = -np.inf
    edge_i = edge_j = -1
    edge_axis = np.zeros(3)
    for i in range(3):
        for j in range(3):
            crossed = _cross(Ra[:, i].copy(), Rb[:, j].copy())
            size = _norm(crossed)
            if size < 1e-6:
                continue
            u = crossed / size
            sep = _separation(u, t, Ra, ha, Rb, hb)
            if sep > edge_sep:
                edge_sep, edge_i, edge_j, edge_axis = sep, i, j, u
    if face_sep >= reach:
        return k
    if edge_i >= 0 and edge_sep > face_sep + EDGE_PREFERENCE * abs(face_sep) + 1e-4 * scale:
        if edge_sep >= reach:
            return k
        return _edge_contact(ca, Ra, ha, cb, Rb, hb, t, edge_sep, edge_i, edge_j, edge_axis, out, k)
    if k_face < 3:
        axis = Ra[:, k_face].copy()
        n_ref = axis if _dot(axis, t) > 0 else -axis
        return _clip_faces(ca, Ra, ha, k_face, n_ref, cb, Rb, hb, reach, -1.0, out, k)
    axis = Rb[:, k_face - 3].copy()
    n_ref = axis if _dot(axis, t) < 0 else -axis
    return _clip_faces(cb, Rb, hb, k_face - 3, n_ref, ca, Ra, ha, reach, 1.0, out, k)


@njit(cache=True)
def _edge_contact(
    ca: np.ndarray,
    Ra: np.ndarray,
    ha: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    hb: np.ndarray,
    t: np.ndarray,
    sep: float,
    i: int,
    j: int,
    axis: np.ndarray,
    out: np.ndarray,
    k: int,
) -> int:
    """One contact at the closest points of the support edges (``_edge_contact``)."""
    if _dot(axis, t) < 0:
        axis = -axis
    la = np.sign(Ra.T @ axis) * ha
    lb = -np.sign(Rb.T @ axis) * hb
    la[i] = 0.0
    lb[j] = 0.0
    pa = ca + Ra @ la
    pb = cb + Rb @ lb
    da, db = Ra[:, i].copy(), Rb[:, j].copy()
    w = pa - pb
    aa, bb, cc, dd, ee = _dot(da, da), _dot(da, db), _dot(db, db), _dot(da, w), _dot(db, w)
    den = aa * cc - bb * bb
    s = (bb * ee - cc * dd) / den if den > 1e-12 else 0.0
    r = (aa * ee - bb * dd) / den if den > 1e-12 else 0.0
    s = min(max(s, -ha[i]), ha[i])
    r = min(max(r, -hb[j]), hb[j])
    out[k, :3] = 0.5 * ((pa + s * da) + (pb + r * db))
    out[k, 3:6] = -axis
    out[k, 6] = sep
    return k + 1


@njit(cache=True)
def _round_pair(
    kind_a: int,
    dims_a: np.ndarray,
    ca: np.ndarray,
    Ra: np.ndarray,
    kind_b: int,
    dims_b: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    reach: float,
    out: np.ndarray,
    k: int,
) -> int:
    """A sphere or capsule with a capsule, as ``spatial_convex.convex_pair`` meets two point
    or segment cores: the closest points of the cores, the overlap of parallel segments,
    the exact contact when it is deeper than both."""
    ra, rb = dims_a[0], dims_b[0]
    axis_a, axis_b = Ra[:, 2].copy(), Rb[:, 2].copy()
    half_a = 0.5 * dims_a[1] if kind_a == KIND_CAPSULE else 0.0
    half_b = 0.5 * dims_b[1] if kind_b == KIND_CAPSULE else 0.0
    size = ra + half_a + rb + half_b  # the bounding radii
    if _norm(ca - cb) - (ra + half_a) - (rb + half_b) >= reach:
        return k
    fa0, fb0 = ca - half_a * axis_a, cb - half_b * axis_b
    d1, d2 = 2 * half_a * axis_a, 2 * half_b * axis_b
    pa, pb = closest_segment_points(
        fa0 if kind_a == KIND_CAPSULE else ca, d1, fb0 if kind_b == KIND_CAPSULE else cb, d2
    )
    d = pa - pb
    dist = _norm(d)
    if dist > 1e-12 * size:
        n, phi_core = d / dist, dist
    else:
        n = _cross(axis_a, axis_b)
        if _norm(n) < 1e-9:
            other = np.array([1.0, 0.0, 0.0]) if abs(axis_a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
            n = _cross(axis_a, other)
        n = n / _norm(n)
        if _dot(n, ca - cb) < 0:
            n = -n
        phi_core = 0.0
    phi = phi_core - ra - rb
    if phi >= reach:
        return k
    rows = np.empty((3, 7))
    m = 0
    if kind_a == KIND_CAPSULE and kind_b == KIND_CAPSULE:  # parallel segments: their overlap
        fa1, fb1 = ca + half_a * axis_a, cb + half_b * axis_b
        da, db = fa1 - fa0, fb1 - fb0
        la, lb = _norm(da), _norm(db)
        if la != 0 and lb != 0 and abs(_dot(da, db)) >= (1 - 1e-6) * la * lb:
            u = da / la
            s0, s1 = _dot(u, fb0 - fa0), _dot(u, fb1 - fa0)
            lo, hi = max(0.0, min(s0, s1)), min(la, max(s0, s1))
            if hi > lo:
                for t in (lo, hi):
                    qa = fa0 + t * u
                    qb = fb0 + (_dot(qa - fb0, db) / (lb * lb)) * db
                    phi_t = _dot(n, qa - qb) - ra - rb
                    if phi_t < reach:
                        m = _row(rows, m, qb + (rb + 0.5 * phi_t) * n, n, phi_t)
    if m == 0 or phi < rows[:m, 6].min() - 1e-6 * size:
        m = _row(rows, m, 0.5 * ((pa - ra * n) + (pb + rb * n)), n, phi)
    return _emit(rows, m, out, k)


@njit(cache=True)
def pair_kernel(
    kind_a: int,
    dims_a: np.ndarray,
    ca: np.ndarray,
    Ra: np.ndarray,
    kind_b: int,
    dims_b: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    reach: float,
    out: np.ndarray,
    k: int,
) -> int:
    """Rows of two placed bodies (normals into ``a``) for the exact pairs of
    :data:`~.spatial_collision.PAIRS` (sphere and box) and the closed-form pairs of
    :func:`~.spatial_convex.convex_pair` (a sphere or capsule with a capsule); ``-1`` for any
    other pair, which the caller hands to the readable narrow phase."""
    if kind_a == KIND_SPHERE and kind_b == KIND_SPHERE:
        return _sphere_sphere(dims_a[0], ca, dims_b[0], cb, reach, out, k)
    if kind_a == KIND_SPHERE and kind_b == KIND_BOX:
        return _sphere_box(dims_a[0], ca, dims_b, cb, Rb, reach, 1.0, out, k)
    if kind_a == KIND_BOX and kind_b == KIND_SPHERE:
        return _sphere_box(dims_b[0], cb, dims_a, ca, Ra, reach, -1.0, out, k)
    if kind_a == KIND_BOX and kind_b == KIND_BOX:
        return _box_box(ca, Ra, dims_a, cb, Rb, dims_b, reach, out, k)
    if kind_a in (KIND_SPHERE, KIND_CAPSULE) and kind_b in (KIND_SPHERE, KIND_CAPSULE):
        return _round_pair(kind_a, dims_a, ca, Ra, kind_b, dims_b, cb, Rb, reach, out, k)
    return -1


@njit(cache=True)
def _half_extents(kind: int, dims: np.ndarray) -> np.ndarray:
    """The half sizes of the smallest box around a shape, in its frame."""
    if kind == KIND_SPHERE:
        return np.full(3, dims[0])
    if kind == KIND_BOX:
        return dims.copy()
    tip = 0.5 * dims[1] + (dims[0] if kind == KIND_CAPSULE else 0.0)
    return np.array([dims[0], dims[0], tip])


@njit(cache=True)
def boxes_apart_kernel(
    kind_a: int,
    dims_a: np.ndarray,
    ca: np.ndarray,
    Ra: np.ndarray,
    kind_b: int,
    dims_b: np.ndarray,
    cb: np.ndarray,
    Rb: np.ndarray,
    reach: float,
) -> bool:
    """Whether the boxes around two shapes (not meshes) are ``reach`` or more apart along one
    of their 15 separating axes (the box–box test). Each shape lies in its box, so the shapes
    are at least as far apart and have no contact row (every row's ``phi`` is at least their
    distance): a pair the readable GJK/EPA need not see."""
    ha, hb = _half_extents(kind_a, dims_a), _half_extents(kind_b, dims_b)
    t = cb - ca
    for f in range(6):
        u = Ra[:, f].copy() if f < 3 else Rb[:, f - 3].copy()
        if _separation(u, t, Ra, ha, Rb, hb) >= reach:
            return True
    for i in range(3):
        for j in range(3):
            crossed = _cross(Ra[:, i].copy(), Rb[:, j].copy())
            size = _norm(crossed)
            if size >= 1e-6 and _separation(crossed / size, t, Ra, ha, Rb, hb) >= reach:
                return True
    return False
