"""Compiled kernel of the batched closure tests, beside its pure-Python reference.

:func:`closure_kernel` decides a chunk of grasps, one after the other, exactly as
:func:`contactmech.grasp.closure.force_closure` decides one:

1. **Normalise** (scale-free, as the closure tests of :mod:`.closure`): lever arms ``r_i`` are taken
   about the contacts' centroid and divided by the characteristic length ``L`` (the largest
   distance from the centroid; contacts that all coincide have ``r = 0``). A soft contact's
   torsional capacity becomes ``torsion / L``. Coefficients at or below ``tol_friction``
   (torsion: relative to ``L``) count as 0, those above ``friction_cap`` as that
   (:meth:`~contactmech.tolerances.Tolerances.effective_mu`).
2. **Rank test**: singular values of the transmitted columns of ``G`` (normal; tangential
   when ``mu > 0``; torsional when ``torsion > 0``), by one-sided Jacobi (Hestenes 1958),
   which gives them to high relative accuracy; ``rank = #{s > tol_rank s_max}``.
3. **LP2 in generator form** (notes §2.2.3; :func:`~contactmech.grasp._programs.max_min_weight`)
   on the generator wrenches ``W`` (``(w, m)``)::

       max d  s.t.  W p = 0,  p >= d 1,  1^T p <= N,  p >= 0

   solved by a dense tableau simplex after the substitution ``p = q + d 1``. Every equality
   row has a zero right-hand side, so Gauss-Jordan pivots with complete pivoting on those
   rows give a feasible starting basis (no phase 1); phase 2 uses Dantzig's rule and falls
   back to Bland's rule (which cannot cycle) after a run of degenerate pivots.
4. **Re-check** ``|W p|`` and ``min p >= d`` as :mod:`.closure`'s ``_judge_lp`` does.

Polyhedral cones come in as *templates*: contact-frame generators are
``base + mu dmu + torsion dtor`` (each ``(k, g)``), taken from
:func:`contactmech.friction.cone_generators`, so the generators are those of :mod:`.closure`.

The kernel never raises on degenerate geometry: it writes a status code per grasp
(:data:`CLOSED`, :data:`RANK_DEFICIENT`, :data:`NO_INTERNAL_FORCE`, :data:`SOLVER_FAILED`).
``closure_kernel.py_func`` is the same function run by the interpreter: the reference path
the tests compare the compiled one with.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "CLOSED",
    "NO_INTERNAL_FORCE",
    "RANK_DEFICIENT",
    "SOLVER_FAILED",
    "closure_kernel",
]

CLOSED = 0
RANK_DEFICIENT = 1
NO_INTERNAL_FORCE = 2
SOLVER_FAILED = 3

#: Model codes: the ``batch_code`` of each :class:`~contactmech.cone_models.ConeModel`
#: (tests/core/test_cone_models.py checks that they agree).
FRICTIONLESS, HARD, SOFT = 0, 1, 2

_PIVOT_TOL = 1e-11  # entries below this (relative to the row scale) are never pivots
_COST_TOL = 1e-12  # reduced costs above -this count as optimal
_DEGENERATE_RUN = 20  # degenerate Dantzig pivots in a row before switching to Bland
_JACOBI_SWEEPS = 60


@njit(cache=True)
def _singular_values(a: np.ndarray, rows: int, cols: int, out: np.ndarray) -> None:
    """Singular values of ``a[:rows, :cols]`` into ``out[:rows]`` (one-sided Jacobi on rows).

    Overwrites ``a``. Rows are rotated pairwise until mutually orthogonal; their norms are
    then the singular values (Demmel & Veselić 1992 for the accuracy). Rows shorter than
    ``1e-16 |A|_F`` are left alone (their value is below any rank tolerance).
    """
    frobenius = 0.0  # invariant under the rotations
    for p in range(rows):
        for k in range(cols):
            frobenius += a[p, k] * a[p, k]
    negligible = 1e-32 * frobenius  # rows below 1e-16 |A|_F are zero for any rank test
    for _sweep in range(_JACOBI_SWEEPS):
        rotated = False
        for p in range(rows - 1):
            for q in range(p + 1, rows):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for k in range(cols):
                    alpha += a[p, k] * a[p, k]
                    beta += a[q, k] * a[q, k]
                    gamma += a[p, k] * a[q, k]
                if alpha <= negligible or beta <= negligible:
                    continue
                if abs(gamma) <= 1e-15 * np.sqrt(alpha) * np.sqrt(beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + math.hypot(1.0, zeta))
                c = 1.0 / np.sqrt(1.0 + t * t)
                s = c * t
                for k in range(cols):
                    ap = a[p, k]
                    aq = a[q, k]
                    a[p, k] = c * ap - s * aq
                    a[q, k] = s * ap + c * aq
        if not rotated:
            break
    for p in range(rows):
        total = 0.0
        for k in range(cols):
            total += a[p, k] * a[p, k]
        out[p] = np.sqrt(total)


@njit(cache=True)
def _pivot(t: np.ndarray, rows: int, cols: int, i: int, j: int) -> None:
    """Gauss-Jordan pivot of the tableau ``t[:rows, :cols]`` on entry ``(i, j)``."""
    inv = 1.0 / t[i, j]
    for k in range(cols):
        t[i, k] *= inv
    t[i, j] = 1.0
    for r in range(rows):
        if r == i:
            continue
        f = t[r, j]
        if f != 0.0:
            for k in range(cols):
                t[r, k] -= f * t[i, k]
            t[r, j] = 0.0


@njit(cache=True)
def _max_min_weight(
    wmat: np.ndarray, w: int, m: int, total: float, t: np.ndarray, basis: np.ndarray
) -> tuple[float, int, bool]:
    """LP2 ``max d : W p = 0, p >= d, 1^T p <= total, p >= 0`` on ``wmat[:w, :m]``.

    Tableau ``t`` (at least ``(w + 2, m + 3)``): rows ``0..w-1`` are ``W q + (W 1) d = 0``,
    row ``w`` is ``1^T q + m d + s = total``, row ``w + 1`` the objective; columns ``q``
    (``m``), ``d``, ``s``, right-hand side. Returns ``(d, pivots, ok)``; ``basis[i]`` is the
    basic column of row ``i`` (-1 for a row found redundant).
    """
    nc = m + 3
    nr = w + 2
    rhs = m + 2
    for i in range(nr):
        for k in range(nc):
            t[i, k] = 0.0
    for i in range(w):
        s = 0.0
        for j in range(m):
            t[i, j] = wmat[i, j]
            s += wmat[i, j]
        t[i, m] = s
    for j in range(m):
        t[w, j] = 1.0
    t[w, m] = float(m)
    t[w, m + 1] = 1.0
    t[w, rhs] = total
    t[w + 1, m] = -1.0
    for i in range(nr):
        basis[i] = -1
    basis[w] = m + 1
    scale = 0.0
    for i in range(w):
        for j in range(m + 1):
            scale = max(scale, abs(t[i, j]))
    if scale == 0.0:
        scale = 1.0
    piv_tol = _PIVOT_TOL * scale
    # phase 0: a basis for the equality rows (zero right-hand sides keep it feasible)
    for _ in range(w):
        best = 0.0
        bi = -1
        bj = -1
        for i in range(w):
            if basis[i] >= 0:
                continue
            for j in range(m + 1):
                v = abs(t[i, j])
                if v > best:
                    best = v
                    bi = i
                    bj = j
        if bi < 0 or best <= piv_tol:
            break
        _pivot(t, nr, nc, bi, bj)
        basis[bi] = bj
    for i in range(w):
        if basis[i] < 0:  # redundant row: numerically zero, drop it
            for k in range(nc):
                t[i, k] = 0.0
    # phase 2
    pivots = 0
    degenerate = 0
    limit = 50 * (m + w + 2)
    while pivots < limit:
        bland = degenerate >= _DEGENERATE_RUN
        enter = -1
        most = -_COST_TOL
        for j in range(m + 2):
            c = t[w + 1, j]
            if c < most:
                enter = j
                if bland:
                    break
                most = c
        if enter < 0:
            return max(t[w + 1, rhs], 0.0), pivots, True
        leave = -1
        best_ratio = np.inf
        for i in range(w + 1):
            if basis[i] < 0:
                continue
            a = t[i, enter]
            if a <= piv_tol:
                continue
            ratio = max(t[i, rhs], 0.0) / a
            if leave < 0 or ratio < best_ratio - 1e-13:
                leave = i
                best_ratio = ratio
            elif ratio <= best_ratio + 1e-13:
                if bland:
                    if basis[i] < basis[leave]:
                        leave = i
                elif a > t[leave, enter]:
                    leave = i
        if leave < 0:
            return 0.0, pivots, False  # unbounded: impossible for this LP, so a failure
        degenerate = degenerate + 1 if best_ratio <= 1e-13 else 0
        _pivot(t, nr, nc, leave, enter)
        basis[leave] = enter
        pivots += 1
    return 0.0, pivots, False


@njit(cache=True)
def closure_kernel(
    points: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray,
    torsion: np.ndarray,
    base: np.ndarray,
    dmu: np.ndarray,
    dtor: np.ndarray,
    model: int,
    tol_closure: float,
    tol_rank: float,
    tol_friction: float,
    friction_cap: float,
    tol_zero: float,
    d_out: np.ndarray,
    rank_out: np.ndarray,
    status_out: np.ndarray,
    iters_out: np.ndarray,
    resid_out: np.ndarray,
) -> None:
    """Closure verdicts of ``B`` grasps into the ``*_out`` arrays (``(B,)`` each).

    ``points``, ``normals``: ``(B, N, d)``, finite, normals nonzero; ``mu``, ``torsion``:
    ``(B, N)``; ``base``, ``dmu``, ``dtor``: ``(k, g)`` generator templates; ``model``: 0
    frictionless, 1 hard, 2 soft. ``d_out`` is float64, the others integer/float arrays.
    """
    nb, n, dim = points.shape
    w = 3 if dim == 2 else 6
    k_comp, g = base.shape
    m = n * g
    kmax = n * (dim + 1)
    gmat = np.zeros((w, kmax))
    sv = np.zeros(w)
    wmat = np.zeros((w, m))
    tab = np.zeros((w + 2, m + 3))
    basis = np.zeros(w + 2, dtype=np.int64)
    r = np.zeros((n, dim))
    unit = np.zeros((n, dim))
    t1 = np.zeros((n, dim))
    t2 = np.zeros((n, dim))
    mu_e = np.zeros(n)
    tor_e = np.zeros(n)
    f = np.zeros(3)
    p = np.zeros(m)
    for b in range(nb):
        # 1. normalise: unit normals, frames, lever arms about the centroid over L
        for i in range(n):
            length = 0.0
            for a in range(dim):
                length += normals[b, i, a] * normals[b, i, a]
            length = np.sqrt(length)
            for a in range(dim):
                unit[i, a] = normals[b, i, a] / length
            if dim == 2:
                t1[i, 0] = -unit[i, 1]
                t1[i, 1] = unit[i, 0]
            else:
                axis = 0
                for a in range(1, 3):
                    if abs(unit[i, a]) < abs(unit[i, axis]):
                        axis = a
                # t1 = n x e_axis, normalised; t2 = n x t1
                nx, ny, nz = unit[i, 0], unit[i, 1], unit[i, 2]
                ex = 1.0 if axis == 0 else 0.0
                ey = 1.0 if axis == 1 else 0.0
                ez = 1.0 if axis == 2 else 0.0
                ax = ny * ez - nz * ey
                ay = nz * ex - nx * ez
                az = nx * ey - ny * ex
                al = np.sqrt(ax * ax + ay * ay + az * az)
                ax, ay, az = ax / al, ay / al, az / al
                t1[i, 0], t1[i, 1], t1[i, 2] = ax, ay, az
                t2[i, 0] = ny * az - nz * ay
                t2[i, 1] = nz * ax - nx * az
                t2[i, 2] = nx * ay - ny * ax
        big = 0.0
        for i in range(n):
            for a in range(dim):
                big = max(big, abs(points[b, i, a]))
        spread = 0.0
        if big > 0.0:
            for a in range(dim):
                c = 0.0
                for i in range(n):
                    c += points[b, i, a] / big
                c /= n
                for i in range(n):
                    r[i, a] = points[b, i, a] / big - c
            for i in range(n):
                d2 = 0.0
                for a in range(dim):
                    d2 += r[i, a] * r[i, a]
                spread = max(spread, np.sqrt(d2))
        if spread > tol_zero:
            char_length = spread * big
            for i in range(n):
                for a in range(dim):
                    r[i, a] /= spread
        else:  # all contacts coincide: no lever arms
            char_length = big if big > 0.0 else 1.0
            for i in range(n):
                for a in range(dim):
                    r[i, a] = 0.0
        for i in range(n):
            mu_e[i] = 0.0
            if model != FRICTIONLESS and mu[b, i] > tol_friction:
                mu_e[i] = min(mu[b, i], friction_cap)
            tor_e[i] = 0.0
            if model == SOFT and torsion[b, i] > tol_friction * char_length:
                tor_e[i] = min(torsion[b, i] / char_length, friction_cap)
        # 2. rank of the transmitted columns of G
        cols = 0
        for i in range(n):
            for axis in range(dim if mu_e[i] > 0.0 else 1):
                for a in range(dim):
                    if axis == 0:
                        f[a] = unit[i, a]
                    elif axis == 1:
                        f[a] = t1[i, a]
                    else:
                        f[a] = t2[i, a]
                _wrench_column(r[i], f, 0.0, unit[i], dim, gmat, cols)
                cols += 1
            if tor_e[i] > 0.0:
                for a in range(dim):
                    f[a] = 0.0
                _wrench_column(r[i], f, tor_e[i], unit[i], dim, gmat, cols)
                cols += 1
        _singular_values(gmat, w, cols, sv)
        s_max = 0.0
        for a in range(w):
            s_max = max(s_max, sv[a])
        rank = 0
        if s_max > 0.0:
            for a in range(w):
                if sv[a] > tol_rank * s_max:
                    rank += 1
        rank_out[b] = rank
        d_out[b] = 0.0
        iters_out[b] = 0
        resid_out[b] = 0.0
        if rank < w:
            status_out[b] = RANK_DEFICIENT
            continue
        # 3. generator wrenches W and LP2
        col = 0
        for i in range(n):
            for kk in range(g):
                c0 = base[0, kk] + mu_e[i] * dmu[0, kk] + tor_e[i] * dtor[0, kk]
                c1 = 0.0
                c2 = 0.0
                c3 = 0.0
                if k_comp > 1:
                    c1 = base[1, kk] + mu_e[i] * dmu[1, kk] + tor_e[i] * dtor[1, kk]
                if k_comp > 2 and dim == 3:
                    c2 = base[2, kk] + mu_e[i] * dmu[2, kk] + tor_e[i] * dtor[2, kk]
                if k_comp > 3:
                    c3 = base[3, kk] + mu_e[i] * dmu[3, kk] + tor_e[i] * dtor[3, kk]
                for a in range(dim):
                    f[a] = c0 * unit[i, a] + c1 * t1[i, a]
                    if dim == 3:
                        f[a] += c2 * t2[i, a]
                _wrench_column(r[i], f, c3, unit[i], dim, wmat, col)
                col += 1
        d, pivots, ok = _max_min_weight(wmat, w, m, float(n), tab, basis)
        iters_out[b] = pivots
        if not ok:
            status_out[b] = SOLVER_FAILED
            continue
        # 4. re-check W p = 0 and p >= d (closure._judge_lp)
        for j in range(m):
            p[j] = d
        for i in range(w + 1):
            j = basis[i]
            if 0 <= j < m:
                p[j] += max(tab[i, m + 2], 0.0)
        p_max = 0.0
        p_min = np.inf
        for j in range(m):
            p_max = max(p_max, abs(p[j]))
            p_min = min(p_min, p[j])
        w_max = 0.0
        worst = 0.0
        for a in range(w):
            acc = 0.0
            for j in range(m):
                acc += wmat[a, j] * p[j]
                w_max = max(w_max, abs(wmat[a, j]))
            worst = max(worst, abs(acc))
        residual = worst / max(1.0, w_max * p_max)
        resid_out[b] = residual
        consistent = residual <= 1e-8 and p_min >= d - 1e-8 * max(1.0, d)
        d_out[b] = d
        if d > tol_closure and not consistent:
            status_out[b] = SOLVER_FAILED
            d_out[b] = d
        elif d > tol_closure:
            status_out[b] = CLOSED
        else:
            status_out[b] = NO_INTERNAL_FORCE


@njit(cache=True)
def _wrench_column(
    r: np.ndarray,
    f: np.ndarray,
    moment: float,
    n: np.ndarray,
    dim: int,
    out: np.ndarray,
    col: int,
) -> None:
    """Column ``col`` of ``out`` := the wrench ``(f, r x f + moment n)`` (planar: ``r x f``)."""
    if dim == 2:
        out[0, col] = f[0]
        out[1, col] = f[1]
        out[2, col] = r[0] * f[1] - r[1] * f[0]
        return
    out[0, col] = f[0]
    out[1, col] = f[1]
    out[2, col] = f[2]
    out[3, col] = r[1] * f[2] - r[2] * f[1] + moment * n[0]
    out[4, col] = r[2] * f[0] - r[0] * f[2] + moment * n[1]
    out[5, col] = r[0] * f[1] - r[1] * f[0] + moment * n[2]
