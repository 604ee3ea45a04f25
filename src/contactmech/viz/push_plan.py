"""Figure of a push plan: the slider's path with snapshots, the faces used, obstacles, goal.

Left: the world plane with the obstacles (grey), the start (solid) and goal (dashed)
outlines, the planned path of the slider-frame origin, the replayed path (dotted, exact
limit surface) and slider snapshots coloured by the face being pushed, each with its pusher
contact (a dot) and pushing direction (an arrow). Right: the pusher velocity ``(v_n, v_t)``
(contact frame) and the contact offset ``p_y`` against time.

:func:`plot_push_primitives`: the planner's building blocks on their own -- each sticking
primitive held for a while from the origin (its exact arc, ``pose ∘ exp(t ξ)``), with
slider snapshots and the pusher contact, coloured by face.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from contactmech.planning.obstacles import CircleObstacle, Obstacle
from contactmech.planning.push.connect import se2_poses
from contactmech.planning.push.plan import PushPlan
from contactmech.planning.push.primitives import Primitive
from contactmech.pushing.support import SupportRegion

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["FACE_COLORS", "plot_push_plan", "plot_push_primitives"]

#: One colour per face.
FACE_COLORS = {"left": "tab:blue", "right": "tab:orange", "top": "tab:green", "bottom": "tab:red"}


def _placed(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return pose[:2] + points @ np.array([[c, s], [-s, c]])


def _closed(points: np.ndarray) -> np.ndarray:
    return np.vstack([points, points[:1]])


def plot_push_plan(
    plan: PushPlan,
    shape: SupportRegion,
    obstacles: Sequence[Obstacle] = (),
    title: str = "",
    snapshots: int = 14,
) -> Figure:
    """Draw ``plan`` (module docstring) for the slider outline ``shape`` among ``obstacles``."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon

    fig, (ax, side) = plt.subplots(
        1, 2, figsize=(11.0, 5.0), gridspec_kw={"width_ratios": [1.6, 1.0]}
    )
    verts = shape.vertices
    for obs in obstacles:
        if isinstance(obs, CircleObstacle):
            ax.add_patch(Circle(tuple(obs.center), obs.radius, color="0.6", zorder=1))
        else:
            ax.add_patch(Polygon(obs.vertices, closed=True, color="0.6", zorder=1))
    start, goal = _closed(_placed(verts, plan.start)), _closed(_placed(verts, plan.goal))
    ax.plot(*start.T, color="k", lw=1.6, label="start")
    ax.plot(*goal.T, color="k", lw=1.6, ls="--", label="goal")
    ax.plot(*plan.states[:, :2].T, color="k", lw=1.0, label="plan (slider origin)")
    ax.plot(*plan.replay_poses[:, :2].T, color="m", lw=1.4, ls=":", label="replay (exact)")
    count = len(plan.faces)
    picks = np.unique(np.linspace(0, count - 1, min(snapshots, count)).round().astype(int))
    size = shape.size
    faces = {s.primitive.face.name: s.primitive.face for s in plan.segments}
    for i in picks if count else ():
        face = faces[plan.faces[i]]
        pose = plan.states[i, :3]
        color = FACE_COLORS.get(face.name, "k")
        ax.plot(*_closed(_placed(verts, pose)).T, color=color, lw=0.8, alpha=0.7)
        point = _placed(face.point(plan.states[i, 3])[None, :], pose)[0]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        direction = np.array([[c, -s], [s, c]]) @ face.normal
        ax.plot(*point, "o", color=color, ms=3.5)
        ax.annotate(
            "",
            xy=tuple(point),
            xytext=tuple(point - 0.45 * size * direction),
            arrowprops={"arrowstyle": "->", "color": color, "lw": 1.0},
        )
    for name in dict.fromkeys(plan.faces):
        ax.plot([], [], color=FACE_COLORS.get(name, "k"), label=f"pushing {name}")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    err_mm, err_deg = plan.final_error[0] * 1e3, np.degrees(plan.final_error[1])
    head = f"{title}: " if title else ""
    ax.set_title(
        f"{head}{plan.status.value}, {len(plan.segments)} pushes; replay off by "
        f"{err_mm:.2g} mm, {err_deg:.2g}°",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="best")
    if count:
        t = plan.times
        side.step(t[:-1], plan.inputs[:, 0], where="post", label="v_n (m/s)")
        side.step(t[:-1], plan.inputs[:, 1], where="post", label="v_t (m/s)")
        side.plot(t, plan.states[:, 3], label="p_y (m)")
        edges = [0, *[i + 1 for i in range(count - 1) if plan.faces[i + 1] != plan.faces[i]]]
        for k, lo in enumerate(edges):
            hi = edges[k + 1] if k + 1 < len(edges) else count
            side.axvspan(t[lo], t[hi], color=FACE_COLORS.get(plan.faces[lo], "k"), alpha=0.12, lw=0)
        side.legend(fontsize=7)
    side.set_xlabel("t (s)")
    side.set_title("pusher input (v_n, v_t), offset p_y; shading: face", fontsize=9)
    fig.tight_layout()
    return fig


def plot_push_primitives(
    primitives: Sequence[Primitive],
    shape: SupportRegion,
    duration: float,
    title: str = "",
    snapshots: int = 4,
    samples: int = 60,
) -> Figure:
    """Each primitive held for ``duration`` (s) from the pose ``(0, 0, 0)``: the path of the
    slider-frame origin, the exact arc ``se2_poses(0, twist, t)``, with ``snapshots``
    outlines of ``shape`` and the pusher contact (a dot), coloured by face (one line per
    primitive, labelled ``face:kind``).

    >>> from contactmech.pushing import box_support, limit_surface
    >>> from contactmech.planning.push.primitives import push_primitives, slider_faces
    >>> box = box_support(0.09, 0.09)
    >>> left = {"left": slider_faces(box)["left"]}
    >>> prims = push_primitives(limit_surface(box, 0.35, 10.33), left, 0.3, 0.05)
    >>> fig = plot_push_primitives(prims, box, 2.0)
    >>> [str(line.get_label()) for line in fig.axes[0].get_lines()[:3]]
    ['left:straight', 'left:ccw', 'left:cw']
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.6, 4.6))
    times = np.linspace(0.0, float(duration), max(samples, 2))
    paths = [se2_poses(np.zeros(3), prim.twist, times) for prim in primitives]
    styles = {"straight": "-", "ccw": "--", "cw": "-."}
    for prim, path in zip(primitives, paths):
        color = FACE_COLORS.get(prim.face.name, "k")
        ax.plot(*path[:, :2].T, styles.get(prim.kind, "-"), color=color, lw=1.5, label=prim.label)
    verts = shape.vertices
    picks = np.unique(np.linspace(0, len(times) - 1, max(snapshots, 2)).round().astype(int))
    for prim, path in zip(primitives, paths):
        color = FACE_COLORS.get(prim.face.name, "k")
        for k in picks[1:]:
            ax.plot(*_closed(_placed(verts, path[k])).T, color=color, lw=0.7, alpha=0.5)
            ax.plot(*_placed(prim.point[None, :], path[k])[0], "o", color=color, ms=3)
    ax.plot(*_closed(verts).T, color="k", lw=1.4, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(title or f"sticking primitives held for {duration:g} s", fontsize=9)
    fig.tight_layout()
    return fig
