"""Limit surfaces of a planar support: exact (integral) and ellipsoidal (notes §2.3.2).

Sign convention
---------------
``W(v)`` is the *applied* wrench ``(f_x, f_y, τ)`` that keeps the slider moving with twist
``v = (v_x, v_y, ω)`` against the table's friction: ``W(v) = - (ground friction wrench)``.
All twists and wrenches of a :class:`LimitSurface` are about its centre of friction (the
pressure-weighted centroid), expressed in the slider frame.

Exact surface (Goyal, Ruina & Papadopoulos 1991; Howe & Cutkosky 1996)::

    W(v) = μ ∫ p(x) (v̂(x), x × v̂(x)) dA,   v(x) = (v_x - ω y, v_y + ω x)

It is the gradient of the power dissipation ``D(v) = μ ∫ p |v(x)| dA``, a convex function
homogeneous of degree one, so ``W(v)`` lies on the limit surface with normal ``v``. For
``ω ≠ 0`` the rotation centre is ``x₀ = (-v_y/ω, v_x/ω)`` and ``v̂(x) = sign(ω) perp(r̂)``
with ``r = x - x₀``: hence ``F = sign(ω) μ f_n perp(E[r̂])``, ``τ = x₀ × F + sign(ω) μ f_n
E[r]``, both exact for polygons (:mod:`contactmech.pushing.support`). When the rotation
centre is far away (more than ``FAR_POLE`` sizes; pure translation included) those terms
cancel and lose digits; there the integrand is analytic over the support and a tensor Gauss
rule (:func:`~contactmech.pushing.support.far_field_quadrature`) is exact to rounding.

Ellipsoid (Lynch, Salisbury & Mason 1992)::

    (f_x/f_max)² + (f_y/f_max)² + (τ/τ_max)² = 1,  f_max = μ f_n,  τ_max = μ f_n E|x|

with support function ``D_E(v) = √(vᵀ Λ v)``, ``Λ = diag(f_max², f_max², τ_max²)``, so
``W_E(v) = Λ v / D_E(v)`` and the twist of a wrench is ``v ∝ Λ⁻¹ w``.

Inverse map (exact): the twist direction of an applied wrench ``w`` minimises ``D(v)``
subject to ``w · v = 1`` (a smooth convex problem: its optimality condition is
``∇D(v) = W(v) ∝ w``). At the optimum ``W(v*) = D(v*) w / (w·w)``-scaled, so the ratio of
``w`` to the surface in its direction (the load factor, 1 on the surface) comes for free.

>>> ls = limit_surface(box_support(0.09, 0.09), mu=0.35, normal_force=1.053 * 9.81)
>>> round(ls.f_max, 4), round(ls.tau_max, 5), round(ls.c, 6)
(3.6155, 0.12449, 0.034434)
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import optimize

from contactmech.errors import InputError
from contactmech.pushing.exact_surface import (
    _point_velocities,
    exact_dissipation,
    exact_load_kernel,
    exact_wrench,
    min_dissipation_kernel,
    region_arrays,
)
from contactmech.pushing.support import (  # box_support: used by the doctests
    SupportKind,
    SupportRegion,
    box_support,  # noqa: F401
)
from contactmech.result import SolverResult, Status
from contactmech.spatial import cross2
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import positive_float, vector

__all__ = [
    "LimitSurface",
    "LimitSurfaceDistance",
    "LimitSurfaceModel",
    "SolveStatus",
    "TwistResult",
    "ellipsoid_limit_surface",
    "exact_wrench",
    "limit_surface",
    "limit_surface_distance",
    "limit_surface_wrench",
    "twist_from_wrench",
    "unit_twist",
]

#: Angle (rad) between ``W(v)`` and the requested wrench accepted by :func:`twist_from_wrench`.
NORMALITY_TOLERANCE = DEFAULT_TOLERANCES.push_normality
#: Smallest ``f_max`` and ``tau_max`` (N, N·m) of a limit surface (normal floats, far from
#: underflow: a load is divided by them).
_TINY = 1e-290


def _norm(v: Any) -> float:
    """Euclidean norm of a short vector without overflow or underflow (``math.hypot``)."""
    return math.hypot(*(float(x) for x in v))


class LimitSurfaceModel(enum.Enum):
    """Which limit surface answers: the ellipsoid of Lynch et al. (1992) or the exact one."""

    ELLIPSOID = "ellipsoid"
    EXACT = "exact"


class SolveStatus(Status):
    """Outcome of a numerical solve."""

    SOLVED = "solved"
    NOT_CONVERGED = "not_converged"
    DEGENERATE = "degenerate"


# -------------------------------------------------------------------- the surface


@dataclass(frozen=True, eq=False)
class LimitSurface:
    """A limit surface: support region about its centre of friction, friction and load.

    ``region`` is shifted so that its centre of friction is the origin; ``center`` ``(2,)`` is
    that centre in the slider frame. ``f_max = μ f_n``, ``tau_max = μ f_n c`` with
    ``c = E|x|`` (Lynch et al. 1992, errata §2.3). Build with :func:`limit_surface`.
    ``compiled``: the exact surface is evaluated by the compiled kernels (default) or by the
    Python reference functions (``with_compiled(False)``: same answers to 1e-9, slower).
    """

    region: SupportRegion
    center: np.ndarray
    mu: float
    normal_force: float
    model: LimitSurfaceModel
    c: float
    compiled: bool = True

    @property
    def f_max(self) -> float:
        """Largest frictional force (N): ``μ f_n``."""
        return self.mu * self.normal_force

    @property
    def tau_max(self) -> float:
        """Largest frictional moment about the centre of friction (N·m): ``μ f_n c``."""
        return self.mu * self.normal_force * self.c

    @property
    def scale(self) -> np.ndarray:
        """``diag(1, 1, 1/c)`` as a vector: wrench → dimensionless (f_x, f_y, τ/c) ⋅ 1."""
        return np.array([1.0, 1.0, 1.0 / self.c])

    def with_model(self, model: LimitSurfaceModel) -> LimitSurface:
        """The same support with the other model."""
        return LimitSurface(
            self.region, self.center, self.mu, self.normal_force, model, self.c, self.compiled
        )

    def with_compiled(self, compiled: bool) -> LimitSurface:
        """The same surface on the compiled kernels (True) or the Python reference (False)."""
        return LimitSurface(
            self.region, self.center, self.mu, self.normal_force, self.model, self.c, compiled
        )


def limit_surface(
    region: SupportRegion,
    mu: float,
    normal_force: float,
    model: LimitSurfaceModel | str = LimitSurfaceModel.ELLIPSOID,
) -> LimitSurface:
    """Validate and build a :class:`LimitSurface` (``mu`` > 0, ``normal_force`` > 0)."""
    if isinstance(model, str):
        try:
            model = LimitSurfaceModel(model)
        except ValueError:
            raise InputError("limit_surface", model, "must be ellipsoid or exact") from None
    mu = positive_float(mu, "mu")
    normal_force = positive_float(normal_force, "normal_force")
    center = region.centroid
    shifted = region.shifted(-center)
    c = shifted.mean_distance(np.zeros(2))
    if not c > 0:
        raise InputError("support", region.kind.value, "support has no extent (c = 0)")
    f_max = float(mu) * float(normal_force)
    tau_max = f_max * c
    # every map below works in units of f_max and c (scale-free); only the loads themselves
    # must be normal floating-point numbers
    if not (_TINY <= f_max < math.inf and _TINY <= tau_max < math.inf):
        raise InputError(
            "normal_force", normal_force, "mu * normal_force * size is out of floating-point range"
        )
    return LimitSurface(shifted, center, float(mu), float(normal_force), model, c)


def ellipsoid_limit_surface(region: SupportRegion, mu: float, normal_force: float) -> LimitSurface:
    """The ellipsoidal limit surface of Lynch, Salisbury & Mason (1992) of ``region``.

    >>> from contactmech.pushing.support import disk_support
    >>> ls = ellipsoid_limit_surface(disk_support(0.03), 0.5, 2.0)
    >>> round(ls.tau_max, 12)  # (2/3) μ f_n R
    0.02
    """
    return limit_surface(region, mu, normal_force, LimitSurfaceModel.ELLIPSOID)


def unit_twist(ls: LimitSurface, twist: Any) -> np.ndarray:
    """``twist / |(v_x, v_y, c ω)|``: the scale-free unit twist used in results, ``(3,)``.

    The norm is taken without squaring (no overflow or underflow for any finite twist).

    >>> ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0)
    >>> unit_twist(ls, [3e-200, 4e-200, 0.0]).round(12) + 0.0
    array([0.6, 0.8, 0. ])
    """
    v = np.asarray(twist, dtype=float)
    norm = _norm(v * np.array([1.0, 1.0, ls.c]))
    return v / norm if norm > 0 else np.zeros(3)


def limit_surface_wrench(ls: LimitSurface, twist: Any) -> np.ndarray:
    """Applied wrench ``W(v)`` on the limit surface for twist ``v`` ``(3,)`` (about the CoF).

    Exact: the integral of the module docstring; ellipsoid: ``Λ v / √(vᵀΛv)``, evaluated as
    ``f_max (u_x, u_y, c u_ω) / |u|`` with ``u = (v_x, v_y, c ω)`` (no ``f_max²`` formed).

    >>> ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0, "exact")
    >>> limit_surface_wrench(ls, [1.0, 0.0, 0.0]).round(15) + 0.0
    array([1., 0., 0.])
    """
    v = np.asarray(twist, dtype=float)
    if ls.model is LimitSurfaceModel.ELLIPSOID:
        u = v * np.array([1.0, 1.0, ls.c])
        d = _norm(u)
        return ls.f_max * (u / d) * np.array([1.0, 1.0, ls.c]) if d > 0 else np.zeros(3)
    if ls.compiled:
        load = exact_load_kernel(region_arrays(ls.region), v[0], v[1], v[2])
        return ls.f_max * np.array(load[:3])
    return ls.f_max * exact_wrench(ls.region, v)


def dissipation(ls: LimitSurface, twist: Any) -> float:
    """Power dissipated by the support at twist ``v`` (W): ``D(v)``, whose gradient is ``W(v)``."""
    v = np.asarray(twist, dtype=float)
    if ls.model is LimitSurfaceModel.ELLIPSOID:
        return ls.f_max * _norm(v * np.array([1.0, 1.0, ls.c]))
    if ls.compiled:
        return ls.f_max * float(exact_load_kernel(region_arrays(ls.region), v[0], v[1], v[2])[3])
    return ls.f_max * exact_dissipation(ls.region, v)


@dataclass(frozen=True, kw_only=True)
class TwistResult(SolverResult):
    """Twist direction of an applied wrench (the limit-surface normal).

    ``twist``: unit twist (``|(v_x, v_y, c ω)| = 1``) about the centre of friction;
    ``wrench``: the point ``W(twist)`` of the surface in the direction of the applied wrench;
    ``load_factor``: ``|w| / |W|`` (``< 1`` inside the surface: the slider does not move);
    ``residual``: angle (rad) between ``W(twist)`` and the applied wrench, re-checked
    (``wrench * load_factor`` is the applied wrench itself); ``tolerance``: the normality
    angle (rad) accepted; ``method``: the surface's model; ``success`` (from ``status``).
    """

    twist: np.ndarray
    wrench: np.ndarray
    load_factor: float
    status: SolveStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: LimitSurfaceModel

    @property
    def moves(self) -> bool:
        """True when the applied wrench reaches the surface (``load_factor >= 1``)."""
        return self.status is SolveStatus.SOLVED and self.load_factor >= 1.0 - 1e-12


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle (rad) between two 3-vectors, ``atan2(|a × b|, a · b)`` (π if either is zero).

    Each vector is first divided by its norm, so any finite magnitudes are safe.
    """
    na, nb = _norm(a), _norm(b)
    if na == 0 or nb == 0:
        return math.pi
    ax, ay, az = (float(x) / na for x in a)
    bx, by, bz = (float(x) / nb for x in b)
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz)


def _orthonormal_complement(a: np.ndarray) -> np.ndarray:
    q, _ = np.linalg.qr(np.column_stack([a, np.eye(3)]))
    return q[:, 1:3]


def _exact_inverse_reference(
    ls: LimitSurface, a: np.ndarray, basis: np.ndarray, cvec: np.ndarray, angle_tol: float
) -> tuple[np.ndarray, int]:
    """Reference minimiser of ``D`` on the plane ``a · u = 1``: BFGS, then Newton polishing."""

    def fun(y: np.ndarray) -> tuple[float, np.ndarray]:
        v = (a + basis @ y) * cvec
        return exact_dissipation(ls.region, v), basis.T @ _grad_u(ls, v)

    sol = optimize.minimize(
        fun, np.zeros(2), jac=True, method="BFGS", options={"gtol": 1e-10, "maxiter": 200}
    )
    y = sol.x
    iterations = int(sol.nit)
    for _ in range(6):  # Newton polishing with a central-difference Hessian
        if _angle(_grad_u(ls, (a + basis @ y) * cvec), a) <= angle_tol:
            break
        g = fun(y)[1]
        h = 1e-6 * (1.0 + float(np.linalg.norm(y)))
        hess = np.column_stack(
            [(fun(y + h * e)[1] - fun(y - h * e)[1]) / (2 * h) for e in np.eye(2)]
        )
        try:
            y = y - np.linalg.solve(0.5 * (hess + hess.T), g)
        except np.linalg.LinAlgError:
            break
        iterations += 1
    return y, iterations


def _exact_inverse(
    ls: LimitSurface, sw: np.ndarray, tolerances: Tolerances
) -> tuple[np.ndarray, int]:
    """Twist ``(3,)`` minimising ``D`` on the plane ``(S w) · u = 1`` and the iterations.

    Compiled damped Newton (:func:`~contactmech.pushing.exact_surface.min_dissipation_kernel`)
    to a normality angle 100 times tighter than the reference's (so that both land within
    1e-9 of the optimum), falling back to the reference when it does not converge.
    """
    a = sw / _norm(sw)
    cvec = np.array([1.0, 1.0, 1.0 / ls.c])
    angle_tol = 0.01 * tolerances.push_normality
    if ls.compiled:
        ax, ay, az = (float(x) for x in a)
        reg = region_arrays(ls.region, tolerances)
        v0, v1, v2, iterations, ok = min_dissipation_kernel(
            reg, ax, ay, az, ls.c, 0.01 * angle_tol, 60
        )
        if ok:
            return np.array([v0, v1, v2]), int(iterations)
    basis = _orthonormal_complement(a)
    y, iterations = _exact_inverse_reference(ls, a, basis, cvec, angle_tol)
    return (a + basis @ y) * cvec, iterations


def twist_from_wrench(
    ls: LimitSurface, wrench: Any, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> TwistResult:
    """Twist direction ``v`` with ``W(v) ∥ w`` for an applied wrench ``w`` ``(3,)``.

    Both work in the scaled wrench ``S w`` (no ``f_max²`` is formed: any load from
    ``1e-290`` N to ``1e300`` N is safe). Ellipsoid: ``v ∝ Λ⁻¹ w``, i.e. the unit twist
    ``S w / |S w|`` in scaled coordinates (closed form). Exact: minimise ``D(v)`` on the plane
    ``(S w)·u = 1`` in scaled coordinates ``u = (v_x, v_y, c ω)``, ``S = diag(1, 1, 1/c)``
    (BFGS with the exact gradient ``W``, then Newton polishing); the answer is re-checked. A
    wrench on a flat facet of a support-points surface (the rotation about a support point,
    where ``D`` has a kink) is recognised by :func:`_facet_twist`.

    >>> ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0, "exact")
    >>> r = twist_from_wrench(ls, [0.0, 0.0, 0.5])
    >>> r.twist.round(4) + 0.0, round(r.load_factor, 6)  # ω = 1/c, load τ/τ_max
    (array([0.    , 0.    , 2.6137]), 1.306855)
    """
    w = vector(wrench, "wrench", 3)
    normality = tolerances.push_normality
    sw = w * ls.scale  # (f_x, f_y, τ/c): dual of u = (v_x, v_y, c ω)
    norm_sw = _norm(sw)
    if norm_sw <= 1e-300:
        return TwistResult(
            twist=np.zeros(3),
            wrench=np.zeros(3),
            load_factor=0.0,
            status=SolveStatus.DEGENERATE,
            message="zero wrench: no motion",
            iterations=0,
            residual=0.0,
            tolerance=normality,
            method=ls.model,
        )
    if ls.model is LimitSurfaceModel.ELLIPSOID:
        # Λ⁻¹ w = S (S w) / f_max²: the unit twist is S (S w) / |S w| (the scale f_max² drops)
        v = unit_twist(ls, (sw / norm_sw) * ls.scale)
        iterations = 0
        message = "closed form (ellipsoid normal)"
    else:
        v_raw, iterations = _exact_inverse(ls, sw, tolerances)
        v = unit_twist(ls, v_raw)
        message = "minimum dissipation on the wrench's dual plane"
    big_w = limit_surface_wrench(ls, v)
    residual = _angle(big_w * ls.scale, sw)
    load = norm_sw / _norm(big_w * ls.scale)
    if residual > normality and ls.model is LimitSurfaceModel.EXACT:
        facet = _facet_twist(ls, w)
        if facet is not None:  # w is on a flat facet: rotation about a support point
            v, load, residual = unit_twist(ls, facet[0]), facet[1], 0.0
            big_w, message = w / load, "rotation about a support point (a facet of the surface)"
    status = SolveStatus.SOLVED if residual <= normality else SolveStatus.NOT_CONVERGED
    if status is not SolveStatus.SOLVED:
        message = f"normality not reached: angle {residual:.2e} rad"
    return TwistResult(
        twist=v,
        wrench=big_w,
        load_factor=load,
        status=status,
        message=message,
        iterations=iterations,
        residual=residual,
        tolerance=normality,
        method=ls.model,
    )


def _facet_twist(ls: LimitSurface, w: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Support points: the rotation about a point ``p`` whose facet holds ``w``, or None.

    Rotating about a support point (weight ``w_p``) is a kink of ``D``; its subdifferential
    is the flat facet ``{W₀ + a (u, p × u) : |u| <= 1}`` (``W₀`` the other points' load,
    ``a = μ f_n w_p``), every wrench of which has that rotation as its normal. Solve
    ``s w = W₀ + a (u, p × u)`` for ``(s, u)``: ``w`` is on the facet's cone when ``s > 0`` and
    ``|u| <= 1``. Returns the twist ``(p_y, -p_x, 1) sign`` ``(3,)`` and the load factor
    ``1/s``.
    """
    region = ls.region
    if region.kind is not SupportKind.POINTS:
        return None
    for p in region.vertices:
        at = np.hypot(*(region.vertices - p).T) <= 1e-12 * region.size
        a = ls.f_max * float(region.weights[at].sum())
        for sign in (1.0, -1.0):
            v = sign * np.array([p[1], -p[0], 1.0])
            if float(w @ v) <= 0:
                continue
            nodes, weights = region.vertices[~at], region.weights[~at]
            vel = _point_velocities(nodes, v)
            unit = vel / np.hypot(vel[:, 0], vel[:, 1])[:, None]
            w0 = ls.f_max * np.array([*(weights @ unit), float(weights @ cross2(nodes, unit))])
            mat = np.array([[w[0], -a, 0.0], [w[1], 0.0, -a], [w[2], a * p[1], -a * p[0]]])
            try:
                s, ux, uy = np.linalg.solve(mat, w0)
            except np.linalg.LinAlgError:
                continue
            if s > 0 and math.hypot(ux, uy) <= 1.0 + 1e-9:
                return v, 1.0 / float(s)
    return None


def _grad_u(ls: LimitSurface, v: np.ndarray) -> np.ndarray:
    # d/du D(S u) with v = u * (1, 1, 1/c): the wrench scaled by (1, 1, 1/c) (reference path)
    return exact_wrench(ls.region, v) * np.array([1.0, 1.0, 1.0 / ls.c])


@dataclass(frozen=True)
class LimitSurfaceDistance:
    """How far the ellipsoid is from the exact surface, over ``directions`` unit twists.

    ``max_radial_error``: max ``|g_E(W(v)) - 1|``, the relative radial distance of exact
    surface points from the ellipsoid (``g_E`` its gauge); ``mean_radial_error`` likewise;
    ``max_normal_angle``: max angle (rad, in scaled coordinates) between the exact twist ``v``
    and the ellipsoid's twist for the same wrench ``W(v)``.
    """

    max_radial_error: float
    mean_radial_error: float
    max_normal_angle: float
    directions: int


def _sphere_directions(n: int) -> np.ndarray:
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = math.pi * (1.0 + math.sqrt(5.0)) * k
    rho = np.sqrt(1.0 - z * z)
    return np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z])


def limit_surface_distance(ls: LimitSurface, directions: int = 400) -> LimitSurfaceDistance:
    """Compare the ellipsoid with the exact surface along ``directions`` twist directions.

    >>> ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0)
    >>> d = limit_surface_distance(ls, 200)
    >>> 0.0 < d.max_radial_error < 0.1
    True
    """
    exact = ls.with_model(LimitSurfaceModel.EXACT)
    radial, angles = [], []
    for u in _sphere_directions(int(directions)):
        v = u * np.array([1.0, 1.0, 1.0 / ls.c])
        # the exact wrench in units of the ellipsoid's axes: (f_x, f_y, τ/c) / f_max
        s_w = limit_surface_wrench(exact, v) * ls.scale / ls.f_max
        radial.append(abs(_norm(s_w) - 1.0))
        angles.append(_angle(s_w, u))  # the ellipsoid's twist of W, scaled, is ∝ S W
    return LimitSurfaceDistance(max(radial), float(np.mean(radial)), max(angles), int(directions))
