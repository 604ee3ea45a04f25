"""Fast GIF animations: matplotlib draws the still parts once, Pillow draws each frame.

Re-rendering a whole matplotlib figure per frame (``FuncAnimation`` with ``PillowWriter``)
costs about 0.1-0.3 s a frame. Here the figure (axes, ticks, labels, static geometry) is
rendered once into a background image; every frame is a copy of it on which a
:class:`Painter` draws the moving outlines in data coordinates with ``PIL.ImageDraw``, a
millisecond or so per frame. :func:`write_gif` writes the frames; :func:`animate_scene` uses
it for a simulated :class:`~contactmech.dynamics.simulate.Trajectory`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from PIL import Image, ImageDraw, ImageFont

from contactmech.dynamics.bodies import SHAPES, ShapeType
from contactmech.dynamics.simulate import Scene, Trajectory
from contactmech.spatial import rot2

__all__ = [
    "Painter",
    "animate_scene",
    "frame_indices",
    "inner_radius",
    "render_background",
    "write_gif",
]


def _rgb(color: Any) -> tuple[int, int, int]:
    r, g, b = to_rgb(color)
    return round(255 * r), round(255 * g), round(255 * b)


class Painter:
    """Draws on one frame in the data coordinates of a matplotlib axes.

    ``to_pixels`` maps data points ``(k, 2)`` to image pixels ``(k, 2)`` (y down).
    """

    def __init__(self, image: Image.Image, to_pixels: Callable[[np.ndarray], np.ndarray]):
        self.image = image
        self.draw = ImageDraw.Draw(image)
        self.to_pixels = to_pixels

    def _xy(self, points: Any) -> list[tuple[float, float]]:
        px = self.to_pixels(np.atleast_2d(np.asarray(points, dtype=float)))
        return [(float(x), float(y)) for x, y in px]

    def polygon(self, vertices: Any, color: Any, width: int = 2) -> None:
        """Closed outline through ``vertices`` ``(k, 2)``."""
        xy = self._xy(vertices)
        self.draw.line(xy + xy[:1], fill=_rgb(color), width=width, joint="curve")

    def line(self, points: Any, color: Any, width: int = 2) -> None:
        """Open polyline through ``points`` ``(k, 2)``."""
        self.draw.line(self._xy(points), fill=_rgb(color), width=width)

    def circle(self, center: Any, radius: float, color: Any, width: int = 2) -> None:
        """Circle outline of data radius ``radius`` (an ellipse if the axes are not equal)."""
        c = np.asarray(center, dtype=float)
        (x0, y0), (x1, y1) = self._xy([c - radius, c + radius])
        box = (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))
        self.draw.ellipse(box, outline=_rgb(color), width=width)

    def dots(self, points: Any, color: Any, size: float = 4.0) -> None:
        """Filled dots of ``size`` pixels radius at ``points`` ``(k, 2)``."""
        for x, y in self._xy(points):
            self.draw.ellipse((x - size, y - size, x + size, y + size), fill=_rgb(color))

    def text(self, position: tuple[float, float], text: str, size: int = 14) -> None:
        """``text`` at pixel ``position`` (from the top left of the image)."""
        self.draw.text(position, text, fill=(0, 0, 0), font=_font(size))


def _font(size: int) -> Any:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: one bitmap size
        return ImageFont.load_default()


def render_background(
    fig: Figure, ax: Any, dpi: float = 100.0
) -> tuple[Image.Image, Callable[[np.ndarray], np.ndarray]]:
    """``fig`` rendered once as an RGB image, and the map of ``ax``'s data points ``(k, 2)``
    to its pixels (y down): what a :class:`Painter` of each frame needs."""
    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    background = Image.fromarray(np.asarray(canvas.buffer_rgba())[:, :, :3].copy())
    height = background.height
    transform = ax.transData

    def to_pixels(points: np.ndarray) -> np.ndarray:
        px = transform.transform(points)
        return np.column_stack([px[:, 0], height - px[:, 1]])

    return background, to_pixels


def write_gif(
    fig: Figure,
    ax: Any,
    frames: Sequence[Callable[[Painter], None]],
    path: str | Path,
    fps: float = 20.0,
    dpi: float = 100.0,
) -> int:
    """Render ``fig`` once, then one GIF frame per callable of ``frames``; returns the count.

    Each callable draws its frame with the :class:`Painter` it is given (data coordinates of
    ``ax``). The GIF loops forever, one frame every ``1/fps`` s.
    """
    background, to_pixels = render_background(fig, ax, dpi)
    images = []
    for paint in frames:
        image = background.copy()
        paint(Painter(image, to_pixels))
        images.append(image.quantize(colors=64, method=Image.Quantize.MEDIANCUT))
    if not images:
        raise ValueError("write_gif needs at least one frame")
    images[0].save(
        str(path),
        save_all=True,
        append_images=images[1:],
        duration=max(round(1000.0 / fps), 20),
        loop=0,
        optimize=False,
    )
    return len(images)


def frame_indices(times: np.ndarray, fps: float, max_frames: int) -> np.ndarray:
    """Sample indices of ``times`` (increasing) about ``1/fps`` s apart, at most ``max_frames``.

    The last sample is always included.

    >>> frame_indices(np.linspace(0.0, 1.0, 101), fps=10, max_frames=100).tolist()
    [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100]
    """
    n = len(times)
    if n <= 1:
        return np.zeros(min(n, 1), dtype=int)
    span = float(times[-1] - times[0])
    count = int(min(max_frames, max(2, round(span * fps) + 1), n))
    return np.unique(np.linspace(0, n - 1, count).round().astype(int))


def animate_scene(
    scene: Scene,
    traj: Trajectory,
    path: str | Path,
    fps: float = 20.0,
    max_frames: int = 120,
    size: tuple[float, float] = (6.0, 4.5),
    dpi: float = 80.0,
) -> int:
    """GIF of a simulated trajectory: static geometry once, bodies per frame; returns frames.

    One frame every ``1/fps`` s of simulated time (at most ``max_frames``), each body's
    outline with a dot marking its body-fixed ``x`` axis, and the time at the top left.
    """
    from contactmech.viz.trajectory import _draw_static, _limits

    fig = Figure(figsize=size)
    ax = fig.add_subplot(1, 1, 1)
    limits = _limits(scene, traj)
    _draw_static(ax, scene, limits)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(" ")
    fig.tight_layout()
    colors = [f"C{i % 10}" for i in range(len(scene.bodies))]

    def frame(k: int) -> Callable[[Painter], None]:
        def paint(p: Painter) -> None:
            for i, body in enumerate(scene.bodies):
                pose = traj.poses[k, i]
                if SHAPES[body.shape.type].geometry is ShapeType.CIRCLE:
                    p.circle(pose[:2], body.shape.radius, colors[i])
                else:
                    p.polygon(body.world_vertices(pose), colors[i])
                inner = inner_radius(body.shape)
                marker = pose[:2] + rot2(float(pose[2])) @ np.array([0.6 * inner, 0.0])
                p.dots(marker[None, :], colors[i], size=2.5)
            if scene.robots:  # arms
                from contactmech.viz.robots import paint_robots

                paint_robots(p, scene, traj, k)
            p.text((8, 4), f"t = {traj.times[k]:.2f} s")

        return paint

    indices = frame_indices(traj.times, fps, max_frames)
    return write_gif(fig, ax, [frame(int(k)) for k in indices], path, fps=fps, dpi=dpi)


def inner_radius(shape: Any) -> float:
    """Distance from a body shape's origin (its centroid) to its outline along its ``x`` axis.

    For a convex polygon with outward edge normals ``n_j`` through vertices ``v_j`` the ray
    ``t e_x`` leaves at ``t = min_j (n_j . v_j) / n_jx`` over the edges with ``n_jx > 0``.

    >>> from contactmech.dynamics.bodies import Shape
    >>> inner_radius(Shape.box(0.2, 0.1)), inner_radius(Shape.circle(0.05))
    (0.1, 0.05)
    """
    if SHAPES[shape.type].geometry is ShapeType.CIRCLE or not len(shape.vertices):
        return float(shape.radius)
    nx = shape.normals[:, 0]
    ahead = nx > 1e-12
    reach = np.einsum("ij,ij->i", shape.normals, shape.vertices)[ahead] / nx[ahead]
    return float(reach.min()) if len(reach) else float(shape.radius)
