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

    def corners(self) -> np.ndarray:
        """Box vertices ``(8, 3)`` in the world."""
        return self.center + (_BOX_CORNERS * (0.5 * self.shape.size)) @ self.R.T


def reduce_manifold(rows: Rows, keep: int = 4) -> Rows:
    """At most ``keep`` rows of one contact patch: the deepest, the farthest from it, then
    the points that enlarge the polygon the most (area), so the support is kept.

    >>> rows = [(np.array([x, y, 0.0]), np.array([0, 0, 1.0]), -0.001 * (x + y))
    ...         for x in (0.0, 0.5, 1.0) for y in (0.0, 0.5, 1.0)]
    >>> sorted((float(p[0]), float(p[1])) for p, _, _ in reduce_manifold(rows))
    [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]
    """
    if len(rows) <= keep:
        return rows
    pts = np.array([r[0] for r in rows])
    phi = np.array([r[2] for r in rows])
    size = float(np.ptp(pts, axis=0).max())
    # each choice takes the first candidate within rounding of the best (ties resolve by
    # order, the same in every frame)
    chosen = [int(np.flatnonzero(phi <= phi.min() + 1e-12 * max(size, 1e-300))[0])]
    dist = np.linalg.norm(pts - pts[chosen[0]], axis=1)
    chosen.append(int(np.flatnonzero(dist >= dist.max() * (1 - 1e-9))[0]))
    n = rows[chosen[0]][1]
    while len(chosen) < keep:
        best, gain = -1, 0.0
        for i in range(len(rows)):
            if i in chosen:
                continue
            area = _polygon_area(pts[[*chosen, i]], n)
            if area > gain * (1 + 1e-9) + 1e-300:
                best, gain = i, area
        if best < 0:
            break
        chosen.append(best)
    return [rows[i] for i in chosen]


def _polygon_area(points: np.ndarray, normal: np.ndarray) -> float:
    """Area of the convex hull of ``points (m, 3)`` projected on the plane of ``normal``."""
    u = np.cross(normal, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 0.5:
        u = np.cross(normal, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    p2 = np.column_stack([points @ u, points @ v])
    c = p2.mean(axis=0)
    order = np.argsort(np.arctan2(p2[:, 1] - c[1], p2[:, 0] - c[0]))
    q = p2[order]
    x, y = q[:, 0], q[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def dedupe_rows(rows: Rows) -> Rows:
    """Drop rows whose point repeats an earlier one (to rounding)."""
    out: Rows = []
    for r in rows:
        if all(np.abs(r[0] - s[0]).max() > 1e-12 * (1.0 + np.abs(r[0]).max()) for s in out):
            out.append(r)
    return out


def clip_polygon(poly: list[np.ndarray], n: np.ndarray, offset: float) -> list[np.ndarray]:
    """Sutherland–Hodgman: the part of a polygon (or a segment, two points) with
    ``n . x <= offset``."""
    out: list[np.ndarray] = []
    m = len(poly)
    for i, p in enumerate(poly):
        q = poly[(i + 1) % m]
        dp, dq = float(n @ p) - offset, float(n @ q) - offset
        if dp <= 0:
            out.append(p)
        if (dp < 0 < dq) or (dq < 0 < dp):
            out.append(p + (q - p) * (dp / (dp - dq)))
        if m == 2:
            break
    if m == 2 and len(out) == 1:
        q = poly[1]
        if float(n @ q) - offset <= 0:
            out.append(q)
    return out
