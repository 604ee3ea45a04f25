"""``contactmech dmp FILE [--json] [--plot FILE.png]``.

Reads a DMP file (:mod:`contactmech.files.dmp_file`), imitates its demonstration with a
:class:`~contactmech.control.DMP` and rolls it out with the file's ``start``, ``goal``,
``tau`` and ``dt``. ``--json`` prints:

- ``status`` (``completed``, or ``diverged`` when the rollout is not finite) and ``success``;
- ``file``, ``demonstration``, ``n_dims``, ``n_basis``, ``start``, ``goal``, ``tau``, ``dt``;
- ``fallback``: per dimension, whether it starts and ends at the same point and is scaled by
  its amplitude instead of ``g − y0``;
- ``imitation_error``: the largest ``|y − y_demo|`` over the demonstration's samples and
  dimensions of the rollout with the demonstration's own start, goal and duration (linear
  interpolation between rollout steps);
- ``times``, ``positions``, ``velocities`` of the new rollout, subsampled to at most
  :data:`MAX_JSON_SAMPLES` + 1 rows: every ``stride``-th step (``stride`` is printed) plus the
  last one.

The run itself (:func:`run_dmp`, :class:`DmpRun`) lives in :mod:`contactmech.control.dmp`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli._common import (
    check_outputs,
    dump_json,
    ensure_parent,
    use_agg_backend,
    warn_user,
)
from contactmech.control.dmp import (  # re-exported
    MAX_JSON_SAMPLES,
    REPRODUCTION_STEP,
    DmpRun,
    run_dmp,
)
from contactmech.files.dmp_file import load_dmp

__all__ = ["MAX_JSON_SAMPLES", "REPRODUCTION_STEP", "DmpRun", "register", "run", "run_dmp"]


def register(subparsers: Any) -> None:
    """Add the ``dmp`` subcommand."""
    p = subparsers.add_parser(
        "dmp",
        help="imitate a demonstration with a DMP and roll it out",
        description="Fit a Dynamic Movement Primitive to the demonstration CSV of a DMP file "
        "and roll it out with the file's start, goal, tau and dt.",
    )
    p.add_argument("file", help="DMP file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="figure of demonstration and rollout")
    p.set_defaults(run=run)


def _text(result: DmpRun) -> list[str]:
    p = result.problem
    _, pos, _ = result.rollout

    def fmt(values: np.ndarray) -> str:
        return ", ".join(f"{v:.4g}" for v in values)

    fallback = [d for d, f in enumerate(result.dmp.fallback) if f]
    return [
        p.source,
        f"  demonstration {p.demonstration}: {len(p.times)} samples, {p.n_dims} dimensions, "
        f"{p.times[-1] - p.times[0]:.4g} s; imitation error {result.imitation_error:.3g}",
        f"  start = goal fallback (scaled by amplitude) in dimensions: {fallback or 'none'}",
        f"  rollout tau = {p.tau:.4g} s, dt = {p.dt:.3g} s: from ({fmt(pos[0])}) "
        f"to ({fmt(pos[-1])}), goal ({fmt(p.goal)})",
    ]


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech dmp``."""
    problem = load_dmp(args.file)
    check_outputs(args.plot)
    samples = len(problem.times)
    if problem.n_basis > samples // 2:
        warn_user(
            "dmp",
            f"{problem.source}: n_basis {problem.n_basis} is more than half the "
            f"{samples} samples of the demonstration: the fit is underdetermined between "
            "samples (check the imitation error)",
        )
    result = run_dmp(problem)
    out = result.to_dict()
    if args.plot:
        use_agg_backend()
        import matplotlib.pyplot as plt

        from contactmech.viz.dmp import plot_dmp

        path = ensure_parent(args.plot)
        p = result.problem
        rollouts = {"reproduction": result.reproduction, "rollout": result.rollout}
        fig = plot_dmp(p.times, p.path, rollouts, Path(args.file).name)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out["figures"] = [str(path)]
    if args.json:
        dump_json(out)
    else:
        print("\n".join(_text(result)))
    return 0
