"""What a finished run is checked for besides its LCPs: divergence, deep penetration, a
kinematic body off its path.

A simulation whose every LCP was solved can still have failed to do what was asked: the
state ran away, an arm was driven through what it touches, or a prescribed body could not
follow its prescription. :func:`run_verdicts` reads a finished
:class:`~contactmech.dynamics.simulate.Trajectory` and returns the verdicts that make its
``status`` (:class:`~contactmech.dynamics.stewart_trinkle.StepStatus`) a failure; each
criterion is relative to the scene's own scales, so it does not depend on the units:

``DIVERGED``
    A state is not finite, or some rotation exceeds half a turn in one step
    (``max |ω| h > π`` for a body, ``max |q_d| h > π`` for a joint): the time step cannot
    represent the motion, so the run has left what it models (a PD loop past its discrete
    stability bound gives ``q_d h`` of thousands of radians; :mod:`contactmech.control.
    stability`).
``PENETRATED``
    In a scene with arms, a contact penetrated at least :data:`PENETRATION_FRACTION` of the
    thinnest link's radius (``width / 2``): the arm went that deep into what it touches (a
    target out of reach without torque limits), so the contact forces are not a rigid
    contact's. The CLI warns; ``--strict`` fails.
``OFF_PATH``
    A kinematic body with a ``path`` ended a step farther than :data:`PATH_FRACTION` of its
    radius from the path's pose (a failed LCP stops it: the step's fallback), so the
    prescribed motion was not carried out.

>>> from contactmech.dynamics.bodies import Body, Shape
>>> from contactmech.dynamics.simulate import Scene, simulate
>>> ball = Body("ball", Shape.circle(0.1), mass=1.0, position=[0.0, 1.0])
>>> traj = simulate(Scene((ball,), timestep=0.01, duration=0.1))
>>> run_verdicts(Scene((ball,), timestep=0.01), traj)
()
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from contactmech.dynamics.kinematic import path_pose
from contactmech.dynamics.stewart_trinkle import StepStatus

if TYPE_CHECKING:
    from contactmech.dynamics.simulate import Scene, Trajectory

__all__ = ["PATH_FRACTION", "PENETRATION_FRACTION", "run_verdicts"]

#: Penetration, as a fraction of the thinnest link's radius, that fails a run with arms.
PENETRATION_FRACTION = 0.5
#: Distance from its path, as a fraction of the body's radius, that fails a kinematic body.
PATH_FRACTION = 0.01


def run_verdicts(scene: Scene, traj: Trajectory) -> tuple[tuple[StepStatus, str], ...]:
    """The failed checks of a finished run (module docstring), each ``(status, message)``;
    ``()`` when every check passed."""
    return (*_diverged(scene, traj), *_penetrated(scene, traj), *_off_path(scene, traj))


def _diverged(scene: Scene, traj: Trajectory) -> list[tuple[StepStatus, str]]:
    h = scene.timestep
    states = [("bodies", traj.poses), ("bodies", traj.twists)]
    states += [(f"arm '{name}'", r.q) for name, r in traj.robots.items()]
    states += [(f"arm '{name}'", r.qd) for name, r in traj.robots.items()]
    for what, x in states:
        if not np.all(np.isfinite(x)):
            return [(StepStatus.DIVERGED, f"diverged: the state of {what} is not finite")]
    spins = [
        (name, float(np.abs(traj.twists[:, i, 2]).max(initial=0.0)))
        for i, name in enumerate(traj.names)
    ]
    spins += [
        (f"arm '{name}'", float(np.abs(r.qd).max(initial=0.0))) for name, r in traj.robots.items()
    ]
    for what, rate in spins:
        if rate * h > math.pi:
            return [
                (
                    StepStatus.DIVERGED,
                    f"diverged: {what} turned {rate * h:.3g} rad in one step of {h:g} s "
                    "(more than half a turn: the step cannot represent it)",
                )
            ]
    return []


def _penetrated(scene: Scene, traj: Trajectory) -> list[tuple[StepStatus, str]]:
    if not scene.robots:
        return []
    radius = min(link.width / 2.0 for r in scene.robots for link in r.arm.links)
    depth = traj.max_penetration
    if depth < PENETRATION_FRACTION * radius:
        return []
    return [
        (
            StepStatus.PENETRATED,
            f"a contact penetrated {depth:.3g} m, {depth / radius:.2g} times the thinnest link's "
            f"radius {radius:g} m: the arm was driven through what it touches",
        )
    ]


def _off_path(scene: Scene, traj: Trajectory) -> list[tuple[StepStatus, str]]:
    out = []
    for i, body in enumerate(scene.bodies):
        if not body.kinematic or body.path is None:
            continue
        planned = np.array([path_pose(body.path, float(t))[:2] for t in traj.times])
        off = np.hypot(*(traj.poses[:, i, :2] - planned).T)
        worst = int(np.argmax(off))
        if off[worst] > PATH_FRACTION * body.shape.radius:
            out.append(
                (
                    StepStatus.OFF_PATH,
                    f"kinematic body '{body.name}' could not follow its path: "
                    f"{off[worst]:.3g} m off it at t = {traj.times[worst]:.6g} s",
                )
            )
    return out
