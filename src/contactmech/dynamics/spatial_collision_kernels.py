"""The narrow phase of :mod:`.spatial_collision` compiled: the exact pairs, written again as
kernels on plain arrays and tested against the readable functions row for row; every other
pair goes to the general convex kernel :func:`~.spatial_manifold_kernels.convex_pair_kernel`
(the readable :func:`~.spatial_convex.convex_pair` is its front: there is one GJK/EPA).

A placed shape is ``(kind, dims (3,), center (3,), R (3, 3))`` with ``kind`` one of
:data:`KIND_SPHERE` (``dims[0]`` the radius), :data:`KIND_BOX` (``dims`` the half sizes),
:data:`KIND_CAPSULE` and :data:`KIND_CYLINDER` (``dims = (radius, length, 0)``) or
:data:`KIND_MESH` (its vertices beside; :func:`~.spatial_convex_kernels.shape_code`). Rows go
to ``out (N, 7)`` as ``(point (3), normal (3), phi)`` from row ``k`` on; each kernel returns
the next free row. The algorithms, their tie-breaking and their constants are those of the
readable module (its docstring: shape–plane support points, closest points of balls and
boxes, box–box separating axes after Gottschalk, Lin and Manocha 1996 with Sutherland–Hodgman
face clipping) and of :func:`~.spatial_manifold.reduce_manifold` /
:func:`~.spatial_manifold.dedupe_rows`; ``tests/dynamics/test_spatial_kernels.py`` compares
them on random placements.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.dynamics.spatial_collision import EDGE_PREFERENCE, RIM_POINTS
from contactmech.dynamics.spatial_convex_kernels import (
    KIND_BOX,
    KIND_CAPSULE,
    KIND_CYLINDER,
    KIND_MESH,
    KIND_OTHER,
    KIND_SPHERE,
    _cross,
    _dot,
    _norm,
)
from contactmech.dynamics.spatial_manifold_kernels import _clip, _emit, _row

__all__ = [
    "KIND_BOX",
    "KIND_CAPSULE",
    "KIND_CYLINDER",
    "KIND_MESH",
    "KIND_OTHER",
    "KIND_SPHERE",
    "boxes_apart_kernel",
    "mesh_plane_kernel",
    "pair_kernel",
    "shape_plane_kernel",
]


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
def mesh_plane_kernel(
    vertices: np.ndarray,
    c: np.ndarray,
    R: np.ndarray,
    point: np.ndarray,
    normal: np.ndarray,
    reach: float,
    out: np.ndarray,
    k: int,
) -> int:
    """Rows of a convex mesh (body-frame ``vertices (V, 3)``) with the half-space below the
    plane: its vertices with ``phi < reach``, as :func:`~.spatial_collision.shape_plane`."""
    rows = np.empty((vertices.shape[0], 7))
    m = 0
    for i in range(vertices.shape[0]):
        x = vertices[i]
        v = np.empty(3)
        for d in range(3):
            v[d] = c[d] + (R[d, 0] * x[0] + R[d, 1] * x[1] + R[d, 2] * x[2])
        phi = _dot(normal, v - point)
        if phi < reach:
            m = _row(rows, m, v, normal, phi)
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
    :data:`~.spatial_collision.PAIRS` (sphere and box); ``-1`` for any other pair, which
    the caller hands to :func:`~.spatial_manifold_kernels.convex_pair_kernel`."""
    if kind_a == KIND_SPHERE and kind_b == KIND_SPHERE:
        return _sphere_sphere(dims_a[0], ca, dims_b[0], cb, reach, out, k)
    if kind_a == KIND_SPHERE and kind_b == KIND_BOX:
        return _sphere_box(dims_a[0], ca, dims_b, cb, Rb, reach, 1.0, out, k)
    if kind_a == KIND_BOX and kind_b == KIND_SPHERE:
        return _sphere_box(dims_b[0], cb, dims_a, ca, Ra, reach, -1.0, out, k)
    if kind_a == KIND_BOX and kind_b == KIND_BOX:
        return _box_box(ca, Ra, dims_a, cb, Rb, dims_b, reach, out, k)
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
    distance): a pair GJK/EPA need not see."""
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
