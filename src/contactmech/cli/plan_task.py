"""``contactmech plan-task FILE [--json] [--plot FILE.png] [--animate FILE.gif] [--strict]``:
plan a push–grasp task.

FILE is a push–grasp file (``problem: push_grasp``, :mod:`contactmech.files.push_grasp_file`):
an object on the table, its pose and pose uncertainty, a parallel-jaw gripper and obstacles.
The command runs :func:`~contactmech.planning.push_grasp.plan.plan_push_grasp`, which chooses a
direct grasp, a push then a grasp, or a push-grasp that sweeps the uncertainty into the hand,
and replays the plan (pushes in the quasi-static simulator, the jaws closing in the
Stewart–Trinkle simulator). It prints the strategy, its steps, the capture rates and the
replay; ``--json`` prints the fields of :func:`~contactmech.planning.outputs.push_grasp.to_json`
(``status``, ``success``, ``strategy``, ``steps``, ``hand_start``, ``hand``, ``sweep``,
``predicted_direct``, ``capture_rate``, ``push``, ``replay``, ...). A task without a plan, or
whose replay does not end in force closure, prints its status and exits 0, or 1 with
``--strict``; bad input exits 2 with one line on stderr. ``contactmech plan FILE`` takes the
same file. The text, JSON and figures live in :mod:`contactmech.planning.outputs.push_grasp`,
re-exported here (the ``contactmech plan`` handler).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from contactmech.cli._common import add_strict, check_outputs, dump_json, exit_status
from contactmech.cli.plan import plan_json
from contactmech.files.push_grasp_file import load_push_grasp
from contactmech.planning.outputs.push_grasp import (  # re-exported: the plan handler
    ANIMATES,
    format_result,
    solve,
    to_json,
    write_animation,
    write_plot,
)

__all__ = [
    "ANIMATES",
    "format_result",
    "register",
    "run",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]


def register(subparsers: Any) -> None:
    """Add the ``plan-task`` subcommand."""
    parser = subparsers.add_parser(
        "plan-task",
        help="plan a push-grasp task: push then grasp, or a push-grasp under pose uncertainty",
        description="Plan how a planar parallel-jaw gripper picks up an object that it cannot "
        "grasp as it lies, or whose pose is uncertain: a direct grasp, pushes (motion cones) "
        "then a grasp, or a push-grasp that sweeps the uncertainty into the hand (Dogar & "
        "Srinivasa 2010); the plan is replayed in the simulators.",
    )
    parser.add_argument("file", help="push-grasp file (problem: push_grasp; .yaml/.yml/.json)")
    parser.add_argument("--json", action="store_true", help="print the plan as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the plan and its capture")
    parser.add_argument("--animate", metavar="FILE.gif", help="write a GIF of the replay")
    add_strict(parser, "the replay does not end in a force-closure grasp")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech plan-task``."""
    check_outputs(args.plot, args.animate)
    problem = load_push_grasp(args.file)
    plan = solve(problem)
    if args.json:
        dump_json(plan_json(problem, plan))
    else:
        print(format_result(problem, plan))
    for target, write in ((args.plot, write_plot), (args.animate, write_animation)):
        if target:
            path = write(problem, plan, Path(target))
            if not args.json:
                print(f"wrote {path}")
    return exit_status(args, plan.success)
