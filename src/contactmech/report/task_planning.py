"""Report section: push–grasp task plans (:mod:`contactmech.planning.push_grasp`), the shipped
wide box (push, then grasp) and the push-grasp under pose uncertainty, with capture rates."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

from contactmech.files.push_grasp_file import load_push_grasp
from contactmech.planning.outputs.push_grasp import format_result, write_plot
from contactmech.planning.push_grasp.plan import plan_push_grasp
from contactmech.planning.push_grasp.study import capture_study
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["FILES", "MONTE_CARLO", "push_grasp_summary", "task_planning_section"]

#: The shipped task files the section plans.
FILES = ("plan_task_wide_box.yaml", "plan_task_push_grasp.yaml")
#: Seeded Monte Carlo poses of the capture study.
MONTE_CARLO = 1000


def push_grasp_summary(out: Path) -> dict[str, Any]:
    """Plan :data:`FILES` as ``contactmech plan-task`` does (printing it), draw each into
    ``out`` and measure the capture of the uncertain one on :data:`MONTE_CARLO` poses."""
    runs: dict[str, Any] = {}
    print("Push-grasp task plans (contactmech plan-task)")
    for name in FILES:
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            problem = load_push_grasp(path)
        plan = plan_push_grasp(problem)
        print(format_result(problem, plan))
        stem = Path(name).stem
        figure = write_plot(problem, plan, Path(out) / f"{stem}.png")
        run: dict[str, Any] = {
            "status": plan.status.value,
            "strategy": plan.strategy.value,
            "steps": list(plan.steps),
            "force_closure": plan.replay is not None and plan.replay.force_closure,
            "pushes": 0 if plan.push is None else len(plan.push.segments),
            "solve_time": plan.solve_time,
            "figure": figure.name,
        }
        if any(problem.uncertainty > 0):
            study = capture_study(problem, plan, MONTE_CARLO, seed=1)
            run["capture"] = {**study.to_dict(), "standard_error": study.standard_error}
        runs[stem] = run
    return runs


def task_planning_section(ctx: ReportContext) -> Section:
    """The two shipped push–grasp tasks, their replays and the capture rates."""
    data = push_grasp_summary(ctx.out)
    wide, sweep = data["plan_task_wide_box"], data["plan_task_push_grasp"]
    cap = sweep["capture"]
    paragraphs = (
        "A planar parallel-jaw gripper (8 cm opening, hand angles within ±20° of the x axis) "
        "must pick up a 14 × 6 cm box lying along x: across every reachable closing direction "
        "it is 14 cm wide. The planner takes the face pairs the grasp planner holds in force "
        "closure, finds none reachable where the box lies, and pushes it with sticking pushes "
        "inside their motion cones until its 6 cm sides face the jaws.",
        f"The plan: {wide['strategy']}, {wide['pushes']} pushes, status {wide['status']}. "
        "The pushes are replayed with the exact limit surface and the closing of the jaws in "
        "the Stewart–Trinkle simulator (kinematic fingers on paths); its last contacts "
        f"{'are' if wide['force_closure'] else 'are not'} in force closure.",
        "Under pose uncertainty (a 5 × 3 cm box anywhere within ±2 cm and ±15°) a direct grasp "
        "with 3 cm fingers captures the fraction of the region its tolerance holds, in closed "
        f"form {cap['predicted_direct']:.3f}; on {cap['samples']} seeded poses it captured "
        f"{cap['direct_rate']:.3f} (binomial standard error {cap['standard_error']:.3f}). "
        "The planner chooses a push-grasp instead (Dogar & Srinivasa 2010): the open hand "
        "starts behind the region and sweeps the box against its palm, which captured "
        f"{cap['push_grasp_rate']:.3f} of the same poses in the quasi-static sweep.",
    )
    rows = tuple(
        (
            name,
            run["strategy"],
            run["status"],
            "yes" if run["force_closure"] else "no",
            f"{run['capture']['direct_rate']:.3f}" if "capture" in run else "-",
            f"{run['capture']['predicted_direct']:.3f}" if "capture" in run else "-",
            f"{run['capture']['push_grasp_rate']:.3f}" if "capture" in run else "-",
        )
        for name, run in data.items()
    )
    return Section(
        key="task_planning",
        title="Task planning: push, grasp and push-grasp",
        notes="course outline, learning block: task and motion planning with push–grasp "
        "synergies; Dogar & Srinivasa (IROS 2010) push-grasping",
        paragraphs=paragraphs,
        figures=tuple(
            Figure(
                run["figure"],
                "The plan on the table (pushes replayed, the hand lowered dashed and closed "
                "solid, the box held at the end of the Stewart–Trinkle replay) and, under "
                "uncertainty, which seeded poses the direct grasp captures",
            )
            for run in data.values()
        ),
        tables=(
            Table(
                (
                    "task",
                    "strategy",
                    "status",
                    "force closure",
                    "direct (MC)",
                    "direct (closed form)",
                    "push-grasp (MC)",
                ),
                rows,
                f"examples/plan_task_*.yaml, planned and replayed in this run; "
                f"{MONTE_CARLO} seeded poses",
            ),
        ),
        numbers={
            "wide_box": {k: wide[k] for k in ("status", "strategy", "force_closure", "pushes")},
            "push_grasp": {"status": sweep["status"], "strategy": sweep["strategy"], **cap},
            "finite": all(math.isfinite(float(v)) for v in cap.values() if v is not None),
        },
    )
