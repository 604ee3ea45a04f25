"""Report section: planning through contact, quasi-dynamic pivoting
(:mod:`contactmech.planning.pivot`)."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.files.plan_file import load_plan
from contactmech.planning import replay_pivot, solve_pivot
from contactmech.planning.outputs.pivot import write_animation, write_plot
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_FILES", "pivot_plans", "pivot_section"]

#: The shipped pivot plans the section solves.
DEMO_FILES = ("plan_pivot.yaml", "plan_pivot_finger.yaml")


def pivot_plans(out: Path) -> dict[str, Any]:
    """Plan :data:`DEMO_FILES`, replay them, draw each and animate the first into ``out``;
    keyed by file name, each the ``--json`` fields without the arrays, and the replay error."""
    summary: dict[str, Any] = {}
    for name in DEMO_FILES:
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            problem = load_plan(path)
        result = solve_pivot(problem.setup)
        replay = replay_pivot(problem.setup, result.inputs)
        stem = Path(name).stem
        figure = write_plot(problem, result, out / f"{stem}.png")
        entry = {
            key: value
            for key, value in result.to_dict().items()
            if key not in ("times", "poses", "forces", "wrenches")
        }
        entry.update(
            name=problem.name,
            final_angle=float(result.poses[-1, 2]),
            max_wrench=float(np.abs(result.wrenches).max()),
            first_forces=result.forces[0].tolist(),
            replay_error=float(np.abs(replay.poses - result.poses).max()),
            figure=figure.name,
        )
        if name == DEMO_FILES[0]:
            entry["animation"] = write_animation(problem, result, out / f"{stem}.gif").name
        summary[name] = entry
    return summary


def pivot_section(ctx: ReportContext) -> Section:
    """Plan the shipped pivots (plan_pivot.yaml, plan_pivot_finger.yaml), replay, draw."""
    plans = pivot_plans(ctx.out)
    wrench, finger = (plans[name] for name in DEMO_FILES)
    paragraphs = (
        "A 10 cm cube of 0.5 kg turns about its lower-left corner from flat to its balance "
        "angle (45°) in 20 steps of 50 ms, the corner sticking on the table (μ = 0.5). The "
        "model is quasi-dynamic, q_{t+1} = q_t + h² M⁻¹ (w + Σ Jᵀ f − g): velocity does not "
        "carry over, each step starts from rest. The poses are fixed to the desired arc about "
        "the corner, so the corner constraint and the goal hold exactly and the program "
        "(least Σ ½ wᵀw + ½ fᵀf, friction cones at the table and the finger) is a QP in the "
        "forces and wrenches, solved by Clarabel in one call over the horizon.",
        f"Driven by a wrench at the centre (plan_pivot.yaml): {wrench['status']} in "
        f"{wrench['solve_time'] * 1e3:.2f} ms, objective {wrench['objective']:.6g}, final "
        f"angle {math.degrees(wrench['final_angle']):.6g}°, corner drift "
        f"{wrench['corner_drift']:.1e} m, cone margin {wrench['cone_margin']:.3g} N. Driven by "
        f"one finger on the right face, 3 cm above the centre, μ = 0.6 "
        f"(plan_pivot_finger.yaml): {finger['status']}, objective {finger['objective']:.6g}, "
        f"cone margin {finger['cone_margin']:.1e} N (the finger's cone is active: it lifts "
        "with all the friction it has). Replaying each plan's inputs in the model, the table "
        "reacting to keep the corner still, gives back the planned poses to "
        f"{max(wrench['replay_error'], finger['replay_error']):.1e} m.",
    )
    rows = tuple(
        (
            name,
            plan["status"],
            f"{plan['objective']:.6g}",
            f"{plan['corner_drift']:.1e}",
            f"{plan['cone_margin']:.3g}",
            f"{plan['replay_error']:.1e}",
            f"{plan['solve_time'] * 1e3:.2f}",
        )
        for name, plan in plans.items()
    )
    return Section(
        key="pivot",
        title="Planning through contact: quasi-dynamic pivoting",
        notes="Planning Through Contact: Balancing and Pivoting, pivoting",
        paragraphs=paragraphs,
        figures=(
            Figure(wrench["figure"], "Pivot with a wrench: snapshots, angle, forces, wrench"),
            Figure(wrench["animation"], "Animation of the wrench-driven pivot"),
            Figure(finger["figure"], "Pivot with a finger: snapshots, angle, forces, wrench"),
        ),
        tables=(
            Table(
                (
                    "file",
                    "status",
                    "objective",
                    "corner drift (m)",
                    "cone margin (N)",
                    "replay error (m)",
                    "solve (ms)",
                ),
                rows,
                "The shipped pivot plans, solved and replayed in this run",
            ),
        ),
        numbers={
            name: {
                key: plan[key]
                for key in (
                    "status",
                    "objective",
                    "final_angle",
                    "corner_drift",
                    "cone_margin",
                    "replay_error",
                    "solve_time",
                )
            }
            for name, plan in plans.items()
        },
    )
