"""Support regions of a planar slider and their pressure-weighted moments (notes §2.3.2).

A support region is where the slider touches the table: a simple polygon (convex or not) or a
disk with uniform pressure, or a finite set of support points with given weights (the pressure
"per point"). Every moment here is *normalised* by the total support (area or weight sum), so
that a quantity ``E[g] = (1/A) ∫ g(x) dA`` (or ``Σ w_i g(x_i)`` with ``Σ w_i = 1``) multiplied
by ``μ f_n`` gives the frictional load of the support.

The polar moments of polygons and disks are in :mod:`~contactmech.pushing.moments`.

>>> box = box_support(0.09, 0.09)
>>> round(box.mean_distance() / 0.09, 10)
0.3825978582
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from contactmech.errors import InputError
from contactmech.pushing.moments import (
    disk_polar_moments,
    gauss_legendre,
    gauss_table,
    polygon_polar_moments,
)
from contactmech.spatial import cross2, perp
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import finite_array, positive_float

__all__ = [
    "SupportKind",
    "SupportRegion",
    "binary_unit",
    "boundary_projection",
    "box_support",
    "c_disk",
    "c_rectangle",
    "c_regular_polygon",
    "disk_polar_moments",
    "disk_support",
    "far_field_quadrature",
    "point_support",
    "polygon_area_centroid",
    "polygon_polar_moments",
    "polygon_projection_kernel",
    "polygon_support",
]


class SupportKind(enum.Enum):
    """Geometry of a support region."""

    POLYGON = "polygon"
    DISK = "disk"
    POINTS = "points"


# --------------------------------------------------------------------------- kernels


def binary_unit(length: float) -> float:
    """The power of two in ``(length, 2 length]`` (1 for a zero or non-finite length).

    Lengths are divided by it before moments are formed: the division is exact in binary
    floating point, so the moments of ordinary regions are bit-for-bit those of the
    unscaled formulas, while ``L³`` of a region ``1e140`` m across no longer overflows.

    >>> binary_unit(0.09), binary_unit(1.0), binary_unit(0.0)
    (0.125, 2.0, 1.0)
    """
    if not (length > 0.0 and math.isfinite(length)):
        return 1.0
    return math.ldexp(1.0, math.frexp(length)[1])


def polygon_area_centroid(vertices: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed area and centroid of a simple polygon, vertices ``(N, 2)`` (shoelace formula).

    Evaluated in units of :func:`binary_unit` of the largest coordinate (scale-safe).

    >>> a, c = polygon_area_centroid(np.array([[0.0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> a, c
    (2.0, array([1. , 0.5]))
    """
    raw = np.asarray(vertices, dtype=float)
    unit = binary_unit(float(np.abs(raw).max()))
    p = raw / unit
    q = np.roll(p, -1, axis=0)
    cr = cross2(p, q)
    area = 0.5 * float(cr.sum())
    centroid = ((p + q) * cr[:, None]).sum(axis=0) / (6.0 * area)
    return area * unit * unit, centroid * unit


#: Gauss–Legendre order per direction of the far-field rule (machine precision for poles
#: at least :data:`FAR_POLE` sizes from the centroid; checked in the tests).
FAR_FIELD_ORDER = 12
#: Pole distance from the centroid, in region sizes, beyond which the far-field rule is used.
FAR_POLE = DEFAULT_TOLERANCES.push_far_pole


def far_field_quadrature(region: SupportRegion) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature ``E[g] ≈ Σ w_k g(x_k)`` for functions smooth on the region's disk of size.

    The closed-form polar moments lose digits when the pole is far away (their terms grow
    like the pole distance and cancel); there the integrand ``v̂(x)`` is analytic over the
    whole support and a tensor Gauss rule converges geometrically. Polygon: signed fan of
    triangles ``(centroid, a_i, a_{i+1})`` (every triangle lies in the convex hull), each
    mapped from the unit square by ``x = c + s (a - c) + s t (b - a)`` (Jacobian
    ``2 A_i s``); disk: Gauss–Legendre in the radius times a trapezoid rule in the angle;
    points: the points themselves. Returns nodes ``(M, 2)`` and weights ``(M,)`` summing
    to one (signed for non-convex polygons).

    >>> nodes, w = far_field_quadrature(box_support(2.0, 2.0))
    >>> round(float(w @ (nodes[:, 0] ** 2)), 14)  # E[x²] of the square [-1, 1]²
    0.33333333333333
    """
    x, w = gauss_legendre(FAR_FIELD_ORDER)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    if region.kind is SupportKind.POINTS:
        return region.vertices, region.weights
    if region.kind is SupportKind.DISK:
        m = 4 * FAR_FIELD_ORDER
        ang = 2.0 * math.pi * np.arange(m) / m
        rad = region.radius * x
        nodes = region.vertices[0] + (
            rad[:, None, None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)[None, :, :]
        )
        weights = np.repeat(w * x, m) * 2.0 / m  # ∫ r dr dθ / (π R²) with r = R x
        return nodes.reshape(-1, 2), weights
    c = region.centroid
    a = region.vertices
    b = np.roll(a, -1, axis=0)
    s, t = (g.ravel() for g in np.meshgrid(x, x, indexing="ij"))
    ws = np.outer(w, w).ravel() * s
    twice_area = cross2(a - c, b - c)
    nodes = (
        c + s[None, :, None] * (a - c)[:, None, :] + (s * t)[None, :, None] * (b - a)[:, None, :]
    )
    weights = (twice_area[:, None] * ws[None, :]).ravel()
    return nodes.reshape(-1, 2), weights / weights.sum()


# ---------------------------------------------------------------------- closed forms


def c_disk(radius: float) -> float:
    """``c = ∫|x| dA / A = 2R/3`` of a uniform disk about its centre.

    >>> c_disk(0.03)
    0.02
    """
    return 2.0 * radius / 3.0


def c_rectangle(a: float, b: float) -> float:
    """``c`` of a uniform ``a x b`` rectangle about its centre (closed form).

    ``c = √(a²+b²)/6 + (a³ asinh(b/a) + b³ asinh(a/b)) / (12 a b)``; for a square
    ``c = a (√2 + ln(1+√2)) / 6``.

    >>> round(c_rectangle(1.0, 1.0), 10)
    0.3825978582
    """
    return math.hypot(a, b) / 6.0 + (a**3 * math.asinh(b / a) + b**3 * math.asinh(a / b)) / (
        12.0 * a * b
    )


def c_regular_polygon(n: int, circumradius: float) -> float:
    """``c`` of a uniform regular ``n``-gon about its centre (closed form).

    Split into ``2n`` right triangles with legs ``d = R cos(π/n)`` (apothem) and
    ``s = R sin(π/n)``: ``∫ r dA = 2n (d/6)(s R + d² asinh(s/d))`` and ``A = n d s``.

    >>> round(c_regular_polygon(4, math.sqrt(0.5)), 10)  # the unit square
    0.3825978582
    """
    d = circumradius * math.cos(math.pi / n)
    s = circumradius * math.sin(math.pi / n)
    integral = 2 * n * d / 6.0 * (s * circumradius + d * d * math.asinh(s / d))
    return integral / (n * d * s)


# ---------------------------------------------------------------------- the region


@dataclass(frozen=True, eq=False)
class SupportRegion:
    """A support region with its (normalised) pressure distribution.

    Build one with :func:`polygon_support`, :func:`box_support`, :func:`disk_support` or
    :func:`point_support`. ``vertices``: polygon vertices ``(N, 2)`` counter-clockwise, or the
    support points ``(N, 2)``, or the disk centre ``(1, 2)``; ``weights``: ``(N,)`` summing to
    one for points (empty otherwise); ``radius``: disk radius (0 otherwise). Derived:
    ``area``, ``centroid``, ``size`` (largest distance from the centroid) and ``unit``
    (:func:`binary_unit` of the largest distance from the origin, the length the moments
    are computed in).
    """

    kind: SupportKind
    vertices: np.ndarray
    weights: np.ndarray
    radius: float = 0.0
    area: float = field(init=False)
    centroid: np.ndarray = field(init=False)
    size: float = field(init=False)
    unit: float = field(init=False)

    def __post_init__(self) -> None:
        # derived geometry, computed once: area (m², 0 for points), pressure-weighted
        # centroid (the centre of friction), and size = largest distance from it (m)
        if self.kind is SupportKind.POLYGON:
            area, centroid = polygon_area_centroid(self.vertices)
            size = float(np.max(np.hypot(*(self.vertices - centroid).T)))
        elif self.kind is SupportKind.DISK:
            area, centroid, size = math.pi * self.radius**2, self.vertices[0].copy(), self.radius
        else:
            area, centroid = 0.0, self.weights @ self.vertices
            size = float(np.max(np.hypot(*(self.vertices - centroid).T)))
        centroid.setflags(write=False)
        reach = float(np.abs(self.vertices).max()) + self.radius
        object.__setattr__(self, "area", float(area))
        object.__setattr__(self, "centroid", centroid)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "unit", binary_unit(reach))

    def shifted(self, offset: np.ndarray) -> SupportRegion:
        """The same region translated by ``offset`` ``(2,)``."""
        return SupportRegion(
            self.kind, self.vertices + np.asarray(offset, float), self.weights, self.radius
        )

    def polar_moments(self, pole: np.ndarray) -> tuple[np.ndarray, float]:
        """Normalised ``(E[r̂], E[r])`` about ``pole``, ``r = x - pole`` (``r̂ = 0`` at r = 0).

        Regions: the closed forms in lengths of ``unit`` (``E[r̂]`` is dimensionless,
        ``E[r] = unit E'[r']``), so nothing of order ``L³`` is formed.
        """
        if self.kind is SupportKind.POINTS:
            rel = self.vertices - np.asarray(pole, dtype=float)
            dist = np.hypot(rel[:, 0], rel[:, 1])
            unit = np.zeros_like(rel)
            hit = dist > 1e-15 * max(self.size, 1e-300)
            unit[hit] = rel[hit] / dist[hit, None]
            return self.weights @ unit + 0.0, float(self.weights @ dist)
        pole_u = np.asarray(pole, dtype=float) / self.unit
        if self.kind is SupportKind.POLYGON:
            m, r = polygon_polar_moments(self.vertices / self.unit, pole_u, ccw=True)
        else:
            m, r = disk_polar_moments(self.vertices[0] / self.unit, self.radius / self.unit, pole_u)
        area = self.area / (self.unit * self.unit)
        return m / area, self.unit * (r / area)

    def mean_distance(self, about: Any = None) -> float:
        """``E|x - about|`` (about the centroid by default): ``c`` of Lynch et al. (1992)."""
        pole = self.centroid if about is None else np.asarray(about, dtype=float)
        return self.polar_moments(pole)[1]

    @functools.cached_property
    def quadrature(self) -> tuple[np.ndarray, np.ndarray]:
        """Far-field rule ``(nodes (M, 2), weights (M,))`` of :func:`far_field_quadrature`."""
        return far_field_quadrature(self)

    @functools.cached_property
    def kernel_geometry(self) -> tuple[Any, ...]:
        """The region as plain numbers and arrays for the compiled kernels (computed once).

        ``(kind code 0/1/2 = polygon/disk/points, vertices (N, 2) / unit, weights (N,),
        radius / unit, far-field nodes (M, 2), node weights (M,), |centroid|, size,
        area / unit², unit, gauss_nodes, gauss_weights)``: the closed-form moments run in
        lengths of :attr:`unit` (as in :meth:`polar_moments`); the Gauss table
        (:func:`~contactmech.pushing.moments.gauss_table`) only for disks, a ``(1, 1)``
        placeholder otherwise. Points regions are summed over the nodes (their own points).
        """
        nodes, weights = self.quadrature
        table = gauss_table() if self.kind is SupportKind.DISK else (np.zeros((1, 1)),) * 2
        code = {SupportKind.POLYGON: 0, SupportKind.DISK: 1, SupportKind.POINTS: 2}[self.kind]
        unit = self.unit
        return (
            code,
            np.array(self.vertices, dtype=float) / unit,
            np.array(self.weights, dtype=float),
            float(self.radius) / unit,
            np.array(nodes, dtype=float),
            np.array(weights, dtype=float),
            float(math.hypot(*self.centroid)),
            float(self.size),
            float(self.area) / (unit * unit),
            unit,
            *table,
        )


def _points(value: Any, name: str, minimum: int) -> np.ndarray:
    arr = finite_array(value, name, shape=(None, 2))
    if arr.shape[0] < minimum:
        raise InputError(name, value, f"must be an (N, 2) array with N >= {minimum}")
    return arr


def _is_convex_ccw(p: np.ndarray) -> bool:
    """Counter-clockwise polygon that turns left at every vertex exactly once around."""
    edge = np.roll(p, -1, axis=0) - p
    turn = cross2(edge, np.roll(edge, -1, axis=0))
    if np.any(turn < 0):
        return False
    heading = np.arctan2(edge[:, 1], edge[:, 0])
    step = np.mod(np.diff(np.append(heading, heading[0])), 2 * math.pi)
    return bool(abs(step.sum() - 2 * math.pi) < 1e-9)


def _segments_cross(p: np.ndarray) -> bool:
    """True when two non-adjacent edges of the closed polygon ``p`` ``(N, 2)`` cross properly.

    Convex counter-clockwise polygons are simple (O(N) check); otherwise every edge is tested
    against all later ones, one vectorised row at a time (O(N²) work, O(N) memory), by the
    signs of the orientation tests (products of ``L²`` terms would overflow for huge ``L``).
    """
    if _is_convex_ccw(p):
        return False
    n = len(p)
    a, b = p, np.roll(p, -1, axis=0)
    for i in range(n - 2):
        j = np.arange(i + 2, n if i > 0 else n - 1)  # skip the two edges adjacent to i
        if not len(j):
            continue
        c, d = a[j], b[j]
        d1, d2 = cross2(b[i] - a[i], c - a[i]), cross2(b[i] - a[i], d - a[i])
        d3, d4 = cross2(d - c, a[i] - c), cross2(d - c, b[i] - c)
        if np.any((np.sign(d1) * np.sign(d2) < 0) & (np.sign(d3) * np.sign(d4) < 0)):
            return True
    return False


def _drop_straight_vertices(p: np.ndarray) -> np.ndarray:
    """``p`` ``(N, 2)`` without repeated vertices and without 180° vertices."""
    size = float(np.abs(p - p.mean(axis=0)).max())
    p = p[np.hypot(*(p - np.roll(p, 1, axis=0)).T) > 1e-12 * size]
    incoming = p - np.roll(p, 1, axis=0)
    outgoing = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(*incoming.T) * np.hypot(*outgoing.T)
    straight = (np.abs(cross2(incoming, outgoing)) <= 1e-12 * lengths) & (
        np.einsum("ij,ij->i", incoming, outgoing) > 0
    )
    return p[~straight] if np.count_nonzero(~straight) >= 3 else p


#: Smallest area of a polygon, as a fraction of the square of its extent (the largest
#: coordinate distance from its mean vertex), accepted by :func:`polygon_support`. Thinner
#: polygons are slivers whose closed-form moments would lose every digit.
SLIVER = 1e-12


def polygon_support(vertices: Any) -> SupportRegion:
    """Uniform-pressure simple polygon (convex or not), vertices ``(N, 2)``, N >= 3.

    Clockwise input is reordered counter-clockwise; repeated vertices and vertices in the
    middle of a straight edge are dropped (they are not corners); self-intersecting,
    zero-area and sliver polygons (area at most :data:`SLIVER` times the extent squared, in
    any unit of length) are rejected.

    >>> polygon_support([[0, 0], [0, 1], [1, 0]]).vertices.tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    p = _points(vertices, "vertices", 3)
    # area in units of the polygon's own extent about its mean vertex: scale-free
    rel = p - p.mean(axis=0)
    extent = float(np.abs(rel).max())
    rel = rel / (extent if extent > 0 else 1.0)
    area = 0.5 * float(cross2(rel, np.roll(rel, -1, axis=0)).sum())
    if abs(area) <= SLIVER:
        reason = (
            "polygon has zero area"
            if area == 0
            else f"polygon is a sliver: its area is {abs(area):.3g} of its extent squared "
            f"(at most {SLIVER:g}: too thin for the moments to be computed)"
        )
        raise InputError("vertices", vertices, reason)
    if area < 0:
        p = p[::-1].copy()
    p = _drop_straight_vertices(p)
    if _segments_cross(p):
        raise InputError("vertices", vertices, "polygon edges intersect (not a simple polygon)")
    return SupportRegion(SupportKind.POLYGON, p, np.zeros(0))


def box_support(width: float, height: float) -> SupportRegion:
    """Uniform ``width x height`` rectangle centred at the origin (axes along x, y)."""
    try:
        width, height = positive_float(width, "size"), positive_float(height, "size")
    except InputError:
        raise InputError("size", [width, height], "must be two positive numbers") from None
    a, b = width / 2.0, height / 2.0
    try:
        return polygon_support([[-a, -b], [a, -b], [a, b], [-a, b]])
    except InputError as exc:  # only a sliver can fail: say so about the box's own field
        raise InputError("size", [width, height], exc.reason) from None


def disk_support(radius: float, center: Any = (0.0, 0.0)) -> SupportRegion:
    """Uniform disk of ``radius`` about ``center`` ``(2,)``."""
    radius = positive_float(radius, "radius")
    c = _points([center], "center", 1)
    return SupportRegion(SupportKind.DISK, c, np.zeros(0), radius)


def point_support(points: Any, weights: Any = None) -> SupportRegion:
    """Support points ``(N, 2)`` with pressure weights ``(N,)`` (equal by default; normalised).

    >>> point_support([[0, 0], [1, 0]], [1, 3]).weights
    array([0.25, 0.75])
    """
    p = _points(points, "points", 1)
    if weights is None:
        w = np.full(len(p), 1.0 / len(p))
    else:
        w = np.asarray(weights, dtype=float)
        if w.shape != (len(p),) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise InputError("weights", weights, f"must be {len(p)} finite numbers >= 0, not all 0")
        w = w / w.sum()
    return SupportRegion(SupportKind.POINTS, p, w)


def boundary_projection(region: SupportRegion, point: Any) -> tuple[np.ndarray, np.ndarray, float]:
    """Closest boundary point, inward normal there and signed distance (< 0 inside).

    For a polygon the normal is that of the closest edge (at a vertex: the first closest
    edge, counter-clockwise order); for a disk it points to the centre. Points regions have
    no boundary (:class:`InputError`). Shapes: ``point`` ``(2,)`` → ``((2,), (2,), float)``.

    >>> q, n, d = boundary_projection(box_support(2.0, 2.0), [-1.5, 0.5])
    >>> q, n, d
    (array([-1. ,  0.5]), array([1., 0.]), 0.5)
    """
    x = np.asarray(point, dtype=float)
    if region.kind is SupportKind.DISK:
        c = region.vertices[0]
        rel = x - c
        dist = float(np.hypot(*rel))
        u = rel / dist if dist > 0 else np.array([1.0, 0.0])
        return c + region.radius * u, -u, dist - region.radius
    if region.kind is not SupportKind.POLYGON:
        raise InputError("shape", region.kind.value, "a points support has no boundary")
    a = region.vertices
    b = np.roll(a, -1, axis=0)
    e = b - a
    lam = np.clip(np.einsum("ij,ij->i", x - a, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
    closest = a + lam[:, None] * e
    dist = np.hypot(*(x - closest).T)
    i = int(np.argmin(dist))
    inward = perp(e[i]) / float(np.hypot(*e[i]))
    # crossing-number test for the sign
    y0, y1 = a[:, 1], b[:, 1]
    straddle = (y0 > x[1]) != (y1 > x[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (x[1] - y0) * e[:, 0] / np.where(straddle, e[:, 1], 1.0)
    inside = int(np.count_nonzero(straddle & (xs > x[0]))) % 2 == 1
    return closest[i] + 0.0, inward + 0.0, -float(dist[i]) if inside else float(dist[i])


@njit(cache=True)
def polygon_projection_kernel(
    vertices: np.ndarray, x: float, y: float
) -> tuple[float, float, float, float, float]:
    """Compiled :func:`boundary_projection` for a counter-clockwise polygon ``(N, 2)``.

    Returns ``(q_x, q_y, n_x, n_y, signed distance)``; same closest edge (the first in
    counter-clockwise order on ties) and the same crossing-number sign test.
    """
    n = vertices.shape[0]
    best, bi, qx, qy = math.inf, 0, 0.0, 0.0
    crossings = 0
    for i in range(n):
        ax, ay = vertices[i, 0], vertices[i, 1]
        j = (i + 1) % n
        ex, ey = vertices[j, 0] - ax, vertices[j, 1] - ay
        lam = min(max(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        cx, cy = ax + lam * ex, ay + lam * ey
        dist = math.hypot(x - cx, y - cy)
        if dist < best:
            best, bi, qx, qy = dist, i, cx, cy
        if (ay > y) != (vertices[j, 1] > y) and ax + (y - ay) * ex / ey > x:
            crossings += 1
    j = (bi + 1) % n
    ex, ey = vertices[j, 0] - vertices[bi, 0], vertices[j, 1] - vertices[bi, 1]
    length = math.hypot(ex, ey)
    signed = -best if crossings % 2 == 1 else best
    return qx + 0.0, qy + 0.0, -ey / length + 0.0, ex / length + 0.0, signed


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
polygon_projection_compiled = polygon_projection_kernel
