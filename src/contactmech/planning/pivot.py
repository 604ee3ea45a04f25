"""Quasi-dynamic pivoting: the least effort that turns a block about a sticking corner.

The program (docs/errata.md, planning: pivoting; after the notes' *Planning Through Contact:
Balancing and Pivoting*)::

    minimise    Σ_t ½ w_tᵀ Q_w w_t + ½ f_tᵀ Q_f f_t + ½ ‖q^d_t − q_t‖²
    over        w_t (robot wrench at the centre), f_t (contact forces, contact frames), q_t
    subject to  q_{t+1} = q_t + h² M⁻¹ (w_t + Σ_i J_iᵀ(q_t) f_{i,t} − g)     (quasi-dynamic)
                corner(q_t) = c      (the pivot corner sticks on the table)
                f_{i,t} in K_i       (|f_t| <= μ_i f_n: table and finger cones)
                θ_T = θ_goal

with the model of :mod:`contactmech.planning.pivot_model` (velocity does not carry over:
each step starts from rest). The corner constraint and ``q(θ)`` are nonlinear in ``θ``, so
the program is nonconvex as written. **Formulation chosen here:** the pose sequence is fixed
to the desired arc, ``q_t = q^d_t`` with ``θ^d`` evenly spaced from start to goal. Then the
corner constraint, the goal and the arc hold exactly (the tracking term is 0), each step's
``q_{t+1} − q_t`` is known and the dynamics are *linear* in ``(w, f)``::

    w_t + Σ_i J_iᵀ(q^d_t) f_{i,t} = b_t := M (q^d_{t+1} − q^d_t) / h² + g

a convex QP (planar cones are two half-planes) solved by Clarabel in one call over the
horizon. What this gives up is the timing: the optimiser does not choose the angle profile.
The program separates by step: step ``t`` is the static balance of §1
(:func:`~contactmech.planning.static_balance`) at ``q^d_t`` against the external wrench
``−b_t``, gravity plus the quasi-dynamic inertial term, which vanishes as the steps slow
down (``Δθ / h² → 0``). It does **not** vanish as ``h → 0`` with the duration fixed: the
inertial term grows like ``1 / h`` (each step accelerates the block from rest).

Variant ``wrench``: ``w`` free, one table contact (always feasible: ``f = 0``, ``w = b``).
Variant ``finger``: ``w = 0`` and a finger contact at a body point on a face with its own
``μ``: three equations in four cone-constrained unknowns a step, infeasible (status
:attr:`PivotStatus.INFEASIBLE`) when the frictions are too small.

>>> r = plan_pivot([1.0, 1.0], 1.0, np.pi / 4, steps=4, time_step=0.1, gravity=10.0)
>>> r.success, r.poses.shape, r.forces.shape, r.wrenches.shape, round(float(r.poses[-1, 2]), 12)
(True, (5, 3), (4, 1, 2), (4, 3), 0.785398163397)
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import clarabel
import numpy as np
import scipy.sparse as sp

from contactmech.planning.pivot_model import (
    PivotSetup,
    PivotVariant,
    contact_maps,
    pivot_setup,
)
from contactmech.result import SolverResult, Status, TextEnum

__all__ = ["PivotMethod", "PivotResult", "PivotStatus", "plan_pivot", "solve_pivot"]

#: Relative tolerance of the re-check (dynamics and cones, scaled by the largest of
#: ``max |b_t|`` and the solution's largest entry); the corner is checked to 1e-12 of the
#: block's size.
TOLERANCE = 1e-7


class PivotStatus(Status):
    """How a pivot plan ended."""

    SOLVED = "solved"
    INFEASIBLE = "infeasible"
    INACCURATE = "inaccurate"
    FAILED = "failed"


class PivotMethod(TextEnum):
    """The program solved: a QP in forces and wrenches along the fixed arc."""

    QP = "clarabel_qp_fixed_arc"


@dataclass(frozen=True, kw_only=True)
class PivotResult(SolverResult):
    """The plan of :func:`plan_pivot`.

    ``times`` ``(T + 1,)``; ``poses`` ``(T + 1, 3)`` world ``(x, y, θ)`` of the centre;
    ``forces`` ``(T, C, 2)``: contact ``c`` (``contact_names``: ``table``, then ``finger``)
    at step ``t`` in its own frame ``(f_n, f_t)``; ``wrenches`` ``(T, 3)``: the robot's
    wrench at the centre in world axes (variant ``finger``: the finger force's wrench about
    the centre); ``inputs``: what the robot commands, ``(T, 3)`` wrenches or ``(T, 2)``
    finger forces (what :func:`~contactmech.planning.replay_pivot` replays); ``objective``:
    the full cost (its tracking part, ``tracking``, is 0 on the fixed arc); ``residual``:
    the largest of the dynamics residual ``|M Δq/h² − (w + ΣJᵀf − g)|_inf`` and the cone
    violation, re-computed; ``corner_drift``: the largest distance (m) of the corner from
    its start; ``cone_margin``: the least ``μ f_n − |f_t|`` over all forces (N; ``>= 0``
    inside, 0 on an active cone); ``solve_time``: seconds in Clarabel.
    """

    setup: PivotSetup
    times: np.ndarray
    poses: np.ndarray
    forces: np.ndarray
    wrenches: np.ndarray
    inputs: np.ndarray
    contact_names: tuple[str, ...]
    objective: float
    tracking: float
    status: PivotStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: PivotMethod
    solve_time: float
    corner_drift: float
    cone_margin: float

    @property
    def variant(self) -> PivotVariant:
        """What drives the block (``setup.variant``)."""
        return self.setup.variant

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
            "solve_time": self.solve_time,
            "variant": self.variant.value,
            "times": self.times.tolist(),
            "poses": self.poses.tolist(),
            "contacts": list(self.contact_names),
            "forces": self.forces.tolist(),
            "wrenches": self.wrenches.tolist(),
            "corner_drift": self.corner_drift,
            "cone_margin": self.cone_margin,
        }


def plan_pivot(
    size: Any,
    mass: float,
    goal_angle: float,
    *,
    inertia: float | None = None,
    start_angle: float = 0.0,
    steps: int = 20,
    time_step: float = 0.05,
    mu: float = 0.5,
    corner: Any = (0.0, 0.0),
    variant: str | PivotVariant = "wrench",
    finger_point: Any = None,
    finger_mu: float | None = None,
    gravity: float | None = None,
    Q_w: Any = None,
    Q_f: Any = None,
) -> PivotResult:
    """Plan a quasi-dynamic pivot of a block about its lower-left corner (module docstring).

    Parameters are those of :func:`~contactmech.planning.pivot_model.pivot_setup`
    (``size`` ``(2,)``; ``corner`` ``(2,)``; ``finger_point`` ``(2,)`` body frame;
    ``Q_w`` ``(3, 3)``; ``Q_f`` ``(2, 2)`` or, with a finger, ``(4, 4)`` over
    ``(table f_n, f_t, finger f_n, f_t)``); ``gravity`` defaults to
    :data:`~contactmech.constants.STANDARD_GRAVITY`.

    Bad input raises :class:`~contactmech.errors.InputError`; an infeasible plan or a
    solver failure gives a status, never an exception.
    """
    extra = {} if gravity is None else {"gravity": gravity}
    setup = pivot_setup(
        size,
        mass,
        goal_angle,
        inertia=inertia,
        start_angle=start_angle,
        steps=steps,
        time_step=time_step,
        mu=mu,
        corner=corner,
        variant=variant,
        finger_point=finger_point,
        finger_mu=finger_mu,
        Q_w=Q_w,
        Q_f=Q_f,
        **extra,
    )
    return solve_pivot(setup)


def _step_data(setup: PivotSetup, poses: np.ndarray) -> tuple[list[list[np.ndarray]], np.ndarray]:
    """Each step's contact maps ``J_iᵀ(q_t)`` and right-hand side ``b_t``, ``(T, 3)``."""
    h2 = setup.time_step**2
    maps = [contact_maps(setup, q) for q in poses[:-1]]
    b = (np.diff(poses, axis=0) * np.diag(setup.mass_matrix)) / h2 + setup.gravity_wrench
    return maps, b


def solve_pivot(setup: PivotSetup) -> PivotResult:
    """Solve the fixed-arc QP of a validated :class:`PivotSetup` (see the module docstring)."""
    T = setup.steps
    poses = setup.desired_poses()
    maps, b = _step_data(setup, poses)
    C = len(setup.contact_names)
    k = 2 * C
    has_w = setup.variant is PivotVariant.WRENCH
    nw = 3 if has_w else 0
    per = k + nw  # x_t = (f_table, [f_finger], [w])
    nvar = per * T
    s = float(np.abs(b).max()) or 1.0  # homogeneous: solve for b / s, scale back
    # the equality rows of step t: [J_1ᵀ(q_t) ... J_Cᵀ(q_t) I] x_t = b_t (block diagonal)
    step_rows = np.concatenate([np.array([m[c] for m in maps]) for c in range(C)], axis=2)
    if has_w:
        step_rows = np.concatenate([step_rows, np.broadcast_to(np.eye(3), (T, 3, 3))], axis=2)
    eq = sp.block_diag(list(step_rows), format="csc")
    # the cone rows of one step: f_n >= 0, mu f_n - f_t >= 0, mu f_n + f_t >= 0 per contact
    one = np.zeros((3 * C, per))
    for c, mu in enumerate(setup.mus):
        one[3 * c : 3 * c + 3, 2 * c : 2 * c + 2] = [[1.0, 0.0], [mu, -1.0], [mu, 1.0]]
    cone = sp.kron(sp.eye(T), sp.csc_matrix(one), format="csc")
    ncone = 3 * C * T
    # Clarabel: b - A x in K; zero rows: b_t - (J f + w) = 0, nonneg rows: (cone x) >= 0
    A = sp.vstack([eq, -cone]).tocsc()
    rhs = np.concatenate([b.ravel() / s, np.zeros(ncone)])
    block = np.zeros((per, per))
    block[:k, :k] = setup.Q_f
    if has_w:
        block[k:, k:] = setup.Q_w
    p_scale = float(np.abs(block).max()) or 1.0
    P = sp.kron(sp.eye(T), sp.csc_matrix(np.triu(block) / p_scale)).tocsc()
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = 1e-11
    settings.tol_gap_rel = 1e-11
    settings.tol_feas = 1e-11
    cones = [clarabel.ZeroConeT(3 * T), clarabel.NonnegativeConeT(ncone)]
    started = time.perf_counter()
    sol = clarabel.DefaultSolver(P, np.zeros(nvar), A, rhs, cones, settings).solve()
    elapsed = time.perf_counter() - started
    text = str(sol.status)
    x = np.asarray(sol.x, dtype=float) * s
    common: dict[str, Any] = {
        "setup": setup,
        "times": setup.times(),
        "poses": poses,
        "contact_names": setup.contact_names,
        "tracking": 0.0,
        "iterations": int(sol.iterations),
        "tolerance": TOLERANCE,
        "method": PivotMethod.QP,
        "solve_time": elapsed,
        "corner_drift": _corner_drift(setup, poses),
    }
    if text not in ("Solved", "AlmostSolved") or x.shape != (nvar,) or not np.all(np.isfinite(x)):
        infeasible = "Infeasible" in text
        why = (
            "the corner cannot stick along the arc: the friction cones are too narrow"
            if infeasible
            else "no answer"
        )
        return PivotResult(
            forces=np.zeros((T, C, 2)),
            wrenches=np.zeros((T, 3)),
            inputs=np.zeros((T, 3 if has_w else 2)),
            objective=float("nan"),
            status=PivotStatus.INFEASIBLE if infeasible else PivotStatus.FAILED,
            message=f"Clarabel: {text} ({why})",
            residual=float("nan"),
            cone_margin=float("nan"),
            **common,
        )
    xs = x.reshape(T, per)
    forces = xs[:, :k].reshape(T, C, 2)
    if has_w:
        wrenches = xs[:, k:]
        inputs = wrenches
    else:
        wrenches = np.array([maps[t][1] @ forces[t, 1] for t in range(T)])
        inputs = forces[:, 1, :].copy()
    residual, margin = _recheck(setup, maps, b, forces, wrenches if has_w else None)
    scale = max(s, float(np.abs(x).max()))
    ok = residual <= TOLERANCE * scale and common["corner_drift"] <= 1e-12 * setup.size.max()
    flat = xs[:, :k]
    objective = 0.5 * float(np.einsum("ti,ij,tj->", flat, setup.Q_f, flat))
    if has_w:
        objective += 0.5 * float(np.einsum("ti,ij,tj->", wrenches, setup.Q_w, wrenches))
    return PivotResult(
        forces=forces,
        wrenches=wrenches,
        inputs=inputs,
        objective=objective,
        status=PivotStatus.SOLVED if ok else PivotStatus.INACCURATE,
        message=f"Clarabel: {text}"
        + ("" if ok else f"; re-check failed (residual {residual:.2e})"),
        residual=residual,
        cone_margin=margin,
        **common,
    )


def _corner_drift(setup: PivotSetup, poses: np.ndarray) -> float:
    """The largest distance of the pivot corner (from the poses) from its start."""
    from contactmech.spatial import rot2

    corners = np.array([q[:2] + rot2(float(q[2])) @ setup.corner_body for q in poses])
    return float(np.linalg.norm(corners - corners[0], axis=1).max())


def _recheck(
    setup: PivotSetup,
    maps: list[list[np.ndarray]],
    b: np.ndarray,
    forces: np.ndarray,
    wrenches: np.ndarray | None,
) -> tuple[float, float]:
    """The dynamics residual and cone violation (max), and the least cone margin."""
    worst = 0.0
    margin = float("inf")
    for t in range(setup.steps):
        total = sum(m @ f for m, f in zip(maps[t], forces[t], strict=True))
        if wrenches is not None:
            total = total + wrenches[t]
        worst = max(worst, float(np.abs(total - b[t]).max()))
        for c, mu in enumerate(setup.mus):
            fn, ft = forces[t, c]
            gap = mu * fn - abs(ft)
            margin = min(margin, gap)
            worst = max(worst, -fn, -gap)
    return worst, margin
