"""``contactmech plan FILE [--json] [--plot FILE.png] [--animate FILE.gif]``: solve a plan file.

FILE is a plan file (:mod:`contactmech.files.plan_file`) naming its ``problem``. Each problem
has its own module, the ``handler`` of its row of the one registry
:data:`~contactmech.files.plan_problems.PLAN_PROBLEMS` (:data:`HANDLERS` is that column),
providing ``solve(problem)``,
``format_result(problem, result)``, ``to_json(problem, result)``,
``write_plot(problem, result, path)``, ``write_animation(problem, result, path)`` and
``ANIMATES`` (``False``: ``--animate`` is refused before solving):

- ``balance``: :mod:`contactmech.cli.plan_balance` (static balance; ``--animate`` refused);
- ``pivot``: :mod:`contactmech.cli.plan_pivot` (quasi-dynamic pivoting);
- ``trajopt``: :mod:`contactmech.cli.plan_trajopt` (contact-implicit trajectory
  optimisation, CasADi + IPOPT: the ``planning`` extra);
- ``push``: :mod:`contactmech.cli.plan_push` (a push-plan file with ``problem: push``;
  ``contactmech plan-push FILE`` is the same problem with its own ``--json`` fields);
- ``grasp``: :mod:`contactmech.cli.plan_grasp` (a grasp-object file with ``problem: grasp``,
  planned with ``plan-grasp``'s defaults; ``contactmech plan-grasp OBJECT`` takes the flags);
- ``push_grasp``: :mod:`contactmech.cli.plan_task` (a push–grasp task: push then grasp, or a
  push-grasp under pose uncertainty; ``contactmech plan-task FILE`` is the same with
  ``--strict``).

``--json`` prints, for every problem, the fields of :data:`JSON_FIELDS` (``null`` where the
problem has none) and the problem's own. A problem the solver cannot answer prints its
status and exits 0 (the solver ran); bad input exits 2 with one line on stderr.
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path
from types import ModuleType
from typing import Any

from contactmech.cli._common import dump_json
from contactmech.files.plan_file import load_plan
from contactmech.files.plan_problems import PLAN_PROBLEMS

__all__ = [
    "HANDLERS",
    "JSON_FIELDS",
    "format_result",
    "handler",
    "plan_json",
    "register",
    "run",
    "solve_plan",
]

#: The module that solves, prints and draws each problem of a plan file: the ``handler``
#: column of :data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`.
HANDLERS = {name: kind.handler for name, kind in PLAN_PROBLEMS.items()}

#: The ``--json`` fields every problem prints (``null`` where it has none).
JSON_FIELDS = (
    "problem",
    "name",
    "status",
    "success",
    "message",
    "objective",
    "solve_time",
    "poses",
    "forces",
    "wrenches",
    "inputs",
)


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "plan",
        help="solve a planning problem (balance, pivot, trajopt, push, grasp, push_grasp)",
        description="Solve the problem of a plan file: problem: balance (the least robot "
        "wrench and contact forces inside their friction cones that hold the object still), "
        "problem: pivot (the forces and wrenches that pivot a block about a sticking "
        "corner, quasi-dynamic) or problem: trajopt (contact-implicit trajectory "
        "optimisation of states, inputs and contact forces, CasADi + IPOPT), problem: push "
        "(a push-plan file: sticking pushes to a goal, as plan-push) or problem: grasp (a "
        "grasp-object file: grasps sampled and ranked, as plan-grasp with its defaults) or "
        "problem: push_grasp (push then grasp, or a push-grasp, as plan-task).",
    )
    parser.add_argument("file", help="plan file (.yaml, .yml or .json)")
    parser.add_argument("--json", action="store_true", help="print the solution as JSON")
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        help="draw the solution (balance: its solution space; pivot: angle, forces, wrench "
        "and snapshots)",
    )
    parser.add_argument(
        "--animate",
        metavar="FILE.gif",
        help="write a GIF of the motion (pivot, trajopt, push_grasp)",
    )
    parser.set_defaults(run=run)


def handler(problem: Any) -> ModuleType:
    """The module of :data:`HANDLERS` for a problem read from a plan file."""
    return importlib.import_module(HANDLERS[problem.problem])


def solve_plan(problem: Any) -> Any:
    """Solve a plan file's problem (whichever it is)."""
    return handler(problem).solve(problem)


def format_result(problem: Any, result: Any) -> str:
    """The solution as a few lines of text."""
    text: str = handler(problem).format_result(problem, result)
    return text


def plan_json(problem: Any, result: Any) -> dict[str, Any]:
    """The ``--json`` document: :data:`JSON_FIELDS` first, then the problem's own fields."""
    own = handler(problem).to_json(problem, result)
    data = {"problem": problem.problem, "name": problem.name, **own}
    missing = [key for key in JSON_FIELDS if key not in data]
    if missing:  # a handler that forgets a field is a bug, not a user error
        raise AssertionError(f"plan --json for {problem.problem} lacks {missing}")
    return {**{key: data[key] for key in JSON_FIELDS}, **data}


def run(args: argparse.Namespace) -> int:
    problem = load_plan(args.file)
    module = handler(problem)
    if getattr(args, "animate", None) and not module.ANIMATES:
        module.write_animation(problem, None, Path(args.animate))  # refuses, before solving
    result = module.solve(problem)
    if args.json:
        dump_json(plan_json(problem, result))
    else:
        print(module.format_result(problem, result))
    for flag, write in (("plot", module.write_plot), ("animate", module.write_animation)):
        target = getattr(args, flag, None)
        if target:
            path = write(problem, result, Path(target))
            if not args.json:
                print(f"wrote {path}")
    return 0
