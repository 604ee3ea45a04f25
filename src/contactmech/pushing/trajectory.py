"""Quasi-static pushing trajectories: a point or flat (two-point) pusher moving a slider.

The pusher translates with a constant velocity ``v``, given in the slider frame at the start.
``PusherFrame.WORLD`` keeps it constant in the world (``v_w = R(θ₀) v``: a robot moving in a
straight line); ``PusherFrame.SLIDER`` keeps it constant in the slider frame (a pusher that
turns with the slider). A callable ``velocity(t) -> (2,)`` (world frame) is accepted too: a
velocity profile, or the derivative of a path (:func:`path_velocity` makes one from
waypoints); it is sampled at the middle of each step.

One step of length ``h`` (notes §2.3.2, step 6, with exact integration of the step's twist):

1. pusher points in the slider frame ``s_j``; those within ``Tolerances.push_contact`` of the
   boundary (or inside it, then projected onto it) touch, with the boundary's inward normal;
2. slider twist at the centre of friction from :func:`~contactmech.pushing.motion_cone.push_twist`
   (one contact) or :func:`~contactmech.pushing.stable.stable_pushing` (two);
3. pose update ``q ← q ∘ exp(h v_o)`` with ``v_o`` the twist of the slider-frame origin
   (the SE(2) exponential: exact for a constant body twist, and ``q += h R(θ) v_o`` to first
   order);
4. pusher points move relative to the slider with the slip velocity, ``s_j += h (v_s - v(s_j))``
   (zero while sticking; along the edge while sliding);
5. when no point touches any more the contact has ended and the simulation stops.

:func:`push_step` is one such step (like :func:`contactmech.dynamics.stewart_trinkle.step`);
:func:`simulate_push` is the loop around it.

The trajectory is the pose ``(t, x, y, θ)`` of the slider frame in the world; the slider starts
at ``pose0`` (default the origin).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from contactmech.contact import Contact, planar_jacobian
from contactmech.errors import InputError
from contactmech.pushing.exact_surface import exact_load_kernel, region_arrays
from contactmech.pushing.limit_surface import LimitSurface, LimitSurfaceModel, SolveStatus
from contactmech.pushing.motion_cone import (
    _sticking_omega_kernel,
    contact_point_velocity,
    point_push,
    pusher_contact,
)
from contactmech.pushing.stable import stable_contacts_push
from contactmech.pushing.support import (
    SupportKind,
    SupportRegion,
    boundary_projection,
    polygon_projection_kernel,
)
from contactmech.result import NOT_APPLICABLE, SolverResult, Status
from contactmech.spatial import perp, rot2
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import finite_array, nonnegative_float, positive_float, vector

__all__ = [
    "CONTACT_TOLERANCE",
    "PushStep",
    "PushTrajectory",
    "PusherFrame",
    "TrajectoryStatus",
    "path_velocity",
    "push_step",
    "se2_step",
    "simulate_push",
]

#: Distance from the slider boundary, relative to the slider's size, that still counts as touching.
CONTACT_TOLERANCE = DEFAULT_TOLERANCES.push_contact


class PusherFrame(enum.Enum):
    """Frame in which the pusher velocity stays constant."""

    WORLD = "world"
    SLIDER = "slider"


class TrajectoryStatus(Status):
    """How a simulation ended."""

    COMPLETED = "completed"
    SEPARATED = "separated"
    FAILED = "failed"

    __answers__ = frozenset({"SEPARATED"})


@dataclass(frozen=True, kw_only=True)
class PushTrajectory(SolverResult):
    """A simulated push.

    ``times``: ``(T,)``; ``poses``: ``(T, 3)`` slider pose ``(x, y, θ)`` in the world;
    ``pusher``: ``(T, k, 2)`` pusher points in the world; ``modes``: the contact mode of each
    step (``T - 1`` strings); ``twists``: ``(T - 1, 3)`` body twists at the centre of friction;
    ``method``: the limit-surface model; ``iterations`` is ``steps``; a trajectory has no
    residual or tolerance of its own (NaN, see :mod:`contactmech.result`).
    """

    times: np.ndarray
    poses: np.ndarray
    pusher: np.ndarray
    modes: tuple[str, ...]
    twists: np.ndarray
    status: TrajectoryStatus
    message: str
    steps: int
    method: LimitSurfaceModel

    @property
    def iterations(self) -> int:
        """The quasi-static steps taken (``steps``)."""
        return self.steps

    @property
    def residual(self) -> float:
        """NaN: each step re-checks its own contact solve (see ``status``)."""
        return NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """NaN: no threshold of the trajectory's own."""
        return NOT_APPLICABLE

    def rows(self) -> list[list[float]]:
        """``[[t, x, y, θ], ...]`` (the JSON form)."""
        return np.column_stack([self.times, self.poses]).tolist()


def se2_step(pose: np.ndarray, body_twist: np.ndarray, h: float) -> np.ndarray:
    """Pose after moving with the constant body twist ``(v_x, v_y, ω)`` for time ``h``.

    ``q ← q ∘ exp(h ξ)``: ``θ += ω h``, ``(x, y) += R(θ) V (v_x, v_y) h`` with
    ``V = [[sin φ, -(1 - cos φ)], [1 - cos φ, sin φ]] / φ``, ``φ = ω h`` (``V = I`` at φ = 0).

    >>> se2_step(np.zeros(3), np.array([1.0, 0.0, math.pi]), 1.0).round(12) + 0.0
    array([0.        , 0.63661977, 3.14159265])
    """
    phi = float(body_twist[2]) * h
    if abs(phi) < 1e-8:
        a, b = 1.0 - phi * phi / 6.0, phi / 2.0
    else:
        a, b = math.sin(phi) / phi, (1.0 - math.cos(phi)) / phi
    v = np.asarray(body_twist[:2], dtype=float) * h
    disp = np.array([a * v[0] - b * v[1], b * v[0] + a * v[1]])
    xy = pose[:2] + rot2(float(pose[2])) @ disp
    return np.array([xy[0], xy[1], float(pose[2]) + phi])


def path_velocity(times: Any, points: Any) -> Callable[[float], np.ndarray]:
    """Velocity profile of a pusher following waypoints ``points`` ``(K, 2)`` at ``times`` ``(K,)``.

    Straight segments at constant speed, ``v = (p_{k+1} - p_k) / (t_{k+1} - t_k)`` on
    ``[t_k, t_{k+1})``; zero before ``t_0`` and after ``t_{K-1}``. Times must increase.

    >>> v = path_velocity([0.0, 1.0, 3.0], [[0.0, 0.0], [0.1, 0.0], [0.1, 0.2]])
    >>> v(0.5).tolist(), v(2.0).tolist(), v(5.0).tolist()
    ([0.1, 0.0], [0.0, 0.1], [0.0, 0.0])
    """
    t = np.asarray(times, dtype=float)
    p = np.asarray(points, dtype=float)
    if t.ndim != 1 or len(t) < 2 or p.shape != (len(t), 2):
        raise InputError("path", points, "must be K >= 2 points (K, 2) with K times")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
        raise InputError("path", points, "must be finite")
    if np.any(np.diff(t) <= 0):
        raise InputError("path", t.tolist(), "times must increase")
    seg = np.diff(p, axis=0) / np.diff(t)[:, None]

    def velocity(time: float) -> np.ndarray:
        if time < t[0] or time >= t[-1]:
            return np.zeros(2)
        return seg[int(np.searchsorted(t, time, side="right")) - 1].copy()

    return velocity


@dataclass(frozen=True, kw_only=True)
class PushStep:
    """One quasi-static step of :func:`push_step`.

    ``pose``: slider pose ``(3,)`` after the step (world); ``points``: pusher points ``(k, 2)``
    after the step (slider frame); ``twist``: slider twist ``(3,)`` at the centre of friction
    during the step; ``mode``: the contact mode (``+``-joined for two contacts);
    ``touching``: False when no pusher point touched the slider (nothing moved);
    ``solved``: the contact solve re-checked its answer.
    """

    pose: np.ndarray
    points: np.ndarray
    twist: np.ndarray
    mode: str
    touching: bool
    solved: bool


def _touching(
    shape: SupportRegion, points: np.ndarray, tol: float, compiled: bool
) -> tuple[np.ndarray, list[int], list[np.ndarray]]:
    """Pusher points snapped onto the boundary, the touching ones and their inward normals."""
    pts = points.copy()
    touching, normals = [], []
    for j, sj in enumerate(pts):
        if compiled and shape.kind is SupportKind.POLYGON:
            qx, qy, nx, ny, dist = polygon_projection_kernel(shape.vertices, sj[0], sj[1])
            q, nrm = np.array([qx, qy]), np.array([nx, ny])
        else:
            q, nrm, dist = boundary_projection(shape, sj)
        if dist <= tol:
            pts[j] = q
            touching.append(j)
            normals.append(nrm)
    return pts, touching, normals


def _scalar_sticking(ls: LimitSurface) -> bool:
    """Whether :func:`_exact_sticking_step` applies: a compiled exact surface without kinks
    (a points support's dissipation has kinks, see :mod:`~contactmech.pushing.kinks`)."""
    return (
        ls.compiled
        and ls.model is LimitSurfaceModel.EXACT
        and ls.region.kind is not SupportKind.POINTS
    )


@njit(cache=True)
def _sticking_step_kernel(
    reg: tuple,
    consts: tuple,
    cx: float,
    cy: float,
    px: float,
    py: float,
    nx: float,
    ny: float,
    vpx: float,
    vpy: float,
    x: float,
    y: float,
    th: float,
    h: float,
    guess: float,
) -> tuple:
    """Compiled sticking step: ``(ok, x, y, θ, p_x, p_y, v_x, v_y, ω)`` after the step.

    ``consts = (mu, f_max, tau_max, c, push_separation, push_mode_ratio, push_stick_check,
    push_residual)``; ``(px, py)`` the pusher point, ``(nx, ny)`` its inward normal, ``(x, y,
    θ)`` the pose, ``(vpx, vpy)`` the pusher velocity (slider frame), ``guess`` a warm start
    of ω (:func:`~contactmech.pushing.motion_cone._sticking_omega_kernel`). ``ok`` is False when
    the push is not a re-checked sticking one (then the other numbers mean nothing).
    """
    mu, f_max, tau_max, c, sep, ratio_tol, stick_check, residual_tol = consts
    rx, ry = px - cx, py - cy
    tx, ty = -ny, nx
    speed = math.hypot(vpx, vpy)
    fail = (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if speed == 0 or vpx * nx + vpy * ny <= sep * speed:
        return fail
    omega, _, bracketed = _sticking_omega_kernel(reg, rx, ry, vpx, vpy, speed / c, guess)
    if not bracketed:
        return fail
    vx, vy = vpx + omega * ry, vpy - omega * rx  # twist about the centre of friction
    load = exact_load_kernel(reg, vx, vy, omega)
    fx, fy, tau = f_max * load[0], f_max * load[1], f_max * load[2]
    fn, ft = fx * nx + fy * ny, fx * tx + fy * ty
    if not (fn > 0 and abs(ft) <= mu * fn * (1 + ratio_tol)):
        return fail
    ux, uy = vx - omega * ry, vy + omega * rx  # the contact point's velocity
    moment_error = abs(tau - (rx * fy - ry * fx)) / max(tau_max, 1e-300)
    residual = max(math.hypot(ux - vpx, uy - vpy) / speed, moment_error)
    if not (math.atan2(abs(ft), fn) <= math.atan(mu) + stick_check and residual < residual_tol):
        return fail
    # q ← q ∘ exp(h v_o), v_o the twist of the slider-frame origin (se2_step)
    ox, oy = vx + omega * cy, vy - omega * cx
    phi = omega * h
    if abs(phi) < 1e-8:
        a, b = 1.0 - phi * phi / 6.0, phi / 2.0
    else:
        a, b = math.sin(phi) / phi, (1.0 - math.cos(phi)) / phi
    dx, dy = a * ox * h - b * oy * h, b * ox * h + a * oy * h
    co, si = math.cos(th), math.sin(th)
    return (
        True,
        x + (co * dx - si * dy),
        y + (si * dx + co * dy),
        th + phi,
        px + h * (vpx - ux),
        py + h * (vpy - uy),
        vx,
        vy,
        omega,
    )


def _exact_sticking_step(
    ls: LimitSurface,
    point: np.ndarray,
    normal: np.ndarray,
    mu: float,
    pose: np.ndarray,
    vp: np.ndarray,
    h: float,
    tolerances: Tolerances,
    omega_guess: float = math.nan,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """A sticking step of one pusher point on a compiled exact surface, in one kernel call.

    The same arithmetic as :func:`~contactmech.pushing.motion_cone.point_push` without the
    cone (decide from the friction ratio, sticking twist, re-check) and :func:`se2_step`
    (:func:`_sticking_step_kernel`). Returns ``(pose, point, twist)`` after the step, or
    None when the push is not a re-checked sticking one (separating, sliding, unbracketed,
    failed check) and the general path must decide. ``omega_guess``: a warm start of the
    sticking solve (the previous step's ω; NaN for none).
    """
    consts = (
        float(mu),
        ls.f_max,
        ls.tau_max,
        ls.c,
        tolerances.push_separation,
        tolerances.push_mode_ratio,
        tolerances.push_stick_check,
        tolerances.push_residual,
    )
    ok, x, y, th, px, py, vx, vy, om = _sticking_step_kernel(
        region_arrays(ls.region),
        consts,
        float(ls.center[0]),
        float(ls.center[1]),
        float(point[0]),
        float(point[1]),
        float(normal[0]),
        float(normal[1]),
        float(vp[0]),
        float(vp[1]),
        float(pose[0]),
        float(pose[1]),
        float(pose[2]),
        float(h),
        float(omega_guess),
    )
    if not ok:
        return None
    return np.array([x, y, th]), np.array([px, py]), np.array([vx, vy, om])


def push_step(
    ls: LimitSurface,
    shape: SupportRegion,
    points: np.ndarray,
    mu: float,
    pose: np.ndarray,
    pusher_velocity: np.ndarray,
    h: float,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> PushStep:
    """One step of length ``h`` of a pusher translating at ``pusher_velocity`` (slider frame).

    Steps 1--4 of the module docstring. ``points``: pusher points ``(k, 2)`` (slider frame),
    ``pose``: ``(3,)``, ``pusher_velocity``: ``(2,)``; inputs are taken as validated (see
    :func:`simulate_push`). One pusher point on a compiled exact surface without kinks takes
    the compiled sticking step (:func:`_sticking_step_kernel`) when it sticks; every other
    case, and the reference path, the general one.
    """
    return _push_step(ls, shape, points, mu, pose, pusher_velocity, h, tolerances, math.nan)


def _push_step(
    ls: LimitSurface,
    shape: SupportRegion,
    points: np.ndarray,
    mu: float,
    pose: np.ndarray,
    pusher_velocity: np.ndarray,
    h: float,
    tolerances: Tolerances,
    omega_guess: float,
) -> PushStep:
    """:func:`push_step`; ``omega_guess``: the previous step's ω (NaN for none), a warm start
    of the compiled sticking solve (the same root to 1e-14 of its scale)."""
    tol = tolerances.push_contact * shape.size
    pts, touching, normals = _touching(shape, points, tol, ls.compiled)
    if not touching:
        return PushStep(
            pose=pose, points=pts, twist=np.zeros(3), mode="", touching=False, solved=True
        )
    if len(pts) == 1 and _scalar_sticking(ls):
        fast = _exact_sticking_step(
            ls, pts[0], normals[0], mu, pose, pusher_velocity, h, tolerances, omega_guess
        )
        if fast is not None:
            new_pose, pts[0], twist = fast
            return PushStep(
                pose=new_pose, points=pts, twist=twist, mode="sticking", touching=True, solved=True
            )
    if len(touching) == 1:  # the contact Jacobian J about the centre of friction
        point = pts[touching[0]]
        jac = planar_jacobian(point, normals[0], ls.center)
        res = point_push(ls, point - ls.center, jac, mu, pusher_velocity, False, tolerances)
        twist, mode, ok = res.twist, res.mode.value, res.status is SolveStatus.SOLVED
        slips = [res.slip]  # pusher velocity minus the slider point's (Jᵀ v in the slider frame)
    else:
        contacts = [Contact(point=pts[j], normal=n, mu=mu) for j, n in zip(touching, normals)]
        pusher_twist = np.array([pusher_velocity[0], pusher_velocity[1], 0.0])
        res2 = stable_contacts_push(ls, contacts, pusher_twist, False, tolerances)
        twist, mode, ok = res2.twist, res2.mode, res2.status is SolveStatus.SOLVED
        slips = [pusher_velocity - contact_point_velocity(twist, p - ls.center) for p in pts]
    if not ok:
        return PushStep(pose=pose, points=pts, twist=twist, mode=mode, touching=True, solved=False)
    origin = twist[:2] - twist[2] * perp(ls.center)
    new_pose = se2_step(pose, np.array([origin[0], origin[1], twist[2]]), h)
    if len(slips) != len(pts):  # one of two pusher points touches
        slips = [pusher_velocity - contact_point_velocity(twist, p - ls.center) for p in pts]
    for j, slip in enumerate(slips):  # the pusher slides over the slider with the slip
        pts[j] = pts[j] + h * slip
    return PushStep(pose=new_pose, points=pts, twist=twist, mode=mode, touching=True, solved=True)


def simulate_push(
    ls: LimitSurface,
    shape: SupportRegion,
    contacts: Any,
    mu: Any,
    velocity: Any,
    duration: Any,
    timestep: Any,
    frame: PusherFrame = PusherFrame.WORLD,
    pose0: Any = (0.0, 0.0, 0.0),
    on_step: Callable[[int], None] | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> PushTrajectory:
    """Simulate a translating pusher (one or two points ``contacts`` ``(k, 2)``, slider frame).

    ``velocity``: ``(2,)`` (slider frame at the start) or a callable ``t -> (2,)`` (world);
    ``shape``: the slider's outline (polygon or disk) whose boundary the contacts lie on;
    ``on_step(i)`` is called after step ``i`` (e.g. a progress bar). The loop around
    :func:`push_step`.

    >>> from contactmech.pushing.limit_surface import limit_surface
    >>> from contactmech.pushing.support import box_support
    >>> box = box_support(0.09, 0.09)
    >>> ls = limit_surface(box, 0.35, 10.33)
    >>> tr = simulate_push(ls, box, [[-0.045, 0.0]], 0.3, [0.05, 0.0], 1.0, 0.1)
    >>> tr.poses[-1].round(12) + 0.0, tr.modes[0]
    (array([0.05, 0.  , 0.  ]), 'sticking')
    """
    pts = finite_array(contacts, "contacts").reshape(-1, 2).copy()
    if len(pts) not in (1, 2):
        raise InputError("contacts", contacts, "must be one or two points")
    mu = pusher_contact([0.0, 0.0], [1.0, 0.0], mu).mu
    duration = nonnegative_float(duration, "duration")
    timestep = positive_float(timestep, "timestep")
    pose = vector(pose0, "pose0", 3).copy()
    frame = PusherFrame(frame)
    if callable(velocity):
        profile: Callable[[float], np.ndarray] = lambda t: np.asarray(velocity(t), float)  # noqa: E731
        frame = PusherFrame.WORLD
    else:
        v0 = vector(velocity, "velocity", 2)
        v_world = rot2(float(pose[2])) @ v0
        profile = lambda t: v_world  # noqa: E731
    n_steps = math.ceil(duration / timestep - 1e-9)
    times, poses, pushers, modes = [0.0], [pose.copy()], [], []
    twists: list[np.ndarray] = []

    def world(points: np.ndarray, q: np.ndarray) -> np.ndarray:
        return q[:2] + points @ rot2(float(q[2])).T

    pushers.append(world(pts, pose))
    status, message = TrajectoryStatus.COMPLETED, f"simulated {duration:g} s"
    for step in range(n_steps):
        t = step * timestep
        h = min(timestep, duration - t)
        if frame is PusherFrame.SLIDER:
            v_s = v0
        else:
            v_s = rot2(float(pose[2])).T @ profile(t + 0.5 * h)
        # warm start of the sticking solve: ω extrapolated from the last two steps
        guess = math.nan if not twists else float(twists[-1][2])
        if len(twists) > 1:
            guess = 2.0 * guess - float(twists[-2][2])
        result = _push_step(ls, shape, pts, mu, pose, v_s, h, tolerances, guess)
        pts = result.points
        if not result.touching:
            status = TrajectoryStatus.SEPARATED
            message = f"contact ended at t = {t:.6g} s"
            break
        if not result.solved:
            status, message = TrajectoryStatus.FAILED, f"step {step}: contact solve failed"
            break
        pose = result.pose
        times.append(t + h)
        poses.append(pose.copy())
        pushers.append(world(pts, pose))
        modes.append(result.mode)
        twists.append(result.twist)
        if on_step is not None:
            on_step(step)
    return PushTrajectory(
        times=np.array(times),
        poses=np.array(poses),
        pusher=np.array(pushers),
        modes=tuple(modes),
        twists=np.array(twists).reshape(-1, 3),
        status=status,
        message=message,
        steps=len(modes),
        method=ls.model,
    )
