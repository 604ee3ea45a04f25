"""Figures of planar pushing: slider, pusher, friction and motion cones, paths, limit surfaces.

:func:`plot_push_report` and :func:`write_push_figures` draw a
:class:`~contactmech.pushing.PushReport`. Call
:func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing this
module in scripts that write files only.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from contactmech.contact import contact_frame
from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceModel,
    limit_surface_wrench,
    twist_from_wrench,
)
from contactmech.pushing.motion_cone import friction_edges
from contactmech.pushing.report import PushReport
from contactmech.pushing.support import SupportKind, SupportRegion
from contactmech.pushing.trajectory import PushTrajectory
from contactmech.spatial import rot2

__all__ = [
    "animate_push",
    "plot_limit_surface",
    "plot_push",
    "plot_push_report",
    "write_push_figures",
]


def _outline(shape: SupportRegion) -> np.ndarray:
    if shape.kind is SupportKind.DISK:
        a = np.linspace(0, 2 * math.pi, 121)
        return shape.vertices[0] + shape.radius * np.column_stack([np.cos(a), np.sin(a)])
    return np.vstack([shape.vertices, shape.vertices[:1]])


def _placed(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return pose[:2] + points @ rot2(float(pose[2])).T


def _cone(
    ax: Any, apex: np.ndarray, dirs: np.ndarray, length: float, color: str, label: str
) -> None:
    tri = np.array([apex, apex + length * dirs[0], apex + length * dirs[1]])
    ax.fill(tri[:, 0], tri[:, 1], color=color, alpha=0.25, label=label)
    for d in dirs:
        ax.plot([apex[0], apex[0] + length * d[0]], [apex[1], apex[1] + length * d[1]], color=color)


def plot_push(
    shape: SupportRegion,
    ls: LimitSurface,
    contacts: np.ndarray,
    normals: np.ndarray,
    mu: float,
    velocity: np.ndarray,
    motion_cones: list[np.ndarray],
    title: str,
    trajectory: PushTrajectory | None = None,
    path: str | Path | None = None,
    stable_directions: list[tuple[float, float]] | None = None,
    arrow_label: str = "pusher velocity",
) -> Figure:
    """Slider with the pusher, friction cone(s) and motion cone(s); path with snapshots.

    ``motion_cones``: per contact, ``(2, 2)`` unit contact-point velocities (left, right).
    ``stable_directions``: intervals ``(β_min, β_max)`` (rad, slider frame) of pusher
    translations that push stably (two contacts), drawn as wedges at the pushers' midpoint.
    ``velocity`` ``(2,)`` is drawn as an arrow labelled ``arrow_label`` (a force under force
    control).
    """
    ncols = 2 if trajectory is not None and len(trajectory.times) > 1 else 1
    fig, axes = plt.subplots(1, ncols, figsize=(6.5 * ncols, 5.5), squeeze=False)
    ax = axes[0, 0]
    out = _outline(shape)
    ax.fill(out[:, 0], out[:, 1], color="0.85", label="slider")
    ax.plot(out[:, 0], out[:, 1], color="0.3")
    ax.plot(*ls.center, "k+", ms=10, label="centre of friction")
    size = shape.size
    for j, (p, n) in enumerate(zip(contacts, normals)):
        fdirs = (contact_frame(np.asarray(n, dtype=float)) @ friction_edges(mu)).T
        _cone(ax, p, fdirs, 0.6 * size, "tab:orange", "friction cone" if j == 0 else "")
        if j < len(motion_cones):
            _cone(ax, p, motion_cones[j], 0.9 * size, "tab:blue", "motion cone" if j == 0 else "")
        ax.plot(*p, "o", color="tab:red", ms=7, label="pusher contact" if j == 0 else "")
    v = np.asarray(velocity, dtype=float)
    vn = v / max(float(np.hypot(*v)), 1e-300)
    base = contacts.mean(axis=0)
    ax.annotate(
        "",
        xy=base + 0.8 * size * vn,
        xytext=base,
        arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 2},
    )
    ax.plot([], [], color="tab:red", label=arrow_label)
    for k, (lo, hi) in enumerate(stable_directions or []):
        arc = np.linspace(lo, hi, 40)
        wedge = np.vstack([base, base + 0.7 * size * np.column_stack([np.cos(arc), np.sin(arc)])])
        ax.fill(
            wedge[:, 0],
            wedge[:, 1],
            color="tab:green",
            alpha=0.3,
            label="stable pusher translations" if k == 0 else None,
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, slider frame)")
    ax.set_ylabel("y (m, slider frame)")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    if ncols == 2 and trajectory is not None:
        ax2 = axes[0, 1]
        poses = trajectory.poses
        cof = np.array([_placed(ls.center[None, :], q)[0] for q in poses])
        count = min(6, len(poses))
        for k, i in enumerate(np.linspace(0, len(poses) - 1, count).astype(int)):
            o = _placed(out, poses[i])
            ax2.plot(
                o[:, 0],
                o[:, 1],
                color=plt.cm.viridis(k / max(count - 1, 1)),
                label=f"t = {trajectory.times[i]:.2f} s",
            )
            ax2.plot(
                trajectory.pusher[i, :, 0], trajectory.pusher[i, :, 1], "o", color="tab:red", ms=4
            )
        ax2.plot(cof[:, 0], cof[:, 1], "k-", lw=1.2, label="centre of friction path")
        ax2.plot(
            trajectory.pusher[:, 0, 0],
            trajectory.pusher[:, 0, 1],
            ":",
            color="tab:red",
            label="pusher path",
        )
        ax2.set_aspect("equal")
        ax2.set_xlabel("x (m, world)")
        ax2.set_ylabel("y (m, world)")
        ax2.set_title(f"Trajectory ({trajectory.status.value})")
        ax2.legend(loc="best", fontsize=7)
        ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def plot_push_report(report: PushReport, title: str, path: str | Path | None = None) -> Figure:
    """:func:`plot_push` of everything a :class:`~contactmech.pushing.PushReport` found."""
    setup = report.setup
    force_control = setup.force is not None
    arrow = setup.force if force_control else setup.velocity
    assert arrow is not None
    return plot_push(
        setup.slider,
        setup.limit_surface,
        setup.points,
        setup.normals,
        setup.mu,
        arrow,
        list(report.motion_cones),
        title,
        report.trajectory,
        path,
        stable_directions=list(report.stable_set.intervals) if report.stable_set else [],
        arrow_label="pusher force" if force_control else "pusher velocity",
    )


def write_push_figures(report: PushReport, title: str, path: str | Path) -> list[str]:
    """The push figure at ``path`` and the limit surface at ``<stem>_limit_surface.png``."""
    path = Path(path)
    fig = plot_push_report(report, title, path)
    plt.close(fig)
    ls_path = path.with_name(f"{path.stem}_limit_surface.png")
    fig = plot_limit_surface(report.setup.limit_surface, ls_path, wrench_cone=report.wrench_cone)
    plt.close(fig)
    return [str(path), str(ls_path)]


def plot_limit_surface(
    ls: LimitSurface,
    path: str | Path | None = None,
    n: int = 24,
    wrench_cone: np.ndarray | None = None,
) -> Figure:
    """The exact limit surface (points ``W(v)`` over a grid of twists) and the ellipsoid.

    ``wrench_cone``: optional generators ``(k, 3)`` of the pusher's (composite) wrench cone
    about the centre of friction: drawn as rays to the surface of ``ls``'s model, with the
    surface normals there (the motion-cone twists, as in the notes' Figs. 2.18 and 2.19).
    """
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    u, w = np.meshgrid(np.linspace(0, 2 * math.pi, 2 * n), np.linspace(0.02, math.pi - 0.02, n))
    ex = ls.f_max * np.cos(u) * np.sin(w)
    ey = ls.f_max * np.sin(u) * np.sin(w)
    ez = ls.tau_max * np.cos(w)
    ax.plot_wireframe(ex, ey, ez, color="tab:blue", alpha=0.35, lw=0.6, label="ellipsoid")
    exact = ls.with_model(LimitSurfaceModel.EXACT)
    dirs = np.column_stack(
        [
            np.cos(u).ravel() * np.sin(w).ravel(),
            np.sin(u).ravel() * np.sin(w).ravel(),
            np.cos(w).ravel() / ls.c,
        ]
    )
    pts = np.array([limit_surface_wrench(exact, d) for d in dirs])
    ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=4, color="tab:red", label="exact")
    if wrench_cone is not None and len(wrench_cone):
        # each generator's ray meets the surface at W(v); v (the normal there) is its twist
        hits = [twist_from_wrench(ls, g) for g in np.asarray(wrench_cone, float)]
        ends = np.array([hit.wrench for hit in hits])
        arrow = 0.35 * ls.f_max
        for j, (end, hit) in enumerate(zip(ends, hits)):
            ax.plot(
                *np.column_stack([np.zeros(3), end]),
                color="tab:orange",
                lw=2,
                label="wrench cone" if j == 0 else None,
            )
            normal = hit.twist * np.array([1.0, 1.0, ls.c])
            tip = end + arrow * normal * np.array([1.0, 1.0, ls.c]) / max(
                float(np.linalg.norm(normal)), 1e-300
            )
            ax.plot(
                *np.column_stack([end, tip]),
                color="tab:green",
                lw=1.5,
                label="motion-cone twist (normal)" if j == 0 else None,
            )
        if len(ends) > 2:  # the cone's section on the surface, in order around its axis
            scaled = ends * ls.scale  # (f_x, f_y, τ / c): comparable units
            axis = scaled.mean(axis=0)
            basis = np.linalg.svd(axis[None, :])[2][1:]
            flat = (scaled - axis) @ basis.T
            ends = ends[np.argsort(np.arctan2(flat[:, 1], flat[:, 0]))]
            loop = np.vstack([ends, ends[:1]])
        else:
            loop = ends
        ax.plot(loop[:, 0], loop[:, 1], loop[:, 2], color="tab:orange", lw=1, ls="--")
    ax.set_xlabel("f_x (N)")
    ax.set_ylabel("f_y (N)")
    ax.set_zlabel("τ (N·m)")
    ax.set_title(
        f"Limit surface (μ f_n = {ls.f_max:.4g} N, c = {ls.c:.4g} m; cone on the {ls.model.value})"
        if wrench_cone is not None
        else f"Limit surface (μ f_n = {ls.f_max:.4g} N, c = {ls.c:.4g} m)"
    )
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def animate_push(
    shape: SupportRegion,
    trajectory: PushTrajectory,
    path: str | Path,
    fps: int = 20,
    dpi: int = 100,
) -> None:
    """Write a GIF of the slider and pusher over the trajectory (at most ~40 frames).

    The frame is ``4.8 x 4.2`` inches at ``dpi`` (480 x 420 pixels by default), laid out so
    that the axis labels stay inside it; matplotlib draws the axes once and Pillow the
    frames (:func:`contactmech.viz.animate.write_gif`).
    """
    from contactmech.viz.animate import Painter, write_gif

    out = _outline(shape)
    fig = Figure(figsize=(4.8, 4.2))
    ax = fig.add_subplot(1, 1, 1)
    every = max(1, math.ceil(len(trajectory.times) / 40))
    frames = list(range(0, len(trajectory.times), every))
    allpts = np.vstack(
        [_placed(out, q) for q in trajectory.poses[frames]] + [trajectory.pusher.reshape(-1, 2)]
    )
    pad = 0.1 * shape.size
    ax.set_xlim(allpts[:, 0].min() - pad, allpts[:, 0].max() + pad)
    ax.set_ylim(allpts[:, 1].min() - pad, allpts[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(" ")
    ax.grid(True, alpha=0.3)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5))
    fig.tight_layout()

    def frame(i: int) -> Any:
        def paint(p: Painter) -> None:
            p.polygon(_placed(out, trajectory.poses[i]), "0.2")
            p.dots(trajectory.pusher[i], "tab:red", size=4)
            p.text((8, 4), f"t = {trajectory.times[i]:.2f} s")

        return paint

    write_gif(fig, ax, [frame(i) for i in frames], path, fps=fps, dpi=dpi)
