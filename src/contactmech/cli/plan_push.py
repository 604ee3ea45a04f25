"""``contactmech plan-push FILE [--json] [--plot FILE.png]``: plan sticking pushes.

FILE is a push-plan file (:mod:`contactmech.files.push_plan_file`): a slider, the pusher's
friction and faces, a start and a goal pose and optional obstacles. The command runs
:func:`~contactmech.planning.plan_push`, which also replays the plan in the push simulator
with the exact limit surface, and prints the pushes and the replay's error. ``--json``
prints :meth:`~contactmech.planning.PushPlan.to_dict` (``success``, ``status``, ``times``,
``states`` ``[[x, y, theta, p_y], ...]``, ``inputs`` ``[[v_n, v_t], ...]``, ``faces``,
``reached``, ``final_error`` ``[m, rad]``, ``replayed``, ``solve_time``, ``iterations``,
...). A plan that cannot be found prints its status and exits 0 (the planner ran); bad input
exits 2 with one line on stderr. The text, figure and the ``contactmech plan`` handler
live in :mod:`contactmech.planning.outputs.push`, re-exported here.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from contactmech.cli._common import add_strict, check_outputs, dump_json, exit_status
from contactmech.files.push_plan_file import load_push_plan
from contactmech.planning.outputs.push import (  # re-exported: the plan handler
    ANIMATES,
    format_plan,
    format_result,
    solve,
    to_json,
    write_animation,
    write_plot,
)
from contactmech.planning.push.plan import plan_pushes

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
    add_strict(parser, "no plan reached the goal (success false)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech plan-push``."""
    check_outputs(args.plot)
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
    return exit_status(args, plan.success)
