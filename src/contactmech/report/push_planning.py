"""Report section: push planning (:mod:`contactmech.planning.push.plan`), the shipped push_plan.yaml
solved."""

from __future__ import annotations

import math
import time
from importlib import resources
from pathlib import Path
from typing import Any

from contactmech.cli.plan_push import format_plan, write_plot
from contactmech.files.push_plan_file import load_push_plan
from contactmech.planning.push.plan import plan_pushes
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_FILE", "plan_push_summary", "push_planning_section"]

#: The shipped push-plan problem the demo solves.
DEMO_FILE = "push_plan.yaml"


def plan_push_summary(out: Path) -> dict[str, Any]:
    """Plan :data:`DEMO_FILE`, print it as ``contactmech plan-push`` does, draw it into
    ``out``; the demo's ``"plan_push"`` entry."""
    started = time.perf_counter()
    with resources.as_file(resources.files("contactmech") / "examples" / DEMO_FILE) as path:
        problem = load_push_plan(path)
    plan = plan_pushes(problem)
    print("Push planning (contactmech plan-push)")
    print(format_plan(problem, plan))
    figure = write_plot(problem, plan, Path(out) / "push_plan.png")
    return {
        "status": plan.status.value,
        "reached": plan.reached,
        "pushes": len(plan.segments),
        "faces": list(dict.fromkeys(plan.faces)),
        "final_error": list(plan.final_error),
        "cost": plan.cost,
        "duration": float(plan.times[-1]),
        "iterations": plan.iterations,
        "solve_time": plan.solve_time,
        "seconds": time.perf_counter() - started,
        "figure": figure.name,
    }


def push_planning_section(ctx: ReportContext) -> Section:
    """The demo's push plan around an obstacle, and its replay with the exact surface."""
    data = plan_push_summary(ctx.out)
    pos, ang = data["final_error"]
    paragraphs = (
        "The 9 cm square of Hogan & Rodriguez (1.053 kg, μ_ground = 0.35, μ_pusher = 0.3) "
        "must reach a goal 0.4 m ahead, turned by 46°, with a disc in the way. The planner "
        "searches over sticking pushes of a point pusher (Lynch & Mason 1996): on each face "
        "a straight push through the centre of friction and two turns, with the force along "
        "the face normal so the pusher velocity lies inside the motion cone. A sticking push "
        "of constant slider-frame velocity moves the slider on an exact arc, so each popped "
        "pose tries closed-form Dubins-like turn–straight–turn connections to the goal (any "
        "face for each push) before expanding (a hybrid A*).",
        f"The plan: status {data['status']}, {data['pushes']} pushes on faces "
        f"{', '.join(data['faces'])}, {data['duration']:.3g} s of pushing at 0.05 m/s, "
        f"{data['iterations']} search expansions in {data['solve_time']:.2g} s. Replayed in "
        "the push simulator with the exact limit surface, the slider ends "
        f"{pos * 1e3:.2g} mm and {math.degrees(ang):.2g}° from the goal (tolerance 5 mm, "
        "3°): the plan was made with the same surface, so only rounding separates them.",
    )
    return Section(
        key="push_planning",
        title="Push planning: sticking pushes to a goal around obstacles",
        notes="§2.3.2 Single Finger Pushing (motion cones), §2.3.3 Stable Pushing; "
        "Hogan and Rodriguez (WAFR 2016) push planning",
        paragraphs=paragraphs,
        figures=(
            Figure(
                data["figure"],
                "The planned path with slider snapshots coloured by the pushed face (dot: "
                "contact, arrow: push), the replay (dotted) and the pusher input over time",
            ),
        ),
        tables=(
            Table(
                ("status", "pushes", "faces", "cost (m)", "error (mm)", "error (°)"),
                (
                    (
                        data["status"],
                        str(data["pushes"]),
                        ", ".join(data["faces"]),
                        f"{data['cost']:.4g}",
                        f"{pos * 1e3:.2g}",
                        f"{math.degrees(ang):.2g}",
                    ),
                ),
                "examples/push_plan.yaml, planned and replayed in this run",
            ),
        ),
        numbers={
            "status": data["status"],
            "reached": data["reached"],
            "final_error": data["final_error"],
            "solve_time": data["solve_time"],
        },
        summary={"plan_push": data},
    )
