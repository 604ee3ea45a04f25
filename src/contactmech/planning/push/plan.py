"""Push planning (Hogan and Rodriguez, WAFR 2016): sticking pushes that take a slider from a start
to a goal pose.

The method is a search over motion-cone primitives (Lynch & Mason 1996, *Stable pushing:
mechanics, controllability, and planning*, IJRR 15(6): a best-first search over a finite set
of sticking pushes on the slider's faces, the slider behaving as a car of bounded
curvature), closed by exact Dubins-like connections (Dubins 1957), in the manner of a
hybrid A* (Dolgov, Thrun, Montemerlo & Diebel 2008). Differential flatness (Zhou, Hou &
Mason, *Pushing revisited*, IJRR 2019) is the other road; it was not taken
because its flat outputs belong to the ellipsoidal surface, whereas constant sticking
pushes give exact arcs under any limit surface, so a plan replays in the exact-surface
simulator to rounding.

1. primitives (:mod:`~contactmech.planning.push.primitives`): on each allowed face a
   straight push and two turns, each a sticking push of constant pusher velocity whose
   force lies inside the friction cone, so the pusher velocity lies inside the motion cone
   and the slider moves on an exact arc;
2. from each pose the search pops (:mod:`~contactmech.planning.push.search`), try every
   turn–straight–turn connection to the goal (:func:`~contactmech.planning.push.connect.connect`,
   closed form, cheapest first) and take the first whose swept footprint keeps
   ``clearance`` from the obstacles (:mod:`~contactmech.planning.obstacles`);
3. otherwise expand the pose with every primitive held for the time the pusher needs to
   travel ``step``, keeping one pose per cell of a grid (``step / 2``, 15°), in the order of
   a weighted A* (cost so far plus twice the distance to the goal); a path found is then
   shortened greedily: from each of its poses, the farthest later one that a cheaper
   collision-free connection reaches;
4. replay the plan in the push simulator (:func:`contactmech.pushing.simulate_push`)
   (:func:`~contactmech.pushing.simulate_push`) with the *exact* limit surface, each push
   with its pusher velocity fixed in the slider frame, chained from the replayed pose; the
   plan has reached the goal when the replayed end pose is within ``tolerance`` (5 mm, 3°).

The plan is computed in the start's frame and mapped back, so moving the start, the goal and
the obstacles by one rigid motion moves the plan with them. Costs are the pusher's path
length (m) plus ``switch_cost`` per change of face. Planning uses the limit surface of
``model`` (exact by default, the one the replay uses: then a plan replays to rounding).

A plan is sampled on intervals of at most ``dt``, each inside one push: ``states`` ``(T, 4)``
rows ``(x, y, θ, p_y)``, ``p_y`` the contact offset along the pushed face (row ``i`` holds the
offset of interval ``i``, the last row the last push's), ``inputs`` ``(T − 1, 2)`` the pusher
velocity ``(v_n, v_t)`` in the contact frame of the face (slider frame), ``faces`` the face of
each interval. Between pushes the pusher moves to the next face without touching the slider
(quasi-statically the slider stays put), which takes no time in the plan.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from contactmech.errors import InputError
from contactmech.planning.obstacles import (
    Obstacle,
    as_obstacles,
    transform_obstacle,
)
from contactmech.planning.push.connect import Segment, end_pose, se2_poses
from contactmech.planning.push.primitives import (
    FACE_NAMES,
    push_primitives,
    slider_faces,
)
from contactmech.planning.push.search import Sweeper, search, shortcut
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.report import PushSetup
from contactmech.pushing.trajectory import PusherFrame, simulate_push
from contactmech.result import SolverResult, TextEnum, TextStatus
from contactmech.validation import positive_float, positive_int, vector

__all__ = [
    "PlanMethod",
    "PushPlan",
    "PushPlanProblem",
    "PushPlanStatus",
    "plan_push",
    "plan_pushes",
]

#: Default goal tolerance of the replay: 5 mm and 3°.
GOAL_TOLERANCE = (0.005, math.radians(3.0))
DEFAULT_SPEED = 0.05
#: Most sampling intervals a plan may have (each is also a step of the replay).
MAX_SAMPLES = 100_000


class PushPlanStatus(TextStatus):
    """How planning ended; only ``SOLVED`` is a plan that replays to the goal."""

    SOLVED = "solved"
    START_IN_COLLISION = "start_in_collision"
    GOAL_IN_COLLISION = "goal_in_collision"
    NOT_FOUND = "not_found"
    REPLAY_MISSED = "replay_missed"


class PlanMethod(TextEnum):
    """The planner: a search over motion-cone primitives with Dubins-like connections."""

    MOTION_CONE_SEARCH = "motion_cone_search"


@dataclass(frozen=True, kw_only=True)
class PushPlan(SolverResult):
    """A push plan and its replay (module docstring for the arrays).

    ``segments``: the pushes (:class:`~contactmech.planning.push.connect.Segment`, in the
    world: each primitive's geometry is in the slider frame); ``reached``: the replayed end
    pose is within ``goal_tolerance``; ``final_error``: its ``(position m, angle rad)`` error;
    ``replayed``: the replayed end pose ``(3,)``; ``replay_poses``: the replayed poses at
    ``times`` ``(T, 3)``; ``plan_error``: the plan's own end-pose error; ``cost``: pusher path
    length plus switch costs (m); ``iterations``: search expansions; ``residual`` is the
    replayed position error, ``tolerance`` the position tolerance.
    """

    status: PushPlanStatus
    message: str
    times: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    faces: tuple[str, ...]
    segments: tuple[Segment, ...]
    start: np.ndarray
    goal: np.ndarray
    reached: bool
    final_error: tuple[float, float]
    replayed: np.ndarray
    replay_poses: np.ndarray
    plan_error: tuple[float, float]
    goal_tolerance: tuple[float, float]
    cost: float
    solve_time: float
    iterations: int
    method: PlanMethod = PlanMethod.MOTION_CONE_SEARCH

    @property
    def residual(self) -> float:
        """The replayed end position's distance from the goal (m)."""
        return self.final_error[0]

    @property
    def tolerance(self) -> float:
        """The position tolerance of the goal (m)."""
        return self.goal_tolerance[0]

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``contactmech plan-push --json``."""
        return {
            "success": self.success,
            "status": self.status.value,
            "message": self.message,
            "method": self.method.value,
            "start": self.start.tolist(),
            "goal": self.goal.tolist(),
            "times": self.times.tolist(),
            "states": self.states.tolist(),
            "inputs": self.inputs.tolist(),
            "faces": list(self.faces),
            "segments": [
                {
                    "face": s.primitive.face.name,
                    "kind": s.primitive.kind,
                    "offset": s.primitive.offset,
                    "input": s.primitive.face.contact_frame(s.primitive.velocity).tolist(),
                    "duration": s.duration,
                }
                for s in self.segments
            ],
            "reached": self.reached,
            "final_error": list(self.final_error),
            "replayed": self.replayed.tolist(),
            "plan_error": list(self.plan_error),
            "cost": self.cost,
            "solve_time": self.solve_time,
            "iterations": self.iterations,
        }


def _compose(q0: np.ndarray, rel: np.ndarray) -> np.ndarray:
    """``q0 ∘ rel`` for poses ``(3,)`` or ``(N, 3)``."""
    rel = np.atleast_2d(rel)
    c, s = math.cos(float(q0[2])), math.sin(float(q0[2]))
    x = q0[0] + c * rel[:, 0] - s * rel[:, 1]
    y = q0[1] + s * rel[:, 0] + c * rel[:, 1]
    return np.column_stack([x, y, q0[2] + rel[:, 2]])


def _relative(q0: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``q0⁻¹ ∘ q`` ``(3,)``."""
    c, s = math.cos(float(q0[2])), math.sin(float(q0[2]))
    dx, dy = q[0] - q0[0], q[1] - q0[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, q[2] - q0[2]])


def _pose_error(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    return float(np.hypot(*(a[:2] - b[:2]))), abs(math.remainder(float(a[2] - b[2]), 2 * math.pi))


def _sample(
    start: np.ndarray, segments: Sequence[Segment], dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...], list[int]]:
    """Times, states, inputs, faces of a plan (module docstring) and intervals per push."""
    times, rows, inputs, faces, counts = [0.0], [], [], [], []
    q, t0 = start.copy(), 0.0
    rows.append(np.append(q, segments[0].primitive.offset if segments else 0.0))
    for seg in segments:
        prim = seg.primitive
        n = max(1, math.ceil(seg.duration / dt - 1e-9))
        counts.append(n)
        local = np.linspace(0.0, seg.duration, n + 1)
        poses = se2_poses(q, prim.twist, local)
        rows[-1][3] = prim.offset
        for k in range(1, n + 1):
            rows.append(np.append(poses[k], prim.offset))
            times.append(t0 + float(local[k]))
            inputs.append(prim.face.contact_frame(prim.velocity))
            faces.append(prim.face.name)
        q, t0 = poses[-1], t0 + seg.duration
    return (
        np.array(times),
        np.array(rows),
        np.array(inputs).reshape(-1, 2),
        tuple(faces),
        counts,
    )


def _replay(
    setup: PushSetup, start: np.ndarray, segments: Sequence[Segment], counts: Sequence[int]
) -> tuple[np.ndarray, str]:
    """The plan in the push simulator with the exact surface: poses ``(T, 3)``, a problem."""
    ls = setup.limit_surface.with_model(LimitSurfaceModel.EXACT)
    poses, q = [start.copy()], start.copy()
    for i, (seg, n) in enumerate(zip(segments, counts)):
        prim = seg.primitive
        tr = simulate_push(
            ls,
            setup.slider,
            [prim.point],
            setup.mu,
            prim.velocity,
            seg.duration,
            seg.duration / n,
            PusherFrame.SLIDER,
            pose0=q,
        )
        if not tr.success or len(tr.poses) != n + 1 or any(m != "sticking" for m in tr.modes):
            modes = sorted(set(tr.modes))
            return np.array(poses), f"push {i} did not stick in the replay ({tr.message}, {modes})"
        poses.extend(tr.poses[1:])
        q = tr.poses[-1].copy()
    return np.array(poses), ""


def _faces_arg(faces: Any, available: Sequence[str]) -> tuple[str, ...]:
    if faces is None:
        return tuple(available)
    names = (faces,) if isinstance(faces, str) else tuple(faces)
    if not names:
        raise InputError("faces", faces, "must name at least one face")
    for name in names:
        if name not in FACE_NAMES:
            raise InputError("faces", name, f"must be one of {', '.join(FACE_NAMES)}")
        if name not in available:
            raise InputError("faces", name, "the slider has no such face (edge facing that way)")
    return tuple(dict.fromkeys(names))


def plan_push(
    setup: PushSetup,
    start: Any,
    goal: Any,
    *,
    faces: Sequence[str] | str | None = None,
    obstacles: Sequence[Obstacle] = (),
    speed: float | None = None,
    dt: float | None = None,
    step: float | None = None,
    switch_cost: float | None = None,
    clearance: float | None = None,
    tolerance: tuple[float, float] = GOAL_TOLERANCE,
    model: LimitSurfaceModel | str = LimitSurfaceModel.EXACT,
    turn_fraction: float = 0.8,
    max_iterations: int = 400,
) -> PushPlan:
    """Plan sticking pushes from ``start`` to ``goal`` (poses ``(3,)``, world) and replay them.

    ``setup``: the slider (a polygon), its limit surface and the pusher's ``mu`` (its
    contacts and velocity are not used; ``speed`` defaults to the norm of its velocity, else
    0.05 m/s). Keywords:

    * ``faces``: the faces the pusher may use (default every named face; one name keeps the
      plan on that face);
    * ``obstacles``: discs and polygons the footprint must keep ``clearance`` (m, default
      1 % of the slider's size) from;
    * ``dt``: the longest sampling interval (default ``setup.timestep``);
    * ``step``: pusher travel of a search primitive (default the slider's size);
    * ``switch_cost``: cost of a change of face (m, default half the slider's size);
    * ``tolerance``: the replay's goal tolerance (m, rad);
    * ``model``: the limit surface planned with (the replay uses the exact one);
    * ``turn_fraction``: where the turning contacts sit
      (:func:`~contactmech.planning.push.primitives.push_primitives`);
    * ``max_iterations``: search expansions before giving up (status ``not_found``).

    See the module docstring.

    >>> from contactmech.contact import Contact
    >>> from contactmech.pushing import box_support, limit_surface
    >>> box = box_support(0.09, 0.09)
    >>> setup = PushSetup(box, limit_surface(box, 0.35, 10.33),
    ...                   (Contact([-0.045, 0.0], [1.0, 0.0], mu=0.3),), velocity=[0.05, 0.0])
    >>> plan = plan_push(setup, [0, 0, 0], [0.2, 0, 0], dt=0.5)
    >>> plan.status.value, plan.faces, plan.reached, plan.final_error[0] < 1e-9
    ('solved', ('left', 'left', 'left', 'left', 'left', 'left', 'left', 'left'), True, True)
    """
    t_start = time.perf_counter()
    q0, qg = vector(start, "start", 3), vector(goal, "goal", 3)
    shape = setup.slider
    available = slider_faces(shape)
    names = _faces_arg(faces, tuple(available))
    obs = as_obstacles(obstacles)
    if speed is None:
        speed = float(np.hypot(*setup.velocity)) if setup.velocity is not None else DEFAULT_SPEED
    speed = positive_float(speed, "speed")
    dt = positive_float(setup.timestep if dt is None else dt, "dt")
    step = positive_float(shape.size if step is None else step, "step")
    switch = 0.5 * shape.size if switch_cost is None else switch_cost
    switch = float(vector([switch], "switch_cost", 1)[0])
    if switch < 0:
        raise InputError("switch_cost", switch_cost, "must be >= 0")
    clearance = positive_float(0.01 * shape.size if clearance is None else clearance, "clearance")
    tol = vector(tolerance, "tolerance", 2)
    if np.any(tol <= 0):
        raise InputError("tolerance", tolerance, "must be two numbers > 0 (m, rad)")
    if not 0 < turn_fraction < 1:
        raise InputError("turn_fraction", turn_fraction, "must be in (0, 1)")
    max_iterations = positive_int(max_iterations, "max_iterations")
    ls = setup.limit_surface.with_model(LimitSurfaceModel(model))
    prims = push_primitives(ls, {n: available[n] for n in names}, setup.mu, speed, turn_fraction)
    # plan in the start's frame: rigid motions of the whole problem move the plan with it
    rot = np.array([[math.cos(q0[2]), math.sin(q0[2])], [-math.sin(q0[2]), math.cos(q0[2])]])
    local_obs = tuple(transform_obstacle(o, rot, -rot @ q0[:2]) for o in obs)
    goal_local = _relative(q0, qg)
    fastest = max((float(np.hypot(*p.twist[:2])) for p in prims), default=speed)
    distance = float(np.hypot(*goal_local[:2]))
    if distance / fastest / dt > MAX_SAMPLES:
        raise InputError(
            "goal",
            qg,
            f"is {distance:g} m away: a plan would take more than {MAX_SAMPLES} samples of "
            f"dt = {dt:g} s at {speed:g} m/s",
        )
    sweeper = Sweeper(shape.vertices, local_obs, clearance)
    segments: tuple[Segment, ...] | None = ()
    expansions = 0
    status, message = PushPlanStatus.SOLVED, ""
    if sweeper.poses_collide(np.zeros((1, 3))):
        status, message = PushPlanStatus.START_IN_COLLISION, "the slider starts on an obstacle"
    elif sweeper.poses_collide(goal_local[None, :]):
        status, message = PushPlanStatus.GOAL_IN_COLLISION, "the goal pose overlaps an obstacle"
    elif max(_pose_error(np.zeros(3), goal_local)) > 0:
        if not any(p.cor is None for p in prims):
            segments = None
            message = "no straight push on the allowed faces"
        else:
            segments, expansions = search(
                goal_local, prims, sweeper, speed, step, switch, max_iterations, 12
            )
            if segments is None:
                message = f"no collision-free plan within {expansions} search expansions"
            else:
                segments = shortcut(segments, goal_local, prims, sweeper, speed, switch, 12)
        if segments is None:
            status = PushPlanStatus.NOT_FOUND
    segs = segments if status is PushPlanStatus.SOLVED and segments is not None else ()
    total = sum(s.duration for s in segs)
    if total / dt > MAX_SAMPLES:
        raise InputError(
            "dt", dt, f"gives more than {MAX_SAMPLES} samples over the {total:g} s plan"
        )
    times, states_local, inputs, face_seq, counts = _sample(np.zeros(3), segs, dt)
    states = np.column_stack([_compose(q0, states_local[:, :3]), states_local[:, 3]])
    replay_poses, problem = _replay(setup, q0, segs, counts)
    replayed = replay_poses[-1]
    final_error = _pose_error(replayed, qg)
    plan_error = _pose_error(end_pose(np.zeros(3), segs), goal_local)
    reached = final_error[0] <= tol[0] and final_error[1] <= tol[1] and not problem
    if status is PushPlanStatus.SOLVED:
        if reached:
            message = (
                f"{len(segs)} push(es) on {len(set(face_seq))} face(s); replayed with the "
                f"exact limit surface to {final_error[0] * 1e3:.3g} mm, "
                f"{math.degrees(final_error[1]):.3g}°"
            )
        else:
            status = PushPlanStatus.REPLAY_MISSED
            message = problem or (
                f"the replay ends {final_error[0] * 1e3:.3g} mm, "
                f"{math.degrees(final_error[1]):.3g}° from the goal"
            )
    cost = sum(speed * s.duration for s in segs) + switch * sum(
        a.primitive.face.name != b.primitive.face.name for a, b in itertools.pairwise(segs)
    )
    return PushPlan(
        status=status,
        message=message,
        times=times,
        states=states,
        inputs=inputs,
        faces=face_seq,
        segments=segs,
        start=q0,
        goal=qg,
        reached=bool(reached),
        final_error=final_error,
        replayed=replayed,
        replay_poses=replay_poses,
        plan_error=plan_error,
        goal_tolerance=(float(tol[0]), float(tol[1])),
        cost=float(cost),
        solve_time=time.perf_counter() - t_start,
        iterations=expansions,
    )


@dataclass(frozen=True, eq=False, kw_only=True)
class PushPlanProblem:
    """A push-planning problem (what a push-plan file describes, read by
    :mod:`contactmech.files.push_plan_file`): ``setup`` (its contact the first face's midpoint, its
    velocity ``speed`` along that face's normal), ``start``, ``goal`` ``(3,)``, ``faces``,
    ``obstacles``, ``speed`` (m/s), ``timestep`` (s), ``clearance`` (m), ``model``."""

    source: str
    setup: PushSetup
    start: np.ndarray
    goal: np.ndarray
    faces: tuple[str, ...]
    obstacles: tuple[Obstacle, ...]
    speed: float
    timestep: float
    clearance: float | None
    model: LimitSurfaceModel
    problem: ClassVar[str] = "push"

    @property
    def name(self) -> str:
        """The file's name (the problem's ``source`` without its folder)."""
        return Path(self.source).name


def plan_pushes(problem: PushPlanProblem) -> PushPlan:
    """:func:`plan_push` on a :class:`PushPlanProblem` (every setting from the problem).

    >>> from contactmech.files.push_plan_file import parse_push_plan
    >>> doc = {"slider": {"shape": {"type": "box", "size": [0.09, 0.09]}, "mass": 1.0,
    ...        "mu_ground": 0.35}, "pusher": {"mu": 0.3, "face": "left"},
    ...        "start": [0, 0, 0], "goal": [0.1, 0, 0]}
    >>> plan = plan_pushes(parse_push_plan(doc))
    >>> plan.reached, plan.faces[0]
    (True, 'left')
    """
    return plan_push(
        problem.setup,
        problem.start,
        problem.goal,
        faces=problem.faces,
        obstacles=problem.obstacles,
        speed=problem.speed,
        dt=problem.timestep,
        clearance=problem.clearance,
        model=problem.model,
    )
