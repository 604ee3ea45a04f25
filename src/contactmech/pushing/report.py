"""One call that answers every question of notes §2.3 about a push, as plain data.

A :class:`PushSetup` is a slider (its outline and limit surface), one or two pusher contacts
(:class:`~contactmech.contact.Contact`, slider frame, normals into the slider, the pusher's
friction), and either a pusher velocity (position control) or a pusher force (force control,
one contact), with optional trajectory settings. :func:`analyze_push` runs the pipeline the
``contactmech push`` command prints -- limit surface, contact mode, slider twist, motion
cones, stable pushing, trajectory -- and returns a frozen :class:`PushReport`, whose
:meth:`PushReport.to_dict` is the command's JSON.

Force control (``force``, slider frame, N): the force must push (``f · n > 0``, else the
contact separates and nothing moves); inside the pusher's friction cone the contact sticks and
transmits it; outside, the pusher slides and transmits the cone edge with the same normal
component (``sliding_left`` for ``f_t > μ f_n``). The slider's twist direction is the limit
surface normal of the transmitted wrench ``J f`` (:func:`~contactmech.pushing.force_push`),
reported as a unit twist; it moves only when the wrench reaches the surface
(``load_factor >= 1``). Quasi-statically a force fixes no speed, so force control has no
trajectory.

>>> from contactmech.contact import Contact
>>> from contactmech.pushing import box_support, limit_surface
>>> box = box_support(0.09, 0.09)
>>> setup = PushSetup(box, limit_surface(box, 0.35, 10.33),
...                   (Contact([-0.045, 0.02], [1.0, 0.0], mu=0.3),), velocity=[0.05, 0.0])
>>> report = analyze_push(setup)
>>> report.mode, report.twist.round(5)
('sticking', array([ 0.04446, -0.01246, -0.27696]))
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.contact import Contact
from contactmech.dynamics.sensors import ForceTorqueSensor, sensor_summary
from contactmech.errors import InputError
from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceDistance,
    limit_surface_distance,
)
from contactmech.pushing.motion_cone import (
    ForcePushResult,
    MotionCone,
    PushMode,
    PushResult,
    force_push,
    friction_edges,
    motion_cone,
    push_contact_twist,
)
from contactmech.pushing.pusher_sensing import pusher_readings
from contactmech.pushing.stable import (
    StablePushResult,
    StableSet,
    composite_wrench_cone,
    stable_contacts_push,
    stable_translation_range,
)
from contactmech.pushing.support import SupportRegion
from contactmech.pushing.trajectory import (
    PusherFrame,
    PushTrajectory,
    path_velocity,
    simulate_push,
)
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import nonnegative_float, positive_float, vector

__all__ = ["PushReport", "PushSetup", "analyze_push"]

#: Twist directions over which the ellipsoid is compared with the exact surface.
DISTANCE_DIRECTIONS = 200


@dataclass(frozen=True, eq=False)
class PushSetup:
    """A slider, its limit surface and a pusher: everything :func:`analyze_push` needs.

    ``slider``: the outline (polygon or disk) the contacts lie on; ``limit_surface``: its
    :class:`~contactmech.pushing.LimitSurface` (the support actually used); ``contacts``: one
    or two planar :class:`~contactmech.contact.Contact` s (slider frame, normals into the
    slider, ``mu`` the pusher's friction, the same for both); exactly one of ``velocity``
    ``(2,)`` (the pusher's translation, slider frame at the start) and ``force`` ``(2,)``
    (N, slider frame, one contact); ``frame``, ``duration`` (None: no trajectory),
    ``timestep`` and ``path`` (waypoints ``(K, 3)`` rows ``(t, x, y)``, world) as in
    :func:`~contactmech.pushing.simulate_push`; ``name`` labels the report (its ``file``);
    ``sensors``: force/torque sensors on the pusher, read along the trajectory
    (:mod:`~contactmech.pushing.pusher_sensing`).
    """

    slider: SupportRegion
    limit_surface: LimitSurface
    contacts: tuple[Contact, ...]
    velocity: np.ndarray | None = None
    force: np.ndarray | None = None
    frame: PusherFrame = PusherFrame.WORLD
    duration: float | None = None
    timestep: float = 0.01
    path: np.ndarray | None = None
    name: str = ""
    sensors: tuple[ForceTorqueSensor, ...] = ()
    mu: float = field(init=False)

    def __post_init__(self) -> None:
        contacts = tuple(self.contacts)
        if len(contacts) not in (1, 2) or not all(isinstance(c, Contact) for c in contacts):
            raise InputError("contacts", self.contacts, "must be one or two Contact objects")
        if any(c.dim != 2 for c in contacts) or len({c.mu for c in contacts}) != 1:
            raise InputError("contacts", self.contacts, "must be planar with one pusher mu")
        if (self.velocity is None) == (self.force is None):
            raise InputError("velocity", self.velocity, "give exactly one of velocity and force")
        velocity = None if self.velocity is None else vector(self.velocity, "velocity", 2)
        force = None if self.force is None else vector(self.force, "force", 2)
        if force is not None and len(contacts) != 1:
            raise InputError("force", self.force, "force control takes one contact")
        if force is not None and (self.duration is not None or self.path is not None):
            raise InputError(
                "force", self.force, "force control has no trajectory (a force fixes no speed)"
            )
        duration = None if self.duration is None else nonnegative_float(self.duration, "duration")
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "velocity", velocity)
        object.__setattr__(self, "force", force)
        object.__setattr__(self, "frame", PusherFrame(self.frame))
        object.__setattr__(self, "duration", duration)
        object.__setattr__(self, "timestep", positive_float(self.timestep, "timestep"))
        object.__setattr__(self, "mu", contacts[0].mu)

    @property
    def points(self) -> np.ndarray:
        """Contact points ``(k, 2)`` (slider frame)."""
        return np.array([c.point for c in self.contacts])

    @property
    def normals(self) -> np.ndarray:
        """Inward contact normals ``(k, 2)``."""
        return np.array([c.normal for c in self.contacts])


@dataclass(frozen=True, eq=False, kw_only=True)
class PushReport:
    """What :func:`analyze_push` found.

    ``push``: the point push (:class:`~contactmech.pushing.PushResult`), the two-contact push
    (:class:`~contactmech.pushing.StablePushResult`) or the force push
    (:class:`~contactmech.pushing.ForcePushResult`); ``mode``, ``twist`` ``(3,)``: the slider's
    contact mode and body twist at the centre of friction; ``motion_cones``: per contact its
    motion-cone edges ``(2, 2)``; ``stable_set``: stable translation directions (two
    contacts, else None); ``wrench_cone``: (composite) wrench-cone generators ``(2k, 3)``;
    ``contact_force``: the force transmitted under force control ``(2,)``;
    ``trajectory``: None without a duration; ``sensors``: per pusher sensor its readings
    ``(T - 1, 3)`` along the trajectory (:mod:`~contactmech.pushing.pusher_sensing`; none
    without a trajectory).
    """

    setup: PushSetup
    distance: LimitSurfaceDistance
    push: PushResult | StablePushResult | ForcePushResult
    mode: str
    twist: np.ndarray
    motion_cones: tuple[np.ndarray, ...]
    stable_set: StableSet | None
    wrench_cone: np.ndarray
    contact_force: np.ndarray | None = None
    trajectory: PushTrajectory | None = None
    sensors: Mapping[str, np.ndarray] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``contactmech push --json`` (without ``figures``).

        ``motion_cone`` is, in both cases, the two edges ``(left, right)`` of the cone of
        pusher velocities (slider frame, unit vectors) for which every contact sticks: for
        one contact the contact-point velocities of the motion cone (Mason 1986); for two
        contacts the stable pusher translations (Lynch & Mason 1996), the interval that holds
        the given velocity (or the first one; ``[]`` when no translation is stable). Two
        contacts also report ``motion_cone_twists``: the unit slider twists generating the
        composite motion cone ``(4, 3)``.
        """
        ls, push = self.setup.limit_surface, self.push
        out: dict[str, Any] = {
            "file": self.setup.name,
            "limit_surface": {
                "model": ls.model.value,
                "f_max": ls.f_max,
                "tau_max": ls.tau_max,
                "c": ls.c,
                "center": ls.center,
                "ellipsoid_vs_exact": {
                    "max_radial_error": self.distance.max_radial_error,
                    "mean_radial_error": self.distance.mean_radial_error,
                    "max_normal_angle": self.distance.max_normal_angle,
                },
            },
            "mode": self.mode,
        }
        if isinstance(push, PushResult):
            out["twist"] = self.twist
            out["motion_cone"] = self.motion_cones[0]
            out["contact_force"] = push.force
        elif isinstance(push, ForcePushResult):
            out["twist"] = self.twist
            out["motion_cone"] = self.motion_cones[0]
            out["applied_force"] = self.setup.force
            out["contact_force"] = self.contact_force
            out["moves"] = push.moves
            out["load_factor"] = push.load_factor
        else:
            assert self.stable_set is not None
            intervals = list(self.stable_set.intervals)
            out["contact_modes"] = [m.value for m in push.modes]
            out["twist"] = self.twist
            out["motion_cone"] = _translation_cone(intervals, self.setup.velocity)
            out["motion_cone_twists"] = push.motion_cone
            out["stable"] = push.stable
            out["stable_velocities"] = {
                "translation_direction_intervals": [list(i) for i in intervals],
                "unit": "rad, direction of the pusher translation in the slider frame",
            }
            out["contact_forces"] = push.forces
        out["status"] = push.status.value
        if self.trajectory is not None:
            out["trajectory"] = self.trajectory.rows()
            out["trajectory_status"] = self.trajectory.status.value
            out["trajectory_message"] = self.trajectory.message
        else:
            out["trajectory"] = []
        if self.setup.sensors and self.trajectory is not None:
            summary = sensor_summary(self.setup.sensors, self.sensors)
            for name, entry in summary.items():
                entry["readings"] = self.sensors[name].tolist()
            out["sensors"] = summary
        return out


def _translation_cone(intervals: list[tuple[float, float]], velocity: Any) -> list[list[float]]:
    """Edges ``[left, right]`` of the stable-translation interval holding ``velocity``."""
    if not intervals:
        return []
    beta = math.atan2(float(velocity[1]), float(velocity[0]))

    def holds(a: float, b: float) -> bool:  # intervals may extend past ±π
        return any(a <= beta + k * 2 * math.pi <= b for k in (-1, 0, 1))

    lo, hi = next(((a, b) for a, b in intervals if holds(a, b)), intervals[0])
    return [[math.cos(hi), math.sin(hi)], [math.cos(lo), math.sin(lo)]]


def _force_control(
    ls: LimitSurface, contact: Contact, force: np.ndarray, tolerances: Tolerances
) -> tuple[ForcePushResult, str, np.ndarray, np.ndarray]:
    """Force push through ``contact``: result, mode, unit twist and transmitted force."""
    frame = contact.frame()
    fn, ft = frame.T @ force
    if fn <= tolerances.push_separation * float(np.hypot(*force)):
        res = force_push(ls, contact.point, np.zeros(2), tolerances)
        return res, PushMode.SEPARATING.value, np.zeros(3), np.zeros(2)
    if abs(ft) <= contact.mu * fn * (1 + tolerances.push_mode_ratio):
        mode, sent = PushMode.STICKING, force
    else:
        mode = PushMode.SLIDING_LEFT if ft > 0 else PushMode.SLIDING_RIGHT
        edge = friction_edges(contact.mu)[:, 0 if mode is PushMode.SLIDING_LEFT else 1]
        sent = frame @ (edge * fn / edge[0])  # same normal component, on the cone's edge
    res = force_push(ls, contact.point, sent, tolerances)
    return res, mode.value, (res.twist if res.moves else np.zeros(3)), sent


def analyze_push(
    setup: PushSetup,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    on_step: Callable[[int], None] | None = None,
) -> PushReport:
    """Run every pushing question on ``setup`` (module docstring); ``on_step(i)`` after each
    trajectory step (e.g. a progress bar)."""
    ls, contacts, mu = setup.limit_surface, setup.contacts, setup.mu
    distance = limit_surface_distance(ls, DISTANCE_DIRECTIONS)
    stable_set: StableSet | None = None
    contact_force = None
    push: PushResult | StablePushResult | ForcePushResult
    if setup.force is not None:
        push, mode, twist, contact_force = _force_control(ls, contacts[0], setup.force, tolerances)
        cones: tuple[np.ndarray, ...] = (
            motion_cone(ls, contacts[0].point, contacts[0].normal, mu, tolerances).velocities,
        )
    elif len(contacts) == 1:
        assert setup.velocity is not None
        push = push_contact_twist(ls, contacts[0], setup.velocity, True, tolerances)
        assert push.cone is not None
        mode, twist, cones = push.mode.value, push.twist, (push.cone.velocities,)
    else:
        assert setup.velocity is not None
        pusher_twist = np.array([setup.velocity[0], setup.velocity[1], 0.0])
        push = stable_contacts_push(ls, list(contacts), pusher_twist, True, tolerances)
        stable_set = stable_translation_range(
            ls, setup.points, setup.normals, mu, tolerances=tolerances
        )
        cones = tuple(_cone_of(ls, c, tolerances).velocities for c in contacts)
        mode, twist = push.mode, push.twist
    trajectory = None
    if setup.duration is not None:
        velocity: Any = setup.velocity
        if setup.path is not None:
            velocity = path_velocity(setup.path[:, 0], setup.path[:, 1:])
        trajectory = simulate_push(
            ls,
            setup.slider,
            setup.points,
            mu,
            velocity,
            setup.duration,
            setup.timestep,
            setup.frame,
            on_step=on_step,
            tolerances=tolerances,
        )
    readings: dict[str, np.ndarray] = {}
    if trajectory is not None and setup.sensors:
        slider_axes = setup.frame is PusherFrame.SLIDER and setup.path is None
        steps = len(trajectory.twists)
        angles = trajectory.poses[:steps, 2] if slider_axes else np.zeros(steps)
        readings = pusher_readings(setup.sensors, ls, trajectory.poses, trajectory.twists,
                                   trajectory.pusher, angles)  # fmt: skip
    return PushReport(
        sensors=readings,
        setup=setup,
        distance=distance,
        push=push,
        mode=mode,
        twist=twist,
        motion_cones=cones,
        stable_set=stable_set,
        wrench_cone=composite_wrench_cone(ls, setup.points, setup.normals, mu),
        contact_force=contact_force,
        trajectory=trajectory,
    )


def _cone_of(ls: LimitSurface, contact: Contact, tolerances: Tolerances) -> MotionCone:
    return motion_cone(ls, contact.point, contact.normal, contact.mu, tolerances)
