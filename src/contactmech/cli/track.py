"""``contactmech track FILE [--json] [--plot FILE.png] [--strict]``.

Reads a track file (:mod:`contactmech.files.track_file`), runs its push-MPC task (a straight
line or the figure-eight) as the truth, senses it with noisy vision (pose at a rate, with a
dropout) and the pusher's force/torque sensor, tracks the slider with the pushing tracker
(:func:`~contactmech.estimation.track_run.run_track`) and prints the estimate's RMSE, raw
vision's RMSE and the consistency (NEES against its 95 % χ² bounds). ``--json`` prints
:meth:`~contactmech.estimation.track_run.TrackReport.to_dict` (``status``, ``success``,
``message``, ``rmse``, ``raw_rmse``, ``nees``, ``error_after_dropout``, ...); ``--plot``
draws the tracked path with 2σ covariance ellipses and the errors against time. A run whose
estimate is no better than raw vision is ``inconsistent``: exit 0, or 1 with ``--strict``.
A bad file is one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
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
from contactmech.errors import InputError
from contactmech.estimation.track_run import TrackReport, run_track
from contactmech.files.track_file import load_track

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``track`` subcommand."""
    p = subparsers.add_parser(
        "track",
        help="track a sensed push (vision and the pusher's F/T) with the pushing tracker",
        description="Run a track file's push-MPC task, sense it (noisy vision with a dropout, "
        "the pusher's force/torque sensor), track the slider and report RMSE and NEES.",
    )
    p.add_argument("file", help="track file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="tracked path, ellipses and errors")
    add_strict(p, "the estimate is no better than raw vision (status other than solved)")
    p.set_defaults(run=run)


def _text(source: str, report: TrackReport) -> list[str]:
    rmse, raw = report.rmse, report.raw_rmse
    lo, hi = report.nees_bounds
    lines = [
        source,
        f"  {report.status.value}: {report.message}",
        f"  estimate RMSE: {1e3 * rmse['position']:.3g} mm, {rmse['angle']:.3g} rad "
        f"(contact offset {1e3 * rmse['contact_offset']:.3g} mm); raw vision: "
        f"{1e3 * raw['position']:.3g} mm, {raw['angle']:.3g} rad",
        f"  NEES: mean {report.nees_mean:.3g} (95 % bounds {lo:.3g} .. {hi:.3g})",
    ]
    if report.dropout.any():
        lines.append(f"  error when vision returns: {1e3 * report.error_after_dropout:.3g} mm")
    return lines


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech track``."""
    if args.plot is not None and Path(args.plot).suffix.lower() != ".png":
        raise InputError("--plot", args.plot, "must end with .png")
    check_outputs(args.plot)
    problem = load_track(args.file)
    report = run_track(problem)
    out = {"file": str(args.file), **report.to_dict()}
    if args.plot:
        use_agg_backend()
        import matplotlib.pyplot as plt

        from contactmech.viz.tracking import plot_tracked_push

        every = max(1, len(report.times) // 20)
        fig = plot_tracked_push(report.times, report.truth, report.vision, report.means,
                                report.covariances, report.dropout, every=every,
                                title=Path(args.file).name)  # fmt: skip
        path = ensure_parent(args.plot)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out["figures"] = [str(path)]
    if args.json:
        dump_json(out)
    else:
        print("\n".join(_text(str(args.file), report)))
    return exit_status(args, report.success)
