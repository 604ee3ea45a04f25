"""``contactmech demo [--out DIR] [--open]``: the main job, a report of every capability.

It only parses the flags and calls :func:`contactmech.report.write_demo`, which builds
every section of the report (analysing the example grasps, running the example pushes and
simulations, solving the example LCPs and plans shipped with the package, printing a table
for several of them on stdout) and writes into ``--out``
(default ``./contactmech-demo/``) the figures, ``summary.json`` (the tables' numbers, and
under ``"report"`` every number of the page) and ``index.html``, whose path it prints last.
``--open`` opens the page in the default web browser, if there is one.
"""

from __future__ import annotations

import argparse
import sys
import time
import webbrowser
from pathlib import Path
from typing import Any

from contactmech.cli._common import ensure_folder, use_agg_backend

__all__ = ["open_in_browser", "register", "run"]


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="analyse the shipped examples and write an HTML report folder",
        description="Analyse the example grasps, run the example pushes and simulations and "
        "solve the example LCPs shipped with contactmech; print a summary table for each and "
        "write index.html, summary.json and the figures into the report folder.",
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        default="contactmech-demo",
        help="report folder (default: ./contactmech-demo/)",
    )
    parser.add_argument(
        "--open", action="store_true", help="open index.html in the default web browser"
    )
    parser.set_defaults(run=run)


def open_in_browser(page: Path) -> bool:
    """Open ``page`` in the default browser; False (and a note on stderr) if there is none."""
    try:
        webbrowser.get()
        opened = webbrowser.open(page.resolve().as_uri())
    except webbrowser.Error:
        opened = False
    if not opened:
        print(f"no web browser found: open {page} yourself", file=sys.stderr)
    return opened


def run(args: argparse.Namespace) -> int:
    from contactmech.report import write_demo

    started = time.perf_counter()
    use_agg_backend()
    out = ensure_folder(args.out)
    page, _ = write_demo(out, started)
    figures = sorted(p.name for p in out.glob("*.png")) + sorted(p.name for p in out.glob("*.gif"))
    print(
        f"Wrote summary.json and {len(figures)} figure(s) into {out}/ "
        f"in {time.perf_counter() - started:.1f} s"
    )
    if args.open:
        open_in_browser(page)
    print(f"Report: {page}")
    return 0
