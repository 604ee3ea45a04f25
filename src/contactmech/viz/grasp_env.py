"""The ``rgb_array`` frame of ``contactmech/PlanarGrasp-v0``: the polygon and the fingers.

Drawn like the grasp figures (:mod:`~contactmech.viz.grasp`): the object's outline in black,
after a step the two contacts as dots with their inward normals, green when the grasp was in
robust force closure, red otherwise, and its quality at the top left.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.viz.animate import Painter
from contactmech.viz.env_frames import FrameCanvas

__all__ = ["grasp_frame"]


def grasp_frame(env: Any, canvas: FrameCanvas | None) -> tuple[np.ndarray, FrameCanvas]:
    """The frame of a :class:`~contactmech.envs.planar_grasp.PlanarGraspEnv` ``(H, W, 3)``
    and its canvas (``canvas``: the one of this episode's object, or None to draw it)."""
    obj = env.object
    c, b = obj.centroid, 1.3 * env.bound
    outline = np.vstack([obj.vertices, obj.vertices[:1]])

    def static(ax: Any) -> None:
        ax.fill(*outline.T, color="0.85")
        ax.plot(*outline.T, color="black", lw=1.2)

    if canvas is None:
        canvas = FrameCanvas((c[0] - b, c[0] + b, c[1] - b, c[1] + b), static, "PlanarGrasp")
    last = env.last

    def paint(p: Painter) -> None:
        if last is None:
            return
        color = "tab:green" if last["is_success"] else "tab:red"
        arrow = 0.25 * env.bound
        for point, normal in zip(last["points"], last["normals"]):
            p.line([point - arrow * normal, point], color, width=3)
            p.dots(point[None, :], color, size=4.0)
        p.text((6, 4), f"quality {last['quality']:.3g}", size=11)

    return canvas.frame(paint), canvas
