"""The figure of ``contactmech perceive``: the depth image, the segmentation, the fitted models.

Call :func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing
this module in scripts that write files only.
"""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_perception"]


def plot_perception(scene: Any, out: Any) -> Figure:
    """Three panels: the depth image (m, 0 = no return), the pixels of the table and of each
    cluster, and the cloud seen from above with the fitted models' surface samples."""
    from contactmech.perception.icp import pose_model

    cam = scene.camera
    fig = plt.figure(figsize=(15, 4.6))
    ax = fig.add_subplot(1, 3, 1)
    shown = np.where(out.depth > 0, out.depth, np.nan)
    im = ax.imshow(shown, cmap="viridis")
    fig.colorbar(im, ax=ax, label="depth (m)")
    ax.set_title("depth image")
    labels = np.full(out.depth.shape, np.nan)
    v, u = np.nonzero(out.depth > 0)
    if out.table is not None and out.table.success:
        labels[v[out.table.inliers], u[out.table.inliers]] = 0
    for k, idx in enumerate(out.clusters):
        labels[v[idx], u[idx]] = k + 1
    ax = fig.add_subplot(1, 3, 2)
    ax.imshow(labels, cmap="tab10", vmin=0, vmax=9, interpolation="nearest")
    ax.set_title(f"table (blue) and {len(out.clusters)} clusters")
    ax = fig.add_subplot(1, 3, 3)
    step = max(1, len(out.cloud) // 20000)
    ax.plot(out.cloud[::step, 0], out.cloud[::step, 1], ",", color="0.6")
    names = [o.name for o in scene.objects]
    for o in out.objects:
        model = pose_model(scene.objects[names.index(o.name)].mesh, samples=800)
        T = o.result.pose
        pts = model.points @ T[:3, :3].T + T[:3, 3]
        ax.plot(pts[:, 0], pts[:, 1], ".", ms=1.5, label=f"{o.name} ({o.result.status.value})")
        for g in o.grasps[:1]:
            ax.plot(g.points[:, 0], g.points[:, 1], "k-o", ms=4)
    ax.plot(*cam.center[:2], "k^", label="camera")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("cloud and fitted models (top view)")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig
