"""An island's contact rows kept per contact: velocities, impulses, Delassus blocks.

The NSGS of :mod:`.nsgs` never forms ``J`` or ``J W Jᵀ``: each contact keeps its rows for its
(at most two) bodies, and these kernels apply them. ``jac[c]`` ``(2 m dof,)`` holds row ``i``
of body ``e`` (``0, 1``; island slot ``slot[c, e]``, ``-1`` for static geometry) at ``(e m +
i) dof .. + dof``: in the plane ``m = 2`` rows ``(n, t)`` over ``dof = 3`` (the layout of
:func:`~.island_kernels.assemble_kernel`), in space ``m = 3`` rows ``(n, t1, t2)`` over ``dof
= 6`` (:mod:`.spatial_cone`). ``w (nb, dof)`` is the diagonal inverse mass.

>>> jac = np.zeros((1, 12)); jac[0, :6] = [0, 1, 0, 1, 0, 0]  # one circle on the floor
>>> slot = np.array([[0, -1]]); g = np.zeros((1, 3))
>>> delassus_blocks(jac, slot, np.ones((1, 3)), g); g.tolist()
[[1.0, 0.0, 1.0]]
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "add_impulse",
    "contact_rows_velocity",
    "delassus_apply",
    "delassus_blocks",
    "velocity_from_impulses",
]


@njit(cache=True)
def contact_rows_velocity(
    jac: np.ndarray, slot: np.ndarray, c: int, v: np.ndarray, u: np.ndarray
) -> None:
    """``u (m,) = J_c v``: contact ``c``'s rows against the island's twists ``v (nb, dof)``.

    ``jac[c]`` ``(2 m dof,)`` holds row ``i`` of body ``e`` (``0, 1``; island slot
    ``slot[c, e]``, ``-1`` for static geometry) at ``(e m + i) dof .. + dof``: in the plane
    ``m = 2`` rows ``(n, t)`` over ``dof = 3``, in space ``m = 3`` rows ``(n, t1, t2)`` over
    ``dof = 6`` (:func:`~.island_kernels.contact_velocity` is the planar case)."""
    m = u.shape[0]
    dof = v.shape[1]
    for i in range(m):
        u[i] = 0.0
    for e in range(2):
        s = slot[c, e]
        if s < 0:
            continue
        for d in range(dof):
            vd = v[s, d]
            for i in range(m):
                u[i] += jac[c, (e * m + i) * dof + d] * vd


@njit(cache=True)
def add_impulse(
    jac: np.ndarray, slot: np.ndarray, w: np.ndarray, c: int, dr: np.ndarray, v: np.ndarray
) -> None:
    """``v += W J_cᵀ dr`` for contact ``c``'s impulse change ``dr (m,)``."""
    m = dr.shape[0]
    dof = w.shape[1]
    for e in range(2):
        s = slot[c, e]
        if s < 0:
            continue
        for d in range(dof):
            acc = 0.0
            for i in range(m):
                acc += jac[c, (e * m + i) * dof + d] * dr[i]
            v[s, d] += w[s, d] * acc


@njit(cache=True)
def delassus_blocks(jac: np.ndarray, slot: np.ndarray, w: np.ndarray, out: np.ndarray) -> None:
    """``out (K, m (m + 1) / 2)``: the upper triangle, row by row, of each contact's block
    ``G_c = J_c W J_cᵀ`` (``(G_nn, G_nt, G_tt)`` in the plane, ``(G_nn, G_n1, G_n2, G_11,
    G_12, G_22)`` in space).

    ``jac`` and ``slot`` as :func:`contact_rows_velocity`; ``w (nb, dof)`` the diagonal
    inverse masses."""
    m = 2 if out.shape[1] == 3 else 3
    dof = w.shape[1]
    for c in range(jac.shape[0]):
        for p in range(out.shape[1]):
            out[c, p] = 0.0
        for e in range(2):
            s = slot[c, e]
            if s < 0:
                continue
            for d in range(dof):
                p = 0
                for i in range(m):
                    ji = jac[c, (e * m + i) * dof + d] * w[s, d]
                    for j in range(i, m):
                        out[c, p] += ji * jac[c, (e * m + j) * dof + d]
                        p += 1


@njit(cache=True)
def velocity_from_impulses(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    r: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out = v* + W Σ_c J_cᵀ r_c`` ``(nb, dof)``, summed afresh from ``r (K, m)``."""
    out[:, :] = v_star
    for c in range(jac.shape[0]):
        add_impulse(jac, slot, w, c, r[c], out)


@njit(cache=True)
def delassus_apply(
    jac: np.ndarray, slot: np.ndarray, w: np.ndarray, x: np.ndarray, out: np.ndarray
) -> None:
    """``out = J (W Jᵀ x)`` ``(K, m)`` for impulses ``x (K, m)`` (the Delassus operator)."""
    k = jac.shape[0]
    v = np.zeros(w.shape)
    for c in range(k):
        add_impulse(jac, slot, w, c, x[c], v)
    for c in range(k):
        contact_rows_velocity(jac, slot, c, v, out[c])
