"""Figures of 3-D simulations: wireframes, paths, heights, energy and contacts; GIFs.

:func:`plot_spatial_panels` draws the bodies' centre paths and their first and last
wireframes on 3-D axes, beside the heights, the energy and the contact count against time
(the planar :func:`~contactmech.viz.trajectory_panels.plot_trajectory_panels`' panels).
:func:`animate_spatial` writes a GIF in an oblique projection (the ground grid is drawn once,
each frame paints the wireframes: :func:`contactmech.viz.animate.write_gif`).
Select a backend (``matplotlib.use("Agg")``) before importing this module in scripts.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from contactmech.dynamics.simulate import Trajectory
from contactmech.dynamics.spatial_bodies import SpatialShape, SpatialShapeType
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.spatial import quaternion_to_matrix
from contactmech.viz.animate import Painter, frame_indices, write_gif

__all__ = ["animate_spatial", "plot_spatial_panels", "project", "wireframe"]

_CIRCLE = np.linspace(0.0, 2.0 * np.pi, 25)


def _ring(radius: float, z: float) -> np.ndarray:
    return np.column_stack([radius * np.cos(_CIRCLE), radius * np.sin(_CIRCLE), np.full(25, z)])


def wireframe(shape: SpatialShape, pose: np.ndarray) -> list[np.ndarray]:
    """Polylines ``(k, 3)`` (world) outlining ``shape`` at ``pose (7,)``: a box's 12 edges, a
    sphere's three great circles, a capsule's or cylinder's two rims and four sides, a
    mesh's hull edges, each part of a compound."""
    R = quaternion_to_matrix(pose[3:])
    return [line @ R.T + pose[:3] for line in _outline(shape)]


def _outline(shape: SpatialShape) -> list[np.ndarray]:
    """:func:`wireframe`'s polylines in the body frame."""
    lines: list[np.ndarray] = []
    if shape.type is SpatialShapeType.BOX:
        h = 0.5 * shape.size
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
        for i in range(8):
            for j in range(i + 1, 8):
                if np.count_nonzero(corners[i] != corners[j]) == 1:
                    lines.append(corners[[i, j]])
    elif shape.type is SpatialShapeType.MESH:
        lines += [shape.vertices[list(edge)] for edge in shape.edges]
    elif shape.type is SpatialShapeType.COMPOUND:
        for part in shape.parts:
            lines += [line @ part.rotation.T + part.position for line in _outline(part.shape)]
    elif shape.type is SpatialShapeType.SPHERE:
        ring = _ring(shape.radius, 0.0)
        lines += [ring, ring[:, [0, 2, 1]], ring[:, [2, 0, 1]]]
    else:  # capsule or cylinder: rims at +-length/2 and four side lines
        half = 0.5 * shape.length
        lines += [_ring(shape.radius, -half), _ring(shape.radius, half)]
        for a in (0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi):
            x, y = shape.radius * np.cos(a), shape.radius * np.sin(a)
            lines.append(np.array([[x, y, -half], [x, y, half]]))
    return lines


def project(points: np.ndarray, azimuth: float = np.radians(35.0)) -> np.ndarray:
    """The oblique view of the GIFs: world ``(k, 3)`` -> drawing ``(k, 2)`` (``z`` up, the
    ``x``-``y`` plane turned by ``azimuth`` and foreshortened by half).

    >>> project(np.array([[0.0, 0.0, 1.0]])).tolist()
    [[0.0, 1.0]]
    """
    c, s = np.cos(azimuth), np.sin(azimuth)
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    return np.column_stack([c * x - s * y, z + 0.5 * (s * x + c * y)])


def plot_spatial_panels(
    scene: SpatialScene, traj: Trajectory, path: str | Path, title: str = ""
) -> Path:
    """Write a PNG: 3-D paths and wireframes (first grey, last coloured), heights, energy
    and contact counts against time."""
    fig = Figure(figsize=(12, 8))
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    colors = [f"C{i % 10}" for i in range(len(scene.bodies))]
    for i, (body, color) in enumerate(zip(scene.bodies, colors, strict=True)):
        centre = traj.poses[:, i, :3]
        ax3.plot(centre[:, 0], centre[:, 1], centre[:, 2], color=color, lw=1, label=body.name)
        for k, shade in ((0, "0.7"), (-1, color)):
            for line in wireframe(body.shape, traj.poses[k, i]):
                ax3.plot(line[:, 0], line[:, 1], line[:, 2], color=shade, lw=0.8)
    span = traj.poses[:, :, :3].reshape(-1, 3)
    extent = np.maximum(
        span.max(axis=0) - span.min(axis=0),
        2.0 * max(b.shape.bounding_radius for b in scene.bodies),
    )
    ax3.set_box_aspect(tuple(float(e) for e in extent))
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title(title or "bodies")
    if len(scene.bodies) <= 10:
        ax3.legend(loc="upper left", fontsize="small")
    panels = (
        (2, "height z (m)", [traj.poses[:, i, 2] for i in range(len(scene.bodies))]),
        (3, "energy (J)", [traj.energy]),
        (4, "contacts (start of each step)", [traj.contact_counts]),
    )
    for slot, label, series in panels:
        ax = fig.add_subplot(2, 2, slot)
        for j, values in enumerate(series):
            times = traj.times[: len(values)]
            ax.plot(times, values, color=colors[j] if len(series) > 1 else "k", lw=1)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=100)
    return out


def animate_spatial(
    scene: SpatialScene,
    traj: Trajectory,
    path: str | Path,
    fps: float = 20.0,
    max_frames: int = 200,
) -> int:
    """Write a GIF of the run in the oblique :func:`project` view; returns the frame count."""
    points = np.concatenate(
        [
            np.concatenate(wireframe(b.shape, traj.poses[k, i]))
            for k in (0, -1)
            for i, b in enumerate(scene.bodies)
        ]
        + [traj.poses[:, :, :3].reshape(-1, 3)]
    )
    low, high = points.min(axis=0), points.max(axis=0)
    pad = 0.2 * float(np.max(high - low)) + 1e-3
    fig = Figure(figsize=(6, 5))
    ax = fig.add_subplot(1, 1, 1)
    for x in np.linspace(low[0] - pad, high[0] + pad, 9):
        g = project(np.array([[x, low[1] - pad, 0.0], [x, high[1] + pad, 0.0]]))
        ax.plot(g[:, 0], g[:, 1], color="0.85", lw=0.8)
    for y in np.linspace(low[1] - pad, high[1] + pad, 9):
        g = project(np.array([[low[0] - pad, y, 0.0], [high[0] + pad, y, 0.0]]))
        ax.plot(g[:, 0], g[:, 1], color="0.85", lw=0.8)
    corners = project(
        np.array(
            [
                [x, y, z]
                for x in (low[0] - pad, high[0] + pad)
                for y in (low[1] - pad, high[1] + pad)
                for z in (min(low[2], 0.0), high[2] + pad)
            ]
        )
    )
    ax.set_xlim(corners[:, 0].min(), corners[:, 0].max())
    ax.set_ylim(corners[:, 1].min(), corners[:, 1].max())
    ax.set_aspect("equal")
    ax.set_axis_off()
    colors = [f"C{i % 10}" for i in range(len(scene.bodies))]

    def frame(k: int) -> object:
        def paint(p: Painter) -> None:
            for i, body in enumerate(scene.bodies):
                for line in wireframe(body.shape, traj.poses[k, i]):
                    p.line(project(line), colors[i], width=2)
            p.text((8, 8), f"t = {traj.times[k]:.2f} s", size=14)

        return paint

    frames = [frame(int(k)) for k in frame_indices(traj.times, fps, max_frames)]
    return write_gif(fig, ax, frames, path, fps=fps)  # type: ignore[arg-type]
