"""Report section: contact frames, contact Jacobians and friction cones (notes §2.1)."""

from __future__ import annotations

import math

import numpy as np

from contactmech.contact import Contact
from contactmech.friction import contact_cone_generators
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["contact_section"]

#: Edges of the spatial polyhedral cone drawn.
EDGES = 6


def _inradius(generators: np.ndarray) -> float:
    """Smallest distance from the cone's axis to a facet, at unit normal force (k edges)."""
    tips = generators[1:].T  # tangential parts, one row per edge (in order around the axis)
    nxt = np.roll(tips, -1, axis=0)
    edges = nxt - tips
    cross = np.abs(tips[:, 0] * nxt[:, 1] - tips[:, 1] * nxt[:, 0])
    return float(np.min(cross / np.linalg.norm(edges, axis=1)))


def contact_section(ctx: ReportContext) -> Section:
    """A planar and a spatial contact: frames, Jacobian, exact and inscribed cones."""
    from contactmech.viz.contact import plot_contact_frames

    planar = Contact(np.array([1.0, 0.5]), np.array([-1.0, 0.0]), mu=0.5)
    spatial = Contact(np.zeros(3), np.array([0.0, 0.0, 1.0]), mu=0.5)
    J = planar.jacobian([0.0, 0.0])
    frame3 = spatial.frame()
    det = float(np.linalg.det(frame3))
    ratio = _inradius(contact_cone_generators(spatial, EDGES)) / spatial.mu
    fig = plot_contact_frames(planar, spatial, EDGES)
    fig.savefig(ctx.out / "contact_frames.png", dpi=100)
    rows = tuple(
        (name, *(f"{v:+.3f}" for v in J[r])) for r, name in enumerate(("f_x", "f_y", "tau"))
    )
    return Section(
        key="contacts",
        title="Contact frames and friction cones",
        notes="§2.1 Preliminaries: Contact Jacobian; Coulomb Friction and the Friction Cone",
        paragraphs=(
            "Left: a planar contact at p = (1, 0.5) m pushing along n = (-1, 0) with μ = 0.5. "
            "Its frame has columns (n, t) with t = n rotated by +90°, and its friction cone is "
            "the wedge spanned by n ± μ t, exact in the plane. The contact Jacobian about the "
            "origin (table) maps the contact-frame force (f_n, f_t) to the object wrench "
            "(f_x, f_y, τ).",
            f"Right: a spatial contact with frame (n, t1, t2), right-handed (det = {det:.3g}). "
            f"The polyhedral cone of {EDGES} edges is inscribed in the Coulomb cone: its "
            f"smallest friction coefficient is μ cos(π/{EDGES}) = {ratio * spatial.mu:.4f} "
            f"(ratio {ratio:.4f}, cos(π/{EDGES}) = {math.cos(math.pi / EDGES):.4f}), so a "
            "force the pyramid accepts is always inside the true cone.",
        ),
        figures=(Figure("contact_frames.png", "Contact frames and friction cones"),),
        tables=(
            Table(
                ("wrench row", "f_n column", "f_t column"),
                rows,
                "Planar contact Jacobian J about the origin (computed)",
            ),
        ),
        numbers={
            "planar_jacobian": J.tolist(),
            "spatial_frame_det": det,
            "inscribed_ratio": ratio,
            "edges": EDGES,
        },
    )
