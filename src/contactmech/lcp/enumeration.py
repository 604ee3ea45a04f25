"""Exhaustive enumeration of the complementary bases of an LCP (a test oracle).

Every solution of ``LCP(M, q)`` that is a vertex of its solution set has a support ``S``
such that ``z_S`` solves ``M_SS z_S = -q_S`` and ``z_i = 0`` off ``S`` (the complementary
basis with ``z_S`` basic and ``w`` basic off ``S``; Murty 1988, §1.1). Trying all ``2^n``
index sets and keeping the first whose ``z`` passes the certificate finds a solution whenever
one with a nonsingular ``M_SS`` exists; when none passes, the LCP has no such solution.
(A solution whose every basis is singular, e.g. some points of a continuum, is not found;
another point of the continuum usually is.) Cost ``O(2^n n^3)``: small ``n`` only.

Index sets are visited in increasing bitmask order, so ``z = 0`` is tried first. Each
``M_SS z_S = -q_S`` is solved by LU with partial pivoting
(:func:`~contactmech.lcp.lemke_kernels.lu_solve`; a pivot below ``1e-13`` of the largest
entry counts as singular and the set is skipped). :func:`enumerate_kernel` is compiled
(numba ``njit``): ``solve(method="enumerate")``, the ``auto`` policy of :mod:`.policy` and
the compiled simulator's island solve all call it.

>>> import numpy as np
>>> z, code, tried = enumerate_kernel(np.array([[2.0, 1.0], [1.0, 2.0]]),
...                                   np.array([-5.0, -6.0]), 1e-9)
>>> np.round(z * 3, 12).tolist(), code, tried
([4.0, 7.0], 0, 4)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.lcp.certificate import certificate_kernel
from contactmech.lcp.lemke_kernels import lu_solve
from contactmech.lcp.result import CODE_NO_SOLUTION, CODE_SOLVED

__all__ = ["ENUMERATION_MAX_N", "enumerate_kernel"]

ENUMERATION_MAX_N = 16
"""Largest ``n`` enumeration accepts (``2^16`` bases, a few seconds)."""

_HUGE = 1e100  # a basic solution this large comes from a (numerically) singular M_SS


@njit(cache=True)
def enumerate_kernel(M: np.ndarray, q: np.ndarray, tol: float) -> tuple[np.ndarray, int, int]:
    """Try all ``2^n`` complementary bases; return ``(z, code, bases_tried)``.

    Parameters
    ----------
    M:
        ``(n, n)`` float64 matrix.
    q:
        ``(n,)`` float64 vector.
    tol:
        Relative residual a basic solution must not exceed.

    Returns
    -------
    z:
        ``(n,)`` the first solution found, or zeros.
    code:
        ``CODE_SOLVED`` or ``CODE_NO_SOLUTION``.
    bases_tried:
        Number of index sets examined.
    """
    n = q.shape[0]
    total = 1 << n
    z = np.zeros(n)
    w = np.empty(n)
    idx = np.empty(n, dtype=np.int64)
    for mask in range(total):
        m = 0
        for i in range(n):
            if (mask >> i) & 1 == 1:
                idx[m] = i
                m += 1
        S = np.empty((m, m))
        b = np.empty(m)
        for r in range(m):
            b[r] = -q[idx[r]]
            for c in range(m):
                S[r, c] = M[idx[r], idx[c]]
        if m > 0 and not lu_solve(S, b):
            continue
        huge = False
        for r in range(m):
            huge = huge or not abs(b[r]) < _HUGE
        if huge:
            continue
        z[:] = 0.0
        for r in range(m):
            z[idx[r]] = b[r]
        if certificate_kernel(M, q, z, w)[1] <= tol:
            return z, CODE_SOLVED, mask + 1
    return np.zeros(n), CODE_NO_SOLUTION, total
