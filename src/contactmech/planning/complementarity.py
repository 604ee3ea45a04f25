"""Relaxed complementarity programs for CasADi + IPOPT: the machinery of contact-implicit
trajectory optimisation (Posa, Cantu and Tedrake, IJRR 2014, §3).

A program is collected by :class:`ComplementarityNLP`: decision variables with bounds
(:meth:`~ComplementarityNLP.variable`), equality constraints
(:meth:`~ComplementarityNLP.equal`), inequalities (:meth:`~ComplementarityNLP.at_least`) and
complementarity pairs ``0 <= a ⊥ b >= 0`` (:meth:`~ComplementarityNLP.complementary`),
which enter the NLP relaxed (Posa et al., eq. 12)::

    a >= 0,   b >= 0,   a b <= eps.

:func:`solve_continuation` solves it for a decreasing sequence of ``eps`` (default
:data:`EPSILONS`, ``1e-3, 1e-5, 1e-7, 1e-9``), each solve started from the previous answer,
so the early, smooth programs find the contact schedule and the late ones make it exact.
A problem that gives its pairs scales (:meth:`ComplementarityNLP.complementary`) makes
``eps`` dimensionless: the trajopt problems divide gaps by their length scale and forces by
``m g``, so ``1e-3`` there is about the ``1e-2`` N m of a 1 kg, 1 m problem in SI units.
The program is not convex: IPOPT finds a local optimum, and the schedule is part of the
method. Starting ten times looser (``1e-2`` dimensionless, ``0.2`` N m for ``m = 2``) ends,
for the point mass, in a local optimum that sticks through the first interval (cost 70.52
against 69.37 for ``T = 1.2 s``, ``m = 2``); starting at ``1e-3`` finds the closed-form
optimum in every case tested.

CasADi is imported lazily (:func:`require_casadi`): ``import contactmech`` works without it,
and a call that needs it raises :class:`~contactmech.errors.MissingExtraError` naming the
``planning`` extra.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import MissingExtraError
from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum

__all__ = [
    "EPSILONS",
    "RETRY_OPTIONS",
    "ComplementarityNLP",
    "ContinuationResult",
    "ContinuationStatus",
    "TrajoptMethod",
    "require_casadi",
    "solve_continuation",
]

#: The relaxation schedule: ``a b <= eps`` for each ``eps`` in turn, each solve warm-started.
EPSILONS = (1e-3, 1e-5, 1e-7, 1e-9)

#: IPOPT options of every solve: tight tolerances (the answer is re-checked to 1e-6).
IPOPT_OPTIONS = {
    "print_level": 0,
    "sb": "yes",
    "tol": 1e-10,
    "constr_viol_tol": 1e-10,
    "compl_inf_tol": 1e-10,
    "dual_inf_tol": 1e-8,
    "acceptable_tol": 1e-8,
    "acceptable_constr_viol_tol": 1e-9,
    "max_iter": 3000,
    "mu_strategy": "adaptive",
}

#: Options of the retry when a solve of the continuation fails: IPOPT starts from the last
#: answer *and its multipliers* (``warm_start_init_point``), which the first attempt does not.
#: The first attempt stays cold in the multipliers because that finds the better local optimum
#: more often on the worked problems; the retry rescues the rare failure at a tiny ``eps``
#: (e.g. ``Error_In_Step_Computation`` at ``eps = 1e-8``).
RETRY_OPTIONS = {"warm_start_init_point": "yes"}


def require_casadi() -> Any:
    """Import and return the ``casadi`` module, or raise
    :class:`~contactmech.errors.MissingExtraError` naming the ``planning`` extra."""
    try:
        import casadi
    except ImportError:  # pragma: no cover - casadi is in the test extra
        purpose = "contact-implicit trajectory optimisation (CasADi with IPOPT)"
        raise MissingExtraError("casadi", "planning", purpose) from None
    return casadi


class ComplementarityNLP:
    """A nonlinear program with relaxed complementarity pairs, built with CasADi ``SX``.

    Variables are ``SX`` column vectors; constraints are expressions in them. The program
    is ``minimise f(x)`` subject to the recorded constraints and ``a b <= eps`` for each
    pair, ``eps`` a parameter set per solve.
    """

    def __init__(self) -> None:
        self.ca = require_casadi()
        self.eps = self.ca.SX.sym("eps")
        self._vars: list[Any] = []
        self._scales: list[float] = []
        self._lbx: list[np.ndarray] = []
        self._ubx: list[np.ndarray] = []
        self._x0: list[np.ndarray] = []
        self._g: list[Any] = []
        self._lbg: list[np.ndarray] = []
        self._ubg: list[np.ndarray] = []
        self.pairs: list[tuple[Any, Any]] = []
        self.objective: Any = 0

    def variable(
        self,
        name: str,
        size: int,
        lower: float | np.ndarray = -np.inf,
        upper: float | np.ndarray = np.inf,
        guess: float | np.ndarray = 0.0,
        scale: float = 1.0,
    ) -> Any:
        """A new ``(size,)`` decision vector with bounds and an initial guess.

        ``scale`` (> 0) is the variable's magnitude in the problem's units: IPOPT's unknown
        is ``x / scale`` (bounds and guess divided by it, so it is of order 1 whatever the
        units), and the returned expression is ``scale`` times that unknown, so constraints
        are written in the problem's units. :meth:`split` gives values in those units.
        """
        x = self.ca.SX.sym(name, size)
        self._vars.append(x)
        self._scales.append(float(scale))

        def unknown(value: float | np.ndarray) -> np.ndarray:
            return np.broadcast_to(np.asarray(value, dtype=float) / scale, (size,)).copy()

        self._lbx.append(unknown(lower))
        self._ubx.append(unknown(upper))
        self._x0.append(unknown(guess))
        return x * scale if scale != 1.0 else x

    def _add(self, expr: Any, lower: float, upper: float) -> None:
        g = self.ca.vec(self.ca.SX(expr))
        self._g.append(g)
        self._lbg.append(np.full(g.shape[0], lower))
        self._ubg.append(np.full(g.shape[0], upper))

    def equal(self, expr: Any, scale: float = 1.0) -> None:
        """``expr == 0`` (elementwise), entering the program as ``expr / scale``."""
        self._add(expr / scale, 0.0, 0.0)

    def at_least(self, expr: Any, bound: float = 0.0, scale: float = 1.0) -> None:
        """``expr >= bound`` (elementwise), entering as ``expr / scale >= bound / scale``."""
        self._add(expr / scale, bound / scale, np.inf)

    def complementary(
        self, a: Any, b: Any, a_is_bounded: bool = False, scales: tuple[float, float] = (1.0, 1.0)
    ) -> None:
        """``0 <= a ⊥ b >= 0``, relaxed to ``a >= 0, b >= 0, â b̂ <= eps`` (elementwise) with
        ``â = a / scales[0]``, ``b̂ = b / scales[1]``: ``eps`` is dimensionless.

        ``b`` must be a variable with lower bound 0 (a force); ``a`` (a gap or a speed) gets
        its constraint ``a >= 0`` here unless ``a_is_bounded``.
        """
        sa, sb = scales
        if not a_is_bounded:
            self.at_least(a, scale=sa)
        self._add((a / sa) * (b / sb) - self.eps, -np.inf, 0.0)
        self.pairs.append((a, b))

    def functions(self) -> tuple[Any, Any]:
        """CasADi functions of the decision vector: every pair's ``(a, b)`` stacked."""
        x = self.ca.vertcat(*self._vars)
        a = self.ca.vertcat(*[self.ca.vec(p[0]) for p in self.pairs])
        b = self.ca.vertcat(*[self.ca.vec(p[1]) for p in self.pairs])
        return self.ca.Function("pairs_a", [x], [a]), self.ca.Function("pairs_b", [x], [b])

    def split(self, x: np.ndarray) -> list[np.ndarray]:
        """IPOPT's decision vector ``x`` cut into the variables, in the order they were made,
        each times its ``scale`` (the problem's units)."""
        out, start = [], 0
        for v, scale in zip(self._vars, self._scales, strict=True):
            out.append(np.asarray(x[start : start + v.shape[0]], dtype=float) * scale)
            start += v.shape[0]
        return out

    def bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(x0, lbx, ubx, lbg, ubg)`` as flat arrays."""
        return (
            np.concatenate(self._x0),
            np.concatenate(self._lbx),
            np.concatenate(self._ubx),
            np.concatenate(self._lbg),
            np.concatenate(self._ubg),
        )

    def solver(self, **options: Any) -> Any:
        """The IPOPT solver of the program (``eps`` its parameter); ``options`` are added to
        :data:`IPOPT_OPTIONS`."""
        ca = self.ca
        nlp = {
            "x": ca.vertcat(*self._vars),
            "p": self.eps,
            "f": self.objective,
            "g": ca.vertcat(*self._g),
        }
        opts = {"ipopt": {**IPOPT_OPTIONS, **options}, "print_time": False}
        return ca.nlpsol("trajopt", "ipopt", nlp, opts)


class ContinuationStatus(Status):
    """How the continuation's last IPOPT solve ended (IPOPT's own convergence test; the
    planners re-check the answer against the physics themselves)."""

    SOLVED = "solved"
    INFEASIBLE = "infeasible"
    FAILED = "failed"


class TrajoptMethod(TextEnum):
    """What produced the answer: IPOPT through CasADi, one solve per ``eps``."""

    IPOPT = "casadi_ipopt"


@dataclass(frozen=True, kw_only=True)
class ContinuationResult(SolverResult):
    """The last solve of :func:`solve_continuation`.

    ``x`` the decision vector; ``objective``; ``status`` and ``return_status`` of IPOPT's
    last solve; ``iterations`` summed over the solves; ``epsilons`` solved; ``retries`` the
    solves repeated with :data:`RETRY_OPTIONS`; ``solve_time`` (s, wall clock of the IPOPT
    calls, building the program excluded). No residual or tolerance of its own (NaN): the
    planners re-check the answer (:mod:`contactmech.result`).
    """

    x: np.ndarray
    objective: float
    status: ContinuationStatus
    return_status: str
    iterations: int
    epsilons: tuple[float, ...]
    solve_time: float
    retries: int = 0
    residual: float = NOT_APPLICABLE
    tolerance: float = NOT_APPLICABLE
    method: TrajoptMethod = TrajoptMethod.IPOPT

    @property
    def message(self) -> str:
        """IPOPT's return status of the last solve."""
        return f"IPOPT: {self.return_status}"


def solve_continuation(
    nlp: ComplementarityNLP, epsilons: Sequence[float] = EPSILONS
) -> ContinuationResult:
    """Solve ``nlp`` for each ``eps`` in ``epsilons`` in turn, each from the last answer.

    A failed solve is repeated once from the same start with :data:`RETRY_OPTIONS`; if that
    fails too the continuation stops (the failing status is returned).
    """
    solvers = [nlp.solver()]
    x0, lbx, ubx, lbg, ubg = nlp.bounds()
    x, lam_x, lam_g = x0, None, None
    total_iterations = retries = 0
    done: list[float] = []
    status, success, objective = "not_run", False, float("nan")
    start = time.perf_counter()
    for eps in epsilons:
        kwargs: dict[str, Any] = {"x0": x, "p": eps, "lbx": lbx, "ubx": ubx}
        kwargs.update(lbg=lbg, ubg=ubg)
        if lam_x is not None:
            kwargs.update(lam_x0=lam_x, lam_g0=lam_g)
        for attempt in range(2):
            if attempt == 1:
                if len(solvers) == 1:
                    solvers.append(nlp.solver(**RETRY_OPTIONS))
                retries += 1
            solver = solvers[attempt]
            sol = solver(**kwargs)
            stats = solver.stats()
            total_iterations += int(stats.get("iter_count", 0))
            status = str(stats.get("return_status", "unknown"))
            success = bool(stats.get("success", False))
            if success:
                break
        done.append(float(eps))
        if not success:
            break
        x = np.asarray(sol["x"], dtype=float).ravel()
        lam_x = sol["lam_x"]
        lam_g = sol["lam_g"]
        objective = float(sol["f"])
    elapsed = time.perf_counter() - start
    if not success and lam_x is None:
        x = np.asarray(sol["x"], dtype=float).ravel()
    if success:
        outcome = ContinuationStatus.SOLVED
    elif "Infeasible" in status:
        outcome = ContinuationStatus.INFEASIBLE
    else:
        outcome = ContinuationStatus.FAILED
    return ContinuationResult(
        x=x,
        objective=objective,
        status=outcome,
        return_status=status,
        iterations=total_iterations,
        epsilons=tuple(done),
        solve_time=elapsed,
        retries=retries,
    )
