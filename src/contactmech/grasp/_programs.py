"""The optimisation kernels behind the closure tests: pure functions on arrays.

* :func:`max_min_weight` -- LP1/LP2 in generator form (notes §2.2.2-2.2.3):
  ``max d  s.t.  W p = 0,  p >= d 1,  1^T p <= N,  p >= 0``. ``W`` holds the wrench-cone
  generators (each with unit normal component), so ``1^T p`` is the total normal force and
  ``d*`` is the smallest generator weight of the best internal force. For frictionless
  generators this is exactly LP1; for polyhedral cones it is LP2 with the facet form
  ``F f - 1 d >= 0`` replaced by the equivalent generator form (``d* > 0`` in one iff in the
  other; in the plane the facet form's optimum is ``2 mu / sqrt(1 + mu^2)`` times ours).
* :func:`max_structural_force` -- LP3: ``max d  s.t.  G f = 0,  T f = 0,  f_n >= d,
  1^T f_n <= N`` (errata: ``d* > 0`` means a structural internal force exists).
* :func:`max_conic_margin` -- the same as LP2 with the exact cones, a second-order-cone
  program solved by Clarabel.

Each returns a :class:`ProgramAnswer` (optimum ``d``, primal point ``x``, ``optimal``,
``iterations``, solver ``message``).
"""

from __future__ import annotations

from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from contactmech.cone_models import ConicBlock

__all__ = [
    "ConicContact",
    "ProgramAnswer",
    "max_conic_margin",
    "max_min_weight",
    "max_structural_force",
]

_HIGHS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


@dataclass(frozen=True)
class ProgramAnswer:
    """Raw answer of one kernel: optimum ``d``, the primal point ``x`` and solver facts."""

    d: float
    x: np.ndarray
    optimal: bool
    iterations: int
    message: str


def max_min_weight(W: np.ndarray, total: float) -> ProgramAnswer:
    """LP1/LP2 in generator form. ``W``: ``(w, m)`` generator wrenches; ``x = p``, ``(m,)``.

    >>> W = np.array([[1.0, -1.0], [0.0, 0.0], [0.0, 0.0]])
    >>> round(max_min_weight(W, 2.0).d, 9)
    1.0
    """
    w, m = W.shape
    c = np.zeros(m + 1)
    c[-1] = -1.0
    a_ub = np.vstack([np.hstack([-np.eye(m), np.ones((m, 1))]), np.append(np.ones(m), 0.0)])
    b_ub = np.append(np.zeros(m), total)
    a_eq = np.hstack([W, np.zeros((w, 1))])
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=a_eq,
        b_eq=np.zeros(w),
        bounds=(0, None),
        method="highs",
        options=_HIGHS,
    )
    if res.status != 0 or res.x is None:
        return ProgramAnswer(0.0, np.zeros(m), False, int(getattr(res, "nit", 0)), res.message)
    return ProgramAnswer(float(res.x[-1]), res.x[:m], True, int(res.nit), res.message)


def max_structural_force(
    G: np.ndarray, T: np.ndarray, normal_index: np.ndarray, total: float
) -> ProgramAnswer:
    """LP3. ``G``: ``(w, K)``; ``T``: ``(j, K)`` joint-torque map; ``normal_index``: ``(N,)``.

    Variables: contact-frame forces ``f`` (free, ``(K,)``) and ``d``.
    """
    w, k = G.shape
    n = normal_index.shape[0]
    c = np.zeros(k + 1)
    c[-1] = -1.0
    pick = np.zeros((n, k))
    pick[np.arange(n), normal_index] = 1.0
    a_ub = np.vstack([np.hstack([-pick, np.ones((n, 1))]), np.append(pick.sum(axis=0), 0.0)])
    b_ub = np.append(np.zeros(n), total)
    a_eq = np.hstack([np.vstack([G, T]), np.zeros((w + T.shape[0], 1))])
    bounds = [(None, None)] * k + [(0, None)]
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=a_eq,
        b_eq=np.zeros(a_eq.shape[0]),
        bounds=bounds,
        method="highs",
        options=_HIGHS,
    )
    if res.status != 0 or res.x is None:
        return ProgramAnswer(0.0, np.zeros(k), False, int(getattr(res, "nit", 0)), res.message)
    return ProgramAnswer(float(res.x[-1]), res.x[:k], True, int(res.nit), res.message)


@dataclass(frozen=True)
class ConicContact:
    """What the conic program needs of a contact: the index ``start`` of its ``f_n`` in
    ``f`` and its model's exact cone as a :class:`~contactmech.cone_models.ConicBlock`."""

    start: int
    block: ConicBlock


def _lift(m: np.ndarray, aux: int, place: tuple[int, int, int, int]) -> np.ndarray:
    """Rows ``m`` on one contact's ``z = (g, a)`` as rows on ``x``.

    ``place``: index of the contact's ``f_n``, of its first auxiliary variable, of ``d``,
    and the length of ``x``; ``g = f - d e_n``.
    """
    start, first_aux, di, nvar = place
    size = m.shape[1] - aux
    rows = np.zeros((m.shape[0], nvar))
    rows[:, start : start + size] = m[:, :size]
    rows[:, di] = -m[:, 0]
    rows[:, first_aux : first_aux + aux] = m[:, size:]
    return rows


def max_conic_margin(G: np.ndarray, contacts: list[ConicContact], total: float) -> ProgramAnswer:
    """``max d  s.t.  G f = 0,  f_i - d e_n in K_i (exact cones),  sum f_n <= N``.

    Each contact's cone ``K_i`` comes from its model as conic rows on ``z_i = (g_i, a_i)``,
    ``g_i = f_i - d e_n`` and ``a_i`` the model's auxiliary variables (the linear soft cone
    needs one). Variables ``x = (f, d, a_1, ..., a_N)``; returns ``x`` as well.
    Clarabel form: ``b - A x`` in the product cone; a row ``m . z_i`` becomes ``-m`` in ``A``.
    """
    w, k = G.shape
    nvar = k + 1 + sum(c.block.aux for c in contacts)
    di = k
    zero_rows: list[np.ndarray] = [np.hstack([G, np.zeros((w, nvar - k))])]
    r = np.zeros(nvar)
    r[di] = 1.0  # d >= 0
    nonneg: list[np.ndarray] = [r[None, :]]
    socs: list[np.ndarray] = []
    slot = k + 1
    for c in contacts:
        place = (c.start, slot, di, nvar)
        slot += c.block.aux
        zero_rows.append(_lift(c.block.zero, c.block.aux, place))
        nonneg.append(_lift(c.block.nonneg, c.block.aux, place))
        socs += [_lift(m, c.block.aux, place) for m in c.block.socs]
    total_row = np.zeros(nvar)
    for c in contacts:
        total_row[c.start] = -1.0  # N - sum f_n >= 0
    nonneg_rows = np.vstack([*nonneg, total_row[None, :]])
    nonneg_b = np.zeros(nonneg_rows.shape[0])
    nonneg_b[-1] = total
    a_zero = np.vstack(zero_rows)
    A = -np.vstack([a_zero, nonneg_rows, *socs])
    b = np.concatenate([np.zeros(a_zero.shape[0]), nonneg_b] + [np.zeros(s.shape[0]) for s in socs])
    cones = [clarabel.ZeroConeT(a_zero.shape[0]), clarabel.NonnegativeConeT(len(nonneg_b))]
    cones += [clarabel.SecondOrderConeT(s.shape[0]) for s in socs]
    q = np.zeros(nvar)
    q[di] = -1.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = 1e-10
    settings.tol_gap_rel = 1e-10
    settings.tol_feas = 1e-10
    solver = clarabel.DefaultSolver(
        sp.csc_matrix((nvar, nvar)), q, sp.csc_matrix(A), b, cones, settings
    )
    sol = solver.solve()
    status = str(sol.status)
    x = np.asarray(sol.x, dtype=float)
    ok = (
        status in ("Solved", "AlmostSolved") and x.shape == (nvar,) and bool(np.all(np.isfinite(x)))
    )
    if not ok:
        return ProgramAnswer(0.0, np.zeros(nvar), False, int(sol.iterations), f"Clarabel: {status}")
    return ProgramAnswer(float(x[di]), x, True, int(sol.iterations), f"Clarabel: {status}")
