"""The narrow phase, written once: numba kernels for every pair of placed shapes.

These kernels are the only implementation of the narrow-phase formulas of
:mod:`.collision` (its module docstring states them). The reference detection
(:func:`~.collision.collide`, through :data:`~.collision.NARROW_PHASE`) calls each pair kernel
from Python; the compiled detection (:mod:`.detection_kernels`) calls them through
:func:`narrow_phase_kernel`. A fix to a signed distance, a contact point or a normal is one
edit here. (The readable numpy version of the same routines is kept in the tests only, as the
oracle these kernels are checked against: ``tests/dynamics/narrow_phase_oracle.py``.)

Every kernel has one signature, ``kernel(ca, ra, pa, cb, rb, pb, margin, out) -> count``:

* ``ca (2,)``, ``cb (2,)`` the centres (a half-plane: a point of its boundary), ``ra``,
  ``rb`` the bounding radii (the circle radius for circles);
* ``pa (Na, 4)``, ``pb (Nb, 4)`` placed polygon rows ``(v_x, v_y, n_x, n_y)``: world vertex
  and outward normal of the edge that starts there (``(0, 4)`` for a circle; a half-plane is
  the single row ``(p_x, p_y, n_x, n_y)``);
* ``out (cap, 5)`` receives rows ``(p_x, p_y, n_x, n_y, phi)`` (``cap >= max(2, Na)``); the
  return value is how many were written.

:func:`place_rows_kernel` puts a polygon's body-frame rows into the world. The placed kinds
are the integer codes :data:`KIND_CIRCLE`, :data:`KIND_POLYGON`, :data:`KIND_HALFPLANE`
(:data:`KIND_OF` maps the :class:`~.bodies.ShapeType` of a placed shape to its code; boxes
are placed as polygons). Dimension: the kernels are planar; a 3-D narrow phase would be a
second kernel set with the same ``out`` convention (point, normal, ``phi``).

>>> out = np.empty((2, 5)); none = np.zeros((0, 4))
>>> circle_circle_kernel(np.array([0.0, 1.5]), 1.0, none, np.zeros(2), 0.5, none, 0.1, out)
1
>>> out[0].tolist()
[0.0, 0.5, 0.0, 1.0, 0.0]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.dynamics.bodies import ShapeType

__all__ = [
    "KIND_CIRCLE",
    "KIND_HALFPLANE",
    "KIND_OF",
    "KIND_POLYGON",
    "REFERENCE_BIAS",
    "circle_circle_kernel",
    "circle_halfplane_kernel",
    "circle_polygon_kernel",
    "narrow_phase_kernel",
    "place_rows_kernel",
    "polygon_circle_kernel",
    "polygon_halfplane_kernel",
    "polygon_polygon_kernel",
]

KIND_CIRCLE = 0
KIND_POLYGON = 1
KIND_HALFPLANE = 2

#: The kind code of each placed shape type (:attr:`~.collision.Placed.type`).
KIND_OF: dict[ShapeType, int] = {
    ShapeType.CIRCLE: KIND_CIRCLE,
    ShapeType.POLYGON: KIND_POLYGON,
    ShapeType.HALFPLANE: KIND_HALFPLANE,
}

REFERENCE_BIAS = 1e-9
"""Relative preference for the second polygon's face as reference face (avoids flip-flopping
between two nearly equal separations, which would make resting contacts jitter)."""


@njit(cache=True)
def place_rows_kernel(body: np.ndarray, x: float, y: float, theta: float, out: np.ndarray) -> None:
    """Place polygon rows: ``out (N, 4)`` gets ``R(theta) v + (x, y)`` and ``R(theta) n`` of
    the body-frame rows ``body (N, 4)`` ``(v_x, v_y, n_x, n_y)``."""
    c = math.cos(theta)
    s = math.sin(theta)
    for r in range(body.shape[0]):
        vx, vy, nx, ny = body[r, 0], body[r, 1], body[r, 2], body[r, 3]
        out[r, 0] = (vx * c + vy * -s) + x
        out[r, 1] = (vx * s + vy * c) + y
        out[r, 2] = nx * c + ny * -s
        out[r, 3] = nx * s + ny * c


@njit(cache=True)
def _put(out: np.ndarray, k: int, px: float, py: float, nx: float, ny: float, phi: float) -> int:
    """Write contact row ``k`` (``+ 0.0`` turns a ``-0.0`` normal entry into ``0.0``)."""
    out[k, 0] = px
    out[k, 1] = py
    out[k, 2] = nx + 0.0
    out[k, 3] = ny + 0.0
    out[k, 4] = phi
    return k + 1


@njit(cache=True)
def circle_circle_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """``phi = |c_a - c_b| - r_a - r_b``, normal along the centre line (``+y`` if coincident),
    point ``c_b + n (r_b + phi / 2)``."""
    dx, dy = ca[0] - cb[0], ca[1] - cb[1]
    dist = math.hypot(dx, dy)
    nx, ny = (dx / dist, dy / dist) if dist > 0.0 else (0.0, 1.0)
    phi = dist - ra - rb
    if not phi < margin:
        return 0
    h = rb + phi / 2.0
    return _put(out, 0, cb[0] + nx * h, cb[1] + ny * h, nx, ny, phi)


@njit(cache=True)
def _point_polygon(cx: float, cy: float, pv: np.ndarray) -> tuple[float, float, float]:
    """Signed distance of ``(cx, cy)`` to the convex polygon ``pv (N, 4)`` and the outward
    unit direction: inside, the least-penetrated face; outside, the closest boundary point."""
    m = pv.shape[0]
    best = -np.inf
    i = 0
    for r in range(m):
        s = (cx - pv[r, 0]) * pv[r, 2] + (cy - pv[r, 1]) * pv[r, 3]
        if s > best:
            best = s
            i = r
    if best <= 0.0:
        return best, pv[i, 2], pv[i, 3]
    dmin = np.inf
    dx_best = 0.0
    dy_best = 0.0
    for r in range(m):
        q = r + 1 if r + 1 < m else 0
        ex = pv[q, 0] - pv[r, 0]
        ey = pv[q, 1] - pv[r, 1]
        t = ((cx - pv[r, 0]) * ex + (cy - pv[r, 1]) * ey) / (ex * ex + ey * ey)
        t = min(max(t, 0.0), 1.0)
        dx = cx - (pv[r, 0] + t * ex)
        dy = cy - (pv[r, 1] + t * ey)
        dist = math.hypot(dx, dy)
        if dist < dmin:
            dmin = dist
            dx_best = dx
            dy_best = dy
    if dmin == 0.0:  # on the boundary (rounding put it a hair outside a face)
        return 0.0, pv[i, 2], pv[i, 3]
    return dmin, dx_best / dmin, dy_best / dmin


@njit(cache=True)
def circle_polygon_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """Circle ``a`` against convex polygon ``b``: ``phi = dist(c_a, b) - r_a``, point
    ``c_a - n (r_a + phi / 2)``."""
    dist, nx, ny = _point_polygon(ca[0], ca[1], pb)
    phi = dist - ra
    if not phi < margin:
        return 0
    h = ra + phi / 2.0
    return _put(out, 0, ca[0] - nx * h, ca[1] - ny * h, nx, ny, phi)


@njit(cache=True)
def polygon_circle_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """Polygon ``a`` against circle ``b``: :func:`circle_polygon_kernel` with the normal
    flipped."""
    k = circle_polygon_kernel(cb, rb, pb, ca, ra, pa, margin, out)
    for r in range(k):
        out[r, 2] = -out[r, 2] + 0.0
        out[r, 3] = -out[r, 3] + 0.0
    return k


@njit(cache=True)
def _max_separation(p: np.ndarray, q: np.ndarray) -> tuple[float, int]:
    """Largest separation of ``q``'s vertices from the face lines of ``p``, and that face."""
    best = -np.inf
    face = 0
    for i in range(p.shape[0]):
        worst = np.inf
        for j in range(q.shape[0]):
            s = (q[j, 0] - p[i, 0]) * p[i, 2] + (q[j, 1] - p[i, 1]) * p[i, 3]
            if s < worst:
                worst = s
        if worst > best:
            best = worst
            face = i
    return best, face


@njit(cache=True)
def _clip(
    x0: float, y0: float, x1: float, y1: float, tx: float, ty: float, off: float
) -> tuple[bool, float, float, float, float]:
    """Keep the part of the segment ``(x0, y0)-(x1, y1)`` where ``t . x <= off``; the flag is
    False when nothing is left."""
    d0 = (x0 * tx + y0 * ty) - off
    d1 = (x1 * tx + y1 * ty) - off
    if d0 > 0.0 and d1 > 0.0:
        return False, x0, y0, x1, y1
    if not (d0 <= 0.0 and d1 <= 0.0):
        f = d0 / (d0 - d1)
        xx, yy = x0 + (x1 - x0) * f, y0 + (y1 - y0) * f
        if d0 <= 0.0:
            x1, y1 = xx, yy
        else:
            x0, y0 = xx, yy
    return True, x0, y0, x1, y1


@njit(cache=True)
def polygon_polygon_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """Convex polygons by the separating-axis test and reference-face clipping: the face of
    largest separation is the reference face (``b``'s unless ``a``'s separates more by
    :data:`REFERENCE_BIAS` of the larger radius), the most anti-parallel face of the other
    polygon is clipped to its side planes, and each clipped end below the margin is a contact
    at the midpoint between the surfaces (up to two)."""
    sep_a, face_a = _max_separation(pa, pb)
    sep_b, face_b = _max_separation(pb, pa)
    if not max(sep_a, sep_b) < margin:
        return 0
    scale = max(ra, rb)
    if sep_b >= sep_a - REFERENCE_BIAS * scale:
        ref, inc, face, sign = pb, pa, face_b, 1.0
    else:
        ref, inc, face, sign = pa, pb, face_a, -1.0
    nx, ny = ref[face, 2], ref[face, 3]
    f2 = face + 1 if face + 1 < ref.shape[0] else 0
    r1x, r1y = ref[face, 0], ref[face, 1]
    r2x, r2y = ref[f2, 0], ref[f2, 1]
    j = 0
    low = np.inf
    for r in range(inc.shape[0]):
        d = inc[r, 2] * nx + inc[r, 3] * ny
        if d < low:
            low = d
            j = r
    j2 = j + 1 if j + 1 < inc.shape[0] else 0
    length = math.sqrt((r2x - r1x) * (r2x - r1x) + (r2y - r1y) * (r2y - r1y))
    tx, ty = (r2x - r1x) / length, (r2y - r1y) / length
    kept, x0, y0, x1, y1 = _clip(
        inc[j, 0], inc[j, 1], inc[j2, 0], inc[j2, 1], -tx, -ty, -(tx * r1x + ty * r1y)
    )
    if not kept:
        return 0
    kept, x0, y0, x1, y1 = _clip(x0, y0, x1, y1, tx, ty, tx * r2x + ty * r2y)
    if not kept:
        return 0
    k = 0
    for m in range(2):
        x = x0 if m == 0 else x1
        y = y0 if m == 0 else y1
        sd = nx * (x - r1x) + ny * (y - r1y)
        if sd < margin:
            h = sd / 2.0
            k = _put(out, k, x - nx * h, y - ny * h, sign * nx, sign * ny, sd)
    return k


@njit(cache=True)
def circle_halfplane_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """``phi = (c - p) . n - r`` for the half-plane through ``p`` with normal ``n``; the point
    is the midpoint between the circle's lowest point and the boundary."""
    nx, ny = pb[0, 2], pb[0, 3]
    sd = (ca[0] - cb[0]) * nx + (ca[1] - cb[1]) * ny
    phi = sd - ra
    if not phi < margin:
        return 0
    h = (ra + sd) / 2.0
    return _put(out, 0, ca[0] - nx * h, ca[1] - ny * h, nx, ny, phi)


@njit(cache=True)
def polygon_halfplane_kernel(
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """One contact per polygon vertex ``v`` with ``phi = (v - p) . n`` below the margin, at
    ``v - n phi / 2``."""
    nx, ny = pb[0, 2], pb[0, 3]
    k = 0
    for r in range(pa.shape[0]):
        sd = (pa[r, 0] - cb[0]) * nx + (pa[r, 1] - cb[1]) * ny
        if sd < margin:
            h = sd / 2.0
            k = _put(out, k, pa[r, 0] - h * nx, pa[r, 1] - h * ny, nx, ny, sd)
    return k


@njit(cache=True)
def narrow_phase_kernel(
    kind_a: int,
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    kind_b: int,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    margin: float,
    out: np.ndarray,
) -> int:
    """The pair kernel of ``(kind_a, kind_b)`` (the compiled form of
    :data:`~.collision.NARROW_PHASE`, tested equal to it); ``-1`` for a pair with no kernel."""
    if kind_a == KIND_CIRCLE:
        if kind_b == KIND_CIRCLE:
            return circle_circle_kernel(ca, ra, pa, cb, rb, pb, margin, out)
        if kind_b == KIND_POLYGON:
            return circle_polygon_kernel(ca, ra, pa, cb, rb, pb, margin, out)
        if kind_b == KIND_HALFPLANE:
            return circle_halfplane_kernel(ca, ra, pa, cb, rb, pb, margin, out)
    elif kind_a == KIND_POLYGON:
        if kind_b == KIND_CIRCLE:
            return polygon_circle_kernel(ca, ra, pa, cb, rb, pb, margin, out)
        if kind_b == KIND_POLYGON:
            return polygon_polygon_kernel(ca, ra, pa, cb, rb, pb, margin, out)
        if kind_b == KIND_HALFPLANE:
            return polygon_halfplane_kernel(ca, ra, pa, cb, rb, pb, margin, out)
    return -1
