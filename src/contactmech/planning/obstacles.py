"""Obstacles in the plane and the collision test of a slider's footprint against them.

Obstacles are discs (:class:`CircleObstacle`) and simple polygons (:class:`PolygonObstacle`,
convex or not), in the world frame. The slider's footprint is its polygonal outline placed at
a pose ``(x, y, θ)``: the world vertices ``p + R(θ) s_i``.

A footprint *collides* when it intersects an obstacle or comes closer than ``clearance``:

* disc (centre ``c``, radius ``ρ``): ``c`` inside the footprint, or the distance from ``c`` to
  the footprint's edges below ``ρ + clearance``;
* polygon: an edge of one crosses an edge of the other, a vertex of one lies inside the other,
  or the smallest vertex–edge distance between the two is below ``clearance`` (for two
  disjoint polygons that is their distance).

The planner (:mod:`~contactmech.planning.push.plan`) checks a path at poses between which no
point of the slider moves more than ``clearance``: any point between two samples is then within
``clearance / 2`` of where it was at the nearer sample, so a path whose samples keep
``clearance`` never touches an obstacle.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import finite_array, positive_float, vector

__all__ = [
    "CircleObstacle",
    "Obstacle",
    "PolygonObstacle",
    "as_obstacles",
    "footprint",
    "footprints_collide",
    "transform_obstacle",
]


@dataclass(frozen=True)
class CircleObstacle:
    """A disc: ``center`` ``(2,)`` (world, m) and ``radius`` (m, > 0)."""

    center: np.ndarray
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", vector(self.center, "center", 2, "circle obstacle"))
        object.__setattr__(self, "radius", positive_float(self.radius, "radius"))


@dataclass(frozen=True)
class PolygonObstacle:
    """A simple polygon: ``vertices`` ``(M, 2)`` (world, m, M >= 3, either orientation)."""

    vertices: np.ndarray

    def __post_init__(self) -> None:
        verts = finite_array(self.vertices, "vertices", "polygon obstacle")
        if verts.ndim != 2 or verts.shape[1] != 2 or len(verts) < 3:
            raise InputError("vertices", self.vertices, "must be at least 3 [x, y] points")
        edges = np.roll(verts, -1, axis=0) - verts
        if np.any(np.hypot(*edges.T) == 0):
            raise InputError("vertices", self.vertices, "has repeated consecutive vertices")
        area = 0.5 * float(
            np.sum(verts[:, 0] * np.roll(verts[:, 1], -1) - np.roll(verts[:, 0], -1) * verts[:, 1])
        )
        if area == 0:
            raise InputError("vertices", self.vertices, "encloses no area")
        object.__setattr__(self, "vertices", verts)


Obstacle = CircleObstacle | PolygonObstacle


def transform_obstacle(obstacle: Obstacle, rotation: np.ndarray, shift: np.ndarray) -> Obstacle:
    """``obstacle`` moved by ``x ↦ rotation @ x + shift`` (``(2, 2)``, ``(2,)``)."""
    if isinstance(obstacle, CircleObstacle):
        return CircleObstacle(rotation @ obstacle.center + shift, obstacle.radius)
    return PolygonObstacle(obstacle.vertices @ rotation.T + shift)


def footprint(vertices: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """World vertices ``(N, V, 2)`` of the outline ``vertices`` ``(V, 2)`` at ``poses``
    ``(N, 3)``."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    x = poses[:, None, 0] + c[:, None] * vertices[None, :, 0] - s[:, None] * vertices[None, :, 1]
    y = poses[:, None, 1] + s[:, None] * vertices[None, :, 0] + c[:, None] * vertices[None, :, 1]
    return np.stack([x, y], axis=-1)


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points ``p`` to segments ``a b`` (broadcast, last axis 2)."""
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-300), 0.0, 1.0)
    d = p - a - t[..., None] * ab
    return np.hypot(d[..., 0], d[..., 1])


def _inside(points: np.ndarray, polys: np.ndarray) -> np.ndarray:
    """Even–odd test of ``points`` ``(N, K, 2)`` against polygons ``polys`` ``(N, V, 2)``:
    ``(N, K)``."""
    a = polys[:, None, :, :]
    b = np.roll(polys, -1, axis=1)[:, None, :, :]
    px, py = points[:, :, None, 0], points[:, :, None, 1]
    crosses = (a[..., 1] > py) != (b[..., 1] > py)
    dy = b[..., 1] - a[..., 1]
    safe = np.where(dy == 0, 1.0, dy)
    x_at = a[..., 0] + (py - a[..., 1]) * (b[..., 0] - a[..., 0]) / safe
    return np.count_nonzero(crosses & (px < x_at), axis=-1) % 2 == 1


def _orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
        c[..., 0] - a[..., 0]
    )


def _edges_cross(feet: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Any footprint edge properly crossing any polygon edge: ``(N,)``."""
    a = feet[:, :, None, :]
    b = np.roll(feet, -1, axis=1)[:, :, None, :]
    c = poly[None, None, :, :]
    d = np.roll(poly, -1, axis=0)[None, None, :, :]
    o1, o2 = _orient(a, b, c), _orient(a, b, d)
    o3, o4 = _orient(c, d, a), _orient(c, d, b)
    return np.any((o1 * o2 < 0) & (o3 * o4 < 0), axis=(1, 2))


def footprints_collide(
    feet: np.ndarray, obstacles: Sequence[Obstacle], clearance: float
) -> np.ndarray:
    """Which footprints ``(N, V, 2)`` collide (module docstring) with any obstacle: ``(N,)``.

    >>> from contactmech.pushing import box_support
    >>> feet = footprint(box_support(0.1, 0.1).vertices, np.array([[0, 0, 0], [0.2, 0, 0.3]]))
    >>> footprints_collide(feet, [CircleObstacle([0.0, 0.065], 0.02)], 0.001).tolist()
    [True, False]
    """
    hit = np.zeros(len(feet), dtype=bool)
    if len(feet) == 0:
        return hit
    # broad phase: bounding circles of the footprints and of the obstacles
    centres = feet.mean(axis=1)
    radii = np.hypot(*(feet - centres[:, None, :]).transpose(2, 0, 1)).max(axis=1)
    for obs in obstacles:
        centre, reach = _bound(obs)
        near = np.hypot(*(centres - centre).T) <= radii + reach + clearance
        if not near.any():
            continue
        hit[near] |= _collide(feet[near], obs, clearance)
    return hit


def _bound(obs: Obstacle) -> tuple[np.ndarray, float]:
    """A bounding circle of an obstacle: centre ``(2,)`` and radius."""
    if isinstance(obs, CircleObstacle):
        return obs.center, obs.radius
    centre = obs.vertices.mean(axis=0)
    return centre, float(np.hypot(*(obs.vertices - centre).T).max())


def _collide(feet: np.ndarray, obs: Obstacle, clearance: float) -> np.ndarray:
    """The narrow phase of :func:`footprints_collide` for one obstacle: ``(N,)``."""
    edges_a, edges_b = feet, np.roll(feet, -1, axis=1)
    if isinstance(obs, CircleObstacle):
        dist = _point_segment_distance(obs.center[None, None, :], edges_a, edges_b).min(axis=1)
        inside = _inside(np.broadcast_to(obs.center, (len(feet), 1, 2)), feet)[:, 0]
        return inside | (dist < obs.radius + clearance)
    poly = obs.vertices
    pa, pb = poly, np.roll(poly, -1, axis=0)
    # footprint vertices to polygon edges, polygon vertices to footprint edges
    d1 = _point_segment_distance(feet[:, :, None, :], pa[None, None], pb[None, None])
    d2 = _point_segment_distance(poly[None, :, None, :], edges_a[:, None], edges_b[:, None])
    near = (np.min(d1, axis=(1, 2)) < clearance) | (np.min(d2, axis=(1, 2)) < clearance)
    polys = np.broadcast_to(poly, (len(feet), *poly.shape))
    inside = np.any(_inside(feet, polys), axis=1) | np.any(_inside(polys, feet), axis=1)
    return np.asarray(near | inside | _edges_cross(feet, poly), dtype=bool)


def as_obstacles(items: Any) -> tuple[Obstacle, ...]:
    """Validate a sequence of :class:`CircleObstacle` and :class:`PolygonObstacle` items."""
    if items is None:
        return ()
    out = tuple(items)
    for i, obs in enumerate(out):
        if not isinstance(obs, (CircleObstacle, PolygonObstacle)):
            raise InputError(
                "obstacles", obs, f"obstacle {i} must be a CircleObstacle or PolygonObstacle"
            )
    return out
