"""Tracking a pushed slider from vision and the pusher's force/torque sensor.

The process is the pusher-slider model (:class:`~contactmech.pushing.pusher_slider.PusherSlider`,
Hogan & Rodriguez 2016) on the state ``x = (x, y, θ, p_y)`` with the commanded pusher velocity
``u``, stepped by explicit Euler, ``x_{k+1} = x_k + h f_mode(x_k, u_k)`` (the mode from the motion
cone at the estimate), plus white process noise ``Q = h diag(σ_q²)``. Two sensors correct it
in an extended Kalman filter (:mod:`~contactmech.estimation.kalman`; Thrun, Burgard & Fox,
*Probabilistic Robotics*, Table 3.3):

* vision: the slider pose ``(x, y, θ)`` with noise ``σ_v`` when a frame arrives (a row of NaN
  when it does not: a lower rate or a dropout);
* force/torque: the pusher's force on the slider in the world frame, ``R(θ) W(V)[:2]``, where
  ``V`` is the slider twist the model predicts and ``W`` the ellipsoidal limit surface's wrench
  for it (quasi-static pushing: the pusher's force is the applied wrench's force). It depends on
  ``θ`` and on the contact offset ``p_y`` (through the twist), so it keeps those observable
  while vision is away.

Angles in innovations are wrapped to ``(-π, π]``. ``residual``: the mean normalised
innovation squared per measured component (about 1 for a consistent filter).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.filtering import Gaussian
from contactmech.estimation.status import EstimateStatus
from contactmech.pushing.pusher_slider import PusherSlider
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, positive_float, positive_int

__all__ = ["PushTrack", "SensedPush", "TrackerMethod", "pusher_force", "sensed_push", "track_push"]


class TrackerMethod(TextEnum):
    """The extended Kalman filter on the pusher-slider model."""

    EKF_PUSHER_SLIDER = "ekf_pusher_slider"


def pusher_force(model: PusherSlider, state: Any, u: Any) -> np.ndarray:
    """The pusher's force ``(2,)`` (N, world frame) on the slider at ``state`` ``(4,)`` for the
    pusher velocity ``u`` ``(2,)``: ``R(θ) W(V)[:2]`` (module docstring).

    >>> from contactmech.pushing.limit_surface import limit_surface
    >>> from contactmech.pushing.pusher_slider import pusher_slider
    >>> from contactmech.pushing.support import box_support
    >>> box = box_support(0.09, 0.09)
    >>> model = pusher_slider(limit_surface(box, 0.35, 10.0), box, "left", 0.3)
    >>> pusher_force(model, [0, 0, 0, 0], [0.05, 0.0]).round(6) + 0.0  # straight: μ f_n
    array([3.5, 0. ])
    """
    s = np.asarray(state, dtype=float)
    v = np.asarray(u, dtype=float)
    return _forces(model, s[None], v, model.mode_of(s, v))[0]


def _forces(model: PusherSlider, states: np.ndarray, u: np.ndarray, mode: Any) -> np.ndarray:
    """:func:`pusher_force` ``(K, 2)`` at states ``(K, 4)`` in one ``mode`` (the ellipsoid's
    ``W = f_max (u_x, u_y, c u_ω) / |u|``, ``u = (v_x, v_y, c ω)``, written out batched)."""
    twist = model.body_twist(states, np.tile(u, (len(states), 1)), mode)
    c = model.ls.c
    scaled = twist * np.array([1.0, 1.0, c])
    norm = np.linalg.norm(scaled, axis=1, keepdims=True)
    force = model.ls.f_max * scaled[:, :2] / np.where(norm > 0, norm, 1.0)
    co, si = np.cos(states[:, 2]), np.sin(states[:, 2])
    return np.column_stack(
        [co * force[:, 0] - si * force[:, 1], si * force[:, 0] + co * force[:, 1]]
    )


def _force_jacobian(
    model: PusherSlider, x: np.ndarray, u: np.ndarray, mode: Any
) -> tuple[np.ndarray, np.ndarray]:
    """``(f(x) (2,), ∂f/∂x (2, 4))`` by central differences, all nine states in one batch."""
    steps = 1e-6 * (1.0 + np.abs(x))
    states = np.vstack([x, x + np.diag(steps), x - np.diag(steps)])
    f = _forces(model, states, u, mode)
    return f[0], ((f[1:5] - f[5:9]) / (2 * steps)[:, None]).T


@dataclass(frozen=True, kw_only=True)
class PushTrack(SolverResult):
    """The tracked push: ``means`` ``(T, 4)`` and ``covariances`` ``(T, 4, 4)`` of
    ``(x, y, θ, p_y)`` at the ``T`` samples; ``vision_updates`` and ``force_updates`` the
    corrections made."""

    means: np.ndarray
    covariances: np.ndarray
    vision_updates: int
    force_updates: int
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: TrackerMethod


def _rows(value: Any, field: str, shape: tuple[int, int]) -> np.ndarray:
    """A measurement log ``shape`` whose NaN rows are missing samples (±inf refused)."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field, value, "must be an array of numbers") from None
    if a.shape != shape:
        raise InputError(field, a.shape, f"must have shape {shape}")
    if np.any(np.isinf(a)):
        raise InputError(field, int(np.argwhere(np.isinf(a))[0, 0]), "row is infinite")
    return a


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi)


def track_push(
    model: PusherSlider,
    controls: Any,
    dt: float,
    vision: Any,
    forces: Any = None,
    *,
    initial: Gaussian,
    vision_sigma: Any = (0.002, 0.002, 0.03),
    force_sigma: float = 0.05,
    process_sigma: Any = (0.002, 0.002, 0.02, 0.002),
) -> PushTrack:
    """Track a push (module docstring).

    ``controls`` ``(T - 1, 2)`` the pusher velocities ``(v_n, v_t)`` (m/s) applied over each
    step ``dt`` (s); ``vision`` ``(T, 3)`` poses ``(x, y, θ)`` with NaN rows where no frame
    came (row 0 is the time of ``initial``); ``forces`` ``(T - 1, 2)`` the pusher force over
    each step (N, world; NaN rows or ``None``: no sensor); ``vision_sigma`` ``(3,)`` (m, m,
    rad), ``force_sigma`` (N), ``process_sigma`` ``(4,)`` per √s.
    """
    u = finite_array(controls, "controls", shape=(None, 2))
    steps = u.shape[0]
    h = positive_float(dt, "dt")
    z_v = _rows(vision, "vision", (steps + 1, 3))
    z_f = np.full((steps, 2), np.nan) if forces is None else _rows(forces, "forces", (steps, 2))
    r_v = np.diag(finite_array(vision_sigma, "vision_sigma", shape=(3,)) ** 2)
    r_f = positive_float(force_sigma, "force_sigma") ** 2 * np.eye(2)
    q = h * np.diag(finite_array(process_sigma, "process_sigma", shape=(4,)) ** 2)
    if initial.mean.shape != (4,):
        raise InputError("initial", initial.mean.shape, "must be a belief over (x, y, θ, p_y)")
    means, covs = [initial.mean], [initial.cov]
    belief = initial
    nis, count, n_vision, n_force = 0.0, 0, 0, 0
    for k in range(steps):
        x, uk = belief.mean, u[k]
        mode = model.mode_of(x, uk)
        a_mat, _ = model.linearize(x, uk, mode)  # closed form (Hogan & Rodriguez)
        jac = np.eye(4) + h * a_mat
        belief = Gaussian.of(x + h * model.dynamics(x, uk, mode), jac @ belief.cov @ jac.T + q)
        rows, innov, noise = [], [], []
        if np.all(np.isfinite(z_v[k + 1])):
            rows.append(np.eye(4)[:3])
            innov.append(np.r_[z_v[k + 1, :2] - belief.mean[:2],
                               _wrap(z_v[k + 1, 2:] - belief.mean[2:3])])  # fmt: skip
            noise.append(r_v)
            n_vision += 1
        if np.all(np.isfinite(z_f[k])):
            f_pred, f_jac = _force_jacobian(model, belief.mean, uk, mode)
            rows.append(f_jac)
            innov.append(z_f[k] - f_pred)
            noise.append(r_f)
            n_force += 1
        if rows:
            hm, e = np.vstack(rows), np.concatenate(innov)
            r = np.zeros((len(e), len(e)))
            at = 0
            for block in noise:
                r[at : at + len(block), at : at + len(block)] = block
                at += len(block)
            s = hm @ belief.cov @ hm.T + r
            gain = np.linalg.solve(s, hm @ belief.cov).T
            i_kh = np.eye(4) - gain @ hm
            nis += float(e @ np.linalg.solve(s, e))
            count += len(e)
            cov = i_kh @ belief.cov @ i_kh.T + gain @ r @ gain.T  # Joseph form
            belief = Gaussian.of(belief.mean + gain @ e, cov)
        means.append(belief.mean)
        covs.append(belief.cov)
    residual = nis / count if count else float("nan")
    return PushTrack(
        means=np.array(means), covariances=np.array(covs), vision_updates=n_vision,
        force_updates=n_force, status=EstimateStatus.SOLVED if count else EstimateStatus.DEGENERATE,
        message=f"{steps} steps: {n_vision} vision and {n_force} force corrections, mean NIS "
        f"{residual:.3g} per component", iterations=steps, residual=residual,
        tolerance=float("nan"), method=TrackerMethod.EKF_PUSHER_SLIDER,
    )  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class SensedPush:
    """A simulated push with its sensors: ``times`` ``(T,)``, true ``states`` ``(T, 4)``,
    ``vision`` ``(T, 3)`` (NaN rows: no frame), ``forces`` ``(T - 1, 2)`` (N, world) and the
    ``controls`` ``(T - 1, 2)`` commanded; ``dropout`` ``(T,)`` marks the vision dropout."""

    times: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    vision: np.ndarray
    forces: np.ndarray
    dropout: np.ndarray


def sensed_push(
    model: PusherSlider,
    controls: Any,
    dt: float,
    start: Any,
    *,
    actuation_noise: float = 0.03,
    vision_sigma: Any = (0.002, 0.002, 0.035),
    vision_every: int = 3,
    dropout: tuple[float, float] | None = None,
    force_noise: float = 0.02,
    seed: int = 0,
) -> SensedPush:
    """Simulate a push on ``model`` and what its sensors read (seeded).

    The slider follows the commanded ``controls`` ``(T - 1, 2)`` scaled by ``1 + ε``,
    ``ε ~ N(0, actuation_noise²)`` per component and step (the pusher does not move exactly
    as asked), from ``start`` ``(4,)``; vision sees the pose every ``vision_every`` steps with
    noise ``vision_sigma`` ``(3,)`` and not at all over ``dropout = (t0, t1)`` (s); the
    force/torque sensor reads :func:`pusher_force` of the commanded input with noise
    ``force_noise · f_max``.
    """
    u = finite_array(controls, "controls", shape=(None, 2))
    h = positive_float(dt, "dt")
    sigma = finite_array(vision_sigma, "vision_sigma", shape=(3,))
    rng = np.random.default_rng(seed)
    steps = u.shape[0]
    x = np.zeros((steps + 1, 4))
    x[0] = finite_array(start, "start", shape=(4,))
    for k in range(steps):
        applied = u[k] * (1.0 + actuation_noise * rng.normal(size=2))
        x[k + 1] = x[k] + h * model.dynamics(x[k], applied, model.mode_of(x[k], applied))
    forces = np.array([pusher_force(model, x[k], u[k]) for k in range(steps)])
    forces += force_noise * model.ls.f_max * rng.normal(size=forces.shape)
    times = np.arange(steps + 1) * h
    vision = x[:, :3] + sigma * rng.normal(size=(steps + 1, 3))
    vision[np.arange(steps + 1) % positive_int(vision_every, "vision_every") != 0] = np.nan
    off = np.zeros(steps + 1, dtype=bool)
    if dropout is not None:
        off = (times >= dropout[0]) & (times < dropout[1])
    vision[off] = np.nan
    return SensedPush(times=times, states=x, controls=u, vision=vision, forces=forces, dropout=off)
