"""Report section: planning through contact, static balance
(:mod:`contactmech.planning.balance`)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

from contactmech.files.plan_file import load_plan
from contactmech.planning.outputs.balance import format_result, solve, write_plot
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_FILE", "plan_summary", "planning_section"]

#: The shipped plan the demo solves under ``"plan"``: the notes' balancing example (the
#: pivot examples have their own section).
DEMO_FILE = "plan_balance.yaml"


def plan_summary(out: Path) -> dict[str, Any]:
    """Solve :data:`DEMO_FILE`, print it as ``contactmech plan`` does, draw its solution
    space into ``out``; the demo's ``"plan"`` entry (the ``--json`` fields and the figure)."""
    with resources.as_file(resources.files("contactmech") / "examples" / DEMO_FILE) as path:
        problem = load_plan(path)
    result = solve(problem)
    print("Static balance (contactmech plan)")
    print(format_result(problem, result))
    figure = write_plot(problem, result, out / "plan_balance.png")
    return {"name": problem.name, **result.to_dict(), "figure": figure.name}


def _vec(values: list[float]) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in values) + ")"


def planning_section(ctx: ReportContext) -> Section:
    """The notes' balancing example (plan_balance.yaml), solved by :func:`plan_summary`."""
    data = plan_summary(ctx.out)
    forces = data["forces"][0]
    paragraphs = (
        "A unit square (m = 1, g = 10) tilted by 30° rests on one corner, r = −(1/2)(1, 1), "
        "with μ = 0.3. The robot applies a wrench w at the center; with the contact force f "
        "inside its cone it must cancel gravity, G f + w + w_ext = 0, while ½ wᵀw + ½ fᵀf is "
        f"least. The shipped plan file gives status {data['status']} ({data['method']}, "
        f"{data['iterations']} iterations, {data['solve_time'] * 1e3:.2f} ms): objective "
        f"{data['objective']:.8g}, w = {_vec(data['wrench'])}, contact force (f_n, f_t) = "
        f"{_vec(forces)}, residual {data['residual']:.1e} (re-checked).",
        "The friction cone is active (|f_t| = μ f_n: the corner is about to slip), so the "
        "robot's wrench is not the unconstrained least-squares one. The notes print this "
        "example with the torque sign flipped and the objective doubled (xᵀx): see the "
        "errata.",
    )
    return Section(
        key="planning",
        title="Planning through contact: static balance",
        notes="Planning Through Contact: Balancing and Pivoting, contact-force optimisation",
        paragraphs=paragraphs,
        figures=(
            Figure(
                data["figure"],
                "Static balance solution space: the contact's wrench cone, the plane of robot "
                "wrenches that cancel gravity with it, and the optimal wrench",
            ),
        ),
        tables=(
            Table(
                ("objective", "w_x", "w_y", "τ", "f_n", "f_t", "status"),
                (
                    (
                        f"{data['objective']:.8g}",
                        *(f"{v:.8g}" for v in data["wrench"]),
                        *(f"{v:.8g}" for v in forces),
                        data["status"],
                    ),
                ),
                "The notes' example, solved in this run",
            ),
        ),
        numbers={
            "objective": data["objective"],
            "wrench": data["wrench"],
            "forces": data["forces"],
            "solve_time": data["solve_time"],
        },
        summary={"plan": data},
    )
