"""The applied wrench of a push where the exact dissipation has a kink (support points).

When support points (exact surface) sit at the rotation centre ``p``, ``D`` is not smooth:
``∂D(v) = {W₀ + a (u, p × u) : |u| <= 1}`` with ``W₀`` the load of the other points and
``a = f_max Σ w_k`` (notes §2.3.2; Goyal, Ruina & Papadopoulos 1991). A force through the
contact at ``r`` (``τ = r × f``) needs ``a (p - r) × u = r × W₀_f - W₀_τ``: ``u = u₀ + λ d̂``
(``d = p - r``, ``u₀ ⟂ d``), ``|λ| <= √(1 - |u₀|²)``.
"""

from __future__ import annotations

import math

import numpy as np

from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceModel,
    limit_surface_wrench,
)
from contactmech.pushing.support import SupportKind
from contactmech.spatial import cross2, perp
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["contact_wrench"]


def contact_wrench(
    ls: LimitSurface,
    twist: np.ndarray,
    r: np.ndarray,
    n: np.ndarray,
    t: np.ndarray,
    mu: float,
    edge: np.ndarray | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> np.ndarray:
    """Applied wrench of a push: ``W(v)``, or at a kink of ``D`` the element through the contact.

    Sticking (``edge`` None): the middle of the ``λ`` (module docstring) whose force is inside
    the friction cone of ``(n, t, mu)`` (the force is not unique there), or the nearest end;
    sliding: the ``λ`` whose force is along the friction-cone ``edge`` ``(2,)``. ``twist``
    ``(3,)`` → ``(3,)``; ``W(v)`` unchanged when there is no kink or no such element. A
    support point is at the rotation centre when its speed is at most ``push_kink`` times
    the twist's scale.
    """
    region = ls.region
    wrench = limit_surface_wrench(ls, twist)
    if ls.model is not LimitSurfaceModel.EXACT or region.kind is not SupportKind.POINTS:
        return wrench
    x = region.vertices
    vel = np.column_stack([twist[0] - twist[2] * x[:, 1], twist[1] + twist[2] * x[:, 0]])
    mag = np.hypot(vel[:, 0], vel[:, 1])
    scale = float(np.hypot(twist[0], twist[1])) + abs(float(twist[2])) * region.size
    at = mag <= tolerances.push_kink * scale
    if not np.any(at):
        return wrench
    share = float(region.weights[at].sum())
    d = region.weights[at] @ x[at] / share - r
    dist = float(np.hypot(*d))
    unit = vel[~at] / mag[~at, None]
    f0 = ls.f_max * (region.weights[~at] @ unit)
    tau0 = ls.f_max * float(region.weights[~at] @ cross2(x[~at], unit))
    a = ls.f_max * share
    if dist == 0.0:
        return wrench
    u0 = (float(cross2(r, f0)) - tau0) / (a * dist * dist) * perp(d)
    if float(u0 @ u0) > 1.0:
        return wrench
    half = math.sqrt(1.0 - float(u0 @ u0))
    d_hat, base = d / dist, f0 + a * u0  # f(λ) = base + λ a d̂
    if edge is not None:  # f(λ) × edge = 0
        cross = a * float(cross2(d_hat, edge))
        lam = -float(cross2(base, edge)) / cross if cross != 0 else math.inf
        if abs(lam) > half:
            return wrench
    else:
        lo, hi = -half, half
        for side in (1.0, -1.0):  # f(λ) · (μ n - side t) >= 0
            g0, g1 = float(base @ (mu * n - side * t)), a * float(d_hat @ (mu * n - side * t))
            if g1 != 0:
                lo, hi = (max(lo, -g0 / g1), hi) if g1 > 0 else (lo, min(hi, -g0 / g1))
            elif g0 < 0:
                lo, hi = math.inf, -math.inf
        lam = 0.5 * (lo + hi) if lo <= hi else float(np.clip(lo if lo > -half else hi, -half, half))
    f = base + lam * a * d_hat
    return np.array([f[0], f[1], float(cross2(r, f))])
