"""Compiled LCP pieces of the compiled step: the island's Stewart–Trinkle matrix, the
warm-started solve.

:func:`assemble_kernel` builds the LCP of :func:`~.stewart_trinkle.lcp_matrices` from the
contacts' Jacobian rows without forming ``J`` (each contact row touches at most two bodies,
so ``J W Jᵀ`` is summed over the bodies two contacts share). :func:`solve_kernel` solves
``LCP(A, q)`` in the order of the reference's ``auto`` method: ``z = 0`` when ``q >= 0``;
else :func:`~contactmech.lcp.lemke_compiled.lemke_compiled` with the complementary basis
guessed from the previous step as its warm start (one solve of ``A_BB z_B = -q_B``, kept
if ``z_B >= 0`` and ``w_N >= 0``) and the covering vector ``e``, then with a ramp. Every
answer passes the certificate of :mod:`contactmech.lcp.certificate` (relative residual
``<= tol``) or the solve reports failure.

>>> A = np.array([[2.0, 1.0], [1.0, 2.0]]); q = np.array([-5.0, -6.0])
>>> z = np.zeros(2); basis = np.zeros(2, dtype=np.bool_)
>>> code, pivots, warm = solve_kernel(A, q, np.ones(2, dtype=np.bool_), z, basis, 1e-9)
>>> code, pivots, bool(warm), (z * 3).round(12).tolist(), basis.tolist()
(0, 0, True, [4.0, 7.0], [True, True])
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.lcp.certificate import certificate_compiled
from contactmech.lcp.lemke_compiled import lemke_compiled
from contactmech.lcp.result import CODE_RAY, CODE_SOLVED

__all__ = ["CODE_FAILED_CHECK", "assemble_kernel", "solve_kernel"]

#: Code of an answer that Lemke's method called solved but that failed the certificate.
CODE_FAILED_CHECK = 6


@njit(cache=True)
def solve_kernel(
    A: np.ndarray, q: np.ndarray, guess: np.ndarray, z: np.ndarray, basis: np.ndarray, tol: float
) -> tuple[int, int, bool]:
    """Solve ``LCP(A (n, n), q (n,))`` into ``z (n,)``; ``guess (n,)`` bool warm basis.

    ``basis (n,)`` receives the final complementary basis (``z_i`` basic). Returns ``(code,
    pivots, warm)``: ``code`` a ``CODE_*`` of :mod:`contactmech.lcp.result` (``CODE_SOLVED``
    only when the certificate passed, :data:`CODE_FAILED_CHECK` when it did not), ``warm``
    whether the guessed basis was the answer.
    """
    n = q.shape[0]
    low = np.inf
    for i in range(n):
        low = min(low, q[i])
    if low >= 0.0:
        z[:] = 0.0
        basis[:] = False
        return CODE_SOLVED, 0, False
    limit = max(10_000, 100 * n)  # contactmech.lcp.lemke.default_max_pivots
    w = np.empty(n)
    pivots = 0
    code = CODE_RAY
    warm = False
    for attempt in range(2):
        d = np.empty(n)
        for i in range(n):
            d[i] = 1.0 if attempt == 0 else (i + 1.0) / n  # e, then a ramp
        zz, code, its, bb = lemke_compiled(A, q, d, limit, guess)
        warm = attempt == 0 and its == 0
        pivots += its
        if code == CODE_SOLVED and certificate_compiled(A, q, zz, w)[1] > tol:
            code = CODE_FAILED_CHECK
        z[:] = zz
        basis[:] = bb
        if code == CODE_SOLVED:
            break
    return code, pivots, warm


@njit(cache=True)
def assemble_kernel(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    A: np.ndarray,
    q: np.ndarray,
) -> None:
    """The Stewart–Trinkle LCP ``A (4K, 4K)``, ``q (4K,)`` of one island (the matrix of
    :func:`~.stewart_trinkle.lcp_matrices`, unknowns ``(c_n, beta interleaved, lambda)``).

    ``jac (K, 12)``: per contact ``(J_n, J_t)`` rows of body ``a`` then body ``b`` (3 each,
    zeros if ``b`` is static); ``slot (K, 2)`` the bodies' positions in the island (``-1``:
    static); ``w (nb, 3)`` inverse masses; ``v_star (nb, 3)``; ``bias, mu (K,)``.
    """
    k = jac.shape[0]
    A[:, :] = 0.0
    for c1 in range(k):
        for c2 in range(k):
            nn = 0.0
            nt = 0.0
            tn = 0.0
            tt = 0.0
            for e1 in range(2):
                s1 = slot[c1, e1]
                if s1 < 0:
                    continue
                for e2 in range(2):
                    if slot[c2, e2] != s1:
                        continue
                    o1 = 6 * e1
                    o2 = 6 * e2
                    for d in range(3):
                        wd = w[s1, d]
                        n1 = jac[c1, o1 + d] * wd
                        t1 = jac[c1, o1 + 3 + d] * wd
                        nn += n1 * jac[c2, o2 + d]
                        nt += n1 * jac[c2, o2 + 3 + d]
                        tn += t1 * jac[c2, o2 + d]
                        tt += t1 * jac[c2, o2 + 3 + d]
            b1 = k + 2 * c1
            b2 = k + 2 * c2
            A[c1, c2] = nn
            A[c1, b2] = nt
            A[c1, b2 + 1] = -nt
            A[b1, c2] = tn
            A[b1 + 1, c2] = -tn
            A[b1, b2] = tt
            A[b1, b2 + 1] = -tt
            A[b1 + 1, b2] = -tt
            A[b1 + 1, b2 + 1] = tt
    for c in range(k):
        b1 = k + 2 * c
        A[b1, 3 * k + c] = 1.0
        A[b1 + 1, 3 * k + c] = 1.0
        A[3 * k + c, c] = mu[c]
        A[3 * k + c, b1] = -1.0
        A[3 * k + c, b1 + 1] = -1.0
        vn = 0.0
        vt = 0.0
        for e in range(2):
            s = slot[c, e]
            if s < 0:
                continue
            for d in range(3):
                vn += jac[c, 6 * e + d] * v_star[s, d]
                vt += jac[c, 6 * e + 3 + d] * v_star[s, d]
        q[c] = vn + bias[c]
        q[b1] = vt
        q[b1 + 1] = -vt
        q[3 * k + c] = 0.0
