"""Compiled LCP pieces of the compiled step: the island's Stewart–Trinkle matrix, the
warm-started solve and the certificate.

:func:`assemble_kernel` builds the LCP of :func:`~.stewart_trinkle.lcp_matrices` from the
contacts' Jacobian rows without forming ``J`` (each contact row touches at most two bodies,
so ``J W Jᵀ`` is summed over the bodies two contacts share). :func:`solve_kernel` solves
``LCP(A, q)`` in the order of the reference's ``auto`` method: ``z = 0`` when ``q >= 0``;
else the complementary basis guessed from the previous step (one solve of the principal
subsystem ``A_BB z_B = -q_B``, then ``z_B >= 0`` and ``w_N >= 0`` are checked: the
warm start); else Lemke's method with the covering vector ``e``, then with a ramp. Every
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

from contactmech.dynamics._lemke_stub import lemke_compiled

__all__ = ["assemble_kernel", "residual_kernel", "solve_kernel"]

#: Warm-start acceptance: ``z_B`` and ``w_N`` may be negative by this much relative to the
#: problem's scale (rounding only; anything larger means the guessed basis is wrong).
WARM_TOL = 1e-12


@njit(cache=True)
def residual_kernel(A: np.ndarray, q: np.ndarray, z: np.ndarray) -> float:
    """Relative residual ``rho`` of :func:`contactmech.lcp.certificate.residuals`."""
    n = q.shape[0]
    if n == 0:
        return 0.0
    neg_z = 0.0
    neg_w = 0.0
    gap = 0.0
    z_norm = 0.0
    q_norm = 0.0
    row_max = 0.0
    for i in range(n):
        w = q[i]
        row = 0.0
        for j in range(n):
            w += A[i, j] * z[j]
            row += abs(A[i, j])
        row_max = max(row_max, row)
        neg_z = max(neg_z, -z[i])
        neg_w = max(neg_w, -w)
        gap += z[i] * w
        z_norm = max(z_norm, abs(z[i]))
        q_norm = max(q_norm, abs(q[i]))
    s_z = max(1.0, z_norm)
    s_w = max(1.0, q_norm, row_max * z_norm)
    return max(neg_z / s_z, neg_w / s_w, abs(gap) / (s_z * s_w))


@njit(cache=True)
def _basis_solve(A: np.ndarray, q: np.ndarray, guess: np.ndarray, z: np.ndarray) -> bool:
    """Try the complementary basis ``guess`` (``True``: ``z_i`` basic); on success ``z``
    holds the answer. Gaussian elimination with partial pivoting on ``A_BB``."""
    n = q.shape[0]
    idx = np.flatnonzero(guess)
    m = idx.shape[0]
    scale = 1.0
    for i in range(n):
        scale = max(scale, abs(q[i]))
    S = np.empty((m, m + 1))
    big = 0.0
    for r in range(m):
        for c in range(m):
            S[r, c] = A[idx[r], idx[c]]
            big = max(big, abs(S[r, c]))
        S[r, m] = -q[idx[r]]
    if m > 0 and big == 0.0:
        return False
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(S[r, c]) > abs(S[p, c]):
                p = r
        if abs(S[p, c]) <= 1e-13 * big:
            return False
        if p != c:
            for u in range(c, m + 1):
                S[c, u], S[p, u] = S[p, u], S[c, u]
        inv = 1.0 / S[c, c]
        for r in range(c + 1, m):
            f = S[r, c] * inv
            if f != 0.0:
                for u in range(c + 1, m + 1):
                    S[r, u] -= f * S[c, u]
    for i in range(n):
        z[i] = 0.0
    for c in range(m - 1, -1, -1):
        acc = S[c, m]
        for u in range(c + 1, m):
            acc -= S[c, u] * z[idx[u]]
        z[idx[c]] = acc / S[c, c]
    z_norm = 1.0
    for c in range(m):
        z_norm = max(z_norm, abs(z[idx[c]]))
    for c in range(m):
        if z[idx[c]] < -WARM_TOL * z_norm:
            return False
    row_scale = 0.0
    for i in range(n):
        if guess[i]:
            continue
        w = q[i]
        row = 0.0
        for c in range(m):
            w += A[i, idx[c]] * z[idx[c]]
            row += abs(A[i, idx[c]])
        row_scale = max(row_scale, row)
        if w < -WARM_TOL * max(scale, row * z_norm):
            return False
    for c in range(m):
        if z[idx[c]] < 0.0:
            z[idx[c]] = 0.0
    return True


@njit(cache=True)
def solve_kernel(
    A: np.ndarray, q: np.ndarray, guess: np.ndarray, z: np.ndarray, basis: np.ndarray, tol: float
) -> tuple[int, int, bool]:
    """Solve ``LCP(A (n, n), q (n,))`` into ``z (n,)``; ``guess (n,)`` bool warm basis.

    ``basis (n,)`` receives the final complementary basis (``z_i`` basic). Returns ``(code,
    pivots, warm)``: ``code`` 0 solved (certificate passed), 1 ray, 2 iteration limit,
    ``warm`` whether the guessed basis was the answer.
    """
    n = q.shape[0]
    if n == 0 or q.min() >= 0.0:
        z[:] = 0.0
        basis[:] = False
        return 0, 0, False
    if guess.any() and _basis_solve(A, q, guess, z):
        if residual_kernel(A, q, z) <= tol:
            basis[:] = guess
            return 0, 0, True
    limit = max(10_000, 100 * n)  # contactmech.lcp.lemke.default_max_pivots
    pivots = 0
    code = 1
    for attempt in range(2):
        d = np.ones(n) if attempt == 0 else np.arange(1.0, n + 1.0) / n
        zz, code, its, bb = lemke_compiled(A, q, d, limit, guess)
        pivots += its
        if code == 0 and residual_kernel(A, q, zz) > tol:
            code = 6  # failed the certificate
        z[:] = zz
        basis[:] = bb
        if code == 0:
            break
    return code, pivots, False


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
