"""Closed-loop pushing: the MPC on the ellipsoidal model, the push simulator as the plant.

Every control period ``h`` (the MPC's ``dt``): measure the state (optionally with Gaussian
noise on the pose), compute the input ``(v_n, v_t)`` (:class:`~contactmech.control.push_mpc.
FamilyOfModesMPC` or the mixed-integer variant), and advance the plant one step with
:func:`~contactmech.pushing.push_step` -- the pusher point at ``face.point(p_y)`` moving at
``v_n n + v_t t`` (slider frame) over the plant's limit surface (``exact`` by default: the
mismatch with the controller's ellipsoid is the point). The new ``p_y`` is where the plant
left the pusher point on the face.

>>> from contactmech.pushing import box_support, limit_surface
>>> from contactmech.pushing.pusher_slider import pusher_slider
>>> from contactmech.control.push_reference import LineReference
>>> box = box_support(0.09, 0.09)
>>> ls = limit_surface(box, 0.35, 1.053 * 9.81)
>>> model = pusher_slider(ls, box, "left", 0.3)
>>> run = track_push(model, ls, box, LineReference(model, 0.05, 0.0), duration=0.3)
>>> run.status.value, len(run.times), round(run.tracking.final_position_error, 6)
('completed', 11, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.control.push_miqp import MixedIntegerMPC
from contactmech.control.push_mpc import (
    FamilyOfModesMPC,
    MPCMethod,
    MPCSettings,
    wrap_angle,
)
from contactmech.control.push_reference import PushReference
from contactmech.errors import InputError
from contactmech.pushing.limit_surface import LimitSurface
from contactmech.pushing.pusher_slider import PusherSlider
from contactmech.pushing.support import SupportRegion
from contactmech.pushing.trajectory import push_step
from contactmech.result import NOT_APPLICABLE, SolverResult, Status
from contactmech.validation import finite_array, nonnegative_float

__all__ = [
    "CONTROLLERS",
    "PushTracking",
    "TrackingErrors",
    "TrackingStatus",
    "make_controller",
    "track_push",
]

#: The controller of each method (``MixedIntegerMPC`` refuses to build without bonmin).
CONTROLLERS: dict[MPCMethod, type[FamilyOfModesMPC] | type[MixedIntegerMPC]] = {
    MPCMethod.FOM: FamilyOfModesMPC,
    MPCMethod.MIQP: MixedIntegerMPC,
}


class TrackingStatus(Status):
    """How a closed-loop run ended."""

    COMPLETED = "completed"
    SEPARATED = "separated"  # the pusher lost the slider
    FAILED = "failed"  # the plant's contact solve failed


@dataclass(frozen=True)
class TrackingErrors:
    """``rms_position``: RMS of ``|(x, y) - (x*, y*)|`` over all samples (m);
    ``final_position_error`` (m), ``final_angle_error`` (rad, ``|θ - θ*|`` wrapped)."""

    rms_position: float
    final_position_error: float
    final_angle_error: float


@dataclass(frozen=True, kw_only=True)
class PushTracking(SolverResult):
    """A closed-loop run.

    ``times`` ``(T,)``; ``states``, ``reference`` ``(T, 4)`` rows ``(x, y, θ, p_y)``;
    ``inputs`` ``(T-1, 2)`` ``(v_n, v_t)``; ``modes``: the mode each step applied (the
    cheapest QP's first mode); ``plant_modes``: the mode the plant found; ``solve_times``
    ``(T-1,)`` (s); ``pusher`` ``(T, 2)``: the pusher point in the world; ``iterations``: the
    solver iterations summed; ``fallbacks``: steps where no QP solved.
    """

    times: np.ndarray
    states: np.ndarray
    reference: np.ndarray
    inputs: np.ndarray
    modes: tuple[str, ...]
    plant_modes: tuple[str, ...]
    solve_times: np.ndarray
    pusher: np.ndarray
    tracking: TrackingErrors
    fallbacks: int
    status: TrackingStatus
    message: str
    iterations: int
    method: MPCMethod

    @property
    def residual(self) -> float:
        """NaN: each control step re-checks its own QP."""
        return NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """NaN: no threshold of the run's own."""
        return NOT_APPLICABLE

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``contactmech push-mpc --json``."""
        st = self.solve_times
        return {
            "times": self.times.tolist(),
            "states": self.states.tolist(),
            "reference": self.reference.tolist(),
            "inputs": self.inputs.tolist(),
            "modes": list(self.modes),
            "solve_time": {
                "median": float(np.median(st)) if len(st) else 0.0,
                "max": float(np.max(st)) if len(st) else 0.0,
            },
            "tracking": {
                "rms_position": self.tracking.rms_position,
                "final_position_error": self.tracking.final_position_error,
                "final_angle_error": self.tracking.final_angle_error,
            },
        }


def tracking_errors(states: np.ndarray, reference: np.ndarray) -> TrackingErrors:
    """:class:`TrackingErrors` of states ``(T, 4)`` against the reference ``(T, 4)``."""
    d = np.hypot(*(states[:, :2] - reference[:, :2]).T)
    angle = abs(float(wrap_angle(states[-1, 2] - reference[-1, 2])))
    return TrackingErrors(float(np.sqrt(np.mean(d * d))), float(d[-1]), angle)


def make_controller(
    model: PusherSlider, reference: PushReference, settings: MPCSettings
) -> FamilyOfModesMPC | MixedIntegerMPC:
    """The controller of ``settings.method``: one class per :class:`MPCMethod`."""
    return CONTROLLERS[settings.method](model, reference, settings)


def track_push(
    model: PusherSlider,
    plant: LimitSurface,
    shape: SupportRegion,
    reference: PushReference,
    *,
    duration: float,
    settings: MPCSettings | None = None,
    initial_offset: Any = (0.0, 0.0, 0.0, 0.0),
    noise: Any = (0.0, 0.0, 0.0),
    seed: int = 0,
    on_step: Callable[[int], None] | None = None,
) -> PushTracking:
    """Run the closed loop for ``duration`` (s) from the reference's start plus
    ``initial_offset`` ``(4,)`` (``x, y, θ, p_y``).

    ``plant``: the plant's limit surface (exact or ellipsoid) of ``shape``; ``noise`` ``(3,)``:
    standard deviations of the measured ``(x, y, θ)`` (m, m, rad; ``seed`` fixes them);
    ``on_step(i)`` after each step (a progress bar).
    """
    settings = settings if settings is not None else MPCSettings()
    duration = nonnegative_float(duration, "duration")
    offset = finite_array(initial_offset, "initial_offset", shape=(4,))
    sigma = finite_array(noise, "noise", shape=(3,))
    if np.any(sigma < 0):
        raise InputError("noise", sigma.tolist(), "standard deviations must be >= 0")
    controller = make_controller(model, reference, settings)
    h = settings.dt
    steps = math.ceil(duration / h - 1e-9)
    ref0, _ = reference.at([0.0])
    state = ref0[0] + offset
    face = model.face
    if not face.low < state[3] < face.high:
        raise InputError("initial_offset", offset.tolist(), "puts the contact off the face")
    rng = np.random.default_rng(seed)
    times, states, inputs, modes, plant_modes, solve_times = [0.0], [state.copy()], [], [], [], []
    iterations, fallbacks = 0, 0
    status, message = TrackingStatus.COMPLETED, f"tracked for {duration:g} s"

    def pusher_world(x: np.ndarray) -> np.ndarray:
        co, si = math.cos(x[2]), math.sin(x[2])
        p = face.point(x[3])
        return x[:2] + np.array([co * p[0] - si * p[1], si * p[0] + co * p[1]])

    pushers = [pusher_world(state)]
    for i in range(steps):
        t = i * h
        measured = state.copy()
        if np.any(sigma > 0):
            measured[:3] += rng.normal(0.0, sigma)
        step = controller.control(t, measured)
        iterations += step.iterations
        fallbacks += int(not step.status.success)
        u = step.u
        vp = u[0] * face.normal + u[1] * face.tangent
        dt = min(h, duration - t)  # the last step ends at the duration
        res = push_step(plant, shape, face.point(state[3])[None, :], model.mu, state[:3], vp, dt)
        if not res.touching:
            status, message = TrackingStatus.SEPARATED, f"contact lost at t = {t:.3g} s"
            break
        if not res.solved:
            status, message = TrackingStatus.FAILED, f"plant contact solve failed at t = {t:.3g} s"
            break
        p_y = face.offset(res.points[0])
        state = np.array([res.pose[0], res.pose[1], res.pose[2], p_y])
        times.append(t + dt)
        states.append(state)
        inputs.append(u)
        modes.append(step.mode.value)
        plant_modes.append(res.mode)
        solve_times.append(step.solve_time)
        pushers.append(pusher_world(state))
        if on_step is not None:
            on_step(i)
        if not face.low < p_y < face.high:
            status, message = TrackingStatus.SEPARATED, f"contact left the face at t = {t:.3g} s"
            break
    t_arr = np.array(times)
    x_arr = np.array(states)
    ref, _ = reference.at(t_arr)
    return PushTracking(
        times=t_arr,
        states=x_arr,
        reference=ref,
        inputs=np.array(inputs).reshape(-1, 2),
        modes=tuple(modes),
        plant_modes=tuple(plant_modes),
        solve_times=np.array(solve_times),
        pusher=np.array(pushers),
        tracking=tracking_errors(x_arr, ref),
        fallbacks=fallbacks,
        status=status,
        message=message if not fallbacks else f"{message}; {fallbacks} fallback steps",
        iterations=iterations,
        method=settings.method,
    )
