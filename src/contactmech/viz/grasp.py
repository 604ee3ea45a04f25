"""Figures of grasps: contacts with friction cones and normals, and the wrench cone.

Planar grasps get two panels: the object's contacts with their friction cones (wedges of
half-angle ``atan(mu)``) and normals, and the wrench-cone generators in ``(f_x, f_y, tau)``
space (3-D axes, torque divided by the characteristic length) with the origin marked: the
grasp is force closure when the origin lies strictly inside their convex hull. Spatial grasps
get the contacts with their cones in 3-D and the generators' force and torque parts.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.cone_models import cone_model
from contactmech.contact import Contact
from contactmech.friction import wrench_cone
from contactmech.grasp.model import Grasp
from contactmech.grasp.report import GraspReport
from contactmech.spatial import perp

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_grasp"]

_CONE_COLOR = "tab:orange"
_NORMAL_COLOR = "tab:blue"


def _has_friction(c: Contact) -> bool:
    """Whether the contact's model has tangential friction and ``mu > 0`` (a cone to draw)."""
    return cone_model(c.model).friction and c.mu > 0


def _verdict(report: GraspReport | None) -> str:
    if report is None:
        return ""
    parts = [
        f"form closure: {'yes' if report.form_closure.closed else 'no'}",
        f"force closure: {'yes' if report.force_closure.closed else 'no'}"
        f" (exact: {'yes' if report.force_closure_exact.closed else 'no'})",
    ]
    if report.antipodal is not None:
        parts.append(f"antipodal: {'yes' if report.antipodal else 'no'}")
    return ", ".join(parts)


def plot_grasp(grasp: Grasp, report: GraspReport | None = None) -> Figure:
    """A figure of ``grasp`` (and its verdicts, if a report is given)."""
    import matplotlib.pyplot as plt

    if grasp.dim == 2:
        fig = plt.figure(figsize=(11, 5))
        _planar_contacts(fig.add_subplot(1, 2, 1), grasp)
        _wrench_space(fig.add_subplot(1, 2, 2, projection="3d"), grasp, part="planar")
    else:
        fig = plt.figure(figsize=(15, 5))
        _spatial_contacts(fig.add_subplot(1, 3, 1, projection="3d"), grasp)
        _wrench_space(fig.add_subplot(1, 3, 2, projection="3d"), grasp, part="force")
        _wrench_space(fig.add_subplot(1, 3, 3, projection="3d"), grasp, part="torque")
    fig.suptitle(f"{grasp.name}\n{_verdict(report)}", fontsize=11)
    fig.tight_layout()
    return fig


def _planar_contacts(ax: Any, grasp: Grasp) -> None:
    from matplotlib.patches import Polygon

    length = 0.35 * grasp.characteristic_length()
    pts = grasp.points
    if len(pts) >= 3:
        from scipy.spatial import ConvexHull, QhullError

        try:
            hull = ConvexHull(pts)
            ax.add_patch(
                Polygon(
                    pts[hull.vertices], closed=True, fc="0.92", ec="0.6", label="hull of contacts"
                )
            )
        except QhullError:
            pass
    for i, c in enumerate(grasp.contacts):
        n = c.normal
        t = perp(n)
        p = c.point
        if _has_friction(c):
            e1 = n + c.mu * t
            e2 = n - c.mu * t
            e1, e2 = e1 / np.linalg.norm(e1), e2 / np.linalg.norm(e2)
            wedge = Polygon(
                [p, p + length * e1, p + length * e2],
                closed=True,
                alpha=0.35,
                fc=_CONE_COLOR,
                ec=_CONE_COLOR,
                label="friction cone" if i == 0 else None,
            )
            ax.add_patch(wedge)
        ax.annotate(
            "",
            xy=p + length * n,
            xytext=p,
            arrowprops={"arrowstyle": "->", "color": _NORMAL_COLOR, "lw": 1.6},
        )
        ax.plot(*p, "ko", ms=5)
        ax.annotate(f"C{i + 1}", p, textcoords="offset points", xytext=(6, 6))
    assert grasp.center is not None
    ax.plot(*grasp.center, "k+", ms=12, mew=2, label="reference point")
    ax.plot([], [], color=_NORMAL_COLOR, label="normal (into object)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    span = np.vstack([pts, pts + length * grasp.normals, grasp.center[None, :]])
    lo, hi = span.min(axis=0) - length, span.max(axis=0) + length
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("contacts, normals and friction cones")
    ax.legend(loc="best", fontsize=8)


def _spatial_contacts(ax: Any, grasp: Grasp) -> None:
    length = 0.35 * grasp.characteristic_length()
    angles = np.linspace(0, 2 * np.pi, 25)
    for i, c in enumerate(grasp.contacts):
        frame = c.frame()
        n, t1, t2 = frame[:, 0], frame[:, 1], frame[:, 2]
        p = c.point
        ax.quiver(*p, *(length * n), color=_NORMAL_COLOR)
        if _has_friction(c):
            rim = p + length * (
                n[None, :] + c.mu * (np.cos(angles)[:, None] * t1 + np.sin(angles)[:, None] * t2)
            ) / np.hypot(1, c.mu)
            ax.plot(*rim.T, color=_CONE_COLOR, lw=1)
            for q in rim[::4]:
                ax.plot(*np.vstack([p, q]).T, color=_CONE_COLOR, lw=0.6, alpha=0.7)
        ax.scatter(*p, color="k", s=12)
        ax.text(*p, f" C{i + 1}")
    span = np.vstack([grasp.points, grasp.points + length * grasp.normals])
    mid = 0.5 * (span.min(axis=0) + span.max(axis=0))
    half = 0.5 * float(np.max(span.max(axis=0) - span.min(axis=0))) + 0.5 * length
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_box_aspect((1, 1, 1))
    ax.set_title("contacts, normals and friction cones")


def _wrench_space(ax: Any, grasp: Grasp, part: str) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from scipy.spatial import ConvexHull, QhullError

    length = grasp.characteristic_length()
    gens = np.hstack([wrench_cone(c, grasp.center, grasp.friction_edges) for c in grasp.contacts])
    if part == "planar":
        vecs = gens.copy()
        vecs[2] /= length
        labels = ("f_x", "f_y", "tau / L")
    elif part == "force":
        vecs = gens[:3]
        labels = ("f_x", "f_y", "f_z")
    else:
        vecs = gens[3:] / length
        labels = ("tau_x / L", "tau_y / L", "tau_z / L")
    norms = np.linalg.norm(vecs, axis=0)
    keep = norms > 1e-12
    tips = (vecs[:, keep] / norms[keep]).T
    for tip in tips:
        ax.plot([0, tip[0]], [0, tip[1]], [0, tip[2]], color=_CONE_COLOR, lw=1)
    if len(tips) >= 4:
        try:
            hull = ConvexHull(np.vstack([tips, np.zeros((1, 3))]) if part != "planar" else tips)
            faces = [hull.points[s] for s in hull.simplices]
            ax.add_collection3d(
                Poly3DCollection(faces, alpha=0.18, fc=_CONE_COLOR, ec="0.5", lw=0.3)
            )
        except QhullError:
            pass
    ax.scatter([0], [0], [0], color="crimson", s=60, marker="*", label="origin")
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_zlim(-1, 1)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_zlabel(labels[2])
    ax.set_box_aspect((1, 1, 1))
    title = {
        "planar": "wrench-cone generators (unit length)",
        "force": "generators: force part",
        "torque": "generators: torque part",
    }[part]
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
