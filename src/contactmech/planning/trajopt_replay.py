"""Replaying a planned push in the Stewart–Trinkle simulator
(:func:`contactmech.dynamics.simulate`).

:func:`push_replay_scene` turns the plan of :class:`~contactmech.planning.PushBoxProblem` into a
:class:`~contactmech.dynamics.Scene`: the box (its size, mass and ``mu``) at rest on a static
floor with the same ``mu`` (so the pair sees exactly ``mu``), the finger a frictionless
kinematic circle (:mod:`contactmech.dynamics.kinematic`) whose path is the planned finger
pose at every knot. The finger moves at the box's mid-height, ``a/2 - r`` above the floor,
and kinematic bodies never touch static geometry, so its table interaction is the plan's:
none. :func:`replay_push` simulates it over the plan's horizon.

With the simulator's step equal to the plan's interval ``h`` the replay solves, step by step,
the same discrete equations as the plan (both are Stewart–Trinkle steps with implicit
velocities; the box's two floor corners carry the weight between them and, pushed through its
centre line, it does not turn), so the box ends where the plan put it up to the solvers'
tolerances. A finer step integrates the box's slide after release more accurately than the
plan did and ends about ``v h / 2`` (``v`` the release speed) further on.
"""

from __future__ import annotations

import numpy as np

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import Scene, Trajectory, simulate
from contactmech.errors import InputError
from contactmech.planning.trajopt import PushBoxProblem, TrajoptResult
from contactmech.validation import positive_float

__all__ = ["push_replay_scene", "replay_push"]


def push_replay_scene(
    problem: PushBoxProblem, result: TrajoptResult, timestep: float | None = None
) -> Scene:
    """The scene that replays ``result`` (a solved ``problem``); ``timestep`` defaults to
    the plan's interval ``h``."""
    if result.problem != PushBoxProblem.name:
        raise InputError("result", result.problem, "must be a push_box plan", "replay")
    if not result.success:
        raise InputError("result", result.status.value, "has no solved plan to replay", "replay")
    h = problem.h if timestep is None else positive_float(timestep, "timestep", "replay")
    a, r = problem.box_size, problem.finger_radius
    box_pose = result.poses[0, 0]
    box = Body(
        "box",
        Shape.box(a, a),
        problem.box_mass,
        position=[float(box_pose[0]), a / 2],
        mu=problem.mu,
    )
    finger = result.poses[:, 1]
    path = np.column_stack([result.times, finger[:, 0], np.full(len(finger), a / 2), finger[:, 2]])
    pusher = Body("finger", Shape.circle(r), 1.0, mu=0.0, kinematic=True, path=path)
    floor = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=problem.mu)
    return Scene(
        (box, pusher),
        (floor,),
        timestep=h,
        duration=problem.duration,
        gravity=(0.0, -problem.gravity),
    )


def replay_push(
    problem: PushBoxProblem, result: TrajoptResult, timestep: float | None = None
) -> tuple[Scene, Trajectory]:
    """Simulate :func:`push_replay_scene`; returns the scene and its trajectory (bodies
    ``box``, ``finger``)."""
    scene = push_replay_scene(problem, result, timestep)
    return scene, simulate(scene, engine="reference")
