"""The ``rgb_array`` frame of ``contactmech/ArmPush-v0``: floor, goal, box and arm.

Drawn like the robot figures (:mod:`~contactmech.viz.robots`): the floor as a grey line and
the goal's box outline dashed grey (drawn once, with the axes), the box in blue, the arm's
link outlines (:func:`~contactmech.viz.robots.arm_outlines`) in orange with its joints as
dots, the step count at the top left.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.viz.animate import Painter
from contactmech.viz.env_frames import FrameCanvas
from contactmech.viz.push_env import placed
from contactmech.viz.robots import arm_outlines

__all__ = ["arm_frame"]


def arm_frame(env: Any, canvas: FrameCanvas | None) -> tuple[np.ndarray, FrameCanvas]:
    """The frame of an :class:`~contactmech.envs.arm_push.ArmPushEnv` ``(H, W, 3)`` and its
    canvas (built on the first call of an episode, reused after)."""
    verts = env.box.shape.vertices
    outline = np.vstack([verts, verts[:1]])
    arm = env.arm
    if canvas is None:
        reach = float(arm.lengths.sum())
        x0, x1 = float(arm.base[0]) - 0.1, max(env.goal + 2 * env.half_width, 0.8 * reach)
        y1 = float(arm.base[1]) + 0.5 * reach
        goal = placed(outline, np.array([env.goal, env.pose[1], 0.0]))

        def static(ax: Any) -> None:
            ax.plot([x0, x1], [0.0, 0.0], color="0.5", lw=1.5)
            ax.plot(*goal.T, "--", color="0.45", lw=1.2)
            ax.set_xlabel("x (m)", fontsize=8)
            ax.set_ylabel("y (m)", fontsize=8)

        canvas = FrameCanvas((x0, x1, -0.05, y1), static, "ArmPush")
    pose, q, steps = env.pose.copy(), env.q.copy(), env._steps

    def paint(p: Painter) -> None:
        p.polygon(placed(verts, pose), "tab:blue")
        for link in arm_outlines(arm, q):
            p.polygon(link, "tab:orange")
        p.dots(arm.joint_positions(q)[:-1], "0.2", size=2.5)
        p.text((6, 4), f"step {steps}", size=11)

    return canvas.frame(paint), canvas
