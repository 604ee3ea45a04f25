"""``contactmech push-mpc FILE [--json] [--plot FILE.png] [--animate FILE.gif]``.

Reads a push-mpc file (:mod:`contactmech.files.push_mpc_file`), runs the closed loop
(:func:`~contactmech.control.push.loop.track_push`: the family-of-modes MPC on the ellipsoidal
model, the push simulator as the plant) with a progress bar, and prints the tracking
errors and solve times. ``--json`` prints :meth:`~contactmech.control.push.loop.PushTracking.
to_dict`: ``times``, ``states`` ``[[x, y, theta, p_y], ...]``, ``reference`` (same shape),
``inputs`` ``[[v_n, v_t], ...]``, ``modes``, ``solve_time`` ``{median, max}`` (s) and
``tracking`` ``{rms_position, final_position_error, final_angle_error, position_tolerance,
angle_tolerance}`` (m, rad), and the run's ``status`` (``completed``: tracked; ``lost``,
``separated``, ``failed``: :class:`~contactmech.control.push.loop.TrackingStatus`),
``success`` and ``message``. A run that did not track prints its status and exits 0, or 1
with ``--strict``; a reference the pusher bounds make impossible is refused (exit 2).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from contactmech.cli._common import (
    add_strict,
    check_outputs,
    dump_json,
    ensure_parent,
    exit_status,
    use_agg_backend,
)
from contactmech.control.push.loop import PushTracking
from contactmech.control.push.task import PushMPCProblem, control_steps, run_push_mpc
from contactmech.files.push_mpc_file import load_push_mpc
from contactmech.progress import Progress

__all__ = ["register", "run", "summary_lines"]


def register(subparsers: Any) -> None:
    """Add the ``push-mpc`` subcommand."""
    p = subparsers.add_parser(
        "push-mpc",
        help="model-predictive control of pushing (family of modes) in closed loop",
        description="Track a reference (line, figure-eight or a push plan) with the "
        "family-of-modes MPC of Hogan & Rodriguez on the push simulator.",
    )
    p.add_argument("file", help="push-mpc file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the run as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="reference, path, errors and modes")
    p.add_argument("--animate", metavar="FILE.gif", help="GIF of the tracked push")
    add_strict(p, "the run did not track its reference (status other than completed)")
    p.set_defaults(run=run)


def summary_lines(problem: PushMPCProblem, run: PushTracking) -> list[str]:
    """The run as a few lines of text."""
    tr = run.tracking
    counts = Counter(run.modes)
    modes = ", ".join(f"{name} {counts[name]}" for name in sorted(counts))
    st = run.to_dict()["solve_time"]
    spec = problem.reference_spec
    return [
        f"{problem.source}: {spec['type']} reference, plant {problem.plant.model.value}, "
        f"MPC {problem.settings.method.value} (N = {problem.settings.horizon}, "
        f"h = {problem.settings.dt:g} s), face {problem.model.face.name}",
        f"  {run.status.value}: {run.message}",
        f"  tracking: RMS position {1e3 * tr.rms_position:.3f} mm, final "
        f"{1e3 * tr.final_position_error:.3f} mm and "
        f"{math.degrees(tr.final_angle_error):.3f} deg",
        f"  solve time per step: median {1e3 * st['median']:.2f} ms, max "
        f"{1e3 * st['max']:.2f} ms; modes: {modes}",
    ]


def _outputs(problem: PushMPCProblem, run: PushTracking, args: argparse.Namespace) -> None:
    if args.plot or args.animate:
        use_agg_backend()
        from contactmech.viz.push_mpc import animate_push_tracking, plot_push_tracking

        if args.plot:
            plot_push_tracking(
                run, problem.shape, Path(problem.source).name, ensure_parent(args.plot)
            )
        if args.animate:
            animate_push_tracking(run, problem.shape, ensure_parent(args.animate))


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech push-mpc``."""
    problem = load_push_mpc(args.file)
    check_outputs(args.plot, args.animate)
    with Progress(control_steps(problem), "push-mpc", stream=sys.stderr) as bar:
        _, result = run_push_mpc(problem, on_step=lambda _: bar.update())
    _outputs(problem, result, args)
    if args.json:
        dump_json(result.to_dict())
    else:
        print("\n".join(summary_lines(problem, result)))
    return exit_status(args, result.success)
