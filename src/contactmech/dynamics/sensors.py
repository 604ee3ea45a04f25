"""Sensors in the planar simulator: force/torque and tactile readings from contact impulses.

A sensor is mounted on a *target*: a body (by name) or an arm's link (``<arm>.link<i>``, ``i``
from 0, the naming of :mod:`.robot_contacts`). Each step ``i`` (from ``t_i`` to ``t_{i+1}``),
the step's contacts ``c`` act on the target with the force ``f_c = (c_n n + c_t t) / h``
(impulse over the step, ``t = perp(n)``; the force on ``body_a``, its negative on ``body_b``:
the sign convention of :class:`~.stewart_trinkle.StepResult`) at the points ``p_c`` detected at
the start of the step, with the target at its pose ``(x, y, θ)`` of the start of the step (a
link's pose is its centre, ``θ`` along the link from joint ``i`` to ``i + 1``;
:meth:`~.arm.PlanarArm.link_poses`). Both engines feed the same :class:`SensorLog` with their
contacts and impulses (the compiled step's own, :mod:`.simulate_kernels`), so there is one
implementation of each reading:

* :class:`ForceTorqueSensor` reads ``(f_x, f_y, τ)``: the net contact force ``Σ f_c`` and its
  moment ``Σ (p_c - x) × f_c`` about the target's origin (a body's centroid, a link's centre).
  ``frame`` ``world``: the force in world axes; ``body``: in the target's axes
  (``R(θ)ᵀ Σ f_c``; the planar moment is the same in both). A box of mass ``m`` resting on
  the floor reads ``(0, m g, 0)``: its contact impulse is ``m g h`` per step.
* :class:`TactileSensor` is a row of ``taxels`` pressure cells of pitch ``spacing`` (m) along
  ``direction`` through ``origin`` (target frame), cell ``j``'s centre at
  ``origin + (j - (taxels - 1) / 2) spacing direction``. Each contact on the target whose
  point projects onto the row within its length (``taxels · spacing``, centred on ``origin``)
  gives its normal force ``c_n / h`` to the two cells whose centres bracket the projection,
  shared linearly (a tent of half-width ``spacing``; clamped to the end cell beyond the last
  centre). So the cells sum to the normal force of the contacts they cover and peak under
  each contact; they read N per cell, whatever the distance of the contact from the row's
  line (mount the row along a face).

Noise: Gaussian with standard deviation ``noise`` (force/torque: ``(σ_f, σ_τ)`` in N and N m;
tactile: ``σ`` in N per cell), from ``numpy.random.default_rng(seed)`` of each sensor, drawn
step by step, so a run is reproducible and the same under either engine. Readings are
``(steps, 3)`` and ``(steps, taxels)`` arrays in ``Trajectory.sensors[name]`` (row ``i`` over
step ``i``); controllers see the last step's readings in
:attr:`~.controller.RobotState.sensors`.

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> from contactmech.dynamics.sensors import ForceTorqueSensor
>>> from contactmech.dynamics.simulate import Scene, simulate
>>> box = Body("box", Shape.box(0.2, 0.1), mass=2.0, position=[0, 0.05])
>>> ft = ForceTorqueSensor("ft", "box")
>>> floor = StaticGeometry.halfplane([0, 0], [0, 1])
>>> traj = simulate(Scene([box], [floor], timestep=0.01, duration=0.1, sensors=[ft]))
>>> traj.sensors["ft"].shape, traj.sensors["ft"][-1].round(9) + 0.0  # m g, g = 9.81
((10, 3), array([ 0.  , 19.62,  0.  ]))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.dynamics.robot_contacts import link_geometry
from contactmech.errors import InputError
from contactmech.result import TextEnum
from contactmech.validation import positive_float, positive_int, vector

__all__ = [
    "ForceTorqueSensor",
    "Sensor",
    "SensorFrame",
    "SensorKind",
    "SensorLog",
    "TactileSensor",
    "contact_forces",
    "sensor_columns",
    "sensor_summary",
]


class SensorKind(TextEnum):
    """What a sensor reads."""

    FORCE_TORQUE = "force_torque"
    TACTILE = "tactile"


class SensorFrame(TextEnum):
    """The axes of a force/torque reading: the world's or the target's."""

    WORLD = "world"
    BODY = "body"


def _noise(value: Any, size: int, where: str) -> np.ndarray:
    a = np.broadcast_to(np.asarray(value, dtype=float), (size,)).copy()
    if not np.all(np.isfinite(a)) or np.any(a < 0):
        raise InputError("noise", value, "must be finite and >= 0", where)
    return a


@dataclass(frozen=True, eq=False)
class ForceTorqueSensor:
    """The contact wrench ``(f_x, f_y, τ)`` on ``target`` (module docstring); ``noise`` a
    number or ``(σ_f, σ_τ)`` (N, N m)."""

    name: str
    target: str
    frame: SensorFrame = SensorFrame.WORLD
    noise: Any = 0.0
    seed: int = 0
    kind: SensorKind = field(default=SensorKind.FORCE_TORQUE, init=False)

    def __post_init__(self) -> None:
        where = f"sensor '{self.name}'"
        try:
            frame = SensorFrame(self.frame)
        except ValueError:
            raise InputError("frame", self.frame, "must be world or body", where) from None
        object.__setattr__(self, "frame", frame)
        sigma = _noise(self.noise, 2, where)
        object.__setattr__(self, "noise", sigma)
        object.__setattr__(self, "seed", positive_int(self.seed, "seed", where, low=0))

    @property
    def width(self) -> int:
        """Values per reading: 3."""
        return 3

    @property
    def sigma(self) -> np.ndarray:
        """Noise per value ``(3,)``: ``(σ_f, σ_f, σ_τ)``."""
        return np.array([self.noise[0], self.noise[0], self.noise[1]])

    def read(self, forces: np.ndarray, normal: np.ndarray, points: np.ndarray,
             pose: np.ndarray) -> np.ndarray:  # fmt: skip
        """Noiseless ``(f_x, f_y, τ)`` from the contact ``forces`` ``(K, 2)`` on the target
        at ``points`` ``(K, 2)`` with the target at ``pose`` ``(3,)`` (``normal`` unused)."""
        arm = points - pose[:2]
        torque = float(np.sum(arm[:, 0] * forces[:, 1] - arm[:, 1] * forces[:, 0]))
        return self.express(forces.sum(axis=0), torque, float(pose[2]))

    def express(self, force: np.ndarray, torque: float, angle: float) -> np.ndarray:
        """The reading ``(f_x, f_y, τ)`` of the world force ``force`` ``(2,)`` and moment
        ``torque`` on a target whose axes are turned by ``angle``: in world axes, or in the
        target's (``R(angle)ᵀ force``) for ``frame: body``."""
        if self.frame is SensorFrame.BODY:
            c, s = math.cos(angle), math.sin(angle)
            force = np.array([c * force[0] + s * force[1], -s * force[0] + c * force[1]])
        return np.array([force[0], force[1], torque])


@dataclass(frozen=True, eq=False)
class TactileSensor:
    """A row of ``taxels`` cells of pitch ``spacing`` (m) along ``direction`` ``(2,)``
    through ``origin`` ``(2,)`` in the target's frame (module docstring); ``noise`` σ (N)."""

    name: str
    target: str
    taxels: int
    spacing: float
    origin: Any = (0.0, 0.0)
    direction: Any = (1.0, 0.0)
    noise: Any = 0.0
    seed: int = 0
    kind: SensorKind = field(default=SensorKind.TACTILE, init=False)

    def __post_init__(self) -> None:
        where = f"sensor '{self.name}'"
        set_ = object.__setattr__
        set_(self, "taxels", positive_int(self.taxels, "taxels", where))
        set_(self, "spacing", positive_float(self.spacing, "spacing", where))
        set_(self, "origin", vector(self.origin, "origin", 2, where))
        d = vector(self.direction, "direction", 2, where)
        if not np.hypot(*d) > 0:
            raise InputError("direction", d.tolist(), "must be a non-zero vector", where)
        set_(self, "direction", d / np.hypot(*d))
        set_(self, "noise", float(_noise(self.noise, 1, where)[0]))
        set_(self, "seed", positive_int(self.seed, "seed", where, low=0))

    @property
    def width(self) -> int:
        """Values per reading: ``taxels``."""
        return self.taxels

    @property
    def sigma(self) -> np.ndarray:
        """Noise per cell ``(taxels,)``."""
        return np.full(self.taxels, self.noise)

    def centres(self) -> np.ndarray:
        """Cell centres ``(taxels, 2)`` in the target's frame."""
        offsets = (np.arange(self.taxels) - (self.taxels - 1) / 2.0) * self.spacing
        return self.origin + offsets[:, None] * self.direction

    def read(self, forces: np.ndarray, normal: np.ndarray, points: np.ndarray,
             pose: np.ndarray) -> np.ndarray:  # fmt: skip
        """Noiseless cell forces ``(taxels,)`` from the contacts' ``normal`` forces ``(K,)``
        at ``points`` ``(K, 2)`` (world) with the target at ``pose`` (the tent rule of the
        module docstring; ``forces`` unused)."""
        out = np.zeros(self.taxels)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        rel = points - pose[:2]
        local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
        # position along the row in cell units from the first centre
        u = (local - self.origin) @ self.direction / self.spacing + (self.taxels - 1) / 2.0
        for uk, fk in zip(u.tolist(), normal.tolist(), strict=True):
            if not -0.5 <= uk <= self.taxels - 0.5:
                continue
            clamped = min(max(uk, 0.0), self.taxels - 1.0)
            j = min(math.floor(clamped), self.taxels - 1)
            w = clamped - j
            out[j] += (1.0 - w) * fk
            if w > 0.0:
                out[j + 1] += w * fk
        return out


Sensor = ForceTorqueSensor | TactileSensor


def sensor_columns(sensor: Sensor) -> list[str]:
    """The CSV columns of a sensor: ``<name>.fx, <name>.fy, <name>.tau`` (force/torque) or
    ``<name>.p1 .. <name>.p<taxels>`` (tactile)."""
    if isinstance(sensor, ForceTorqueSensor):
        return [f"{sensor.name}.{k}" for k in ("fx", "fy", "tau")]
    return [f"{sensor.name}.p{j + 1}" for j in range(sensor.taxels)]


def contact_forces(
    body_a: np.ndarray, body_b: np.ndarray, normals: np.ndarray, impulses: np.ndarray, h: float
) -> np.ndarray:
    """World force ``(K, 2)`` of each contact on its ``body_a`` over a step of ``h`` s:
    ``(c_n n + c_t t) / h`` with ``t = (-n_y, n_x)`` (``body_b`` receives the negative).

    >>> contact_forces(np.array([0]), np.array([-1]), np.array([[0.0, 1.0]]),
    ...                np.array([[0.02, 0.01]]), 0.01).tolist()
    [[-1.0, 2.0]]
    """
    tangents = np.column_stack([-normals[:, 1], normals[:, 0]])
    return np.asarray((impulses[:, :1] * normals + impulses[:, 1:2] * tangents) / h)


class SensorLog:
    """The readings of a run's sensors, recorded step by step (both engines call
    :meth:`record`; the robot loop reads :meth:`latest` for its controllers).

    ``sensors`` with, per sensor, the contact-numbering indices of its target's elements
    ``elements`` (a body's index, or a link's collision elements ``B + e``) and where its pose
    comes from, ``sources``: ``("body", i)`` or ``("link", arm, link)``.
    """

    def __init__(
        self,
        sensors: Sequence[Sensor],
        elements: Sequence[np.ndarray],
        sources: Sequence[tuple[Any, ...]],
        steps: int,
        timestep: float,
    ) -> None:
        self.sensors = tuple(sensors)
        self.elements = [np.asarray(e, dtype=int) for e in elements]
        self.sources = list(sources)
        self.h = timestep
        self.values = [np.zeros((steps, s.width)) for s in self.sensors]
        self.rngs = [np.random.default_rng(s.seed) for s in self.sensors]
        self.done = 0

    def record(
        self,
        i: int,
        body_a: np.ndarray,
        body_b: np.ndarray,
        points: np.ndarray,
        normals: np.ndarray,
        impulses: np.ndarray,
        body_poses: np.ndarray,
        link_poses: Sequence[np.ndarray] = (),
    ) -> None:
        """Step ``i``'s readings from its contacts (``body_a, body_b (K,)``, ``points,
        normals (K, 2)``, ``impulses (K, 2)``) and the start-of-step poses of the bodies
        ``(B, 3)`` and of each arm's links ``(n_r, 3)``, noise included."""
        if not self.sensors:
            return
        force_a = contact_forces(body_a, body_b, normals, impulses, self.h)
        normal = impulses[:, 0] / self.h
        for s, sensor in enumerate(self.sensors):
            on_a = np.isin(body_a, self.elements[s])
            on_b = np.isin(body_b, self.elements[s])
            mine = on_a | on_b
            forces = np.where(on_a[:, None], force_a, -force_a)[mine]
            src = self.sources[s]
            pose = body_poses[src[1]] if src[0] == "body" else link_poses[src[1]][src[2]]
            self.store(i, s, sensor.read(forces, normal[mine], points[mine], np.asarray(pose)))

    def store(self, i: int, s: int, clean: np.ndarray) -> None:
        """Sensor ``s``'s noiseless reading ``clean`` of step ``i``, plus its noise (steps in
        order: the noise of each sensor is drawn step after step)."""
        sensor = self.sensors[s]
        noisy = clean + sensor.sigma * self.rngs[s].normal(size=sensor.width)
        self.values[s][i] = np.where(sensor.sigma > 0, noisy, clean)
        self.done = max(self.done, i + 1)

    def latest(self) -> dict[str, np.ndarray]:
        """The last recorded readings by sensor name (empty before the first step)."""
        if not self.done:
            return {}
        return {s.name: v[self.done - 1].copy() for s, v in zip(self.sensors, self.values,
                                                                 strict=True)}  # fmt: skip

    def readings(self) -> dict[str, np.ndarray]:
        """All readings by sensor name: ``(steps, 3)`` or ``(steps, taxels)``."""
        return {s.name: v for s, v in zip(self.sensors, self.values, strict=True)}


def bind_sensors(
    sensors: Sequence[Sensor],
    bodies: Sequence[str],
    links: Sequence[tuple[str, int, int]] = (),
    steps: int = 0,
    timestep: float = 1.0,
    where: str = "scene",
) -> SensorLog:
    """A :class:`SensorLog` for ``sensors`` on a scene with ``bodies`` (names) and link
    elements ``links`` (``(element name, arm index, link index)`` per element, in contact
    numbering after the bodies); an unknown target or a repeated name is an InputError."""
    elements: list[np.ndarray] = []
    sources: list[tuple[Any, ...]] = []
    names = [s.name for s in sensors]
    for sensor in sensors:
        if not all(hasattr(sensor, a) for a in ("name", "target", "read", "sigma", "width")):
            raise InputError("sensors", sensor, "each must be a sensor", where)
        if names.count(sensor.name) > 1:
            raise InputError("name", sensor.name, "sensor names must be unique", where)
        if sensor.target in bodies:
            i = list(bodies).index(sensor.target)
            elements.append(np.array([i]))
            sources.append(("body", i))
            continue
        mine = [k for k, (name, _, _) in enumerate(links) if name == sensor.target]
        if not mine:
            known = list(bodies) + sorted({name for name, _, _ in links})
            raise InputError(
                "target",
                sensor.target,
                f"must be a body or link of the scene ({', '.join(known)})",
                f"{where}: sensor '{sensor.name}'",
            )
        elements.append(len(bodies) + np.array(mine))
        sources.append(("link", links[mine[0]][1], links[mine[0]][2]))
    return SensorLog(sensors, elements, sources, steps, timestep)


def scene_sensor_log(scene: Any, steps: int) -> SensorLog:
    """:func:`bind_sensors` for a :class:`~.simulate.Scene` (its bodies, then its arms'
    link elements in the order of :func:`~.robot_contacts.link_geometry`)."""
    if not scene.sensors:
        return SensorLog((), (), (), steps, scene.timestep)
    arms = [r.arm for r in scene.robots]
    geometry = link_geometry(arms)
    links = [
        (f"{arms[int(r)].name}.link{int(i)}", int(r), int(i))
        for r, i in zip(geometry.robot, geometry.link, strict=True)
    ]
    return bind_sensors(scene.sensors, scene.names, links, steps, scene.timestep)


def check_sensor_targets(scene: Any) -> None:
    """Refuse sensors whose target is not in ``scene`` (InputError naming the sensor)."""
    scene_sensor_log(scene, 0)


def sensor_summary(sensors: Sequence[Sensor], readings: Mapping[str, np.ndarray]
                   ) -> dict[str, dict[str, Any]]:  # fmt: skip
    """Per sensor name: ``type``, ``target``, ``columns`` (of ``--csv``) and the ``final``,
    ``mean``, ``min`` and ``max`` of each value over the run (JSON-able; the ``sensors`` entry
    of ``simulate --json``; ``null`` statistics for a run of no steps)."""
    out: dict[str, dict[str, Any]] = {}
    for sensor in sensors:
        v = readings[sensor.name]
        some = len(v) > 0
        entry: dict[str, Any] = {"type": sensor.kind.value, "target": sensor.target}
        if isinstance(sensor, ForceTorqueSensor):
            entry["frame"] = sensor.frame.value
        entry["columns"] = sensor_columns(sensor)
        stats = {"final": v[-1:], "mean": v.mean(axis=0, keepdims=True),
                 "min": v.min(axis=0, initial=np.inf, keepdims=True),
                 "max": v.max(axis=0, initial=-np.inf, keepdims=True)}  # fmt: skip
        for key, value in stats.items():
            entry[key] = value[0].tolist() if some else None
        out[sensor.name] = entry
    return out
