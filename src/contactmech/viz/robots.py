"""Figures of robot arms in simulated scenes.

:func:`plot_robot_panels` draws the scene with arm snapshots and the end-effector path (left)
and, against time, the joint angles, the contact force on each end-effector link and the
energy (right). :func:`arm_outlines` gives each link's outline (a capsule as a stadium, a box
as a rectangle) for these figures and for the GIF frames of :func:`paint_robots`
(:func:`contactmech.viz.animate.animate_scene` calls it).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from contactmech.dynamics.arm import LinkShape, PlanarArm
from contactmech.dynamics.simulate import Scene, Trajectory

__all__ = ["arm_outlines", "paint_robots", "plot_robot_panels", "robot_points"]

#: Points per capsule end cap in an outline.
_CAP_POINTS = 9


def arm_outlines(arm: PlanarArm, q: Any) -> list[np.ndarray]:
    """World outlines ``(k, 2)`` of every link of ``arm`` at joint angles ``q (n,)``.

    >>> from contactmech.dynamics.arm import Link
    >>> arm = PlanarArm("a", links=(Link(1.0, 1.0, shape="box", width=0.2),))
    >>> arm_outlines(arm, [0.0])[0].round(12).tolist()
    [[0.0, -0.1], [1.0, -0.1], [1.0, 0.1], [0.0, 0.1]]
    """
    joints = arm.joint_positions(q)
    angles = arm.link_angles(q)
    out = []
    for i, link in enumerate(arm.links):
        a, b, phi = joints[i], joints[i + 1], float(angles[i])
        u = np.array([np.cos(phi), np.sin(phi)])
        n = np.array([-u[1], u[0]])
        half = link.width / 2.0
        if link.shape == LinkShape.BOX:
            out.append(np.array([a - half * n, b - half * n, b + half * n, a + half * n]))
            continue
        turn = np.linspace(-np.pi / 2, np.pi / 2, _CAP_POINTS)
        cap_b = b + half * (np.cos(turn)[:, None] * u + np.sin(turn)[:, None] * n)
        cap_a = a - half * (np.cos(turn)[:, None] * u + np.sin(turn)[:, None] * n)
        out.append(np.vstack([cap_b, cap_a]))
    return out


def robot_points(scene: Scene, traj: Trajectory, samples: int = 50) -> np.ndarray:
    """Joint positions of every arm at ``samples`` times, widened by the link widths,
    ``(M, 2)`` (for axis limits)."""
    pts = [np.zeros((0, 2))]
    for robot in scene.robots:
        rt = traj.robots[robot.name]
        width = max(link.width for link in robot.arm.links)
        for k in np.unique(np.linspace(0, len(rt.q) - 1, samples).round().astype(int)):
            p = robot.arm.joint_positions(rt.q[k])
            pts += [p - width, p + width]
    return np.vstack(pts)


def paint_robots(painter: Any, scene: Scene, traj: Trajectory, k: int) -> None:
    """Draw every arm at sample ``k`` on an animation frame (a :class:`~.animate.Painter`)."""
    for r, robot in enumerate(scene.robots):
        color = f"C{(len(scene.bodies) + r) % 10}"
        q = traj.robots[robot.name].q[k]
        for outline in arm_outlines(robot.arm, q):
            painter.polygon(outline, color)
        painter.dots(robot.arm.joint_positions(q)[:-1], "0.2", size=2.5)


def plot_robot_panels(
    scene: Scene,
    traj: Trajectory,
    path: str | Path | None = None,
    snapshots: int = 5,
    title: str = "Simulated robots",
) -> Figure:
    """Scene with arm snapshots and end-effector paths (left); joint angles, end-effector
    contact force and energy against ``t`` (right). Saved to ``path`` (PNG) if given."""
    from contactmech.viz.trajectory import _body_patches, _draw_static, _limits

    fig = Figure(figsize=(12.0, 6.0))
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(3, 2, width_ratios=(1.3, 1.0), hspace=0.15, wspace=0.22)
    ax = fig.add_subplot(grid[:, 0])
    limits = _limits(scene, traj)
    _draw_static(ax, scene, limits)
    frames = np.unique(np.linspace(0, traj.steps, max(snapshots, 2)).round().astype(int))
    for rank, k in enumerate(frames):
        alpha = 0.2 + 0.8 * rank / max(len(frames) - 1, 1)
        for i, body in enumerate(scene.bodies):
            outline, line = _body_patches(body, traj.poses[k, i], f"C{i % 10}", alpha)
            ax.add_patch(outline)
            ax.plot(*np.array(line).T, color=f"C{i % 10}", alpha=alpha, lw=0.8)
        for r, robot in enumerate(scene.robots):
            color = f"C{(len(scene.bodies) + r) % 10}"
            for outline in arm_outlines(robot.arm, traj.robots[robot.name].q[k]):
                ax.add_patch(Polygon(outline, closed=True, fill=False, color=color, alpha=alpha))
    panels = [fig.add_subplot(grid[r, 1]) for r in range(3)]
    t = traj.times
    for r, robot in enumerate(scene.robots):
        rt = traj.robots[robot.name]
        color = f"C{(len(scene.bodies) + r) % 10}"
        ax.plot(rt.ee_pose[:, 0], rt.ee_pose[:, 1], color=color, lw=1.0, ls="--",
                label=f"{robot.name} end-effector path")  # fmt: skip
        for j in range(robot.arm.n_joints):
            panels[0].plot(t, rt.q[:, j], lw=1.0, label=f"{robot.name} q{j + 1}")
        panels[1].step(t[1:], rt.contact_force[:, 0], where="post", lw=1.0,
                       label=f"{robot.name} f_x")  # fmt: skip
        panels[1].step(t[1:], rt.contact_force[:, 1], where="post", lw=1.0,
                       label=f"{robot.name} f_y")  # fmt: skip
    panels[2].plot(t, traj.energy, color="k", lw=1.0)
    labels = ("joint angles (rad)", "end-effector\ncontact force (N)", "energy (J)")
    for panel, label in zip(panels, labels, strict=True):
        panel.set_ylabel(label, fontsize=8)
        panel.tick_params(labelsize=7)
        panel.grid(True, alpha=0.3)
    for panel in panels[:2]:
        panel.sharex(panels[2])
        panel.tick_params(labelbottom=False)
        panel.legend(loc="upper right", fontsize=7)
    panels[2].set_xlabel("t (s)")
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    times = ", ".join(f"{traj.times[k]:.2g}" for k in frames)
    ax.set_title(f"snapshots at t = {times} s (light to dark)", fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.06, right=0.98, top=0.92, bottom=0.09)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
