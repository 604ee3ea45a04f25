"""Closed-loop pushing: the MPC on the ellipsoidal model, the push simulator as the plant.

Every control period ``h`` (the MPC's ``dt``): measure the state (optionally with Gaussian
noise on the pose), compute the input ``(v_n, v_t)`` (:class:`~contactmech.control.push.mpc.
FamilyOfModesMPC` or the mixed-integer variant), and advance the plant one step with
:func:`~contactmech.pushing.push_step` -- the pusher point at ``face.point(p_y)`` moving at
``v_n n + v_t t`` (slider frame) over the plant's limit surface (``exact`` by default: the
mismatch with the controller's ellipsoid is the point). The new ``p_y`` is where the plant
left the pusher point on the face.

>>> from contactmech.pushing import box_support, limit_surface
>>> from contactmech.pushing.pusher_slider import pusher_slider
>>> from contactmech.control.push.reference import LineReference
>>> box = box_support(0.09, 0.09)
>>> ls = limit_surface(box, 0.35, 1.053 * 9.81)
>>> model = pusher_slider(ls, box, "left", 0.3)
>>> run = track_push(model, ls, box, LineReference(model, 0.05, 0.0), duration=0.3)
>>> run.status.value, len(run.times), round(run.tracking.final_position_error, 6)
('completed', 11, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.control.push.miqp import MixedIntegerMPC
from contactmech.control.push.mpc import (
    FamilyOfModesMPC,
    MPCMethod,
    MPCSettings,
    wrap_angle,
)
from contactmech.control.push.reference import PushReference
from contactmech.errors import InputError
from contactmech.pushing.limit_surface import LimitSurface
from contactmech.pushing.pusher_slider import PusherSlider
from contactmech.pushing.support import SupportRegion
from contactmech.pushing.trajectory import push_step
from contactmech.result import NOT_APPLICABLE, SolverResult, Status
from contactmech.validation import finite_array, nonnegative_float, positive_float

__all__ = [
    "CONTROLLERS",
    "PushTracking",
    "TrackingErrors",
    "TrackingStatus",
    "check_reference",
    "make_controller",
    "track_push",
]

#: The controller of each method (``MixedIntegerMPC`` refuses to build without bonmin).
CONTROLLERS: dict[MPCMethod, type[FamilyOfModesMPC] | type[MixedIntegerMPC]] = {
    MPCMethod.FOM: FamilyOfModesMPC,
    MPCMethod.MIQP: MixedIntegerMPC,
}

#: Default final angle error of a tracked run (rad): 10°.
DEFAULT_ANGLE_TOLERANCE = math.radians(10.0)


class TrackingStatus(Status):
    """How a closed-loop run ended; only :attr:`COMPLETED` (tracked) is success.

    ``COMPLETED``: the run reached its duration and ended on the reference: the final position
    error is at most ``position_tolerance`` and the final angle error at most
    ``angle_tolerance`` (:func:`track_push`). ``LOST``: the run reached its duration but
    ended off the reference (either error above its tolerance). ``SEPARATED``: the pusher lost
    the slider (no contact, or the contact left the face). ``FAILED``: the plant's contact
    solve failed. A reference whose nominal input the pusher bounds cannot give is refused
    before the run (:func:`check_reference`), so no run ends "tracked" on a reference it could
    not follow.
    """

    COMPLETED = "completed"
    LOST = "lost"
    SEPARATED = "separated"
    FAILED = "failed"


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
    solver iterations summed; ``fallbacks``: steps where no QP solved; ``twists`` ``(T-1, 3)``:
    the plant's slider twist of each step (centre of friction, slider frame); ``sensors``: per
    pusher force/torque sensor its readings ``(T-1, 3)``
    (:mod:`~contactmech.pushing.pusher_sensing`).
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

    position_tolerance: float
    angle_tolerance: float
    twists: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    sensors: Mapping[str, np.ndarray] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``contactmech push-mpc --json`` (``sensors``: per pusher sensor its
        ``readings``, one ``[f_x, f_y, τ]`` per step, when the file has sensors)."""
        st = self.solve_times
        out: dict[str, Any] = {
            "status": self.status.value,
            "success": self.success,
            "message": self.message,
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
                "position_tolerance": self.position_tolerance,
                "angle_tolerance": self.angle_tolerance,
            },
        }
        if self.sensors:
            out["sensors"] = {name: {"readings": v.tolist()} for name, v in self.sensors.items()}
        return out


def tracking_errors(states: np.ndarray, reference: np.ndarray) -> TrackingErrors:
    """:class:`TrackingErrors` of states ``(T, 4)`` against the reference ``(T, 4)``."""
    d = np.hypot(*(states[:, :2] - reference[:, :2]).T)
    angle = abs(float(wrap_angle(states[-1, 2] - reference[-1, 2])))
    return TrackingErrors(float(np.sqrt(np.mean(d * d))), float(d[-1]), angle)


def check_reference(
    model: PusherSlider, reference: PushReference, settings: MPCSettings, duration: float
) -> None:
    """Refuse a reference the pusher bounds make impossible to follow.

    Every reference is followed under sticking with the nominal input ``u*(t) = (v_n, v_t)``
    of :mod:`~contactmech.control.push.reference` (``ẋ* = f_stick(x*, u*)``); the MPC can only
    apply ``0 <= v_n <= v_max``, ``|v_t| <= v_max`` (:class:`~contactmech.control.push.mpc.
    MPCSettings`). A reference whose nominal input leaves that box at any control instant of
    ``[0, duration]`` cannot be tracked, whatever the controller does: :class:`InputError`
    naming ``reference`` and the input it needs (a line faster than ``v_max``; a figure-eight
    so tight that ``v_t = ω (c² + ξ²)/ξ`` with ``ω = V/r`` exceeds it).

    >>> from contactmech.pushing import box_support, limit_surface
    >>> from contactmech.pushing.pusher_slider import pusher_slider
    >>> from contactmech.control.push.reference import LineReference
    >>> box = box_support(0.09, 0.09)
    >>> model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
    >>> try:
    ...     check_reference(model, LineReference(model, 1.0, 0.0), MPCSettings(), 1.0)
    ... except InputError as exc:
    ...     print(exc.reason.split("needs ")[1])
    v_n = 1 m/s, above v_max = 0.1 m/s
    """
    steps = max(math.ceil(duration / settings.dt - 1e-9), 1)
    _, u = reference.at(np.linspace(0.0, duration, steps + 1))
    vmax = settings.v_max
    slack = 1e-9 * vmax
    vn_low, vn_high = float(np.min(u[:, 0])), float(np.max(u[:, 0]))
    vt = float(np.max(np.abs(u[:, 1])))
    need = None
    if vn_high > vmax + slack:
        need = f"v_n = {vn_high:.3g} m/s, above v_max = {vmax:g} m/s"
    elif vn_low < -slack:
        need = f"v_n = {vn_low:.3g} m/s, a pull (v_n >= 0)"
    elif vt > vmax + slack:
        need = f"|v_t| = {vt:.3g} m/s, above v_max = {vmax:g} m/s"
    if need is not None:
        raise InputError(
            "reference",
            reference.describe(),
            f"cannot be tracked within the pusher bounds: its nominal sticking input needs {need}",
        )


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
    position_tolerance: float | None = None,
    angle_tolerance: float = DEFAULT_ANGLE_TOLERANCE,
) -> PushTracking:
    """Run the closed loop for ``duration`` (s) from the reference's start plus
    ``initial_offset`` ``(4,)`` (``x, y, θ, p_y``).

    ``plant``: the plant's limit surface (exact or ellipsoid) of ``shape``; ``noise`` ``(3,)``:
    standard deviations of the measured ``(x, y, θ)`` (m, m, rad; ``seed`` fixes them);
    ``on_step(i)`` after each step (a progress bar). The reference is first checked against
    the pusher bounds (:func:`check_reference`). The run is tracked
    (:attr:`TrackingStatus.COMPLETED`) when it reaches ``duration`` with the final position
    error ``<= position_tolerance`` (m; default a fifth of the pusher face's length, 18 mm for
    the 9 cm square: the scale of the slider, so the verdict is unit-free) and the final angle
    error ``<= angle_tolerance`` (rad, default 10°); otherwise :attr:`TrackingStatus.LOST`.
    """
    settings = settings if settings is not None else MPCSettings()
    duration = nonnegative_float(duration, "duration")
    face_length = model.face.high - model.face.low
    pos_tol = positive_float(
        0.2 * face_length if position_tolerance is None else position_tolerance,
        "position_tolerance",
    )
    ang_tol = positive_float(angle_tolerance, "angle_tolerance")
    check_reference(model, reference, settings, duration)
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
    twists: list[np.ndarray] = []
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
        twists.append(res.twist)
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
    errors = tracking_errors(x_arr, ref)
    if status is TrackingStatus.COMPLETED and not (
        errors.final_position_error <= pos_tol and errors.final_angle_error <= ang_tol
    ):
        status = TrackingStatus.LOST
        message = (
            f"ran for {duration:g} s but lost the reference: final error "
            f"{1e3 * errors.final_position_error:.3g} mm (tolerance {1e3 * pos_tol:.3g} mm) and "
            f"{math.degrees(errors.final_angle_error):.3g} deg "
            f"(tolerance {math.degrees(ang_tol):.3g} deg)"
        )
    return PushTracking(
        times=t_arr,
        states=x_arr,
        reference=ref,
        inputs=np.array(inputs).reshape(-1, 2),
        modes=tuple(modes),
        plant_modes=tuple(plant_modes),
        solve_times=np.array(solve_times),
        pusher=np.array(pushers),
        tracking=errors,
        fallbacks=fallbacks,
        status=status,
        message=message if not fallbacks else f"{message}; {fallbacks} fallback steps",
        iterations=iterations,
        method=settings.method,
        position_tolerance=pos_tol,
        angle_tolerance=ang_tol,
        twists=np.array(twists).reshape(-1, 3),
    )
