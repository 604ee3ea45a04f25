"""Figures of a push–grasp task plan.

:func:`plot_push_grasp`, left: the table with the obstacles (grey), the object where it starts
(black) and the replayed push path of its centre (magenta) with snapshots, the hand where it
is lowered (dashed) and where the jaws close (solid), the object held at the end of the
Stewart–Trinkle replay (green) and the finger contacts (dots). Right, when the pose is
uncertain: the seeded Monte Carlo poses of the centre (:func:`~contactmech.planning.push_grasp
.study.capture_study`) coloured by whether the direct grasp captures them, with the direct
rate beside its closed form and the push-grasp's rate in the title.
:func:`animate_push_grasp`: a GIF of the pushes, the sweep and the closing of the jaws.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.planning.obstacles import CircleObstacle
from contactmech.planning.push_grasp.capture import sweep_captures
from contactmech.planning.push_grasp.gripper import hand_polygons, to_hand, to_world
from contactmech.planning.push_grasp.plan import PushGraspProblem, TaskPlan, TaskStrategy

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["animate_push_grasp", "plot_push_grasp"]


def _closed(points: np.ndarray) -> np.ndarray:
    return np.vstack([points, points[:1]])


def _outline(problem: PushGraspProblem, pose: np.ndarray) -> np.ndarray:
    return np.asarray(to_world(pose, problem.setup.slider.vertices))


def _hand(problem: PushGraspProblem, hand: np.ndarray, opening: float) -> list[np.ndarray]:
    return [np.asarray(to_world(hand, p)) for p in hand_polygons(problem.gripper, opening)]


def plot_push_grasp(problem: PushGraspProblem, plan: TaskPlan, samples: int = 400) -> Figure:
    """Draw ``plan`` (module docstring); ``samples`` Monte Carlo poses on the right."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon

    uncertain = bool(np.any(problem.uncertainty > 0)) and plan.axis is not None
    fig, axes = plt.subplots(1, 2 if uncertain else 1, figsize=(11.0 if uncertain else 6.5, 5.0))
    ax = axes[0] if uncertain else axes
    for obs in problem.obstacles:
        if isinstance(obs, CircleObstacle):
            ax.add_patch(Circle(tuple(obs.center), obs.radius, color="0.6", zorder=1))
        else:
            ax.add_patch(Polygon(obs.vertices, closed=True, color="0.6", zorder=1))
    ax.plot(*_closed(_outline(problem, problem.pose)).T, color="k", lw=1.6, label="object")
    if plan.push is not None:
        path = plan.push.replay_poses
        ax.plot(*path[:, :2].T, color="m", lw=1.2, label="push (replayed)")
        for k in np.unique(np.linspace(0, len(path) - 1, 6).round().astype(int))[1:]:
            ax.plot(*_closed(_outline(problem, path[k])).T, color="m", lw=0.6, alpha=0.6)
    for part in _hand(problem, plan.hand_start, plan.opening):
        ax.plot(*_closed(part).T, color="tab:blue", lw=0.9, ls="--")
    if plan.replay is not None:
        fingers = plan.replay.trajectory.poses[-1]
        scene_w = problem.gripper.finger_width / 2.0
        scene_l = problem.gripper.finger_length / 2.0
        box = np.array(
            [[-scene_w, -scene_l], [scene_w, -scene_l], [scene_w, scene_l], [-scene_w, scene_l]]
        )
        for k, pose in enumerate(fingers[1:]):
            ax.plot(
                *_closed(to_world(pose, box)).T,
                color="tab:blue",
                lw=1.6,
                label="fingers" if k == 0 else None,
            )
        centroid = problem.setup.slider.centroid
        held = np.asarray(
            to_world(plan.replay.final_pose, problem.setup.slider.vertices - centroid)
        )
        ax.plot(*_closed(held).T, color="tab:green", lw=1.6, label="held (replay)")
        if len(plan.replay.points):
            ax.plot(*plan.replay.points.T, "o", color="tab:red", ms=4, label="contacts")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{problem.name}: {plan.strategy.value}, {plan.status.value}", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    if uncertain:
        from contactmech.planning.push_grasp.study import capture_study

        study = capture_study(problem, plan, samples, seed=problem.seed)
        side = axes[1]
        rel = study.poses[:, :2] - study.poses[:, :2].mean(axis=0)
        side.scatter(*rel[study.direct].T * 100, s=6, color="tab:green", label="direct: captured")
        side.scatter(*rel[~study.direct].T * 100, s=6, color="tab:red", label="direct: missed")
        side.set_aspect("equal")
        side.set_xlabel("x offset (cm)")
        side.set_ylabel("y offset (cm)")
        head = f"direct {study.direct_rate:.3f} (closed form {study.predicted_direct:.3f})"
        if study.push_grasp is not None:
            head += f"; push-grasp {study.push_grasp_rate:.3f}"
        side.set_title(f"{samples} seeded poses: {head}", fontsize=9)
        side.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig


def animate_push_grasp(
    problem: PushGraspProblem, plan: TaskPlan, path: str | Path, fps: float = 12.0
) -> int:
    """Write a GIF of ``plan``'s replays (module docstring); returns the frame count."""
    from matplotlib.figure import Figure

    from contactmech.viz.animate import Painter, write_gif

    fig = Figure(figsize=(6.0, 4.5))
    ax = fig.add_subplot(1, 1, 1)
    frames: list[Any] = []
    points: list[np.ndarray] = [_outline(problem, problem.pose)]

    def still(obj: np.ndarray, hand: list[np.ndarray], label: str) -> Any:
        def paint(p: Painter) -> None:
            for obs in problem.obstacles:
                if isinstance(obs, CircleObstacle):
                    p.circle(obs.center, obs.radius, "0.5")
                else:
                    p.polygon(obs.vertices, "0.5")
            p.polygon(obj, "k")
            for part in hand:
                p.polygon(part, "tab:blue")
            p.text((8, 4), label)

        return paint

    if plan.push is not None:
        poses = plan.push.replay_poses
        for k in np.unique(np.linspace(0, len(poses) - 1, 12).round().astype(int)):
            outline = _outline(problem, poses[k])
            points.append(outline)
            frames.append(still(outline, [], "push"))
    ls = problem.setup.limit_surface
    start = plan.push.replayed if plan.push is not None else problem.pose
    center = np.array([*to_world(start, ls.center), start[2]])
    if plan.strategy in (TaskStrategy.PUSH_GRASP, TaskStrategy.PUSH_THEN_PUSH_GRASP):
        q0 = to_hand(plan.hand_start, center)[None, :]
        for d in np.linspace(0.0, plan.sweep, 8):
            q = sweep_captures(
                problem.gripper, problem.vertices, ls.c, problem.gripper.mu, q0, d
            ).poses[0]
            hand = plan.hand_start + np.array(
                [*(to_world([0, 0, plan.hand_start[2]], np.array([0.0, d]))), 0.0]
            )
            obj = np.asarray(
                to_world(np.array([*to_world(hand, q[:2]), q[2] + hand[2]]), problem.vertices)
            )
            points.append(obj)
            frames.append(still(obj, _hand(problem, hand, plan.opening), "push-grasp sweep"))
    if plan.replay is not None:
        traj = plan.replay.trajectory
        g = problem.gripper
        box = np.array(
            [
                [-g.finger_width / 2, -g.finger_length / 2],
                [g.finger_width / 2, -g.finger_length / 2],
                [g.finger_width / 2, g.finger_length / 2],
                [-g.finger_width / 2, g.finger_length / 2],
            ]
        )
        centroid = problem.setup.slider.centroid
        for k in np.unique(np.linspace(0, len(traj.times) - 1, 8).round().astype(int)):
            obj = np.asarray(to_world(traj.poses[k, 0], problem.setup.slider.vertices - centroid))
            fingers = [np.asarray(to_world(traj.poses[k, i], box)) for i in (1, 2)]
            points.append(obj)
            frames.append(still(obj, fingers, f"closing t = {traj.times[k]:.2f} s"))
    everything = np.vstack(
        points
        + [
            np.asarray(to_world(plan.hand_start, p))
            for p in hand_polygons(problem.gripper, plan.opening)
        ]
    )
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    pad = 0.1 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{problem.name}: {plan.strategy.value}")
    fig.tight_layout()
    return write_gif(fig, ax, frames, path, fps=fps, dpi=80)
