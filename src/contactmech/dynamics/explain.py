"""An account of a simulation as data: one step's contacts, modes and impulses; a run's
bounce apexes.

The rows are plain dicts (JSON-able); the text table is the CLI's job
(:func:`contactmech.cli.simulate.format_explanation`).

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> from contactmech.dynamics.simulate import Scene
>>> ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
>>> box = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.05], velocity=[1, 0])
>>> rows = explain_step(Scene((box,), (ground,), timestep=0.01))
>>> [(r["a"], r["b"], r["mode"], round(r["normal_impulse"], 5)) for r in rows]
[('box', 'static 0', 'sliding', 0.03679), ('box', 'static 0', 'sliding', 0.06131)]

The impulses add up to ``m g h = 0.0981`` N s; sliding friction at the base loads the front
corner more: ``c_2 - c_1 = (2 / w) (H / 2) mu m g h = 0.024525`` N s.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from contactmech.dynamics.robot_step import RobotStepResult, step_robots
from contactmech.dynamics.simulate import Scene
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.spatial_step import spatial_step
from contactmech.dynamics.stewart_trinkle import StepResult, step

__all__ = ["apex_heights", "explain_step"]


def explain_step(
    scene: Scene | SpatialScene,
    poses: np.ndarray | None = None,
    twists: np.ndarray | None = None,
    robots: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None,
    time: float = 0.0,
) -> list[dict[str, Any]]:
    """One row per contact of the step from ``poses, twists (B, 3)`` (default: the start),
    taken at ``time`` (s; where kinematic bodies read their paths).

    Each row: the two bodies (``a`` is pushed along ``normal``), ``point``, ``normal``,
    signed distance ``phi`` (m), pair ``mu`` and ``restitution``, ``mode`` and the impulses
    ``normal_impulse``, ``friction_impulse`` (N s, along ``t = (-n_y, n_x)``). In scenes
    with arms, ``robots`` gives each arm's ``(q, q_d, tau)`` (default: its start, zero
    torques) and links are named ``<arm>.link<i>``
    (:func:`~contactmech.dynamics.robot_step.step_robots`). A scene in space takes ``poses
    (B, 7)`` and ``twists (B, 6)`` and runs its own step
    (:func:`~contactmech.dynamics.spatial_step.spatial_step`, with the scene's friction
    model, no warm start); its ``friction_impulse`` is ``[f_1, f_2]`` along the tangents
    ``(t1, t2)`` of :func:`~contactmech.spatial.spatial_tangents` of the normal.
    """
    n = len(scene.bodies)
    q = np.array([b.pose for b in scene.bodies]) if poses is None else np.asarray(poses)
    v = np.array([b.twist for b in scene.bodies]) if twists is None else np.asarray(twists)
    names = list(scene.names)
    result: StepResult
    if isinstance(scene, SpatialScene):
        result = spatial_step(
            scene.bodies,
            scene.static,
            scene.settings,
            q.reshape(n, 7),
            v.reshape(n, 6),
            scene.friction_edges,
            time=time,
            friction=scene.friction_model,
        )
        return _rows(result, names)
    q, v = q.reshape(n, 3), v.reshape(n, 3)
    if scene.robots:
        arms = [r.arm for r in scene.robots]
        states = robots or [
            (np.asarray(a.q0), np.asarray(a.qd0), np.zeros(a.n_joints)) for a in arms
        ]
        result = step_robots(
            scene.bodies,
            scene.static,
            arms,
            scene.settings,
            q,
            v,
            [np.asarray(s[0], dtype=float) for s in states],
            [np.asarray(s[1], dtype=float) for s in states],
            [np.asarray(s[2], dtype=float) for s in states],
        )
        assert isinstance(result, RobotStepResult)
        names += [e.name for e in result.geometry.elements]
    else:
        result = step(scene.bodies, scene.static, scene.settings, q, v, time=time)
    return _rows(result, names)


def _rows(result: StepResult, names: Sequence[str]) -> list[dict[str, Any]]:
    """The rows of :func:`explain_step` from a step's result."""
    c = result.contacts
    rows = []
    for k in range(len(c)):
        b = int(c.body_b[k])
        rows.append(
            {
                "a": names[int(c.body_a[k])],
                "b": names[b] if b >= 0 else f"static {int(c.static[k])}",
                "point": c.point[k].tolist(),
                "normal": c.normal[k].tolist(),
                "phi": float(c.phi[k]),
                "mu": float(c.mu[k]),
                "restitution": float(c.restitution[k]),
                "mode": result.modes[k].value,
                "normal_impulse": float(result.impulses[k, 0]),
                "friction_impulse": float(result.impulses[k, 1])
                if result.impulses.shape[1] == 2
                else result.impulses[k, 1:].tolist(),
            }
        )
    return rows


def apex_heights(y: np.ndarray) -> np.ndarray:
    """Heights of the local maxima of a sampled height ``y`` ``(T,)``: the apexes of a
    bouncing body's path, each ``e^2`` times the one before for a ball of restitution ``e``
    (notes §2.4.2, the restitution form of the normal complementarity; the bounce test of
    tests/dynamics/test_validation.py).

    A sample is an apex when it is above the one before and not below the one after; the
    end points never are.

    >>> apex_heights(np.array([3.0, 1.0, 2.0, 1.0, 1.5, 1.0])).tolist()
    [2.0, 1.5]
    """
    inner = (y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])
    return y[1:-1][inner]
