"""Lemke's method compiled with numba: the same path as :func:`~contactmech.lcp.lemke.lemke_kernel`.

:func:`lemke_warm_kernel` follows exactly the pivots of the pure-numpy reference
:func:`contactmech.lcp.lemke.lemke_kernel` (Lemke 1965; Cottle, Pang & Stone 1992, §4.4 and
§4.9 for the lexicographic rule): the same entering variables, the same ratio-test thresholds
and tie tolerances, the same lexicographic keys, hence the same pivot counts and the same
answers (the arithmetic of each pivot is the reference's, operation for operation).

What differs is the storage and the order of the work. The reference keeps the full
tableau ``B^{-1} [I, -M, -d, q]`` (``n x (2n + 2)``) and updates all of it at every pivot.
Here only the ``n + 1`` nonbasic columns and the right-hand side are kept (the condensed or
"exchange" tableau of Tucker; Cottle-Pang-Stone §4.1: a basic column is a unit vector, and a
pivot exchanges the labels of one row and one column), and a column is updated only when it
is read: a pivot needs just the entering column and the right-hand side, so each pivot is
recorded and a column, when it enters (or when the lexicographic test reads a column of
``B^{-1}``), catches up on the pivots it missed, entry by entry with the reference's
operations in the reference's order. On a random P-matrix of size 40 that is about a
quarter of the reference's multiply-adds; on the sparse Stewart-Trinkle LCPs of stacks, far
less. The lexicographic test reads the rows of ``B^{-1}`` (the columns of the ``w``
variables): a nonbasic ``w_j`` has its column in the condensed tableau, a basic one is the
unit vector of its row.

Warm start: given a guess of which ``z_i`` are basic (``warm_basis``), the complementary
basic solution ``M_BB z_B = -q_B``, ``z_N = 0`` is computed (one LU solve with partial
pivoting) and returned at once, with ``pivots = 0``, if ``z_B >= 0`` and
``w_N = (M z + q)_N >= 0`` within :data:`WARM_START_TOL` (relative, scaled as in
:mod:`contactmech.lcp.certificate`); otherwise Lemke's method runs from the start.

Compile time (numba compiles every function on first use, then caches it) is kept down by
few functions and no string-formatting code paths (an array slice assignment compiles
numba's string formatting for its error message); :func:`lemke_certified` goes through
:func:`lemke_warm_kernel`, so ``solve`` and the compiled simulator share one compiled kernel.

Variables are numbered as in the reference: ``w_i`` is ``i``, ``z_i`` is ``n + i`` and the
artificial ``z0`` is ``2n``.

>>> import numpy as np
>>> M = np.array([[2.0, 1.0], [1.0, 2.0]]); q = np.array([-5.0, -6.0])
>>> z, code, pivots, basis = lemke_warm_kernel(M, q, np.ones(2), 100, np.zeros(2, np.bool_))
>>> np.round(z * 3, 12).tolist(), int(code), int(pivots), basis.tolist()
([4.0, 7.0], 0, 3, [True, True])
>>> z, code, pivots, basis = lemke_warm_kernel(M, q, np.ones(2), 100, basis)
>>> int(pivots)  # the basis of the answer solves it again without pivoting
0
"""

from __future__ import annotations

import math

import numba
import numpy as np

from contactmech.lcp.certificate import certificate_kernel
from contactmech.lcp.lemke import LEMKE_PIVOT_TOL, LEMKE_TIE_TOL
from contactmech.lcp.result import CODE_ITERATION_LIMIT, CODE_RAY, CODE_SOLVED

__all__ = [
    "FLAG_M_NOT_FINITE",
    "FLAG_Q_NOT_FINITE",
    "FLAG_TRIVIAL",
    "FLAG_WARM",
    "FLAG_WARM_REJECTED",
    "FLAG_Z_NOT_FINITE",
    "WARM_START_TOL",
    "lemke_certified",
    "lemke_warm_kernel",
    "lu_solve",
    "warm_start",
]

WARM_START_TOL = 1e-12
"""Relative tolerance of the warm-start check: ``z_B >= -tol s_z`` and ``w_N >= -tol s_w``
with ``s_z = max(1, |z|_inf)``, ``s_w = max(1, |q|_inf, |M|_inf |z|_inf)``."""

_SINGULAR_TOL = 1e-13
"""An LU pivot below this times the largest entry of ``M_BB`` makes the warm basis singular."""


@numba.njit(cache=True)
def lu_solve(A: np.ndarray, b: np.ndarray) -> bool:
    """Solve ``A x = b`` in place (``b`` becomes ``x``) by LU with partial pivoting.

    ``A`` ``(m, m)`` is overwritten. Returns False (and leaves garbage) if ``A`` is singular
    to working precision.
    """
    m = b.shape[0]
    scale = 0.0
    for i in range(m):
        for j in range(m):
            a = abs(A[i, j])
            if a > scale:
                scale = a
    if scale == 0.0:
        return False
    for k in range(m):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, m):
            a = abs(A[i, k])
            if a > big:
                big = a
                p = i
        if big <= _SINGULAR_TOL * scale:
            return False
        if p != k:
            for j in range(m):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            b[k], b[p] = b[p], b[k]
        inv = 1.0 / A[k, k]
        for i in range(k + 1, m):
            f = A[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, m):
                    A[i, j] -= f * A[k, j]
                b[i] -= f * b[k]
    for k in range(m - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, m):
            s -= A[k, j] * b[j]
        b[k] = s / A[k, k]
    return True


@numba.njit(cache=True)
def warm_start(M: np.ndarray, q: np.ndarray, warm_basis: np.ndarray, z: np.ndarray) -> bool:
    """Try the complementary basis ``warm_basis`` (``(n,)`` bool, True: ``z_i`` basic).

    Writes ``z`` (``(n,)``) and returns True if ``M_BB z_B = -q_B`` is solvable with
    ``z_B >= 0`` and ``w_N >= 0`` within :data:`WARM_START_TOL`; slightly negative entries
    of ``z_B`` are then set to 0. Returns False (``z`` undefined) otherwise.
    """
    n = q.shape[0]
    idx = np.empty(n, np.int64)
    m = 0
    for i in range(n):
        if warm_basis[i]:
            idx[m] = i
            m += 1
    A = np.empty((m, m))
    b = np.empty(m)
    for a in range(m):
        ia = idx[a]
        b[a] = -q[ia]
        for c in range(m):
            A[a, c] = M[ia, idx[c]]
    if not lu_solve(A, b):
        return False
    z_norm = 0.0
    for a in range(m):
        if abs(b[a]) > z_norm:
            z_norm = abs(b[a])
    if not z_norm < np.inf:  # NaN or overflow
        return False
    s_z = max(1.0, z_norm)
    for a in range(m):
        if b[a] < -WARM_START_TOL * s_z:
            return False
    q_norm = 0.0
    m_norm = 0.0
    for i in range(n):
        q_norm = max(q_norm, abs(q[i]))
        row = 0.0
        for j in range(n):
            row += abs(M[i, j])
        m_norm = max(m_norm, row)
    s_w = max(1.0, q_norm, m_norm * z_norm)
    for i in range(n):
        z[i] = 0.0
    for a in range(m):
        z[idx[a]] = max(0.0, b[a])
    for i in range(n):
        if not warm_basis[i]:
            w = q[i]
            for a in range(m):
                w += M[i, idx[a]] * z[idx[a]]
            if w < -WARM_START_TOL * s_w:
                return False
    return True


@numba.njit(cache=True)
def _catch_up(
    C: np.ndarray,
    slot: int,
    current: np.ndarray,
    recorded: int,
    M: np.ndarray,
    var: int,
    eta_row: np.ndarray,
    eta_pivot: np.ndarray,
    eta_factor: np.ndarray,
) -> None:
    """Bring column ``slot`` of ``C`` up to date with the ``recorded`` pivots.

    A ``z_j`` column never read yet (``current = -1``) starts as ``-M[:, j]`` (the column of
    the initial tableau; ``w`` and ``z0`` columns start filled). Each missed pivot ``t`` then
    does what the reference's pivot does to this column: row ``r`` divided by the pivot,
    every other row ``i`` minus ``f_i`` times it (``f``: the entering column before the
    pivot, ``f_r = 0``).
    """
    n = C.shape[1]
    x = C[slot]
    start = current[slot]
    if start < 0:
        j = var - n
        for i in range(n):
            x[i] = -M[i, j]
        start = 0
    t = start
    while t + 1 < recorded:
        # two pivots in one pass over x, each entry still updated first by pivot t, then
        # by pivot t + 1: entry r2 of pivot t + 1 is needed first, so it is done ahead
        r1 = eta_row[t]
        r2 = eta_row[t + 1]
        f1 = eta_factor[t]
        f2 = eta_factor[t + 1]
        xr1 = x[r1] / eta_pivot[t]
        xr2 = (xr1 if r2 == r1 else x[r2] - f1[r2] * xr1) / eta_pivot[t + 1]
        x[r1] = xr1  # f1[r1] = 0: the pass below keeps it, then applies pivot t + 1
        for i in range(n):
            x[i] = (x[i] - f1[i] * xr1) - f2[i] * xr2
        x[r2] = xr2  # f2[r2] = 0: the pass left the value before the division
        t += 2
    if t < recorded:
        r = eta_row[t]
        xr = x[r] / eta_pivot[t]
        x[r] = xr
        f = eta_factor[t]
        for i in range(n):
            x[i] -= f[i] * xr
    current[slot] = recorded


@numba.njit(cache=True)
def _lemke_pivoting(
    M: np.ndarray, q: np.ndarray, d: np.ndarray, max_pivots: int, z: np.ndarray, basis: np.ndarray
) -> tuple[int, int]:
    """Lemke's path from the start (``min q < 0`` assumed); fills ``z`` and ``basis``.

    Storage: the ``n + 1`` nonbasic columns of the condensed tableau, column-major in
    ``C`` (slot ``c`` holds the variable ``collabel[c]``), and the right-hand side ``rhs``.
    A pivot needs only ``rhs`` and the entering column, so the other columns are updated
    lazily: each pivot is recorded (row, pivot, entering column) and a column catches up on
    the pivots it missed when it is next read (:func:`_catch_up`). Every entry still goes
    through the reference's operations in the reference's order, so the values are the
    same; the work drops from ``n (n + 2)`` per pivot to ``n`` per pivot a read column
    missed. After ``n + 2`` recorded pivots every column catches up and the record restarts.
    """
    n = q.shape[0]
    artificial = 2 * n
    cap = n + 2
    # two allocations for all the work space (allocating is a good part of a small solve)
    work = np.empty((n + 1) * n + cap * n + cap + 3 * n)
    C = work[: (n + 1) * n].reshape((n + 1, n))
    at = (n + 1) * n
    eta_factor = work[at : at + cap * n].reshape((cap, n))
    at += cap * n
    eta_pivot = work[at : at + cap]
    rhs = work[at + cap : at + cap + n]
    key = work[at + cap + n : at + cap + 2 * n]
    col = work[at + cap + 2 * n :]
    labels = np.empty(8 * n + 4 + cap, np.int64)
    rowlabel = labels[:n]
    collabel = labels[n : 2 * n + 1]
    rowpos = labels[2 * n + 1 : 4 * n + 2]
    colpos = labels[4 * n + 2 : 6 * n + 3]
    cand = labels[6 * n + 3 : 7 * n + 3]
    current = labels[7 * n + 3 : 8 * n + 4]  # recorded pivots each slot has had (-1: none)
    eta_row = labels[8 * n + 4 :]
    for i in range(n):
        C[n, i] = -d[i]
        rhs[i] = q[i]
    current[:] = -1
    current[n] = 0
    recorded = int(current[n])  # 0, typed as a run-time integer (a literal 0 would compile twice)
    rowpos[:] = -1
    colpos[:] = -1
    for i in range(n):
        rowlabel[i] = i  # w_i basic in row i
        rowpos[i] = i
        collabel[i] = n + i
        colpos[n + i] = i
    collabel[n] = artificial
    colpos[artificial] = n

    pivots = 0
    entering = artificial
    code = CODE_ITERATION_LIMIT
    while pivots < max_pivots:
        c = colpos[entering]
        _catch_up(C, c, current, recorded, M, entering, eta_row, eta_pivot, eta_factor)
        x = C[c]
        r = -1
        if pivots == 0:
            # z0 enters; the lexicographically smallest [q_i, e_i] / d_i leaves (every row is
            # a candidate, the keys divide by d): then every w_i = q_i + d_i z0 >= 0
            ncand = n
            for i in range(n):
                cand[i] = i
                col[i] = d[i]
        else:
            big = 0.0
            for i in range(n):
                col[i] = x[i]
                big = max(big, abs(x[i]))
            threshold = LEMKE_PIVOT_TOL * max(1.0, big)
            ncand = 0
            best = np.inf
            for i in range(n):
                if col[i] > threshold:
                    cand[ncand] = i
                    ncand += 1
                    ratio = rhs[i] / col[i]
                    if ratio < best:
                        best = ratio
            if ncand == 0:
                code = CODE_RAY
                break
            bound = best + LEMKE_TIE_TOL * max(1.0, abs(best))
            z0_row = rowpos[artificial]
            if col[z0_row] > threshold and rhs[z0_row] / col[z0_row] <= bound:
                r = z0_row  # z0 leaves if it ties in the first key
            else:
                kept = 0
                for a in range(ncand):
                    i = cand[a]
                    if rhs[i] / col[i] <= bound:
                        cand[kept] = i
                        kept += 1
                ncand = kept
                if ncand == 1:
                    r = cand[0]
        if r < 0:
            # a tie (or the first pivot): the reference's lexicographic test. Keys rhs / col,
            # then the rows of B^-1 (the columns of w_0..w_{n-1}) over col; each key keeps
            # the rows within the tie tolerance of its minimum.
            for key_col in range(-1, n):
                w_slot = -1
                if key_col >= 0:
                    w_slot = colpos[key_col]
                    if w_slot >= 0:  # nonbasic w: its column, brought up to date
                        _catch_up(
                            C, w_slot, current, recorded, M, key_col, eta_row, eta_pivot, eta_factor
                        )
                best = np.inf
                for a in range(ncand):
                    i = cand[a]
                    if key_col < 0:
                        k = rhs[i] / col[i]
                    elif w_slot >= 0:
                        k = C[w_slot, i] / col[i]
                    else:  # basic w: a unit column
                        k = (1.0 if rowpos[key_col] == i else 0.0) / col[i]
                    key[a] = k
                    if k < best:
                        best = k
                bound = best + LEMKE_TIE_TOL * max(1.0, abs(best))
                kept = 0
                for a in range(ncand):
                    if key[a] <= bound:
                        cand[kept] = cand[a]
                        kept += 1
                ncand = kept
                if ncand == 1:
                    break
            r = cand[0]
        # the pivot on (r, c): record it, update rhs, and give slot c the leaving column
        p = x[r]
        inv = 1.0 / p
        f = eta_factor[recorded]
        for i in range(n):
            f[i] = x[i]
        f[r] = 0.0
        eta_row[recorded] = r
        eta_pivot[recorded] = p
        rr = rhs[r] / p
        rhs[r] = rr
        for i in range(n):
            rhs[i] -= f[i] * rr
        for i in range(n):
            x[i] = 0.0 - f[i] * inv
        x[r] = inv
        recorded += 1
        current[c] = recorded
        if recorded == cap:  # every column catches up; the record restarts
            for slot in range(n + 1):
                _catch_up(
                    C, slot, current, recorded, M, collabel[slot], eta_row, eta_pivot, eta_factor
                )
                current[slot] = 0
            recorded = 0
        leaving = rowlabel[r]
        rowlabel[r] = entering
        collabel[c] = leaving
        rowpos[entering] = r
        colpos[entering] = -1
        rowpos[leaving] = -1
        colpos[leaving] = c
        pivots += 1
        if leaving == artificial:
            code = CODE_SOLVED
            break
        entering = leaving + n if leaving < n else leaving - n
    for i in range(n):
        z[i] = 0.0
        basis[i] = False
    for r in range(n):
        b = rowlabel[r]
        if n <= b < 2 * n:
            z[b - n] = rhs[r]
            basis[b - n] = True
    return code, pivots


@numba.njit(cache=True)
def lemke_warm_kernel(
    M: np.ndarray, q: np.ndarray, d: np.ndarray, max_pivots: int, warm_basis: np.ndarray
) -> tuple[np.ndarray, int, int, np.ndarray]:
    """Solve ``LCP(M, q)`` by Lemke's method, optionally warm-started; compiled.

    Parameters
    ----------
    M:
        ``(n, n)`` float64, C-contiguous.
    q:
        ``(n,)`` float64.
    d:
        ``(n,)`` float64 covering vector, every entry ``> 0``.
    max_pivots:
        Pivot limit (the first pivot, on ``z0``, counts).
    warm_basis:
        ``(n,)`` bool: True where ``z_i`` is guessed basic; all False (or empty): no guess.

    Returns
    -------
    z:
        ``(n,)`` the answer (a solution when ``code == CODE_SOLVED``).
    code:
        ``CODE_SOLVED``, ``CODE_RAY`` or ``CODE_ITERATION_LIMIT`` (:mod:`.result`).
    pivots:
        Pivots made (0 for ``q >= 0`` and for an accepted warm start).
    basis:
        ``(n,)`` bool, which ``z_i`` are basic in the final basis (for the next warm start).
    """
    n = q.shape[0]
    z = np.zeros(n)
    basis = np.zeros(n, np.bool_)
    q_min = np.inf
    for i in range(n):
        q_min = min(q_min, q[i])
    if n == 0 or q_min >= 0.0:
        return z, CODE_SOLVED, 0, basis
    guessed = False
    for i in range(warm_basis.shape[0]):
        if warm_basis[i]:
            guessed = True
            break
    if guessed and warm_start(M, q, warm_basis, z):
        for i in range(n):
            basis[i] = warm_basis[i]
        return z, CODE_SOLVED, 0, basis
    code, pivots = _lemke_pivoting(M, q, d, max_pivots, z, basis)
    return z, code, pivots, basis


FLAG_M_NOT_FINITE = 1
""":func:`lemke_certified` flag: ``M`` has a NaN or an infinity (nothing was solved)."""
FLAG_Q_NOT_FINITE = 2
"""``q`` has a NaN or an infinity (nothing was solved)."""
FLAG_TRIVIAL = 4
"""``q >= 0`` (or ``n = 0``): ``z = 0`` without pivoting."""
FLAG_WARM = 8
"""The warm basis was given and accepted (no pivots)."""
FLAG_WARM_REJECTED = 16
"""A warm basis was given, failed its check, and Lemke's method ran from the start."""
FLAG_Z_NOT_FINITE = 32
"""The final iterate was not finite and was replaced by zeros."""


@numba.njit(cache=True)
def lemke_certified(
    M: np.ndarray,
    q: np.ndarray,
    d: np.ndarray,
    max_pivots: int,
    warm_basis: np.ndarray,
    zw: np.ndarray,
    basis: np.ndarray,
) -> tuple[int, int, float, float, float, int]:
    """Input check, :func:`lemke_warm_kernel` and the certificate, in one compiled call.

    ``d`` may be empty (the covering vector ``e``) and ``warm_basis`` empty (no guess). The
    answer is written into ``zw`` (``(2n,)`` float: ``z`` then ``w = M z + q``) and ``basis``
    (``(n,)`` bool), output arrays given by the caller (returning new arrays to Python costs
    more than allocating them there). Returns ``(code, pivots, r, rho, projection_error,
    flags)``: the certificate of :func:`contactmech.lcp.certificate.certificate_kernel`,
    and ``flags`` a sum of the ``FLAG_*`` constants of this module.
    """
    n = q.shape[0]
    z = zw[:n]
    w = zw[n:]
    flags = 0
    bad = False  # x - x is 0 for a finite x, NaN otherwise: a branch-free, vectorisable test
    for i in range(n):
        for j in range(n):
            bad |= M[i, j] - M[i, j] != 0.0
    if bad:
        flags |= FLAG_M_NOT_FINITE
    for i in range(n):
        if not math.isfinite(q[i]):
            flags |= FLAG_Q_NOT_FINITE
    if flags != 0:
        return CODE_SOLVED, 0, 0.0, 0.0, 0.0, flags
    if d.shape[0] == 0:
        d = np.ones(n)
    # through the public kernel, so that its compiled code is shared with other callers
    z_out, code, pivots, basis_out = lemke_warm_kernel(M, q, d, max_pivots, warm_basis)
    for i in range(n):  # (a loop: slice assignment would compile numba's string formatting)
        z[i] = z_out[i]
        basis[i] = basis_out[i]
    q_min = np.inf
    for i in range(n):
        q_min = min(q_min, q[i])
    if n == 0 or q_min >= 0.0:
        flags |= FLAG_TRIVIAL
    else:
        for i in range(warm_basis.shape[0]):
            if warm_basis[i]:  # a guess was given
                flags |= FLAG_WARM if pivots == 0 else FLAG_WARM_REJECTED
                break
    for i in range(n):
        if not math.isfinite(z[i]):
            flags |= FLAG_Z_NOT_FINITE
    if flags & FLAG_Z_NOT_FINITE:
        z[:] = 0.0
    r, rho, proj = certificate_kernel(M, q, z, w)
    return code, pivots, r, rho, proj, flags


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
lemke_compiled = lemke_warm_kernel
