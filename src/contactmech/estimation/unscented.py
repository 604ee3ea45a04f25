"""The unscented Kalman filter (Julier & Uhlmann 1997; scaled sigma points of Wan & van der
Merwe 2000).

``2n + 1`` sigma points ``χ₀ = x``, ``χ_{±i} = x ± (√((n + λ) P))_i`` with
``λ = α² (n + κ) - n``; mean weights ``W₀ = λ / (n + λ)``, ``W_i = 1 / (2 (n + λ))``;
covariance weights the same except ``W₀ᶜ = W₀ + 1 - α² + β``. The process and measurement
models are applied to every point and the moments re-formed; the correction is
:func:`~contactmech.estimation.kalman.gaussian_update` with the sigma points' cross
covariance. On a linear model the filter is the Kalman filter exactly (the tests check it).

>>> ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x[:1] ** 2, np.eye(1) * 0.0,
...                             [[1e-6]])
>>> g = unscented_transform(lambda x: x**2, Gaussian([1.0], [[0.04]]), ukf)
>>> round(float(g.mean[0]), 12), round(float(g.cov[0, 0]), 12)  # E[x²] = 1 + σ², Var = 4σ² + 2σ⁴
(1.04, 0.1632)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from contactmech.estimation.filtering import FilterMethod, Gaussian
from contactmech.estimation.kalman import gaussian_update
from contactmech.validation import finite_array, finite_float, weight_matrix

__all__ = ["UnscentedKalmanFilter", "sigma_points", "unscented_transform"]


@dataclass(frozen=True, eq=False)
class UnscentedKalmanFilter:
    """The unscented Kalman filter.

    ``f(x, u) -> (n,)``, ``h(x) -> (m,)``, ``Q`` ``(n, n)``, ``R`` ``(m, m)``; sigma-point
    parameters ``alpha`` (spread), ``beta`` (2 is optimal for Gaussians), ``kappa``.
    """

    f: Callable[[np.ndarray, np.ndarray | None], np.ndarray]
    h: Callable[[np.ndarray], np.ndarray]
    Q: np.ndarray
    R: np.ndarray
    alpha: float = 1.0
    beta: float = 2.0
    kappa: float = 0.0
    method: FilterMethod = field(default=FilterMethod.UNSCENTED, init=False)

    def __post_init__(self) -> None:
        q = finite_array(self.Q, "Q", shape=(None, None))
        r = finite_array(self.R, "R", shape=(None, None))
        object.__setattr__(self, "Q", weight_matrix(q, q.shape[0], "Q"))
        object.__setattr__(self, "R", weight_matrix(r, r.shape[0], "R"))
        object.__setattr__(self, "alpha", finite_float(self.alpha, "alpha", low=0, strict=True))
        object.__setattr__(self, "beta", finite_float(self.beta, "beta"))
        object.__setattr__(self, "kappa", finite_float(self.kappa, "kappa"))

    def predict(self, belief: Gaussian, u: np.ndarray | None = None) -> Gaussian:
        """The unscented transform of the belief through ``f(·, u)``, plus ``Q``."""
        g = unscented_transform(lambda x: self.f(x, u), belief, self)
        return Gaussian.of(g.mean, g.cov + self.Q)

    def update(self, belief: Gaussian, z: np.ndarray) -> Gaussian:
        """The correction with the sigma points' measurement statistics."""
        points, wm, wc = sigma_points(belief, self.alpha, self.beta, self.kappa)
        zs = np.array([np.asarray(self.h(p), dtype=float) for p in points])
        z_pred = wm @ zs
        dz, dx = zs - z_pred, points - belief.mean
        s = (wc[:, None] * dz).T @ dz + self.R
        cross = (wc[:, None] * dx).T @ dz
        return gaussian_update(belief, np.asarray(z, dtype=float), z_pred, cross, s)

    def moments(self, belief: Gaussian) -> tuple[np.ndarray, np.ndarray]:
        """``(mean, cov)``."""
        return belief.mean, belief.cov


def sigma_points(
    belief: Gaussian, alpha: float = 1.0, beta: float = 2.0, kappa: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Scaled sigma points ``(2n + 1, n)``, mean weights and covariance weights ``(2n + 1,)``.

    The square root is the Cholesky factor of ``(n + λ) P`` (an eigen-decomposition when ``P``
    is only semidefinite).

    >>> pts, wm, wc = sigma_points(Gaussian([0.0, 0.0], np.eye(2)))
    >>> pts.shape, float(wm.sum()), float(wm @ pts[:, 0])
    ((5, 2), 1.0, 0.0)
    """
    n = belief.mean.shape[0]
    lam = alpha**2 * (n + kappa) - n
    scaled = (n + lam) * belief.cov
    try:
        root = np.linalg.cholesky(scaled)
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(scaled)
        root = v * np.sqrt(np.clip(w, 0.0, None))
    points = np.vstack([belief.mean, belief.mean + root.T, belief.mean - root.T])
    wm = np.full(2 * n + 1, 0.5 / (n + lam))
    wm[0] = lam / (n + lam)
    wc = wm.copy()
    wc[0] += 1.0 - alpha**2 + beta
    return points, wm, wc


def unscented_transform(
    fun: Callable[[np.ndarray], np.ndarray], belief: Gaussian, params: UnscentedKalmanFilter
) -> Gaussian:
    """The Gaussian of ``fun(x)`` for ``x ~ belief`` by the sigma points of ``params``."""
    points, wm, wc = sigma_points(belief, params.alpha, params.beta, params.kappa)
    ys = np.array([np.asarray(fun(p), dtype=float) for p in points])
    mean = wm @ ys
    d = ys - mean
    return Gaussian.of(mean, (wc[:, None] * d).T @ d)
