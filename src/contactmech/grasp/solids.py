"""Primitive solids to grasp (notes §2.2.4): box, sphere and cylinder, centred on the origin.

The 3-D counterparts of :mod:`contactmech.grasp.objects`, with the same three methods:
``sample_boundary`` (uniform by area, normals into the solid), ``first_exit`` (where a ray
started on the surface, pointing inwards, first leaves the solid; ``ok`` False on edges and
rims, where the normal is undefined) and ``boundary_distance``. The cylinder's axis is ``z``.

>>> box = box_solid([0.1, 0.06, 0.04])
>>> hit, normal, ok = box.first_exit(np.array([[-0.05, 0, 0]]), np.array([[1.0, 0, 0]]))
>>> hit.tolist(), normal.tolist(), ok.tolist()
([[0.05, 0.0, 0.0]], [[-1.0, 0.0, 0.0]], [True])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.grasp.objects import GEOMETRY_TOLERANCE
from contactmech.validation import positive_float, vector

__all__ = [
    "BoxSolid",
    "CylinderSolid",
    "Solid",
    "SphereSolid",
    "box_solid",
    "cylinder_solid",
    "sphere_solid",
]

_ZERO = np.zeros(3)
_ZERO.setflags(write=False)


@dataclass(frozen=True)
class BoxSolid:
    """The box ``|x_i| <= size_i / 2``; ``size`` ``(3,)``."""

    size: np.ndarray
    name: str = "box"
    kind: str = field(default="box", init=False)

    dim = 3

    @property
    def centroid(self) -> np.ndarray:
        return _ZERO

    @property
    def extent(self) -> float:
        """Half the diagonal (the solid's length scale)."""
        return float(np.linalg.norm(self.size) / 2)

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points uniform by area and inward normals, ``(count, 3)``."""
        h = self.size / 2
        areas = np.array(
            [self.size[1] * self.size[2], self.size[0] * self.size[2], self.size[0] * self.size[1]]
        )
        weights = np.repeat(areas, 2) / (2 * areas.sum())
        face = rng.choice(6, size=count, p=weights)
        u = rng.uniform(-1.0, 1.0, (count, 3)) * h
        axis, sign = face // 2, np.where(face % 2 == 0, 1.0, -1.0)
        rows = np.arange(count)
        u[rows, axis] = sign * h[axis]
        normals = np.zeros((count, 3))
        normals[rows, axis] = -sign
        return u, normals

    def boundary_distance(self, points: Any) -> np.ndarray:
        p = np.abs(np.asarray(points, dtype=float)) - self.size / 2
        outside = np.linalg.norm(np.maximum(p, 0.0), axis=1)
        return np.asarray(np.where(outside > 0, outside, -p.max(axis=1)))

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Slab method from inside: ``t_i = (sign(d_i) h_i - o_i) / d_i``, exit at ``min t_i``."""
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        h = self.size / 2
        moving = np.abs(d) > 1e-300
        t = np.where(moving, (np.sign(d) * h - o) / np.where(moving, d, 1.0), np.inf)
        eps = GEOMETRY_TOLERANCE * self.extent
        t = np.where(t > eps, t, np.inf)
        axis = np.argmin(t, axis=1)
        rows = np.arange(o.shape[0])
        best = t[rows, axis]
        second = np.sort(t, axis=1)[:, 1]
        ok = np.isfinite(best) & ((second - best) * np.linalg.norm(d, axis=1) > eps)
        hits = o + np.where(ok, best, 0.0)[:, None] * d
        normals = np.zeros_like(o)
        normals[rows, axis] = -np.sign(d[rows, axis])
        return hits, normals, ok

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "shape": "box", "size": self.size.tolist()}


@dataclass(frozen=True)
class SphereSolid:
    """A sphere of ``radius`` about the origin."""

    radius: float
    name: str = "sphere"
    kind: str = field(default="sphere", init=False)

    dim = 3

    @property
    def centroid(self) -> np.ndarray:
        return _ZERO

    @property
    def extent(self) -> float:
        return self.radius

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """Normalised Gaussian directions (uniform on the sphere), normals to the centre."""
        g = rng.standard_normal((count, 3))
        out = g / np.linalg.norm(g, axis=1, keepdims=True)
        return self.radius * out, -out

    def boundary_distance(self, points: Any) -> np.ndarray:
        return np.asarray(
            np.abs(np.linalg.norm(np.asarray(points, dtype=float), axis=1) - self.radius)
        )

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The chord's far end: ``t = -2 o . d / |d|^2`` for ``o`` on the sphere."""
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        t = -2.0 * (o * d).sum(axis=1) / (d * d).sum(axis=1)
        ok = t > GEOMETRY_TOLERANCE * self.radius
        hits = o + np.where(ok, t, 0.0)[:, None] * d
        return hits, -hits / np.linalg.norm(hits, axis=1, keepdims=True), ok

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "shape": "sphere", "radius": self.radius}


@dataclass(frozen=True)
class CylinderSolid:
    """A cylinder ``x^2 + y^2 <= radius^2``, ``|z| <= height / 2``."""

    radius: float
    height: float
    name: str = "cylinder"
    kind: str = field(default="cylinder", init=False)

    dim = 3

    @property
    def centroid(self) -> np.ndarray:
        return _ZERO

    @property
    def extent(self) -> float:
        return math.hypot(self.radius, self.height / 2)

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """Side (area ``2 pi r h``) or a cap (``pi r^2`` each), uniform by area."""
        r, h = self.radius, self.height
        side, cap = 2 * math.pi * r * h, math.pi * r * r
        which = rng.choice(3, size=count, p=np.array([side, cap, cap]) / (side + 2 * cap))
        phi = rng.uniform(0.0, 2 * math.pi, count)
        z = rng.uniform(-h / 2, h / 2, count)
        rho = r * np.sqrt(rng.uniform(0.0, 1.0, count))  # uniform on a disk
        ring = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        on_side = which == 0
        top = np.where(which == 1, 1.0, -1.0)
        radial = np.where(on_side, r, rho)[:, None] * ring
        points = np.column_stack([radial, np.where(on_side, z, top * h / 2)])
        normals = np.where(
            on_side[:, None],
            np.column_stack([-ring, np.zeros(count)]),
            np.column_stack([np.zeros((count, 2)), -top]),
        )
        return points, normals

    def boundary_distance(self, points: Any) -> np.ndarray:
        p = np.asarray(points, dtype=float)
        dr = np.linalg.norm(p[:, :2], axis=1) - self.radius
        dz = np.abs(p[:, 2]) - self.height / 2
        outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
        return np.asarray(np.where(outside > 0, outside, -np.maximum(dr, dz)))

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Side: the larger root of ``|o_xy + t d_xy|^2 = r^2``; caps:
        ``t = (+-h/2 - o_z) / d_z``."""
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        eps = GEOMETRY_TOLERANCE * self.extent
        a = (d[:, :2] ** 2).sum(axis=1)
        b = (o[:, :2] * d[:, :2]).sum(axis=1)
        c = (o[:, :2] ** 2).sum(axis=1) - self.radius**2
        disc = np.maximum(b * b - a * c, 0.0)
        safe_a = np.where(a > 1e-300, a, 1.0)
        t_side = np.where(a > 1e-300, (-b + np.sqrt(disc)) / safe_a, np.inf)
        moving = np.abs(d[:, 2]) > 1e-300
        bound = np.sign(d[:, 2]) * self.height / 2
        t_cap = np.where(moving, (bound - o[:, 2]) / np.where(moving, d[:, 2], 1.0), np.inf)
        t_side = np.where(t_side > eps, t_side, np.inf)
        t_cap = np.where(t_cap > eps, t_cap, np.inf)
        best = np.minimum(t_side, t_cap)
        speed = np.linalg.norm(d, axis=1)
        ok = np.isfinite(best) & (np.abs(t_side - t_cap) * speed > eps)
        hits = o + np.where(ok, best, 0.0)[:, None] * d
        side = t_side < t_cap
        radial = hits[:, :2] / np.linalg.norm(
            np.where(side[:, None], hits[:, :2], 1.0), axis=1, keepdims=True
        )
        normals = np.where(
            side[:, None],
            np.column_stack([-radial, np.zeros(len(o))]),
            np.column_stack([np.zeros((len(o), 2)), -np.sign(d[:, 2])]),
        )
        return hits, normals, ok

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "shape": "cylinder",
            "radius": self.radius,
            "height": self.height,
        }


Solid = BoxSolid | SphereSolid | CylinderSolid


def box_solid(size: Any, name: str = "box") -> BoxSolid:
    """A :class:`BoxSolid`; every entry of ``size`` ``(3,)`` must be ``> 0``."""
    s = vector(size, "size", 3)
    if not np.all(s > 0):
        raise InputError("size", size, "entries must be > 0")
    s.setflags(write=False)
    return BoxSolid(s, name)


def sphere_solid(radius: float, name: str = "sphere") -> SphereSolid:
    return SphereSolid(positive_float(radius, "radius"), name)


def cylinder_solid(radius: float, height: float, name: str = "cylinder") -> CylinderSolid:
    return CylinderSolid(positive_float(radius, "radius"), positive_float(height, "height"), name)
