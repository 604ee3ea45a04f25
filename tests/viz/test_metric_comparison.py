"""The metric-comparison figure: its rank correlation is Spearman's (the Pearson correlation
of the ranks; Spearman 1904), invariant under increasing maps of either metric, and its
marked grasps are each metric's best."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.viz.metrics import plot_metric_comparison, top_indices


def _rho(fig) -> float:
    title = fig.axes[0].get_title()
    return float(title.split("ρ = ")[1].split(";")[0])


def test_agreeing_and_opposed_metrics() -> None:
    x = np.linspace(0.0, 1.0, 20)
    same = plot_metric_comparison(x, np.exp(x), "a", "b", top=5)
    assert _rho(same) == pytest.approx(1.0)
    assert same.axes[0].get_title().endswith("5 in common")
    opposed = plot_metric_comparison(x, -x, "a", "b", top=5)
    assert _rho(opposed) == pytest.approx(-1.0)
    assert opposed.axes[0].get_title().endswith("0 in common")


def test_marked_points_are_the_best_of_each_metric() -> None:
    rng = np.random.default_rng(0)
    x, y = rng.random(30), rng.random(30)
    fig = plot_metric_comparison(x, y, "a", "b", top=4)
    ringed, crossed = (c.get_offsets() for c in fig.axes[0].collections[1:3])
    assert np.array_equal(ringed, np.column_stack([x, y])[np.argsort(-x)[:4]])
    assert np.array_equal(crossed, np.column_stack([x, y])[np.argsort(-y)[:4]])
    # the hand formula for distinct values: 1 - 6 sum d^2 / (n (n^2 - 1))
    d = np.argsort(np.argsort(x)) - np.argsort(np.argsort(y))
    assert _rho(fig) == pytest.approx(1 - 6 * np.sum(d * d) / (30 * (30**2 - 1)), abs=5e-4)


@settings(max_examples=20, deadline=None)
@given(st.lists(st.integers(-1000, 1000), min_size=3, max_size=12, unique=True))
def test_rank_correlation_ignores_increasing_maps(values) -> None:
    x = np.array(values) / 100.0  # distinct, and distinct after the maps below
    y = np.sin(x)
    plain = _rho(plot_metric_comparison(x, y, "a", "b", top=2))
    mapped = _rho(plot_metric_comparison(np.exp(x / 5), 3 * y + 1, "a", "b", top=2))
    assert plain == pytest.approx(mapped)


def test_bad_input_names_the_field() -> None:
    with pytest.raises(InputError, match="y"):
        plot_metric_comparison([1.0, 2.0], [1.0], "a", "b")
    with pytest.raises(InputError, match="top"):
        top_indices([1.0, 2.0], 0)
