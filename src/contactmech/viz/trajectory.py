"""Figures of simulated trajectories: centroid paths with body snapshots, and animations.

:func:`plot_trajectory` draws the static geometry, each body's centroid path and the body
outline at a few evenly spaced times (fading from light to dark); :func:`animate_trajectory`
writes a GIF with matplotlib's ``PillowWriter``. Equal aspect, metres on both axes.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from contactmech.dynamics.bodies import SHAPES, Body, ShapeType
from contactmech.dynamics.simulate import Scene, Trajectory
from contactmech.spatial import rot2

__all__ = ["animate_trajectory", "plot_trajectory"]

_STATIC_STYLE: dict[str, Any] = {"facecolor": "0.85", "edgecolor": "0.3", "hatch": "//"}


def _limits(scene: Scene, traj: Trajectory) -> tuple[float, float, float, float]:
    radii = np.array([b.shape.radius for b in scene.bodies])
    xy = traj.poses[:, :, :2]
    points = [
        (xy - radii[None, :, None]).reshape(-1, 2),
        (xy + radii[None, :, None]).reshape(-1, 2),
    ]
    if scene.robots:  # arms
        from contactmech.viz.robots import robot_points

        points.append(robot_points(scene, traj))
    everything = np.vstack(points)
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    for geometry in scene.static:
        if geometry.shape is not None:
            verts = geometry.shape.vertices + geometry.point
            lo = np.minimum(lo, verts.min(axis=0))
            hi = np.maximum(hi, verts.max(axis=0))
    pad = 0.15 * float(max(hi - lo)) + 0.05
    return lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad


def _clip_box(box: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The part of polygon ``box (N, 2)`` where ``(x - point) . normal <= 0``."""
    out = []
    d = (box - point) @ normal
    for i in range(len(box)):
        j = (i + 1) % len(box)
        if d[i] <= 0:
            out.append(box[i])
        if (d[i] < 0 < d[j]) or (d[j] < 0 < d[i]):
            out.append(box[i] + (box[j] - box[i]) * (d[i] / (d[i] - d[j])))
    return np.array(out).reshape(-1, 2)


def _draw_static(ax: Axes, scene: Scene, limits: tuple[float, float, float, float]) -> None:
    x0, x1, y0, y1 = limits
    box = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    for geometry in scene.static:
        if geometry.type is ShapeType.HALFPLANE:
            region = _clip_box(box, geometry.point, geometry.normal)
            if len(region) >= 3:
                ax.add_patch(Polygon(region, closed=True, **_STATIC_STYLE))
        elif geometry.shape is not None:
            ax.add_patch(
                Polygon(geometry.shape.vertices + geometry.point, closed=True, **_STATIC_STYLE)
            )


def _circle_outline(body: Body, pose: np.ndarray, **style: Any) -> Any:
    return Circle(tuple(pose[:2]), body.shape.radius, fill=False, **style)


def _polygon_outline(body: Body, pose: np.ndarray, **style: Any) -> Any:
    return Polygon(body.world_vertices(pose), closed=True, fill=False, **style)


#: How each geometry of the shape table :data:`~contactmech.dynamics.bodies.SHAPES` is drawn.
GEOMETRY_OUTLINES: dict[ShapeType, Callable[..., Any]] = {
    ShapeType.CIRCLE: _circle_outline,
    ShapeType.POLYGON: _polygon_outline,
}

#: How each body shape type is drawn (derived from the shape table: a box as a polygon).
OUTLINES: dict[ShapeType, Callable[..., Any]] = {
    kind: GEOMETRY_OUTLINES[row.geometry] for kind, row in SHAPES.items() if row.body
}


def _body_patches(body: Body, pose: np.ndarray, color: Any, alpha: float) -> list[Any]:
    """Outline of ``body`` at ``pose`` plus a line showing its orientation."""
    center = pose[:2]
    heading = rot2(float(pose[2])) @ np.array([body.shape.radius, 0.0])
    outline = OUTLINES[body.shape.type](body, pose, color=color, alpha=alpha, lw=1.2)
    return [outline, (center, center + 0.8 * heading)]


def plot_trajectory(
    scene: Scene,
    traj: Trajectory,
    path: str | Path | None = None,
    snapshots: int = 6,
    title: str = "Simulated trajectory",
) -> Figure:
    """Centroid paths with ``snapshots`` outlines of every body; saved to ``path`` if given."""
    fig = Figure(figsize=(7.5, 5.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    limits = _limits(scene, traj)
    _draw_static(ax, scene, limits)
    colors = [f"C{i % 10}" for i in range(len(scene.bodies))]
    frames = np.unique(np.linspace(0, traj.steps, max(snapshots, 2)).round().astype(int))
    for i, body in enumerate(scene.bodies):
        ax.plot(
            traj.poses[:, i, 0],
            traj.poses[:, i, 1],
            color=colors[i],
            lw=1.0,
            label=f"{body.name} (centroid path)",
        )
        for rank, k in enumerate(frames):
            alpha = 0.25 + 0.75 * rank / max(len(frames) - 1, 1)
            outline, line = _body_patches(body, traj.poses[k, i], colors[i], alpha)
            ax.add_patch(outline)
            ax.plot(*np.array(line).T, color=colors[i], alpha=alpha, lw=0.8)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    times = ", ".join(f"{traj.times[k]:.2g}" for k in frames)
    ax.set_title(f"{title}\nsnapshots at t = {times} s (light to dark)", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def animate_trajectory(
    scene: Scene, traj: Trajectory, path: str | Path, fps: int = 25, max_frames: int = 150
) -> int:
    """Write an animated GIF of the trajectory (at most ``max_frames`` frames); returns frames."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig = Figure(figsize=(6.0, 4.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    limits = _limits(scene, traj)
    stride = max(1, round(1.0 / (fps * (traj.times[1] - traj.times[0]))) if traj.steps else 1)
    frames = np.arange(0, traj.steps + 1, stride)[:max_frames]

    _draw_static(ax, scene, limits)
    artists = []
    for i, body in enumerate(scene.bodies):
        outline, line = _body_patches(body, traj.poses[0, i], f"C{i % 10}", 1.0)
        ax.add_patch(outline)
        (heading,) = ax.plot(*np.array(line).T, color=f"C{i % 10}", lw=1.0)
        artists.append((body, outline, heading))
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("")

    def draw(k: int) -> list[Any]:
        for i, (body, outline, heading) in enumerate(artists):
            pose = traj.poses[k, i]
            outline.remove()
            outline, line = _body_patches(body, pose, f"C{i % 10}", 1.0)
            ax.add_patch(outline)
            artists[i] = (body, outline, heading)
            heading.set_data(*np.array(line).T)
        title.set_text(f"t = {traj.times[k]:.3f} s")
        return []

    animation = FuncAnimation(fig, draw, frames=frames.tolist(), blit=False)
    animation.save(str(path), writer=PillowWriter(fps=fps), dpi=80)
    return len(frames)
