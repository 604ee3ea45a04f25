"""Figure comparing two grasp-quality metrics over the same grasps: where they agree and
which grasps each one prefers.

:func:`plot_metric_comparison` scatters metric ``x`` against metric ``y`` (one dot per
grasp), rings the ``top`` best grasps by ``x`` and marks the ``top`` best by ``y``, and puts
their Spearman rank correlation (:func:`scipy.stats.spearmanr`: the Pearson correlation of
the ranks, ties averaged) and the size of the overlap of the two top sets in the title.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy.stats import spearmanr

from contactmech.errors import InputError
from contactmech.validation import finite_array, positive_int

__all__ = ["plot_metric_comparison", "top_indices"]


def top_indices(values: Any, top: int) -> np.ndarray:
    """Indices ``(min(top, N),)`` of the ``top`` largest of ``values`` ``(N,)``, best first
    (ties by index, as a stable sort).

    >>> top_indices([0.2, 0.9, 0.5, 0.9], 3).tolist()
    [1, 3, 2]
    """
    v = finite_array(values, "values", shape=(None,))
    return np.argsort(-v, kind="stable")[: positive_int(top, "top")]


def plot_metric_comparison(
    x: Any,
    y: Any,
    x_label: str,
    y_label: str,
    top: int = 5,
    title: str = "",
) -> Figure:
    """Scatter ``y`` ``(N,)`` against ``x`` ``(N,)`` (the same grasps scored by two
    metrics); rings the ``top`` best by ``x``, crosses the ``top`` best by ``y``.

    >>> fig = plot_metric_comparison([1.0, 2.0, 3.0], [0.1, 0.3, 0.2], "a", "b", top=1)
    >>> fig.axes[0].get_title()
    'Spearman ρ = 0.500; best 1 by each: 0 in common'
    """
    xs = finite_array(x, "x", shape=(None,))
    ys = finite_array(y, "y", shape=(len(xs),))
    if len(xs) < 2:
        raise InputError("x", x, "needs at least two grasps to compare")
    best_x, best_y = top_indices(xs, top), top_indices(ys, top)
    rho = float(spearmanr(xs, ys).statistic)
    common = len(set(best_x.tolist()) & set(best_y.tolist()))
    fig = Figure(figsize=(5.4, 4.2))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.scatter(xs, ys, s=7, color="0.55", label=f"{len(xs)} grasps")
    ax.scatter(
        xs[best_x], ys[best_x], s=60, facecolors="none", edgecolors="C0", label=f"best by {x_label}"
    )
    ax.scatter(xs[best_y], ys[best_y], s=40, marker="x", color="C3", label=f"best by {y_label}")
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    head = f"{title}\n" if title else ""
    k = len(best_x)
    ax.set_title(f"{head}Spearman ρ = {rho:.3f}; best {k} by each: {common} in common", fontsize=9)
    fig.tight_layout()
    return fig
