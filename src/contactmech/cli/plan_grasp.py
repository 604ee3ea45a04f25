"""``contactmech plan-grasp OBJECT``: sample, filter and rank grasps of a grasp object.

``OBJECT`` is a grasp-object file (:mod:`contactmech.files.object_file`) or a mesh file
(STL, OBJ, PLY; a mesh that is not watertight gives a one-line warning on stderr). The grasps are
sampled with a seeded generator (``--seed``), so the same command prints the same bytes.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from typing import Any

from contactmech.cli._common import dump_json, ensure_parent, use_agg_backend
from contactmech.errors import InputError
from contactmech.files.object_file import load_object
from contactmech.grasp.synthesis import GRIPPERS, METRICS, GraspPlan, plan_grasps

__all__ = ["COMMAND", "format_plan", "register", "run"]

#: The command name (the module's name has an underscore).
COMMAND = "plan-grasp"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        COMMAND,
        help="sample grasps of an object, keep those in force closure, rank them",
        description="Sample parallel-jaw or point-contact grasps of a grasp object (YAML: "
        "polygon, box or disk; or a solid box, sphere or cylinder), keep those in force "
        "closure and rank them by a quality "
        "metric.",
    )
    parser.add_argument("object", metavar="OBJECT", help="grasp-object file (.yaml or .json)")
    parser.add_argument("--gripper", choices=GRIPPERS, default="parallel-jaw")
    parser.add_argument(
        "--contacts", type=int, default=None, help="contacts per grasp (points gripper; default 3)"
    )
    parser.add_argument("--mu", type=float, default=0.5, help="finger friction (default 0.5)")
    parser.add_argument(
        "--max-width", type=float, default=None, help="parallel-jaw opening (default: no limit)"
    )
    parser.add_argument("--metric", choices=METRICS, default="ferrari_canny")
    parser.add_argument("--top", type=int, default=5, help="grasps to keep (default 5)")
    parser.add_argument("--samples", type=int, default=1000, help="grasps sampled (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the plan as JSON")
    parser.add_argument("--plot", metavar="FILE", help="draw the best grasps into FILE (PNG)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        obj = load_object(args.object)
    for w in caught:  # e.g. a mesh that is not watertight: one line each
        print(f"contactmech {COMMAND}: warning: {w.message}", file=sys.stderr)
    if args.gripper == "parallel-jaw":
        if args.contacts not in (None, 2):
            raise InputError("--contacts", args.contacts, "a parallel-jaw gripper has 2")
        contacts = 2
    else:
        contacts = 3 if args.contacts is None else args.contacts
    plan = plan_grasps(
        obj,
        gripper=args.gripper,
        contacts=contacts,
        mu=args.mu,
        max_width=args.max_width,
        metric=args.metric,
        top=args.top,
        samples=args.samples,
        seed=args.seed,
    )
    if args.json:
        dump_json(plan.to_dict())
    else:
        print(format_plan(plan))
    if args.plot:
        use_agg_backend()
        from contactmech.viz.synthesis import plot_grasp_plan

        path = ensure_parent(args.plot)
        plot_grasp_plan(plan, show=args.top).savefig(path, dpi=110)
        if not args.json:
            print(f"wrote {path}")
    return 0


def format_plan(plan: GraspPlan) -> str:
    """A header line of counts, then one row per grasp (rank, metrics, width, points)."""
    lines = [
        f"{plan.object.name}: {plan.gripper}, mu = {plan.mu:g}: {plan.sampled} sampled, "
        f"{plan.candidates} candidates, {plan.closed} in force closure; ranked by {plan.metric}"
    ]
    if not plan.grasps:
        lines.append("no grasp in force closure")
        return "\n".join(lines)
    lines.append("rank  ferrari_canny  min_singular  d_star    width     points")
    for g in plan.grasps:
        q = g.quality
        pts = " ".join("(" + ", ".join(f"{x:.4g}" for x in p) + ")" for p in g.points)
        lines.append(
            f"{g.rank:<4}  {q['ferrari_canny']:<13.4g}  {q['min_singular']:<12.4g}  "
            f"{q['d_star']:<8.4g}  {g.width:<8.4g}  {pts}"
        )
    return "\n".join(lines)
