"""TEMPORARY stand-in for contactmech.lcp.lemke_compiled (removed when branch lcp is merged)."""

from __future__ import annotations

import numpy as np
from numba import njit

TIE = 1e-12
PIV = 1e-12


@njit(cache=True)
def _leaving(T, col, rows, nrows, n):  # type: ignore[no-untyped-def]
    cand = rows[:nrows].copy()
    m = nrows
    rhs = T.shape[1] - 1
    for key_col in range(-1, n):
        j = rhs if key_col < 0 else key_col
        best = np.inf
        for u in range(m):
            r = cand[u]
            v = T[r, j] / col[r]
            if v < best:
                best = v
        lim = best + TIE * max(1.0, abs(best))
        mm = 0
        for u in range(m):
            r = cand[u]
            if T[r, j] / col[r] <= lim:
                cand[mm] = r
                mm += 1
        m = mm
        if m == 1:
            break
    return cand[0]


@njit(cache=True)
def lemke_compiled(M, q, d, max_pivots, warm_basis):  # type: ignore[no-untyped-def]
    n = q.shape[0]
    z = np.zeros(n)
    basic = np.zeros(n, dtype=np.bool_)
    if n == 0 or q.min() >= 0.0:
        return z, 0, 0, basic
    T = np.zeros((n, 2 * n + 2))
    for i in range(n):
        T[i, i] = 1.0
        for j in range(n):
            T[i, n + j] = -M[i, j]
        T[i, 2 * n] = -d[i]
        T[i, 2 * n + 1] = q[i]
    basis = np.arange(n)
    art = 2 * n
    rows = np.arange(n)
    col = np.empty(n)
    for i in range(n):
        col[i] = d[i]
    r0 = _leaving(T, col, rows, n, n)
    z0_row = r0
    leaving = basis[r0]
    _pivot(T, r0, art)
    basis[r0] = art
    pivots = 1
    entering = leaving + n
    code = 2
    while pivots < max_pivots:
        for i in range(n):
            col[i] = T[i, entering]
        thr = PIV * max(1.0, np.abs(col).max())
        nr = 0
        for i in range(n):
            if col[i] > thr:
                rows[nr] = i
                nr += 1
        if nr == 0:
            code = 1
            break
        r = -1
        if col[z0_row] > thr:
            best = np.inf
            for u in range(nr):
                v = T[rows[u], -1] / col[rows[u]]
                if v < best:
                    best = v
            if T[z0_row, -1] / col[z0_row] <= best + TIE * max(1.0, abs(best)):
                r = z0_row
        if r < 0:
            r = _leaving(T, col, rows, nr, n)
        leaving = basis[r]
        _pivot(T, r, entering)
        basis[r] = entering
        pivots += 1
        if leaving == art:
            code = 0
            break
        entering = leaving + n if leaving < n else leaving - n
    for r in range(n):
        b = basis[r]
        if n <= b < 2 * n:
            z[b - n] = T[r, -1]
            basic[b - n] = True
    return z, code, pivots, basic


@njit(cache=True)
def _pivot(T, r, e):  # type: ignore[no-untyped-def]
    p = T[r, e]
    for j in range(T.shape[1]):
        T[r, j] /= p
    for i in range(T.shape[0]):
        if i == r:
            continue
        f = T[i, e]
        if f != 0.0:
            for j in range(T.shape[1]):
                T[i, j] -= f * T[r, j]
        T[i, e] = 0.0
    T[r, e] = 1.0
