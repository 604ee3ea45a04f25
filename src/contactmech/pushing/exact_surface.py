"""The exact limit surface of a support region: wrench, dissipation and inverse map kernels.

``W(v) = μ ∫ p(x) (v̂(x), x × v̂(x)) dA`` with ``v(x) = (v_x - ω y, v_y + ω x)`` (Goyal, Ruina
& Papadopoulos 1991), the gradient of the power dissipation ``D(v) = μ ∫ p |v(x)| dA``; see
:mod:`~contactmech.pushing.limit_surface` for the derivation and the sign convention. Here
``μ f_n = 1`` (normalised). Each function has a Python reference and a compiled twin
(numba, cached); the compiled ones take the region as the tuple :func:`region_arrays`, so
that a whole root solve or minimisation runs in compiled code.

>>> from contactmech.pushing.support import box_support
>>> box = box_support(1.0, 1.0)
>>> load = exact_load_kernel(region_arrays(box), 0.0, 0.0, 2.0)
>>> bool(np.allclose(load[:3], exact_wrench(box, np.array([0.0, 0.0, 2.0])), atol=1e-15))
True
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.pushing.moments import (
    disk_polar_moments_kernel,
    polygon_polar_moments_kernel,
)
from contactmech.pushing.support import SupportKind, SupportRegion
from contactmech.spatial import cross2, perp
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "exact_dissipation",
    "exact_load_kernel",
    "exact_wrench",
    "min_dissipation_kernel",
    "region_arrays",
]

#: Relative speed below which a quadrature node counts as the rotation centre (``v̂ = 0``).
_NODE_AT_POLE = 1e-13


#: Twist magnitudes (m/s) inside which :func:`exact_wrench` works on the twist as given;
#: outside, the twist is first scaled to order one (its direction is all that counts).
_ORDINARY_SCALE = (1e-100, 1e100)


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
    # W depends on the direction of v only: scale v to order one, so that subnormal twists
    # (whose few significant bits would round every unit velocity differently) are exact.
    scale = max(abs(v[0]), abs(v[1]), abs(v[2]) * region.size)
    if scale == 0.0:
        return np.zeros(3)
    if not _ORDINARY_SCALE[0] <= scale <= _ORDINARY_SCALE[1]:  # ordinary twists stay as given
        v = v / scale
    speed = math.hypot(v[0], v[1])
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
    """The region and its thresholds as the tuple the compiled kernels take.

    ``(kind, vertices (N, 2) / unit, weights (N,), radius / unit, nodes (M, 2),
    node_weights (M,), |centroid|, size, area / unit², unit, far_pole, disk_rim,
    gauss_nodes (31, 1024), gauss_weights)``:
    :attr:`~contactmech.pushing.support.SupportRegion.kernel_geometry` (computed once per
    region) with the two thresholds of ``tolerances`` in the middle.
    """
    geometry = region.kernel_geometry
    return (*geometry[:10], tolerances.push_far_pole, tolerances.push_disk_rim, *geometry[10:])


@njit(cache=True)
def exact_load_kernel(
    reg: tuple,
    vx: float,
    vy: float,
    om: float,
) -> tuple[float, float, float, float]:
    """Compiled :func:`exact_wrench` and :func:`exact_dissipation`: ``(f_x, f_y, τ, D)``.

    The closed-form moments are taken in lengths of the region's ``unit`` (exact powers of
    two): ``verts``, ``radius`` and ``area`` arrive scaled, the pole is scaled here and
    ``∫ r dA / A`` is scaled back.
    """
    kind, verts, _, radius, nodes, qweights, offset, size, area, unit, far, rim, gn, gw = reg
    # as exact_wrench: v scaled to order one (W depends on its direction, D is linear in it)
    vscale = max(abs(vx), abs(vy), abs(om) * size)
    if vscale == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if _ORDINARY_SCALE[0] <= vscale <= _ORDINARY_SCALE[1]:
        vscale = 1.0
    else:
        vx, vy, om = vx / vscale, vy / vscale, om / vscale
    speed = math.hypot(vx, vy)
    if kind == 2 or om == 0.0 or speed >= (far * size + offset) * abs(om):
        tiny = _NODE_AT_POLE * (speed + abs(om) * size)
        fx = fy = tau = dis = 0.0
        for k in range(nodes.shape[0]):
            x, y = nodes[k, 0], nodes[k, 1]
            ux, uy = vx - om * y, vy + om * x
            mag = math.hypot(ux, uy)  # not sqrt(ux² + uy²): tiny speeds would underflow
            wk = qweights[k]
            dis += wk * mag
            if mag > tiny:  # unit velocity first: x * u_y of tiny x and u would underflow
                ex, ey = ux / mag, uy / mag
                fx += wk * ex
                fy += wk * ey
                tau += wk * (x * ey - y * ex)
        return fx + 0.0, fy + 0.0, tau + 0.0, dis * vscale
    px, py = -vy / om, vx / om
    if kind == 0:
        mx, my, m_r = polygon_polar_moments_kernel(verts, px / unit, py / unit)
    else:
        mx, my, m_r = disk_polar_moments_kernel(
            verts[0, 0], verts[0, 1], radius, px / unit, py / unit, rim, gn, gw
        )
    s = 1.0 if om > 0 else -1.0
    fx, fy = -s * my / area, s * mx / area
    mean_r = unit * (m_r / area)
    tau = px * fy - py * fx + s * mean_r
    return fx + 0.0, fy + 0.0, tau + 0.0, abs(om) * mean_r * vscale


@njit(cache=True)
def _angle3(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> float:
    """Angle (rad) between two 3-vectors, ``atan2(|a × b|, a · b)`` (π if either is zero)."""
    if (ax == 0.0 and ay == 0.0 and az == 0.0) or (bx == 0.0 and by == 0.0 and bz == 0.0):
        return math.pi
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz)


@njit(cache=True)
def _plane_point(
    reg: tuple,
    a: tuple[float, float, float],
    b1: tuple[float, float, float],
    b2: tuple[float, float, float],
    c: float,
    y0: float,
    y1: float,
) -> tuple[float, float, float, float]:
    """``D``, and the gradient ``(g_0, g_1)`` in ``y`` and its angle from ``a``, at ``u = a + B y``.

    ``v = u * (1, 1, 1/c)``; the scaled gradient in ``u`` is ``W * (1, 1, 1/c)``.
    """
    u0 = a[0] + b1[0] * y0 + b2[0] * y1
    u1 = a[1] + b1[1] * y0 + b2[1] * y1
    u2 = a[2] + b1[2] * y0 + b2[2] * y1
    fx, fy, tau, dis = exact_load_kernel(reg, u0, u1, u2 / c)
    tz = tau / c
    g0 = b1[0] * fx + b1[1] * fy + b1[2] * tz
    g1 = b2[0] * fx + b2[1] * fy + b2[2] * tz
    return dis, g0, g1, _angle3(fx, fy, tz, a[0], a[1], a[2])


@njit(cache=True)
def min_dissipation_kernel(
    reg: tuple,
    ax: float,
    ay: float,
    az: float,
    c: float,
    angle_tol: float,
    max_iter: int,
) -> tuple[float, float, float, int, bool]:
    """Minimise ``D((a + B y) * (1, 1, 1/c))`` over ``y`` ``(2,)``: damped Newton.

    ``a = (ax, ay, az)``: unit normal of the plane ``a · u = 1`` in scaled coordinates
    ``u = (v_x, v_y, c ω)``; ``B`` an orthonormal complement of it (built here); the Hessian
    by central differences of the gradient, a backtracking (Armijo) line search, gradient
    steps where the Hessian is not positive definite. Stops when the scaled gradient is
    within ``angle_tol`` of ``a`` (the optimality condition ``W ∥ w``). Returns the twist
    ``v`` as three numbers, the iterations and whether it converged; the caller falls back to
    the reference solver when it did not.
    """
    # the axis least aligned with a, made orthogonal to it, then a × b1
    if abs(ax) <= abs(ay) and abs(ax) <= abs(az):
        ex, ey, ez = 1.0, 0.0, 0.0
    elif abs(ay) <= abs(az):
        ex, ey, ez = 0.0, 1.0, 0.0
    else:
        ex, ey, ez = 0.0, 0.0, 1.0
    dot = ex * ax + ey * ay + ez * az
    bx, by, bz = ex - dot * ax, ey - dot * ay, ez - dot * az
    norm = math.sqrt(bx * bx + by * by + bz * bz)
    a = (ax, ay, az)
    b1 = (bx / norm, by / norm, bz / norm)
    b2 = (ay * b1[2] - az * b1[1], az * b1[0] - ax * b1[2], ax * b1[1] - ay * b1[0])
    y0 = y1 = 0.0
    d0, g0, g1, angle = _plane_point(reg, a, b1, b2, c, y0, y1)
    iterations, converged = max_iter, False
    for it in range(max_iter):
        if angle <= angle_tol:
            iterations, converged = it, True
            break
        h = 1e-6 * (1.0 + math.hypot(y0, y1))
        _, p00, p01, _ = _plane_point(reg, a, b1, b2, c, y0 + h, y1)
        _, m00, m01, _ = _plane_point(reg, a, b1, b2, c, y0 - h, y1)
        _, p10, p11, _ = _plane_point(reg, a, b1, b2, c, y0, y1 + h)
        _, m10, m11, _ = _plane_point(reg, a, b1, b2, c, y0, y1 - h)
        h00, h11 = (p00 - m00) / (2 * h), (p11 - m11) / (2 * h)
        h01 = 0.5 * ((p01 - m01) + (p10 - m10)) / (2 * h)
        det = h00 * h11 - h01 * h01
        if h00 > 0.0 and det > 0.0:
            s0, s1 = -(h11 * g0 - h01 * g1) / det, -(h00 * g1 - h01 * g0) / det
        else:
            s0, s1 = -g0, -g1
        slope = g0 * s0 + g1 * s1
        t, accepted = 1.0, False
        for _ in range(40):
            d1, n0, n1, n_angle = _plane_point(reg, a, b1, b2, c, y0 + t * s0, y1 + t * s1)
            if d1 <= d0 + 1e-4 * t * slope or t * math.hypot(s0, s1) < 1e-15 * (
                1.0 + math.hypot(y0, y1)
            ):
                accepted = True
                break
            t *= 0.5
        if not accepted:
            iterations = it
            break
        y0, y1 = y0 + t * s0, y1 + t * s1
        d0, g0, g1, angle = d1, n0, n1, n_angle
    else:
        converged = angle <= angle_tol
    u0 = a[0] + b1[0] * y0 + b2[0] * y1
    u1 = a[1] + b1[1] * y0 + b2[1] * y1
    u2 = a[2] + b1[2] * y0 + b2[2] * y1
    return u0, u1, u2 / c, iterations, converged


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
exact_load_compiled = exact_load_kernel
min_dissipation_compiled = min_dissipation_kernel
