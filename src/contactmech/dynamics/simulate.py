"""Scenes, trajectories and the simulation loop (Algorithm 1 of the notes, §2.4.2).

A :class:`Scene` holds bodies, static geometry and the step settings; :func:`simulate` runs
:func:`~contactmech.dynamics.stewart_trinkle.step` ``round(duration / timestep)`` times and
returns a :class:`Trajectory` with the states, the per-step energy and contact counts, and the
counters ``steps``, ``lcp_failures`` (never silently ignored: each one is counted and its
message kept) and ``max_penetration``.

Energy: ``E = sum_i (m_i |v_i|^2 / 2 + I_i omega_i^2 / 2 - m_i g . p_i)`` (kinetic plus
gravitational potential). Without applied forces and restitution it never increases except
by the position correction: free flight under semi-implicit Euler loses ``m |g|^2 h^2 / 2``
per step, contact impulses dissipate, and the correction of a penetration adds only the
potential energy of the lift, ``Trajectory.correction_energy`` (``m |g| d`` to lift a body
out of an initial overlap of depth ``d``; :mod:`.stabilization`).

Safeguards: runs of more than ``max_steps`` (:data:`MAX_STEPS`, 10^6) steps are refused
before they start, naming the step count; bodies that overlap at ``t = 0`` give one
:class:`OverlapWarning` naming them and the depth (also the first of ``messages``).

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
>>> box = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.05], velocity=[1, 0])
>>> traj = simulate(Scene((box,), (ground,), timestep=0.01, duration=0.5))
>>> traj.steps, traj.lcp_failures, round(float(traj.poses[-1, 0, 0]), 3)
(50, 0, 0.097)

(``v0^2 / (2 mu g) = 0.102`` m; semi-implicit Euler at ``h = 0.01`` s stops ``v0 h / 2``
early.)
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.constants import SPEED_OF_LIGHT, STANDARD_GRAVITY
from contactmech.dynamics.bodies import Body, StaticGeometry
from contactmech.dynamics.detection import ContactSet, detect_contacts
from contactmech.dynamics.robot_step import Robot, check_robot_scales
from contactmech.dynamics.sensors import Sensor, check_sensor_targets, scene_sensor_log
from contactmech.dynamics.settings import (
    BAUMGARTE,
    LCP_MAX_ITERATIONS,
    RESTITUTION_THRESHOLD,
    LCPSolver,
    SceneSettings,
    StepSettings,
)
from contactmech.dynamics.stewart_trinkle import (
    IslandKey,
    SteppingResult,
    StepResult,
    StepStatus,
    step,
)
from contactmech.errors import InputError
from contactmech.lcp import LCPMethod
from contactmech.result import NOT_APPLICABLE
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import nonnegative_float, positive_int

if TYPE_CHECKING:
    from contactmech.dynamics.robot_simulate import RobotTrajectory
    from contactmech.dynamics.spatial_simulate import SpatialScene

__all__ = [
    "MAX_STEPS",
    "OverlapWarning",
    "Scene",
    "StepLog",
    "Trajectory",
    "energy",
    "initial_overlaps",
    "run_steps",
    "run_trajectory",
    "simulate",
    "step_count",
]

#: At most this many LCP failure messages are kept in a trajectory (all are counted).
MAX_MESSAGES = 20
#: Default cap on the steps of one run (``simulate(max_steps=...)``, ``--max-steps``): a
#: million steps of a small scene take minutes in this pure-Python step and the trajectory of
#: ten bodies holds about 0.5 GB.
MAX_STEPS = 1_000_000
#: Overlaps at ``t = 0`` deeper than this (m) are reported (float rounding of a stack built
#: edge to edge is far below it).
OVERLAP_DEPTH = 1e-9
#: Largest ratio of body sizes in one scene: beyond it the small body is below the big one's
#: rounding error (float64 resolves ``r`` to ``2.2e-16 r``), so their contacts are noise.
MAX_SIZE_RATIO = 1e12


def _check_physical_scales(
    bodies: Sequence[Body], timestep: float, gravity: Sequence[float]
) -> None:
    """Refuse what rigid-body mechanics in float64 cannot mean: a body faster than light, a
    load or gravity that adds that much speed in one step, or bodies whose sizes differ by
    more than :data:`MAX_SIZE_RATIO` (InputError naming the field)."""
    if math.hypot(*gravity) * timestep > SPEED_OF_LIGHT:
        raise InputError("gravity", list(gravity), "adds more than light speed per step", "scene")
    for b in bodies:
        where = f"body '{b.name}'"
        r = b.shape.radius
        checks = (
            ("velocity", b.velocity, math.hypot(*b.velocity)),
            ("angular_velocity", b.angular_velocity, abs(b.angular_velocity) * r),
            ("force", b.force, math.hypot(*b.force) / b.mass * timestep),
            ("torque", b.torque, abs(b.torque) * r / b.inertia * timestep),
        )
        for key, value, speed in checks:
            if speed > SPEED_OF_LIGHT:
                reason = (
                    "makes a point of the body faster than light"
                    if key in ("velocity", "angular_velocity")
                    else "adds more than the speed of light to the body in one step"
                )
                if b.path is not None and key in ("velocity", "angular_velocity"):
                    key, value = "path", b.path.tolist()  # what the file wrote: the twist is its
                raise InputError(key, value, reason, where)
    if bodies:
        small = min(bodies, key=lambda b: b.shape.radius)
        large = max(bodies, key=lambda b: b.shape.radius)
        if large.shape.radius > MAX_SIZE_RATIO * small.shape.radius:
            raise InputError(
                "shape",
                large.shape.radius,
                f"is more than {MAX_SIZE_RATIO:g} times the size of body '{small.name}' "
                "(beyond float64's resolution of their contacts)",
                f"body '{large.name}'",
            )


class OverlapWarning(UserWarning):
    """Bodies overlap at the start of a simulation (they will be pushed apart)."""


@dataclass(frozen=True, eq=False, init=False)
class Scene(SceneSettings):
    """A planar scene: ``bodies``, ``static`` geometry, ``duration`` (s) and the step
    ``settings`` (:class:`StepSettings`).

    Built as ``Scene(bodies, static, timestep=..., duration=..., gravity=...,
    restitution_threshold=..., contact_distance=..., lcp_method=..., baumgarte=...,
    lcp_tolerance=..., lcp_max_iterations=...)``, whose
    keywords fill the settings, or ``Scene(bodies, static, duration=..., settings=s)``.
    The settings' fields read as attributes of the scene (``scene.timestep``, ...). Every
    value is validated here (``lcp_method="lemkee"`` raises :class:`InputError`).
    ``robots``: planar arms with their controllers (:class:`~.robot_step.Robot`, keyword
    only; :mod:`.robot_step`), simulated by :mod:`.robot_simulate`. ``sensors``: force/torque
    and tactile sensors on bodies or links (keyword only; :mod:`.sensors`).
    """

    bodies: tuple[Body, ...]
    static: tuple[StaticGeometry, ...]
    duration: float
    settings: StepSettings
    robots: tuple[Robot, ...]
    sensors: tuple[Sensor, ...]

    def __init__(
        self,
        bodies: Sequence[Body],
        static: Sequence[StaticGeometry] = (),
        timestep: float = 0.001,
        duration: float = 1.0,
        gravity: Any = (0.0, -STANDARD_GRAVITY),
        restitution_threshold: float = RESTITUTION_THRESHOLD,
        contact_distance: float = DEFAULT_TOLERANCES.contact_distance,
        lcp_method: LCPMethod | str | LCPSolver = LCPMethod.AUTO,
        baumgarte: float = BAUMGARTE,
        *,
        lcp_tolerance: float = DEFAULT_TOLERANCES.island_residual,
        lcp_max_iterations: int = LCP_MAX_ITERATIONS,
        settings: StepSettings | None = None,
        robots: Sequence[Robot] = (),
        sensors: Sequence[Sensor] = (),
    ) -> None:
        set_ = object.__setattr__
        set_(self, "bodies", tuple(bodies))
        set_(self, "robots", tuple(robots))
        for robot in self.robots:
            if not isinstance(robot, Robot):
                raise InputError("robots", robot, "each must be a Robot", where="scene")
        set_(self, "static", tuple(static))
        set_(self, "duration", nonnegative_float(duration, "duration", "scene"))
        if settings is None:
            settings = StepSettings(
                timestep,
                gravity,
                contact_distance,
                restitution_threshold,
                baumgarte,
                lcp_method,
                lcp_tolerance,
                lcp_max_iterations,
            )
        set_(self, "settings", settings)
        _check_physical_scales(self.bodies, settings.timestep, settings.gravity)
        check_robot_scales(self.robots)
        names = [b.name for b in self.bodies] + [r.name for r in self.robots]
        for name in names:
            if names.count(name) != 1:
                raise InputError("name", name, "body and robot names must be unique", where="scene")
        set_(self, "sensors", tuple(sensors))
        check_sensor_targets(self)

    @property
    def dimension(self) -> int:
        """2."""
        return 2

    def replaced(self, bodies: Sequence[Any], duration: float, settings: StepSettings) -> Scene:
        """This scene with other ``bodies``, ``duration`` and ``settings`` (its static
        geometry, robots and sensors kept; validated as a new scene)."""
        return Scene(
            bodies,
            self.static,
            duration=duration,
            settings=settings,
            robots=self.robots,
            sensors=self.sensors,
        )


@dataclass(frozen=True, eq=False, kw_only=True)
class Trajectory(SteppingResult):
    """States of a simulation, ``T = steps + 1`` samples of ``B`` bodies.

    ``times (T,)``; ``poses (T, B, 3)`` ``(x, y, theta)``; ``twists (T, B, 3)``; ``energy
    (T,)`` (J); ``contact_counts (steps,)`` and ``penetration (steps,)`` (m, deepest contact
    at the start of each step); counters ``steps``, ``lcp_failures``, ``max_penetration``,
    ``max_lcp_size``; ``messages``: the overlap warning (if any) and the first LCP failures;
    ``correction_energy (steps,)`` (J) the potential energy the position correction added
    in each step (:mod:`.stabilization`); ``failed_steps`` the number of steps with an LCP
    failure; ``initial_overlaps`` ``(a, b, depth)`` of :func:`initial_overlaps`;
    ``robots``: per arm name its :class:`~.robot_simulate.RobotTrajectory` (joint angles,
    rates, torques, end-effector pose, contact force; empty without arms);
    ``lcp_residuals (steps,)`` per step the largest residual of its islands' answers (the
    relative natural map of :func:`~.nsgs.natural_residual`; 0 where no LCP was solved,
    ``inf`` where one failed) and ``lcp_methods (steps,)`` the :class:`~.nsgs.IslandMethod`
    name that answered its largest island (``trivial``, ``lemke``, ``nsgs``);
    ``lcp_tolerance`` the tolerance they were held to; ``sensors``: per sensor name its
    readings, ``(steps, 3)`` or ``(steps, taxels)`` (row ``i`` over step ``i``;
    :mod:`.sensors`); ``engine``: in a scene with robots, the step that ran (``compiled``,
    or ``reference`` with the reason the compiled step could not take the scene,
    :func:`~.robot_packed.robot_compile_reason`; empty otherwise). The core of
    :mod:`contactmech.result` (``status`` from ``lcp_failures``, ``message``,
    ``iterations`` = ``steps``, ``residual`` the largest of ``lcp_residuals``,
    ``tolerance`` = ``lcp_tolerance``, ``method``) is derived; a step whose residual
    exceeds the tolerance is an LCP failure.
    """

    names: tuple[str, ...]
    times: np.ndarray
    poses: np.ndarray
    twists: np.ndarray
    energy: np.ndarray
    contact_counts: np.ndarray
    penetration: np.ndarray
    steps: int
    lcp_failures: int
    max_penetration: float
    max_lcp_size: int
    messages: tuple[str, ...] = ()
    correction_energy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    failed_steps: int = 0
    initial_overlaps: tuple[tuple[str, str, float], ...] = ()
    robots: Mapping[str, RobotTrajectory] = field(default_factory=dict)
    lcp_residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lcp_methods: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype="<U7"))
    lcp_tolerance: float = DEFAULT_TOLERANCES.island_residual
    verdicts: tuple[tuple[StepStatus, str], ...] = ()
    sensors: Mapping[str, np.ndarray] = field(default_factory=dict)
    engine: str = ""

    @property
    def status(self) -> StepStatus:
        """The first failed run check (``verdicts``, :mod:`.run_checks`: ``DIVERGED``,
        ``PENETRATED``, ``OFF_PATH``), else ``LCP_FAILED`` after an LCP failure, else
        ``SOLVED``."""
        return self.verdicts[0][0] if self.verdicts else super().status

    @property
    def message(self) -> str:
        """The failed run checks, then ``messages``, joined by ``; ``."""
        return "; ".join([m for _, m in self.verdicts] + list(self.messages))

    @property
    def iterations(self) -> int:
        """The time steps taken (``steps``)."""
        return self.steps

    @property
    def residual(self) -> float:
        """The largest of ``lcp_residuals`` (NaN for a run without residuals recorded)."""
        return float(self.lcp_residuals.max()) if len(self.lcp_residuals) else NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """``lcp_tolerance``."""
        return self.lcp_tolerance

    @property
    def steps_over_tolerance(self) -> int:
        """How many steps' ``lcp_residuals`` exceed ``lcp_tolerance`` (``inf`` included)."""
        return int(np.count_nonzero(~(self.lcp_residuals <= self.lcp_tolerance)))

    def lcp_summary(self) -> dict[str, Any]:
        """``tolerance``, ``max_residual`` (None without recorded residuals),
        ``steps_over_tolerance`` and ``methods`` (steps per :class:`~.nsgs.IslandMethod`
        name), JSON-able: the ``lcp`` entry of ``simulate --json``."""
        names, counts = np.unique(self.lcp_methods, return_counts=True)
        worst = self.residual
        return {
            "tolerance": self.lcp_tolerance,
            "max_residual": None if np.isnan(worst) else worst,
            "steps_over_tolerance": self.steps_over_tolerance,
            "methods": {str(n): int(c) for n, c in zip(names, counts, strict=True)},
        }

    @property
    def failure_messages(self) -> tuple[str, ...]:
        """The LCP failure messages of ``messages`` (without the overlap warning)."""
        return self.messages[1:] if self.initial_overlaps else self.messages

    def final_state(self) -> list[dict[str, Any]]:
        """The last pose and twist of every body, as JSON-able dicts (in 3-D ``position``
        (3), ``orientation`` (4, ``w, x, y, z``), ``velocity`` (3), ``angular_velocity`` (3)),
        then the last joint state of every arm (``name``, ``joint_angles``, ``joint_velocities``,
        ``end_effector`` ``[x, y, phi]``; :meth:`robot_final_state`)."""
        if self.poses.shape[-1] == 7:  # a 3-D run: position, quaternion, velocity, omega
            return [
                {
                    "name": name,
                    "position": self.poses[-1, i, :3].tolist(),
                    "orientation": self.poses[-1, i, 3:].tolist(),
                    "velocity": self.twists[-1, i, :3].tolist(),
                    "angular_velocity": self.twists[-1, i, 3:].tolist(),
                }
                for i, name in enumerate(self.names)
            ]
        bodies = [
            {
                "name": name,
                "position": self.poses[-1, i, :2].tolist(),
                "angle": float(self.poses[-1, i, 2]),
                "velocity": self.twists[-1, i, :2].tolist(),
                "angular_velocity": float(self.twists[-1, i, 2]),
            }
            for i, name in enumerate(self.names)
        ]
        arms = [{"name": name, **state} for name, state in self.robot_final_state().items()]
        return bodies + arms

    def robot_final_state(self) -> dict[str, dict[str, Any]]:
        """Per arm name: the last ``joint_angles``, ``joint_velocities`` and
        ``end_effector`` ``[x, y, phi]`` (JSON-able)."""
        return {
            name: {
                "joint_angles": r.q[-1].tolist(),
                "joint_velocities": r.qd[-1].tolist(),
                "end_effector": r.ee_pose[-1].tolist(),
            }
            for name, r in self.robots.items()
        }


def energy(
    bodies: Sequence[Body], gravity: Any, poses: np.ndarray, twists: np.ndarray
) -> np.ndarray:
    """Kinetic plus gravitational energy of states ``poses, twists (..., B, 3)`` -> ``(...)``.

    Kinematic bodies count zero (their motion is prescribed from outside)."""
    m = np.array([0.0 if b.kinematic else b.mass for b in bodies])
    inertia = np.array([0.0 if b.kinematic else b.inertia for b in bodies])
    g = np.asarray(gravity, dtype=float)
    kinetic = 0.5 * (
        m * (twists[..., 0] ** 2 + twists[..., 1] ** 2) + inertia * twists[..., 2] ** 2
    )
    return (kinetic - m * (poses[..., :2] @ g)).sum(axis=-1)


@dataclass
class StepLog:
    """What a simulation loop counts beside the states (the reference body loop and the
    robot loop share it): LCP failures, the steps that had one, the largest LCP, and the
    first messages -- the start-up overlap warning first, if any, then failures stamped
    with the time at the end of their step."""

    timestep: float
    failures: int = 0
    failed_steps: int = 0
    max_lcp_size: int = 0
    messages: list[str] = field(default_factory=list)
    residuals: list[float | None] = field(default_factory=list)
    methods: list[str | None] = field(default_factory=list)

    def warn_overlaps(self, overlaps: Sequence[tuple[str, str, float]], stacklevel: int) -> None:
        """Record and warn (:class:`OverlapWarning`) about bodies overlapping at the start;
        ``stacklevel`` as :func:`warnings.warn` counts it from the caller."""
        if overlaps:
            self.messages.append(overlap_message(overlaps))
            warnings.warn(self.messages[0], OverlapWarning, stacklevel=stacklevel + 1)

    def record(
        self,
        i: int,
        lcp_failures: int,
        lcp_size: int,
        messages: Sequence[str],
        residual: float | None = None,
        method: str | None = None,
    ) -> None:
        """Count step ``i``'s failures and LCP size; keep its messages while there is room,
        and its certified residual and method where the step reports them."""
        self.residuals.append(residual)
        self.methods.append(method)
        self.failures += lcp_failures
        self.failed_steps += lcp_failures > 0
        self.max_lcp_size = max(self.max_lcp_size, lcp_size)
        if messages and len(self.messages) < MAX_MESSAGES:
            self.messages.extend(f"t = {(i + 1) * self.timestep:.6g} s: {m}" for m in messages)

    def trajectory_fields(self) -> dict[str, Any]:
        """The :class:`Trajectory` fields this log fills (``lcp_residuals`` and
        ``lcp_methods`` when every step reported them)."""
        fields: dict[str, Any] = {
            "lcp_failures": self.failures,
            "failed_steps": self.failed_steps,
            "max_lcp_size": self.max_lcp_size,
            "messages": tuple(self.messages[:MAX_MESSAGES]),
        }
        if self.residuals and None not in self.residuals and None not in self.methods:
            fields["lcp_residuals"] = np.array(self.residuals, dtype=float)
            fields["lcp_methods"] = np.array(self.methods, dtype="<U7")
        return fields


def step_count(
    scene: Scene | SpatialScene, duration: float | None = None, max_steps: int = MAX_STEPS
) -> int:
    """``round(duration / timestep)``, refused up front (with the count) above ``max_steps``.

    >>> from contactmech.dynamics.bodies import Body, Shape
    >>> scene = Scene((Body("b", Shape.circle(0.1), 1.0),), timestep=0.001, duration=2.0)
    >>> step_count(scene)
    2000
    >>> try:
    ...     step_count(scene, 1e9)
    ... except InputError as exc:
    ...     print(exc.reason[:55])
    needs 1e+12 steps of 0.001 s, above max_steps = 1000000
    """
    total = scene.duration if duration is None else duration
    total = nonnegative_float(total, "duration", "scene")
    limit = positive_int(max_steps, "max_steps", "scene")
    ratio = total / scene.timestep
    if not ratio <= limit + 0.5:
        shown = f"{ratio:.6g}" if math.isfinite(ratio) else "more than 1e+308"
        raise InputError(
            "duration",
            total,
            f"needs {shown} steps of {scene.timestep:g} s, above max_steps = {limit} "
            "(raise the limit with --max-steps or max_steps=)",
            "scene",
        )
    return round(ratio)


def initial_overlaps(scene: Scene) -> list[tuple[str, str, float]]:
    """Pairs that overlap at ``t = 0`` deeper than :data:`OVERLAP_DEPTH`: ``(a, b, depth)``
    (``b`` is ``static i`` for static geometry), deepest first."""
    contacts = detect_contacts(
        scene.bodies,
        scene.static,
        np.array([b.pose for b in scene.bodies]),
        np.zeros(len(scene.bodies)),
        0.0,
    )
    deepest: dict[tuple[str, str], float] = {}
    for k in np.flatnonzero(contacts.phi < -OVERLAP_DEPTH).tolist():
        a = scene.names[int(contacts.body_a[k])]
        j = int(contacts.body_b[k])
        b = scene.names[j] if j >= 0 else f"static {int(contacts.static[k])}"
        deepest[(a, b)] = max(deepest.get((a, b), 0.0), -float(contacts.phi[k]))
    return sorted(((a, b, d) for (a, b), d in deepest.items()), key=lambda r: -r[2])


def overlap_message(overlaps: Sequence[tuple[str, str, float]]) -> str:
    """One line naming the overlapping pairs and their depths."""
    pairs = ", ".join(f"'{a}' and {_other(b)} by {d:.3g} m" for a, b, d in overlaps)
    return (
        f"bodies overlap at t = 0: {pairs}; they are pushed apart at the position level "
        "(no kinetic energy is added)"
    )


def _other(name: str) -> str:
    return name if name.startswith("static ") else f"'{name}'"


#: ``simulate(engine=...)``: ``auto`` (compiled when the scene allows it), ``compiled``,
#: ``reference`` (the pure-Python step of :mod:`.stewart_trinkle`).
ENGINES = ("auto", "compiled", "reference")


def run_steps(
    scene: Scene | SpatialScene,
    advance: Callable[[int, np.ndarray, np.ndarray, Mapping[IslandKey, np.ndarray]], StepResult],
    poses: np.ndarray,
    twists: np.ndarray,
    log: StepLog,
    on_step: Callable[[int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The loop of the reference steps, planar and spatial: ``advance(i, pose, twist,
    bases)`` takes step ``i`` from ``poses[i], twists[i]`` (filled in place, ``(T, B, .)``);
    the warm-start bases pass from step to step and ``log`` counts failures. Returns the
    contact count, the deepest penetration at the start of each step (m) and the potential
    energy the position correction added (J), each ``(T - 1,)``."""
    n_steps = poses.shape[0] - 1
    counts = np.zeros(n_steps, dtype=int)
    penetration = np.zeros(n_steps)
    lifted = np.zeros(n_steps)
    masses = np.array([b.mass for b in scene.bodies])
    gravity = np.asarray(scene.gravity, dtype=float)
    dim = len(gravity)
    bases: Mapping[IslandKey, np.ndarray] = {}
    for i in range(n_steps):
        result = advance(i, poses[i], twists[i], bases)
        bases = result.bases
        poses[i + 1] = result.poses
        twists[i + 1] = result.twists
        counts[i] = len(result.contacts)
        if len(result.contacts):
            penetration[i] = max(0.0, -float(result.contacts.phi.min()))
            lifted[i] = -float(masses @ (result.correction[:, :dim] @ gravity))
        log.record(
            i,
            result.lcp_failures,
            result.lcp_size,
            result.messages,
            result.lcp_residual,
            result.lcp_method,
        )
        if on_step is not None:
            on_step(i)
    return counts, penetration, lifted


def run_trajectory(
    scene: Scene | SpatialScene,
    poses: np.ndarray,
    twists: np.ndarray,
    run: tuple[np.ndarray, np.ndarray, np.ndarray],
    final: ContactSet,
    energies: np.ndarray,
    log: StepLog,
    **extra: Any,
) -> Trajectory:
    """The :class:`Trajectory` of a reference run, planar or spatial: the states, ``run`` (the
    counts, penetrations and correction energies of :func:`run_steps`), the contacts
    ``final`` at the last state (the deepest penetration counts them too), the ``energies
    (T,)``, the ``log``'s fields and ``extra`` fields."""
    counts, penetration, lifted = run
    deepest = max(0.0, -float(final.phi.min())) if len(final) else 0.0
    return Trajectory(
        names=scene.names,
        times=np.arange(poses.shape[0]) * scene.timestep,
        poses=poses,
        twists=twists,
        energy=energies,
        contact_counts=counts,
        penetration=penetration,
        steps=poses.shape[0] - 1,
        max_penetration=max(deepest, float(penetration.max(initial=0.0))),
        correction_energy=lifted,
        **extra,
        **log.trajectory_fields(),
    )


def simulate(
    scene: Scene | SpatialScene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
    engine: str = "auto",
) -> Trajectory:
    """Run ``scene`` for ``duration`` (default ``scene.duration``) seconds.

    ``engine``: ``auto`` runs the compiled step of :mod:`.step_kernels` (the loop over
    steps in numba; same trajectory to rounding) when it supports the scene (LCP method
    ``auto``, no kinematic bodies), else this module's reference loop; ``compiled`` or
    ``reference`` force one (``compiled`` on a scene it does not support is an InputError).
    Scenes in space run :func:`~.spatial_simulate.simulate_spatial`: ``auto`` and
    ``compiled`` with the compiled stages of :mod:`.spatial_kernels` (every scene packs; the
    pairs without a compiled narrow phase run the readable one), ``reference`` the readable
    step.
    Scenes with robots run the compiled robot step of :mod:`.robot_kernels` under ``auto``
    and ``compiled`` when :func:`~.robot_packed.robot_compile_reason` finds nothing against
    it (controllers: none, ``joint_pd``, ``task_space``, ``impedance``), else
    :func:`~.robot_simulate.simulate_robots` (the reference step with arms); ``compiled``
    refuses such a scene with the reason, ``auto`` records it in ``Trajectory.engine``.

    ``on_step(i)`` is called after each step (e.g. a progress bar). More than ``max_steps``
    steps (default :data:`MAX_STEPS`) are refused before the run starts
    (:func:`step_count`). Bodies overlapping at ``t = 0`` give one :class:`OverlapWarning`
    (also the first entry of ``messages``). The finished run is checked for divergence, deep
    penetration and kinematic bodies off their paths (:mod:`.run_checks`): a failed check is
    the trajectory's ``status`` and opens its ``message``.
    """
    if engine not in ENGINES:
        raise InputError("engine", engine, f"must be one of {', '.join(ENGINES)}", "simulate")
    from contactmech.dynamics.spatial_simulate import SpatialScene, simulate_spatial

    if isinstance(scene, SpatialScene):  # the spatial step
        compiled = engine != "reference"
        return simulate_spatial(scene, duration, on_step, max_steps, compiled=compiled)
    if scene.robots:  # arms: the compiled robot step, or the reference one (robot_step)
        from contactmech.dynamics.robot_packed import (
            robot_compile_reason,
            simulate_robots_packed,
        )
        from contactmech.dynamics.robot_simulate import simulate_robots

        reason = robot_compile_reason(scene) if engine != "reference" else None
        if engine != "reference" and reason is None:
            traj = simulate_robots_packed(scene, duration, on_step, max_steps)
            return _judged(scene, dataclasses.replace(traj, engine="compiled"))
        if engine == "compiled":
            raise InputError("engine", engine, f"{reason}; use 'auto' or 'reference'", "simulate")
        traj = simulate_robots(scene, duration, on_step, max_steps)
        note = "reference" if reason is None else f"reference ({reason})"
        return _judged(scene, dataclasses.replace(traj, engine=note))
    if engine != "reference":
        from contactmech.dynamics.simulate_kernels import is_packable, simulate_packed

        kinematic = [b.name for b in scene.bodies if b.kinematic]
        if is_packable(scene) and not kinematic:
            return _judged(scene, simulate_packed(scene, duration, on_step, max_steps))
        if engine == "compiled":
            reason = (
                f"the compiled step has no kinematic bodies ({', '.join(kinematic)}); "
                "use engine 'auto' or 'reference'"
                if kinematic
                else "the compiled step needs lcp_method 'auto'"
            )
            raise InputError("engine", engine, reason, "simulate")
    n_steps = step_count(scene, duration, max_steps)
    n_bodies = len(scene.bodies)
    poses = np.zeros((n_steps + 1, n_bodies, 3))
    twists = np.zeros((n_steps + 1, n_bodies, 3))
    poses[0] = [b.pose for b in scene.bodies]
    twists[0] = [b.twist for b in scene.bodies]
    log = StepLog(scene.timestep)
    overlaps = initial_overlaps(scene) if n_bodies else []
    log.warn_overlaps(overlaps, stacklevel=2)
    settings = scene.settings
    sensors = scene_sensor_log(scene, n_steps)

    def advance(
        i: int, pose: np.ndarray, twist: np.ndarray, bases: Mapping[IslandKey, np.ndarray]
    ) -> StepResult:
        out = step(scene.bodies, scene.static, settings, pose, twist, bases, i * scene.timestep)
        c = out.contacts
        sensors.record(i, c.body_a, c.body_b, c.point, c.normal, out.impulses, pose)
        return out

    run = run_steps(scene, advance, poses, twists, log, on_step)
    final = detect_contacts(
        scene.bodies, scene.static, poses[-1], np.zeros(n_bodies), scene.contact_distance
    )
    traj = run_trajectory(
        scene,
        poses,
        twists,
        run,
        final,
        energy(scene.bodies, scene.gravity, poses, twists),
        log,
        initial_overlaps=tuple(overlaps),
        sensors=sensors.readings(),
    )
    return _judged(scene, traj)


def _judged(scene: Scene, traj: Trajectory) -> Trajectory:
    """``traj`` with the verdicts of its run checks (:func:`.run_checks.run_verdicts`)."""
    from contactmech.dynamics.run_checks import run_verdicts

    verdicts = run_verdicts(scene, traj)
    return dataclasses.replace(traj, verdicts=verdicts) if verdicts else traj
