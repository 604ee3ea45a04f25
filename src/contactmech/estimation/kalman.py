"""Linear and extended Kalman filters on :class:`~contactmech.estimation.filtering.Gaussian`.

Kalman (1960); Thrun, Burgard & Fox, *Probabilistic Robotics*, Tables 3.1 and 3.3. Process
``x_k = F x_{k-1} + B u_k + w``, ``w ~ N(0, Q)``; measurement ``z = H x + v``, ``v ~ N(0, R)``:

    predict:  x⁻ = F x + B u,          P⁻ = F P Fᵀ + Q
    update:   S = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ S⁻¹,  x = x⁻ + K (z - H x⁻),
              P = (I - K H) P⁻ (I - K H)ᵀ + K R Kᵀ      (Joseph form: stays PSD)

The extended filter replaces ``F x + B u`` and ``H x`` by ``f(x, u)`` and ``h(x)`` and ``F``,
``H`` by their Jacobians at the current mean. The predicted covariance of a time-invariant
filter converges to the solution of the discrete algebraic Riccati equation
``P = F P Fᵀ - F P Hᵀ (H P Hᵀ + R)⁻¹ H P Fᵀ + Q`` (the tests check it against scipy).

>>> kf = KalmanFilter(F=[[1.0, 1.0], [0.0, 1.0]], Q=0.01 * np.eye(2), H=[[1.0, 0.0]], R=[[0.25]])
>>> g = kf.update(kf.predict(Gaussian([0.0, 1.0], np.eye(2))), [1.2])
>>> g.mean.round(4).tolist()
[1.1779, 1.0885]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.estimation.filtering import FilterMethod, Gaussian
from contactmech.validation import finite_array, weight_matrix

__all__ = ["ExtendedKalmanFilter", "KalmanFilter", "gaussian_update", "numerical_jacobian"]


def gaussian_update(
    prior: Gaussian, z: np.ndarray, z_pred: np.ndarray, cross: np.ndarray, s: np.ndarray
) -> Gaussian:
    """The Kalman correction from the predicted measurement ``z_pred`` ``(m,)``, the
    state-measurement cross covariance ``cross`` ``(n, m)`` and innovation covariance ``s``
    ``(m, m)``: ``K = C S⁻¹``, ``x = x⁻ + K (z - ẑ)``, ``P = P⁻ - K S Kᵀ`` (shared by the
    linear, extended and unscented filters; the linear ones use the Joseph form instead).

    >>> g = gaussian_update(Gaussian([0.0], [[1.0]]), np.array([2.0]), np.array([0.0]),
    ...                     np.array([[1.0]]), np.array([[2.0]]))
    >>> g.mean.tolist(), g.cov.tolist()
    ([1.0], [[0.5]])
    """
    gain = np.linalg.solve(s.T, cross.T).T
    mean = prior.mean + gain @ (z - z_pred)
    return Gaussian.of(mean, prior.cov - gain @ s @ gain.T)


def _joseph(
    prior: Gaussian, z: np.ndarray, z_pred: np.ndarray, h: np.ndarray, r: np.ndarray
) -> Gaussian:
    s = h @ prior.cov @ h.T + r
    gain = np.linalg.solve(s.T, (prior.cov @ h.T).T).T
    i_kh = np.eye(prior.mean.shape[0]) - gain @ h
    cov = i_kh @ prior.cov @ i_kh.T + gain @ r @ gain.T
    return Gaussian.of(prior.mean + gain @ (z - z_pred), cov)


def _matrix(value: Any, name: str, rows: int | None = None, cols: int | None = None) -> np.ndarray:
    return finite_array(value, name, shape=(rows, cols))


@dataclass(frozen=True, eq=False)
class KalmanFilter:
    """The linear Kalman filter: ``F`` ``(n, n)``, ``Q`` ``(n, n)``, ``H`` ``(m, n)``,
    ``R`` ``(m, m)``, optional ``B`` ``(n, k)`` (module docstring)."""

    F: np.ndarray
    Q: np.ndarray
    H: np.ndarray
    R: np.ndarray
    B: np.ndarray | None = None
    method: FilterMethod = field(default=FilterMethod.KALMAN, init=False)

    def __post_init__(self) -> None:
        f = _matrix(self.F, "F")
        n = f.shape[0]
        f = _matrix(f, "F", n, n)
        h = _matrix(self.H, "H", None, n)
        object.__setattr__(self, "F", f)
        object.__setattr__(self, "H", h)
        object.__setattr__(self, "Q", weight_matrix(self.Q, n, "Q"))
        object.__setattr__(self, "R", weight_matrix(self.R, h.shape[0], "R"))
        if self.B is not None:
            object.__setattr__(self, "B", _matrix(self.B, "B", n, None))

    def predict(self, belief: Gaussian, u: np.ndarray | None = None) -> Gaussian:
        """``x⁻ = F x + B u``, ``P⁻ = F P Fᵀ + Q``."""
        mean = self.F @ belief.mean
        if u is not None and self.B is not None:
            mean = mean + self.B @ np.asarray(u, dtype=float)
        return Gaussian.of(mean, self.F @ belief.cov @ self.F.T + self.Q)

    def update(self, belief: Gaussian, z: np.ndarray) -> Gaussian:
        """The correction with measurement ``z`` ``(m,)`` (Joseph form)."""
        z = np.asarray(z, dtype=float)
        return _joseph(belief, z, self.H @ belief.mean, self.H, self.R)

    def moments(self, belief: Gaussian) -> tuple[np.ndarray, np.ndarray]:
        """``(mean, cov)``."""
        return belief.mean, belief.cov


Model = Callable[[np.ndarray, np.ndarray | None], np.ndarray]


def numerical_jacobian(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray) -> np.ndarray:
    """Central differences ``∂fun/∂x`` ``(m, n)`` with steps ``√ε (1 + |x_i|)``.

    >>> numerical_jacobian(lambda x: np.array([x[0] * x[1]]), np.array([2.0, 3.0])).round(6)
    array([[3., 2.]])
    """
    x = np.asarray(x, dtype=float)
    cols = []
    for i in range(x.shape[0]):
        step = 1e-6 * (1.0 + abs(x[i]))
        e = np.zeros_like(x)
        e[i] = step
        cols.append((np.asarray(fun(x + e)) - np.asarray(fun(x - e))) / (2 * step))
    return np.column_stack(cols)


@dataclass(frozen=True, eq=False)
class ExtendedKalmanFilter:
    """The extended Kalman filter.

    ``f(x, u) -> (n,)`` the process, ``h(x) -> (m,)`` the measurement, ``Q`` ``(n, n)``,
    ``R`` ``(m, m)``; ``f_jacobian(x, u) -> (n, n)`` and ``h_jacobian(x) -> (m, n)`` (central
    differences when ``None``); ``residual(z, z_pred)`` the innovation (default ``z - ẑ``;
    wrap angles here).
    """

    f: Model
    h: Callable[[np.ndarray], np.ndarray]
    Q: np.ndarray
    R: np.ndarray
    f_jacobian: Callable[[np.ndarray, np.ndarray | None], np.ndarray] | None = None
    h_jacobian: Callable[[np.ndarray], np.ndarray] | None = None
    residual: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
    method: FilterMethod = field(default=FilterMethod.EXTENDED, init=False)

    def __post_init__(self) -> None:
        q = _matrix(self.Q, "Q")
        object.__setattr__(self, "Q", weight_matrix(q, q.shape[0], "Q"))
        r = _matrix(self.R, "R")
        object.__setattr__(self, "R", weight_matrix(r, r.shape[0], "R"))

    def predict(self, belief: Gaussian, u: np.ndarray | None = None) -> Gaussian:
        """``x⁻ = f(x, u)``, ``P⁻ = F P Fᵀ + Q`` with ``F = ∂f/∂x`` at the mean."""
        x = belief.mean
        if self.f_jacobian is not None:
            jac = np.asarray(self.f_jacobian(x, u), dtype=float)
        else:
            jac = numerical_jacobian(lambda y: self.f(y, u), x)
        return Gaussian.of(np.asarray(self.f(x, u), dtype=float), jac @ belief.cov @ jac.T + self.Q)

    def update(self, belief: Gaussian, z: np.ndarray) -> Gaussian:
        """The correction with ``H = ∂h/∂x`` at the predicted mean (Joseph form)."""
        x = belief.mean
        h = self.h_jacobian(x) if self.h_jacobian is not None else numerical_jacobian(self.h, x)
        z = np.asarray(z, dtype=float)
        z_pred = np.asarray(self.h(x), dtype=float)
        if self.residual is not None:  # z_pred + residual: the innovation the map wants
            z, z_pred = z_pred + self.residual(z, z_pred), z_pred
        return _joseph(belief, z, z_pred, np.asarray(h, dtype=float), self.R)

    def moments(self, belief: Gaussian) -> tuple[np.ndarray, np.ndarray]:
        """``(mean, cov)``."""
        return belief.mean, belief.cov
