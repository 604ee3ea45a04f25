"""``contactmech demo [--out DIR]``: the main job, a small report of every capability.

It analyses the example grasps, runs the example push and the example simulation shipped
with the package, prints a summary table for each on stdout, and writes into ``--out``
(default ``./contactmech-demo/``) a ``summary.json`` and the figures.
"""

from __future__ import annotations

import argparse
import importlib
import json
from typing import Any

from contactmech.cli._common import ensure_folder, jsonable, use_agg_backend, write_text

__all__ = ["DEMO_SECTIONS", "register", "run"]

#: (summary key, CLI module providing ``run_demo(out_dir) -> dict``), in report order.
DEMO_SECTIONS = (("grasp", "grasp"), ("push", "push"), ("simulate", "simulate"), ("lcp", "lcp"))


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="analyse the shipped examples and write a small report folder",
        description="Analyse the example grasps, run the example push and simulation and "
        "solve the example LCPs shipped with contactmech; print a summary table for each and "
        "write summary.json and the figures into the report folder.",
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        default="contactmech-demo",
        help="report folder (default: ./contactmech-demo/)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    use_agg_backend()
    out = ensure_folder(args.out)
    summary: dict[str, Any] = {}
    for key, module_name in DEMO_SECTIONS:
        module = importlib.import_module(f"contactmech.cli.{module_name}")
        summary[key] = module.run_demo(out)
        print()
    write_text(out / "summary.json", json.dumps(jsonable(summary), indent=2) + "\n")
    figures = sorted(p.name for p in out.glob("*.png")) + sorted(p.name for p in out.glob("*.gif"))
    print(f"Report written to {out}/: summary.json and {len(figures)} figure(s)")
    return 0
