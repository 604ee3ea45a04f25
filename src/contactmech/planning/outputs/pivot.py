"""``contactmech plan FILE`` for ``problem: pivot``: plan, print, plot, animate.

The problem module of :mod:`contactmech.cli.plan` for quasi-dynamic pivoting
(:func:`contactmech.planning.plan_pivot`, file keys in :mod:`contactmech.files.plan_pivot`).
``--plot`` draws :func:`~contactmech.viz.pivot.plot_pivot`, ``--animate`` writes
:func:`~contactmech.viz.pivot.animate_pivot`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.files.plan_pivot import PivotProblem
from contactmech.output import ensure_parent, use_agg_backend
from contactmech.planning import PivotResult, solve_pivot

__all__ = [
    "ANIMATES",
    "format_result",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]

ANIMATES = True
"""``--animate`` writes a GIF of the pivot."""


def solve(problem: PivotProblem) -> PivotResult:
    """Plan the pivot of a plan file."""
    return solve_pivot(problem.setup)


def _vec(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in np.ravel(values)) + ")"


def format_result(problem: PivotProblem, result: PivotResult) -> str:
    """The plan as a few lines of text: status, cost, checks and the first and last steps."""
    s = problem.setup
    lines = [
        f"{problem.name}: pivot ({s.variant.value}), block {_vec(s.size)} m, {s.mass:g} kg, "
        f"{math.degrees(s.start_angle):g}° -> {math.degrees(s.goal_angle):g}° in {s.steps} "
        f"steps of {s.time_step:g} s",
        f"  status        {result.status.value} ({result.message}), {result.method}, "
        f"{result.iterations} iterations, {result.solve_time * 1e3:.2f} ms",
    ]
    if result.success:
        lines += [
            f"  objective     {result.objective:.8g}  (Σ ½ wᵀQ_w w + ½ fᵀQ_f f; tracking "
            f"{result.tracking:g})",
            f"  corner drift  {result.corner_drift:.2e} m, cone margin "
            f"{result.cone_margin:.3g} N, residual {result.residual:.2e} (re-checked)",
            f"  final pose    {_vec(result.poses[-1])}",
        ]
        for t in (0, s.steps - 1):
            forces = ", ".join(
                f"{name} {_vec(f)}"
                for name, f in zip(result.contact_names, result.forces[t], strict=True)
            )
            lines.append(f"  step {t:<4d}     wrench {_vec(result.wrenches[t])}; {forces}")
    return "\n".join(lines)


def to_json(problem: PivotProblem, result: PivotResult) -> dict[str, Any]:
    """The ``--json`` fields: the uniform ones and the pivot's own. ``inputs`` are what the
    robot commands, replayable by :func:`~contactmech.planning.replay_pivot`: the wrenches
    (variant ``wrench``) or the finger forces in the finger's frame (``finger``)."""
    return {**result.to_dict(), "inputs": result.inputs.tolist()}


def _check(result: PivotResult, flag: str, path: Path) -> None:
    if not result.success:
        raise InputError(flag, str(path), f"no plan to draw ({result.status.value})")


def write_plot(problem: PivotProblem, result: PivotResult, path: Path) -> Path:
    """Draw the plan (:func:`~contactmech.viz.pivot.plot_pivot`) into ``path`` (a PNG)."""
    _check(result, "--plot", path)
    use_agg_backend()
    from contactmech.viz.pivot import plot_pivot

    target = ensure_parent(path)
    plot_pivot(result, problem.name).savefig(target, dpi=80)
    return target


def write_animation(problem: PivotProblem, result: PivotResult | None, path: Path) -> Path:
    """Write the GIF of the plan (:func:`~contactmech.viz.pivot.animate_pivot`)."""
    if result is None:
        raise InputError("--animate", str(path), "needs a solved plan")
    _check(result, "--animate", path)
    use_agg_backend()
    from contactmech.viz.pivot import animate_pivot

    target = ensure_parent(path)
    animate_pivot(result, target)
    return target
