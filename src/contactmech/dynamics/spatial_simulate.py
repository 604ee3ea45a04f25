"""Scenes in space and their simulation loop: the planar loop's bookkeeping, spatial states.

A :class:`SpatialScene` holds spatial bodies, static planes, the step settings (gravity
``(3,)``) and the friction pyramid's edge count; :func:`simulate_spatial` (also reached through
:func:`contactmech.dynamics.simulate.simulate`) runs :func:`~.spatial_step.spatial_step` and
returns the planar :class:`~.simulate.Trajectory` with ``poses (T, B, 7)`` (position and
quaternion ``w, x, y, z``) and ``twists (T, B, 6)`` (velocity and angular velocity, world
frame). The counters, messages and step cap are the planar loop's (:class:`~.simulate.StepLog`,
:func:`~.simulate.step_count`).

Energy: ``E = sum_i (m_i |v_i|^2 + omega_i^T I_i omega_i) / 2 - m_i g . x_i`` with the world
inertia ``I_i = R I_body R^T``.

>>> from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
>>> ball = SpatialBody("ball", SpatialShape.sphere(0.05), 1.0, position=[0, 0, 0.05])
>>> scene = SpatialScene((ball,), (SpatialStatic.plane(),), timestep=0.01, duration=0.1)
>>> traj = simulate_spatial(scene)
>>> traj.poses.shape, traj.lcp_failures, round(float(traj.poses[-1, 0, 2]), 12)
((11, 1, 7), 0, 0.05)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from contactmech.cone_models import ContactModel
from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.settings import SceneSettings, StepSettings
from contactmech.dynamics.simulate import (
    MAX_STEPS,
    StepLog,
    Trajectory,
    run_steps,
    run_trajectory,
    step_count,
)
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialStatic
from contactmech.dynamics.spatial_kernels import pack_spatial
from contactmech.dynamics.spatial_step import (
    DEFAULT_FRICTION_EDGES,
    FrictionModel,
    SpatialState,
    detect,
    detect_packed,
    spatial_step,
)
from contactmech.dynamics.stewart_trinkle import IslandKey, StepResult
from contactmech.errors import InputError
from contactmech.friction import check_edges
from contactmech.validation import nonnegative_float

__all__ = ["SpatialScene", "simulate_spatial", "spatial_energy"]


@dataclass(frozen=True, eq=False, init=False)
class SpatialScene(SceneSettings):
    """A scene in space: ``bodies``, ``static`` planes, ``duration`` (s), ``settings``,
    ``friction_edges`` (the pyramid's ``d``, at least 3) and ``friction_model`` (a
    :class:`~.spatial_step.FrictionModel`: ``pyramid`` or the exact ``cone``).

    Built as ``SpatialScene(bodies, static, timestep=..., duration=..., gravity=(0, 0,
    -9.81), friction_edges=8, friction_model="pyramid", **settings)`` (the other keywords of
    :class:`~.settings.StepSettings`)."""

    bodies: tuple[SpatialBody, ...]
    static: tuple[SpatialStatic, ...]
    duration: float
    settings: StepSettings
    friction_edges: int = DEFAULT_FRICTION_EDGES
    friction_model: FrictionModel = FrictionModel.PYRAMID
    robots: tuple[Any, ...] = field(default=())

    def __init__(
        self,
        bodies: Sequence[SpatialBody],
        static: Sequence[SpatialStatic] = (),
        *,
        timestep: float = 0.001,
        duration: float = 1.0,
        gravity: Sequence[float] = (0.0, 0.0, -STANDARD_GRAVITY),
        friction_edges: int = DEFAULT_FRICTION_EDGES,
        friction_model: FrictionModel | str = FrictionModel.PYRAMID,
        **settings: Any,
    ) -> None:
        set_ = object.__setattr__
        if len(np.ravel(gravity)) != 3:
            raise InputError("gravity", list(np.ravel(gravity)), "must have 3 entries", "scene")
        set_(self, "bodies", tuple(bodies))
        set_(self, "static", tuple(static))
        set_(self, "duration", nonnegative_float(duration, "duration", "scene"))
        set_(self, "settings", StepSettings(timestep, tuple(gravity), **settings))
        check_edges(friction_edges, (ContactModel.HARD,), 3, "scene: friction")
        set_(self, "friction_edges", int(friction_edges))
        try:
            set_(self, "friction_model", FrictionModel(friction_model))
        except ValueError:
            kinds = ", ".join(m.value for m in FrictionModel)
            raise InputError(
                "model", friction_model, f"must be one of {kinds}", "scene: friction"
            ) from None
        set_(self, "robots", ())
        names = [b.name for b in self.bodies]
        for name in names:
            if names.count(name) > 1:
                raise InputError("name", name, "body names must be unique", "scene")

    @property
    def dimension(self) -> int:
        """3."""
        return 3

    def replaced(
        self, bodies: Sequence[Any], duration: float, settings: StepSettings
    ) -> SpatialScene:
        """This scene with other ``bodies``, ``duration`` and ``settings`` (its static
        geometry and friction model kept; validated as a new scene)."""
        rest = {
            f.name: getattr(settings, f.name)
            for f in fields(settings)
            if f.init and f.name not in ("timestep", "gravity")
        }
        return SpatialScene(
            bodies,
            self.static,
            timestep=settings.timestep,
            duration=duration,
            gravity=settings.gravity,
            friction_edges=self.friction_edges,
            friction_model=self.friction_model,
            **rest,
        )


def spatial_energy(
    bodies: Sequence[SpatialBody], gravity: Any, poses: np.ndarray, twists: np.ndarray
) -> np.ndarray:
    """Kinetic plus gravitational energy of states ``poses (T, B, 7)``, ``twists (T, B, 6)``
    -> ``(T,)`` (module docstring)."""
    g = np.asarray(gravity, dtype=float)
    out = np.zeros(poses.shape[0])
    for i, b in enumerate(bodies):
        if b.kinematic:  # prescribed from outside: no energy of the system's
            continue
        w_body = np.einsum("tji,tj->ti", _rotations(poses[:, i, 3:]), twists[:, i, 3:])
        v = twists[:, i, :3]
        spin = np.einsum("ti,ij,tj->t", w_body, b.inertia, w_body)
        out += 0.5 * (b.mass * np.einsum("ti,ti->t", v, v) + spin) - b.mass * poses[:, i, :3] @ g
    return out


def _rotations(q: np.ndarray) -> np.ndarray:
    """``R (T, 3, 3)`` of quaternions ``q (T, 4)`` (:func:`~contactmech.spatial.
    quaternion_to_matrix`, normalised first)."""
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def simulate_spatial(
    scene: SpatialScene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
    compiled: bool = False,
) -> Trajectory:
    """Run ``scene`` for ``duration`` (default ``scene.duration``) seconds (module docstring).

    ``on_step(i)`` is called after each step; more than ``max_steps`` steps are refused
    before the run starts. ``compiled``: run the compiled stages of :mod:`.spatial_kernels`
    (the same trajectory to rounding), else the readable step."""
    n_steps = step_count(scene, duration, max_steps)
    n_bodies = len(scene.bodies)
    poses = np.zeros((n_steps + 1, n_bodies, 7))
    twists = np.zeros((n_steps + 1, n_bodies, 6))
    poses[0] = [b.pose for b in scene.bodies]
    twists[0] = [b.twist for b in scene.bodies]
    log = StepLog(scene.timestep)
    pack = pack_spatial(scene.bodies, scene.static) if compiled else None

    def advance(
        i: int, pose: np.ndarray, twist: np.ndarray, bases: Mapping[IslandKey, np.ndarray]
    ) -> StepResult:
        return spatial_step(
            scene.bodies,
            scene.static,
            scene.settings,
            pose,
            twist,
            scene.friction_edges,
            bases,
            i * scene.timestep,
            scene.friction_model,
            pack,
        )

    run = run_steps(scene, advance, poses, twists, log, on_step)
    args = (poses[-1], np.zeros(n_bodies), scene.contact_distance)
    if pack is None:
        state = SpatialState.at(scene.bodies, poses[-1])
        final = detect(scene.bodies, scene.static, state, *args)
    else:
        state = SpatialState.packed(pack, poses[-1])
        final = detect_packed(pack, scene.bodies, scene.static, state, *args)
    energies = spatial_energy(scene.bodies, scene.gravity, poses, twists)
    return run_trajectory(scene, poses, twists, run, final, energies, log)
