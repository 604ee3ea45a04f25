"""The block layout of the Stewart–Trinkle velocity LCP, written once for both steps.

Given the Delassus blocks of an island's ``K`` contacts with ``d`` friction directions each
(``G_nn = J_n W J_nᵀ (K, K)``, ``G_nd = J_n W Dᵀ (K, dK)``, ``G_dn = D W J_nᵀ (dK, K)``,
``G_dd = D W Dᵀ (dK, dK)``), the free contact velocities ``u_n = J_n v* + b (K,)`` and
``u_d = D v* (dK,)`` and the friction coefficients ``mu (K,)``, the LCP of notes §2.4.2
(with the errata) over ``z = (c_n (K), beta (dK) contact by contact, lambda (K))`` is::

    | G_nn      G_nd    0 |       | u_n |
    | G_dn      G_dd    E | z  +  | u_d |   >= 0  ⊥  z >= 0
    | diag(mu)  -Eᵀ     0 |       | 0   |

with ``E (dK, K)`` the block of ones that gives every direction of contact ``c`` the sliding
speed ``lambda_c``. The Python island solve (:func:`~.velocity_lcp.friction_lcp`, blocks from
dense products) and the compiled step (:func:`~.island_kernels.assemble_kernel`, blocks summed
over the bodies two contacts share) both fill ``A`` and ``q`` here, so a change to the LCP's
rows is one edit.

>>> g = np.array([[1.0]]); gd = np.array([[0.5, -0.5]]); gdd = np.array([[1.0, -1.0], [-1.0, 1.0]])
>>> A = np.empty((4, 4)); q = np.empty(4)
>>> stewart_trinkle_layout(g, gd, gd.T.copy(), gdd, np.array([0.3]), np.array([-0.1]),
...                        np.array([0.2, -0.2]), A, q)
>>> A.tolist()
[[1.0, 0.5, -0.5, 0.0], [0.5, 1.0, -1.0, 1.0], [-0.5, -1.0, 1.0, 1.0], [0.3, -1.0, -1.0, 0.0]]
>>> q.tolist()
[-0.1, 0.2, -0.2, 0.0]
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["stewart_trinkle_layout"]


@njit(cache=True)
def stewart_trinkle_layout(
    g_nn: np.ndarray,
    g_nd: np.ndarray,
    g_dn: np.ndarray,
    g_dd: np.ndarray,
    mu: np.ndarray,
    u_n: np.ndarray,
    u_d: np.ndarray,
    A: np.ndarray,
    q: np.ndarray,
) -> None:
    """Fill ``A ((d + 2) K, (d + 2) K)`` and ``q ((d + 2) K,)`` with the module's LCP from
    the Delassus blocks ``g_nn (K, K)``, ``g_nd (K, dK)``, ``g_dn (dK, K)``, ``g_dd (dK, dK)``,
    ``mu (K,)`` and the free velocities ``u_n (K,)``, ``u_d (dK,)``."""
    k = g_nn.shape[0]
    dk = g_dd.shape[0]
    d = dk // k if k > 0 else 0
    f = k + dk
    A[:, :] = 0.0
    for i in range(k):
        for j in range(k):
            A[i, j] = g_nn[i, j]
        for j in range(dk):
            A[i, k + j] = g_nd[i, j]
            A[k + j, i] = g_dn[j, i]
    for i in range(dk):
        for j in range(dk):
            A[k + i, k + j] = g_dd[i, j]
    for c in range(k):
        for j in range(d):
            A[k + c * d + j, f + c] = 1.0
            A[f + c, k + c * d + j] = -1.0
        A[f + c, c] = mu[c]
        q[c] = u_n[c]
        q[f + c] = 0.0
    for i in range(dk):
        q[k + i] = u_d[i]
