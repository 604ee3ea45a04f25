"""Lemke's complementary pivoting method with lexicographic degeneracy resolution.

Lemke (1965); the form used here is that of Cottle, Pang & Stone, *The Linear
Complementarity Problem* (1992), §4.4, and Murty, *Linear Complementarity, Linear and
Nonlinear Programming* (1988), ch. 2. With an artificial variable ``z0 >= 0`` and a covering
vector ``d > 0`` the augmented system

    w - M z - d z0 = q,    w, z, z0 >= 0,    w_i z_i = 0

starts from the almost complementary basis ``w = q + d z0`` with ``z0 = max_i(-q_i / d_i)``
and pivots: the variable that entered last has its complement enter next, and the minimum
ratio test picks the variable that leaves. The path ends when ``z0`` leaves (a solution) or
when no variable blocks the entering one (a secondary ray: Lemke's method gives no answer;
for copositive-plus ``M`` this proves the LCP infeasible, Cottle-Pang-Stone Thm. 4.4.13).

Degeneracy: ties in the ratio test are broken lexicographically — among the tied rows, the
one whose row of ``[B^{-1} q, B^{-1}] / col_i`` is lexicographically smallest leaves
(Cottle-Pang-Stone §4.9). The rows of ``B^{-1}`` are independent, so the choice is unique and
no basis repeats: the method cannot cycle. When ``z0`` is among the rows tied in the first
key it leaves at once (this ends the path; ``z0 = 0`` then).

The tableau ``B^{-1} [I, -M, -d, q]`` is stored densely; a pivot is one rank-one update
(``O(n^2)``). Columns ``0..n-1`` of the tableau hold ``B^{-1}`` itself, which is what the
lexicographic test reads.

This is the readable reference and the test oracle only: ``solve`` and the compiled
simulator run :func:`~contactmech.lcp.lemke_kernels.lemke_warm_kernel`, the one implementation
the library executes, which ``tests/lcp/test_lcp_compiled.py`` checks against this function
pivot by pivot (same pivots, same answers). The tolerances :data:`LEMKE_PIVOT_TOL`,
:data:`LEMKE_TIE_TOL` and :func:`default_max_pivots` are defined here once and read by both.

>>> import numpy as np
>>> z, code, pivots = lemke_kernel(np.array([[2.0, 1.0], [1.0, 2.0]]),
...                                np.array([-5.0, -6.0]), np.ones(2), 100)
>>> np.round(z * 3, 12).tolist(), code, pivots
([4.0, 7.0], 0, 3)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.lcp.result import CODE_ITERATION_LIMIT, CODE_RAY, CODE_SOLVED

__all__ = ["LEMKE_PIVOT_TOL", "LEMKE_TIE_TOL", "default_max_pivots", "lemke_kernel"]

LEMKE_PIVOT_TOL = 1e-12
"""A column entry counts as positive in the ratio test when it exceeds this times the
largest absolute entry of the column (smaller pivots would amplify rounding errors)."""

LEMKE_TIE_TOL = 1e-12
"""Two ratios ``a <= b`` tie when ``b - a <= LEMKE_TIE_TOL * max(1, |a|)``."""


@njit(cache=True)
def default_max_pivots(n: int) -> int:
    """Pivot limit used when none is given: ``max(10000, 100 n)``.

    Lemke's method usually needs ``O(n)`` pivots; Murty's example needs ``2^n``. Compiled,
    so that ``lcp.solve`` and the compiled simulator's island solve share it.
    """
    return max(10_000, 100 * n)


def _leaving_row(T: np.ndarray, col: np.ndarray, rows: np.ndarray, n: int) -> int:
    """Lexicographic minimum ratio test over the candidate ``rows`` (where ``col > 0``).

    Keys, in order: ``T[i, rhs] / col_i`` then ``T[i, j] / col_i`` for ``j = 0..n-1``
    (the rows of ``B^{-1}``); each key keeps the rows within the tie tolerance of its minimum.
    """
    cand = rows
    rhs = T.shape[1] - 1
    for key_col in range(-1, n):
        j = rhs if key_col < 0 else key_col
        key = T[cand, j] / col[cand]
        best = key.min()
        cand = cand[key <= best + LEMKE_TIE_TOL * max(1.0, abs(best))]
        if cand.shape[0] == 1:
            break
    return int(cand[0])


def _pivot(T: np.ndarray, r: int, e: int) -> None:
    """Gauss-Jordan pivot of the tableau ``T`` on row ``r``, column ``e`` (in place)."""
    T[r] /= T[r, e]
    factors = T[:, e].copy()
    factors[r] = 0.0
    T -= np.outer(factors, T[r])
    T[:, e] = 0.0
    T[r, e] = 1.0


def _basic_z(T: np.ndarray, basis: np.ndarray, n: int) -> np.ndarray:
    """The ``z`` part of the current basic solution (``z0`` and ``w`` dropped)."""
    z = np.zeros(n)
    rhs = T.shape[1] - 1
    for r in range(n):
        b = basis[r]
        if n <= b < 2 * n:
            z[b - n] = T[r, rhs]
    return z


def lemke_kernel(
    M: np.ndarray, q: np.ndarray, d: np.ndarray, max_pivots: int
) -> tuple[np.ndarray, int, int]:
    """Solve ``LCP(M, q)`` by Lemke's method; return ``(z, code, pivots)``.

    Parameters
    ----------
    M:
        ``(n, n)`` float matrix (any: Lemke's method needs no symmetry).
    q:
        ``(n,)`` float vector.
    d:
        ``(n,)`` covering vector, every entry ``> 0``.
    max_pivots:
        Pivot limit (the first pivot, on ``z0``, counts).

    Returns
    -------
    z:
        ``(n,)`` the basic ``z`` at the end (a solution when ``code == CODE_SOLVED``).
    code:
        ``CODE_SOLVED``, ``CODE_RAY`` or ``CODE_ITERATION_LIMIT``.
    pivots:
        Number of pivots made.
    """
    n = q.shape[0]
    if n == 0 or float(np.min(q)) >= 0.0:
        return np.zeros(n), CODE_SOLVED, 0
    # columns: w_0..w_{n-1}, z_0..z_{n-1}, z0, rhs
    T = np.zeros((n, 2 * n + 2))
    for i in range(n):
        T[i, i] = 1.0
    T[:, n : 2 * n] = -M
    T[:, 2 * n] = -d
    T[:, 2 * n + 1] = q
    basis = np.arange(n)
    artificial = 2 * n
    # first pivot: z0 enters; the row of the lexicographically smallest [q_i, e_i] / d_i
    # leaves, which makes every w_i = q_i + d_i z0 >= 0. z0 then stays in that row.
    z0_row = _leaving_row(T, d, np.arange(n), n)
    leaving = int(basis[z0_row])
    _pivot(T, z0_row, artificial)
    basis[z0_row] = artificial
    pivots = 1
    entering = leaving + n  # complement of w_r is z_r
    while pivots < max_pivots:
        col = T[:, entering]
        threshold = LEMKE_PIVOT_TOL * max(1.0, np.abs(col).max())
        rows = np.flatnonzero(col > threshold)
        if rows.shape[0] == 0:
            return _basic_z(T, basis, n), CODE_RAY, pivots
        r = -1
        if col[z0_row] > threshold:  # z0 leaves if it ties in the first key
            ratios = T[rows, -1] / col[rows]
            best = ratios.min()
            if T[z0_row, -1] / col[z0_row] <= best + LEMKE_TIE_TOL * max(1.0, abs(best)):
                r = z0_row
        if r < 0:
            r = _leaving_row(T, col, rows, n)
        leaving = int(basis[r])
        _pivot(T, r, entering)
        basis[r] = entering
        pivots += 1
        if leaving == artificial:
            return _basic_z(T, basis, n), CODE_SOLVED, pivots
        entering = leaving + n if leaving < n else leaving - n
    return _basic_z(T, basis, n), CODE_ITERATION_LIMIT, pivots
