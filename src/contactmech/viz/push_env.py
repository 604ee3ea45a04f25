"""The ``rgb_array`` frame of ``contactmech/PushToPose-v0``: goal, slider and pusher.

Drawn like :func:`~contactmech.viz.push_mpc.plot_push_tracking`: the goal pose's outline
dashed grey (drawn once, with the axes), the slider's outline in blue and the pusher's contact
as a red dot, the step count at the top left.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from contactmech.viz.animate import Painter
from contactmech.viz.env_frames import FrameCanvas

__all__ = ["placed", "push_frame"]


def placed(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """Slider-frame ``points`` ``(k, 2)`` placed at ``pose`` ``(3,)``: ``p + R(θ) x``."""
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    return pose[:2] + points @ np.array([[c, s], [-s, c]])


def push_frame(env: Any, canvas: FrameCanvas | None) -> tuple[np.ndarray, FrameCanvas]:
    """The frame of a :class:`~contactmech.envs.push_to_pose.PushToPoseEnv` and the canvas
    (built on the first call of an episode, reused after)."""
    outline = np.vstack([env.problem.shape.vertices, env.problem.shape.vertices[:1]])
    if canvas is None:
        start = env.problem.initial_offset
        pad = 2.0 * env.problem.shape.size
        xs = [start[0], env.goal[0]]
        ys = [start[1], env.goal[1]]
        half = 0.5 * max(max(xs) - min(xs), max(ys) - min(ys)) + pad
        cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
        goal = placed(outline, env.goal)

        def static(ax: Any) -> None:
            ax.plot(*goal.T, "--", color="0.45", lw=1.2)
            ax.set_xlabel("x (m)", fontsize=8)
            ax.set_ylabel("y (m)", fontsize=8)

        canvas = FrameCanvas((cx - half, cx + half, cy - half, cy + half), static, "PushToPose")
    state = env.state
    pusher = placed(env.model.face.point(state[3])[None, :], state[:3])

    def paint(p: Painter) -> None:
        p.polygon(placed(outline[:-1], state[:3]), "tab:blue")
        p.dots(pusher, "tab:red", size=4.0)
        p.text((6, 4), f"step {env._steps}", size=11)

    return canvas.frame(paint), canvas
