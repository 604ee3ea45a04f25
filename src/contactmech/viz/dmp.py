"""Figures of Dynamic Movement Primitives: a demonstration and rollouts against time.

Call :func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing
this module in scripts that write files only.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_dmp"]

Rollout = tuple[np.ndarray, np.ndarray, np.ndarray]


def plot_dmp(
    demo_times: np.ndarray,
    demo_path: np.ndarray,
    rollouts: Mapping[str, Rollout],
    title: str = "",
) -> Figure:
    """One panel per dimension (position against time), plus the path in the plane for
    two dimensions.

    ``demo_times``: ``(T,)``; ``demo_path``: ``(T, n)``; ``rollouts``: label ->
    ``(times (N,), positions (N, n), velocities (N, n))`` as returned by
    :meth:`contactmech.control.DMP.rollout`.
    """
    n = demo_path.shape[1]
    panels = n + (1 if n == 2 else 0)
    fig, axes = plt.subplots(1, panels, figsize=(4.2 * panels, 3.4), squeeze=False)
    t0 = demo_times - demo_times[0]
    for d in range(n):
        ax = axes[0, d]
        ax.plot(t0, demo_path[:, d], "k--", lw=1.6, zorder=3, label="demonstration")
        for label, (times, pos, _) in rollouts.items():
            ax.plot(times, pos[:, d], lw=1.4, label=label)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"y{d + 1}")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    if n == 2:
        ax = axes[0, 2]
        ax.plot(demo_path[:, 0], demo_path[:, 1], "k--", lw=1.6, zorder=3, label="demonstration")
        for label, (_, pos, _) in rollouts.items():
            ax.plot(pos[:, 0], pos[:, 1], lw=1.4, label=label)
            ax.plot(pos[0, 0], pos[0, 1], "o", ms=4, color=ax.lines[-1].get_color())
        ax.set_xlabel("y1")
        ax.set_ylabel("y2")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
