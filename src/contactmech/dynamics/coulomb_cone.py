"""The exact Coulomb cone of one contact in space: its local solve, projection and residual.

One contact of an island in space has the impulse ``r = (c_n, f_1, f_2)`` in its frame
``(n, t1, t2)`` and the velocity ``u = u0 + G r`` (``u0`` with the other contacts' impulses
fixed, ``G = J_c W J_cᵀ`` its ``3 x 3`` Delassus block). Coulomb's law with maximal
dissipation (notes §2.4; Acary and Brogliato, *Numerical Methods for Nonsmooth Dynamical
Systems*, §13.7; Siconos' ``fc3d`` local problems) asks, with ``K = {|f_t| <= mu c_n}``::

    0 <= c_n ⊥ u_n >= 0,   r in K,   f_t = -mu c_n u_t / |u_t| if u_t != 0,

equivalently (De Saxcé's bipotential) ``K ∋ r ⊥ û ∈ K*`` with the modified velocity ``û =
(u_n + mu |u_t|, u_t)`` and the dual cone ``K* = {mu |u_t| <= u_n}``.

:func:`local_coulomb_cone` solves the local problem exactly, in the order of the planar
:func:`~.nsgs.local_coulomb`: separation if ``u0_n >= 0``; sticking ``G r = -u0`` if that
impulse lies in ``K``; else sliding ``r = c_n (1, -mu s)`` with ``s = (cos a, sin a)`` the
slip direction, ``u_n = 0`` and ``u_t = alpha s``, ``alpha >= 0``. With ``c_n = -u0_n / den``,
``den = G_nn - mu G_nt s``, the slip condition is the scalar equation ``s x (den u_t) = 0``
in the angle ``a`` (a trigonometric polynomial of degree 2, so at most four roots): scanned
at :data:`SCAN` angles (then :data:`SCAN_FINE`) from the direction of ``u0_t`` and bisected
to rounding, the first root with ``den > 0`` and ``alpha >= 0`` is the answer. No
regularisation: at a root the law holds to rounding.

:func:`cone_natural_map` is the per-contact term of the island residual in space
(:func:`~.nsgs.natural_residual`): ``|r - P_K(r - û)|_inf`` with ``r`` scaled by the impulse
scale and ``û`` by the velocity scale; zero exactly when the law holds (the projection
characterisation of ``K ∋ r ⊥ û ∈ K*``, Acary and Brogliato §13.7; Siconos'
``fc3d_compute_error``).

>>> # a unit point-like mass pressed down at 0.0981 m/s while sliding at 1 m/s along t1
>>> [round(x, 12) + 0.0 for x in local_coulomb_cone(1, 0, 0, 1, 0, 1, -0.0981, 1.0, 0.0, 0.5)]
[0.0981, -0.04905, 0.0]
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["SCAN", "SCAN_FINE", "cone_natural_map", "local_coulomb_cone", "project_cone"]

#: Angles at which :func:`local_coulomb_cone` samples the slip equation before bisecting
#: (its at most four roots are separated by more than ``2 pi / SCAN`` but in degenerate
#: blocks).
SCAN = 32
#: The finer scan tried when the first finds no admissible root (two roots closer than
#: ``2 pi / SCAN``: a strongly coupled block).
SCAN_FINE = 1024
#: Bisection steps per root: the bracket shrinks below rounding of the angle long before.
_BISECT = 60
#: Smallest determinant of the block relative to the product of its diagonal for the
#: sticking solve (as the planar solve's).
_SINGULAR = 1e-14


@njit(cache=True)
def _slip(
    a: float,
    g: tuple[float, float, float, float, float, float],
    u: tuple[float, float, float],
    mu: float,
) -> tuple[float, float, float]:
    """``(s x den u_t, den, s . den u_t)`` of the sliding case at slip angle ``a``; ``g`` the
    block's upper triangle, ``u = u0``."""
    gnn, gn1, gn2, g11, g12, g22 = g
    un, u1, u2 = u
    c = math.cos(a)
    s = math.sin(a)
    den = gnn - mu * (gn1 * c + gn2 * s)
    p = -un  # > 0: the contact approaches
    w1 = den * u1 + p * (gn1 - mu * (g11 * c + g12 * s))
    w2 = den * u2 + p * (gn2 - mu * (g12 * c + g22 * s))
    return c * w2 - s * w1, den, c * w1 + s * w2


@njit(cache=True)
def _slide(
    scan: int,
    g: tuple[float, float, float, float, float, float],
    u: tuple[float, float, float],
    mu: float,
) -> tuple[bool, float, float, float]:
    """The sliding case: the first admissible root of the slip equation among ``scan``
    brackets from the direction of ``u0_t``, bisected; ``(found, c_n, f_1, f_2)``."""
    un, u1, u2 = u
    step = 2.0 * math.pi / scan
    # the slip is often along u0_t (an isotropic block): centre a bracket on it, not an end
    start = math.atan2(u2, u1) - 0.5 * step
    lo = start
    f_lo, _, _ = _slip(lo, g, u, mu)
    for k in range(1, scan + 1):
        hi = start + k * step
        f_hi, _, _ = _slip(hi, g, u, mu)
        root = lo
        bracket = f_lo == 0.0 or (f_lo < 0.0) != (f_hi < 0.0)
        if f_lo != 0.0 and bracket:  # a sign change: bisect
            a, b, fa = lo, hi, f_lo
            for _ in range(_BISECT):
                mid = 0.5 * (a + b)
                f_mid, _, _ = _slip(mid, g, u, mu)
                if f_mid == 0.0:
                    a = b = mid
                    break
                if (fa < 0.0) == (f_mid < 0.0):
                    a, fa = mid, f_mid
                else:
                    b = mid
            root = 0.5 * (a + b)
        if bracket:
            _, den, along = _slip(root, g, u, mu)
            if den > 0.0 and along >= 0.0:
                cn = -un / den
                f1 = -mu * cn * math.cos(root)
                return True, cn + 0.0, f1 + 0.0, -mu * cn * math.sin(root) + 0.0
        lo, f_lo = hi, f_hi
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def local_coulomb_cone(
    gnn: float,
    gn1: float,
    gn2: float,
    g11: float,
    g12: float,
    g22: float,
    un: float,
    u1: float,
    u2: float,
    mu: float,
) -> tuple[float, float, float]:
    """The exact impulse ``(c_n, f_1, f_2)`` of one contact in space with ``u = u0 + G r``.

    ``u0 = (un, u1, u2)``; ``G`` the symmetric block with entries ``gnn, gn1, gn2, g11,
    g12, g22`` (upper triangle, row by row). Cases of the module docstring in order; without
    an admissible case (a singular or degenerate block) the normal impulse that stops the
    approach, without friction.

    >>> local_coulomb_cone(1, 0, 0, 1, 0, 1, -0.0981, 0.01, 0.02, 0.5)  # sticks
    (0.0981, -0.01, -0.02)
    """
    if un >= 0.0:
        return 0.0, 0.0, 0.0
    # sticking: G r = -u0 by the adjugate
    a00 = g11 * g22 - g12 * g12
    a01 = gn2 * g12 - gn1 * g22
    a02 = gn1 * g12 - gn2 * g11
    a11 = gnn * g22 - gn2 * gn2
    a12 = gn1 * gn2 - gnn * g12
    a22 = gnn * g11 - gn1 * gn1
    det = gnn * a00 + gn1 * a01 + gn2 * a02
    if det > _SINGULAR * (gnn * g11 * g22 + _SINGULAR):
        cn = -(a00 * un + a01 * u1 + a02 * u2) / det
        f1 = -(a01 * un + a11 * u1 + a12 * u2) / det
        f2 = -(a02 * un + a12 * u1 + a22 * u2) / det
        if cn >= 0.0 and math.hypot(f1, f2) <= mu * cn:
            return cn + 0.0, f1 + 0.0, f2 + 0.0
    for scan in (SCAN, SCAN_FINE):
        if mu > 0.0:
            found, cn, f1, f2 = _slide(scan, (gnn, gn1, gn2, g11, g12, g22), (un, u1, u2), mu)
            if found:
                return cn, f1, f2
    if gnn > 0.0:
        return max(-un / gnn, 0.0), 0.0, 0.0
    return 0.0, 0.0, 0.0


@njit(cache=True)
def project_cone(xn: float, x1: float, x2: float, mu: float) -> tuple[float, float, float]:
    """Euclidean projection of ``(xn, x1, x2)`` on ``K = {|x_t| <= mu x_n}`` (the
    second-order cone scaled by ``mu``; Bauschke and Combettes, Example 29.31).

    >>> project_cone(0.0, 2.0, 0.0, 1.0)
    (1.0, 1.0, 0.0)
    """
    t = math.hypot(x1, x2)
    if t <= mu * xn:
        return xn, x1, x2
    if mu * t <= -xn:
        return 0.0, 0.0, 0.0
    pn = (xn + mu * t) / (1.0 + mu * mu)
    scale = mu * pn / t
    return pn, scale * x1, scale * x2


@njit(cache=True)
def cone_natural_map(
    rn: float, r1: float, r2: float, un: float, u1: float, u2: float, mu: float
) -> float:
    """``|r - P_K(r - û)|_inf`` for a scaled impulse ``r`` and scaled velocity ``u`` (module
    docstring); 0 exactly when ``K ∋ r ⊥ û ∈ K*``.

    >>> cone_natural_map(1.0, -0.5, 0.0, 0.0, 2.0, 0.0, 0.5)  # sliding, friction opposes
    0.0
    >>> round(cone_natural_map(1.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.5), 12)  # along the slip
    0.8
    """
    hat_n = un + mu * math.hypot(u1, u2)
    pn, p1, p2 = project_cone(rn - hat_n, r1 - u1, r2 - u2, mu)
    return max(abs(rn - pn), max(abs(r1 - p1), abs(r2 - p2)))
