"""Figures of closed-loop pushing: the reference, the tracked path, errors and modes.

:func:`plot_push_tracking`: left, the world plane with the reference path of the slider
frame's origin (dashed), the tracked path (solid), slider snapshots with the pusher contact
(red dots); right, the position and heading errors against time and, below, the contact mode
applied at each step. :func:`plot_tracking_errors`: the position error against time of
several runs on one axis (the same reference under different plants, say).
:func:`animate_push_tracking`: a GIF of the slider and pusher over the
reference. Select a backend (``contactmech.cli._common.use_agg_backend``) before importing
this module in scripts that only write files.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from contactmech.control.push.loop import PushTracking
from contactmech.control.push.mpc import wrap_angle
from contactmech.pushing.pusher_slider import PusherSliderMode
from contactmech.pushing.support import SupportRegion

__all__ = ["animate_push_tracking", "plot_push_tracking", "plot_tracking_errors"]

_MODE_ROWS = {m.value: i for i, m in enumerate(PusherSliderMode)}
_MODE_COLORS = {"sticking": "tab:green", "sliding_up": "tab:orange", "sliding_down": "tab:purple"}


def _placed(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    return pose[:2] + points @ np.array([[c, s], [-s, c]])


def _outline(shape: SupportRegion) -> np.ndarray:
    return np.vstack([shape.vertices, shape.vertices[:1]])


def plot_push_tracking(
    run: PushTracking,
    shape: SupportRegion,
    title: str = "",
    path: str | Path | None = None,
    snapshots: int = 12,
) -> Figure:
    """The figure of a closed-loop run (module docstring); saved to ``path`` when given."""
    fig = Figure(figsize=(11.0, 5.2))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.25, 1.0), height_ratios=(1.6, 1.0))
    ax = fig.add_subplot(grid[:, 0])
    ax.plot(*run.reference[:, :2].T, "--", color="0.45", lw=1.2, label="reference")
    ax.plot(*run.states[:, :2].T, color="tab:blue", lw=1.5, label="slider (tracked)")
    outline = _outline(shape)
    picks = np.unique(np.linspace(0, len(run.times) - 1, max(snapshots, 2)).round().astype(int))
    for k in picks:
        ax.plot(*_placed(outline, run.reference[k]).T, color="0.7", lw=0.8)
        ax.plot(*_placed(outline, run.states[k]).T, color="tab:blue", lw=0.9, alpha=0.8)
    ax.plot(*run.pusher[picks].T, "o", color="tab:red", ms=3.5, label="pusher")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title or "push-mpc")
    err = fig.add_subplot(grid[0, 1])
    pos = np.hypot(*(run.states[:, :2] - run.reference[:, :2]).T)
    ang = np.degrees(np.abs(wrap_angle(run.states[:, 2] - run.reference[:, 2])))
    err.plot(run.times, 1e3 * pos, color="tab:blue", label="position error (mm)")
    err.set_ylabel("position error (mm)")
    err.set_ylim(bottom=0.0)
    twin = err.twinx()
    twin.plot(run.times, ang, color="tab:red", lw=1.0, label="heading error (deg)")
    twin.set_ylabel("heading error (deg)")
    twin.set_ylim(bottom=0.0)
    tr = run.tracking
    err.set_title(
        f"RMS {1e3 * tr.rms_position:.2f} mm; final {1e3 * tr.final_position_error:.2f} mm, "
        f"{math.degrees(tr.final_angle_error):.2f}°",
        fontsize=9,
    )
    err.grid(True, alpha=0.3)
    lines = err.get_lines() + twin.get_lines()
    err.legend(lines, [str(line.get_label()) for line in lines], fontsize=8, loc="upper right")
    modes = fig.add_subplot(grid[1, 1], sharex=err)
    t_steps = run.times[:-1]
    for name, row in _MODE_ROWS.items():
        mask = np.array([m == name for m in run.modes], dtype=bool)
        if mask.any():
            modes.plot(t_steps[mask], np.full(mask.sum(), row), "|", ms=9, color=_MODE_COLORS[name])
    modes.set_yticks(list(_MODE_ROWS.values()), list(_MODE_ROWS))
    modes.set_ylim(-0.6, len(_MODE_ROWS) - 0.4)
    modes.set_xlabel("t (s)")
    modes.set_title("mode applied (cheapest QP's first step)", fontsize=9)
    modes.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def plot_tracking_errors(
    runs: Mapping[str, PushTracking], title: str = "", path: str | Path | None = None
) -> Figure:
    """The position error ``|(x, y) - (x*, y*)|`` (mm) of each run against time, one line per
    run labelled by its key and its RMS; saved to ``path`` when given.

    >>> from contactmech.pushing import box_support, limit_surface
    >>> from contactmech.pushing.pusher_slider import pusher_slider
    >>> from contactmech.control.push.loop import track_push
    >>> from contactmech.control.push.reference import LineReference
    >>> box = box_support(0.09, 0.09)
    >>> ls = limit_surface(box, 0.35, 10.33)
    >>> model = pusher_slider(ls, box, "left", 0.3)
    >>> run = track_push(model, ls, box, LineReference(model, 0.05, 0.0), duration=0.09)
    >>> fig = plot_tracking_errors({"the model as the plant": run})
    >>> [str(line.get_label()) for line in fig.axes[0].get_lines()]
    ['the model as the plant (RMS 0.00 mm)']
    """
    fig = Figure(figsize=(6.4, 3.4))
    ax = fig.add_subplot(1, 1, 1)
    for label, run in runs.items():
        err = np.hypot(*(run.states[:, :2] - run.reference[:, :2]).T)
        rms = 1e3 * run.tracking.rms_position
        ax.plot(run.times, 1e3 * err, lw=1.3, label=f"{label} (RMS {rms:.2f} mm)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("position error (mm)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title or "tracking error")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig


def animate_push_tracking(
    run: PushTracking,
    shape: SupportRegion,
    path: str | Path,
    fps: float = 20.0,
    max_frames: int = 80,
    dpi: float = 90.0,
) -> int:
    """GIF of the slider (blue), its reference pose (grey) and the pusher (red); frames."""
    from contactmech.viz.animate import Painter, frame_indices, write_gif

    fig = Figure(figsize=(5.2, 4.6))
    ax = fig.add_subplot(1, 1, 1)
    outline = _outline(shape)
    pts = np.vstack([run.reference[:, :2], run.states[:, :2]])
    pad = 1.2 * shape.size
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    ax.plot(*run.reference[:, :2].T, "--", color="0.6", lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(" ")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()

    def frame(k: int) -> Any:
        def paint(p: Painter) -> None:
            p.polygon(_placed(outline[:-1], run.reference[k]), "0.65", width=1)
            p.polygon(_placed(outline[:-1], run.states[k]), "tab:blue")
            p.dots(run.pusher[k][None, :], "tab:red", size=3.5)
            mode = run.modes[min(k, len(run.modes) - 1)] if run.modes else ""
            p.text((8, 4), f"t = {run.times[k]:.2f} s  {mode}")

        return paint

    indices = frame_indices(run.times, fps, max_frames)
    return write_gif(fig, ax, [frame(int(k)) for k in indices], path, fps=fps, dpi=dpi)
