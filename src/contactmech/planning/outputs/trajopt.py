"""``contactmech plan FILE`` for ``problem: trajopt`` files.

Reads a :class:`~contactmech.files.trajopt_file.TrajoptPlan`, solves it with
:func:`~contactmech.planning.contact_implicit_trajopt`, and prints the answer (text or
``--json``); ``--plot FILE.png`` draws :func:`~contactmech.viz.trajopt.plot_trajopt`,
``--animate FILE.gif`` writes :func:`~contactmech.viz.trajopt.animate_trajopt`. A plan the
optimiser cannot solve prints its status and exits 0; bad input exits 2 (one line).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.files.trajopt_file import TrajoptPlan
from contactmech.output import ensure_parent, use_agg_backend
from contactmech.planning import (
    PointMassProblem,
    PushBoxProblem,
    TrajoptResult,
    contact_implicit_trajopt,
)

__all__ = [
    "ANIMATES",
    "format_result",
    "format_trajopt",
    "solve",
    "solve_trajopt",
    "to_json",
    "write_animation",
    "write_plot",
    "write_trajopt_animation",
    "write_trajopt_plot",
]


def solve_trajopt(plan: TrajoptPlan) -> TrajoptResult:
    """Solve a trajopt plan file's problem."""
    return contact_implicit_trajopt(plan.setup, plan.epsilons)


def _changes(result: TrajoptResult) -> str:
    parts = []
    for c, name in enumerate(result.contact_names):
        on = result.schedule[:, c]
        parts.append(
            f"{name} {int(on.sum())}/{len(on)} intervals, {result.contact_changes(c)} changes"
        )
    return "; ".join(parts)


def format_trajopt(plan: TrajoptPlan, result: TrajoptResult) -> str:
    """The solution as a few lines of text."""
    p = plan.setup
    lines = [
        f"{plan.name}: contact-implicit trajectory optimisation ({result.problem}), "
        f"{p.knots} intervals of {p.h:.4g} s",
        f"  status      {result.status.value} ({result.message}), {result.method}, "
        f"{result.iterations} IPOPT iterations over eps = "
        + ", ".join(f"{e:g}" for e in result.epsilons)
        + f", {result.solve_time:.3f} s",
    ]
    if result.success:
        final = ", ".join(
            f"{n} {v:.6g}" for n, v in zip(result.state_names, result.states[-1], strict=True)
        )
        lines += [
            f"  objective   {result.objective:.8g}  (h Σ u_k², ∫ u² dt)",
            f"  final       {final}",
            f"  contacts    {_changes(result)}",
            f"  re-check    dynamics {result.dynamics_residual:.2e}, complementarity "
            f"{result.complementarity:.2e} (tolerance {result.tolerance:g})",
        ]
    return "\n".join(lines)


def _reference(plan: TrajoptPlan, result: TrajoptResult) -> Any:
    """The point mass's closed-form input, its sliding window placed where the plan's is."""
    problem = plan.setup
    if not isinstance(problem, PointMassProblem):
        return None
    moving = np.flatnonzero(np.abs(result.states[1:, 2]) > 1e-6)
    start = float(result.times[moving[0]]) if len(moving) else 0.0
    return lambda t: problem.reference_input(t, start)


def write_trajopt_plot(plan: TrajoptPlan, result: TrajoptResult, path: Path) -> Path:
    """States, input, contact forces and schedule against time, into ``path`` (PNG)."""
    if not result.success:
        raise InputError("--plot", str(path), f"no solution to draw ({result.status.value})")
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.trajopt import plot_trajopt

    target = ensure_parent(path)
    fig = plot_trajopt(result, _reference(plan, result))
    fig.savefig(target, dpi=100)
    plt.close(fig)
    return target


def write_trajopt_animation(plan: TrajoptPlan, result: TrajoptResult, path: Path) -> Path:
    """A GIF of the planned motion into ``path``."""
    if path.suffix.lower() != ".gif":
        raise InputError("--animate", str(path), "must name a .gif file")
    if not result.success:
        raise InputError("--animate", str(path), f"no solution to draw ({result.status.value})")
    use_agg_backend()
    from contactmech.viz.trajopt import animate_trajopt

    target = ensure_parent(path)
    p = plan.setup
    if isinstance(p, PushBoxProblem):
        animate_trajopt(result, target, p.box_size, p.finger_radius, fps=1.0 / p.h)
    else:
        animate_trajopt(result, target, fps=1.0 / p.h)
    return target


ANIMATES = True
"""``--animate`` draws the planned motion (the handler protocol of :mod:`contactmech.cli.plan`)."""


def solve(plan: TrajoptPlan) -> TrajoptResult:
    """The handler protocol's ``solve``: :func:`solve_trajopt`."""
    return solve_trajopt(plan)


def format_result(plan: TrajoptPlan, result: TrajoptResult) -> str:
    """The handler protocol's ``format_result``: :func:`format_trajopt`."""
    return format_trajopt(plan, result)


def to_json(plan: TrajoptPlan, result: TrajoptResult) -> dict[str, Any]:
    """The ``--json`` fields of a trajopt solution (``model`` names the problem solved)."""
    return result.to_dict()


def write_plot(plan: TrajoptPlan, result: TrajoptResult, path: Path) -> Path:
    """The handler protocol's ``write_plot``: :func:`write_trajopt_plot`."""
    return write_trajopt_plot(plan, result, path)


def write_animation(plan: TrajoptPlan, result: TrajoptResult, path: Path) -> Path:
    """The handler protocol's ``write_animation``: :func:`write_trajopt_animation`."""
    return write_trajopt_animation(plan, result, path)
