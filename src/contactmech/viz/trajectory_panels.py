"""The ``simulate --plot`` figure: body snapshots beside height, speed, energy and contacts.

A vertical bounce is invisible in a picture of paths alone (the ball goes up and down the
same line), so :func:`plot_trajectory_panels` puts, beside the snapshot panel, each body's
height ``y(t)`` and speed ``|v(t)|``, the total energy (kinetic plus gravitational, J) and
the number of contacts in each step against time. In the snapshot panel a body's heading
is a dot inside its outline, on its body-fixed ``x`` axis: a heading line from the centroid
would continue the centroid path and make it look longer than it is.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from contactmech.dynamics.simulate import Scene, Trajectory
from contactmech.spatial import rot2
from contactmech.viz.animate import inner_radius
from contactmech.viz.trajectory import _body_patches, _draw_static, _limits

__all__ = ["draw_snapshots", "plot_trajectory_panels"]


def draw_snapshots(ax: Axes, scene: Scene, traj: Trajectory, snapshots: int = 6) -> np.ndarray:
    """Static geometry, centroid paths and ``snapshots`` outlines per body; returns the
    sample indices drawn (``(k,)``)."""
    limits = _limits(scene, traj)
    _draw_static(ax, scene, limits)
    frames = np.unique(np.linspace(0, traj.steps, max(snapshots, 2)).round().astype(int))
    for i, body in enumerate(scene.bodies):
        color = f"C{i % 10}"
        ax.plot(traj.poses[:, i, 0], traj.poses[:, i, 1], color=color, lw=1.0, label=body.name)
        reach = 0.6 * inner_radius(body.shape)
        for rank, k in enumerate(frames):
            alpha = 0.25 + 0.75 * rank / max(len(frames) - 1, 1)
            pose = traj.poses[k, i]
            ax.add_patch(_body_patches(body, pose, color, alpha)[0])  # the outline only
            dot = pose[:2] + rot2(float(pose[2])) @ np.array([reach, 0.0])
            ax.plot(*dot, "o", color=color, alpha=alpha, ms=2.5)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return frames


def plot_trajectory_panels(
    scene: Scene,
    traj: Trajectory,
    path: str | Path | None = None,
    snapshots: int = 6,
    title: str = "Simulated trajectory",
) -> Figure:
    """Snapshots (left) and ``y``, ``|v|``, energy and contact count against ``t`` (right).

    Saved to ``path`` (PNG, 110 dpi) if given.
    """
    fig = Figure(figsize=(12.0, 6.0))
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(4, 2, width_ratios=(1.45, 1.0), hspace=0.12, wspace=0.22)
    ax = fig.add_subplot(grid[:, 0])
    frames = draw_snapshots(ax, scene, traj, snapshots)
    times = ", ".join(f"{traj.times[k]:.2g}" for k in frames)
    ax.set_title(f"snapshots at t = {times} s (light to dark)", fontsize=9)
    ax.legend(loc="upper right", fontsize=8, title="centroid paths", title_fontsize=8)
    t = traj.times
    panels = [fig.add_subplot(grid[r, 1]) for r in range(4)]
    for r in range(1, 4):
        panels[r].sharex(panels[0])
    for i, name in enumerate(traj.names):
        color = f"C{i % 10}"
        panels[0].plot(t, traj.poses[:, i, 1], color=color, lw=1.0, label=name)
        speed = np.hypot(traj.twists[:, i, 0], traj.twists[:, i, 1])
        panels[1].plot(t, speed, color=color, lw=1.0)
    panels[2].plot(t, traj.energy, color="k", lw=1.0)
    panels[3].step(t[1:], traj.contact_counts, where="post", color="k", lw=1.0)
    panels[3].yaxis.set_major_locator(MaxNLocator(integer=True))
    panels[3].set_ylim(bottom=0)
    labels = ("height y (m)", "speed |v| (m/s)", "energy (J)", "contacts")
    for panel, label in zip(panels, labels):
        panel.set_ylabel(label, fontsize=8)
        panel.tick_params(labelsize=7)
        panel.grid(True, alpha=0.3)
    for panel in panels[:3]:
        panel.tick_params(labelbottom=False)
    panels[0].legend(loc="upper right", fontsize=7)
    panels[3].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=11)
    fig.subplots_adjust(left=0.06, right=0.98, top=0.92, bottom=0.09)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
