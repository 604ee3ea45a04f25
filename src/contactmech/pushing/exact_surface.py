"""The exact limit surface of a support region: wrench, dissipation and inverse map kernels.

``W(v) = μ ∫ p(x) (v̂(x), x × v̂(x)) dA`` with ``v(x) = (v_x - ω y, v_y + ω x)`` (Goyal, Ruina
& Papadopoulos 1991), the gradient of the power dissipation ``D(v) = μ ∫ p |v(x)| dA``; see
:mod:`~contactmech.pushing.limit_surface` for the derivation and the sign convention. Here
``μ f_n = 1`` (normalised). Each function has a Python reference and a compiled twin
(numba, cached); the compiled ones take the region as the tuple :func:`region_arrays`, so
that a whole root solve or minimisation runs in compiled code.

>>> from contactmech.pushing.support import box_support
>>> box = box_support(1.0, 1.0)
>>> load = exact_load_compiled(region_arrays(box), 0.0, 0.0, 2.0)
>>> bool(np.allclose(load[:3], exact_wrench(box, np.array([0.0, 0.0, 2.0])), atol=1e-15))
True
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from contactmech.pushing.moments import (
    disk_polar_moments_compiled,
    gauss_table,
    polygon_polar_moments_compiled,
)
from contactmech.pushing.support import SupportKind, SupportRegion
from contactmech.spatial import cross2, perp
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "exact_dissipation",
    "exact_load_compiled",
    "exact_wrench",
    "min_dissipation_compiled",
    "region_arrays",
]

#: Relative speed below which a quadrature node counts as the rotation centre (``v̂ = 0``).
_NODE_AT_POLE = 1e-13
_NO_TABLE = (np.zeros((1, 1)), np.zeros((1, 1)))
_KIND_CODE = {SupportKind.POLYGON: 0, SupportKind.DISK: 1, SupportKind.POINTS: 2}


def _far_pole(region: SupportRegion, speed: float, omega: float, far: float) -> bool:
    """True when the rotation centre is at least ``far`` sizes from the centroid."""
    if omega == 0.0:
        return True
    pole_offset = math.hypot(*region.centroid)  # |x0 - centroid| >= |x0| - |centroid|
    return speed >= (far * region.size + pole_offset) * abs(omega)


def _point_velocities(nodes: np.ndarray, twist: np.ndarray) -> np.ndarray:
    vx, vy, w = twist
    return np.column_stack([vx - w * nodes[:, 1], vy + w * nodes[:, 0]])


def exact_wrench(
    region: SupportRegion, twist: np.ndarray, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> np.ndarray:
    """Normalised exact applied wrench ``E[(v̂(x), x × v̂(x))]`` (``μ f_n = 1``), ``(3,)``.

    ``twist``: ``(3,)`` about the region's frame origin. Zero twist gives zeros. Weighted
    points are an exact finite sum (a point at the rotation centre contributes nothing);
    regions use the closed-form polar moments about the rotation centre, or the far-field
    rule when that centre is far away (pure translation included).

    >>> from contactmech.pushing.support import box_support
    >>> exact_wrench(box_support(1.0, 1.0), np.array([0.0, 0.0, 2.0])).round(10)
    array([0.        , 0.        , 0.38259786])
    """
    v = np.array([float(t) for t in twist])
    speed = math.hypot(v[0], v[1])
    if speed == 0.0 and v[2] == 0.0:
        return np.zeros(3)
    if region.kind is SupportKind.POINTS or _far_pole(
        region, speed, v[2], tolerances.push_far_pole
    ):
        nodes, weights = region.quadrature
        vel = _point_velocities(nodes, v)
        mag = np.hypot(vel[:, 0], vel[:, 1])
        unit = np.zeros_like(vel)
        hit = mag > _NODE_AT_POLE * (speed + abs(v[2]) * region.size)
        unit[hit] = vel[hit] / mag[hit, None]
        force = weights @ unit
        tau = float(weights @ cross2(nodes, unit))
        return np.array([force[0], force[1], tau]) + 0.0
    pole = np.array([-v[1] / v[2], v[0] / v[2]])
    m_rhat, m_r = region.polar_moments(pole)
    s = math.copysign(1.0, v[2])
    force = s * perp(m_rhat)
    tau = float(cross2(pole, force)) + s * m_r
    return np.array([force[0], force[1], tau]) + 0.0


def exact_dissipation(
    region: SupportRegion, twist: np.ndarray, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> float:
    """Normalised power dissipation ``E|v(x)|`` (``μ f_n = 1``); ``twist`` ``(3,)``."""
    v = np.array([float(t) for t in twist])
    speed = math.hypot(v[0], v[1])
    if speed == 0.0 and v[2] == 0.0:
        return 0.0
    if region.kind is SupportKind.POINTS or _far_pole(
        region, speed, v[2], tolerances.push_far_pole
    ):
        nodes, weights = region.quadrature
        vel = _point_velocities(nodes, v)
        return float(weights @ np.hypot(vel[:, 0], vel[:, 1]))
    return abs(v[2]) * region.polar_moments(np.array([-v[1] / v[2], v[0] / v[2]]))[1]


def region_arrays(region: SupportRegion, tolerances: Tolerances = DEFAULT_TOLERANCES) -> tuple:
    """The region as the tuple the compiled kernels take (computed once per region).

    ``(kind, vertices (N, 2), weights (N,), radius, nodes (M, 2), node_weights (M,),
    |centroid|, size, area, far_pole, disk_rim, gauss_nodes (31, 1024), gauss_weights)``.
    """
    key = ("_region_arrays", tolerances.push_far_pole, tolerances.push_disk_rim)
    cache: dict[Any, tuple] = region.__dict__.setdefault("_kernel_cache", {})
    if key not in cache:
        nodes, weights = region.quadrature
        # the disk's Gauss rules are built once, and only for disks
        g_nodes, g_weights = gauss_table() if region.kind is SupportKind.DISK else _NO_TABLE
        cache[key] = (
            _KIND_CODE[region.kind],
            np.array(region.vertices, dtype=float),
            np.array(region.weights, dtype=float),
            float(region.radius),
            np.array(nodes, dtype=float),
            np.array(weights, dtype=float),
            float(math.hypot(*region.centroid)),
            float(region.size),
            float(region.area),
            float(tolerances.push_far_pole),
            float(tolerances.push_disk_rim),
            g_nodes,
            g_weights,
        )
    return cache[key]


@njit(cache=True)
def exact_load_compiled(
    reg: tuple,
    vx: float,
    vy: float,
    om: float,
) -> tuple[float, float, float, float]:
    """Compiled :func:`exact_wrench` and :func:`exact_dissipation`: ``(f_x, f_y, τ, D)``."""
    kind, verts, pweights, radius, nodes, qweights, offset, size, area, far, rim, gn, gw = reg
    speed = math.hypot(vx, vy)
    if speed == 0.0 and om == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if kind == 2 or om == 0.0 or speed >= (far * size + offset) * abs(om):
        if kind == 2:
            nodes, qweights = verts, pweights
        tiny = _NODE_AT_POLE * (speed + abs(om) * size)
        fx = fy = tau = dis = 0.0
        for k in range(nodes.shape[0]):
            x, y = nodes[k, 0], nodes[k, 1]
            ux, uy = vx - om * y, vy + om * x
            mag = math.hypot(ux, uy)
            dis += qweights[k] * mag
            if mag > tiny:
                ux, uy = ux / mag, uy / mag
                fx += qweights[k] * ux
                fy += qweights[k] * uy
                tau += qweights[k] * (x * uy - y * ux)
        return fx + 0.0, fy + 0.0, tau + 0.0, dis
    px, py = -vy / om, vx / om
    if kind == 0:
        mx, my, m_r = polygon_polar_moments_compiled(verts, px, py)
    else:
        mx, my, m_r = disk_polar_moments_compiled(
            verts[0, 0], verts[0, 1], radius, px, py, rim, gn, gw
        )
    s = 1.0 if om > 0 else -1.0
    fx, fy = -s * my / area, s * mx / area
    tau = px * fy - py * fx + s * m_r / area
    return fx + 0.0, fy + 0.0, tau + 0.0, abs(om) * m_r / area


@njit(cache=True)
def _angle3(a: np.ndarray, b: np.ndarray) -> float:
    na = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    nb = math.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2])
    if na == 0.0 or nb == 0.0:
        return math.pi
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz) / (na * nb), (a @ b) / (na * nb))


@njit(cache=True)
def _plane_point(reg: tuple, a: np.ndarray, basis: np.ndarray, cvec: np.ndarray, y: np.ndarray):
    """``D`` and the scaled gradient ``(3,)`` at ``u = a + B y``, ``v = u * cvec``."""
    v = (a + basis @ y) * cvec
    fx, fy, tau, dis = exact_load_compiled(reg, v[0], v[1], v[2])
    return dis, np.array([fx * cvec[0], fy * cvec[1], tau * cvec[2]])


@njit(cache=True)
def min_dissipation_compiled(
    reg: tuple,
    a: np.ndarray,
    cvec: np.ndarray,
    angle_tol: float,
    max_iter: int,
) -> tuple[float, float, float, int, bool]:
    """Minimise ``D((a + B y) * cvec)`` over ``y`` ``(2,)``: damped Newton, numerical Hessian.

    ``a``: unit normal ``(3,)`` of the plane (scaled coordinates ``u``), ``B`` ``(3, 2)`` an
    orthonormal complement of it (built here), ``cvec``: ``(1, 1, 1/c)``. Stops when the
    scaled gradient is within ``angle_tol`` of ``a`` (the optimality condition ``W ∥ w``).
    Returns the twist ``v = (a + B y) * cvec`` as three numbers, the iterations and whether it
    converged; the caller falls back to the reference solver when it did not.
    """
    k = np.argmin(np.abs(a))  # the axis least aligned with a completes a basis
    e = np.zeros(3)
    e[k] = 1.0
    b1 = e - (e @ a) * a
    b1 /= math.sqrt(b1 @ b1)
    b2 = np.array(
        [a[1] * b1[2] - a[2] * b1[1], a[2] * b1[0] - a[0] * b1[2], a[0] * b1[1] - a[1] * b1[0]]
    )
    basis = np.empty((3, 2))
    basis[:, 0] = b1
    basis[:, 1] = b2
    y, it, ok = _newton(reg, a, basis, cvec, angle_tol, max_iter)
    v = (a + basis @ y) * cvec
    return v[0], v[1], v[2], it, ok


@njit(cache=True)
def _newton(
    reg: tuple, a: np.ndarray, basis: np.ndarray, cvec: np.ndarray, angle_tol: float, max_iter: int
):
    y = np.zeros(2)
    d0, g3 = _plane_point(reg, a, basis, cvec, y)
    for it in range(max_iter):
        if _angle3(g3, a) <= angle_tol:
            return y, it, True
        g = basis.T @ g3
        h = 1e-6 * (1.0 + math.sqrt(y @ y))
        hess = np.empty((2, 2))
        for j in range(2):
            e = np.zeros(2)
            e[j] = h
            gp = basis.T @ _plane_point(reg, a, basis, cvec, y + e)[1]
            gm = basis.T @ _plane_point(reg, a, basis, cvec, y - e)[1]
            hess[:, j] = (gp - gm) / (2.0 * h)
        h00, h11, h01 = hess[0, 0], hess[1, 1], 0.5 * (hess[0, 1] + hess[1, 0])
        det = h00 * h11 - h01 * h01
        if h00 > 0.0 and det > 0.0:
            step = np.array([-(h11 * g[0] - h01 * g[1]) / det, -(h00 * g[1] - h01 * g[0]) / det])
        else:
            step = -g
        slope = g @ step
        t = 1.0
        accepted = False
        for _ in range(40):
            d1, g1 = _plane_point(reg, a, basis, cvec, y + t * step)
            if d1 <= d0 + 1e-4 * t * slope or t * math.sqrt(step @ step) < 1e-15 * (
                1.0 + math.sqrt(y @ y)
            ):
                accepted = True
                break
            t *= 0.5
        if not accepted:
            return y, it, False
        y = y + t * step
        d0, g3 = d1, g1
    return y, max_iter, _angle3(g3, a) <= angle_tol
