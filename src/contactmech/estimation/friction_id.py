"""Coulomb friction from sliding logs: ``μ`` and its standard error.

While a contact slides, its force is on the edge of the friction cone: ``|f_t| = μ f_n``
(Coulomb's law; for a pusher sliding on a slider's face these are the edges of the motion
cone, Mason 1986). The estimate is least squares through the origin over the sliding samples,

    μ̂ = Σ f_n |f_t| / Σ f_n²,   SE(μ̂) = σ̂ / √(Σ f_n²),   σ̂² = Σ (|f_t| - μ̂ f_n)² / (N - 1),

the slope of a line through the origin (Montgomery & Peck, *Introduction to Linear Regression
Analysis*, §2.10). A sample slides when its ``slip_speed`` exceeds ``slip_threshold`` (all
samples when the log has no ``slip_speed``). A pusher log gives the pusher's force on the
slider ``force`` ``(N, 2)`` and the face's inward normal ``normal`` ``(N, 2)`` instead: the
force splits into ``f_n = f · n`` and ``|f_t| = |f - f_n n|``; samples that slide along the
face lie on the edges of the motion cone, where the force is on the pusher's friction cone.
``residual``: the relative RMS misfit
``σ̂ / (μ̂ f̄_n)``; the estimate is ``INCONSISTENT`` above ``tolerance`` (the samples are not
on one cone: sticking samples mixed in, or a wrong normal).

>>> log = {"normal_force": [1.0, 2.0, 4.0], "tangential_force": [0.3, -0.6, 1.2]}
>>> est = identify_friction(log)
>>> round(est.mu, 12), est.samples
(0.3, 3)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, finite_float

__all__ = ["FrictionEstimate", "FrictionMethod", "identify_friction"]


class FrictionMethod(TextEnum):
    """Least squares through the origin on the sliding samples."""

    SLIDING_LEAST_SQUARES = "sliding_least_squares"


@dataclass(frozen=True, kw_only=True)
class FrictionEstimate(SolverResult):
    """``mu`` with its standard error ``std_error`` from ``samples`` sliding samples."""

    mu: float
    std_error: float
    samples: int
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: FrictionMethod


def identify_friction(
    log: Mapping[str, Any], *, slip_threshold: float = 1e-6, tolerance: float = 0.1
) -> FrictionEstimate:
    """``μ`` from a log of contact forces (module docstring).

    ``log`` columns (equal lengths ``N``): ``normal_force`` ``(N,)`` (N, > 0 in contact) and
    ``tangential_force`` ``(N,)`` or ``(N, 2)`` (N; its magnitude counts), or a pusher's
    ``force`` ``(N, 2)`` with the face normal ``normal`` ``(N, 2)``; optional
    ``slip_speed`` ``(N,)`` (m/s). Samples with ``normal_force <= 0`` are out of contact and
    skipped. Fewer than two sliding samples: ``DEGENERATE``.
    """
    fn, ft = _split_forces(log)
    if ft.ndim == 2:
        ft = np.hypot.reduce(ft, axis=1) if ft.shape[1] > 1 else np.abs(ft[:, 0])
    if ft.shape != fn.shape:
        raise InputError("tangential_force", ft.shape, f"must have {fn.shape[0]} rows")
    ft = np.abs(ft)
    mask = fn > 0
    if "slip_speed" in log:
        slip = finite_array(log["slip_speed"], "slip_speed", shape=(fn.shape[0],))
        mask &= np.abs(slip) > finite_float(slip_threshold, "slip_threshold", low=0.0)
    n = int(mask.sum())
    tolerance = finite_float(tolerance, "tolerance", low=0.0)
    if n < 2:
        return FrictionEstimate(
            mu=float("nan"), std_error=float("nan"), samples=n,
            status=EstimateStatus.DEGENERATE, message=f"{n} sliding samples: need at least 2",
            iterations=0, residual=float("nan"), tolerance=tolerance,
            method=FrictionMethod.SLIDING_LEAST_SQUARES,
        )  # fmt: skip
    x, y = fn[mask], ft[mask]
    sxx = float(x @ x)
    mu = float(x @ y) / sxx
    sigma = float(np.sqrt(np.sum((y - mu * x) ** 2) / (n - 1)))
    se = sigma / np.sqrt(sxx)
    residual = sigma / max(mu * float(x.mean()), 1e-300)
    ok = residual <= tolerance
    return FrictionEstimate(
        mu=mu,
        std_error=float(se),
        samples=n,
        status=EstimateStatus.SOLVED if ok else EstimateStatus.INCONSISTENT,
        message=f"mu = {mu:.4g} +- {se:.2g} from {n} sliding samples"
        + ("" if ok else f"; misfit {residual:.2g} > {tolerance:g}: not one friction cone"),
        iterations=0,
        residual=float(residual),
        tolerance=tolerance,
        method=FrictionMethod.SLIDING_LEAST_SQUARES,
    )


def _split_forces(log: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """``(f_n (N,), f_t (N,) or (N, k))`` from either form of log (see identify_friction)."""
    if "normal_force" in log and "tangential_force" in log:
        fn = finite_array(log["normal_force"], "normal_force", shape=(None,))
        return fn, finite_array(log["tangential_force"], "tangential_force")
    if "force" in log and "normal" in log:
        force = finite_array(log["force"], "force", shape=(None, 2))
        normal = finite_array(log["normal"], "normal", shape=(force.shape[0], 2))
        length = np.hypot(normal[:, 0], normal[:, 1])
        if np.any(length <= 0):
            raise InputError("normal", int(np.argmin(length)), "row is a zero vector")
        normal = normal / length[:, None]
        fn = np.einsum("ij,ij->i", force, normal)
        return fn, force - fn[:, None] * normal
    raise InputError(
        "log", sorted(log), "needs columns normal_force and tangential_force, or force and normal"
    )
