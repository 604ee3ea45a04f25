"""Family-of-modes model-predictive control of pushing (Hogan & Rodriguez, WAFR 2016).

At each control step, three QPs over the horizon ``N``: the first step's contact mode fixed to
sticking, sliding up or sliding down and every later step sticking; the first input of the
cheapest is applied. Each QP, in the deviations ``x̃ = x - x*``, ``ũ = u - u*`` from the
nominal (:mod:`~contactmech.control.push.reference`), is ::

    min  Σ_{k=1}^{N-1} x̃_kᵀ Q x̃_k + x̃_Nᵀ Q_N x̃_N + Σ_{k=0}^{N-1} ũ_kᵀ R_u ũ_k + R_p ṗ_{y,0}²
    s.t. x̃_{k+1} = x̃_k + h (A_k x̃_k + B_k ũ_k) + e_k                (Euler; A, B of the mode)
         γ_down v_n <= v_t <= γ_up v_n  (sticking)  or  v_t >= γ_up v_n  (sliding up)
         or  v_t <= γ_down v_n  (sliding down), linearised in (p_y, u) about the nominal
         0 <= v_n <= v_max,  |v_t| <= v_max,  p_y within the face (less a margin)

``A_k, B_k`` are :meth:`~contactmech.pushing.pusher_slider.PusherSlider.linearize` at
``(x*(t + k h), u*(t + k h))``; ``e_0 = h (f_mode - f_stick)(x*_0, u*_0)`` is the offset of a
sliding mode at the sticking nominal (``e_k = 0`` otherwise: the nominal is an exact sticking
motion, and the plant is integrated exactly, so Euler's own defect along it is not an error to
correct). ``R = (R_vn, R_vt, R_p)``: the third weight, on the
contact's sliding rate ``ṗ_y = (p_{y,1} - p_{y,0}) / h``, is Hogan & Rodriguez's weight on their
third input.

Solver: OSQP (Stellato et al. 2020), one sparse problem per mode, set up once; each control
step updates only the matrix values (the sparsity pattern is fixed) and the vectors, and
warm-starts from that mode's previous solution. The answer is re-checked (equality and bound
residuals of the chosen QP) before it is applied.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import sparse

from contactmech.control.push.reference import PushReference
from contactmech.errors import InputError
from contactmech.pushing.pusher_slider import PusherSlider, PusherSliderMode
from contactmech.result import SolverResult, Status, TextEnum
from contactmech.validation import finite_array, finite_float, positive_float, positive_int

__all__ = ["FamilyOfModesMPC", "MPCMethod", "MPCSettings", "MPCStatus", "MPCStep", "wrap_angle"]

MODES = (PusherSliderMode.STICKING, PusherSliderMode.SLIDING_UP, PusherSliderMode.SLIDING_DOWN)
#: OSQP's settings for every QP (warm starts on; no polishing: the three QPs are compared by
#: their objective, which ADMM's tolerance already fixes well enough to rank them).
OSQP_SETTINGS: dict[str, Any] = {
    "verbose": False,
    "warm_starting": True,
    "polishing": False,
    "eps_abs": 1e-5,
    "eps_rel": 1e-5,
    "max_iter": 20000,
}
#: Largest equality or bound violation (in the QP's units) accepted from a QP solution.
QP_RESIDUAL_TOLERANCE = 1e-4


class MPCMethod(TextEnum):
    """The controller: family of modes (three QPs) or mixed-integer (one MIQP)."""

    FOM = "fom"
    MIQP = "miqp"


class MPCStatus(Status):
    """How a control step ended."""

    SOLVED = "solved"
    FALLBACK = "fallback"  # no QP solved: the nominal input was applied


def wrap_angle(a: Any) -> Any:
    """``a`` wrapped into ``[-π, π)``.

    >>> round(float(wrap_angle(3 * math.pi / 2)), 12)
    -1.570796326795
    """
    return (np.asarray(a, dtype=float) + math.pi) % (2 * math.pi) - math.pi


def _weights(value: Any, name: str, size: int) -> np.ndarray:
    w = finite_array(value, name, shape=(size,))
    if np.any(w < 0):
        raise InputError(name, value, "weights must be >= 0")
    return w


@dataclass(frozen=True, eq=False)
class MPCSettings:
    """Controller settings; defaults are Hogan & Rodriguez's (WAFR 2016).

    ``horizon`` ``N``; ``dt`` ``h`` (s); ``Q``, ``Q_N`` ``(4,)`` diagonal weights on
    ``(x, y, θ, p_y)``; ``R`` ``(3,)`` on ``(v_n, v_t, ṗ_y)``; ``v_max`` (m/s) bounds
    ``0 <= v_n <= v_max``, ``|v_t| <= v_max``; ``face_margin``: the fraction of each half of
    the face kept free of the contact; ``method``: :class:`MPCMethod`.
    """

    horizon: int = 35
    dt: float = 0.03
    Q: Any = (30.0, 30.0, 1.0, 0.0)
    Q_N: Any = (6000.0, 6000.0, 200.0, 0.0)
    R: Any = (0.5, 0.5, 0.005)
    v_max: float = 0.1
    face_margin: float = 0.1
    method: MPCMethod = MPCMethod.FOM

    def __post_init__(self) -> None:
        object.__setattr__(self, "horizon", positive_int(self.horizon, "horizon"))
        object.__setattr__(self, "dt", positive_float(self.dt, "dt"))
        object.__setattr__(self, "Q", _weights(self.Q, "Q", 4))
        object.__setattr__(self, "Q_N", _weights(self.Q_N, "Q_N", 4))
        object.__setattr__(self, "R", _weights(self.R, "R", 3))
        object.__setattr__(self, "v_max", positive_float(self.v_max, "v_max"))
        margin = finite_float(self.face_margin, "face_margin", low=0.0)
        if not margin < 1.0:
            raise InputError("face_margin", self.face_margin, "must be in [0, 1)")
        object.__setattr__(self, "face_margin", margin)
        try:
            object.__setattr__(self, "method", MPCMethod(self.method))
        except ValueError:
            raise InputError("method", self.method, "must be fom or miqp") from None
        if self.R[0] <= 0 or self.R[1] <= 0:
            raise InputError("R", self.R.tolist(), "the input weights must be > 0")


@dataclass(frozen=True, kw_only=True)
class MPCStep(SolverResult):
    """One control step.

    ``u`` ``(2,)``: the input applied ``(v_n, v_t)``; ``mode``: the first-step mode of the
    cheapest QP; ``costs`` ``(3,)``: each mode's optimal cost (``inf`` if that QP failed);
    ``predicted`` ``(N + 1, 4)``: the chosen QP's predicted states; ``solve_time``: wall time of
    the three solves (s); ``residual``: the chosen QP's worst constraint violation;
    ``iterations``: ADMM iterations of the three solves.
    """

    u: np.ndarray
    mode: PusherSliderMode
    costs: np.ndarray
    predicted: np.ndarray
    solve_time: float
    status: MPCStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: MPCMethod


class _Pattern:
    """The QP's fixed sparsity: COO rows and columns and the CSC permutation of the values.

    Variables ``z = (ũ_0, x̃_1, ũ_1, x̃_2, ..., ũ_{N-1}, x̃_N)``; rows: dynamics ``4N``, motion
    cone ``2N`` (up, down), input bounds ``2N``, contact on the face ``N``.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        i4, j4 = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
        i42, j42 = np.meshgrid(np.arange(4), np.arange(2), indexing="ij")
        for k in range(n):
            r = 4 * k
            rows += [r + np.arange(4)]
            cols += [self.ix(k + 1) + np.arange(4)]
            if k > 0:
                rows += [r + i4.ravel()]
                cols += [self.ix(k) + j4.ravel()]
            rows += [r + i42.ravel()]
            cols += [self.iu(k) + j42.ravel()]
        self.n_dyn = sum(len(r) for r in rows)
        for k in range(n):
            r = 4 * n + 2 * k
            for side in range(2):
                rows += [np.array([r + side] * 2)]
                cols += [self.iu(k) + np.arange(2)]
                if k > 0:
                    rows += [np.array([r + side])]
                    cols += [np.array([self.ix(k) + 3])]
        self.n_cone = sum(len(r) for r in rows) - self.n_dyn
        for k in range(n):
            rows += [6 * n + 2 * k + np.arange(2), np.array([8 * n + k])]
            cols += [self.iu(k) + np.arange(2), np.array([self.ix(k + 1) + 3])]
        self.rows = np.concatenate(rows)
        self.cols = np.concatenate(cols)
        self.m = 9 * n
        ids = np.arange(1, len(self.rows) + 1, dtype=float)
        pattern = sparse.coo_matrix((ids, (self.rows, self.cols)), shape=(self.m, 6 * n)).tocsc()
        self.perm = pattern.data.astype(int) - 1
        self.indices, self.indptr = pattern.indices, pattern.indptr

    @staticmethod
    def iu(k: int) -> int:
        """Column of ``ũ_k``."""
        return 6 * k

    @staticmethod
    def ix(k: int) -> int:
        """Column of ``x̃_k`` (``k >= 1``)."""
        return 6 * (k - 1) + 2

    def matrix(self, values: np.ndarray) -> sparse.csc_matrix:
        """The constraint matrix with COO-ordered ``values``."""
        return sparse.csc_matrix(
            (values[self.perm], self.indices, self.indptr), shape=(self.m, 6 * self.n)
        )


class FamilyOfModesMPC:
    """The family-of-modes controller of one pusher-slider and one reference.

    ``control(t, state)`` returns the :class:`MPCStep` at time ``t`` (s) for the measured
    ``state`` ``(4,)``. The object holds three OSQP solvers and their warm starts (its only
    state); the matrices are built once and their values updated at each step.
    """

    def __init__(
        self, model: PusherSlider, reference: PushReference, settings: MPCSettings | None = None
    ) -> None:
        import osqp  # the planning extra: imported here so that the core does not need it

        self.model = model
        self.reference = reference
        self.settings = settings if settings is not None else MPCSettings()
        s, n = self.settings, self.settings.horizon
        self.pattern = _Pattern(n)
        half = self.settings.face_margin * 0.5 * (model.face.high - model.face.low)
        self.p_bounds = (model.face.low + half, model.face.high - half)
        diag = np.concatenate([np.concatenate([s.R[:2], s.Q]) for _ in range(n)])
        diag[-4:] = s.Q_N
        self._slip_weight = float(s.R[2]) / s.dt**2
        diag[self.pattern.ix(1) + 3] += self._slip_weight
        self.P = sparse.diags(2.0 * diag).tocsc()
        self._osqp = osqp
        self.solvers = []
        for values, lo, up, q in self._problems(0.0, np.zeros(4)):
            solver = osqp.OSQP()
            solver.setup(
                self.P,
                q,
                self.pattern.matrix(values),
                lo,
                up,
                **OSQP_SETTINGS,
            )
            self.solvers.append(solver)

    # ---------------------------------------------------------------- the QP data

    def _problems(
        self, t: float, x0: np.ndarray
    ) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        """COO values, bounds ``l``, ``u`` and ``q`` of the three QPs (:data:`MODES` order).

        They differ only in the first step: its ``A_0``, ``B_0``, ``e_0`` and cone rows.
        """
        h = self.settings.dt
        values, lower, upper, q, xs, us = self._problem(t, x0)
        _, b_stick = self.model.linearize(xs[0], us[0], PusherSliderMode.STICKING)
        out = [(values, lower, upper, q)]
        eye = np.eye(4)
        for mode in MODES[1:]:
            a0, b0 = self.model.linearize(xs[0], us[0], mode)
            vals = values.copy()
            vals[4:12] = -h * b0.ravel()  # the ũ_0 block of the first dynamics rows
            lo, up = self._mode_bounds(lower, upper, mode)
            lo[:4] = up[:4] = h * (b0 - b_stick) @ us[0] + (eye + h * a0) @ x0
            out.append((vals, lo, up, q))
        return out

    def _problem(
        self, t: float, x0: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """COO values, bounds ``l``, ``u``, ``q`` of the all-sticking QP; the nominal."""
        s, n, h, pat = self.settings, self.settings.horizon, self.settings.dt, self.pattern
        xs, us = self.reference.at(t + h * np.arange(n + 1))
        a, b = self.model.linearize(xs[:n], us[:n], PusherSliderMode.STICKING)
        e = np.zeros((n, 4))  # the nominal sticks: no offset after the first step
        values = np.empty(len(pat.rows))
        pos, eye = 0, np.eye(4)
        for k in range(n):
            values[pos : pos + 4] = 1.0
            pos += 4
            if k > 0:
                values[pos : pos + 16] = -(eye + h * a[k]).ravel()
                pos += 16
            values[pos : pos + 8] = -h * b[k].ravel()
            pos += 8
        gu, gd, dgu, dgd = self.model.cone_slopes(xs[:n, 3])
        vn, vt = us[:n, 0], us[:n, 1]
        lower, upper = np.empty(pat.m), np.empty(pat.m)
        e0 = e.copy()
        e0[0] += (eye + h * a[0]) @ x0
        lower[: 4 * n] = upper[: 4 * n] = e0.ravel()
        for k in range(n):
            r = 4 * n + 2 * k
            for side, (g, dg) in enumerate(((gu, dgu), (gd, dgd))):
                values[pos : pos + 2] = (-g[k], 1.0)
                pos += 2
                offset = vt[k] - g[k] * vn[k]  # the cone row at the nominal
                if k > 0:
                    values[pos] = -dg[k] * vn[k]
                    pos += 1
                else:
                    offset += -dg[k] * vn[k] * x0[3]
                if side == 0:  # v_t - γ_up v_n <= 0
                    lower[r], upper[r] = -np.inf, -offset
                else:  # v_t - γ_down v_n >= 0
                    lower[r + 1], upper[r + 1] = -offset, np.inf
        values[pos:] = 1.0
        r = 6 * n
        lower[r : r + 2 * n : 2], upper[r : r + 2 * n : 2] = -vn, s.v_max - vn
        lower[r + 1 : r + 2 * n : 2] = -s.v_max - vt
        upper[r + 1 : r + 2 * n : 2] = s.v_max - vt
        lower[8 * n :] = self.p_bounds[0] - xs[1:, 3]
        upper[8 * n :] = self.p_bounds[1] - xs[1:, 3]
        q = np.zeros(6 * n)
        q[pat.ix(1) + 3] = -2.0 * self._slip_weight * x0[3]
        return values, lower, upper, q, xs, us

    def _mode_bounds(
        self, lower: np.ndarray, upper: np.ndarray, mode: PusherSliderMode
    ) -> tuple[np.ndarray, np.ndarray]:
        """The first step's cone rows of ``mode`` (sticking after)."""
        lo, up = lower.copy(), upper.copy()
        r = 4 * self.settings.horizon
        if mode is PusherSliderMode.SLIDING_UP:  # v_t - γ_up v_n >= 0; down row free
            lo[r], up[r] = upper[r], np.inf
            lo[r + 1], up[r + 1] = -np.inf, np.inf
        elif mode is PusherSliderMode.SLIDING_DOWN:  # v_t - γ_down v_n <= 0; up row free
            lo[r], up[r] = -np.inf, np.inf
            lo[r + 1], up[r + 1] = -np.inf, lower[r + 1]
        return lo, up

    # ---------------------------------------------------------------- control

    def deviation(self, t: float, state: Any) -> np.ndarray:
        """``x̃_0 = state - x*(t)`` ``(4,)`` with the angle wrapped."""
        x = finite_array(state, "state", shape=(4,))
        ref, _ = self.reference.at([t])
        d = x - ref[0]
        d[2] = float(wrap_angle(d[2]))
        return d

    def control(self, t: float, state: Any) -> MPCStep:
        """Solve the three QPs at time ``t`` for the measured ``state`` ``(4,)``."""
        x0 = self.deviation(t, state)
        n, pat = self.settings.horizon, self.pattern
        start = time.perf_counter()
        costs = np.full(3, np.inf)
        best: tuple[int, np.ndarray, float] | None = None
        iterations = 0
        data = []
        for j, (values, lo, up, q) in enumerate(self._problems(t, x0)):
            solver = self.solvers[j]
            solver.update(q=q, l=lo, u=up, Ax=values[pat.perm])
            res = solver.solve(raise_error=False)
            iterations += int(res.info.iter)
            if res.info.status_val != self._osqp.SolverStatus.OSQP_SOLVED:
                continue
            z = np.asarray(res.x)
            residual = self._residual(values, lo, up, z)
            if residual > QP_RESIDUAL_TOLERANCE:
                continue
            costs[j] = float(res.info.obj_val)
            data.append((j, z, residual))
        elapsed = time.perf_counter() - start
        for j, z, residual in data:
            if best is None or costs[j] < costs[best[0]]:
                best = (j, z, residual)
        _, u_nom = self.reference.at([t])
        if best is None:
            u = np.clip(u_nom[0], [0.0, -self.settings.v_max], self.settings.v_max)
            return MPCStep(
                u=u,
                mode=PusherSliderMode.STICKING,
                costs=costs,
                predicted=np.tile(x0, (n + 1, 1)),
                solve_time=elapsed,
                status=MPCStatus.FALLBACK,
                message="no QP solved: the nominal input was applied",
                iterations=iterations,
                residual=math.inf,
                tolerance=QP_RESIDUAL_TOLERANCE,
                method=MPCMethod.FOM,
            )
        j, z, residual = best
        blocks = z.reshape(n, 6)
        u = np.clip(u_nom[0] + blocks[0, :2], [0.0, -self.settings.v_max], self.settings.v_max)
        xs, _ = self.reference.at(t + self.settings.dt * np.arange(n + 1))
        predicted = xs + np.vstack([x0, blocks[:, 2:]])
        return MPCStep(
            u=u,
            mode=MODES[j],
            costs=costs,
            predicted=predicted,
            solve_time=elapsed,
            status=MPCStatus.SOLVED,
            message=f"cheapest first mode: {MODES[j].value}",
            iterations=iterations,
            residual=residual,
            tolerance=QP_RESIDUAL_TOLERANCE,
            method=MPCMethod.FOM,
        )

    def _residual(self, values: np.ndarray, lo: np.ndarray, up: np.ndarray, z: np.ndarray) -> float:
        """Worst violation of ``l <= A z <= u`` (re-checked after the solve)."""
        pat = self.pattern
        az = np.bincount(pat.rows, weights=values * z[pat.cols], minlength=pat.m)
        return float(max(np.max(lo - az, initial=0.0), np.max(az - up, initial=0.0)))
