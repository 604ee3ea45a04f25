"""The filter interface, a Gaussian belief, and one driver that runs any filter over a log.

A filter is a small object with ``predict(belief, u)``, ``update(belief, z)`` and
``moments(belief) -> (mean, cov)`` (the :class:`Filter` protocol): Kalman, extended,
unscented (Gaussian beliefs) and particle filters (weighted samples) all fit, so trackers
compose them without knowing which one runs. :func:`run_filter` alternates the two steps over
a measurement sequence; a row of ``NaN`` is a dropout (predict only).

The prediction/correction recursion is the Bayes filter (Thrun, Burgard & Fox, *Probabilistic
Robotics*, Table 2.1): ``bel⁻(x_k) = ∫ p(x_k | x_{k-1}, u_k) bel(x_{k-1})``, then
``bel(x_k) ∝ p(z_k | x_k) bel⁻(x_k)``.

>>> from contactmech.estimation.kalman import KalmanFilter
>>> kf = KalmanFilter(F=[[1.0]], Q=[[0.0]], H=[[1.0]], R=[[1.0]])
>>> run = run_filter(kf, Gaussian([0.0], [[1.0]]), [[2.0], [np.nan]])
>>> run.means.ravel().tolist(), run.covariances.ravel().tolist(), run.updates
([1.0, 1.0], [0.5, 0.5], 1)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array

__all__ = ["Filter", "FilterMethod", "FilterRun", "Gaussian", "run_filter"]


@dataclass(frozen=True, eq=False)
class Gaussian:
    """A Gaussian belief: ``mean`` ``(n,)`` and ``cov`` ``(n, n)`` (symmetric, PSD)."""

    mean: np.ndarray
    cov: np.ndarray

    def __post_init__(self) -> None:
        mean = finite_array(self.mean, "mean", shape=(None,))
        n = mean.shape[0]
        cov = finite_array(self.cov, "cov", shape=(n, n))
        object.__setattr__(self, "mean", mean)
        object.__setattr__(self, "cov", 0.5 * (cov + cov.T))

    @classmethod
    def of(cls, mean: np.ndarray, cov: np.ndarray) -> Gaussian:
        """A belief from a filter's own arrays (finite, right shapes): no re-validation,
        only the symmetrisation."""
        g = object.__new__(cls)
        object.__setattr__(g, "mean", mean)
        object.__setattr__(g, "cov", 0.5 * (cov + cov.T))
        return g


class FilterMethod(TextEnum):
    """Which filter produced a run."""

    KALMAN = "kalman"
    EXTENDED = "extended_kalman"
    UNSCENTED = "unscented_kalman"
    PARTICLE = "particle"


class Filter(Protocol):
    """What :func:`run_filter` and the trackers call."""

    method: FilterMethod

    def predict(self, belief: Any, u: np.ndarray | None = None) -> Any:
        """The belief after the process model (with control ``u``)."""

    def update(self, belief: Any, z: np.ndarray) -> Any:
        """The belief after measurement ``z``."""

    def moments(self, belief: Any) -> tuple[np.ndarray, np.ndarray]:
        """Mean ``(n,)`` and covariance ``(n, n)`` of a belief."""


@dataclass(frozen=True, kw_only=True)
class FilterRun(SolverResult):
    """A filter over a log: posterior ``means`` ``(T, n)`` and ``covariances`` ``(T, n, n)``
    after each step, the number of measurement ``updates``, and the final ``belief``.
    ``residual``: the largest asymmetry or negative eigenvalue of a covariance, relative to
    its largest eigenvalue (a broken filter loses positive definiteness); ``tolerance``: 1e-9.
    """

    means: np.ndarray
    covariances: np.ndarray
    updates: int
    belief: Any
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: FilterMethod


_PSD_TOL = 1e-9


def run_filter(
    flt: Filter,
    prior: Any,
    measurements: Any,
    controls: Sequence[Any] | np.ndarray | None = None,
    *,
    predict_first: bool = False,
) -> FilterRun:
    """Run ``flt`` from ``prior`` over ``measurements`` ``(T, m)`` (rows of NaN: no reading).

    ``controls`` ``(T, k)`` or ``None``; ``predict_first``: predict before the first update
    (the prior is then the belief one step before the first measurement). Step ``k``
    predicts with ``controls[k]`` (except the first when not ``predict_first``) and updates
    with ``measurements[k]``.
    """
    z = np.asarray(measurements, dtype=float)
    if z.ndim != 2:
        raise InputError("measurements", measurements, f"must be (T, m), has shape {z.shape}")
    if np.any(np.isinf(z)):
        raise InputError("measurements", measurements, "must be finite or NaN (a dropout)")
    steps = z.shape[0]
    u = None if controls is None else np.asarray(controls, dtype=float)
    if u is not None and (u.shape[0] != steps or not np.all(np.isfinite(u))):
        raise InputError("controls", controls, f"must be {steps} finite rows")
    belief = prior
    means, covs, updates, worst = [], [], 0, 0.0
    for k in range(steps):
        if k > 0 or predict_first:
            belief = flt.predict(belief, None if u is None else u[k])
        if not np.any(np.isnan(z[k])):
            belief = flt.update(belief, z[k])
            updates += 1
        mean, cov = flt.moments(belief)
        means.append(mean)
        covs.append(cov)
        worst = max(worst, _psd_defect(cov))
    ok = worst <= _PSD_TOL and bool(np.all(np.isfinite(means)))
    return FilterRun(
        means=np.asarray(means).reshape(steps, -1),
        covariances=np.asarray(covs).reshape(steps, *np.shape(covs)[1:]),
        updates=updates,
        belief=belief,
        status=EstimateStatus.SOLVED if ok else EstimateStatus.NOT_CONVERGED,
        message=f"{steps} steps, {updates} updates"
        + ("" if ok else f": a covariance lost definiteness ({worst:.2e})"),
        iterations=steps,
        residual=worst,
        tolerance=_PSD_TOL,
        method=flt.method,
    )


def _psd_defect(cov: np.ndarray) -> float:
    """Asymmetry and negative eigenvalue of ``cov`` relative to its largest eigenvalue."""
    if not np.all(np.isfinite(cov)):
        return float("inf")
    eig = np.linalg.eigvalsh(0.5 * (cov + cov.T))
    scale = max(float(np.abs(eig).max()), 1e-300)
    asym = float(np.abs(cov - cov.T).max())
    return max(asym, -float(eig.min()), 0.0) / scale
