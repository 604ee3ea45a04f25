"""Discrete Dynamic Movement Primitives (Ijspeert, Nakanishi, Hoffmann, Pastor and Schaal,
"Dynamical movement primitives: learning attractor models for motor behaviors", Neural
Computation 25(2), 2013, eqs. 1-2 and 6-8).

Per dimension, with goal ``g``, start ``y0`` and temporal scale ``τ`` (seconds):

- transformation system ``τ ż = α_z (β_z (g − y) − z) + f(x)``, ``τ ẏ = z``;
- canonical system ``τ ẋ = −α_x x``, ``x(0) = 1``, so ``x(t) = exp(−α_x t / τ)``;
- forcing term ``f(x) = Σ_i ψ_i(x) w_i / Σ_i ψ_i(x) · x · s`` with Gaussian basis
  ``ψ_i(x) = exp(−h_i (x − c_i)²)`` and amplitude ``s = g − y0`` (see the fallback below).

Conventions (the ones the DMP libraries disagree on):

- ``τ`` is the movement's duration in seconds: a rollout covers ``t ∈ [0, τ]`` and a larger
  ``τ`` *slows the motion down* (pydmps' ``tau`` speeds it up instead). A demonstration's
  ``τ`` is its duration, so ``rollout(path[0], path[-1], tau=duration)`` reproduces it, and
  the positions of ``rollout(..., tau=k τ, dt=k dt)`` equal those of ``rollout(..., tau=τ,
  dt=dt)`` sample by sample (velocities divided by ``k``), to rounding.
- the ``(g − y0)`` factor is part of ``f``, so a new start and goal map the reproduced path
  by the affine map ``y ↦ y0' + (y − y0)(g' − y0')/(g − y0)`` per dimension, exactly (the
  integrator is linear in ``(y, z, g, y0)``).
- defaults ``α_z = 25``, ``β_z = α_z / 4`` (critical damping: with zero weights
  ``y(t) = g + (y0 − g)(1 + ω t) e^{−ω t}``, ``ω = √(α_z β_z) / τ = α_z / (2 τ)``) and
  ``α_x = α_z / 3``, so that ``x(τ) = e^{−α_z/3} ≈ 2.4e-4`` at the end of the movement.
- basis centres are spaced evenly in time: ``c_i = exp(−α_x t_i)`` for ``t_i`` evenly spaced
  on ``[0, 1]`` (phase time ``t / τ``); widths ``h_i = 1 / (c_{i+1} − c_i)²`` (the last one
  copies its neighbour), so that neighbouring basis functions cross at ``e^{−1/4}`` of
  their peak.

**Start = goal.** When a dimension of the demonstration ends within
:data:`AMPLITUDE_RTOL` × its amplitude ``A = max(y) − min(y)`` of where it starts, dividing
by ``g − y0`` would blow the weights up (pydmps' failure). Such a dimension is learned and
rolled out with ``s = A`` instead of ``g − y0``: its shape keeps its size and is translated
with the new start (the spring still pulls it to the new goal). Every other dimension uses
``s = g − y0`` at imitation and at rollout, which keeps the exact affine map (a rollout
with ``g = y0`` in such a dimension stays at ``y0``: the affine map with factor 0).

**Integration.** The phase is evaluated in closed form; ``(y, z)`` are integrated by the
classical fourth-order Runge–Kutta scheme with step ``dt`` (global error ``O((ω dt)⁴)``:
about 1e-9 of the amplitude for the defaults and ``dt = τ / 1000``), compiled
(:mod:`contactmech.control.dmp_kernels`: a million steps in about a second).

**State.** As in pydmps, a :class:`DMP` is a mutable object whose weights start at zero and
change only through :meth:`DMP.imitate` (which returns the object, for chaining);
:meth:`DMP.rollout` never changes it.

**A file run.** :func:`run_dmp` fits a DMP to a :class:`DmpProblem` (what
:class:`contactmech.files.dmp_file.DmpProblem` holds; this layer does not import the file
readers), reproduces the demonstration with its own start, goal and duration (the largest
error is ``imitation_error``) and rolls out the new start, goal, ``tau`` and ``dt``;
:class:`DmpRun` holds the answer and the JSON fields of ``contactmech dmp --json``.

>>> import numpy as np
>>> t = np.linspace(0.0, 1.0, 201)
>>> path = np.column_stack([t**3 * (10 - 15 * t + 6 * t**2), np.cos(2 * np.pi * t)])
>>> dmp = DMP(2).imitate(t, path)          # dimension 2 starts and ends at 1: fallback
>>> times, y, v = dmp.rollout(path[0], path[-1], tau=1.0, dt=0.001)
>>> bool(np.max(np.abs(y[::5] - path)) < 1e-2), dmp.fallback.tolist()
(True, [False, True])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from contactmech.control.dmp_kernels import dmp_rollout_kernel
from contactmech.errors import InputError
from contactmech.validation import finite_array, positive_float, positive_int

__all__ = [
    "AMPLITUDE_RTOL",
    "DMP",
    "MAX_JSON_SAMPLES",
    "MAX_ROLLOUT_STEPS",
    "REPRODUCTION_STEP",
    "DmpProblem",
    "DmpRun",
    "run_dmp",
]

#: A demonstrated dimension whose ``|g − y0|`` is below this fraction of its amplitude is
#: scaled by its amplitude instead of ``g − y0`` (the start = goal fallback).
AMPLITUDE_RTOL = 1e-3

#: Most integration steps one rollout may take (``τ / dt``).
MAX_ROLLOUT_STEPS = 10_000_000


class DMP:
    """A discrete DMP in ``n_dims`` dimensions with ``n_basis`` Gaussian basis functions.

    ``beta_z`` defaults to ``alpha_z / 4`` (critical damping), ``alpha_x`` to
    ``alpha_z / 3``. Weights are zero (a critically damped spring to the goal) until
    :meth:`imitate` is called.
    """

    def __init__(
        self,
        n_dims: int,
        n_basis: int = 30,
        alpha_z: float = 25.0,
        beta_z: float | None = None,
        alpha_x: float | None = None,
    ) -> None:
        self._n_dims = positive_int(n_dims, "n_dims", "DMP")
        self._n_basis = positive_int(n_basis, "n_basis", "DMP", low=2)
        self._alpha_z = positive_float(alpha_z, "alpha_z", "DMP")
        self._beta_z = positive_float(
            self._alpha_z / 4.0 if beta_z is None else beta_z, "beta_z", "DMP"
        )
        self._alpha_x = positive_float(
            self._alpha_z / 3.0 if alpha_x is None else alpha_x, "alpha_x", "DMP"
        )
        self._centres = np.exp(-self._alpha_x * np.linspace(0.0, 1.0, self._n_basis))
        gaps = np.diff(self._centres)
        self._widths = 1.0 / np.append(gaps, gaps[-1]) ** 2
        self._weights = np.zeros((self._n_dims, self._n_basis))
        self._fallback = np.zeros(self._n_dims, dtype=bool)
        self._amplitude = np.ones(self._n_dims)

    # -- read-only description -------------------------------------------------------------
    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return self._n_dims

    @property
    def n_basis(self) -> int:
        """Number of basis functions per dimension."""
        return self._n_basis

    @property
    def alpha_z(self) -> float:
        """Gain ``α_z`` of the transformation system."""
        return self._alpha_z

    @property
    def beta_z(self) -> float:
        """Gain ``β_z`` of the transformation system."""
        return self._beta_z

    @property
    def alpha_x(self) -> float:
        """Decay rate ``α_x`` of the canonical system."""
        return self._alpha_x

    @property
    def centres(self) -> np.ndarray:
        """Basis centres ``c_i`` in phase, ``(n_basis,)`` (a copy)."""
        return self._centres.copy()

    @property
    def widths(self) -> np.ndarray:
        """Basis widths ``h_i``, ``(n_basis,)`` (a copy)."""
        return self._widths.copy()

    @property
    def weights(self) -> np.ndarray:
        """Weights ``w``, ``(n_dims, n_basis)`` (a copy; zero before :meth:`imitate`)."""
        return self._weights.copy()

    @property
    def fallback(self) -> np.ndarray:
        """``(n_dims,)`` booleans: dimensions scaled by the demonstration's amplitude
        because it starts and ends at the same point."""
        return self._fallback.copy()

    # -- the model ----------------------------------------------------------------------
    def _basis(self, x: np.ndarray) -> np.ndarray:
        """``ψ_i(x) / Σ_j ψ_j(x) · x`` for phases ``x`` ``(K,)``: ``(K, n_basis)``."""
        d = x[:, None] - self._centres[None, :]
        logs = -self._widths[None, :] * d * d
        # normalise in log space: the largest ψ is 1, so the sum never underflows to 0
        psi = np.exp(logs - logs.max(axis=1, keepdims=True))
        return psi / psi.sum(axis=1, keepdims=True) * x[:, None]

    def _scale(self, y0: np.ndarray, goal: np.ndarray) -> np.ndarray:
        return np.where(self._fallback, self._amplitude, goal - y0)

    def imitate(self, times: Any, path: Any) -> DMP:
        """Fit the weights to a demonstration by least squares; return ``self``.

        ``times``: ``(T,)`` strictly increasing (s); ``path``: ``(T, n_dims)`` positions
        (``(T,)`` is accepted for one dimension), ``T >= 3``. The demonstration's ``τ`` is
        its duration ``times[-1] − times[0]``; velocities and accelerations are second-order
        finite differences (:func:`numpy.gradient`). The target forcing is, per dimension,
        ``f_d = τ² ÿ − α_z (β_z (g − y) − τ ẏ)`` with ``g = path[-1]``, ``y0 = path[0]``, and
        ``w`` minimises ``Σ_t (f_d(t) − f(x(t)))²``.
        """
        t = finite_array(times, "times", "DMP.imitate", shape=(None,))
        y = finite_array(path, "path", "DMP.imitate")
        if y.ndim == 1 and self._n_dims == 1:
            y = y[:, None]
        if y.ndim != 2 or y.shape[1] != self._n_dims or y.shape[0] != t.shape[0]:
            raise InputError(
                "path",
                f"shape {y.shape}",
                f"must have shape ({t.shape[0]}, {self._n_dims}) to match times",
                "DMP.imitate",
            )
        if t.shape[0] < 3:
            raise InputError("times", t, "needs at least 3 samples", "DMP.imitate")
        if not np.all(np.diff(t) > 0.0):
            raise InputError("times", t, "must be strictly increasing", "DMP.imitate")
        tau = float(t[-1] - t[0])
        y0, goal = y[0], y[-1]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            v = np.gradient(y, t, axis=0, edge_order=2)
            a = np.gradient(v, t, axis=0, edge_order=2)
            target = tau * tau * a - self._alpha_z * (self._beta_z * (goal - y) - tau * v)
        if not np.all(np.isfinite(target)):
            raise InputError(
                "path", "(demonstration)", "its numerical accelerations overflow", "DMP.imitate"
            )
        amplitude = y.max(axis=0) - y.min(axis=0)
        fallback = np.abs(goal - y0) < AMPLITUDE_RTOL * amplitude
        amplitude = np.where(amplitude > 0.0, amplitude, 1.0)
        scale = np.where(fallback, amplitude, goal - y0)
        phi = self._basis(np.exp(-self._alpha_x * (t - t[0]) / tau))
        weights = np.zeros((self._n_dims, self._n_basis))
        for d in range(self._n_dims):
            if scale[d] != 0.0:
                with np.errstate(over="ignore", invalid="ignore"):
                    weights[d] = np.linalg.lstsq(phi, target[:, d] / scale[d], rcond=None)[0]
        if not np.all(np.isfinite(weights)):
            raise InputError("path", "(demonstration)", "gives non-finite weights", "DMP.imitate")
        self._weights, self._fallback, self._amplitude = weights, fallback, amplitude
        return self

    def forcing(self, x: Any, y0: Any, goal: Any) -> np.ndarray:
        """The forcing term ``f(x)`` at phases ``x`` ``(K,)``: ``(K, n_dims)``."""
        xs = finite_array(x, "x", "DMP.forcing", shape=(None,))
        start, g = self._pair(y0, goal, "DMP.forcing")
        return (self._basis(xs) @ self._weights.T) * self._scale(start, g)[None, :]

    def _pair(self, y0: Any, goal: Any, where: str) -> tuple[np.ndarray, np.ndarray]:
        shape = (self._n_dims,)
        return (
            finite_array(y0, "y0", where, shape=shape),
            finite_array(goal, "goal", where, shape=shape),
        )

    def rollout(
        self, y0: Any, goal: Any, tau: float = 1.0, dt: float = 0.001
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Integrate from rest at ``y0`` towards ``goal`` over ``t ∈ [0, τ]``.

        ``y0``, ``goal``: ``(n_dims,)``; ``tau`` (s) ``> 0``; ``dt`` (s) ``> 0`` and at most
        ``2 τ / α_z`` (RK4 is stable for ``|λ| dt <= 2.78``; the spring's eigenvalue is
        ``α_z / (2 τ)``). Takes
        ``N = ceil(τ / dt)`` (rounded to the nearest integer when within 1e-9 of it) RK4
        steps of ``dt``. Returns ``times`` ``(N + 1,)``, ``positions`` and ``velocities``
        ``(N + 1, n_dims)`` (``ẏ = z / τ``).
        """
        where = "DMP.rollout"
        start, g = self._pair(y0, goal, where)
        tau = positive_float(tau, "tau", where)
        dt = positive_float(dt, "dt", where)
        ratio = tau / dt
        if not ratio <= MAX_ROLLOUT_STEPS:
            raise InputError(
                "dt", dt, f"gives more than {MAX_ROLLOUT_STEPS:,} steps for tau = {tau:g}", where
            )
        if dt * self._alpha_z > 2.0 * tau:
            raise InputError(
                "dt",
                dt,
                f"must be <= 2 tau / alpha_z = {2.0 * tau / self._alpha_z:g} s for a stable "
                f"RK4 step (tau = {tau:g} s)",
                where,
            )
        n = max(1, round(ratio) if abs(ratio - round(ratio)) < 1e-9 * ratio else math.ceil(ratio))
        h = dt / tau  # step in phase time s = t / τ: d/ds (y, z) = (z, α_z(β_z(g − y) − z) + f)
        with np.errstate(over="ignore", invalid="ignore"):
            ys, zs = dmp_rollout_kernel(
                start,
                g,
                self._scale(start, g),
                self._weights,
                self._centres,
                self._widths,
                self._alpha_x,
                self._alpha_z,
                self._beta_z,
                h,
                n,
            )
        if not (np.all(np.isfinite(ys)) and np.all(np.isfinite(zs / tau))):
            raise InputError("goal", g, "the rollout overflows (values too large)", where)
        times = np.arange(n + 1) * dt
        return times, ys, zs / tau

    def __repr__(self) -> str:
        fitted = bool(np.any(self._weights))
        return (
            f"DMP(n_dims={self._n_dims}, n_basis={self._n_basis}, alpha_z={self._alpha_z:g}, "
            f"beta_z={self._beta_z:g}, alpha_x={self._alpha_x:g}, fitted={fitted})"
        )


class DmpProblem(Protocol):
    """What a run needs of a DMP file (:class:`contactmech.files.dmp_file.DmpProblem` has
    it; the control layer does not import the file readers): the demonstration ``times``
    ``(T,)`` (s) and ``path`` ``(T, n)``, the new ``start``, ``goal`` ``(n,)``, ``tau`` and
    ``dt`` (s), ``n_basis``, ``n_dims`` and the names ``source`` and ``demonstration``."""

    @property
    def source(self) -> str: ...
    @property
    def demonstration(self) -> str: ...
    @property
    def times(self) -> np.ndarray: ...
    @property
    def path(self) -> np.ndarray: ...
    @property
    def start(self) -> np.ndarray: ...
    @property
    def goal(self) -> np.ndarray: ...
    @property
    def tau(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def n_basis(self) -> int: ...
    @property
    def n_dims(self) -> int: ...


#: Most rollout samples ``--json`` prints (plus the last one).
MAX_JSON_SAMPLES = 1000


@dataclass(frozen=True, eq=False, kw_only=True)
class DmpRun:
    """The fitted DMP, its reproduction of the demonstration and the new rollout.

    ``reproduction`` and ``rollout``: ``(times (N,), positions (N, n), velocities (N, n))``.
    """

    problem: DmpProblem
    dmp: DMP
    reproduction: tuple[np.ndarray, np.ndarray, np.ndarray]
    rollout: tuple[np.ndarray, np.ndarray, np.ndarray]
    imitation_error: float

    def to_dict(self) -> dict[str, Any]:
        """The JSON fields of ``contactmech dmp --json`` (listed in :mod:`contactmech.cli.dmp`)."""
        p = self.problem
        times, pos, vel = self.rollout
        stride = max(1, math.ceil((len(times) - 1) / MAX_JSON_SAMPLES))
        rows = list(range(0, len(times), stride))
        if rows[-1] != len(times) - 1:
            rows.append(len(times) - 1)
        return {
            "file": p.source,
            "demonstration": p.demonstration,
            "n_dims": p.n_dims,
            "n_basis": p.n_basis,
            "start": p.start,
            "goal": p.goal,
            "tau": p.tau,
            "dt": p.dt,
            "fallback": self.dmp.fallback,
            "imitation_error": self.imitation_error,
            "stride": stride,
            "times": times[rows],
            "positions": pos[rows],
            "velocities": vel[rows],
        }


#: The reproduction's step as a fraction of the demonstration's duration, at most.
REPRODUCTION_STEP = 1e-3


def run_dmp(problem: DmpProblem) -> DmpRun:
    """Imitate ``problem``'s demonstration; reproduce it and roll out the new motion."""
    t, path = problem.times, problem.path
    dmp = DMP(problem.n_dims, n_basis=problem.n_basis).imitate(t, path)
    duration = float(t[-1] - t[0])
    # the reproduction runs over the demonstration's own duration: the file's dt (chosen for
    # its tau) may be too coarse for it, so it takes at most REPRODUCTION_STEP of it
    step = min(problem.dt, REPRODUCTION_STEP * duration)
    reproduction = dmp.rollout(path[0], path[-1], tau=duration, dt=step)
    rt, ry, _ = reproduction
    error = max(
        float(np.max(np.abs(np.interp(t - t[0], rt, ry[:, d]) - path[:, d])))
        for d in range(problem.n_dims)
    )
    rollout = dmp.rollout(problem.start, problem.goal, tau=problem.tau, dt=problem.dt)
    return DmpRun(
        problem=problem,
        dmp=dmp,
        reproduction=reproduction,
        rollout=rollout,
        imitation_error=error,
    )
