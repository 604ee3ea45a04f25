"""Figure of planned grasps: the object's outline and the best grasps drawn on it."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from contactmech.grasp.objects import DiskObject, PolygonObject
from contactmech.grasp.synthesis import GraspPlan

__all__ = ["plot_grasp_plan"]


def plot_grasp_plan(plan: GraspPlan, show: int = 5) -> Figure:
    """The object of ``plan`` and its ``show`` best grasps: contact points, inward normals as
    arrows (length a tenth of the object's size), the jaw line of a parallel-jaw pair, and
    each grasp's rank and ``plan.metric`` value in the legend."""
    obj = plan.object
    if not isinstance(obj, (DiskObject, PolygonObject)):
        return _plot_solid_plan(plan, show)
    fig = Figure(figsize=(6.0, 5.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    if isinstance(obj, DiskObject):
        t = np.linspace(0.0, 2.0 * math.pi, 200)
        outline = obj.center + obj.radius * np.stack([np.cos(t), np.sin(t)], axis=1)
    else:
        outline = np.vstack([obj.vertices, obj.vertices[:1]])
    ax.fill(outline[:, 0], outline[:, 1], color="0.85", zorder=0)
    ax.plot(outline[:, 0], outline[:, 1], "-", color="0.3", lw=1.2)
    c = obj.centroid
    ax.plot([c[0]], [c[1]], "+", color="0.3", ms=8)
    arrow = 0.1 * obj.size
    for k, g in enumerate(plan.grasps[:show]):
        color = f"C{k}"
        p, n = g.points, g.normals
        if plan.gripper == "parallel-jaw":
            ax.plot(p[:, 0], p[:, 1], "--", color=color, lw=1.0)
        label = f"#{g.rank}: {plan.metric} = {g.quality[plan.metric]:.3g}"
        ax.plot(p[:, 0], p[:, 1], "o", color=color, ms=6, label=label)
        for q, m in zip(p, n):
            start = q - arrow * m
            ax.annotate("", xy=q, xytext=start, arrowprops={"arrowstyle": "->", "color": color})
    ax.set_aspect("equal")
    ax.margins(0.15)
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(
        f"{obj.name}: {plan.gripper}, μ = {plan.mu:g}, {plan.closed} of {plan.candidates} "
        "candidates in force closure",
        fontsize=9,
    )
    if plan.grasps:
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def _plot_solid_plan(plan: GraspPlan, show: int) -> Figure:
    """3-D axes: 1500 surface points of the solid (seed 0), the best grasps' contacts and
    jaw lines."""
    fig = Figure(figsize=(6.0, 5.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    obj = plan.object
    cloud, _ = obj.sample_boundary(1500, np.random.default_rng(0))
    ax.scatter(*cloud.T, s=1, color="0.6", alpha=0.5)
    for k, g in enumerate(plan.grasps[:show]):
        p = g.points
        label = f"#{g.rank}: {plan.metric} = {g.quality[plan.metric]:.3g}"
        ax.plot(*p.T, "o--" if plan.gripper == "parallel-jaw" else "o", color=f"C{k}", label=label)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_box_aspect(tuple(np.ptp(cloud, axis=0) + 1e-12))
    ax.set_title(
        f"{obj.name}: {plan.gripper}, μ = {plan.mu:g}, {plan.closed} of {plan.candidates} "
        "candidates in force closure",
        fontsize=9,
    )
    if plan.grasps:
        ax.legend(loc="upper left", fontsize=8)
    return fig
