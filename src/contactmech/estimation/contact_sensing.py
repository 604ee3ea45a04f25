"""Intrinsic contact sensing: the contact point from a fingertip's force/torque reading.

Bicchi, Salisbury & Brock (1993), "Contact sensing from force measurements", IJRR 12(3). A
six-axis sensor measures the force ``f`` the fingertip receives and its moment ``m`` about
the sensor origin, both in the sensor frame. A contact at ``r`` on the fingertip surface
``S(r) = 0`` transmits

    m = r × f + t n,        n = ∇S(r) / |∇S(r)|   (outward normal)

with ``t = 0`` for a hard (point-with-friction) contact and ``t`` the torsional moment for a
soft one. Hard contact: ``r`` is on the line of action ``r₀ + λ f``, ``r₀ = f × m / |f|²``;
the contact is the line's *entry* point into the fingertip (the force pushes the surface in,
``f · n < 0``). Soft contact on a quadric ``(r - c)ᵀ A (r - c) = 1``: with ``p = r - c``,
``m_c = m - c × f`` and ``t n = k A p``, the equation is linear in ``p`` for fixed ``k``,
``(k A - [f]×) p = m_c``; ``p(k) = adj(B) m_c / det B`` and ``pᵀ A p = 1`` is the degree-6
polynomial ``det(B)² = (adj(B) m_c)ᵀ A (adj(B) m_c)`` in ``k``, with
``det B = k³ det A + k fᵀ A f`` (Bicchi et al. §3 solve the same system for ellipsoids). Among
its real roots the compressive one (``f · n < 0``) with the smallest torsion is the contact.
On a plane, ``t = (f · m) / (f · n)`` and the hard construction applies to ``m - t n``.

The answer is re-checked: ``residual = |m - r × f - t n| / (|f| size)``. With noisy readings
the line of action may miss the surface; the point is then the surface point nearest to the
line (radial projection for a quadric) and the residual says how inconsistent the reading
was, to be compared with ``tolerance`` (set it to the sensor's relative noise).

>>> from contactmech.estimation.surfaces import Sphere
>>> tip = Sphere([0.0, 0.0, 0.0], 0.01)
>>> r, f = np.array([0.0, 0.006, 0.008]), np.array([0.0, -1.0, -2.0])
>>> est = contact_from_wrench(f, np.cross(r, f), tip)
>>> est.point.round(12).tolist(), est.normal.round(12).tolist(), est.status.value
([0.0, 0.006, 0.008], [-0.0, -0.6, -0.8], 'solved')
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.polynomial import polynomial as P

from contactmech.errors import InputError
from contactmech.estimation.status import EstimateStatus
from contactmech.estimation.surfaces import Ellipsoid, Plane, Surface
from contactmech.result import SolverResult
from contactmech.spatial import skew
from contactmech.validation import finite_float, vector

__all__ = ["ContactEstimate", "SensingMethod", "contact_from_wrench"]


class SensingMethod(enum.Enum):
    """Contact model of the reading: a hard point contact or a soft one (with torsion)."""

    HARD = "hard"
    SOFT = "soft"


@dataclass(frozen=True, kw_only=True)
class ContactEstimate(SolverResult):
    """A contact sensed from a wrench, in the sensor frame.

    ``point`` ``(3,)`` on the surface; ``normal`` ``(3,)`` the unit normal pointing *into* the
    fingertip (the direction the contact pushes it, the library's convention); ``force``
    ``(3,)`` the contact force on the fingertip; ``torsion`` the moment about ``normal``
    (N·m, 0 for a hard contact); ``normal_force`` ``f · normal`` (N, > 0 when compressive).
    ``residual``: ``|m - r × f - t n| / (|f| size)``; ``tolerance``: the accepted residual.
    """

    point: np.ndarray
    normal: np.ndarray
    force: np.ndarray
    torsion: float
    normal_force: float
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: SensingMethod


def _adjugate(b: np.ndarray) -> np.ndarray:
    """Adjugate of a 3 × 3 matrix (transposed cofactors), defined when ``b`` is singular."""
    c = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            minor = np.delete(np.delete(b, i, axis=0), j, axis=1)
            c[i, j] = (-1) ** (i + j) * (minor[0, 0] * minor[1, 1] - minor[0, 1] * minor[1, 0])
    return c.T


def _hard_quadric(f: np.ndarray, m_c: np.ndarray, tip: Ellipsoid) -> np.ndarray:
    """Entry point of the line of action into the quadric (about its centre), ``(3,)``."""
    a_mat = tip.shape_matrix
    u = f / np.linalg.norm(f)
    r0 = np.cross(f, m_c) / (f @ f)
    a, b, c0 = u @ a_mat @ u, u @ a_mat @ r0, r0 @ a_mat @ r0 - 1.0
    disc = b * b - a * c0
    if disc >= 0:
        lam = (-b - np.sqrt(disc)) / a  # first crossing along f: where f pushes the tip in
        return np.asarray(r0 + lam * u)
    closest = r0 - (b / a) * u  # the line misses: nearest point (in the A metric), projected
    return np.asarray(tip.project(closest + tip.center) - tip.center)


def _soft_quadric(f: np.ndarray, m_c: np.ndarray, tip: Ellipsoid) -> np.ndarray | None:
    """The compressive, least-torsion root of the degree-6 polynomial (module docstring)."""
    a_mat = tip.shape_matrix
    c_mat = -skew(f)
    adj_a = _adjugate(a_mat)
    x_lin = _adjugate(a_mat + c_mat) - adj_a - np.outer(f, f)  # adj(kA + C) = k²adj A + kX + ffᵀ
    n2, n1, n0 = adj_a @ m_c, x_lin @ m_c, f * (f @ m_c)
    det = np.array([0.0, f @ a_mat @ f, 0.0, np.linalg.det(a_mat)])
    quad = np.zeros(5)
    for i, ni in enumerate((n0, n1, n2)):
        for j, nj in enumerate((n0, n1, n2)):
            quad[i + j] += ni @ a_mat @ nj
    poly = P.polysub(P.polymul(det, det), quad)
    best, best_t = None, np.inf
    for k in P.polyroots(poly):
        if abs(k.imag) > 1e-7 * max(1.0, abs(k.real)):
            continue
        kr = float(k.real)
        d = P.polyval(kr, det)
        if abs(d) <= 1e-14 * max(1.0, float(np.abs(det).max())) * max(1.0, abs(kr)) ** 3:
            continue
        p = (n0 + kr * n1 + kr * kr * n2) / d
        g = a_mat @ p
        if f @ g >= 0:  # tensile: the force would pull the surface out
            continue
        torsion = abs(kr) * float(np.linalg.norm(g))
        if torsion < best_t:
            best, best_t = p, torsion
    return best


def contact_from_wrench(
    force: Any,
    torque: Any,
    surface: Surface,
    *,
    soft: bool = False,
    tolerance: float = 1e-6,
    min_force: float = 1e-9,
) -> ContactEstimate:
    """Contact point, normal and force from a fingertip wrench (Bicchi et al. 1993).

    ``force`` ``(3,)`` (N) and ``torque`` ``(3,)`` (N·m, about the sensor origin) in the sensor
    frame; ``surface`` a :func:`~contactmech.estimation.surfaces.Sphere`,
    :class:`~contactmech.estimation.surfaces.Ellipsoid` or
    :class:`~contactmech.estimation.surfaces.Plane` in that frame; ``soft`` allows a torsional
    moment about the normal; ``tolerance`` the accepted residual (relative to ``|f| size``);
    forces below ``min_force`` (N) are no contact (``DEGENERATE``). A tensile force
    (pulling the surface) or a residual above ``tolerance`` is ``INCONSISTENT``.

    >>> from contactmech.estimation.surfaces import Plane
    >>> face = Plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    >>> f, r = np.array([0.3, 0.0, -1.0]), np.array([0.004, -0.002, 0.0])
    >>> est = contact_from_wrench(f, np.cross(r, f) + 0.001 * np.array([0, 0, 1.0]), face,
    ...                           soft=True)
    >>> est.point.round(12).tolist(), round(est.torsion, 12)
    ([0.004, -0.002, 0.0], -0.001)
    """
    f = vector(force, "force", 3)
    m = vector(torque, "torque", 3)
    tolerance = finite_float(tolerance, "tolerance", low=0.0)
    method = SensingMethod.SOFT if soft else SensingMethod.HARD
    if not isinstance(surface, Ellipsoid | Plane):
        raise InputError("surface", surface, "must be a Sphere, Ellipsoid or Plane")
    fn = float(np.linalg.norm(f))
    if not fn > min_force:
        return _estimate(
            np.full(3, np.nan), np.zeros(3), f, 0.0, EstimateStatus.DEGENERATE,
            f"no contact: |f| = {fn:.3g} N <= {min_force:g} N", np.nan, tolerance, method,
        )  # fmt: skip
    if isinstance(surface, Plane):
        n_out = surface.normal
        fdotn = float(f @ n_out)
        t_out = float(f @ m) / fdotn if soft and abs(fdotn) > 1e-12 * fn else 0.0
        m_eff = m - t_out * n_out
        r0 = np.cross(f, m_eff) / (f @ f)
        lam = float((surface.point - r0) @ n_out) / fdotn if abs(fdotn) > 1e-12 * fn else 0.0
        r = r0 + lam * f
        r = r - float((r - surface.point) @ n_out) * n_out
    else:
        m_c = m - np.cross(surface.center, f)
        soft_here = soft and abs(float(f @ m_c)) > 1e-12 * fn * max(
            float(np.linalg.norm(m_c)), fn * surface.size
        )
        p = _soft_quadric(f, m_c, surface) if soft_here else None
        if p is None:
            p = _hard_quadric(f, m_c, surface)
        r = surface.center + p
        n_out = surface.outward_normal(r)
        t_out = float((m - np.cross(r, f)) @ n_out) if soft else 0.0
    residual = float(np.linalg.norm(m - np.cross(r, f) - t_out * n_out)) / (fn * surface.size)
    normal = -n_out + 0.0
    normal_force = float(f @ normal)
    if normal_force <= 0:
        status, message = EstimateStatus.INCONSISTENT, "tensile force: it pulls the surface"
    elif residual > tolerance:
        status = EstimateStatus.INCONSISTENT
        message = f"the wrench misses the surface: residual {residual:.2e} > {tolerance:g}"
    else:
        status, message = EstimateStatus.SOLVED, f"{method.value} contact on the surface"
    return _estimate(r, normal, f, -t_out, status, message, residual, tolerance, method)


def _estimate(
    r: np.ndarray,
    normal: np.ndarray,
    f: np.ndarray,
    torsion: float,
    status: EstimateStatus,
    message: str,
    residual: float,
    tolerance: float,
    method: SensingMethod,
) -> ContactEstimate:
    return ContactEstimate(
        point=r,
        normal=normal,
        force=f.copy(),
        torsion=float(torsion),
        normal_force=float(f @ normal),
        status=status,
        message=message,
        iterations=0,
        residual=residual,
        tolerance=tolerance,
        method=method,
    )
