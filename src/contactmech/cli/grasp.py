"""``contactmech grasp FILE [--json] [--plot DIR] [--robust]``: analyse every grasp of a file.

A grasp with ``fingers`` also gets LP3 (:func:`~contactmech.grasp.fingers.finger_closure`),
printed under the table and as ``"fingers"`` in ``--json``; ``--robust`` adds the robust
Ferrari-Canny epsilon of every grasp (:func:`~contactmech.grasp.robust.robust_quality`,
seed 0, the settings of ``plan-grasp --robust``) as ``"robust"``; a grasp with an ``object``
has it in ``"object"`` and drawn in ``--plot``.

``contactmech grasp --batch FILE.npz [--out VERDICTS.npz]``: force closure of a batch of
grasps given as arrays (:mod:`contactmech.files.batch_file`); writes the verdicts, or without
``--out`` prints how many grasps ended with each status.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from contactmech.cli._common import check_outputs, dump_json
from contactmech.errors import InputError
from contactmech.files.grasp_file import GraspEntry, load_grasp_file
from contactmech.grasp.batch import BatchClosureResult, force_closure_batch
from contactmech.grasp.fingers import FingerClosure, finger_closure
from contactmech.grasp.report import GraspReport, analyze_grasp
from contactmech.grasp.robust import RobustQuality, robust_quality
from contactmech.grasp.summary import format_table, yes_no
from contactmech.viz.grasp_files import write_plots

__all__ = ["format_table", "register", "run", "write_plots"]


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "grasp",
        help="form closure, force closure and antipodal tests of the grasps in a file",
        description="Analyse every grasp of a grasp file (YAML or JSON), or decide force "
        "closure of a batch of grasps given as arrays (--batch FILE.npz).",
    )
    parser.add_argument("file", nargs="?", help="grasp file (.yaml, .yml or .json)")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--plot", metavar="DIR", help="write one PNG per grasp into DIR")
    parser.add_argument(
        "--batch",
        metavar="FILE.npz",
        help="arrays points, normals, mu (optional: torsion, center, model): force closure "
        "of every grasp, a count summary unless --out is given",
    )
    parser.add_argument(
        "--out", metavar="VERDICTS.npz", help="with --batch: write closed, d_star, rank, status"
    )
    from contactmech.cli.plan_grasp import add_robust_arguments

    add_robust_arguments(parser, "also print the robust Ferrari-Canny epsilon of every grasp")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.batch is not None:
        return run_batch(args)
    if args.out is not None:
        raise InputError("--out", args.out, "is for --batch only")
    if args.file is None:
        raise InputError("FILE", None, "give a grasp file, or --batch FILE.npz")
    from contactmech.cli.plan_grasp import robust_settings

    settings = robust_settings(args, seed=0)
    if args.plot:  # a folder of figures: it must be creatable and writable before the work
        check_outputs(Path(args.plot) / "grasp.png")
    entries = load_grasp_file(args.file)
    reports = [analyze_grasp(e.grasp) for e in entries]
    fingers = [finger_closure(e.grasp, e.fingers, e.where) if e.fingers else None for e in entries]
    robust = [robust_quality(e.grasp, **settings) if args.robust else None for e in entries]
    if args.json:
        decided = all(
            r.success for rep in reports for r in (rep.form_closure, rep.force_closure)
        ) and all(rep.force_closure_exact.success for rep in reports)
        dump_json(
            {
                "status": "solved" if decided else "solver_failed",
                "success": decided,
                "grasps": [entry_dict(*row) for row in zip(entries, reports, fingers, robust)],
            }
        )
    else:
        print(format_table(reports))
        extra = format_extras(reports, fingers, robust)
        if extra:
            print(extra)
    if args.plot:
        paths = write_plots(reports, Path(args.plot), entries)
        if not args.json:
            print(f"wrote {len(paths)} figure(s) to {args.plot}")
    return 0


def entry_dict(
    entry: GraspEntry,
    report: GraspReport,
    fingers: FingerClosure | None,
    robust: RobustQuality | None,
) -> dict[str, Any]:
    """``report.to_dict()`` plus ``object``, ``fingers`` and ``robust`` when present."""
    out = report.to_dict()
    if entry.object is not None:
        out["object"] = entry.object.to_dict()
    if fingers is not None:
        out["fingers"] = fingers.to_dict()
    if robust is not None:
        out["robust"] = robust.to_dict()
    return out


def format_extras(
    reports: list[GraspReport],
    fingers: list[FingerClosure | None],
    robust: list[RobustQuality | None],
) -> str:
    """Lines under the table: LP3 with the fingers' joint torques, and robust quality."""
    lines: list[str] = []
    for rep, fc in zip(reports, fingers):
        if fc is None:
            continue
        r = fc.closure
        d3 = "not run (no force closure)" if r.lp3_d_star is None else f"d* = {r.lp3_d_star:.4g}"
        lines.append(
            f"{rep.grasp.name}: LP3 with {len(fc.fingers)} finger(s): {d3}, "
            f"closed: {yes_no(r.closed)} ({r.status.value})"
        )
        for f, tau in zip(fc.fingers, fc.joint_torques):
            torques = ", ".join(f"{t:.4g}" for t in tau)
            lines.append(f"  {f.name} on contact {f.contact}: joint torques ({torques})")
    for rep, rq in zip(reports, robust):
        if rq is None:
            continue
        lines.append(
            f"{rep.grasp.name}: robust {rq.metric}: nominal {rq.nominal:.4g}, mean "
            f"{rq.mean:.4g}, q{rq.q:g} {rq.quantile:.4g}, std {rq.std:.3g} over {rq.samples} "
            f"samples ({rq.status.value})"
        )
    return "\n".join(lines)


def run_batch(args: argparse.Namespace) -> int:
    """``--batch``: read the arrays, decide every grasp, write or summarise the verdicts."""
    from contactmech.files.batch_file import load_grasp_batch, save_verdicts

    flags = (("FILE", args.file), ("--json", args.json), ("--plot", args.plot))
    for flag, given in (*flags, ("--robust", args.robust)):
        if given:
            raise InputError(flag, given, "cannot be combined with --batch")
    check_outputs(args.out)
    batch = load_grasp_batch(args.batch)
    try:
        result = force_closure_batch(
            batch.points,
            batch.normals,
            batch.mu,
            model=batch.model,
            torsion=batch.torsion,
            center=batch.center,
        )
    except InputError as exc:  # name the file as well as the array and index
        raise InputError(exc.field, exc.value, exc.reason, batch.source) from None
    if args.out is None:
        print(format_counts(result))
    else:
        path = save_verdicts(args.out, result)
        print(f"wrote {len(result)} verdicts to {path}")
    return 0


def format_counts(result: BatchClosureResult) -> str:
    """``B grasps: X closed, Y not closed`` and one line per status."""
    counts = result.counts()
    total = len(result)
    closed = int(result.closed.sum())
    lines = [f"{total} grasps: {closed} closed, {total - closed} not closed"]
    width = max(len(s.value) for s in counts)
    lines += [f"  {s.value.ljust(width)}  {n}" for s, n in counts.items()]
    return "\n".join(lines)
