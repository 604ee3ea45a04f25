"""Nonsmooth Gauss–Seidel (NSGS) for large contact islands, with an exact Coulomb solve per
contact; and the one residual measure every island answer of the step is certified by.

The island problem is the Stewart–Trinkle velocity LCP of :mod:`.stewart_trinkle` (notes
§2.4.2, errata), written per contact in its local form. With ``r_c = (c_n, f_t)`` the net
impulse of contact ``c`` (``f_t = beta_+ - beta_-``), ``J_c`` its rows ``(n, t)`` and ``W``
the inverse masses, the contact velocity is ``u_c = J_c v+ + (b_c, 0)``, ``v+ = v* + W Σ_d
J_dᵀ r_d``, and the conditions at every contact are

    0 <= c_n  ⊥  u_n >= 0,     |f_t| <= mu c_n,     u_t = 0 if |f_t| < mu c_n,
    f_t = -mu c_n if u_t > 0,  f_t = mu c_n if u_t < 0,

which is the LCP with ``beta_± = max(±f_t, 0)`` and ``lambda = |u_t|``. NSGS (Jean 1999;
Acary and Brogliato, *Numerical Methods for Nonsmooth Dynamical Systems*, §13.6, Siconos'
``fc2d_nsgs``) sweeps the contacts in order; each solves its own 2 x 2 problem exactly with
the others' impulses fixed (:func:`local_coulomb`), so static friction holds exactly at
convergence and nothing is regularised. Only the Delassus blocks ``G_c = J_c W J_cᵀ``
``(2 x 2)`` are formed; the coupling goes through ``v+``, updated by ``W J_cᵀ Δr_c`` after
each contact, so a sweep costs ``O(K)`` and no ``n x n`` matrix exists.

Warm start (Box2D's accumulated impulses, Catto 2005): the impulses of the same contact in
the previous step (same bodies, static geometry and place within its pair; matched by the
caller) start the sweeps; at rest they are the answer and one sweep certifies it.

Residual (:func:`natural_residual`, the one measure of ``Trajectory.lcp_residuals``): the
natural map ``min(z, w)`` of the Stewart–Trinkle LCP at ``z = (c_n, beta_±, lambda)``,
``w = A z + q``, each pair measured against its own scale: impulses against ``P = max(|c_n|_∞,
V / max_c G_nn)`` (N s), velocities against ``V = max(|J v* + b|_∞, |J_t v*|_∞)`` (m/s)::

    rho = max_c max(|min(c_n / P, u_n / V)|, |min(beta_+ / P, (u_t + lambda) / V)|,
                    |min(beta_- / P, (lambda - u_t) / V)|,
                    |min(lambda / V, (mu c_n - beta_+ - beta_-) / P)|)

zero exactly at a solution, dimensionless and independent of the units. With ``lambda =
|u_t|`` the last term is the cone violation and the middle ones the friction's failure to
oppose the slip. ``V = 0`` (nothing moves and nothing pushes) gives ``rho = 0``.

In space the same sweeps solve the exact circular cone: each contact has three rows ``(n,
t1, t2)``, its ``3 x 3`` block solved exactly by :func:`~.coulomb_cone.local_coulomb_cone`
(stick, or slide with the friction opposite to the slip), the bodies' coordinates chosen
so that ``W`` is diagonal (:mod:`.spatial_cone`); each contact's term of ``rho`` is then the
cone's natural map ``|r/P - P_K(r/P - û/V)|_inf`` with De Saxcé's ``û = (u_n + mu |u_t|,
u_t)`` (:func:`~.coulomb_cone.cone_natural_map`), at the same scales ``P`` and ``V``. The
kernels read the number of rows per contact ``m`` (2 or 3) and of coordinates per body
``dof`` (3 or 6) from their arrays' shapes.

>>> jac = np.zeros((1, 12)); jac[0, :6] = [0, 1, 0, 1, 0, 0]  # one circle on the floor
>>> slot = np.array([[0, -1]]); w = np.ones((1, 3)); vs = np.array([[0.0, -0.0981, 0.0]])
>>> r = np.zeros((1, 2)); v = np.zeros((1, 3)); g = np.zeros((1, 3))
>>> ok, sweeps, rho = nsgs_kernel(jac, slot, w, vs, np.zeros(1), np.array([0.5]), r,
...                               1e-9, 100, v, g, False)
>>> bool(ok), sweeps, r.round(12).tolist(), float(rho)
(True, 1, [[0.0981, 0.0]], 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from contactmech.dynamics.contact_law import CONTACT_SLOP
from contactmech.dynamics.coulomb_cone import cone_natural_map, local_coulomb_cone
from contactmech.dynamics.delassus import (
    add_impulse,
    contact_rows_velocity,
    delassus_apply,
    delassus_blocks,
    velocity_from_impulses,
)
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.island_kernels import contact_velocity
from contactmech.dynamics.stabilization import correction_rhs
from contactmech.lcp.result import LCPStatus
from contactmech.result import SolverResult, TextEnum

__all__ = [
    "IslandMethod",
    "NSGSResult",
    "correct_positions",
    "find_previous",
    "index_previous",
    "local_coulomb",
    "natural_residual",
    "nsgs_kernel",
    "solve_nsgs",
    "sparse_rows",
    "stewart_trinkle_variables",
    "warm_impulses",
]

#: An unconverged NSGS iterate is polished (:func:`polish`) after this many sweeps, then after
#: twice as many, and so on (8, 16, 32, ...): a hard step costs ``log2`` polishes, not one per
#: few sweeps.
POLISH_FIRST = 8
#: The sweeps check the residual after each of their first ``CHECK_FIRST`` sweeps (a warm
#: step needs 0-3), then after every ``CHECK_EVERY``-th and the last: on a pile of 400 circles
#: one check cost 1.5 sweeps (it reads every contact's velocity and ``mu`` and divides), so a
#: long solve spent more on checks than on sweeps. A check that passes is repeated at ``v+``
#: summed afresh from the impulses before it certifies.
CHECK_FIRST = 4
#: See :data:`CHECK_FIRST` (a power of two: the polishes at 8, 16, ... sweeps see a check).
CHECK_EVERY = 4
#: Conjugate-gradient iterations of one polish at most (each costs a sweep's work): on a
#: pile of 400 circles uncapped polishes (``4 K + 20`` iterations) took most of the step.
POLISH_CG_MAX = 64
#: Smallest admissible local normal compliance relative to the largest of the island (a
#: contact between two bodies of zero inverse mass has none and cannot be solved locally).
_SINGULAR = 1e-14
#: A slip within this fraction of the contact's free velocity is zero (rounding).
_ROUNDING = 1e-12


@njit(cache=True)
def local_coulomb(
    g_nn: float, g_nt: float, g_tt: float, u_n: float, u_t: float, mu: float
) -> tuple[float, float]:
    """The exact impulse ``(c_n, f_t)`` of one planar contact with ``u = u0 + G r``.

    ``u0 = (u_n, u_t)`` the contact velocity without this contact's impulse, ``G = [[g_nn,
    g_nt], [g_nt, g_tt]]`` its Delassus block. Cases in order (Acary and Brogliato §13.6):
    separation ``r = 0`` if ``u_n >= 0``; sticking ``G r = -u0`` if inside the cone; sliding
    on the edge opposite to the slip, ``f_t = ∓ mu c_n`` with ``u_n = 0``, whichever gives a
    slip of the right sign (a slip within rounding of zero counts: the sticking impulse on the
    cone's edge). Without an admissible case it returns the sticking impulse projected on the
    cone, or for a singular ``G`` the frictionless impulse.

    A unit mass pressed down at ``0.0981`` m/s while sliding at 1 m/s, ``mu = 0.5``:

    >>> local_coulomb(1.0, 0.0, 1.0, -0.0981, 1.0, 0.5)
    (0.0981, -0.04905)
    >>> local_coulomb(1.0, 0.0, 1.0, -0.0981, 0.01, 0.5)  # sticks: f_t = -u_t
    (0.0981, -0.01)
    """
    if u_n >= 0.0:
        return 0.0, 0.0
    det = g_nn * g_tt - g_nt * g_nt
    regular = det > _SINGULAR * (g_nn * g_tt + _SINGULAR)
    stick_n = 0.0
    stick_t = 0.0
    if regular:
        stick_n = (-g_tt * u_n + g_nt * u_t) / det
        stick_t = (g_nt * u_n - g_nn * u_t) / det
        if stick_n >= 0.0 and abs(stick_t) <= mu * stick_n:
            return stick_n + 0.0, stick_t + 0.0
    # a slip within rounding of zero is the cone's edge reached by sticking (the sticking
    # impulse lies on the edge and rounding put it a hair outside)
    zero_slip = _ROUNDING * (abs(u_n) + abs(u_t))
    for sign in (-1.0, 1.0):  # f_t = sign mu c_n: slip u_t must have the sign -sign
        den = g_nn + sign * mu * g_nt
        if den > 0.0:
            c_n = -u_n / den
            slip = u_t + (g_nt + sign * mu * g_tt) * c_n
            if -sign * slip >= -zero_slip:
                return c_n + 0.0, sign * mu * c_n + 0.0
    if regular and stick_n > 0.0:
        return stick_n + 0.0, min(max(stick_t, -mu * stick_n), mu * stick_n) + 0.0
    if g_nn > 0.0:
        c_n = max(-u_n / g_nn, 0.0)
        return c_n, 0.0
    return 0.0, 0.0


@njit(cache=True)
def _velocity_scale(
    jac: np.ndarray,
    slot: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    floor: float,
    u: np.ndarray,
) -> float:
    """``V = max(floor, |J v* + b|_inf, |J_t v*|_inf)`` of :func:`natural_residual` (``u
    (m,)`` scratch)."""
    vel = floor
    for c in range(jac.shape[0]):
        contact_rows_velocity(jac, slot, c, v_star, u)
        vel = max(vel, abs(u[0] + bias[c]))
        for i in range(1, u.shape[0]):
            vel = max(vel, abs(u[i]))
    return vel


@njit(cache=True)
def natural_residual(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    r: np.ndarray,
    g: np.ndarray,
    v_out: np.ndarray,
    floor: float = 0.0,
) -> float:
    """The relative natural-map residual ``rho`` of the module docstring at impulses ``r
    (K, m)``; writes ``v+`` into ``v_out (nb, dof)``. ``g`` the Delassus blocks
    (:func:`~.delassus.delassus_blocks`); ``floor`` a lower bound of the velocity scale ``V`` (the
    position correction measures its displacements against how far the bodies move in a
    step). In space (``m = 3``) each contact's term is the cone's natural map
    (:func:`~.coulomb_cone.cone_natural_map`) at the same scales."""
    u = np.empty(r.shape[1])
    vel = _velocity_scale(jac, slot, v_star, bias, floor, u)
    velocity_from_impulses(jac, slot, w, v_star, r, v_out)
    return _residual_at(jac, slot, bias, mu, r, v_out, vel, _impulse_floor(g, vel))


@njit(cache=True)
def _impulse_floor(g: np.ndarray, vel: float) -> float:
    """The impulse scale's lower bound ``V / max_c G_nn`` of :func:`natural_residual` (1 when
    no contact has a normal compliance, 0 when ``V = 0``)."""
    g_max = 0.0
    for c in range(g.shape[0]):
        g_max = max(g_max, g[c, 0])
    if not vel > 0.0:
        return 0.0
    return vel / g_max if g_max > 0.0 else 1.0


@njit(cache=True)
def _residual_at(
    jac: np.ndarray,
    slot: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    vel: float,
    imp_floor: float,
) -> float:
    """:func:`natural_residual` at impulses ``r (K, m)`` given ``v = v+`` ``(nb, dof)`` at
    ``r``, the velocity scale ``V = vel`` (:func:`_velocity_scale`) and the impulse scale's
    lower bound ``imp_floor`` (:func:`_impulse_floor`): the scales depend on ``v*`` and
    ``G`` only, so a solve computes them once and each check costs one pass."""
    k = jac.shape[0]
    m = r.shape[1]
    imp = 0.0
    for c in range(k):
        imp = max(imp, abs(r[c, 0]))
    if not vel > 0.0:
        return 0.0 if imp == 0.0 else np.inf
    imp = max(imp, imp_floor)
    inv_p = 1.0 / imp
    inv_v = 1.0 / vel
    u = np.empty(m)
    rho = 0.0
    for c in range(k):
        if m == 3:
            contact_rows_velocity(jac, slot, c, v, u)
            e = cone_natural_map(
                r[c, 0] * inv_p,
                r[c, 1] * inv_p,
                r[c, 2] * inv_p,
                (u[0] + bias[c]) * inv_v,
                u[1] * inv_v,
                u[2] * inv_v,
                mu[c],
            )
        else:
            un, ut = contact_velocity(jac, slot, c, v)
            un = (un + bias[c]) * inv_v
            ut *= inv_v
            cn = r[c, 0] * inv_p
            bp = max(r[c, 1], 0.0) * inv_p
            bm = max(-r[c, 1], 0.0) * inv_p
            lam = abs(ut)
            e = max(abs(min(cn, un)), abs(min(bp, ut + lam)))
            e = max(e, abs(min(bm, lam - ut)))
            e = max(e, abs(min(lam, mu[c] * cn - bp - bm)))
        # a finite r can still give a NaN u (overflow): report it as infinitely wrong
        rho = max(rho, e) if e == e else np.inf
    return rho


@njit(cache=True)
def _inside(r: np.ndarray, c: int, mu: float) -> bool:
    """Contact ``c``'s impulse strictly inside its cone (it sticks)."""
    if r.shape[1] == 3:
        return r[c, 0] > 0.0 and math.hypot(r[c, 1], r[c, 2]) < mu * r[c, 0]
    return r[c, 0] > 0.0 and abs(r[c, 1]) < mu * r[c, 0]


@njit(cache=True)
def polish(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    tol: float,
    scale: float,
) -> bool:
    """Newton polish of an NSGS iterate ``r (K, m)`` with ``v = v+`` ``(nb, dof)`` at ``r``.

    With the modes the sweeps found kept (a contact strictly inside its cone sticks, one
    without normal impulse separates, one on the cone's edge keeps its impulse), the
    conditions of the sticking contacts are linear, ``J_S W J_Sᵀ Δ = -u_S``: solved by
    conjugate gradients on the Delassus operator (matrix-free, ``O(K)`` per iteration, at
    most :data:`POLISH_CG_MAX`; the operator is symmetric positive semi-definite and the
    system consistent). Kept, with ``v``
    updated, only if every sticking impulse stays in its cone; returns whether it was."""
    k = jac.shape[0]
    m = r.shape[1]
    mask = np.zeros((k, m))
    res = np.zeros((k, m))
    for c in range(k):
        if _inside(r, c, mu[c]):
            contact_rows_velocity(jac, slot, c, v, res[c])
            res[c, 0] += bias[c]
            for i in range(m):
                mask[c, i] = 1.0
                res[c, i] = -res[c, i]
    x = np.zeros((k, m))
    p = res.copy()
    hp = np.zeros((k, m))
    rr = (res * res).sum()
    goal = (0.01 * tol * scale) ** 2
    for _ in range(min(4 * k + 20, POLISH_CG_MAX)):
        if rr <= goal:
            break
        delassus_apply(jac, slot, w, p, hp)
        hp *= mask
        php = (p * hp).sum()
        if not php > 0.0:
            break
        alpha = rr / php
        x += alpha * p
        res -= alpha * hp
        rr_new = (res * res).sum()
        p = res + (rr_new / rr) * p
        rr = rr_new
    trial = r + x
    for c in range(k):
        if mask[c, 0] > 0.0 and not (trial[c, 0] >= 0.0 and _inside_or_edge(trial, c, mu[c])):
            return False
    r += x
    for c in range(k):
        add_impulse(jac, slot, w, c, x[c], v)
    return True


@njit(cache=True)
def _inside_or_edge(r: np.ndarray, c: int, mu: float) -> bool:
    """Contact ``c``'s impulse in its (closed) cone."""
    if r.shape[1] == 3:
        return math.hypot(r[c, 1], r[c, 2]) <= mu * r[c, 0]
    return abs(r[c, 1]) <= mu * r[c, 0]


@njit(cache=True)
def nsgs_kernel(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    r: np.ndarray,
    tol: float,
    max_sweeps: int,
    v_out: np.ndarray,
    g: np.ndarray,
    normal_only: bool,
    floor: float = 0.0,
) -> tuple[bool, int, float]:
    """Solve one island by NSGS from the warm start ``r (K, m)`` (overwritten by the answer).

    In the plane ``m = 2``: ``jac (K, 12)``, ``slot (K, 2)``, ``w, v_star (nb, 3)``,
    ``bias, mu (K,)`` as :func:`~.island_kernels.assemble_kernel`, ``g (K, 3)`` scratch for
    the Delassus blocks; in space ``m = 3`` (the exact cone, :func:`~.coulomb_cone.
    local_coulomb_cone` per contact, compiled into this kernel: numba caches it here, so a
    change there must touch this file too): ``jac (K, 36)`` (:mod:`.delassus`), ``w,
    v_star (nb, 6)`` in coordinates where ``W`` is diagonal, ``g (K, 6)``. ``v_out (nb,
    dof)`` receives ``v+``. Sweeps until :func:`natural_residual` ``<= tol`` or
    ``max_sweeps``; returns ``(converged, sweeps, rho)``. ``normal_only``: frictionless
    (``f_t = 0``; projected Gauss–Seidel on the normal rows, for the position correction);
    ``floor`` as :func:`natural_residual`; the residual is checked after the sweeps of
    :data:`CHECK_FIRST` and :data:`CHECK_EVERY`, and the answer certified at ``v+`` summed
    afresh. Sweeps alternate forwards and backwards through
    the contacts (symmetric Gauss–Seidel: a load travels through a pile in both directions
    at the same speed). A non-finite warm start is replaced by zeros.
    """
    k = jac.shape[0]
    m = r.shape[1]
    u = np.empty(m)
    dr = np.empty(m)
    delassus_blocks(jac, slot, w, g)
    for c in range(k):
        finite = True
        for i in range(m):
            finite = finite and math.isfinite(r[c, i])
        if not finite:
            r[:, :] = 0.0
            break
        if normal_only:
            r[c, 1:] = 0.0
    vel = _velocity_scale(jac, slot, v_star, bias, floor, u)
    imp_floor = _impulse_floor(g, vel)
    velocity_from_impulses(jac, slot, w, v_star, r, v_out)
    rho = _residual_at(jac, slot, bias, mu, r, v_out, vel, imp_floor)
    if rho <= tol:
        return True, 0, rho
    sweeps = 0
    while sweeps < max_sweeps:
        sweeps += 1
        for o in range(k):
            c = o if sweeps % 2 == 1 else k - 1 - o
            gc = g[c]
            if m == 2:
                un, ut = contact_velocity(jac, slot, c, v_out)
                un += bias[c] - gc[0] * r[c, 0] - gc[1] * r[c, 1]
                ut -= gc[1] * r[c, 0] + gc[2] * r[c, 1]
                if normal_only:
                    dr[0] = max(-un / gc[0], 0.0) if gc[0] > 0.0 else 0.0
                    dr[1] = 0.0
                else:
                    dr[0], dr[1] = local_coulomb(gc[0], gc[1], gc[2], un, ut, mu[c])
            else:
                contact_rows_velocity(jac, slot, c, v_out, u)
                un = u[0] + bias[c] - (gc[0] * r[c, 0] + gc[1] * r[c, 1] + gc[2] * r[c, 2])
                u1 = u[1] - (gc[1] * r[c, 0] + gc[3] * r[c, 1] + gc[4] * r[c, 2])
                u2 = u[2] - (gc[2] * r[c, 0] + gc[4] * r[c, 1] + gc[5] * r[c, 2])
                if normal_only:
                    dr[0] = max(-un / gc[0], 0.0) if gc[0] > 0.0 else 0.0
                    dr[1] = dr[2] = 0.0
                else:
                    dr[0], dr[1], dr[2] = local_coulomb_cone(
                        gc[0], gc[1], gc[2], gc[3], gc[4], gc[5], un, u1, u2, mu[c]
                    )
            for i in range(m):
                new = dr[i]
                dr[i] = new - r[c, i]
                r[c, i] = new
            add_impulse(jac, slot, w, c, dr, v_out)
        last = sweeps == max_sweeps
        if sweeps > CHECK_FIRST and sweeps % CHECK_EVERY != 0 and not last:
            continue
        # the check at the sweeps' own v+ (summed along the way), then the certificate at
        # v+ summed afresh from r (rounding of the running sum never certifies an answer)
        rho = _residual_at(jac, slot, bias, mu, r, v_out, vel, imp_floor)
        if rho <= tol or last:
            velocity_from_impulses(jac, slot, w, v_star, r, v_out)
            rho = _residual_at(jac, slot, bias, mu, r, v_out, vel, imp_floor)
            if rho <= tol:
                return True, sweeps, rho
        if not rho < np.inf:
            return False, sweeps, rho
        if sweeps >= POLISH_FIRST and sweeps & (sweeps - 1) == 0 and not normal_only:
            saved = r.copy()
            if polish(jac, slot, w, bias, mu, r, v_out, tol, vel):
                velocity_from_impulses(jac, slot, w, v_star, r, v_out)
                rho_p = _residual_at(jac, slot, bias, mu, r, v_out, vel, imp_floor)
                if rho_p <= tol:
                    return True, sweeps, rho_p
                if not rho_p < rho:
                    r[:, :] = saved
                    velocity_from_impulses(jac, slot, w, v_star, r, v_out)
    return False, sweeps, rho


@njit(cache=True)
def index_previous(
    prev_key: np.ndarray, n_prev: int, n_bodies: int, start: np.ndarray, rows: np.ndarray
) -> None:
    """Index the previous step's contacts ``prev_key (C, 4)`` ``(body_a, body_b, static,
    place in pair)`` by ``body_a``: ``start (B + 1,)`` and ``rows (C,)`` (CSR)."""
    start[:] = 0
    for c in range(n_prev):
        start[prev_key[c, 0] + 1] += 1
    for i in range(n_bodies):
        start[i + 1] += start[i]
    fill = start[:n_bodies].copy()
    for c in range(n_prev):
        a = prev_key[c, 0]
        rows[fill[a]] = c
        fill[a] += 1


@njit(cache=True)
def find_previous(
    prev_key: np.ndarray, start: np.ndarray, rows: np.ndarray, key: np.ndarray
) -> int:
    """Row of the previous step's contact with identity ``key (4,)``, or -1 (a new contact).

    ``start, rows`` from :func:`index_previous`; only the contacts of ``body_a`` are read."""
    a = key[0]
    for u in range(start[a], start[a + 1]):
        c = rows[u]
        if prev_key[c, 1] == key[1] and prev_key[c, 2] == key[2] and prev_key[c, 3] == key[3]:
            return c
    return -1


class IslandMethod(TextEnum):
    """What answered an island's LCP (``Trajectory.lcp_methods``, per step the largest
    ``code`` over its islands)."""

    TRIVIAL = "trivial"
    """No LCP to solve: no contacts, or ``q >= 0`` made the impulses zero."""
    LEMKE = "lemke"
    """Lemke's method (``lcp.solve``'s ``auto`` attempts), certified."""
    NSGS = "nsgs"
    """Nonsmooth Gauss–Seidel with the exact Coulomb solve per contact (this module)."""

    @property
    def code(self) -> int:
        """0, 1, 2: the integer the compiled step records per step."""
        return _CODES[self]


_CODES = {IslandMethod.TRIVIAL: 0, IslandMethod.LEMKE: 1, IslandMethod.NSGS: 2}
#: ``IslandMethod`` of a code (``METHOD_OF_CODE[m.code] is m``).
METHOD_OF_CODE = tuple(_CODES)


@dataclass(frozen=True, eq=False, kw_only=True)
class NSGSResult(SolverResult):
    """An island solved by :func:`solve_nsgs`: ``impulses (K, m)`` ``(c_n, f_t)`` (in space
    ``(c_n, f_1, f_2)``), ``twists (nb, dof)`` ``v+``, ``iterations`` (sweeps), ``residual``
    (:func:`natural_residual`) and the ``tolerance`` it was held to; ``status`` ``SOLVED``
    or ``ITERATION_LIMIT``."""

    impulses: np.ndarray
    twists: np.ndarray
    iterations: int
    residual: float
    tolerance: float

    @property
    def status(self) -> LCPStatus:
        """``SOLVED`` when ``residual <= tolerance``, else ``ITERATION_LIMIT``."""
        return LCPStatus.SOLVED if self.residual <= self.tolerance else LCPStatus.ITERATION_LIMIT

    @property
    def method(self) -> IslandMethod:
        """:attr:`IslandMethod.NSGS`."""
        return IslandMethod.NSGS

    @property
    def message(self) -> str:
        """The sweeps and the residual against the tolerance, in words."""
        verb = "converged" if self.success else "did not reach the tolerance"
        return (
            f"NSGS {verb} after {self.iterations} sweeps (residual {self.residual:.3g}, "
            f"tolerance {self.tolerance:.3g})"
        )


def sparse_rows(
    contacts: ContactSet, poses: np.ndarray, slots: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The contacts' rows ``jac (K, 12)`` and island slots ``slot (K, 2)`` (``-1``: static).

    The same rows as :func:`~.stewart_trinkle.contact_rows` (columns of
    :func:`~contactmech.contact.planar_jacobian`, body ``b`` with ``-n``), kept per contact
    instead of in a ``(K, 3 b)`` matrix: the compiled step's ``_jacobians`` computes them.
    ``poses (B, 3)``; ``slots (B,)`` each body's place in the island (-1 if absent).

    >>> from contactmech.dynamics.detection import ContactSet
    >>> cs = ContactSet(np.array([0]), np.array([-1]), np.array([0]), np.array([[0.5, 0.0]]),
    ...                 np.array([[0.0, 1.0]]), np.zeros(1), np.ones(1), np.zeros(1))
    >>> jac, slot = sparse_rows(cs, np.array([[0.0, 0.1, 0.0]]), np.array([0]))
    >>> jac[0, :6].round(12).tolist(), slot.tolist()
    ([0.0, 1.0, 0.5, -1.0, 0.0, -0.1], [[0, -1]])
    """
    from contactmech.dynamics.step_kernels import _jacobians

    k = len(contacts)
    ci = np.zeros((k, 4), dtype=np.int64)
    ci[:, 0] = contacts.body_a
    ci[:, 1] = contacts.body_b
    cf = np.zeros((k, 7))
    cf[:, :2] = contacts.point
    cf[:, 2:4] = contacts.normal
    jac = np.zeros((k, 12))
    _jacobians(ci, cf, k, np.ascontiguousarray(poses, dtype=float), jac)
    slot = np.column_stack(
        [slots[contacts.body_a], np.where(contacts.body_b >= 0, slots[contacts.body_b], -1)]
    )
    return jac, slot.astype(np.int64)


def stewart_trinkle_variables(
    jac: np.ndarray, slot: np.ndarray, impulses: np.ndarray, twists: np.ndarray
) -> np.ndarray:
    """The LCP unknowns ``z (4K,)`` ``(c_n, beta_+/beta_- interleaved, lambda)`` of
    :func:`~.stewart_trinkle.lcp_matrices` for impulses ``(K, 2)`` and ``v+`` ``(nb, 3)``:
    ``beta_± = max(±f_t, 0)``, ``lambda = |u_t|`` (module docstring)."""
    k = len(impulses)
    z = np.zeros(4 * k)
    z[:k] = impulses[:, 0]
    z[k : 3 * k : 2] = np.maximum(impulses[:, 1], 0.0)
    z[k + 1 : 3 * k : 2] = np.maximum(-impulses[:, 1], 0.0)
    for c in range(k):
        z[3 * k + c] = abs(contact_velocity(jac, slot, c, twists)[1])
    return z


def solve_nsgs(
    jac: np.ndarray,
    slot: np.ndarray,
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    warm: np.ndarray | None = None,
    tolerance: float = 1e-9,
    max_sweeps: int = 1000,
) -> NSGSResult:
    """Solve one island by NSGS (:func:`nsgs_kernel`) from ``warm (K, m)`` (default zeros).

    In the plane ``jac (K, 12)``, ``slot (K, 2)`` from :func:`sparse_rows` and ``inv_mass,
    v_star (nb, 3)``; in space ``jac (K, 36)`` and ``inv_mass, v_star (nb, 6)``
    (:func:`~.spatial_cone.cone_rows`); ``bias, mu (K,)``. The number of rows per contact
    ``m = jac.shape[1] / (2 dof)``. Inputs are the step's checked arrays (no validation
    here).
    """
    k = jac.shape[0]
    m = jac.shape[1] // (2 * inv_mass.shape[1])
    r = np.zeros((k, m)) if warm is None else np.array(warm, dtype=float).reshape(k, m)
    v = np.empty_like(v_star, dtype=float)
    g = np.empty((k, m * (m + 1) // 2))
    _, sweeps, rho = nsgs_kernel(
        jac, slot, inv_mass, v_star, bias, mu, r, tolerance, max_sweeps, v, g, False
    )
    return NSGSResult(
        impulses=r, twists=v, iterations=int(sweeps), residual=float(rho), tolerance=tolerance
    )


@njit(cache=True)
def warm_impulses(
    keys: np.ndarray,
    prev_key: np.ndarray,
    prev_imp: np.ndarray,
    start: np.ndarray,
    rows: np.ndarray,
    r: np.ndarray,
) -> int:
    """``r (K, 2)``: the previous step's impulse of each contact ``keys (K, 4)`` (identity as
    :func:`find_previous`), zero for new contacts; returns how many were found."""
    found = 0
    for c in range(keys.shape[0]):
        p = find_previous(prev_key, start, rows, keys[c])
        if p >= 0:
            r[c, 0] = prev_imp[p, 0]
            r[c, 1] = prev_imp[p, 1]
            found += 1
        else:
            r[c, 0] = 0.0
            r[c, 1] = 0.0
    return found


@njit(cache=True)
def correct_positions(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    v_new: np.ndarray,
    phi: np.ndarray,
    h: float,
    beta: float,
    tol: float,
    max_sweeps: int,
    dq: np.ndarray,
    slop: float = CONTACT_SLOP,
) -> tuple[bool, int, int]:
    """The position post-stabilisation of a large island without its dense matrix.

    The correction LCP of :func:`~.stabilization.stabilize_positions` over the contacts that
    penetrate deeper than the contact slop at the start of the step (``phi < -slop``, the
    scene's :func:`~.contact_law.contact_slop`), ``J_n W J_nᵀ p + beta min(phi + h J_n
    v+, 0) >= 0 ⊥ p >= 0``, solved by :func:`nsgs_kernel` without friction; ``dq = W J_nᵀ
    p`` ``(nb, 3)`` (zero when nothing needs correcting or on failure). Its residual is
    measured against ``h V`` at least, ``V`` the velocity scale of the island's LCP (from
    ``v_star (nb, 3)``): a correction is exact to ``tol`` of how far the bodies move in a
    step. Returns ``(solved, sweeps, m)`` with ``m`` the number of corrected contacts.

    The slop (1 nm at the default contact distance; Box2D's linear slop, Catto 2005,
    leaves such overlaps uncorrected too): an overlap within it is touching, as a gap within
    it is for the bias. A certified island leaves overlaps of ``~tol V h`` (1e-10 m in a pile
    at rest) at most contacts; correcting them cost the pile of 1,000 circles of
    ``benchmarks/bench_scale.py`` about 100 sweeps over ~2,500 rows a step, ten times its
    velocity step. The dense step's correction (:func:`~.island_kernels.post_stabilise`) is
    exact, leaves no such overlaps and corrects every penetration."""
    dq[:, :] = 0.0
    m = 0
    for c in range(phi.shape[0]):
        if phi[c] < -slop:
            m += 1
    if m == 0:
        return True, 0, 0
    scale = 0.0
    for c in range(phi.shape[0]):
        un, ut = contact_velocity(jac, slot, c, v_star)
        scale = max(scale, max(abs(un), abs(ut)))
    sub = np.empty((m, 12))
    sslot = np.empty((m, 2), dtype=np.int64)
    q = np.empty(m)
    phi_pen = np.empty(m)
    vn = np.empty(m)
    u = 0
    for c in range(phi.shape[0]):
        if phi[c] < -slop:
            sub[u] = jac[c]
            sslot[u] = slot[c]
            phi_pen[u] = phi[c]
            vn[u] = contact_velocity(jac, slot, c, v_new)[0]
            u += 1
    if not correction_rhs(phi_pen, vn, h, beta, q):
        return True, 0, m
    p = np.zeros((m, 2))
    zero = np.zeros_like(w)
    ok, sweeps, _ = nsgs_kernel(
        sub,
        sslot,
        w,
        zero,
        q,
        np.zeros(m),
        p,
        tol,
        max_sweeps,
        dq,
        np.empty((m, 3)),
        True,
        h * scale,
    )
    if not ok:
        dq[:, :] = 0.0
    return ok, sweeps, m
