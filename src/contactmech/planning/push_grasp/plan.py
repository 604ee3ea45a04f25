"""Push–grasp task plans: push, then grasp; or a push-grasp that sweeps the pose uncertainty
into the hand (Dogar & Srinivasa 2010, *Push-grasping with dexterous hands*, IROS).

The problem (:class:`PushGraspProblem`): a polygonal object on the table at ``pose`` with a
uniform pose uncertainty ``± uncertainty`` ``(m, m, rad)``, a planar parallel-jaw gripper
(:class:`~.gripper.ParallelJawGripper`: opening, finger size, ``mu``, the hand angles it can
reach) and obstacles. :func:`plan_push_grasp` decides, in this order:

1. the grasp axes: the object's pairs of faces across which the grasp planner
   (:func:`~contactmech.grasp.synthesis.plan_grasps`, antipodal sampling within the opening)
   finds force-closure grasps, best Ferrari–Canny first;
2. at the object's pose, each axis and each of the two hand angles along it: the hand must be
   within ``yaw`` and its fingers and palm clear of the obstacles. Without uncertainty the first
   such *direct grasp* is the plan. With it, the direct grasp is taken when the fraction of the
   uncertainty region it captures (:func:`~.gripper.direct_capture_fraction`, closed form, for
   a box; otherwise the Monte Carlo replay :func:`~.capture.direct_captures`) is at least
   ``capture``; else a *push-grasp* along the same axis: the hand starts with the palm
   ``clearance`` behind every pose of the region and sweeps far enough for the farthest to
   reach the palm, plus twice the object's size; it is kept when its swept hand stays clear of
   the obstacles and its quasi-static sweep (:func:`~.capture.sweep_captures`) captures at
   least ``capture`` of ``samples`` seeded poses of the region;
3. if no grasp is possible where the object lies (wider than the opening in every reachable
   hand angle, or the hand would hit an obstacle), the object is *pushed* first: to the
   orientations that turn a grasp axis to the middle of ``yaw``, at four diagonal offsets of
   twice its size, with the push planner (:func:`~contactmech.planning.push.plan.plan_push`,
   motion cones, the finger as the pusher); the first solved push whose goal admits a grasp
   (step 2, the uncertainty carried along) is taken.

Every plan is replayed: the pushes by the push planner in the quasi-static simulator with the
exact limit surface, the push-grasp's sweep by :func:`~.capture.sweep_captures` from the
expected pose, and the closing of the jaws in the Stewart–Trinkle simulator
(:func:`~.replay.replay_grasp`) from where the replays left the object. The status is
``solved`` when that replay ends with the object in force closure between the fingers,
``inaccurate`` when a plan was found but its replay does not hold the object, ``not_found``
when no strategy applies. ``residual``: the replayed object's distance (m) from where the
plan grasps it; ``tolerance``: the lateral slack of the grasp, half the opening less half the
object's width along the closing axis.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from contactmech.grasp.objects import polygon_object
from contactmech.grasp.synthesis import plan_grasps
from contactmech.planning.obstacles import Obstacle, footprint, footprints_collide
from contactmech.planning.push.plan import PushPlan, plan_push
from contactmech.planning.push_grasp.capture import (
    direct_captures,
    sample_poses,
    sweep_captures,
)
from contactmech.planning.push_grasp.gripper import (
    ParallelJawGripper,
    direct_capture_fraction,
    grasp_depth,
    hand_polygons,
    to_hand,
    to_world,
)
from contactmech.planning.push_grasp.replay import GraspReplay, grasp_scene, replay_grasp
from contactmech.pushing.report import PushSetup
from contactmech.result import SolverResult, TextEnum, TextStatus

__all__ = [
    "GraspAxis",
    "PushGraspProblem",
    "TaskMethod",
    "TaskPlan",
    "TaskStatus",
    "TaskStrategy",
    "grasp_axes",
    "hand_bounds",
    "plan_push_grasp",
    "region_samples",
]


class TaskStatus(TextStatus):
    """How task planning ended (module docstring)."""

    SOLVED = "solved"
    INACCURATE = "inaccurate"
    NOT_FOUND = "not_found"


class TaskMethod(TextEnum):
    """The planner: grasp, push-grasp and push candidates in the order of the module."""

    CANDIDATE_SEARCH = "candidate_search"


class TaskStrategy(TextEnum):
    """The plan's sequence of actions."""

    GRASP = "grasp"
    PUSH_THEN_GRASP = "push_then_grasp"
    PUSH_GRASP = "push_grasp"
    PUSH_THEN_PUSH_GRASP = "push_then_push_grasp"
    NONE = "none"


@dataclass(frozen=True, eq=False, kw_only=True)
class PushGraspProblem:
    """A push–grasp task (what a ``problem: push_grasp`` file describes, read by
    :mod:`contactmech.files.push_grasp_file`): ``setup`` (the object as a slider, its limit
    surface, the finger as the pusher), ``mass`` (kg), ``pose`` ``(3,)`` of the slider frame,
    ``uncertainty`` ``(3,)`` (m, m, rad), ``gripper``, ``obstacles``, ``clearance`` (m),
    ``capture`` (the fraction a grasp must capture), ``samples`` and ``seed`` of the planner's
    Monte Carlo checks, ``timestep`` (s) of the Stewart–Trinkle replay."""

    source: str
    setup: PushSetup
    mass: float
    pose: np.ndarray
    uncertainty: np.ndarray
    gripper: ParallelJawGripper
    obstacles: tuple[Obstacle, ...] = ()
    clearance: float = 0.002
    capture: float = 0.99
    samples: int = 200
    seed: int = 0
    timestep: float = 0.002
    problem: ClassVar[str] = "push_grasp"

    @property
    def name(self) -> str:
        """The file's name (the problem's ``source`` without its folder)."""
        return Path(self.source).name

    @property
    def vertices(self) -> np.ndarray:
        """The object's outline ``(V, 2)`` about its centre of friction."""
        return np.asarray(self.setup.slider.vertices - self.setup.limit_surface.center)


@dataclass(frozen=True)
class GraspAxis:
    """A pair of faces to grasp across: the closing direction ``angle`` (rad, object frame:
    the first finger pushes along it), the half-extents ``(b, a)`` (m) along it and across,
    the best Ferrari–Canny ``quality`` of the planner's grasps on it, and ``box``: the object
    is a rectangle aligned with it (the closed form applies)."""

    angle: float
    half_size: tuple[float, float]
    quality: float
    box: bool


@dataclass(frozen=True)
class _Option:
    strategy: TaskStrategy
    axis: GraspAxis
    hand: np.ndarray  # the hand's pose when the jaws close
    start: np.ndarray  # the hand's pose when it is lowered
    predicted: float  # the direct grasp's closed-form capture fraction (NaN: not a box)
    rate: float  # the chosen grasp's capture on the planner's samples
    object_pose: np.ndarray  # the expected centre-of-friction pose when the jaws close


@dataclass(frozen=True, kw_only=True)
class TaskPlan(SolverResult):
    """The outcome of :func:`plan_push_grasp` (module docstring for status and residual).

    ``strategy``; ``push``: the push plan (None without a push); ``hand_start``,
    ``hand`` ``(3,)``: the hand's pose when lowered and when the jaws close (equal for a
    direct grasp); ``opening``; ``sweep``: the push-grasp's hand travel (m, 0 otherwise);
    ``predicted_direct``: the direct grasp's captured fraction in closed form (NaN where it
    does not apply); ``capture_rate``: the chosen grasp's capture on the planner's samples;
    ``grasp_pose``: the object's expected pose (slider frame) when the jaws close;
    ``replay``: the Stewart–Trinkle closing (None when nothing was planned); ``axis``: the
    grasped face pair; ``iterations``:
    the candidate grasps and pushes evaluated.
    """

    status: TaskStatus
    message: str
    strategy: TaskStrategy
    pose: np.ndarray
    push: PushPlan | None
    hand_start: np.ndarray
    hand: np.ndarray
    opening: float
    sweep: float
    predicted_direct: float
    capture_rate: float
    grasp_pose: np.ndarray
    replay: GraspReplay | None
    axis: GraspAxis | None
    iterations: int
    residual: float
    tolerance: float
    solve_time: float
    method: TaskMethod = TaskMethod.CANDIDATE_SEARCH
    steps: tuple[str, ...] = field(default=())


def region_samples(
    hand: np.ndarray, center: np.ndarray, bounds: np.ndarray, count: int, seed: int
) -> np.ndarray:
    """``count`` seeded poses ``(count, 3)`` of the centre of friction, uniform in the
    uncertainty box ``± bounds`` about ``center`` (offsets along the object's own axes at
    ``center``), in the frame of ``hand``."""
    offsets = sample_poses(np.zeros(3), bounds, count, seed)
    world = to_world(center, offsets[:, :2])
    return to_hand(hand, np.column_stack([world, center[2] + offsets[:, 2]]))


def hand_bounds(bounds: np.ndarray, angle: float) -> tuple[float, float, float] | None:
    """The uncertainty box in a hand whose closing axis is at ``angle`` (object frame):
    ``(D_x, D_y, Θ)``, or None unless the axis is one of the object's (a multiple of π/2)."""
    quarter = angle / (math.pi / 2)
    if abs(quarter - round(quarter)) > 1e-9:
        return None
    if round(quarter) % 2:
        return float(bounds[1]), float(bounds[0]), float(bounds[2])
    return float(bounds[0]), float(bounds[1]), float(bounds[2])


def _compose(q: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """The pose of the point ``offset`` (frame of ``q``) with the orientation of ``q``."""
    return np.array([*to_world(q, offset), q[2]])


def grasp_axes(problem: PushGraspProblem) -> list[GraspAxis]:
    """The face pairs the grasp planner finds force-closure grasps across (module docstring)."""
    verts = problem.vertices
    gripper = problem.gripper
    obj = polygon_object(verts, name="object")
    found = plan_grasps(
        obj, mu=gripper.mu, max_width=gripper.max_opening, top=50, samples=400, seed=problem.seed
    )
    axes: list[GraspAxis] = []
    for grasp in found.grasps:
        n = grasp.normals[0]
        angle = math.atan2(n[1], n[0])
        if any(abs(math.remainder(angle - a.angle, math.pi)) < 1e-6 for a in axes):
            continue
        u = np.array([math.cos(angle), math.sin(angle)])
        w = np.array([-u[1], u[0]])
        b, a = float(np.abs(verts @ u).max()), float(np.abs(verts @ w).max())
        # a box aligned with the axis: four vertices at (±b, ±a)
        box = (
            len(verts) == 4
            and np.allclose(np.abs(verts @ u), b)
            and np.allclose(np.abs(verts @ w), a)
        )
        axes.append(GraspAxis(angle, (b, a), grasp.quality["ferrari_canny"], bool(box)))
    return axes


def _hand_clear(problem: PushGraspProblem, hands: np.ndarray, opening: float) -> bool:
    """The hand polygons at every pose of ``hands`` ``(N, 3)`` keep ``clearance`` from the
    obstacles."""
    if not problem.obstacles:
        return True
    for part in hand_polygons(problem.gripper, opening):
        if np.any(footprints_collide(footprint(part, hands), problem.obstacles, problem.clearance)):
            return False
    return True


def _grasp_at(
    problem: PushGraspProblem, pose: np.ndarray, axes: Sequence[GraspAxis]
) -> tuple[_Option | None, int]:
    """The best grasp of the object at slider pose ``pose`` (module docstring, step 2)."""
    g = problem.gripper
    opening = g.max_opening
    bounds = problem.uncertainty
    uncertain = bool(np.any(bounds > 0))
    verts = problem.vertices
    center = _compose(pose, problem.setup.limit_surface.center)
    tried = 0
    fallback: _Option | None = None
    for axis in axes:
        b, a = axis.half_size
        if 2.0 * b > opening:
            continue
        for flip in (0.0, math.pi):
            phi = g.reachable(center[2] + axis.angle + flip)
            if phi is None:
                continue
            tried += 1
            depth = grasp_depth(g, a)
            hand = np.array([*to_world([center[0], center[1], phi], np.array([0.0, -depth])), phi])
            if not _hand_clear(problem, hand[None, :], opening):
                continue
            in_hand = np.array([0.0, depth, center[2] - phi])
            predicted = math.nan
            aligned = hand_bounds(bounds, axis.angle)
            if axis.box and aligned is not None:
                predicted = direct_capture_fraction(g, (b, a), aligned)
            if not uncertain:
                return _Option(TaskStrategy.GRASP, axis, hand, hand, predicted, 1.0, center), tried
            samples = region_samples(hand, center, bounds, problem.samples, problem.seed)
            direct = float(np.mean(direct_captures(g, verts, samples, square=in_hand[2])))
            score = direct if math.isnan(predicted) else predicted
            option = _Option(TaskStrategy.GRASP, axis, hand, hand, predicted, direct, center)
            if score >= problem.capture:
                return option, tried
            fallback = fallback or option
            sweep = _push_grasp(problem, center, phi, axis, predicted)
            if sweep is not None:
                return sweep, tried
    return fallback, tried


def _push_grasp(
    problem: PushGraspProblem, center: np.ndarray, phi: float, axis: GraspAxis, predicted: float
) -> _Option | None:
    """A push-grasp along ``axis`` with the hand at angle ``phi`` (module docstring, step 2)."""
    g = problem.gripper
    verts = problem.vertices
    bounds = problem.uncertainty
    # the region's reach towards the palm, over the rotations it allows
    rel = center[2] - phi
    thetas = rel + np.linspace(-bounds[2], bounds[2], 33)
    reach = max(float(np.max(-(verts @ np.array([math.sin(t), math.cos(t)])))) for t in thetas)
    spread = float(np.hypot(bounds[0], bounds[1]))  # the region's reach in any direction
    standoff = spread + reach + problem.clearance
    distance = standoff + spread + 2.0 * float(np.hypot(*verts.T).max())
    start = np.array([*to_world([center[0], center[1], phi], np.array([0.0, -standoff])), phi])
    travel = np.linspace(0.0, distance, max(2, math.ceil(distance / g.finger_width) + 1))
    hands = np.array([[*to_world(start, np.array([0.0, d])), phi] for d in travel])
    if not _hand_clear(problem, hands, g.max_opening):
        return None
    in_hand = np.array([0.0, standoff, rel])
    samples = region_samples(start, center, bounds, problem.samples, problem.seed)
    ls = problem.setup.limit_surface
    result = sweep_captures(g, verts, ls.c, g.mu, samples, distance)
    rate = float(np.mean(result.captured))
    if rate < problem.capture:
        return None
    nominal = sweep_captures(g, verts, ls.c, g.mu, in_hand[None, :], distance)
    end = hands[-1]
    q = nominal.poses[0]
    obj = np.array([*to_world(end, q[:2]), q[2] + phi])
    return _Option(TaskStrategy.PUSH_GRASP, axis, end, start, predicted, rate, obj)


def _slider_pose(problem: PushGraspProblem, center: np.ndarray) -> np.ndarray:
    """The slider-frame pose whose centre of friction is at ``center``."""
    off = problem.setup.limit_surface.center
    return np.array([*to_world(center, -off), center[2]])


def plan_push_grasp(problem: PushGraspProblem) -> TaskPlan:
    """Plan and replay a push–grasp task (module docstring).

    >>> from contactmech.files.push_grasp_file import parse_push_grasp
    >>> doc = {"slider": {"shape": {"type": "box", "size": [0.06, 0.04]}, "mass": 0.3,
    ...        "mu_ground": 0.3}, "pose": [0.1, 0.0, 0.0],
    ...        "gripper": {"max_opening": 0.08, "finger": [0.01, 0.03], "mu": 0.5}}
    >>> plan = plan_push_grasp(parse_push_grasp(doc))
    >>> plan.strategy.value, plan.status.value, plan.replay.force_closure
    ('grasp', 'solved', True)
    """
    t0 = time.perf_counter()
    axes = grasp_axes(problem)
    pose = problem.pose
    option, iterations = _grasp_at(problem, pose, axes)
    push: PushPlan | None = None
    if option is None:
        option, push, more = _push_first(problem, axes)
        iterations += more
    if option is None:
        return _empty(problem, axes, iterations, time.perf_counter() - t0)
    return _finish(problem, option, push, iterations, t0)


def _push_first(
    problem: PushGraspProblem, axes: Sequence[GraspAxis]
) -> tuple[_Option | None, PushPlan | None, int]:
    """Push to a pose where a grasp exists (module docstring, step 3)."""
    g = problem.gripper
    mid = 0.5 * (g.yaw[0] + g.yaw[1])
    size = problem.setup.slider.size
    iterations = 0
    start = problem.pose
    for axis in axes:
        if 2.0 * axis.half_size[0] > g.max_opening:
            continue
        turns = sorted(
            {
                round(math.remainder(mid - axis.angle - flip - start[2], 2 * math.pi), 12)
                for flip in (0.0, math.pi)
            },
            key=abs,
        )
        for turn in turns[:1]:
            for k in range(4):
                beta = math.pi / 4 + k * math.pi / 2
                goal = start + np.array(
                    [2 * size * math.cos(beta), 2 * size * math.sin(beta), turn]
                )
                option, tried = _grasp_at(problem, goal, axes)
                iterations += tried
                if option is None:
                    continue
                plan = plan_push(
                    problem.setup,
                    start,
                    goal,
                    obstacles=problem.obstacles,
                    speed=g.speed,
                    clearance=problem.clearance,
                )
                iterations += 1
                if plan.success:
                    return option, plan, iterations
    return None, None, iterations


def _empty(
    problem: PushGraspProblem, axes: Sequence[GraspAxis], iterations: int, elapsed: float
) -> TaskPlan:
    widths = ", ".join(f"{2 * a.half_size[0]:g}" for a in axes) or "none"
    nan3 = np.full(3, np.nan)
    return TaskPlan(
        status=TaskStatus.NOT_FOUND,
        message=(
            f"no grasp, push-grasp or push then grasp found (grasp widths {widths} m, "
            f"opening {problem.gripper.max_opening:g} m, reachable hand angles "
            f"[{problem.gripper.yaw[0]:.3g}, {problem.gripper.yaw[1]:.3g}] rad)"
        ),
        strategy=TaskStrategy.NONE,
        pose=problem.pose,
        push=None,
        hand_start=nan3,
        hand=nan3,
        opening=problem.gripper.max_opening,
        sweep=0.0,
        predicted_direct=math.nan,
        capture_rate=math.nan,
        grasp_pose=nan3,
        replay=None,
        axis=None,
        iterations=iterations,
        residual=math.nan,
        tolerance=math.nan,
        solve_time=elapsed,
    )


def _finish(
    problem: PushGraspProblem, option: _Option, push: PushPlan | None, iterations: int, t0: float
) -> TaskPlan:
    g = problem.gripper
    ls = problem.setup.limit_surface
    strategy = option.strategy
    steps = []
    if push is not None:
        strategy = (
            TaskStrategy.PUSH_THEN_PUSH_GRASP
            if strategy is TaskStrategy.PUSH_GRASP
            else TaskStrategy.PUSH_THEN_GRASP
        )
        steps.append(f"push: {len(push.segments)} sticking push(es), {push.message}")
        start_center = _compose(push.replayed, ls.center)
    else:
        start_center = _compose(problem.pose, ls.center)
    if option.strategy is TaskStrategy.PUSH_GRASP:
        in_hand = to_hand(option.start, start_center)
        travel = float(np.hypot(*(option.hand[:2] - option.start[:2])))
        swept = sweep_captures(g, problem.vertices, ls.c, g.mu, in_hand[None, :], travel)
        q = swept.poses[0]
        replay_start = np.array([*to_world(option.hand, q[:2]), q[2] + option.hand[2]])
        steps.append(f"push-grasp: sweep {travel:.3g} m with the jaws open")
    else:
        travel = 0.0
        replay_start = start_center
    b = option.axis.half_size[0]
    steps.append(f"grasp: close the jaws from {g.max_opening:g} m to {2 * b:.3g} m")
    outline = problem.setup.slider.vertices
    centroid = problem.setup.slider.centroid
    body_pose = _compose(_slider_pose(problem, replay_start), centroid)
    scene = grasp_scene(
        g,
        outline - centroid,
        problem.mass,
        body_pose,
        option.hand,
        2.0 * b,
        timestep=problem.timestep,
    )
    replay = replay_grasp(scene, g.mu)
    final_center = _compose(_compose(replay.final_pose, -centroid), ls.center)
    residual = float(np.hypot(*(final_center[:2] - option.object_pose[:2])))
    held = replay.force_closure
    status = TaskStatus.SOLVED if held else TaskStatus.INACCURATE
    verdict = "force closure" if held else "no force closure"
    message = (
        f"{strategy.value}: the replay ends in {verdict} with {len(replay.points)} finger "
        f"contact(s), {residual * 1e3:.3g} mm from the planned grasp"
    )
    if push is not None and not push.success:
        status = TaskStatus.INACCURATE
    return TaskPlan(
        status=status,
        message=message,
        strategy=strategy,
        pose=problem.pose,
        push=push,
        hand_start=option.start,
        hand=option.hand,
        opening=g.max_opening,
        sweep=travel,
        predicted_direct=option.predicted,
        capture_rate=option.rate,
        grasp_pose=_slider_pose(problem, option.object_pose),
        replay=replay,
        axis=option.axis,
        iterations=iterations,
        residual=residual,
        tolerance=g.max_opening / 2.0 - b,
        solve_time=time.perf_counter() - t0,
        steps=tuple(steps),
    )
