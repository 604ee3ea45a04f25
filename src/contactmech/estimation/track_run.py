"""``contactmech track``: a closed-loop push sensed by vision and the pusher's F/T, tracked.

:func:`run_track` runs a push-MPC task (:func:`~contactmech.control.push.task.run_push_mpc`: a
straight line, a figure-eight or a planned push, on the push simulator as the plant) as the
truth, reads its sensors -- vision: the slider pose ``(x, y, θ)`` at ``vision_rate`` Hz with
Gaussian noise ``vision_sigma`` and no frames over ``dropout = (t0, t1)``; the pusher's
force/torque sensor on the plant (:mod:`~contactmech.pushing.pusher_sensing`, world frame,
noise ``force_noise`` N) -- and tracks the slider with
:func:`~contactmech.estimation.push_tracker.track_push` on the controller's pusher-slider
model, the MPC's commands as its inputs. All noise is seeded (``seed``).

The :class:`TrackReport` has the estimate's RMSE (position, angle, contact offset) against
the truth, the raw vision RMSE over the frames that came, the position error when vision
returns after the dropout, and consistency: the NEES ``ε_k = e_kᵀ P_k⁻¹ e_k`` per sample, its
run average and that average's 95 % χ² bounds ``χ²_{4T}(0.025, 0.975) / T`` (Bar-Shalom, Li
& Kirubarajan §5.4.2; :mod:`.consistency`). Its ``status`` is the tracker's, downgraded to
``inconsistent`` when the estimate is no better than raw vision (position RMSE above the raw
RMSE); ``success`` follows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.control.push.task import PushMPCProblem, run_push_mpc
from contactmech.dynamics.sensors import ForceTorqueSensor
from contactmech.estimation.consistency import chi2_bounds, nees
from contactmech.estimation.filtering import Gaussian
from contactmech.estimation.push_tracker import TrackerMethod, track_push
from contactmech.estimation.status import EstimateStatus
from contactmech.pushing.pusher_sensing import PUSHER, pusher_readings
from contactmech.result import SolverResult

__all__ = ["TrackProblem", "TrackReport", "run_track"]


@dataclass(frozen=True, eq=False, kw_only=True)
class TrackProblem:
    """A track file (:mod:`contactmech.files.track_file`): the push-MPC ``task`` to run and
    sense, ``vision_sigma`` ``(3,)`` (m, m, rad), ``vision_rate`` (Hz), ``dropout`` ``(t0,
    t1)`` (s) or None, ``force_noise`` (N, > 0; None: no force/torque sensor),
    ``process_sigma`` ``(4,)`` (the tracker's process noise per √s), ``initial_sigma``
    ``(4,)`` (its prior's standard deviations about the first frame) and ``seed``."""

    source: str
    task: PushMPCProblem
    vision_sigma: np.ndarray
    vision_rate: float
    dropout: tuple[float, float] | None
    force_noise: float | None
    process_sigma: np.ndarray
    initial_sigma: np.ndarray
    seed: int


@dataclass(frozen=True, kw_only=True)
class TrackReport(SolverResult):
    """A tracked push: ``times`` ``(T,)``, ``truth``, ``means`` ``(T, 4)``, ``covariances``
    ``(T, 4, 4)``, ``vision`` ``(T, 3)`` (NaN rows: no frame), ``forces`` ``(T - 1, 2)`` (the
    sensed pusher force on the slider, world; NaN without the sensor), ``dropout`` ``(T,)``;
    ``rmse`` and ``raw_rmse`` (dicts, m and rad), ``nees`` ``(T,)``, ``nees_mean`` and
    ``nees_bounds``; ``error_after_dropout`` (m, NaN without a dropout); ``mpc_status`` of the
    closed loop that made the truth."""

    times: np.ndarray
    truth: np.ndarray
    means: np.ndarray
    covariances: np.ndarray
    vision: np.ndarray
    forces: np.ndarray
    dropout: np.ndarray
    rmse: dict[str, float]
    raw_rmse: dict[str, float]
    nees: np.ndarray
    nees_mean: float
    nees_bounds: tuple[float, float]
    error_after_dropout: float
    vision_updates: int
    force_updates: int
    mpc_status: str
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: TrackerMethod

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``contactmech track --json`` (module docstring): ``status``,
        ``success``, ``message``, ``rmse`` ``{position, angle, contact_offset}``, ``raw_rmse``
        ``{position, angle}``, ``nees`` ``{mean, bounds, inside_fraction}`` (the share of
        samples inside the single-sample 95 % bounds ``χ²_4``), ``error_after_dropout``,
        ``vision_updates``, ``force_updates``, ``mean_nis``, ``mpc_status``, ``times`` and
        ``means`` ``[[x, y, θ, p_y], ...]``."""
        lo, hi = chi2_bounds(4)
        inside = float(np.mean((self.nees >= lo) & (self.nees <= hi)))
        drop = self.error_after_dropout
        return {
            "status": self.status.value,
            "success": self.success,
            "message": self.message,
            "rmse": self.rmse,
            "raw_rmse": self.raw_rmse,
            "nees": {
                "mean": self.nees_mean,
                "bounds": list(self.nees_bounds),
                "inside_fraction": inside,
            },
            "error_after_dropout": None if math.isnan(drop) else drop,
            "vision_updates": self.vision_updates,
            "force_updates": self.force_updates,
            "mean_nis": self.residual,
            "mpc_status": self.mpc_status,
            "times": self.times.tolist(),
            "means": self.means.tolist(),
        }


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2))) if len(x) else math.nan


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi)


def run_track(problem: TrackProblem) -> TrackReport:
    """Run, sense and track ``problem`` (module docstring)."""
    _, run = run_push_mpc(problem.task)
    task = problem.task
    rng = np.random.default_rng(problem.seed)
    truth, times, u = run.states, run.times, run.inputs
    steps = len(u)
    dt = task.settings.dt
    every = max(1, round(1.0 / (problem.vision_rate * dt)))
    vision = truth[:, :3] + problem.vision_sigma * rng.normal(size=(steps + 1, 3))
    vision[np.arange(steps + 1) % every != 0] = np.nan
    off = np.zeros(steps + 1, dtype=bool)
    if problem.dropout is not None:
        off = (times >= problem.dropout[0]) & (times < problem.dropout[1])
    vision[off] = np.nan
    forces = np.full((steps, 2), np.nan)
    if problem.force_noise is not None:
        sensor = ForceTorqueSensor("pusher_ft", PUSHER, noise=[problem.force_noise, 0.0],
                                   seed=problem.seed + 1)  # fmt: skip
        read = pusher_readings([sensor], task.plant, truth[:, :3], run.twists,
                               run.pusher[:, None, :], np.zeros(steps))  # fmt: skip
        forces = -read["pusher_ft"][:, :2]  # the pusher's force on the slider
    start = np.r_[vision[0], truth[0, 3]] if np.all(np.isfinite(vision[0])) else truth[0]
    prior = Gaussian(start, np.diag(problem.initial_sigma**2))
    track = track_push(
        task.model, u, dt, vision, forces if problem.force_noise is not None else None,
        initial=prior, vision_sigma=problem.vision_sigma,
        force_sigma=problem.force_noise or 1.0, process_sigma=problem.process_sigma,
    )  # fmt: skip
    error = track.means - truth
    error[:, 2] = _wrap(error[:, 2])
    seen = np.all(np.isfinite(vision), axis=1)
    raw = vision[seen] - truth[seen, :3]
    rmse = {
        "position": _rms(np.hypot(error[:, 0], error[:, 1])),
        "angle": _rms(error[:, 2]),
        "contact_offset": _rms(error[:, 3]),
    }
    raw_rmse = {"position": _rms(np.hypot(raw[:, 0], raw[:, 1])), "angle": _rms(_wrap(raw[:, 2]))}
    eps = nees(error, track.covariances)
    after = np.flatnonzero(off[:-1] & ~off[1:]) + 1  # the first sample after the dropout
    back = float(np.hypot(*error[after[0], :2])) if len(after) else math.nan
    status, message = track.status, track.message
    if status.success and not rmse["position"] <= raw_rmse["position"]:
        status = EstimateStatus.INCONSISTENT
        message += (
            f"; the estimate ({1e3 * rmse['position']:.3g} mm RMS) is no better than raw vision "
            f"({1e3 * raw_rmse['position']:.3g} mm)"
        )
    return TrackReport(
        times=times, truth=truth, means=track.means, covariances=track.covariances,
        vision=vision, forces=forces, dropout=off, rmse=rmse, raw_rmse=raw_rmse, nees=eps,
        nees_mean=float(eps.mean()), nees_bounds=chi2_bounds(4, runs=len(eps)),
        error_after_dropout=back, vision_updates=track.vision_updates,
        force_updates=track.force_updates, mpc_status=run.status.value, status=status,
        message=message, iterations=track.iterations, residual=track.residual,
        tolerance=math.nan, method=track.method,
    )  # fmt: skip
