"""Limit surfaces identified from pushes: a convex quadratic or quartic level set.

A slider's limit surface is the level set ``f(w) = 1`` of a convex function of the applied
wrench ``w = (f_x, f_y, τ)`` (about the centre of friction, slider frame), and the twist of a
wrench on it is its normal, ``v ∝ ∇f(w)`` (the maximum-work inequality; Goyal, Ruina &
Papadopoulos 1991). Given pushes ``(w_i, v_i)`` we fit a homogeneous polynomial ``f`` of
degree 2 (the ellipsoid of Lynch, Salisbury & Mason 1992) or 4 (Zhou, Bowers, Zamore &
Mason, *A convex polynomial model for planar sliding mechanics*, 2018) by

    minimise Σ (f(w̃_i) - 1)² + Σ ‖∇f(w̃_i) - s_i ṽ_i‖²   over f and s_i ≥ 0,
    subject to  yᵀ ∇²f(x) y  a sum of squares  (SOS-convexity),

in scaled coordinates ``w̃ = (f_x, f_y, τ / L) / F`` and unit ``ṽ ∝ (v_x, v_y, L ω)``
(``F`` the largest sampled force, ``L`` the largest moment over ``F``; ``w · v ∝ w̃ · ṽ``).
SOS-convexity is ``yᵀ∇²f(x)y = zᵀQz`` with ``z = m(x) ⊗ y``, ``m`` the monomials of
degree ``(d - 2) / 2`` and ``Q ⪰ 0`` (Ahmadi & Parrilo 2013): for ``d = 2`` it is just
``∇²f ⪰ 0``. The conic program goes to Clarabel (:mod:`~contactmech.estimation.conic`).

Read-outs, as :class:`~contactmech.pushing.LimitSurface` has them: ``f_max`` the mean
intercept of the surface with the ``f_x`` and ``f_y`` axes, ``tau_max`` its intercept with the
``τ`` axis and ``c = tau_max / f_max``; :meth:`IdentifiedLimitSurface.as_limit_surface` gives
the ellipsoid with those axes for ``push_twist`` and the pushing MPC. ``residual``: the RMS
relative radial misfit ``f(w̃_i)^{1/d} - 1``; ``twist_error``: the mean angle (rad) between
``∇f`` and the measured ``ṽ``.

>>> import numpy as np
>>> w = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 0.5], [-1, 0, 0], [0, -1, 0], [0, 0, -0.5]])
>>> fit = identify_limit_surface(w, w * [1, 1, 4], model="ellipsoid")
>>> fit.success, round(fit.f_max, 6), round(fit.tau_max, 6), round(fit.c, 6)
(True, 1.0, 0.5, 0.5)
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.conic import conic_least_squares
from contactmech.estimation.status import EstimateStatus
from contactmech.pushing.limit_surface import LimitSurface, LimitSurfaceModel, limit_surface
from contactmech.pushing.support import disk_support
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, finite_float

__all__ = ["IdentifiedLimitSurface", "LimitSurfaceFit", "identify_limit_surface"]


class LimitSurfaceFit(TextEnum):
    """The polynomial fitted: the ellipsoid (degree 2) or the convex quartic (degree 4)."""

    ELLIPSOID = "ellipsoid"
    POLY4 = "poly4"

    @property
    def degree(self) -> int:
        """The polynomial's degree."""
        return 2 if self is LimitSurfaceFit.ELLIPSOID else 4


def _exponents(degree: int) -> list[tuple[int, int, int]]:
    """Exponents ``(i, j, k)`` of the monomials of ``degree`` in three variables."""
    span = range(degree + 1)
    return [(i, j, k) for i in span for j in span for k in span if i + j + k == degree]


def _monomials(x: np.ndarray, exps: list[tuple[int, int, int]]) -> np.ndarray:
    """``(N, M)`` values of the monomials at the rows of ``x`` ``(N, 3)``."""
    return np.stack([np.prod(x ** np.array(e), axis=1) for e in exps], axis=1)


def _gradients(x: np.ndarray, exps: list[tuple[int, int, int]]) -> np.ndarray:
    """``(N, 3, M)``: the gradient of every monomial at the rows of ``x``."""
    out = np.zeros((x.shape[0], 3, len(exps)))
    for m, e in enumerate(exps):
        for k in range(3):
            if e[k]:
                lower = list(e)
                lower[k] -= 1
                out[:, k, m] = e[k] * np.prod(x ** np.array(lower), axis=1)
    return out


def _sos_convexity(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """``(C_a, C_q)``: ``yᵀ∇²f(x)y = zᵀQz`` coefficient by coefficient is
    ``C_a a = C_q svec(Q)`` (``a`` the coefficients of ``f``, ``z = m(x) ⊗ y``)."""
    exps = _exponents(degree)
    basis = [(b, k) for b in _exponents((degree - 2) // 2) for k in range(3)]
    keys: dict[tuple[tuple[int, ...], tuple[int, int]], int] = {}

    def row(alpha: tuple[int, ...], k: int, j: int) -> int:
        return keys.setdefault((alpha, (min(k, j), max(k, j))), len(keys))

    terms_a: list[tuple[int, int, float]] = []
    for m, e in enumerate(exps):
        for k, kk in itertools.product(range(3), repeat=2):
            low = list(e)
            low[k] -= 1
            coef = float(e[k])
            if low[k] < 0:
                continue
            coef *= low[kk]
            low[kk] -= 1
            if low[kk] < 0 or coef == 0:
                continue
            terms_a.append((row(tuple(low), k, kk), m, coef))
    terms_q: list[tuple[int, int, float]] = []
    col = 0
    for j in range(len(basis)):
        for i in range(j + 1):
            (b1, k), (b2, kk) = basis[i], basis[j]
            alpha = tuple(int(p + q) for p, q in zip(b1, b2, strict=True))
            terms_q.append((row(alpha, k, kk), col, 1.0 if i == j else math.sqrt(2.0)))
            col += 1
    c_a = np.zeros((len(keys), len(exps)))
    c_q = np.zeros((len(keys), col))
    for r, m, v in terms_a:
        c_a[r, m] += v
    for r, m, v in terms_q:
        c_q[r, m] += v
    return c_a, c_q


@dataclass(frozen=True, kw_only=True)
class IdentifiedLimitSurface(SolverResult):
    """A fitted limit surface ``f(w) = 1`` (module docstring).

    ``coefficients`` ``(M,)`` of the monomials ``exponents`` in the scaled wrench;
    ``force_scale`` ``F`` (N) and ``length`` ``L`` (m) of the scaling; ``f_max`` (N),
    ``tau_max`` (N·m), ``c`` (m); ``twist_error`` (rad); ``samples``.
    """

    model: LimitSurfaceFit
    coefficients: np.ndarray
    exponents: tuple[tuple[int, int, int], ...]
    force_scale: float
    length: float
    f_max: float
    tau_max: float
    c: float
    twist_error: float
    samples: int
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: LimitSurfaceFit

    def _scaled(self, wrench: Any) -> np.ndarray:
        w = np.atleast_2d(finite_array(wrench, "wrench"))
        if w.shape[1] != 3:
            raise InputError("wrench", w.shape, "must have 3 columns (f_x, f_y, tau)")
        return w / (self.force_scale * np.array([1.0, 1.0, self.length]))

    def gauge(self, wrench: Any) -> np.ndarray:
        """``f(w)^{1/d}`` ``(N,)`` for wrenches ``(N, 3)``: 1 on the surface, < 1 inside."""
        value = _monomials(self._scaled(wrench), list(self.exponents)) @ self.coefficients
        return np.asarray(np.maximum(value, 0.0) ** (1.0 / self.model.degree))

    def twist(self, wrench: Any) -> np.ndarray:
        """Unit twist directions ``(N, 3)`` (``|(v_x, v_y, c ω)| = 1``) of wrenches ``(N, 3)``:
        the surface normal ``∇f`` mapped back from scaled coordinates."""
        grad = _gradients(self._scaled(wrench), list(self.exponents)) @ self.coefficients
        v = grad * np.array([1.0, 1.0, 1.0 / self.length])
        norm = np.linalg.norm(v * np.array([1.0, 1.0, self.c]), axis=1, keepdims=True)
        return np.asarray(v / np.where(norm > 0, norm, 1.0))

    def as_limit_surface(self, normal_force: float = 1.0) -> LimitSurface:
        """The ellipsoidal :class:`~contactmech.pushing.LimitSurface` with this ``f_max`` and
        ``c`` (a disk of radius ``3c/2`` carries it; ``mu = f_max / normal_force``)."""
        fn = finite_float(normal_force, "normal_force", low=0.0)
        if not (self.success and fn > 0):
            raise InputError("limit surface", self.status.value, "needs a solved fit, f_n > 0")
        return limit_surface(
            disk_support(1.5 * self.c), self.f_max / fn, fn, LimitSurfaceModel.ELLIPSOID
        )


def identify_limit_surface(
    wrenches: Any, twists: Any, model: LimitSurfaceFit | str = "poly4", *, tolerance: float = 0.05
) -> IdentifiedLimitSurface:
    """Fit the convex limit surface of the module docstring to pushes.

    ``wrenches`` ``(N, 3)`` applied wrenches ``(f_x, f_y, τ)`` (N, N·m) on the surface and
    ``twists`` ``(N, 3)`` the slider's twists ``(v_x, v_y, ω)`` they produced (any scale),
    both about the centre of friction in the slider frame. ``tolerance`` bounds the relative
    radial misfit (``INCONSISTENT`` above); too few samples for the coefficients:
    ``DEGENERATE``; the conic solver failing: ``NOT_CONVERGED``.
    """
    try:
        fit = LimitSurfaceFit(model)
    except ValueError:
        raise InputError("model", model, "must be ellipsoid or poly4") from None
    w = finite_array(wrenches, "wrenches", shape=(None, 3))
    v = finite_array(twists, "twists", shape=(w.shape[0], 3))
    tolerance = finite_float(tolerance, "tolerance", low=0.0)
    exps = _exponents(fit.degree)
    n = w.shape[0]
    force = float(np.max(np.hypot(w[:, 0], w[:, 1]))) if n else 0.0
    length = float(np.max(np.abs(w[:, 2]))) / force if force > 0 else 0.0
    common = {"model": fit, "exponents": tuple(exps), "samples": n, "method": fit}
    if n < len(exps) or not (force > 0 and length > 0):
        return _failed(common, EstimateStatus.DEGENERATE, f"{n} pushes with forces and moments"
                       f" needed (at least {len(exps)})", tolerance)  # fmt: skip
    x = w / (force * np.array([1.0, 1.0, length]))
    vs = v * np.array([1.0, 1.0, length])
    vs = vs / np.maximum(np.linalg.norm(vs, axis=1, keepdims=True), 1e-300)
    phi, dphi = _monomials(x, exps), _gradients(x, exps)
    c_a, c_q = _sos_convexity(fit.degree)
    m, nq = len(exps), c_q.shape[1]
    g = np.zeros((4 * n, m + n + nq))
    g[:n, :m] = phi
    g[n:, :m] = dphi.reshape(3 * n, m)
    g[n:, m : m + n] = -(vs[:, :, None] * np.eye(n)[:, None, :]).reshape(3 * n, n)
    h = np.concatenate([np.ones(n), np.zeros(3 * n)])
    eq = (np.hstack([c_a, np.zeros((c_a.shape[0], n)), -c_q]), np.zeros(c_a.shape[0]))
    psd = [(np.eye(m + n + nq)[m + n :], None)]
    sol = conic_least_squares(g, h, eq=eq, nonneg=range(m, m + n), psd=psd)
    if not sol.ok:
        return _failed(common, EstimateStatus.NOT_CONVERGED, f"Clarabel: {sol.status}",
                       tolerance, sol.iterations)  # fmt: skip
    a = sol.x[:m]
    axis = [a[exps.index(e)] for e in ((fit.degree, 0, 0), (0, fit.degree, 0), (0, 0, fit.degree))]
    if min(axis) <= 0:
        return _failed(common, EstimateStatus.DEGENERATE, "the surface does not close on an "
                       "axis: no f_max or tau_max", tolerance, sol.iterations)  # fmt: skip
    fx, fy, tz = (float(value) ** (-1.0 / fit.degree) for value in axis)
    f_max = 0.5 * (fx + fy) * force
    tau_max = tz * force * length
    radial = np.maximum(phi @ a, 0.0) ** (1.0 / fit.degree) - 1.0
    residual = float(np.sqrt(np.mean(radial**2)))
    grad = dphi @ a
    cosine = np.sum(grad * vs, axis=1) / np.maximum(np.linalg.norm(grad, axis=1), 1e-300)
    twist_error = float(np.mean(np.arccos(np.clip(cosine, -1.0, 1.0))))
    ok = residual <= tolerance
    return IdentifiedLimitSurface(
        **common,
        coefficients=a,
        force_scale=force,
        length=length,
        f_max=f_max,
        tau_max=tau_max,
        c=tau_max / f_max,
        twist_error=twist_error,
        status=EstimateStatus.SOLVED if ok else EstimateStatus.INCONSISTENT,
        message=f"{fit.value}: radial misfit {residual:.2g}, mean twist angle "
        f"{np.degrees(twist_error):.2g} deg over {n} pushes"
        + ("" if ok else f"; misfit > {tolerance:g}"),
        iterations=sol.iterations,
        residual=residual,
        tolerance=tolerance,
    )


def _failed(
    common: dict[str, Any],
    status: EstimateStatus,
    message: str,
    tolerance: float,
    iterations: int = 0,
) -> IdentifiedLimitSurface:
    nan = float("nan")
    return IdentifiedLimitSurface(
        **common,
        coefficients=np.full(len(common["exponents"]), nan),
        force_scale=nan,
        length=nan,
        f_max=nan,
        tau_max=nan,
        c=nan,
        twist_error=nan,
        status=status,
        message=message,
        iterations=iterations,
        residual=nan,
        tolerance=tolerance,
    )
