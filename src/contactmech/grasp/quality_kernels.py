"""Batched primitive wrenches and the compiled planar L1 epsilon (no Qhull).

:func:`batch_wrenches` builds the primitive wrenches of ``B`` grasps at once with numpy,
exactly as :func:`~contactmech.grasp.quality.primitive_wrenches` does for one grasp (the
registry's generators, the contact frames of :mod:`contactmech.contact`, torques about the
reference point times ``lambda``).

:func:`planar_l1_kernel` is the Qhull-free epsilon of a planar L1 grasp wrench space: with
``K`` points ``w_k`` in R^3 (``K = 2N`` hard, ``N`` frictionless contacts, a dozen at most in
practice), every facet of their hull lies in the plane of some three of them, so

``epsilon = min over triples (i, j, k) spanning a supporting plane of max_l u . w_l``

with ``u`` the plane's unit normal oriented away from the points (a supporting plane has
every point on one side). ``O(K^4)`` flops, no allocation: for ``K <= 12`` it beats a Qhull
call (see ``benchmarks/bench_quality.py``). An LP ``max t  s.t.  t u <= h(u)`` only gives the
support in one direction, and the Euclidean ``min_u h(u)`` is not linear, so facet
enumeration is the closed form to use here. Degenerate sets follow the reference path's
statuses: no non-degenerate triple (collinear points) or every point in one plane through
the origin: rank-deficient; every point in one plane missing the origin: flat.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.cone_models import ContactModel, cone_model
from contactmech.spatial import perp, spatial_tangents

__all__ = ["batch_wrenches", "planar_l1_kernel", "planar_wrenches"]

#: Status codes of the kernel (indices into ``quality.BATCH_QUALITY_STATUSES``).
INSIDE, ORIGIN_OUTSIDE, RANK_DEFICIENT, FLAT = 0, 1, 2, 3


def batch_wrenches(
    points: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray,
    torsion: np.ndarray,
    center: np.ndarray,
    lam: np.ndarray,
    generators: tuple[np.ndarray, np.ndarray, np.ndarray],
    kind: ContactModel,
    force_normalized: bool,
) -> np.ndarray:
    """Primitive wrenches of ``b`` grasps, ``(b, N m, w)``, contact by contact.

    ``points``, ``normals`` (unit): ``(b, N, d)``; ``mu``, ``torsion``: ``(b, N)`` effective
    coefficients; ``center``: ``(b, d)``; ``lam``: ``(b,)``; ``generators``: the affine form
    ``(base, dmu, dtor)`` (``(k, m)`` each) of the registry's generators.
    """
    base, dmu, dtor = generators
    b, dim = points.shape[0], points.shape[2]
    spec = cone_model(kind)
    nf = 1 + spec.tangential(dim)
    S = base + mu[:, :, None, None] * dmu + torsion[:, :, None, None] * dtor  # (b, N, k, m)
    if force_normalized:
        S = S / np.linalg.norm(S[:, :, :nf, :], axis=2, keepdims=True)
    if dim == 2:
        axes = np.stack([normals, perp(normals)], axis=-1)  # (b, N, 2, 2)
    else:
        t1, t2 = spatial_tangents(normals)
        axes = np.stack([normals, t1, t2], axis=-1)
    F = np.einsum("bnij,bnjm->bnim", axes[..., :nf], S[:, :, :nf, :])  # (b, N, d, m)
    r = (points - center[:, None, :])[:, :, :, None]
    if dim == 2:
        tau = (r[:, :, 0] * F[:, :, 1] - r[:, :, 1] * F[:, :, 0])[:, :, None, :]
    else:
        tau = np.cross(r, F, axis=2)
        if spec.torsional:
            tau = tau + S[:, :, 3:4, :] * normals[:, :, :, None]
    wrench = np.concatenate([F, tau * lam[:, None, None, None]], axis=2)  # (b, N, w, m)
    return np.ascontiguousarray(wrench.transpose(0, 1, 3, 2).reshape(b, -1, wrench.shape[2]))


@njit(cache=True)
def planar_wrenches(
    points: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray,
    center: np.ndarray,
    lam: np.ndarray,
    hard: bool,
    force_normalized: bool,
    out: np.ndarray,
) -> None:
    """Compiled :func:`batch_wrenches` for planar hard or frictionless contacts.

    ``points``, ``normals`` (unit) ``(b, N, 2)``; ``mu`` ``(b, N)`` effective; ``center``
    ``(b, 2)``; ``lam`` ``(b,)``; ``out`` ``(b, N m, 3)`` with ``m = 2`` (hard: edges
    ``n + mu t`` then ``n - mu t``, ``t = perp(n)``) or 1 (frictionless).
    """
    b, n = points.shape[0], points.shape[1]
    m = 2 if hard else 1
    for g in range(b):
        for i in range(n):
            nx, ny = normals[g, i, 0], normals[g, i, 1]
            rx = points[g, i, 0] - center[g, 0]
            ry = points[g, i, 1] - center[g, 1]
            for e in range(m):
                s = (mu[g, i] if e == 0 else -mu[g, i]) if hard else 0.0
                fx = nx - s * ny  # n + s t with t = (-n_y, n_x)
                fy = ny + s * nx
                if force_normalized:
                    length = np.sqrt(1.0 + s * s)
                    fx /= length
                    fy /= length
                k = i * m + e
                out[g, k, 0] = fx
                out[g, k, 1] = fy
                out[g, k, 2] = lam[g] * (rx * fy - ry * fx)


@njit(cache=True)
def planar_l1_kernel(
    W: np.ndarray,
    rank_tol: float,
    eps_tol: float,
    epsilon: np.ndarray,
    status: np.ndarray,
    facet_normal: np.ndarray,
) -> None:
    """Planar L1 epsilon of ``b`` wrench sets ``W`` (``(b, K, 3)``), written into the outputs.

    ``epsilon`` ``(b,)``, ``status`` ``(b,)`` int8 (codes above), ``facet_normal`` ``(b, 3)``.
    A triple is degenerate when ``|(w_j - w_i) x (w_k - w_i)| <= rank_tol s^2`` and a point
    is on a plane within ``rank_tol s`` (``s = max_k |w_k|``); epsilon at or below
    ``eps_tol s`` counts as 0.
    """
    b, K = W.shape[0], W.shape[1]
    x = np.empty(K)
    y = np.empty(K)
    z = np.empty(K)
    for g in range(b):
        s2 = 0.0
        for k in range(K):
            x[k] = W[g, k, 0]
            y[k] = W[g, k, 1]
            z[k] = W[g, k, 2]
            s2 = max(s2, x[k] * x[k] + y[k] * y[k] + z[k] * z[k])
        s = np.sqrt(s2)
        area_tol = rank_tol * s * s
        side_tol = rank_tol * s
        best = np.inf
        bx = by = bz = 0.0
        facets = 0
        nondegenerate = False
        plane_offset = 0.0
        for i in range(K):
            for j in range(i + 1, K):
                ax = x[j] - x[i]
                ay = y[j] - y[i]
                az = z[j] - z[i]
                for k in range(j + 1, K):
                    cx = x[k] - x[i]
                    cy = y[k] - y[i]
                    cz = z[k] - z[i]
                    nx = ay * cz - az * cy
                    ny = az * cx - ax * cz
                    nz = ax * cy - ay * cx
                    norm = np.sqrt(nx * nx + ny * ny + nz * nz)
                    if norm <= area_tol:
                        continue
                    nondegenerate = True
                    off = nx * x[i] + ny * y[i] + nz * z[i]
                    t = side_tol * norm  # side_tol for the unit normal
                    above = False
                    below = False
                    for m in range(K):
                        d = nx * x[m] + ny * y[m] + nz * z[m] - off
                        if d > t:
                            above = True
                            if below:
                                break
                        elif d < -t:
                            below = True
                            if above:
                                break
                    if above and below:
                        continue
                    inv = 1.0 / norm
                    if not above and not below:
                        plane_offset = abs(off) * inv
                        continue
                    sg = inv if below else -inv  # outward: away from the points
                    sx = nx * sg
                    sy = ny * sg
                    sz = nz * sg
                    support = -np.inf
                    for m in range(K):
                        v = sx * x[m] + sy * y[m] + sz * z[m]
                        if v > support:
                            support = v
                    facets += 1
                    if support < best:
                        best = support
                        bx = sx
                        by = sy
                        bz = sz
        facet_normal[g, 0] = bx
        facet_normal[g, 1] = by
        facet_normal[g, 2] = bz
        epsilon[g] = 0.0
        if not nondegenerate:
            status[g] = RANK_DEFICIENT
        elif facets == 0:
            status[g] = RANK_DEFICIENT if plane_offset <= side_tol else FLAT
        elif best <= eps_tol * s:
            status[g] = ORIGIN_OUTSIDE
        else:
            status[g] = INSIDE
            epsilon[g] = best
