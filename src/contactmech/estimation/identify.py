"""An identification file run: the estimator its ``problem`` names, on its log.

:func:`run_identify` dispatches an :class:`~contactmech.files.identify_file.IdentifyProblem`
through :data:`ESTIMATORS` (:func:`~contactmech.estimation.identify_friction`,
:func:`~contactmech.estimation.identify_limit_surface`,
:func:`~contactmech.estimation.identify_inertia`,
:func:`~contactmech.estimation.infer_articulation`) and returns the estimate with its JSON
fields (``contactmech identify --json``, listed in :mod:`contactmech.cli.identify`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from contactmech.estimation import (
    identify_friction,
    identify_inertia,
    identify_limit_surface,
    infer_articulation,
)
from contactmech.files.identify_file import IdentifyKind, IdentifyProblem

__all__ = ["ESTIMATORS", "run_identify"]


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
    """The estimate of ``problem`` and its JSON fields (:mod:`contactmech.cli.identify`)."""
    result, fields = ESTIMATORS[problem.kind](problem)
    core = {
        "file": problem.source, "data": problem.data, "problem": problem.kind,
        "status": result.status, "success": result.success, "message": result.message,
        "iterations": result.iterations, "residual": result.residual,
        "tolerance": result.tolerance,
    }  # fmt: skip
    return result, core | fields
