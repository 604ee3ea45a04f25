"""``rgb_array`` frames of the environments, drawn like the library's figures.

:class:`FrameCanvas` renders the still parts (axes, labels, the goal, obstacles) once with
matplotlib, then paints each frame's moving outlines on a copy with a
:class:`~contactmech.viz.animate.Painter` (about a millisecond a frame), and returns it as an
``(H, W, 3)`` ``uint8`` array, Gymnasium's ``rgb_array`` format.

>>> canvas = FrameCanvas((-0.1, 0.1, -0.1, 0.1), title="demo")
>>> frame = canvas.frame(lambda p: p.polygon([[0, 0], [0.05, 0], [0, 0.05]], "tab:blue"))
>>> frame.shape, frame.dtype.name
((320, 320, 3), 'uint8')
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from contactmech.viz.animate import Painter, render_background

__all__ = ["FrameCanvas"]


class FrameCanvas:
    """A fixed view ``limits = (x_min, x_max, y_min, y_max)`` (m) and its background.

    ``static(ax)`` draws the still parts in matplotlib; ``size`` is in pixels.
    """

    def __init__(
        self,
        limits: tuple[float, float, float, float],
        static: Callable[[Any], None] | None = None,
        title: str = "",
        size: tuple[int, int] = (320, 320),
    ) -> None:
        dpi = 80.0
        fig = Figure(figsize=(size[0] / dpi, size[1] / dpi))
        ax = fig.add_subplot(1, 1, 1)
        if static is not None:
            static(ax)
        ax.set_xlim(limits[0], limits[1])
        ax.set_ylim(limits[2], limits[3])
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.tick_params(labelsize=7)
        fig.tight_layout(pad=0.4)
        self.background, self.to_pixels = render_background(fig, ax, dpi)

    def frame(self, paint: Callable[[Painter], None]) -> np.ndarray:
        """The background with ``paint``'s drawing, ``(H, W, 3)`` ``uint8``."""
        image = self.background.copy()
        paint(Painter(image, self.to_pixels))
        return np.asarray(image, dtype=np.uint8).copy()
