"""``contactmech plan-push FILE [--json] [--plot FILE.png]``: plan sticking pushes.

FILE is a push-plan file (:mod:`contactmech.files.push_plan_file`): a slider, the pusher's
friction and faces, a start and a goal pose and optional obstacles. The command runs
:func:`~contactmech.planning.plan_push`, which also replays the plan in the push simulator
with the exact limit surface, and prints the pushes and the replay's error. ``--json``
prints :meth:`~contactmech.planning.PushPlan.to_dict` (``success``, ``status``, ``times``,
``states`` ``[[x, y, theta, p_y], ...]``, ``inputs`` ``[[v_n, v_t], ...]``, ``faces``,
``reached``, ``final_error`` ``[m, rad]``, ``replayed``, ``solve_time``, ``iterations``,
...). A plan that cannot be found prints its status and exits 0 (the planner ran); bad input
exits 2 with one line on stderr.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from contactmech.cli._common import dump_json, ensure_parent, use_agg_backend
from contactmech.errors import InputError
from contactmech.files.push_plan_file import load_push_plan
from contactmech.planning import PushPlan
from contactmech.planning.push.plan import PushPlanProblem, plan_pushes

__all__ = [
    "ANIMATES",
    "format_plan",
    "format_result",
    "register",
    "run",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]

#: ``--animate`` is refused (a plan is drawn with ``--plot``).
ANIMATES = False


def register(subparsers: Any) -> None:
    """Add the ``plan-push`` subcommand."""
    parser = subparsers.add_parser(
        "plan-push",
        help="plan sticking pushes that take a slider to a goal pose around obstacles",
        description="Plan a sequence of sticking pushes (each inside its motion cone, "
        "switching faces when needed) from the start to the goal pose of a push-plan file, "
        "and replay it in the push simulator with the exact limit surface.",
    )
    parser.add_argument("file", help="push-plan file (.yaml, .yml or .json)")
    parser.add_argument("--json", action="store_true", help="print the plan as JSON")
    parser.add_argument(
        "--plot", metavar="FILE.png", help="draw the path, slider snapshots and inputs"
    )
    parser.set_defaults(run=run)


def format_plan(problem: PushPlanProblem, plan: PushPlan) -> str:
    """The plan as a few lines of text."""
    g = plan.goal
    wrapped = math.remainder(float(g[2]), math.tau)  # angles are planned modulo a turn
    turn = f" (the file's {g[2]:.4g} rad, wrapped)" if abs(wrapped - g[2]) > 1e-12 else ""
    lines = [
        f"{problem.source}: push plan to ({g[0]:.4g} m, {g[1]:.4g} m, "
        f"{math.degrees(wrapped):.4g} deg{turn}), faces {', '.join(problem.faces)}, "
        f"{len(problem.obstacles)} obstacle(s)",
        f"  status   {plan.status.value} ({plan.message}), {plan.method}, "
        f"{plan.iterations} expansions, {plan.solve_time:.3g} s",
    ]
    for i, seg in enumerate(plan.segments):
        prim = seg.primitive
        vn, vt = prim.face.contact_frame(prim.velocity)
        lines.append(
            f"  push {i:<3} {prim.face.name:<6} {prim.kind:<8} p_y = {prim.offset:+.4f} m  "
            f"(v_n, v_t) = ({vn:.4f}, {vt:+.4f}) m/s  for {seg.duration:.3f} s"
        )
    if plan.segments:
        pos, ang = plan.final_error
        lines.append(
            f"  replay   exact limit surface: {pos * 1e3:.3g} mm, {math.degrees(ang):.3g} deg "
            f"from the goal ({'reached' if plan.reached else 'missed'}); cost {plan.cost:.4g} m"
        )
    return "\n".join(lines)


def solve(problem: PushPlanProblem) -> PushPlan:
    """The ``contactmech plan`` handler's solver: :func:`plan_pushes`."""
    return plan_pushes(problem)


def format_result(problem: PushPlanProblem, plan: PushPlan) -> str:
    """The ``contactmech plan`` handler's text: :func:`format_plan`."""
    return format_plan(problem, plan)


def to_json(problem: PushPlanProblem, plan: PushPlan) -> dict[str, Any]:
    """The ``contactmech plan --json`` fields: ``plan-push --json``'s, with ``objective`` the
    plan's cost (m), ``poses`` its slider poses ``(T, 3)`` and no ``forces`` or ``wrenches``."""
    data = {"file": problem.source, **plan.to_dict()}
    poses = [state[:3] for state in data["states"]]
    return {**data, "objective": plan.cost, "poses": poses, "forces": None, "wrenches": None}


def write_animation(problem: PushPlanProblem, plan: PushPlan | None, path: Path) -> Path:
    """Refused: a push plan is drawn with ``--plot`` (one line on stderr, exit status 2)."""
    raise InputError("--animate", str(path), "a push plan is drawn with --plot")


def write_plot(problem: PushPlanProblem, plan: PushPlan, path: Path) -> Path:
    """Draw the plan into ``path`` (a PNG)."""
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.push_plan import plot_push_plan

    target = ensure_parent(path)
    fig = plot_push_plan(plan, problem.setup.slider, problem.obstacles, Path(problem.source).name)
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech plan-push``."""
    problem = load_push_plan(args.file)
    plan = plan_pushes(problem)
    if args.json:
        dump_json({"file": problem.source, **plan.to_dict()})
    else:
        print(format_plan(problem, plan))
    if args.plot:
        path = write_plot(problem, plan, Path(args.plot))
        if not args.json:
            print(f"wrote {path}")
    return 0
