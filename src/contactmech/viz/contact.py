"""Figure of contact frames and friction cones: one planar and one spatial contact.

Left: a planar contact with its frame ``(n, t)`` and its friction cone, the wedge of
half-angle ``atan(mu)`` spanned by the two exact edges ``n ± mu t``. Right: a spatial contact
with its right-handed frame ``(n, t1, t2)``, the Coulomb cone (a circle of radius ``mu`` at
unit normal force) and the inscribed polyhedral cone of ``edges`` generators (notes §2.1,
"Coulomb Friction and the Friction Cone").
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon
from matplotlib.ticker import MaxNLocator

from contactmech.contact import Contact
from contactmech.friction import contact_cone_generators

__all__ = ["plot_contact_frames"]

_FRAME_COLORS = ("tab:blue", "tab:green", "tab:purple")


def plot_contact_frames(planar: Contact, spatial: Contact, edges: int) -> Figure:
    """Two panels: ``planar`` (2-D contact) and ``spatial`` (3-D, ``edges``-edge cone)."""
    fig = Figure(figsize=(11.0, 4.8))
    FigureCanvasAgg(fig)
    _planar(fig.add_subplot(1, 2, 1), planar)
    _spatial(fig.add_subplot(1, 2, 2, projection="3d"), spatial, edges)
    fig.subplots_adjust(left=0.06, right=0.97, bottom=0.1, top=0.88, wspace=0.1)
    return fig


def _planar(ax: Any, c: Contact) -> None:
    p, frame = c.point, c.frame()
    local = contact_cone_generators(c)  # (f_n, f_t) of the two edges, f_n = 1
    gens = frame @ local  # world frame
    ax.add_patch(
        Polygon([p, p + gens[:, 0], p + gens[:, 1]], closed=True, fc="tab:orange", alpha=0.3)
    )
    for k, (col, name) in enumerate(zip(frame.T, ("n", "t"))):
        ax.annotate(
            "",
            xy=p + col,
            xytext=p,
            arrowprops={"arrowstyle": "->", "color": _FRAME_COLORS[k], "lw": 2},
        )
        ax.text(*(p + 1.08 * col), name, color=_FRAME_COLORS[k], fontsize=12)
    for j, g in enumerate(gens.T):
        ax.plot(*np.column_stack([p, p + g]), color="tab:orange", lw=1.5)
        sign = "+" if local[1, j] > 0 else "-"
        ax.text(*(p + 1.05 * g), f"n {sign} μ t", color="tab:orange", fontsize=9)
    ax.plot(*p, "ko")
    ax.set_aspect("equal")
    span = np.vstack([p, p + frame.T, p + gens.T])
    lo, hi = span.min(axis=0) - 0.4, span.max(axis=0) + 0.4
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"planar contact: frame (n, t), cone half-angle atan μ (μ = {c.mu:g})", size=10)


def _spatial(ax: Any, c: Contact, edges: int) -> None:
    p, frame = c.point, c.frame()
    n, t1, t2 = frame.T
    a = np.linspace(0.0, 2.0 * np.pi, 73)
    rim = p + n + c.mu * (np.cos(a)[:, None] * t1 + np.sin(a)[:, None] * t2)
    ax.plot(*rim.T, color="tab:red", lw=1.2, label="Coulomb cone")
    for q in rim[::12]:
        ax.plot(*np.column_stack([p, q]), color="tab:red", lw=0.5, alpha=0.5)
    gens = (frame @ contact_cone_generators(c, edges)).T
    tips = p + gens
    ax.plot(*np.vstack([tips, tips[:1]]).T, color="tab:orange", lw=1.5)
    for j, q in enumerate(tips):
        ax.plot(
            *np.column_stack([p, q]),
            color="tab:orange",
            lw=1.2,
            label=f"inscribed {edges}-edge cone" if j == 0 else None,
        )
    for k, (col, name) in enumerate(zip((n, t1, t2), ("n", "t1", "t2"))):
        ax.quiver(*p, *col, color=_FRAME_COLORS[k], lw=2)
        ax.text(*(p + 1.1 * col), name, color=_FRAME_COLORS[k])
    ax.scatter(*p, color="k", s=15)
    span = np.vstack([p, tips, p + frame.T, rim])
    mid = 0.5 * (span.min(axis=0) + span.max(axis=0))
    half = 0.5 * float(np.max(span.max(axis=0) - span.min(axis=0))) + 0.1
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_tick_params(labelsize=7)
        axis.set_major_locator(MaxNLocator(nbins=4))
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.set_zlabel("z [m]", fontsize=8)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"spatial contact: frame (n, t1, t2), μ = {c.mu:g}", fontsize=10)
