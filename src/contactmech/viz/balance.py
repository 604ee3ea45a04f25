"""The notes' figure "static balance solution space", for a planar balance problem.

3-D axes ``(f_x, f_y, tau)`` of planar wrench space, drawn with:

* the composite wrench cone of the contacts, ``{G f : f in the cones}``: one wedge per
  contact, spanned by the wrenches of its cone's edges ``J_i (1, +-mu)``;
* the plane of robot wrenches that cancel gravity together with contact forces,
  ``-w_ext - span(G)`` (a plane when one contact spans two directions), and in it the
  wrenches the cones allow, ``-w_ext - G K``: the balance constraint
  ``G f + w + w_ext = 0`` says the robot's ``w`` lies there;
* ``-w_ext``, the wrench that cancels gravity, the optimal contact wrench ``G f*`` and the
  optimal robot wrench ``w*`` (an arrow from the origin; ``G f* + w* = -w_ext``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from contactmech.cone_models import cone_model
from contactmech.grasp.matrix import grasp_matrix
from contactmech.grasp.model import Grasp
from contactmech.planning import BalanceResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["contact_wrench_edges", "plot_balance"]


def contact_wrench_edges(grasp: Grasp) -> list[np.ndarray]:
    """Per contact, the wrenches of its cone's edges: ``(3, m_i)`` arrays (planar grasps)."""
    edges = []
    for c in grasp.contacts:
        gens = cone_model(c.model).generators(c.mu, c.torsion, c.dim, grasp.friction_edges)
        edges.append(c.jacobian(grasp.center) @ gens)
    return edges


def plot_balance(grasp: Grasp, external_wrench: np.ndarray, result: BalanceResult) -> Figure:
    """Draw the solution space of a solved planar balance problem (see the module text).

    ``external_wrench``: ``(3,)``; ``result``: the answer of
    :func:`~contactmech.planning.static_balance` for ``grasp`` and it.
    """
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    ext = np.asarray(external_wrench, dtype=float)
    target = -ext
    contact_wrench = grasp_matrix(grasp) @ result.force_vector
    w = result.wrench
    reach = 1.2 * max(1.0, float(np.linalg.norm(target)), float(np.linalg.norm(contact_wrench)))
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    edges = contact_wrench_edges(grasp)
    for i, edge in enumerate(edges):
        dirs = edge / np.linalg.norm(edge, axis=0, keepdims=True) * reach
        if dirs.shape[1] >= 2:
            tri = [np.zeros(3), dirs[:, 0], dirs[:, -1]]
            ax.add_collection3d(Poly3DCollection([tri], alpha=0.35, color="tab:blue"))
            shifted = [target - p for p in tri]
            ax.add_collection3d(Poly3DCollection([shifted], alpha=0.35, color="tab:orange"))
        for d in dirs.T:
            ax.plot(*np.column_stack([np.zeros(3), d]), color="tab:blue", lw=1)
        label = "composite wrench cone G K" if i == 0 else None
        ax.plot([], [], color="tab:blue", lw=6, alpha=0.35, label=label)
    ax.plot(
        [], [], color="tab:orange", lw=6, alpha=0.35, label="robot wrenches allowed: −w_ext − G K"
    )
    G = grasp_matrix(grasp)
    if np.linalg.matrix_rank(G) == 2:  # one contact: -w_ext - span(G) is a plane
        u, v = np.linalg.svd(G)[0][:, :2].T
        s = np.linspace(-reach, reach, 2)
        a, b = np.meshgrid(s, s)
        pts = target[:, None, None] + u[:, None, None] * a + v[:, None, None] * b
        ax.plot_surface(pts[0], pts[1], pts[2], alpha=0.12, color="gray")
        ax.plot([], [], color="gray", lw=6, alpha=0.3, label="plane −w_ext − span(G)")
    ax.scatter(*target, color="k", s=30, label="−w_ext (cancels gravity)")
    ax.scatter(*contact_wrench, color="tab:green", s=30, label="optimal contact wrench G f*")
    ax.quiver(0, 0, 0, *w, color="tab:red", arrow_length_ratio=0.1, lw=2)
    ax.plot(
        [],
        [],
        color="tab:red",
        lw=2,
        label=f"optimal robot wrench w*, |w*| = {np.linalg.norm(w):.3g}",
    )
    ax.plot(*np.column_stack([contact_wrench, target]), "k:", lw=1)
    ax.set_xlabel("f_x")
    ax.set_ylabel("f_y")
    ax.set_zlabel("τ")
    torques = [abs(float(target[2])), abs(float(contact_wrench[2])), abs(float(w[2]))]
    torques += [float(np.abs(e[2] / np.linalg.norm(e, axis=0)).max()) * reach for e in edges]
    tau_lim = 1.3 * max(max(torques), 1e-3 * reach)  # torques are often small: zoom in
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-tau_lim, tau_lim)
    ax.view_init(elev=22, azim=-60)
    ax.set_title(f"static balance solution space (objective {result.objective:.4g})")
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig
