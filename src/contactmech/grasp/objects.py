"""Objects to grasp (notes §2.2.4): planar polygons (convex or not) and disks.

Every object answers the three questions grasp synthesis asks of it, with numpy only:

- ``sample_boundary(count, rng)``: points uniform by arc length on the boundary and the
  contact normal there, pointing INTO the object (the convention of
  :class:`~contactmech.Contact`);
- ``first_exit(origins, directions)``: where a ray started on the boundary and pointing into
  the object first leaves it again, and the inward normal there. Taking the first crossing,
  not the farthest boundary point, is what makes a parallel-jaw sampler correct on thin walls;
- ``boundary_distance(points)``: the distance of points to the boundary (tests use it).

Polygon vertices are stored counter-clockwise (a clockwise list is reversed), so the outward
normal of the edge ``a -> b`` is ``(e_y, -e_x) / |e|`` and the contact normal its negative.

>>> box = box_object(2.0, 1.0)
>>> pts, nrm = box.sample_boundary(3, np.random.default_rng(0))
>>> bool(np.all(box.boundary_distance(pts) < 1e-12))
True
>>> hit, normal, ok = box.first_exit(np.array([[-1.0, 0.0]]), np.array([[1.0, 0.0]]))
>>> hit.tolist(), normal.tolist(), ok.tolist()
([[1.0, 0.0]], [[-1.0, 0.0]], [True])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import positive_float, vector

__all__ = [
    "DiskObject",
    "GraspObject",
    "PolygonObject",
    "box_object",
    "disk_object",
    "polygon_object",
]

#: Relative length (of the object's size) below which a ray parameter counts as zero and a
#: hit counts as a corner hit (where the normal is undefined).
GEOMETRY_TOLERANCE = 1e-9


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class PolygonObject:
    """A simple planar polygon: ``vertices`` ``(V, 2)``, counter-clockwise, no repeats."""

    vertices: np.ndarray
    name: str = "polygon"
    kind: str = field(default="polygon", init=False)

    def __post_init__(self) -> None:
        v = self.vertices
        v.setflags(write=False)

    @property
    def dim(self) -> int:
        return 2

    @property
    def edges(self) -> np.ndarray:
        """Edge vectors ``(V, 2)``: ``vertices[i + 1] - vertices[i]`` (cyclic)."""
        return np.roll(self.vertices, -1, axis=0) - self.vertices

    @property
    def edge_lengths(self) -> np.ndarray:
        return np.linalg.norm(self.edges, axis=1)

    @property
    def inward_normals(self) -> np.ndarray:
        """Unit contact normals ``(V, 2)`` of the edges, pointing into the polygon."""
        e = self.edges
        return np.stack([-e[:, 1], e[:, 0]], axis=1) / self.edge_lengths[:, None]

    @property
    def perimeter(self) -> float:
        return float(self.edge_lengths.sum())

    @property
    def size(self) -> float:
        """The largest vertex distance from the centroid (the object's length scale)."""
        return float(np.linalg.norm(self.vertices - self.centroid, axis=1).max())

    @property
    def area(self) -> float:
        v, w = self.vertices, np.roll(self.vertices, -1, axis=0)
        return float(0.5 * _cross(v, w).sum())

    @property
    def centroid(self) -> np.ndarray:
        """Area centroid ``(2,)`` (shoelace formula)."""
        v, w = self.vertices, np.roll(self.vertices, -1, axis=0)
        c = _cross(v, w)
        return ((v + w) * c[:, None]).sum(axis=0) / (6.0 * self.area)

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points uniform by length on the boundary and their inward normals,
        both ``(count, 2)``. Draws ``count`` uniforms from ``rng``."""
        lengths = self.edge_lengths
        cum = np.concatenate([[0.0], np.cumsum(lengths)])
        s = rng.uniform(0.0, cum[-1], count)
        i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, lengths.size - 1)
        frac = np.clip((s - cum[i]) / lengths[i], 0.0, 1.0)
        points = self.vertices[i] + frac[:, None] * self.edges[i]
        return points, self.inward_normals[i]

    def boundary_distance(self, points: Any) -> np.ndarray:
        """Distance ``(n,)`` of ``points`` ``(n, 2)`` to the nearest edge."""
        p = np.asarray(points, dtype=float)[:, None, :]
        a, e = self.vertices[None], self.edges[None]
        t = np.clip(((p - a) * e).sum(axis=2) / (e * e).sum(axis=2), 0.0, 1.0)
        d = np.linalg.norm(p - (a + t[..., None] * e), axis=2)
        return np.asarray(d.min(axis=1))

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """First boundary crossing of the rays ``origins + t directions``, ``t > 0``.

        ``origins``, ``directions``: ``(n, 2)``, the origins on the boundary and the
        directions pointing into the polygon. Returns the hit points ``(n, 2)``, the inward
        normals of the edges hit ``(n, 2)`` and ``ok`` ``(n,)``: False when the ray hits a
        corner (normal undefined) or nothing. The crossing ``o + t d = a + s e`` solves
        ``t = ((a - o) x e) / (d x e)``, ``s = ((a - o) x d) / (d x e)``, ``0 <= s <= 1``.
        """
        o = np.asarray(origins, dtype=float)[:, None, :]
        d = np.asarray(directions, dtype=float)[:, None, :]
        a, e = self.vertices[None], self.edges[None]
        denom = _cross(d, e)
        safe = np.where(np.abs(denom) > 1e-300, denom, 1.0)
        t = _cross(a - o, e) / safe
        s = _cross(a - o, d) / safe
        eps = GEOMETRY_TOLERANCE * self.size
        s_eps = GEOMETRY_TOLERANCE
        valid = (np.abs(denom) > 1e-300) & (s >= -s_eps) & (s <= 1 + s_eps) & (t > eps)
        t_hit = np.where(valid, t, np.inf)
        j = np.argmin(t_hit, axis=1)
        rows = np.arange(o.shape[0])
        best = t_hit[rows, j]
        ok = np.isfinite(best)
        s_best = s[rows, j]
        corner_len = np.minimum(s_best, 1 - s_best) * self.edge_lengths[j]
        ok &= corner_len > eps
        best = np.where(ok, best, 0.0)
        hits = o[:, 0, :] + best[:, None] * d[:, 0, :]
        return hits, self.inward_normals[j], ok

    def transformed(self, angle: float, translation: Any) -> PolygonObject:
        """The polygon rotated by ``angle`` (rad) about the origin, then translated."""
        r = _rotation(angle)
        shift = vector(translation, "translation", 2)
        return PolygonObject((self.vertices @ r.T) + shift, self.name)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "shape": "polygon", "vertices": self.vertices.tolist()}


@dataclass(frozen=True)
class DiskObject:
    """A disk of ``radius`` about ``center`` ``(2,)``."""

    center: np.ndarray
    radius: float
    name: str = "disk"
    kind: str = field(default="disk", init=False)

    @property
    def dim(self) -> int:
        return 2

    @property
    def centroid(self) -> np.ndarray:
        return self.center

    @property
    def size(self) -> float:
        return self.radius

    @property
    def perimeter(self) -> float:
        return 2.0 * math.pi * self.radius

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points uniform on the circle and inward normals ``(count, 2)``."""
        angle = rng.uniform(0.0, 2.0 * math.pi, count)
        out = np.stack([np.cos(angle), np.sin(angle)], axis=1)
        return self.center + self.radius * out, -out

    def boundary_distance(self, points: Any) -> np.ndarray:
        p = np.asarray(points, dtype=float)
        return np.asarray(np.abs(np.linalg.norm(p - self.center, axis=1) - self.radius))

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Second intersection of the chord: ``t = -2 (o - c) . d / |d|^2`` for ``o`` on
        the circle. Returns hits, inward normals and ``ok`` (False for tangent rays)."""
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        t = -2.0 * ((o - self.center) * d).sum(axis=1) / (d * d).sum(axis=1)
        ok = t > GEOMETRY_TOLERANCE * self.radius
        hits = o + np.where(ok, t, 0.0)[:, None] * d
        out = hits - self.center
        normals = -out / np.linalg.norm(out, axis=1, keepdims=True)
        return hits, normals, ok

    def transformed(self, angle: float, translation: Any) -> DiskObject:
        shift = vector(translation, "translation", 2)
        return DiskObject(_rotation(angle) @ self.center + shift, self.radius, self.name)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "shape": "disk",
            "center": self.center.tolist(),
            "radius": self.radius,
        }


GraspObject = PolygonObject | DiskObject


def _segments_cross(p: np.ndarray, r: np.ndarray, q: np.ndarray, s: np.ndarray) -> bool:
    """Do the closed segments ``p + t r`` and ``q + u s`` (``t, u`` in [0, 1]) meet?"""
    denom = float(_cross(r, s))
    if abs(denom) < 1e-300:
        return False  # parallel: simple-polygon inputs with collinear overlaps are refused by area
    t = float(_cross(q - p, s)) / denom
    u = float(_cross(q - p, r)) / denom
    return 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0


def polygon_object(vertices: Any, name: str = "polygon", where: str = "") -> PolygonObject:
    """A :class:`PolygonObject` from ``(V, 2)`` vertices in order (either orientation).

    Refuses fewer than 3 vertices, non-finite values, repeated consecutive vertices, zero
    area and self-intersecting outlines (:class:`InputError` naming ``vertices``).
    """
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise InputError("vertices", vertices, "must be at least 3 points [x, y]", where)
    if not np.isfinite(v).all():
        raise InputError("vertices", vertices, "must be finite", where)
    e = np.roll(v, -1, axis=0) - v
    scale = float(np.abs(v).max()) or 1.0
    if np.any(np.linalg.norm(e, axis=1) <= 1e-12 * scale):
        raise InputError("vertices", vertices, "has a repeated consecutive vertex", where)
    n = v.shape[0]
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # neighbours through the closing edge
            if _segments_cross(v[i], e[i], v[j], e[j]):
                raise InputError(
                    "vertices", vertices, f"edges {i} and {j} cross (not a simple polygon)", where
                )
    area = 0.5 * float(_cross(v, np.roll(v, -1, axis=0)).sum())
    if abs(area) <= 1e-12 * scale * scale:
        raise InputError("vertices", vertices, "encloses no area", where)
    if area < 0:
        v = v[::-1].copy()
    return PolygonObject(v, name)


def box_object(width: float, height: float, name: str = "box") -> PolygonObject:
    """The rectangle ``[-w/2, w/2] x [-h/2, h/2]``."""
    w = positive_float(width, "width") / 2
    h = positive_float(height, "height") / 2
    return PolygonObject(np.array([[-w, -h], [w, -h], [w, h], [-w, h]]), name)


def disk_object(radius: float, center: Any = (0.0, 0.0), name: str = "disk") -> DiskObject:
    """A :class:`DiskObject`; ``radius > 0``, ``center`` ``(2,)``."""
    c = vector(center, "center", 2)
    c.setflags(write=False)
    return DiskObject(c, positive_float(radius, "radius"), name)
