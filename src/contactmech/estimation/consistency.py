"""Filter consistency: normalised estimation error squared and its χ² acceptance bounds.

Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to Tracking and Navigation*
(2001), §5.4.2: for a consistent filter the NEES ``ε_k = e_kᵀ P_k⁻¹ e_k`` (error ``e = x̂ - x``)
is χ² with ``n`` degrees of freedom; averaged over ``R`` independent runs, ``R ε̄_k`` is χ²
with ``R n`` degrees, so the two-sided ``p`` acceptance region of ``ε̄_k`` is
``[χ²_{Rn}((1 - p)/2), χ²_{Rn}((1 + p)/2)] / R``.

>>> nees(np.array([[1.0, 0.0]]), np.eye(2)[None]).tolist()
[1.0]
>>> [round(b, 3) for b in chi2_bounds(2, runs=100)]
[1.627, 2.411]
"""

from __future__ import annotations

import numpy as np
from scipy import stats

__all__ = ["chi2_bounds", "nees"]


def nees(errors: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """``e_kᵀ P_k⁻¹ e_k`` per step: errors ``(T, n)``, covariances ``(T, n, n)`` → ``(T,)``."""
    e = np.asarray(errors, dtype=float)
    p = np.asarray(covariances, dtype=float)
    return np.asarray(np.einsum("ti,ti->t", e, np.linalg.solve(p, e[..., None])[..., 0]))


def chi2_bounds(dof: int, runs: int = 1, probability: float = 0.95) -> tuple[float, float]:
    """Two-sided ``probability`` bounds of the run-averaged NEES of ``dof`` states."""
    lo = stats.chi2.ppf((1 - probability) / 2, dof * runs) / runs
    hi = stats.chi2.ppf((1 + probability) / 2, dof * runs) / runs
    return float(lo), float(hi)
