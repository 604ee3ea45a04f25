"""Contact-implicit trajectory optimisation (Posa, Cantu and Tedrake, IJRR 2014).

States, inputs and contact forces are the decision variables of one nonlinear program; the
contact conditions of the Stewart–Trinkle time step (:mod:`contactmech.dynamics.stewart_trinkle`)
(no penetration, push only, Coulomb friction with stick/slide complementarity) are constraints,
relaxed to ``a b <= eps`` with ``eps`` driven from 1e-2 to 1e-8 over warm-started IPOPT solves
(:mod:`contactmech.planning.complementarity`). The optimiser therefore chooses when each
contact makes and breaks and when it sticks or slides. The transcriptions are in
:mod:`contactmech.planning.trajopt_models`.

:func:`contact_implicit_trajopt` solves a problem (:class:`PointMassProblem` or
:class:`PushBoxProblem`); :func:`trajopt_point_mass` and :func:`trajopt_push_box` build and
solve one from keyword arguments. After solving, the answer is re-checked in numpy: the
dynamics residual (largest violation of the discrete equations of motion) and the
complementarity (largest ``max(-â, -b̂, â b̂)`` over every pair), both relative to the
problem's own length, velocity, force and momentum scales
(:class:`~contactmech.planning.trajopt_models.Scales`, so the certificate means the same at
every mass and length the inputs accept), must both be below :data:`TOLERANCE` for the status
``SOLVED``.

Closed form of problem (a), least ``∫ u² dt`` for a mass ``m`` on ground with friction
``mu`` moved rest to rest by ``Δx > 0``. While it slides forward, ``m a = u - mu m g``, so
``u = mu m g + m a`` and ``∫ u² = (mu m g)² τ + 2 mu m² g Δv + m² ∫ a²`` over a sliding window
of length ``τ``; ``Δv = 0`` rest to rest, and the least ``∫ a²`` is the cubic
``x = Δx (3 s² - 2 s³)``, ``a = 6 Δx (τ - 2 t) / τ³``, ``∫ a² = 12 Δx² / τ³``. Hence
``u(t) = mu m g + 6 m Δx (τ - 2 t) / τ³`` and the cost ``J(τ) = (mu m g)² τ + 12 m² Δx² / τ³``.
``J`` is least at ``τ* = sqrt(6 Δx / (mu g))`` with ``J* = (4/3) (mu m g)² τ*``; since
``J*`` grows as ``sqrt(Δx)``, splitting the move into several windows costs more. So for
``T <= τ*`` the mass slides the whole time (``τ = T``, the formula docs/errata.md corrects) and
for ``T > τ*`` the optimum sticks (``u = 0``), slides for ``τ*`` and sticks again. The
example's numbers (``mu = 0.3``, ``Δx = 1 m``, ``T = 2 s``) are of the second kind: ``τ* = 1.428
s``, ``J* = 16.49 N² s`` against ``18.82 N² s`` for sliding the whole 2 s.

>>> r = trajopt_point_mass(duration=1.0, knots=10)
>>> r.success, r.dynamics_residual < 1e-6, r.complementarity < 1e-6
(True, True, True)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.planning.complementarity import (
    EPSILONS,
    ComplementarityNLP,
    ContinuationResult,
    TrajoptMethod,
    solve_continuation,
)
from contactmech.planning.trajopt_models import PointMassProblem, PushBoxProblem
from contactmech.result import SolverResult, Status

__all__ = [
    "TOLERANCE",
    "PointMassProblem",
    "PushBoxProblem",
    "TrajoptMethod",
    "TrajoptProblem",
    "TrajoptResult",
    "TrajoptStatus",
    "contact_implicit_trajopt",
    "plan_trajopt",
    "trajopt_point_mass",
    "trajopt_push_box",
]

#: The re-check threshold (dimensionless, relative to the problem's scales): dynamics residual
#: and complementarity of a ``SOLVED`` answer.
TOLERANCE = 1e-6

#: A contact is "active" on an interval when its normal force exceeds this fraction of the
#: problem's weight ``m g`` (the relaxation leaves forces of order ``eps / gap`` elsewhere).
ACTIVE_FRACTION = 1e-4

TrajoptProblem = PointMassProblem | PushBoxProblem


class TrajoptStatus(Status):
    """How a trajectory optimisation ended."""

    SOLVED = "solved"
    """IPOPT converged for every ``eps`` and the re-check passed."""
    INACCURATE = "inaccurate"
    """IPOPT converged but the re-check exceeded :data:`TOLERANCE`."""
    INFEASIBLE = "infeasible"
    """IPOPT found the program (locally) infeasible."""
    FAILED = "failed"
    """IPOPT stopped without converging (iteration limit, numerical trouble)."""


@dataclass(frozen=True, kw_only=True)
class TrajoptResult(SolverResult):
    """The answer of :func:`contact_implicit_trajopt`.

    ``times (N + 1,)`` the knots; ``states (N + 1, n)`` named by ``state_names``; ``inputs
    (N, 1)`` (``input_names``), constant on each interval ``[t_k, t_{k+1}]``; ``forces (N,
    c)`` the contact forces of each interval (impulse / ``h``, ``force_names``); ``poses (N +
    1, B, 3)`` of the bodies ``body_names`` (centroid ``x, y, theta``); ``wrenches (N, 1, 3)``
    the robot's wrench on the object per interval (the force ``u`` on the mass, or the
    finger's push on the box); ``schedule (N, C)`` whether each contact (``contact_names``)
    carries force on each interval. ``objective`` is ``h sum u_k²``; ``iterations`` IPOPT's,
    summed over the continuation ``epsilons``; ``dynamics_residual`` and ``complementarity``
    re-checked in numpy, ``residual`` the larger; ``solve_time`` (s) of the IPOPT calls.
    """

    problem: str
    times: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    forces: np.ndarray
    poses: np.ndarray
    wrenches: np.ndarray
    schedule: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    force_names: tuple[str, ...]
    contact_names: tuple[str, ...]
    body_names: tuple[str, ...]
    objective: float
    status: TrajoptStatus
    message: str
    iterations: int
    dynamics_residual: float
    complementarity: float
    residual: float
    tolerance: float
    method: TrajoptMethod
    solve_time: float
    epsilons: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the ``contactmech plan --json`` fields)."""
        return {
            "problem": "trajopt",
            "model": self.problem,
            "status": self.status.value,
            "success": self.success,
            "message": self.message,
            "method": str(self.method),
            "objective": self.objective,
            "solve_time": self.solve_time,
            "iterations": self.iterations,
            "dynamics_residual": self.dynamics_residual,
            "complementarity": self.complementarity,
            "epsilons": list(self.epsilons),
            "times": self.times.tolist(),
            "bodies": list(self.body_names),
            "poses": self.poses.tolist(),
            "state_names": list(self.state_names),
            "states": self.states.tolist(),
            "input_names": list(self.input_names),
            "inputs": self.inputs.tolist(),
            "force_names": list(self.force_names),
            "forces": self.forces.tolist(),
            "wrenches": self.wrenches.tolist(),
            "contacts": list(self.contact_names),
            "schedule": self.schedule.tolist(),
        }

    def contact_changes(self, contact: int = 0) -> int:
        """How often contact ``contact`` makes or breaks over the horizon."""
        s = self.schedule[:, contact].astype(int)
        return int(np.abs(np.diff(s)).sum())


def _status(run: ContinuationResult, residual: float) -> tuple[TrajoptStatus, str]:
    if not run.success:
        return TrajoptStatus[run.status.name], run.message
    if not residual <= TOLERANCE:
        return (
            TrajoptStatus.INACCURATE,
            f"IPOPT converged but the re-check gave {residual:.2e} > {TOLERANCE:g}",
        )
    return TrajoptStatus.SOLVED, "converged; dynamics and complementarity re-checked"


def contact_implicit_trajopt(
    problem: TrajoptProblem, epsilons: Sequence[float] = EPSILONS
) -> TrajoptResult:
    """Solve ``problem`` by contact-implicit trajectory optimisation (module docstring).

    ``epsilons``: the relaxation schedule ``a b <= eps``, decreasing, each ``> 0``.
    """
    if not isinstance(problem, PointMassProblem | PushBoxProblem):
        raise InputError(
            "problem",
            type(problem).__name__,
            "must be a PointMassProblem or PushBoxProblem",
            "contact_implicit_trajopt",
        )
    eps = _schedule(epsilons)
    nlp = ComplementarityNLP()
    problem.build(nlp)
    run = solve_continuation(nlp, eps)
    sol = problem.solution(nlp.split(run.x))
    residual = max(sol.dynamics_residual, sol.complementarity)
    status, message = _status(run, residual)
    if run.retries:
        message += f" ({run.retries} solve(s) repeated from the multipliers of the last)"
    n = problem.knots
    weight = _weight(problem)
    return TrajoptResult(
        problem=problem.name,
        times=np.linspace(0.0, problem.duration, n + 1),
        states=sol.states,
        inputs=sol.inputs,
        forces=sol.forces,
        poses=sol.poses,
        wrenches=sol.wrenches,
        schedule=sol.normal_forces > ACTIVE_FRACTION * weight,
        state_names=problem.state_names,
        input_names=problem.input_names,
        force_names=problem.force_names,
        contact_names=problem.contact_names,
        body_names=problem.body_names,
        objective=problem.h * float(np.sum(sol.inputs**2)) if run.success else float("nan"),
        status=status,
        message=message,
        iterations=run.iterations,
        dynamics_residual=sol.dynamics_residual,
        complementarity=sol.complementarity,
        residual=residual,
        tolerance=TOLERANCE,
        method=TrajoptMethod.IPOPT,
        solve_time=run.solve_time,
        epsilons=run.epsilons,
    )


def _weight(problem: TrajoptProblem) -> float:
    mass = problem.mass if isinstance(problem, PointMassProblem) else problem.box_mass
    return mass * problem.gravity


def _schedule(epsilons: Sequence[float]) -> tuple[float, ...]:
    try:
        eps = tuple(float(e) for e in epsilons)
    except (TypeError, ValueError):
        raise InputError("epsilons", epsilons, "must be a list of numbers") from None
    if not eps or not all(np.isfinite(e) and e > 0 for e in eps):
        raise InputError("epsilons", epsilons, "must be a non-empty list of finite numbers > 0")
    if any(b > a for a, b in itertools.pairwise(eps)):
        raise InputError("epsilons", epsilons, "must be decreasing")
    return eps


def trajopt_point_mass(**kwargs: Any) -> TrajoptResult:
    """Problem (a), :class:`PointMassProblem` ``(**kwargs)``, solved."""
    return contact_implicit_trajopt(PointMassProblem(**kwargs))


def trajopt_push_box(**kwargs: Any) -> TrajoptResult:
    """Problem (b), :class:`PushBoxProblem` ``(**kwargs)``, solved."""
    return contact_implicit_trajopt(PushBoxProblem(**kwargs))


#: The problems by name: a trajopt plan file's ``model`` key
#: (:mod:`contactmech.files.trajopt_file` reads it from here).
MODELS: dict[str, type[PointMassProblem] | type[PushBoxProblem]] = {
    PointMassProblem.name: PointMassProblem,
    PushBoxProblem.name: PushBoxProblem,
}


#: :func:`contact_implicit_trajopt` under the ``plan_<problem>`` name every planner of the
#: plan-problem registry has (:data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`);
#: ``contact_implicit_trajopt`` stays, the method's name in Posa, Cantu and Tedrake (2014).
plan_trajopt = contact_implicit_trajopt
