"""Figures of identified models against their data: friction, limit surface, inertia, joint.

Call :func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing
this module in scripts that write files only.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

__all__ = ["plot_identification"]


def _friction(ax: Axes, log: Mapping[str, np.ndarray], est: Any) -> None:
    if "normal_force" in log:
        fn, ft = np.asarray(log["normal_force"]), np.abs(np.asarray(log["tangential_force"]))
    else:
        n = log["normal"] / np.linalg.norm(log["normal"], axis=1, keepdims=True)
        fn = np.einsum("ij,ij->i", log["force"], n)
        ft = np.linalg.norm(log["force"] - fn[:, None] * n, axis=1)
    ax.plot(fn, ft, ".", ms=4, label="samples")
    x = np.array([0.0, float(fn.max())])
    if np.isfinite(est.mu):
        ax.plot(x, est.mu * x, "-", label=f"μ = {est.mu:.4g} ± {est.std_error:.2g}")
    ax.set_xlabel("normal force (N)")
    ax.set_ylabel("tangential force (N)")
    ax.legend()


def _limit_surface(fig: Figure, log: Mapping[str, np.ndarray], est: Any) -> None:
    w = np.asarray(log["wrenches"])
    for k, (i, j, label) in enumerate([(0, 1, "f_y (N)"), (0, 2, "τ (N m)")]):
        ax = fig.add_subplot(1, 2, k + 1)
        ax.plot(w[:, i], w[:, j], ".", ms=3, color="0.5", label="pushes")
        if est.success:  # the fitted surface's slice through the origin of the third axis
            t = np.linspace(0.0, 2 * np.pi, 361)
            d = np.zeros((len(t), 3))
            d[:, i], d[:, j] = (
                np.cos(t) * est.f_max,
                np.sin(t) * (est.tau_max if j == 2 else est.f_max),
            )
            r = 1.0 / est.gauge(d)
            ax.plot(d[:, i] * r, d[:, j] * r, "-", label=f"{est.model.value} fit")
        ax.set_xlabel("f_x (N)")
        ax.set_ylabel(label)
        ax.set_aspect("auto")
        ax.legend(fontsize=8)


def _inertia(ax: Axes, est: Any) -> None:
    k = np.arange(len(est.base_names))
    ax.bar(k - 0.2, est.least_squares, 0.4, yerr=3 * est.std_error, capsize=3,
           label="least squares (± 3 s.e.)")  # fmt: skip
    ax.bar(k + 0.2, est.base_parameters, 0.4, label="consistent (SDP)")
    ax.set_xticks(k, est.base_names)
    ax.set_ylabel("base parameter (SI)")
    ax.legend()


def _articulation(fig: Figure, log: Mapping[str, np.ndarray], est: Any) -> None:
    ax = fig.add_subplot(projection="3d")
    p = np.asarray(log["poses"])[:, :3]
    ax.plot(p[:, 0], p[:, 1], p[:, 2], ".", ms=3, label="positions")
    if np.all(np.isfinite(est.axis)):
        base = est.point if np.all(np.isfinite(est.point)) else p.mean(axis=0)
        span = 0.5 * max(float(np.ptp(p, axis=0).max()), 0.1)
        line = base + np.outer([-span, span], est.axis)
        ax.plot(line[:, 0], line[:, 1], line[:, 2], "-", lw=2, label=f"{est.kind.value} axis")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend()


def plot_identification(
    problem: str, log: Mapping[str, np.ndarray], estimate: Any, title: str = ""
) -> Figure:
    """The data of an identification ``log`` and the fitted model ``estimate``.

    ``problem``: ``friction`` (tangential against normal force, the fitted cone edge),
    ``limit_surface`` (pushes and the fitted surface's slices ``τ = 0`` and ``f_y = 0``),
    ``inertia`` (base parameters: least squares with 3-s.e. bars beside the consistent
    estimate) or ``articulation`` (positions and the joint axis); ``log`` as in
    :mod:`contactmech.files.identify_file`.
    """
    fig = plt.figure(figsize=(9.0, 4.5))
    if problem == "friction":
        _friction(fig.add_subplot(), log, estimate)
    elif problem == "limit_surface":
        _limit_surface(fig, log, estimate)
    elif problem == "inertia":
        _inertia(fig.add_subplot(), estimate)
    else:
        _articulation(fig, log, estimate)
    fig.suptitle(f"{title}: {estimate.message}" if title else estimate.message, fontsize=9)
    fig.tight_layout()
    return fig
