"""The surface normal of a grasp object at given points, pointing INTO the object.

What a grasp file needs when a contact gives its ``point`` but not its ``normal``
(docs/file-formats.md, grasp files): for every point, the distance to the object's surface and the
inward normal of the nearest surface piece. The object is cut into pieces with one normal field each
(polygon edges, the six box faces, the side and the two caps of a cylinder, mesh triangles, the
whole circle or sphere), the distance from the point to every piece is computed in closed form, and

- the point is **off the surface** when its distance to the nearest piece exceeds the
  absolute tolerance ``tolerance * L`` (``L``: the object's length scale, ``size`` of a
  planar object, ``extent`` of a solid or mesh);
- the normal is **ambiguous** when two pieces within that tolerance have different normals
  (a polygon vertex, a box edge or corner, a cylinder rim, a mesh edge between two faces
  that are not coplanar). Pieces with the same normal (two coplanar triangles of a mesh
  face, two collinear polygon edges) are not ambiguous. The grasp file refuses an ambiguous
  point rather than pick one of the normals (see :mod:`contactmech.files.grasp_file`).

Closed forms: disk and sphere ``n = -(p - c) / |p - c|``; box face ``x_i = s h_i``:
``n = -s e_i``; cylinder side ``n = -(x, y, 0) / rho``, caps ``n = (0, 0, -+1)``; a polygon
edge or mesh triangle: the negated outward normal of its plane. Distances: to a segment,
``|p - a - t e|`` with ``t`` clipped to ``[0, 1]``; to a triangle, the distance to its plane
when the projection falls inside (barycentric coordinates all ``>= 0``), else to the nearest
edge.

>>> from contactmech.grasp.objects import box_object
>>> s = surface_normals(box_object(2.0, 1.0), [[1.0, 0.2], [1.0, 0.5]])
>>> s.normals.tolist(), s.distance.tolist(), s.ambiguous.tolist()
([[-1.0, 0.0], [0.0, 0.0]], [0.0, 0.0], [False, True])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.objects import DiskObject, GraspObject, PolygonObject
from contactmech.grasp.solids import BoxSolid, CylinderSolid, Solid, SphereSolid
from contactmech.validation import finite_array, positive_float

__all__ = ["SURFACE_TOLERANCE", "SurfaceNormals", "object_scale", "surface_normals"]

#: Relative tolerance (of the object's length scale) within which a point is on the surface,
#: and within which two surface pieces of different normals make the normal ambiguous.
SURFACE_TOLERANCE = 1e-4

_SAME_NORMAL = 1e-6  # two unit normals closer than this are the same normal


@dataclass(frozen=True)
class SurfaceNormals:
    """Inward normals ``(n, d)`` (zeros where ``ambiguous``), distances ``(n,)`` of the
    points to the surface, ``ambiguous`` ``(n,)`` and the absolute ``tolerance`` used."""

    normals: np.ndarray
    distance: np.ndarray
    ambiguous: np.ndarray
    tolerance: float

    @property
    def on_surface(self) -> np.ndarray:
        """``(n,)``: distance within the tolerance."""
        return np.asarray(self.distance <= self.tolerance)


def object_scale(obj: GraspObject | Solid | MeshSolid) -> float:
    """The object's length scale: ``size`` (planar) or ``extent`` (solids and meshes)."""
    return float(obj.size if obj.dim == 2 else obj.extent)  # type: ignore[union-attr]


def surface_normals(
    obj: GraspObject | Solid | MeshSolid, points: Any, tolerance: float = SURFACE_TOLERANCE
) -> SurfaceNormals:
    """Inward unit normals of ``obj`` at ``points`` ``(n, d)`` (see the module docstring)."""
    p = finite_array(points, "points", shape=(None, obj.dim))
    tol = positive_float(tolerance, "tolerance") * object_scale(obj)
    if isinstance(obj, (DiskObject, SphereSolid)):
        center = obj.center if isinstance(obj, DiskObject) else np.zeros(3)
        r = p - center
        rho = np.linalg.norm(r, axis=1)
        dist, normals = np.abs(rho - obj.radius)[:, None], -r / np.where(rho > 0, rho, 1.0)[:, None]
        return _pick(dist, normals[:, None, :], tol)
    if isinstance(obj, PolygonObject):
        dist = _segment_distances(p, obj.vertices, obj.edges)
        normals = np.broadcast_to(obj.inward_normals, (len(p), *obj.inward_normals.shape))
        return _pick(dist, normals, tol)
    if isinstance(obj, BoxSolid):
        return _pick(*_box_pieces(p, obj.size / 2), tol)
    if isinstance(obj, CylinderSolid):
        return _pick(*_cylinder_pieces(p, obj.radius, obj.height / 2), tol)
    if isinstance(obj, MeshSolid):
        dist = np.stack([_triangle_distances(q, obj) for q in p]) if len(p) else np.zeros((0, 1))
        normals = np.broadcast_to(obj.inward_normals, (len(p), *obj.inward_normals.shape))
        return _pick(dist, normals, tol)
    raise InputError("object", type(obj).__name__, "is not a grasp object")


def _pick(dist: np.ndarray, normals: np.ndarray, tol: float) -> SurfaceNormals:
    """``dist`` ``(n, P)`` to each piece, ``normals`` ``(n, P, d)``: nearest piece's normal,
    ambiguous when a piece within ``tol`` has another normal."""
    n = dist.shape[0]
    rows = np.arange(n)
    nearest = np.argmin(dist, axis=1) if n else np.zeros(0, dtype=np.intp)
    best = normals[rows, nearest]
    gap = np.linalg.norm(normals - best[:, None, :], axis=2)
    ambiguous = np.any((dist <= tol) & (gap > _SAME_NORMAL), axis=1)
    out = np.where(ambiguous[:, None], 0.0, best) + 0.0
    distance = dist[rows, nearest]
    for arr in (out, distance, ambiguous):
        arr.setflags(write=False)
    return SurfaceNormals(out, distance, ambiguous, tol)


def _segment_distances(p: np.ndarray, a: np.ndarray, e: np.ndarray) -> np.ndarray:
    """``(n, V)`` distances of points ``(n, 2)`` to segments ``a + t e``, ``t in [0, 1]``."""
    rel = p[:, None, :] - a[None]
    t = np.clip((rel * e[None]).sum(axis=2) / (e * e).sum(axis=1)[None], 0.0, 1.0)
    return np.asarray(np.linalg.norm(rel - t[..., None] * e[None], axis=2))


def _box_pieces(p: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The six faces ``x_i = s h_i`` (order: +x, -x, +y, -y, +z, -z) and their normals."""
    over = np.maximum(np.abs(p) - h, 0.0)  # (n, 3) how far outside each slab
    dist, normals = [], []
    for i in range(3):
        others = [j for j in range(3) if j != i]
        lateral = (over[:, others] ** 2).sum(axis=1)
        for s in (1.0, -1.0):
            dist.append(np.sqrt((p[:, i] - s * h[i]) ** 2 + lateral))
            normals.append(-s * np.eye(3)[i])
    nrm = np.broadcast_to(np.array(normals), (len(p), 6, 3))
    return np.stack(dist, axis=1), nrm


def _cylinder_pieces(p: np.ndarray, r: float, half: float) -> tuple[np.ndarray, np.ndarray]:
    """Side ``rho = r, |z| <= h/2`` and the caps ``z = +-h/2, rho <= r``."""
    rho = np.linalg.norm(p[:, :2], axis=1)
    z = p[:, 2]
    side = np.hypot(rho - r, np.maximum(np.abs(z) - half, 0.0))
    outside = np.maximum(rho - r, 0.0)
    top, bottom = np.hypot(z - half, outside), np.hypot(z + half, outside)
    radial = p[:, :2] / np.where(rho > 0, rho, 1.0)[:, None]
    side_n = np.column_stack([-radial, np.zeros(len(p))])
    top_n = np.broadcast_to(np.array([0.0, 0.0, -1.0]), (len(p), 3))
    bottom_n = -top_n
    return np.stack([side, top, bottom], axis=1), np.stack([side_n, top_n, bottom_n], axis=1)


def _triangle_distances(q: np.ndarray, mesh: MeshSolid) -> np.ndarray:
    """``(F,)`` distances of the point ``q`` ``(3,)`` to every triangle of ``mesh``."""
    v = mesh.vertices[mesh.faces]
    a, b, c = v[:, 0], v[:, 1], v[:, 2]
    e1, e2 = b - a, c - a
    u = np.cross(e1, e2)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    rel = q[None] - a
    height = (rel * u).sum(axis=1)
    proj = rel - height[:, None] * u
    d00, d01, d11 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    d20, d21 = (proj * e1).sum(1), (proj * e2).sum(1)
    denom = d00 * d11 - d01 * d01  # > 0: mesh_solid drops degenerate triangles
    beta = (d11 * d20 - d01 * d21) / denom
    gamma = (d00 * d21 - d01 * d20) / denom
    inside = (beta >= 0) & (gamma >= 0) & (beta + gamma <= 1)
    edges = np.full(len(a), np.inf)
    for start, vec in ((a, e1), (b, c - b), (c, a - c)):
        r = q[None] - start
        t = np.clip((r * vec).sum(1) / (vec * vec).sum(1), 0.0, 1.0)
        edges = np.minimum(edges, np.linalg.norm(r - t[:, None] * vec, axis=1))
    return np.asarray(np.where(inside, np.abs(height), edges))
