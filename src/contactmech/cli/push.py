"""``contactmech push FILE [--json] [--plot FILE.png] [--animate FILE.gif]``.

Reads a push file, runs :func:`~contactmech.pushing.analyze_push` and prints its
:class:`~contactmech.pushing.PushReport`: the limit surface (``f_max``, ``tau_max``, ``c`` and
how far the ellipsoid is from the exact surface), the contact mode and the slider's body twist
at its centre of friction (slider frame), the motion cone, for two contacts the
stable-pushing verdict and the stable translation directions, and with a ``duration`` the
trajectory ``[[t, x, y, θ], ...]`` of the slider frame (``[]`` without a duration). Under
force control (``pusher.force``) the twist is the slider's unit twist direction, with
``applied_force``, ``contact_force``, ``moves`` and ``load_factor``.
The JSON fields are described in :meth:`~contactmech.pushing.PushReport.to_dict`; with
``sensors:`` in the file (force/torque sensors on the pusher) it adds ``sensors: {name: {type,
target, frame, columns, final, mean, min, max, readings}}`` (``readings`` one ``[f_x, f_y,
τ]`` per step; :mod:`~contactmech.pushing.pusher_sensing`). ``--csv FILE`` (needs a duration)
writes one row per step, the columns of :func:`~contactmech.pushing.pusher_sensing.push_log`
(``identify`` reads its ``force_x, force_y, normal_x, normal_y, slip_speed`` for friction).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli._common import check_outputs, dump_json, ensure_parent, use_agg_backend
from contactmech.errors import InputError
from contactmech.files.push_file import load_push
from contactmech.progress import Progress
from contactmech.pushing.pusher_sensing import push_log
from contactmech.pushing.report import PushReport, analyze_push

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``push`` subcommand."""
    p = subparsers.add_parser(
        "push",
        help="quasi-static planar pushing of a push file",
        description="Limit surface, contact mode, slider twist, motion cone, stable pushing "
        "and (with a duration) the trajectory of the slider of a push file.",
    )
    p.add_argument("file", help="push file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument(
        "--plot", metavar="FILE.png", help="figure of the push (and <stem>_limit_surface.png)"
    )
    p.add_argument("--animate", metavar="FILE.gif", help="GIF of the trajectory")
    p.add_argument(
        "--csv", metavar="FILE", help="one row per trajectory step (pose, forces, sensors)"
    )
    p.set_defaults(run=run)


def _figures(report: PushReport, title: str, path: Path) -> list[str]:
    use_agg_backend()
    from contactmech.viz.pushing import write_push_figures

    return write_push_figures(report, title, ensure_parent(path))


def _text(report: PushReport) -> list[str]:
    out, ls = report.to_dict(), report.setup.limit_surface
    tw = out["twist"]
    extra = f"  stable={out['stable']}" if "stable" in out else ""
    if "moves" in out:
        extra = f"  moves={out['moves']} (load factor {out['load_factor']:.4g}, force control)"
    lines = [
        out["file"],
        f"  limit surface ({ls.model.value}): f_max = {ls.f_max:.5g} N, "
        f"tau_max = {ls.tau_max:.5g} N m, c = {ls.c:.5g} m; ellipsoid vs exact: "
        f"max radial error {report.distance.max_radial_error:.2%}",
        f"  mode={out['mode']}  twist=({tw[0]:.5g}, {tw[1]:.5g}, {tw[2]:.5g}){extra}",
    ]
    if (tr := report.trajectory) is not None:
        x, y, th = tr.poses[-1]
        lines.append(
            f"  after {tr.times[-1]:.3g} s: x = {x:.4g} m, y = {y:.4g} m, "
            f"theta = {math.degrees(th):.4g} deg ({tr.status.value})"
        )
    return lines


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech push``."""
    check_outputs(args.plot, args.animate, args.csv)
    setup = load_push(args.file).setup
    if args.csv and not setup.duration:
        raise InputError("duration", setup.duration, "--csv needs a duration in the push file",
                         args.file)  # fmt: skip
    if args.animate and not setup.duration:
        raise InputError(
            "duration", setup.duration, "--animate needs a duration in the push file", args.file
        )
    steps = 0 if setup.duration is None else math.ceil(setup.duration / setup.timestep)
    with Progress(steps, "push", stream=sys.stderr) as bar:
        report = analyze_push(setup, on_step=lambda _: bar.update())
    out = report.to_dict()
    if args.plot:
        out["figures"] = _figures(report, Path(args.file).name, Path(args.plot))
    if args.animate and report.trajectory is not None:
        use_agg_backend()
        from contactmech.viz.pushing import animate_push

        animate_push(setup.slider, report.trajectory, ensure_parent(args.animate))
    if args.csv:
        _write_csv(report, Path(args.csv))
    if args.json:
        dump_json(out)
    else:
        print("\n".join(_text(report)))
    return 0


def _write_csv(report: PushReport, path: Path) -> None:
    """``--csv``: :func:`~contactmech.pushing.pusher_sensing.push_log`."""
    tr = report.trajectory
    assert tr is not None
    setup = report.setup
    header, table = push_log(setup.limit_surface, tr.times, tr.poses, tr.twists, tr.pusher,
                             setup.normals[0], report.sensors)  # fmt: skip
    np.savetxt(ensure_parent(path), table, delimiter=",", header=",".join(header),
               comments="", fmt="%.12g")  # fmt: skip
