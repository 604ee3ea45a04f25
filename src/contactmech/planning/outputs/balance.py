"""``contactmech plan FILE`` for ``problem: balance``: solve, print, plot.

The problem module of :mod:`contactmech.cli.plan` for static balance
(:func:`contactmech.planning.static_balance`, file keys in
:mod:`contactmech.files.plan_balance`). ``--animate`` is refused with a one-line error: a
static balance has no motion to animate (draw it with ``--plot``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from contactmech.files.plan_balance import BalanceProblem
from contactmech.output import ensure_parent, use_agg_backend
from contactmech.planning import BalanceResult, static_balance

__all__ = [
    "ANIMATES",
    "format_result",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]

ANIMATES = False
"""A static balance does not move: ``--animate`` is refused."""


def solve(problem: BalanceProblem) -> BalanceResult:
    """Solve a balance problem read from a plan file."""
    return static_balance(problem.grasp, problem.external_wrench, problem.Q_w, problem.Q_f)


def _vec(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in np.ravel(values)) + ")"


def format_result(problem: BalanceProblem, result: BalanceResult) -> str:
    """The solution as a few lines of text."""
    lines = [
        f"{problem.name}: static balance, {problem.grasp.num_contacts} contact(s), "
        f"{problem.grasp.dim}-D",
        f"  status     {result.status.value} ({result.message}), {result.method}, "
        f"{result.iterations} iterations, {result.solve_time * 1e3:.2f} ms",
    ]
    if result.success:
        lines.append(f"  objective  {result.objective:.8g}  (½ wᵀQ_w w + ½ fᵀQ_f f)")
        lines.append(f"  wrench     {_vec(result.wrench)}")
        for i, f in enumerate(result.forces):
            lines.append(f"  contact {i}  {_vec(f)}  (contact frame: f_n first)")
        lines.append(f"  residual   {result.residual:.2e} (re-checked)")
    return "\n".join(lines)


def to_json(problem: BalanceProblem, result: BalanceResult) -> dict[str, Any]:
    """The ``--json`` fields: the uniform ones (``poses`` and ``inputs`` null: nothing moves;
    ``wrenches`` the one wrench) and the balance's own (``wrench``, ``method``, ...)."""
    return {
        **result.to_dict(),
        "poses": None,
        "wrenches": [result.wrench.tolist()],
        "inputs": None,
    }


def write_animation(problem: BalanceProblem, result: BalanceResult | None, path: Path) -> Path:
    """Refused: a static balance does not move (one line on stderr, exit status 2)."""
    from contactmech.errors import InputError

    raise InputError("--animate", str(path), "a static balance does not move: draw it with --plot")


def write_plot(problem: BalanceProblem, result: BalanceResult, path: Path) -> Path:
    """Draw the solution space of a planar problem into ``path`` (a PNG)."""
    from contactmech.errors import InputError

    if problem.grasp.dim != 2:
        raise InputError("--plot", str(path), "draws planar problems only (3-D wrench space)")
    if not result.success:
        raise InputError("--plot", str(path), f"no solution to draw ({result.status.value})")
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.balance import plot_balance

    target = ensure_parent(path)
    fig = plot_balance(problem.grasp, problem.external_wrench, result)
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target
