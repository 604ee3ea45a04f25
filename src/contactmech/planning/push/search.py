"""The search of :func:`~contactmech.planning.plan_push`: a weighted hybrid A* over sticking
primitives, closed by Dubins-like connections, and the shortening of the path it finds.

Poses are in the start's frame (the start is the origin). :class:`Sweeper` checks pushes
against the obstacles (:mod:`~contactmech.planning.obstacles`) at poses between which no point
of the slider moves more than the clearance; :func:`search` pops poses cheapest
``g + HEURISTIC_WEIGHT · |p − p_goal|`` first (``g`` the pusher path length plus switch costs
so far), tries the cheapest connections to the goal from each
(:func:`~contactmech.planning.push.connect.connect`) and otherwise expands it with every
primitive held for ``step / speed`` seconds, one pose per grid cell (``step / 2``, 15°);
:func:`shortcut` then replaces stretches of the path by cheaper collision-free connections.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.errors import InputError
from contactmech.planning.obstacles import Obstacle, footprint, footprints_collide
from contactmech.planning.push.connect import Segment, connect, end_pose, se2_poses
from contactmech.planning.push.primitives import Primitive

__all__ = ["HEURISTIC_WEIGHT", "MAX_SWEEP", "Sweeper", "search", "shortcut"]

#: Most collision samples along one push (see :mod:`~contactmech.planning.obstacles`).
MAX_SWEEP = 1_000_000
#: Weight of the distance-to-goal heuristic (weighted A*: greedier, not optimal).
HEURISTIC_WEIGHT = 2.0
_THETA_CELL = math.radians(15.0)


@dataclass
class _Node:
    pose: np.ndarray
    g: float
    face: str | None
    parent: int
    segment: Segment | None


class Sweeper:
    """Collision checks of pushes: the footprint sampled so no point moves over ``clearance``."""

    def __init__(self, vertices: np.ndarray, obstacles: Sequence[Obstacle], clearance: float):
        self.vertices, self.obstacles, self.clearance = vertices, obstacles, clearance

    def poses_collide(self, poses: np.ndarray) -> bool:
        """Whether the footprint at any of ``poses`` ``(N, 3)`` collides."""
        if not self.obstacles:
            return False
        return bool(
            footprints_collide(
                footprint(self.vertices, poses), self.obstacles, self.clearance
            ).any()
        )

    def sweep(self, pose: np.ndarray, seg: Segment) -> np.ndarray:
        """The poses ``(N, 3)`` at which the push ``seg`` from ``pose`` is checked."""
        prim = seg.primitive
        if prim.cor is None:
            rate = float(np.hypot(*prim.twist[:2]))
        else:
            rate = abs(prim.omega) * float(np.max(np.hypot(*(self.vertices - prim.cor).T)))
        travel = rate * seg.duration
        if travel / self.clearance > MAX_SWEEP:
            raise InputError(
                "clearance",
                self.clearance,
                f"is too small to check a push that moves the slider {travel:g} m "
                f"(more than {MAX_SWEEP} collision samples)",
            )
        n = max(2, math.ceil(travel / self.clearance) + 1)
        return se2_poses(pose, prim.twist, np.linspace(0.0, seg.duration, n))

    def free(self, pose: np.ndarray, segments: Sequence[Segment]) -> bool:
        """The pushes from ``pose`` keep clear (coarse samples first: most misses are big)."""
        if not self.obstacles:
            return True
        q, sampled = pose, []
        for seg in segments:
            sampled.append(self.sweep(q, seg))
            q = sampled[-1][-1]
        poses = np.concatenate(sampled)
        return not (self.poses_collide(poses[::16]) or self.poses_collide(poses))


def search(
    goal: np.ndarray,
    prims: Sequence[Primitive],
    sweeper: Sweeper,
    speed: float,
    step: float,
    switch_cost: float,
    max_iterations: int,
    candidates: int,
) -> tuple[tuple[Segment, ...] | None, int]:
    """Hybrid-A* search from the origin (module docstring): the segments, expansions."""
    nodes = [_Node(np.zeros(3), 0.0, None, -1, None)]
    heap: list[tuple[float, int, int]] = [(float(np.hypot(*goal[:2])), 0, 0)]
    cell = 0.5 * step
    closed: set[tuple[int, int, int]] = set()
    counter, expansions = 1, 0
    while heap and expansions < max_iterations:
        _, _, index = heapq.heappop(heap)
        node = nodes[index]
        key = (
            round(float(node.pose[0]) / cell),
            round(float(node.pose[1]) / cell),
            round(math.remainder(float(node.pose[2]), 2 * math.pi) / _THETA_CELL) % 24,
        )
        if key in closed:
            continue
        closed.add(key)
        expansions += 1
        for conn in connect(node.pose, goal, prims, node.face, speed, switch_cost)[:candidates]:
            if sweeper.free(node.pose, conn.segments):
                path: list[Segment] = list(conn.segments)
                while index > 0:
                    seg = nodes[index].segment
                    assert seg is not None
                    path.insert(0, seg)
                    index = nodes[index].parent
                return tuple(path), expansions
        for prim in prims:
            seg = Segment(prim, step / speed)
            poses = sweeper.sweep(node.pose, seg)
            if sweeper.poses_collide(poses):
                continue
            g = node.g + step + (switch_cost if node.face not in (None, prim.face.name) else 0.0)
            child = _Node(poses[-1], g, prim.face.name, index, seg)
            nodes.append(child)
            h = float(np.hypot(*(goal[:2] - child.pose[:2])))
            # f rounded (1e-9 m): ties that rounding would break break by insertion order
            f = round(g + HEURISTIC_WEIGHT * h, 9)
            heapq.heappush(heap, (f, counter, len(nodes) - 1))
            counter += 1
    return None, expansions


def _path_cost(
    segments: Sequence[Segment], face: str | None, speed: float, switch_cost: float
) -> float:
    cost, current = 0.0, face
    for seg in segments:
        name = seg.primitive.face.name
        cost += speed * seg.duration + (switch_cost if current not in (None, name) else 0.0)
        current = name
    return cost


def shortcut(
    segments: tuple[Segment, ...],
    goal: np.ndarray,
    prims: Sequence[Primitive],
    sweeper: Sweeper,
    speed: float,
    switch_cost: float,
    candidates: int,
) -> tuple[Segment, ...]:
    """Greedy shortcuts of a found path: from each pose, the farthest later pose of the path
    that a cheaper collision-free connection reaches (the search's primitives are short and
    its first connection need not be the best one)."""
    poses = [np.zeros(3)]
    for seg in segments:
        poses.append(end_pose(poses[-1], (seg,)))
    out: list[Segment] = []
    i, n = 0, len(segments)
    while i < n:
        face = out[-1].primitive.face.name if out else None
        for j in range(n, i + 1, -1):
            old = _path_cost(segments[i:j], face, speed, switch_cost)
            target = poses[j] if j < n else goal
            better = [
                c
                for c in connect(poses[i], target, prims, face, speed, switch_cost)[:candidates]
                if c.cost < old - 1e-9
            ]
            found = next((c for c in better if sweeper.free(poses[i], c.segments)), None)
            if found is not None:
                out.extend(found.segments)
                i = j
                break
        else:
            out.append(segments[i])
            i += 1
    return tuple(out)
