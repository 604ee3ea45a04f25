"""The stages of the spatial step compiled: body state, free velocity, detection, contact
rows, the island LCP's Delassus blocks and the integration, as kernels on packed arrays.

:func:`~.spatial_step.spatial_step` runs these when it is given a :class:`SpatialPack`
(``simulate(engine="auto")`` packs every scene in space, :func:`pack_spatial`); the
readable stages of :mod:`.spatial_step` stay the reference they
are tested against (``tests/dynamics/test_spatial_kernels.py``: the same poses to 1e-12 on
a stack, a dropped mug and a rolling ball). The equations are the reference's:

* :func:`state_kernel`: ``R`` of each quaternion (normalised first; Shoemake 1985) and the
  world inverse inertia ``R I^-1 R^T`` (zero for kinematic bodies);
* :func:`free_velocity_kernel`: ``v* = v + h (g + f / m)`` and Euler's equations by the
  implicit midpoint rule with Newton's method (:mod:`.euler_equations`: Hairer, Lubich and
  Wanner, *Geometric Numerical Integration*, §IV.2), which keeps a free body's energy and
  ``|L|``;
* :func:`detect_kernel`: bounding spheres pair the bodies, each body meets each static
  plane by its bounding sphere, and the pairs of :mod:`.spatial_collision_kernels` (every
  shape with a plane; spheres and boxes with each other) give the rows; every other pair of
  convex bodies (capsules, cylinders and meshes with anything) runs the compiled GJK/EPA of
  :mod:`.spatial_convex_kernels` and the clipping of :mod:`.spatial_manifold_kernels`
  unless the boxes around the two shapes are apart
  (:func:`~.spatial_collision_kernels.boxes_apart_kernel`); compounds and static solids are
  listed for the Python narrow phase (whose convex pairs call the same kernels), and the
  rows keep the reference's order (per body its statics, then the pairs ``i < j``). numba
  caches a kernel by its own file: after editing :mod:`.spatial_collision_kernels`,
  :mod:`.spatial_convex_kernels` or :mod:`.spatial_manifold_kernels`, a cached
  ``detect_kernel`` keeps the old narrow phase until this file changes too (or
  ``__pycache__/*.nbi`` is cleared);
* :func:`contact_rows_kernel`: the rows ``(u, r x u)`` of :func:`~.spatial_step.
  contact_rows`;
* :func:`pyramid_lcp_kernel`: the Delassus blocks ``J W J^T`` summed over the bodies two
  contacts share (never the dense product), laid out by
  :func:`~.lcp_layout.stewart_trinkle_layout` as the planar compiled step's
  :func:`~.island_kernels.assemble_kernel` and the readable :func:`~.velocity_lcp.
  friction_lcp` are;
* :func:`integrate_kernel`: ``x+ = x + h v+``, ``q+ = exp(h omega+ / 2) q`` renormalised, and
  the post-stabilisation's displacement (translation, then rotation by the exponential map).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from contactmech.dynamics.euler_equations import MAX_NEWTON_ITERATIONS
from contactmech.dynamics.lcp_layout import stewart_trinkle_layout
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialStatic
from contactmech.dynamics.spatial_collision_kernels import (
    KIND_MESH,
    KIND_OTHER,
    boxes_apart_kernel,
    mesh_plane_kernel,
    pair_kernel,
    shape_plane_kernel,
)
from contactmech.dynamics.spatial_convex_kernels import body_core_kernel, shape_code
from contactmech.dynamics.spatial_manifold_kernels import convex_pair_kernel

__all__ = [
    "SpatialPack",
    "contact_rows_kernel",
    "detect_kernel",
    "free_velocity_kernel",
    "integrate_kernel",
    "inverse_mass_kernel",
    "pack_spatial",
    "pyramid_lcp_kernel",
    "state_kernel",
]


@dataclass(frozen=True, eq=False)
class SpatialPack:
    """A scene's bodies and statics as arrays, built once (:func:`pack_spatial`).

    Per body: ``kind (B,)`` and ``dims (B, 3)`` (:func:`~.spatial_convex_kernels.
    shape_code`), ``radius (B,)`` (bounding sphere), ``kinematic (B,)``, ``mass (B,)``,
    ``inertia, inv_inertia (B, 3, 3)`` (body frame), ``force, torque (B, 3)``; the convex
    meshes' body-frame ``vertices (V, 3)``, ``face_normals (F, 3)`` and ``faces (F, M)``
    (vertex indices within the mesh, padded with ``-1``), body ``i``'s from row
    ``vertex_start[i]`` and ``face_start[i]`` to the next body's (``(B + 1,)``); per static:
    ``plane (S,)``
    (a plane, else a solid for the Python narrow phase), ``point, normal (S, 3)``; the pair
    materials ``mu, e (B, B + S)`` (body ``j`` in column ``j``, static ``s`` in ``B + s``;
    :func:`~.contact_law.combine_friction`, :func:`~.contact_law.combine_restitution`)."""

    kind: np.ndarray
    dims: np.ndarray
    radius: np.ndarray
    kinematic: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    inv_inertia: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    plane: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    mu: np.ndarray
    e: np.ndarray
    vertices: np.ndarray
    face_normals: np.ndarray
    faces: np.ndarray
    vertex_start: np.ndarray
    face_start: np.ndarray


def pack_spatial(bodies: Sequence[SpatialBody], statics: Sequence[SpatialStatic]) -> SpatialPack:
    """The :class:`SpatialPack` of a scene (compounds are :data:`~.spatial_convex_kernels.
    KIND_OTHER`: their pieces run the Python narrow phase)."""
    n, s = len(bodies), len(statics)
    codes = [shape_code(b.shape) for b in bodies]
    dims = np.array([d for _, d in codes], dtype=float).reshape(n, 3)
    meshes = [b.shape if k == KIND_MESH else None for b, (k, _) in zip(bodies, codes, strict=True)]
    width = max([4] + [m.faces.shape[1] for m in meshes if m is not None])
    faces = [np.full((0, width), -1, dtype=np.int64)]
    for m in meshes:
        if m is not None:
            block = np.full((len(m.faces), width), -1, dtype=np.int64)
            block[:, : m.faces.shape[1]] = m.faces
            faces.append(block)
    counts = np.array([[0, 0] if m is None else [len(m.vertices), len(m.faces)] for m in meshes])
    starts = np.zeros((n + 1, 2), dtype=np.int64)
    starts[1:] = np.cumsum(counts.reshape(n, 2), axis=0)
    # combine_friction and combine_restitution of every pair, as arrays
    others: list[SpatialBody | SpatialStatic] = [*bodies, *statics]
    mu_a = np.array([b.mu for b in bodies], dtype=float)[:, None]
    mu_o = np.array([o.mu for o in others], dtype=float)[None, :]
    mu = np.where(mu_a == mu_o, mu_a, np.sqrt(mu_a * mu_o))
    e_a = np.array([b.restitution for b in bodies], dtype=float)[:, None]
    e = np.maximum(e_a, np.array([o.restitution for o in others], dtype=float)[None, :])
    kin = np.array([b.kinematic for b in bodies], dtype=np.bool_)
    return SpatialPack(
        kind=np.array([k for k, _ in codes], dtype=np.int64),
        dims=dims,
        radius=np.array([b.shape.bounding_radius for b in bodies], dtype=float),
        kinematic=kin,
        mass=np.array([b.mass for b in bodies], dtype=float),
        inertia=np.array([b.inertia for b in bodies], dtype=float).reshape(n, 3, 3),
        inv_inertia=np.array(
            [np.zeros((3, 3)) if b.kinematic else b.inverse_inertia for b in bodies], dtype=float
        ).reshape(n, 3, 3),
        force=np.array([b.force for b in bodies], dtype=float).reshape(n, 3),
        torque=np.array([b.torque for b in bodies], dtype=float).reshape(n, 3),
        plane=np.array([g.shape is None for g in statics], dtype=np.bool_),
        point=np.array([g.point for g in statics], dtype=float).reshape(s, 3),
        normal=np.array([g.normal for g in statics], dtype=float).reshape(s, 3),
        mu=mu,
        e=e,
        vertices=np.concatenate(
            [np.zeros((0, 3))] + [m.vertices for m in meshes if m is not None]
        ).astype(float),
        face_normals=np.concatenate(
            [np.zeros((0, 3))] + [m.face_normals for m in meshes if m is not None]
        ).astype(float),
        faces=np.ascontiguousarray(np.concatenate(faces)),
        vertex_start=np.ascontiguousarray(starts[:, 0]),
        face_start=np.ascontiguousarray(starts[:, 1]),
    )


@njit(cache=True)
def _matrix(q: np.ndarray, R: np.ndarray) -> None:
    """``R (3, 3)`` of the quaternion ``q = (w, x, y, z)``, normalised first."""
    size = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    w, x, y, z = q[0] / size, q[1] / size, q[2] / size, q[3] / size
    R[0, 0] = 1 - 2 * (y * y + z * z)
    R[0, 1] = 2 * (x * y - w * z)
    R[0, 2] = 2 * (x * z + w * y)
    R[1, 0] = 2 * (x * y + w * z)
    R[1, 1] = 1 - 2 * (x * x + z * z)
    R[1, 2] = 2 * (y * z - w * x)
    R[2, 0] = 2 * (x * z - w * y)
    R[2, 1] = 2 * (y * z + w * x)
    R[2, 2] = 1 - 2 * (x * x + y * y)


@njit(cache=True)
def state_kernel(
    poses: np.ndarray, inv_inertia: np.ndarray, R: np.ndarray, inv_world: np.ndarray
) -> None:
    """``R (B, 3, 3)`` of ``poses (B, 7)`` and ``inv_world (B, 3, 3) = R I^-1 R^T``."""
    for i in range(poses.shape[0]):
        _matrix(poses[i, 3:], R[i])
        inv_world[i] = R[i] @ inv_inertia[i] @ R[i].T


@njit(cache=True)
def _skew(v: np.ndarray) -> np.ndarray:
    out = np.zeros((3, 3))
    out[0, 1], out[0, 2] = -v[2], v[1]
    out[1, 0], out[1, 2] = v[2], -v[0]
    out[2, 0], out[2, 1] = -v[1], v[0]
    return out


@njit(cache=True)
def _midpoint(inertia: np.ndarray, w0: np.ndarray, torque: np.ndarray, h: float) -> np.ndarray:
    """:func:`~.euler_equations.midpoint_rotation` (Newton on the implicit midpoint rule)."""
    rhs = inertia @ w0 + h * torque
    w1 = w0.copy()
    scale = max(np.abs(w0).max(), 1e-300)
    for _ in range(MAX_NEWTON_ITERATIONS):
        wm = 0.5 * (w0 + w1)
        lm = inertia @ wm
        skew_m = _skew(wm)
        residual = inertia @ w1 + h * (skew_m @ lm) - rhs
        jac = inertia + 0.5 * h * (skew_m @ inertia - _skew(lm))
        delta = np.linalg.solve(jac, residual)
        w1 = w1 - delta
        if np.abs(delta).max() <= 1e-15 * scale:
            break
    return w1


@njit(cache=True)
def free_velocity_kernel(
    mass: np.ndarray,
    inertia: np.ndarray,
    force: np.ndarray,
    torque: np.ndarray,
    kinematic: np.ndarray,
    gravity: np.ndarray,
    h: float,
    R: np.ndarray,
    twists: np.ndarray,
    out: np.ndarray,
) -> None:
    """``v* (B, 6)`` of the dynamic bodies into ``out`` (kinematic rows untouched)."""
    for i in range(twists.shape[0]):
        if kinematic[i]:
            continue
        out[i, :3] = twists[i, :3] + h * (gravity + force[i] / mass[i])
        Ri = R[i]
        w_body = _midpoint(inertia[i], Ri.T @ twists[i, 3:], Ri.T @ torque[i], h)
        out[i, 3:] = Ri @ w_body


@njit(cache=True)
def _core(
    i: int,
    kind: np.ndarray,
    dims: np.ndarray,
    radius: np.ndarray,
    poses: np.ndarray,
    R: np.ndarray,
    vertices: np.ndarray,
    face_normals: np.ndarray,
    faces: np.ndarray,
    vertex_start: np.ndarray,
    face_start: np.ndarray,
) -> tuple[Any, ...]:
    """Body ``i``'s core for the convex kernels (:func:`~.spatial_convex_kernels.
    body_core_kernel`)."""
    v0, v1 = vertex_start[i], vertex_start[i + 1]
    f0, f1 = face_start[i], face_start[i + 1]
    return body_core_kernel(
        kind[i], dims[i], radius[i], poses[i, :3].copy(), R[i].copy(),
        vertices[v0:v1].copy(), face_normals[f0:f1].copy(), faces[f0:f1].copy(),
    )  # fmt: skip


@njit(cache=True)
def detect_kernel(
    kind: np.ndarray,
    dims: np.ndarray,
    radius: np.ndarray,
    kinematic: np.ndarray,
    plane: np.ndarray,
    point: np.ndarray,
    normal: np.ndarray,
    poses: np.ndarray,
    R: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    vertices: np.ndarray,
    face_normals: np.ndarray,
    faces: np.ndarray,
    vertex_start: np.ndarray,
    face_start: np.ndarray,
    rows: np.ndarray,
    ints: np.ndarray,
    deferred: np.ndarray,
) -> tuple[int, int]:
    """Rows ``(point, normal, phi) (N, 7)`` and ``ints (N, 3)``: ``(task, body a, body b or
    -1)`` where ``task`` orders them as the reference does (body ``i`` with static ``s`` is
    ``i S + s``, the pair ``i < j`` is ``B S + i B + j``); ``deferred (T, 2)`` the tasks for the
    Python narrow phase ``(i, s)`` or ``(i, B + j)`` (compounds, static solids). Returns the
    counts of rows and tasks. The buffers hold 4 rows per task, a manifold's most. The mesh
    arrays are :class:`SpatialPack`'s."""
    n = kind.shape[0]
    s_count = plane.shape[0]
    k = 0
    t = 0
    for i in range(n):
        if kinematic[i]:
            continue
        c = poses[i, :3]
        reach = contact_distance + margins[i]
        for s in range(s_count):
            if not plane[s] or kind[i] == KIND_OTHER:
                deferred[t, 0], deferred[t, 1] = i, s
                t += 1
                continue
            nrm = normal[s]
            gap = nrm[0] * (c[0] - point[s, 0]) + nrm[1] * (c[1] - point[s, 1])
            gap += nrm[2] * (c[2] - point[s, 2])
            if gap - radius[i] >= reach:
                continue
            start = k
            if kind[i] == KIND_MESH:
                local = vertices[vertex_start[i] : vertex_start[i + 1]]
                k = mesh_plane_kernel(local, c, R[i], point[s], nrm, reach, rows, k)
            else:
                k = shape_plane_kernel(kind[i], dims[i], c, R[i], point[s], nrm, reach, rows, k)
            for r in range(start, k):
                ints[r, 0], ints[r, 1], ints[r, 2] = i * s_count + s, i, -1
    for i in range(n):
        for j in range(i + 1, n):
            if kinematic[i] and kinematic[j]:
                continue
            reach = contact_distance + margins[i] + margins[j]
            dx = poses[i, 0] - poses[j, 0]
            dy = poses[i, 1] - poses[j, 1]
            dz = poses[i, 2] - poses[j, 2]
            if math.sqrt(dx * dx + dy * dy + dz * dz) - radius[i] - radius[j] >= reach:
                continue
            if kind[i] == KIND_OTHER or kind[j] == KIND_OTHER:
                deferred[t, 0], deferred[t, 1] = i, n + j
                t += 1
                continue
            start = k
            k2 = pair_kernel(
                kind[i], dims[i], poses[i, :3], R[i], kind[j], dims[j], poses[j, :3], R[j],
                reach, rows, k,
            )  # fmt: skip
            if k2 < 0:
                if kind[i] != KIND_MESH and kind[j] != KIND_MESH and boxes_apart_kernel(
                    kind[i], dims[i], poses[i, :3], R[i], kind[j], dims[j], poses[j, :3], R[j],
                    reach,
                ):  # fmt: skip
                    continue
                a = _core(i, kind, dims, radius, poses, R, vertices, face_normals, faces,
                          vertex_start, face_start)  # fmt: skip
                b = _core(j, kind, dims, radius, poses, R, vertices, face_normals, faces,
                          vertex_start, face_start)  # fmt: skip
                k2 = convex_pair_kernel(a, b, reach, rows, k)
            k = k2
            for r in range(start, k):
                ints[r, 0], ints[r, 1], ints[r, 2] = n * s_count + i * n + j, i, j
    return k, t


@njit(cache=True)
def contact_rows_kernel(
    body_a: np.ndarray,
    body_b: np.ndarray,
    point: np.ndarray,
    normal: np.ndarray,
    poses: np.ndarray,
    slots: np.ndarray,
    coeffs: np.ndarray,
    jn: np.ndarray,
    jd: np.ndarray,
    ends: np.ndarray,
) -> None:
    """``jn (K, n)`` and ``jd (K, d, n)`` (zeroed here) of :func:`~.spatial_step.contact_rows`
    and ``ends (K, 2)``: the island slots of each contact's two bodies (``-1`` static)."""
    k = body_a.shape[0]
    d = coeffs.shape[0]
    jn[:] = 0.0
    jd[:] = 0.0
    axes = np.empty((1 + d, 3))
    for c in range(k):
        n = normal[c]
        a = int(np.argmin(np.abs(n)))
        e = np.zeros(3)
        e[a] = 1.0
        t1 = np.array(
            [n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]]
        )
        t1 = t1 / math.sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2])
        t2 = np.array(
            [n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]]
        )
        axes[0] = n
        for j in range(d):
            axes[1 + j] = coeffs[j, 0] * t1 + coeffs[j, 1] * t2
        for end in range(2):
            body = body_a[c] if end == 0 else body_b[c]
            ends[c, end] = -1
            if body < 0 or slots[body] < 0:
                continue
            ends[c, end] = slots[body]
            sign = 1.0 if end == 0 else -1.0
            r = point[c] - poses[body, :3]
            col = 6 * slots[body]
            for j in range(1 + d):
                u = sign * axes[j]
                row = jn[c] if j == 0 else jd[c, j - 1]
                row[col : col + 3] = u
                row[col + 3] = r[1] * u[2] - r[2] * u[1]
                row[col + 4] = r[2] * u[0] - r[0] * u[2]
                row[col + 5] = r[0] * u[1] - r[1] * u[0]


@njit(cache=True)
def pyramid_lcp_kernel(
    jn: np.ndarray,
    jd: np.ndarray,
    ends: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    A: np.ndarray,
    q: np.ndarray,
) -> None:
    """The LCP of :func:`~.velocity_lcp.friction_lcp` into ``A, q`` from the rows of
    :func:`contact_rows_kernel`, ``w (n, n)`` the island's inverse mass (6 x 6 blocks per
    body) and ``v_star (n,)``: each product over the 6 columns of the bodies the two contacts
    share."""
    k, d = jd.shape[0], jd.shape[1]
    m = 1 + d
    # each row over its end's 6 columns, loc[c, e, i], and W J^T there, wr[c, e, i]
    loc = np.zeros((k, 2, m, 6))
    wr = np.zeros((k, 2, m, 6))
    for c in range(k):
        for e in range(2):
            s = ends[c, e]
            if s < 0:
                continue
            for x in range(6):
                loc[c, e, 0, x] = jn[c, 6 * s + x]
                for i in range(d):
                    loc[c, e, 1 + i, x] = jd[c, i, 6 * s + x]
            for i in range(m):
                for x in range(6):
                    acc = 0.0
                    for y in range(6):
                        acc += w[6 * s + x, 6 * s + y] * loc[c, e, i, y]
                    wr[c, e, i, x] = acc
    # the contacts at each island body, then every pair of them
    nb = w.shape[0] // 6
    count = np.zeros(nb, dtype=np.int64)
    for c in range(k):
        for e in range(2):
            if ends[c, e] >= 0:
                count[ends[c, e]] += 1
    start = np.zeros(nb + 1, dtype=np.int64)
    for s in range(nb):
        start[s + 1] = start[s] + count[s]
    at = np.empty((start[nb], 2), dtype=np.int64)
    fill = start[:nb].copy()
    for c in range(k):
        for e in range(2):
            s = ends[c, e]
            if s >= 0:
                at[fill[s], 0], at[fill[s], 1] = c, e
                fill[s] += 1
    g_nn = np.zeros((k, k))
    g_nd = np.zeros((k, d * k))
    g_dn = np.zeros((d * k, k))
    g_dd = np.zeros((d * k, d * k))
    u_n = np.empty(k)
    u_d = np.empty(d * k)
    for s in range(nb):
        for p1 in range(start[s], start[s + 1]):
            c1, e1 = at[p1, 0], at[p1, 1]
            for p2 in range(start[s], start[s + 1]):
                c2, e2 = at[p2, 0], at[p2, 1]
                for i in range(m):
                    for j in range(m):
                        acc = 0.0
                        for x in range(6):
                            acc += loc[c1, e1, i, x] * wr[c2, e2, j, x]
                        if i == 0 and j == 0:
                            g_nn[c1, c2] += acc
                        elif i == 0:
                            g_nd[c1, c2 * d + j - 1] += acc
                        elif j == 0:
                            g_dn[c1 * d + i - 1, c2] += acc
                        else:
                            g_dd[c1 * d + i - 1, c2 * d + j - 1] += acc
    for c1 in range(k):
        u = np.zeros(m)
        for e in range(2):
            s = ends[c1, e]
            if s < 0:
                continue
            for i in range(m):
                for x in range(6):
                    u[i] += loc[c1, e, i, x] * v_star[6 * s + x]
        u_n[c1] = u[0] + bias[c1]
        for j in range(d):
            u_d[c1 * d + j] = u[1 + j]
    stewart_trinkle_layout(g_nn, g_nd, g_dn, g_dd, mu, u_n, u_d, A, q)


@njit(cache=True)
def inverse_mass_kernel(
    bodies: np.ndarray, inv_mass: np.ndarray, inv_world: np.ndarray, out: np.ndarray
) -> None:
    """``W (6 b, 6 b)`` of the listed bodies into ``out`` (zeroed here), as
    :meth:`~.spatial_step.SpatialState.block`."""
    out[:] = 0.0
    for s in range(bodies.shape[0]):
        i = bodies[s]
        for x in range(3):
            out[6 * s + x, 6 * s + x] = inv_mass[i]
            for y in range(3):
                out[6 * s + 3 + x, 6 * s + 3 + y] = inv_world[i, x, y]


@njit(cache=True)
def _rotate(q: np.ndarray, w: np.ndarray, h: float, out: np.ndarray) -> None:
    """``out = exp(h w / 2) q`` renormalised (:func:`~.euler_equations.rotate`)."""
    vx, vy, vz = h * w[0], h * w[1], h * w[2]
    a = math.sqrt(vx * vx + vy * vy + vz * vz)
    if a < 1e-8:
        rw = 1.0 - a * a / 8.0
        f = 0.5 - a * a / 48.0
    else:
        rw = math.cos(a / 2.0)
        f = math.sin(a / 2.0) / a
    rx, ry, rz = f * vx, f * vy, f * vz
    w2, x2, y2, z2 = q[0], q[1], q[2], q[3]
    nw = rw * w2 - rx * x2 - ry * y2 - rz * z2
    nx = rw * x2 + rx * w2 + ry * z2 - rz * y2
    ny = rw * y2 - rx * z2 + ry * w2 + rz * x2
    nz = rw * z2 + rx * y2 - ry * x2 + rz * w2
    size = math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
    out[0], out[1], out[2], out[3] = nw / size, nx / size, ny / size, nz / size


@njit(cache=True)
def integrate_kernel(
    poses: np.ndarray, twists: np.ndarray, h: float, correction: np.ndarray, out: np.ndarray
) -> None:
    """``out (B, 7)``: ``x + h v``, ``exp(h omega / 2) q``, then the correction (translation
    added, rotation vector by the exponential map) of the bodies that have one."""
    for i in range(poses.shape[0]):
        for d in range(3):
            out[i, d] = poses[i, d] + h * twists[i, d]
        _rotate(poses[i, 3:], twists[i, 3:], h, out[i, 3:])
        if np.abs(correction[i]).max() > 0.0:
            for d in range(3):
                out[i, d] += correction[i, d]
            _rotate(out[i, 3:].copy(), correction[i, 3:], 1.0, out[i, 3:])
