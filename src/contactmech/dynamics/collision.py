"""Narrow-phase collision detection: signed distances, contact points and normals.

Every routine ``collide(a, b, margin)`` takes two placed shapes (world frame) and returns the
contacts whose signed distance ``phi`` is below ``margin`` as arrays ``points (k, 2)``,
``normals (k, 2)``, ``phi (k,)``:

* ``normal`` points from ``b`` into ``a`` (the direction in which the contact pushes ``a``;
  ``b`` is pushed along ``-normal``), the project's "normal into the body" convention;
* ``phi`` is the signed distance along the normal: ``> 0`` apart, ``< 0`` penetrating;
* ``point`` is the midpoint between the two surfaces along the normal.

Pairs (``BOX`` uses the polygon routines; static geometry is always ``b``):

=====================  ==========================================================
circle - circle        centre distance minus radii
circle - polygon       closest boundary point (outside) or least-penetrated face (inside)
polygon - polygon      separating-axis test; reference face = face of largest separation,
                       incident face of the other polygon clipped to the reference face's
                       side planes -> up to two points (a face contact gives two)
any - half-plane       circle: its lowest point; polygon: every vertex below the margin
=====================  ==========================================================

The separating-axis separation of two apart polygons is a lower bound of their distance
(exact for face-vertex configurations), which is conservative for speculative contacts.

>>> from contactmech.dynamics.bodies import Shape
>>> a = place(Shape.circle(1.0), np.array([0.0, 1.5, 0.0]))
>>> b = place(Shape.circle(0.5), np.zeros(3))
>>> points, normals, phi = collide(a, b, margin=0.1)
>>> points.tolist(), normals.tolist(), phi.tolist()
([[0.0, 0.5]], [[0.0, 1.0]], [0.0])
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from contactmech.dynamics.bodies import Shape, ShapeType, StaticGeometry
from contactmech.errors import InputError
from contactmech.spatial import rot2

__all__ = [
    "NARROW_PHASE",
    "PLACE",
    "Placed",
    "collide",
    "place",
    "place_static",
]

Contacts = tuple[np.ndarray, np.ndarray, np.ndarray]

#: Relative preference for the second polygon's face as reference face (avoids flip-flopping
#: between two nearly equal separations, which would make resting contacts jitter).
_REFERENCE_BIAS = 1e-9


@dataclass(frozen=True, eq=False)
class Placed:
    """A shape placed in the world. ``type`` is CIRCLE, POLYGON (boxes too) or HALFPLANE.

    ``center`` ``(2,)`` (circle/polygon centroid, or a point of a half-plane's boundary);
    ``vertices``/``normals`` ``(N, 2)`` for polygons; ``normals[0]`` is a half-plane's normal.
    """

    type: ShapeType
    center: np.ndarray
    radius: float
    vertices: np.ndarray
    normals: np.ndarray


def _place_circle(shape: Shape, pose: np.ndarray) -> Placed:
    empty = np.zeros((0, 2))
    return Placed(ShapeType.CIRCLE, np.asarray(pose[:2], dtype=float), shape.radius, empty, empty)


def _place_polygon(shape: Shape, pose: np.ndarray) -> Placed:
    center = np.asarray(pose[:2], dtype=float)
    rot = rot2(float(pose[2]))
    return Placed(
        ShapeType.POLYGON,
        center,
        shape.radius,
        shape.vertices @ rot.T + center,
        shape.normals @ rot.T,
    )


Place = Callable[[Shape, np.ndarray], Placed]

#: How each body shape type is put into the world; the placed type keys :data:`NARROW_PHASE`
#: (a box is placed as a polygon). A new shape type adds one row here and its collide rows.
PLACE: dict[ShapeType, Place] = {
    ShapeType.CIRCLE: _place_circle,
    ShapeType.BOX: _place_polygon,
    ShapeType.POLYGON: _place_polygon,
}


def place(shape: Shape, pose: np.ndarray) -> Placed:
    """World geometry of a body ``shape`` at ``pose`` ``(x, y, theta)`` (via :data:`PLACE`)."""
    try:
        placer = PLACE[shape.type]
    except KeyError:
        raise InputError("shape", shape.type.value, "cannot be a body's shape") from None
    return placer(shape, pose)


def place_static(geometry: StaticGeometry) -> Placed:
    """World geometry of a static half-plane or polygon."""
    if geometry.type is ShapeType.HALFPLANE:
        return Placed(
            ShapeType.HALFPLANE, geometry.point, np.inf, np.zeros((0, 2)), geometry.normal[None, :]
        )
    assert geometry.shape is not None
    return place(geometry.shape, np.array([geometry.point[0], geometry.point[1], 0.0]))


def _pack(points: list[np.ndarray], normals: list[np.ndarray], phi: list[float]) -> Contacts:
    if not phi:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
    return np.array(points), np.array(normals), np.array(phi, dtype=float)


def circle_circle(a: Placed, b: Placed, margin: float) -> Contacts:
    """``phi = |c_a - c_b| - r_a - r_b``, normal along the centre line (``+y`` if coincident)."""
    d = a.center - b.center
    dist = float(np.hypot(d[0], d[1]))
    n = d / dist if dist > 0.0 else np.array([0.0, 1.0])
    phi = dist - a.radius - b.radius
    if phi >= margin:
        return _pack([], [], [])
    point = b.center + n * (b.radius + phi / 2.0)
    return _pack([point], [n], [phi])


def _point_polygon(c: np.ndarray, poly: Placed) -> tuple[float, np.ndarray]:
    """Signed distance of point ``c`` to a convex polygon and the outward unit direction."""
    v, n = poly.vertices, poly.normals
    s = ((c - v) * n).sum(axis=1)
    i = int(np.argmax(s))
    if s[i] <= 0.0:  # inside: the least-penetrated face
        return float(s[i]), n[i]
    e = np.roll(v, -1, axis=0) - v
    t = np.clip(((c - v) * e).sum(axis=1) / (e * e).sum(axis=1), 0.0, 1.0)
    closest = v + t[:, None] * e
    d = c - closest
    dist = np.hypot(d[:, 0], d[:, 1])
    j = int(np.argmin(dist))
    if dist[j] == 0.0:  # on the boundary (rounding put it a hair outside a face)
        return 0.0, n[i]
    return float(dist[j]), d[j] / dist[j]


def circle_polygon(a: Placed, b: Placed, margin: float) -> Contacts:
    """Circle ``a`` against convex polygon ``b``: ``phi = dist(c_a, b) - r_a``."""
    dist, n = _point_polygon(a.center, b)
    phi = dist - a.radius
    if phi >= margin:
        return _pack([], [], [])
    point = a.center - n * (a.radius + phi / 2.0)
    return _pack([point], [n], [phi])


def polygon_circle(a: Placed, b: Placed, margin: float) -> Contacts:
    """Polygon ``a`` against circle ``b`` (the circle-polygon routine with the normal flipped)."""
    points, normals, phi = circle_polygon(b, a, margin)
    return points, -normals + 0.0, phi


def _max_separation(p: Placed, q: Placed) -> tuple[float, int]:
    """Largest separation of ``q`` from the face lines of ``p``, and that face's index."""
    sep = ((q.vertices[None, :, :] - p.vertices[:, None, :]) * p.normals[:, None, :]).sum(2)
    worst = sep.min(axis=1)
    i = int(np.argmax(worst))
    return float(worst[i]), i


def polygon_polygon(a: Placed, b: Placed, margin: float) -> Contacts:
    """Convex polygons by the separating-axis test and reference-face clipping."""
    sep_a, face_a = _max_separation(a, b)
    sep_b, face_b = _max_separation(b, a)
    if max(sep_a, sep_b) >= margin:
        return _pack([], [], [])
    scale = max(a.radius, b.radius)
    if sep_b >= sep_a - _REFERENCE_BIAS * scale:
        ref, inc, face, sign = b, a, face_b, 1.0
    else:
        ref, inc, face, sign = a, b, face_a, -1.0
    n_ref = ref.normals[face]
    r1 = ref.vertices[face]
    r2 = ref.vertices[(face + 1) % len(ref.vertices)]
    j = int(np.argmin(inc.normals @ n_ref))  # the incident face is the most anti-parallel
    incident = np.array([inc.vertices[j], inc.vertices[(j + 1) % len(inc.vertices)]])
    tangent = (r2 - r1) / np.linalg.norm(r2 - r1)
    half = _clip(incident, -tangent, -float(tangent @ r1))
    seg = None if half is None else _clip(half, tangent, float(tangent @ r2))
    if seg is None:
        return _pack([], [], [])
    points, normals, phis = [], [], []
    for x in seg:
        s = float(n_ref @ (x - r1))
        if s < margin:
            points.append(x - n_ref * (s / 2.0))
            normals.append(sign * n_ref + 0.0)
            phis.append(s)
    return _pack(points, normals, phis)


def _clip(seg: np.ndarray, direction: np.ndarray, offset: float) -> np.ndarray | None:
    """Keep the part of segment ``seg`` ``(2, 2)`` where ``direction . x <= offset``."""
    d = seg @ direction - offset
    if d[0] > 0.0 and d[1] > 0.0:
        return None
    if d[0] <= 0.0 and d[1] <= 0.0:
        return seg
    x = seg[0] + (seg[1] - seg[0]) * (d[0] / (d[0] - d[1]))
    return np.array([seg[0], x]) if d[0] <= 0.0 else np.array([x, seg[1]])


def circle_halfplane(a: Placed, b: Placed, margin: float) -> Contacts:
    """``phi = (c - p) . n - r`` for the half-plane through ``p`` with normal ``n``."""
    n = b.normals[0]
    s = float((a.center - b.center) @ n)
    phi = s - a.radius
    if phi >= margin:
        return _pack([], [], [])
    return _pack([a.center - n * ((a.radius + s) / 2.0)], [n], [phi])


def polygon_halfplane(a: Placed, b: Placed, margin: float) -> Contacts:
    """One contact per polygon vertex with ``(v - p) . n`` below the margin."""
    n = b.normals[0]
    s = (a.vertices - b.center) @ n
    below = s < margin
    points = a.vertices[below] - np.outer(s[below] / 2.0, n)
    return points, np.tile(n, (int(below.sum()), 1)), s[below]


Collide = Callable[[Placed, Placed, float], Contacts]

#: Narrow-phase dispatch on the placed types ``(a.type, b.type)`` (boxes are placed as
#: polygons; the second shape may be static).
NARROW_PHASE: dict[tuple[ShapeType, ShapeType], Collide] = {
    (ShapeType.CIRCLE, ShapeType.CIRCLE): circle_circle,
    (ShapeType.CIRCLE, ShapeType.POLYGON): circle_polygon,
    (ShapeType.POLYGON, ShapeType.CIRCLE): polygon_circle,
    (ShapeType.POLYGON, ShapeType.POLYGON): polygon_polygon,
    (ShapeType.CIRCLE, ShapeType.HALFPLANE): circle_halfplane,
    (ShapeType.POLYGON, ShapeType.HALFPLANE): polygon_halfplane,
}


def collide(a: Placed, b: Placed, margin: float) -> Contacts:
    """Contacts of ``a`` against ``b`` with ``phi < margin`` (normals into ``a``)."""
    return NARROW_PHASE[(a.type, b.type)](a, b, margin)
