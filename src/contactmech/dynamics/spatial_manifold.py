"""A shape placed in space and the reduction of a contact patch to a manifold of at most
four points (the rows every narrow phase of :mod:`.spatial_collision` returns).

A row is ``(point (3,), normal (3,), phi)``: the contact point, the unit normal into the
first body of the pair and the signed distance along it (``< 0`` penetrating).
"""

from __future__ import annotations

import numpy as np

from contactmech.dynamics.spatial_bodies import SpatialShape

__all__ = ["Placed3", "Rows", "clip_polygon", "dedupe_rows", "reduce_manifold"]

Rows = list[tuple[np.ndarray, np.ndarray, float]]

_BOX_CORNERS = np.array(
    [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
)


class Placed3:
    """A shape at a pose: ``center (3,)``, rotation ``R (3, 3)`` (body to world), ``shape``."""

    __slots__ = ("R", "center", "shape")

    def __init__(self, shape: SpatialShape, center: np.ndarray, R: np.ndarray) -> None:
        self.shape, self.center, self.R = shape, center, R

    def axis(self) -> np.ndarray:
        """The body ``z`` axis in the world (capsules and cylinders)."""
        return self.R[:, 2]

    def pieces(self) -> list[Placed3]:
        """The convex pieces placed in the world: a compound's parts, else the shape."""
        if not self.shape.parts:
            return [self]
        return [
            Placed3(p.shape, self.center + self.R @ p.position, self.R @ p.rotation)
            for p in self.shape.parts
        ]

    def corners(self) -> np.ndarray:
        """Box vertices ``(8, 3)`` in the world."""
        return self.center + (_BOX_CORNERS * (0.5 * self.shape.size)) @ self.R.T


def reduce_manifold(rows: Rows) -> Rows:
    """At most four rows of one contact patch: the deepest, the farthest from it, then the
    point that makes the largest triangle with them and the one that enlarges its hull the
    most (area, in the plane normal to the first row's normal), so the support is kept.

    >>> rows = [(np.array([x, y, 0.0]), np.array([0, 0, 1.0]), -0.001 * (x + y))
    ...         for x in (0.0, 0.5, 1.0) for y in (0.0, 0.5, 1.0)]
    >>> sorted((float(p[0]), float(p[1])) for p, _, _ in reduce_manifold(rows))
    [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]
    """
    if len(rows) <= 4:
        return rows
    pts = np.array([r[0] for r in rows])
    phi = np.array([r[2] for r in rows])
    size = float(np.ptp(pts, axis=0).max())
    # each choice takes the first candidate within rounding of the best (ties resolve by
    # order, the same in every frame)
    chosen = [int(np.flatnonzero(phi <= phi.min() + 1e-12 * max(size, 1e-300))[0])]
    dist = np.linalg.norm(pts - pts[chosen[0]], axis=1)
    chosen.append(int(np.flatnonzero(dist >= dist.max() * (1 - 1e-9))[0]))
    xy = _in_plane(pts, rows[chosen[0]][1])
    a, b = xy[chosen[0]], xy[chosen[1]]
    area = 0.5 * np.abs(_cross2(b - a, xy - a))
    for _ in range(2):
        area[chosen] = -1.0
        if area.max() <= 1e-300:
            break
        chosen.append(int(np.flatnonzero(area >= area.max() * (1 - 1e-9))[0]))
        if len(chosen) == 3:  # the hull of the triangle and each candidate d
            c = xy[chosen[2]]
            tri = 0.5 * abs(float(_cross2(b - a, c - a)))
            quads = [_shoelace([a, b, c, xy]), _shoelace([a, b, xy, c]), _shoelace([a, xy, b, c])]
            area = np.maximum(tri, np.max(np.abs(quads), axis=0))
            area[area <= tri * (1 + 1e-9)] = 0.0  # inside the triangle: no gain
    return [rows[i] for i in chosen]


def _in_plane(points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Coordinates ``(m, 2)`` of ``points (m, 3)`` in the plane of ``normal``."""
    u = np.cross(normal, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 0.5:
        u = np.cross(normal, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    return np.column_stack([points @ u, points @ np.cross(normal, u)])


def _cross2(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    return p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]


def _shoelace(corners: list[np.ndarray]) -> np.ndarray:
    """Signed area of the polygon with the given corners (each ``(2,)`` or ``(m, 2)``)."""
    total = np.zeros(())
    for k in range(len(corners)):
        total = total + _cross2(corners[k], corners[(k + 1) % len(corners)])
    return 0.5 * total


def dedupe_rows(rows: Rows) -> Rows:
    """Drop rows whose point repeats an earlier one (to rounding). Applied after
    :func:`reduce_manifold`, which never keeps two coincident points of a larger patch."""
    out: Rows = []
    for r in rows:
        if all(np.abs(r[0] - s[0]).max() > 1e-12 * (1.0 + np.abs(r[0]).max()) for s in out):
            out.append(r)
    return out


def clip_polygon(poly: list[np.ndarray], n: np.ndarray, offset: float) -> list[np.ndarray]:
    """Sutherland–Hodgman: the part of a polygon (or a segment, two points) with
    ``n . x <= offset``.

    >>> square = [np.array(p, dtype=float) for p in ([0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0])]
    >>> [p[:2].tolist() for p in clip_polygon(square, np.array([1.0, 0, 0]), 0.5)]
    [[0.0, 0.0], [0.5, 0.0], [0.5, 1.0], [0.0, 1.0]]
    """
    m = len(poly)
    d = (np.asarray(poly) @ n - offset).tolist()
    if max(d) <= 0:
        return poly
    if min(d) > 0:
        return []
    out: list[np.ndarray] = []
    for i in range(m if m > 2 else 1):
        j = (i + 1) % m
        dp, dq = d[i], d[j]
        if dp <= 0:
            out.append(poly[i])
        if (dp < 0 < dq) or (dq < 0 < dp):
            out.append(poly[i] + (poly[j] - poly[i]) * (dp / (dp - dq)))
    if m == 2 and d[1] <= 0:
        out.append(poly[1])
    return out
