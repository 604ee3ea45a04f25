"""Polar moments ``(∫ r̂ dA, ∫ r dA)`` of polygons and disks about a pole (notes §2.3.2).

They are what the exact limit surface is made of (:mod:`~contactmech.pushing.exact_surface`).
Each closed form has a Python reference and, beside it, a compiled twin (numba, cached) that
the trajectory loop calls; the tests compare the two on every input shape.

Closed forms used (derived here; sources named in the tests):

* Triangle with a vertex at the pole ``x0`` and opposite edge on a line at distance ``d``,
  parametrised by the signed arc length ``s`` from the foot of the perpendicular. In polar
  coordinates about ``x0`` (``r_max = d / cos ψ``, ``tan ψ = s / d``)::

      ∫ r dA  = [ (d/6) (s √(d²+s²) + d² asinh(s/d)) ]_{s_A}^{s_B}
      ∫ r̂ dA  = [ (d/2) (d asinh(s/d) n̂ + √(d²+s²) ê) ]_{s_A}^{s_B}

  with ``n̂`` the unit vector from ``x0`` to the foot and ``ê`` the edge direction. Summing over
  the edges of a polygon, each triangle signed by the orientation of ``(A - x0, B - x0)``,
  gives the integral over any simple polygon about any pole, exactly (no kink problem: the
  pole is a vertex of every triangle).
* Disk about a pole at distance ``D`` from its centre: one-dimensional integrals over the
  polar angle about the pole, smooth after the substitutions in :func:`disk_polar_moments`,
  evaluated with a trapezoid (periodic, ``D < R``) or Gauss–Legendre (``D >= R``) rule whose
  order grows as the pole nears the rim.

>>> mx, my, r = polygon_polar_moments_kernel(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]), 0, 0)
>>> round(r, 12)
0.765195716
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from contactmech.spatial import cross2, perp
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = [
    "DISK_MAX_GAUSS",
    "DISK_MAX_NODES",
    "disk_polar_moments",
    "disk_polar_moments_kernel",
    "gauss_legendre",
    "gauss_table",
    "polygon_polar_moments",
    "polygon_polar_moments_kernel",
]

#: Rule order cap of the disk quadrature (poles within ~1e-9 R of the rim are put on it).
DISK_MAX_NODES = 400_000
#: Gauss–Legendre order cap of the disk quadrature for poles outside the disk.
DISK_MAX_GAUSS = 1024
#: Relative distance below which a polygon edge's line passes through the pole (the triangle
#: has no area) and a pole counts as the disk's centre.
_DEGENERATE = 1e-14


def polygon_polar_moments(
    vertices: np.ndarray, pole: np.ndarray, ccw: bool = False
) -> tuple[np.ndarray, float]:
    """Exact ``(∫ r̂ dA, ∫ r dA)`` over a simple polygon about ``pole`` (r = x - pole).

    ``vertices``: ``(N, 2)`` in either orientation (the result is for the enclosed region);
    ``pole``: ``(2,)``; ``ccw=True`` skips the orientation check (vertices known to be
    counter-clockwise). Returns ``((2,), float)``, not normalised. Equations in the module
    docstring (signed triangle fan about the pole).

    >>> m, r = polygon_polar_moments(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]), np.zeros(2))
    >>> round(r, 12)  # ∫ over the unit square of |x| about a corner = (√2 + asinh 1)/3
    0.765195716
    """
    p = np.asarray(vertices, dtype=float) - np.asarray(pole, dtype=float)
    q = np.roll(p, -1, axis=0)
    orient = np.sign(cross2(p, q))
    edge = q - p
    length = np.hypot(edge[:, 0], edge[:, 1])
    ok = length > 0
    e = np.zeros_like(edge)
    e[ok] = edge[ok] / length[ok, None]
    s_a = np.einsum("ij,ij->i", p, e)
    s_b = np.einsum("ij,ij->i", q, e)
    foot = p - s_a[:, None] * e
    d = np.hypot(foot[:, 0], foot[:, 1])
    scale = max(float(np.abs(p).max()), 1e-300)
    live = ok & (d > _DEGENERATE * scale) & (orient != 0)
    m_rhat = np.zeros(2)
    m_r = 0.0
    if np.any(live):
        dl, ul, fl, el = d[live], foot[live], e[live], orient[live]

        def prim(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            root = np.sqrt(dl * dl + s * s)
            ash = np.arcsinh(s / dl)
            pr = dl / 6.0 * (s * root + dl * dl * ash)
            pv = 0.5 * dl[:, None] * (ul * ash[:, None] + root[:, None] * fl)
            return pr, pv

        r_b, v_b = prim(s_b[live])
        r_a, v_a = prim(s_a[live])
        m_r = float((el * (r_b - r_a)).sum())
        m_rhat = ((v_b - v_a) * el[:, None]).sum(axis=0)
    signed_area = 0.5 * float(cross2(p, q).sum())
    sign = 1.0 if ccw or signed_area > 0 else -1.0
    return sign * m_rhat + 0.0, sign * m_r


@njit(cache=True)
def polygon_polar_moments_kernel(
    vertices: np.ndarray, pole_x: float, pole_y: float
) -> tuple[float, float, float]:
    """Compiled :func:`polygon_polar_moments`, counter-clockwise ``vertices`` ``(N, 2)``.

    Returns ``(∫ r̂_x dA, ∫ r̂_y dA, ∫ r dA)`` (scalars: no array crosses into Python).
    """
    n = vertices.shape[0]
    scale = 1e-300
    for i in range(n):
        scale = max(scale, abs(vertices[i, 0] - pole_x), abs(vertices[i, 1] - pole_y))
    mx = 0.0
    my = 0.0
    mr = 0.0
    for i in range(n):
        j = (i + 1) % n
        px, py = vertices[i, 0] - pole_x, vertices[i, 1] - pole_y
        qx, qy = vertices[j, 0] - pole_x, vertices[j, 1] - pole_y
        cr = px * qy - py * qx
        ex, ey = qx - px, qy - py
        length = math.hypot(ex, ey)
        if length == 0.0 or cr == 0.0:
            continue
        ex, ey = ex / length, ey / length
        s_a = px * ex + py * ey
        s_b = qx * ex + qy * ey
        ux, uy = px - s_a * ex, py - s_a * ey
        d = math.hypot(ux, uy)
        if not d > _DEGENERATE * scale:
            continue
        sign = 1.0 if cr > 0 else -1.0
        root_a, root_b = math.sqrt(d * d + s_a * s_a), math.sqrt(d * d + s_b * s_b)
        ash_a, ash_b = math.asinh(s_a / d), math.asinh(s_b / d)
        mr += sign * d / 6.0 * ((s_b * root_b + d * d * ash_b) - (s_a * root_a + d * d * ash_a))
        mx += sign * 0.5 * d * (ux * (ash_b - ash_a) + (root_b - root_a) * ex)
        my += sign * 0.5 * d * (uy * (ash_b - ash_a) + (root_b - root_a) * ey)
    return mx + 0.0, my + 0.0, mr


@functools.lru_cache(maxsize=32)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Read-only Gauss–Legendre nodes and weights ``(n,)`` on ``[-1, 1]``."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def _disk_gauss_order(ratio: float, rim: float) -> int:
    gap = math.acosh(ratio) if ratio > 1.0 + rim else math.inf
    n = 64 if gap > 1.0 else 32 * (2 + math.ceil(2.0 / math.sqrt(gap)) // 32)
    return int(min(n, DISK_MAX_GAUSS))


def disk_polar_moments(
    center: np.ndarray, radius: float, pole: np.ndarray, rim: float | None = None
) -> tuple[np.ndarray, float]:
    """``(∫ r̂ dA, ∫ r dA)`` over a disk about ``pole`` (not normalised).

    With ``D = |center - pole|``, ``ê`` towards the centre and ``ψ`` the angle from ``ê``:

    * ``D < R``: ``r`` runs from 0 to ``r₂ = D cos ψ + √(R² - D² sin²ψ)``;
      ``∫ r̂ dA = ∫ r̂ r₂²/2 dψ``, ``∫ r dA = ∫ r₂³/3 dψ`` over a period (trapezoid rule,
      exponentially convergent; nodes ``~ 36 / acosh(R/D)``).
    * ``D >= R``: with ``sin ψ = (R/D) sin u`` and ``h = R cos u``:
      ``∫ r̂ dA = ∫ r̂ 2R² cos²u du`` and
      ``∫ r dA = ∫ (2R² cos²u / 3)(3 D cos ψ + h² / (D cos ψ)) du`` on ``[-π/2, π/2]``
      (Gauss–Legendre).

    ``rim``: relative distance to the rim below which the pole is put on it (default
    ``Tolerances.push_disk_rim``). ``center``, ``pole``: ``(2,)``.

    >>> m, r = disk_polar_moments(np.zeros(2), 1.0, np.zeros(2))
    >>> round(r / math.pi, 12)  # 2πR³/3
    0.666666666667
    """
    rim = DEFAULT_TOLERANCES.push_disk_rim if rim is None else rim
    c = np.asarray(center, dtype=float)
    x0 = np.asarray(pole, dtype=float)
    big_r = float(radius)
    delta = c - x0
    dist = float(np.hypot(delta[0], delta[1]))
    if dist <= 0.1 * _DEGENERATE * big_r:
        return np.zeros(2), 2.0 * math.pi * big_r**3 / 3.0
    e = delta / dist
    f = perp(e)
    ratio = dist / big_r
    if ratio < 1.0 - rim:
        n = int(min(DISK_MAX_NODES, 16 + math.ceil(36.0 / math.acosh(1.0 / ratio))))
        psi = np.linspace(-math.pi, math.pi, n, endpoint=False)
        r2 = dist * np.cos(psi) + np.sqrt(big_r**2 - (dist * np.sin(psi)) ** 2)
        wq = 2.0 * math.pi / n
        a_e = float((np.cos(psi) * r2**2).sum()) * wq / 2.0
        a_f = float((np.sin(psi) * r2**2).sum()) * wq / 2.0
        m_r = float((r2**3).sum()) * wq / 3.0
        return a_e * e + a_f * f + 0.0, m_r
    dist = max(dist, big_r)
    ratio = dist / big_r
    nodes, weights = gauss_legendre(_disk_gauss_order(ratio, rim))
    u = nodes * (math.pi / 2.0)
    wg = weights * (math.pi / 2.0)
    sin_psi = np.sin(u) / ratio
    cos_psi = np.sqrt(np.maximum(1.0 - sin_psi**2, 0.0))
    cos_u = np.cos(u)
    weight = 2.0 * big_r**2 * cos_u**2
    a_e = float((wg * weight * cos_psi).sum())
    a_f = float((wg * weight * sin_psi).sum())
    h = big_r * cos_u
    a_cos = dist * cos_psi
    safe = np.where(a_cos > 0, a_cos, 1.0)
    m_r = float((wg * weight / 3.0 * (3.0 * a_cos + np.where(a_cos > 0, h * h / safe, 0.0))).sum())
    return a_e * e + a_f * f + 0.0, m_r


@njit(cache=True)
def _gauss_legendre_kernel(x: np.ndarray, w: np.ndarray) -> None:
    """Gauss–Legendre rule of order ``n = len(x)`` into ``x``, ``w``: Newton's method on ``P_n``.

    ``P_n`` and ``P_n'`` by the three-term recurrence; ``w_i = 2 / ((1 - x_i²) P_n'(x_i)²)``.
    """
    n = x.shape[0]
    for i in range((n + 1) // 2):
        z = math.cos(math.pi * (i + 0.75) / (n + 0.5))
        dp = 1.0
        for _ in range(100):
            p0, p1 = 1.0, z
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * z * p1 - (k - 1) * p0) / k
            dp = n * (z * p1 - p0) / (z * z - 1.0)
            dz = p1 / dp
            z -= dz
            if abs(dz) <= 1e-16:
                break
        x[i], x[n - 1 - i] = -z, z
        w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp)


@functools.cache
def gauss_table() -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre rules of orders ``64, 96, ..., 1024`` padded into ``(31, 1024)`` arrays."""
    orders = range(64, DISK_MAX_GAUSS + 1, 32)
    nodes = np.zeros((len(orders), DISK_MAX_GAUSS))
    weights = np.zeros_like(nodes)
    for k, n in enumerate(orders):
        x, w = np.zeros(n), np.zeros(n)
        _gauss_legendre_kernel(x, w)
        nodes[k, :n], weights[k, :n] = x, w
    return nodes, weights


@njit(cache=True)
def disk_polar_moments_kernel(
    cx: float,
    cy: float,
    radius: float,
    pole_x: float,
    pole_y: float,
    rim: float,
    gauss_nodes: np.ndarray,
    gauss_weights: np.ndarray,
) -> tuple[float, float, float]:
    """Compiled :func:`disk_polar_moments`; ``gauss_nodes/weights`` from :func:`gauss_table`.

    Returns ``(∫ r̂_x dA, ∫ r̂_y dA, ∫ r dA)``.
    """
    dx, dy = cx - pole_x, cy - pole_y
    dist = math.hypot(dx, dy)
    if dist <= 0.1 * _DEGENERATE * radius:
        return 0.0, 0.0, 2.0 * math.pi * radius**3 / 3.0
    ex, ey = dx / dist, dy / dist
    ratio = dist / radius
    a_e = 0.0
    a_f = 0.0
    m_r = 0.0
    if ratio < 1.0 - rim:
        n = int(min(DISK_MAX_NODES, 16 + math.ceil(36.0 / math.acosh(1.0 / ratio))))
        wq = 2.0 * math.pi / n
        for k in range(n):
            psi = -math.pi + 2.0 * math.pi * k / n
            s = dist * math.sin(psi)
            r2 = dist * math.cos(psi) + math.sqrt(radius * radius - s * s)
            a_e += math.cos(psi) * r2 * r2
            a_f += math.sin(psi) * r2 * r2
            m_r += r2 * r2 * r2
        a_e *= wq / 2.0
        a_f *= wq / 2.0
        m_r *= wq / 3.0
    else:
        dist = max(dist, radius)
        ratio = dist / radius
        gap = math.acosh(ratio) if ratio > 1.0 + rim else math.inf
        n = 64 if gap > 1.0 else 32 * (2 + math.ceil(2.0 / math.sqrt(gap)) // 32)
        n = min(n, DISK_MAX_GAUSS)
        row = (n - 64) // 32
        for k in range(n):
            u = gauss_nodes[row, k] * (math.pi / 2.0)
            wg = gauss_weights[row, k] * (math.pi / 2.0)
            sin_psi = math.sin(u) / ratio
            cos_psi = math.sqrt(max(1.0 - sin_psi * sin_psi, 0.0))
            cos_u = math.cos(u)
            weight = 2.0 * radius * radius * cos_u * cos_u
            a_e += wg * weight * cos_psi
            a_f += wg * weight * sin_psi
            h = radius * cos_u
            a_cos = dist * cos_psi
            m_r += wg * weight / 3.0 * (3.0 * a_cos + (h * h / a_cos if a_cos > 0 else 0.0))
    return a_e * ex - a_f * ey + 0.0, a_e * ey + a_f * ex + 0.0, m_r


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
polygon_polar_moments_compiled = polygon_polar_moments_kernel
disk_polar_moments_compiled = disk_polar_moments_kernel
