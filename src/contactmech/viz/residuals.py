"""The scale figure: a pile of bodies at its last step beside the per-step residual of the
contact answer (``Trajectory.lcp_residuals``) against the tolerance, coloured by the method
that answered (``Trajectory.lcp_methods``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from contactmech.dynamics.simulate import Scene, Trajectory
from contactmech.viz.trajectory import _body_patches, _draw_static, _limits

__all__ = ["plot_pile_residuals"]


def plot_pile_residuals(scene: Scene, traj: Trajectory, path: str | Path, title: str = "") -> Path:
    """Write the figure to ``path`` (PNG): the bodies at the last step (left) and
    ``lcp_residuals`` per step on a log scale with ``lcp_tolerance`` dashed (right)."""
    fig = Figure(figsize=(10.0, 4.0))
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.2, 1.0]})
    limits = _limits(scene, traj)
    _draw_static(left, scene, limits)
    for i, body in enumerate(scene.bodies):
        outline, (a, b) = _body_patches(body, traj.poses[-1, i], f"C{i % 10}", 0.8)
        left.add_patch(outline)
        left.plot([a[0], b[0]], [a[1], b[1]], color=f"C{i % 10}", lw=0.6)
    left.set_xlim(limits[0], limits[1])
    left.set_ylim(limits[2], limits[3])
    left.set_aspect("equal")
    left.set_title(f"{len(scene.bodies)} bodies at t = {traj.times[-1]:.3g} s")
    steps = np.arange(1, traj.steps + 1)
    floor = 1e-17  # rounding-level residuals (Lemke's) drawn at the bottom of the scale
    shown = np.maximum(traj.lcp_residuals, floor)
    for k, name in enumerate(sorted(set(traj.lcp_methods.tolist()))):
        mask = traj.lcp_methods == name
        right.semilogy(steps[mask], shown[mask], ".", ms=3, color=f"C{k}", label=name)
    right.axhline(traj.lcp_tolerance, ls="--", color="k", lw=1.0, label="tolerance")
    right.set_xlabel("step")
    right.set_ylabel("natural-map residual")
    right.legend(loc="best", fontsize=8)
    right.set_title("residual of each step's answer")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(str(path), dpi=90)
    return Path(path)
