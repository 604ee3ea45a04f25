"""Figure of a batched force-closure sweep: fraction of grasps in closure against ``mu``."""

from __future__ import annotations

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["plot_closure_fractions"]


def plot_closure_fractions(
    mus: list[float],
    fractions: dict[int, list[float]],
    reference: list[float] | None,
    batch: int,
) -> Figure:
    """Measured fractions (one series per contact count, keys of ``fractions``) against
    ``mus``, and an optional closed-form curve ``reference`` for two contacts."""
    fig = Figure(figsize=(6.0, 4.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    if reference is not None:
        ax.plot(mus, reference, "-", color="0.4", lw=1.2, label="2 atan(μ) / π (2 contacts)")
    for k, (n, values) in enumerate(sorted(fractions.items())):
        ax.plot(mus, values, "o", color=f"C{k}", ms=5, label=f"{n} contacts, measured")
    ax.set_xlabel("friction coefficient μ")
    ax.set_ylabel("fraction in force closure")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{batch:,} random grasps on a disk per point", fontsize=10)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig
