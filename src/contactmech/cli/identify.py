"""``contactmech identify FILE [--json] [--plot FILE.png]``.

Reads an identification file (:mod:`contactmech.files.identify_file`), runs the estimator
its ``problem`` names (:func:`~contactmech.estimation.identify_friction`,
:func:`~contactmech.estimation.identify_limit_surface`,
:func:`~contactmech.estimation.identify_inertia`,
:func:`~contactmech.estimation.infer_articulation`) on its log and prints the estimate.
``--json`` prints ``file``, ``data``, ``problem``, ``samples``, the result's core
(``status``, ``success``, ``message``, ``iterations``, ``residual``, ``tolerance``) and:

- friction: ``mu``, ``std_error``;
- limit_surface: ``model``, ``f_max``, ``tau_max``, ``c``, ``twist_error`` (rad),
  ``exponents`` and ``coefficients`` of the polynomial in the scaled wrench,
  ``force_scale``, ``length``;
- inertia: ``links`` (per link ``mass``, ``center`` in the link frame, ``inertia`` about the
  centre, ``joint_inertia`` about the joint), ``base_names``, ``base_parameters`` (the
  consistent estimate), ``least_squares`` and ``std_error`` (plain least squares),
  ``least_squares_consistent``, ``min_eigenvalue``;
- articulation: ``kind``, ``axis``, ``point``, ``motion``, ``angle_residual``, ``fits``.

A failed estimate (too few samples, solver failure, misfit beyond the tolerance) is reported
with its status and exit status 0: the command ran, the data did not decide.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from contactmech.cli._common import dump_json, ensure_parent, use_agg_backend
from contactmech.estimation import (
    identify_friction,
    identify_inertia,
    identify_limit_surface,
    infer_articulation,
)
from contactmech.files.identify_file import IdentifyKind, IdentifyProblem, load_identify

__all__ = ["register", "run", "run_identify"]


def _friction(p: IdentifyProblem) -> tuple[Any, dict[str, Any]]:
    est = identify_friction(p.log, **p.options)
    return est, {"mu": est.mu, "std_error": est.std_error, "samples": est.samples}


def _limit_surface(p: IdentifyProblem) -> tuple[Any, dict[str, Any]]:
    est = identify_limit_surface(p.log["wrenches"], p.log["twists"], **p.options)
    return est, {
        "model": est.model, "samples": est.samples, "f_max": est.f_max, "tau_max": est.tau_max,
        "c": est.c, "twist_error": est.twist_error, "exponents": est.exponents,
        "coefficients": est.coefficients, "force_scale": est.force_scale, "length": est.length,
    }  # fmt: skip


def _inertia(p: IdentifyProblem) -> tuple[Any, dict[str, Any]]:
    assert p.robot is not None
    est = identify_inertia(p.robot, p.log, **p.options)
    links = [
        {"mass": row[0], "center": center, "inertia": inertia, "joint_inertia": row[3]}
        for row, center, inertia in zip(est.parameters, est.centers, est.inertias, strict=True)
    ]
    return est, {
        "robot": p.robot.name, "samples": est.samples, "links": links,
        "base_names": est.base_names, "base_parameters": est.base_parameters,
        "least_squares": est.least_squares, "std_error": est.std_error,
        "least_squares_consistent": est.least_squares_consistent,
        "min_eigenvalue": est.min_eigenvalue,
    }  # fmt: skip


def _articulation(p: IdentifyProblem) -> tuple[Any, dict[str, Any]]:
    est = infer_articulation(p.log["poses"], **p.options)
    return est, {
        "kind": est.kind, "samples": len(p.log["poses"]), "axis": est.axis, "point": est.point,
        "motion": est.motion, "angle_residual": est.angle_residual, "fits": est.fits,
    }  # fmt: skip


#: One estimator per problem kind.
ESTIMATORS: dict[IdentifyKind, Callable[[IdentifyProblem], tuple[Any, dict[str, Any]]]] = {
    IdentifyKind.FRICTION: _friction,
    IdentifyKind.LIMIT_SURFACE: _limit_surface,
    IdentifyKind.INERTIA: _inertia,
    IdentifyKind.ARTICULATION: _articulation,
}


def run_identify(problem: IdentifyProblem) -> tuple[Any, dict[str, Any]]:
    """The estimate of ``problem`` and its JSON fields (module docstring)."""
    result, fields = ESTIMATORS[problem.kind](problem)
    core = {
        "file": problem.source, "data": problem.data, "problem": problem.kind,
        "status": result.status, "success": result.success, "message": result.message,
        "iterations": result.iterations, "residual": result.residual,
        "tolerance": result.tolerance,
    }  # fmt: skip
    return result, core | fields


def register(subparsers: Any) -> None:
    """Add the ``identify`` subcommand."""
    p = subparsers.add_parser(
        "identify",
        help="identify friction, a limit surface, link inertias or a joint from a log",
        description="Run the identification an identification file names (problem: friction, "
        "limit_surface, inertia or articulation) on its CSV log and print the estimate.",
    )
    p.add_argument("file", help="identification file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="figure of the data and the fit")
    p.set_defaults(run=run)


def _text(out: dict[str, Any]) -> list[str]:
    lines = [f"{out['file']}: {out['problem'].value} from {out['data']} ({out['samples']} "
             f"samples)", f"  {out['status'].value}: {out['message']}"]  # fmt: skip
    kind = out["problem"]
    if kind is IdentifyKind.FRICTION:
        lines.append(f"  mu = {out['mu']:.4g} +- {out['std_error']:.2g}")
    elif kind is IdentifyKind.LIMIT_SURFACE:
        lines.append(f"  f_max = {out['f_max']:.4g} N, tau_max = {out['tau_max']:.4g} N m, "
                     f"c = {out['c']:.4g} m")  # fmt: skip
    elif kind is IdentifyKind.INERTIA:
        rows = zip(out["base_names"], out["base_parameters"], out["least_squares"],
                   out["std_error"], strict=True)  # fmt: skip
        for name, b, ls, se in rows:
            lines.append(f"  {name:>6}: {b:.5g} (least squares {ls:.5g} +- {se:.2g})")
    else:
        lines.append(f"  {out['kind'].value}: axis {out['axis'].round(4).tolist()}, "
                     f"motion {out['motion']:.4g}")  # fmt: skip
    return lines


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech identify``."""
    problem = load_identify(args.file)
    result, out = run_identify(problem)
    if args.plot:
        use_agg_backend()
        import matplotlib.pyplot as plt

        from contactmech.viz.identification import plot_identification

        path = ensure_parent(args.plot)
        fig = plot_identification(problem.kind.value, problem.log, result, Path(args.file).name)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        out["figures"] = [str(path)]
    if args.json:
        dump_json(out)
    else:
        print("\n".join(_text(out)))
    return 0
