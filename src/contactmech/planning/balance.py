"""Static balance: the least robot wrench that, with friction, holds an object still.

The program of the notes (*Planning Through Contact*, "contact-force optimisation")::

    minimise    ½ wᵀ Q_w w + ½ fᵀ Q_f f
    over        f (contact forces, contact frames), w (robot wrench at the grasp center)
    subject to  G f + w + w_ext = 0,      f_i in K_i (each contact's friction cone)

``G`` is the grasp matrix (:func:`contactmech.grasp.matrix.grasp_matrix`: torques
``r × f`` about the grasp's ``center``), ``w_ext`` the external wrench (gravity). The
cones are the exact cones of each contact's model
(:meth:`contactmech.cone_models.ConeModel.conic_block`): linear in the plane (the problem
is a QP), second-order cones in space (an SOCP). Both go to Clarabel, whose form is
``min ½ xᵀ P x + qᵀ x  s.t.  b − A x in K``.

The program is always feasible (``f = 0``, ``w = −w_ext``) and bounded below by 0, so a
status other than :attr:`BalanceStatus.SOLVED` means the solver or the re-check failed.

>>> from contactmech import Contact
>>> from contactmech.grasp import Grasp
>>> table = Grasp([Contact([0, -1], [0, 1], mu=0.5)])
>>> r = static_balance(table, [0.0, -10.0, 0.0])  # weight 10 N over the contact
>>> r.success, bool(np.allclose(r.forces, [[5.0, 0.0]], atol=1e-6)), round(r.objective, 6)
(True, True, 25.0)
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import clarabel
import numpy as np
import scipy.sparse as sp

from contactmech.cone_models import ConicBlock, cone_model
from contactmech.errors import InputError
from contactmech.grasp.matrix import grasp_matrix
from contactmech.grasp.model import Grasp
from contactmech.result import SolverResult, Status, TextEnum
from contactmech.validation import finite_array, weight_matrix

__all__ = ["BalanceMethod", "BalanceResult", "BalanceStatus", "plan_balance", "static_balance"]

#: Relative tolerance of the re-check (equilibrium and cone membership, scaled by the
#: larger of ``max |w_ext|`` and the solution's largest entry).
TOLERANCE = 1e-7

#: ``mu`` and ``torsion`` below this are solved as 0 (see :func:`_coefficient`).
TINY_COEFFICIENT = 1e-10


class BalanceStatus(Status):
    """How a static-balance solve ended."""

    SOLVED = "solved"
    INACCURATE = "inaccurate"
    FAILED = "failed"


class BalanceMethod(TextEnum):
    """The program solved: a QP (planar, linear cones) or an SOCP (spatial)."""

    QP = "clarabel_qp"
    SOCP = "clarabel_socp"


@dataclass(frozen=True, kw_only=True)
class BalanceResult(SolverResult):
    """The answer of :func:`static_balance`.

    ``forces``: ``(N, k)``, row ``i`` contact ``i``'s force in its own frame, columns in the
    order of :mod:`contactmech.contact` (``f_n``, tangential, ``tau_n``); a contact with
    fewer components than the widest one is padded with zeros. ``force_vector``: the same
    forces as one ``(K,)`` vector, the columns of ``G``. ``wrench``: the robot's wrench at
    the center, ``(3,)`` or ``(6,)``. ``objective``: ``½ wᵀ Q_w w + ½ fᵀ Q_f f``.
    ``residual``: the larger of ``|G f + w + w_ext|_inf`` and the largest cone violation,
    re-computed from the answer. ``solve_time``: seconds spent in Clarabel.
    """

    forces: np.ndarray
    force_vector: np.ndarray
    wrench: np.ndarray
    objective: float
    status: BalanceStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: BalanceMethod
    solve_time: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the ``contactmech plan --json`` fields)."""
        return {
            "status": self.status.value,
            "success": self.success,
            "method": str(self.method),
            "message": self.message,
            "iterations": self.iterations,
            "residual": self.residual,
            "objective": self.objective,
            "forces": self.forces.tolist(),
            "wrench": self.wrench.tolist(),
            "solve_time": self.solve_time,
        }


def _coefficient(value: float) -> float:
    """A friction coefficient as the program uses it: below :data:`TINY_COEFFICIENT` it is 0.

    A coefficient of 1e-100 would put that number beside 1 in one constraint row, which no
    interior-point solver can scale; its cone differs from the ray by less than the re-check's
    tolerance, so it is solved as the ray (and the answer still re-checked against the
    given coefficient).
    """
    return 0.0 if value < TINY_COEFFICIENT else value


def _lift(block_rows: np.ndarray, aux: int, start: int, first_aux: int, nvar: int) -> np.ndarray:
    """Rows on one contact's ``z = (f_i, a_i)`` as rows on the whole variable vector."""
    size = block_rows.shape[1] - aux
    rows = np.zeros((block_rows.shape[0], nvar))
    rows[:, start : start + size] = block_rows[:, :size]
    rows[:, first_aux : first_aux + aux] = block_rows[:, size:]
    return rows


def _violation(block: ConicBlock, z: np.ndarray) -> float:
    """How far ``z = (f_i, a_i)`` is outside the block's cone (0 inside)."""
    worst = 0.0
    if block.zero.size:
        worst = max(worst, float(np.abs(block.zero @ z).max()))
    if block.nonneg.size:
        worst = max(worst, float(np.maximum(0.0, -(block.nonneg @ z)).max()))
    for m in block.socs:
        s = m @ z
        worst = max(worst, float(np.linalg.norm(s[1:]) - s[0]))
    return worst


def _zero_answer(grasp: Grasp, m: int, k: int, method: BalanceMethod) -> BalanceResult:
    """The exact answer for a zero external wrench: no force, no wrench."""
    width = max(c.num_components for c in grasp.contacts)
    return BalanceResult(
        forces=np.zeros((grasp.num_contacts, width)),
        force_vector=np.zeros(k),
        wrench=np.zeros(m),
        objective=0.0,
        status=BalanceStatus.SOLVED,
        message="zero external wrench: f = 0 and w = 0 (no solver run)",
        iterations=0,
        residual=0.0,
        tolerance=TOLERANCE,
        method=method,
        solve_time=0.0,
    )


def static_balance(
    grasp: Grasp,
    external_wrench: Any,
    Q_w: Any = None,
    Q_f: Any = None,
) -> BalanceResult:
    """Least-effort static balance of the object of ``grasp`` (see the module docstring).

    Parameters
    ----------
    grasp:
        The environment contacts (normals into the object) and the torque reference
        ``center``, where the robot's wrench acts.
    external_wrench:
        ``w_ext``, ``(3,)`` planar ``(f_x, f_y, tau)`` or ``(6,)`` spatial ``(f, tau)``,
        about ``center`` (gravity: ``(m g, 0)`` when the center is the center of mass).
    Q_w, Q_f:
        Symmetric positive-semidefinite weights, ``(3, 3)``/``(6, 6)`` and ``(K, K)``
        (``K`` force components, the columns of ``G``); identity when omitted.

    Bad input raises :class:`~contactmech.errors.InputError`; a solver that does not
    converge, or an answer that fails the re-check, gives a status, never an exception.
    """
    if not isinstance(grasp, Grasp):
        raise InputError("grasp", grasp, "must be a Grasp")
    G = grasp_matrix(grasp)
    m, k = G.shape
    ext = finite_array(external_wrench, "external_wrench", shape=(m,))
    qw = weight_matrix(Q_w, m, "Q_w")
    qf = weight_matrix(Q_f, k, "Q_f")
    blocks = [
        cone_model(c.model).conic_block(_coefficient(c.mu), _coefficient(c.torsion), c.dim)
        for c in grasp.contacts
    ]
    starts = np.concatenate([[0], np.cumsum([c.num_components for c in grasp.contacts])])
    naux = sum(b.aux for b in blocks)
    nvar = k + naux + m  # x = (f, a, w)
    wi = k + naux
    zero = [np.hstack([G, np.zeros((m, naux)), np.eye(m)])]
    nonneg: list[np.ndarray] = []
    socs: list[np.ndarray] = []
    slot = k
    for start, block in zip(starts[:-1], blocks, strict=True):
        zero.append(_lift(block.zero, block.aux, int(start), slot, nvar))
        nonneg.append(_lift(block.nonneg, block.aux, int(start), slot, nvar))
        normal_row = np.zeros((1, nvar))
        normal_row[0, start] = 1.0  # f_n >= 0 (implied by the cone, explicit for small mu)
        nonneg.append(normal_row)
        for cone in block.socs:
            rows = _lift(cone, block.aux, int(start), slot, nvar)
            if rows.shape[0] == 2:  # t >= |x| in the plane is two half-planes: a QP
                nonneg.append(np.vstack([rows[0] - rows[1], rows[0] + rows[1]]))
            else:
                socs.append(rows)
        slot += block.aux
    a_zero = np.vstack(zero)
    a_nonneg = np.vstack([np.zeros((0, nvar)), *nonneg])
    A = -np.vstack([a_zero, a_nonneg, *socs])  # b - A x = (rows) x in the cone
    # the program is homogeneous: solve for w_ext / s and scale the answer back by s, with
    # the weights divided by their largest entry (the minimiser does not change), so that
    # Clarabel sees numbers of order 1 whatever the units
    s = float(np.abs(ext).max())
    if s == 0.0:  # nothing to balance: f = 0, w = 0 is optimal (the objective is >= 0)
        return _zero_answer(grasp, m, k, BalanceMethod.SOCP if socs else BalanceMethod.QP)
    b = np.zeros(A.shape[0])
    b[:m] = ext / s  # the zero rows: b - A x = w_ext + G f + w = 0
    cones = [clarabel.ZeroConeT(a_zero.shape[0])]
    if a_nonneg.shape[0]:
        cones.append(clarabel.NonnegativeConeT(a_nonneg.shape[0]))
    cones += [clarabel.SecondOrderConeT(s.shape[0]) for s in socs]
    P = np.zeros((nvar, nvar))
    P[:k, :k] = qf
    P[wi:, wi:] = qw
    p_scale = float(np.abs(P).max())
    P = P / p_scale if p_scale > 0.0 else P
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = 1e-11
    settings.tol_gap_rel = 1e-11
    settings.tol_feas = 1e-11
    method = BalanceMethod.SOCP if socs else BalanceMethod.QP
    started = time.perf_counter()
    solver = clarabel.DefaultSolver(
        sp.csc_matrix(np.triu(P)), np.zeros(nvar), sp.csc_matrix(A), b, cones, settings
    )
    sol = solver.solve()
    elapsed = time.perf_counter() - started
    text = str(sol.status)
    x = np.asarray(sol.x, dtype=float) * s
    width = max(c.num_components for c in grasp.contacts)
    if text not in ("Solved", "AlmostSolved") or x.shape != (nvar,) or not np.all(np.isfinite(x)):
        return BalanceResult(
            forces=np.zeros((grasp.num_contacts, width)),
            force_vector=np.zeros(k),
            wrench=np.zeros(m),
            objective=float("nan"),
            status=BalanceStatus.FAILED,
            message=f"Clarabel: {text}",
            iterations=int(sol.iterations),
            residual=float("nan"),
            tolerance=TOLERANCE,
            method=method,
            solve_time=elapsed,
        )
    f, w = x[:k], x[wi:]
    # the re-check: equilibrium, and each contact's cone (conic rows and exact membership)
    scale = max(s, float(np.abs(x).max()))  # relative to the problem's own size
    residual = float(np.abs(G @ f + w + ext).max())
    slot = k
    inside = True
    for i, (start, block) in enumerate(zip(starts[:-1], blocks, strict=True)):
        fi = f[start : starts[i + 1]]
        z = np.concatenate([fi, x[slot : slot + block.aux]])
        slot += block.aux
        residual = max(residual, _violation(block, z))
        c = grasp.contacts[i]
        inside &= cone_model(c.model).contains(fi, c.mu, c.torsion, TOLERANCE * scale)
    forces = np.zeros((grasp.num_contacts, width))
    for i in range(grasp.num_contacts):
        forces[i, : starts[i + 1] - starts[i]] = f[starts[i] : starts[i + 1]]
    ok = inside and residual <= TOLERANCE * scale
    return BalanceResult(
        forces=forces,
        force_vector=f,
        wrench=w,
        objective=float(0.5 * w @ qw @ w + 0.5 * f @ qf @ f),
        status=BalanceStatus.SOLVED if ok else BalanceStatus.INACCURATE,
        message=f"Clarabel: {text}"
        + ("" if ok else f"; re-check failed (residual {residual:.2e})"),
        iterations=int(sol.iterations),
        residual=residual,
        tolerance=TOLERANCE,
        method=method,
        solve_time=elapsed,
    )


#: :func:`static_balance` under the ``plan_<problem>`` name every planner of the plan-problem
#: registry has (:data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`); ``static_balance``
#: stays, the name the notes' example uses.
plan_balance = static_balance
