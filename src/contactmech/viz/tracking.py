"""Figures of a tracked push: the true path, the vision fixes and the estimate with its
covariance ellipses.

Call :func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing
this module in scripts that write files only.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_tracked_push"]


def plot_tracked_push(
    times: np.ndarray,
    states: np.ndarray,
    vision: np.ndarray,
    means: np.ndarray,
    covariances: np.ndarray,
    dropout: np.ndarray,
    every: int = 25,
    title: str = "",
) -> Figure:
    """Left: the slider's path ``states[:, :2]`` ``(T, 2)``, the vision fixes ``vision``
    ``(T, 3)`` (NaN rows skipped), the estimate ``means`` ``(T, 4)`` and 2σ position ellipses
    of ``covariances`` ``(T, 4, 4)`` every ``every`` samples (red inside the ``dropout``
    ``(T,)`` mask). Right: position error of the estimate and of vision against time."""
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10.0, 4.5))
    ax.plot(states[:, 0], states[:, 1], "k-", lw=1, label="truth")
    seen = np.all(np.isfinite(vision), axis=1)
    ax.plot(vision[seen, 0], vision[seen, 1], ".", ms=2, color="0.6", label="vision")
    ax.plot(means[:, 0], means[:, 1], "-", lw=1, label="estimate")
    t = np.linspace(0.0, 2 * np.pi, 60)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    for k in range(0, len(times), every):
        vals, vecs = np.linalg.eigh(covariances[k, :2, :2])
        ring = means[k, :2] + 2.0 * circle @ (vecs * np.sqrt(np.maximum(vals, 0.0))).T
        ax.plot(ring[:, 0], ring[:, 1], "-", lw=0.8, color="tab:red" if dropout[k] else "tab:blue")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=8)
    err = np.linalg.norm(means[:, :2] - states[:, :2], axis=1)
    raw = np.linalg.norm(vision[:, :2] - states[:, :2], axis=1)
    ax2.plot(times[seen], 1000 * raw[seen], ".", ms=2, color="0.6", label="vision")
    ax2.plot(times, 1000 * err, "-", label="estimate")
    if dropout.any():
        ax2.axvspan(times[dropout][0], times[dropout][-1], color="tab:red", alpha=0.15,
                    label="vision dropout")  # fmt: skip
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("position error (mm)")
    ax2.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig
