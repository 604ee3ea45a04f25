"""Triangle meshes to grasp (notes §2.2.4): STL, OBJ or PLY through trimesh, and a mug.

A :class:`MeshSolid` answers the same questions as the primitive solids
(:mod:`contactmech.grasp.solids`) with numpy only: ``sample_boundary`` picks triangles by area
and a uniform point in each (``sqrt`` barycentric trick, Osada et al. 2002), normals into the
mesh; ``first_exit`` is the Möller–Trumbore ray/triangle test against every face, keeping the
nearest hit beyond the origin (so a jaw closes on the near wall of a mug). trimesh is only
used to read files and decide watertightness; a mesh that is not watertight still works but
:func:`load_mesh` warns (its "inside" is then not well defined).

>>> mug = mug_mesh()
>>> mug.watertight, mug.faces.shape[1]
(True, 3)
>>> o = mug.vertices[mug.faces[48]].mean(axis=0)[None]   # the first outer-wall triangle
>>> hit, normal, ok = mug.first_exit(o, mug.inward_normals[48][None])
>>> ok.tolist(), round(float(np.linalg.norm(hit - o)), 4)   # through the 5 mm wall only
([True], 0.005)
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import FileFormatError, InputError
from contactmech.grasp.objects import GEOMETRY_TOLERANCE
from contactmech.validation import positive_float, positive_int

__all__ = [
    "MESH_SUFFIXES",
    "MeshSolid",
    "MugParameters",
    "load_mesh",
    "mesh_solid",
    "mug_handle_boxes",
    "mug_mesh",
    "revolve",
]

#: File suffixes read by :func:`load_mesh`.
MESH_SUFFIXES = (".stl", ".obj", ".ply")


@dataclass(frozen=True)
class MugParameters:
    """The arguments a mug was made from by :func:`mug_mesh` (m; ``segments`` steps about
    ``z``, ``handle`` whether it has one), so that other models can rebuild the same mug (the
    3-D step as convex pieces: :func:`contactmech.dynamics.spatial_mug.mug_shape`)."""

    radius: float
    height: float
    wall: float
    segments: int
    handle: bool


@dataclass(frozen=True)
class MeshSolid:
    """A triangle mesh: ``vertices`` ``(V, 3)``, ``faces`` ``(F, 3)`` counter-clockwise seen
    from outside (outward face normals); ``mug`` the :class:`MugParameters` of a mesh made by
    :func:`mug_mesh` (``None`` for any other mesh)."""

    vertices: np.ndarray
    faces: np.ndarray
    watertight: bool
    name: str = "mesh"
    kind: str = field(default="mesh", init=False)
    mug: MugParameters | None = field(default=None, kw_only=True)

    dim = 3

    @property
    def _corners(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        v = self.vertices[self.faces]
        return v[:, 0], v[:, 1], v[:, 2]

    @property
    def face_areas(self) -> np.ndarray:
        a, b, c = self._corners
        return np.asarray(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1))

    @property
    def inward_normals(self) -> np.ndarray:
        """Unit normals ``(F, 3)`` pointing into the mesh."""
        a, b, c = self._corners
        n = np.cross(b - a, c - a)
        return np.asarray(-n / np.linalg.norm(n, axis=1, keepdims=True))

    @property
    def centroid(self) -> np.ndarray:
        """Volume centroid (divergence theorem over signed tetrahedra) when watertight, else
        the area-weighted centroid of the faces."""
        a, b, c = self._corners
        if self.watertight:
            vol = (a * np.cross(b, c)).sum(axis=1) / 6.0
            return np.asarray((vol[:, None] * (a + b + c) / 4.0).sum(axis=0) / vol.sum())
        w = self.face_areas
        return np.asarray((w[:, None] * (a + b + c) / 3.0).sum(axis=0) / w.sum())

    @property
    def extent(self) -> float:
        return float(np.linalg.norm(np.ptp(self.vertices, axis=0)) / 2)

    def sample_boundary(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """``count`` points uniform by area and their inward normals, ``(count, 3)``."""
        w = self.face_areas
        f = rng.choice(len(w), size=count, p=w / w.sum())
        r1 = np.sqrt(rng.uniform(0.0, 1.0, count))[:, None]
        r2 = rng.uniform(0.0, 1.0, count)[:, None]
        a, b, c = (x[f] for x in self._corners)
        points = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c
        return points, self.inward_normals[f]

    def first_exit(
        self, origins: Any, directions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nearest face hit at ``t > 0`` (Möller & Trumbore 1997): with ``e1 = b - a``,
        ``e2 = c - a``, ``P = d x e2``, ``T = o - a``, ``Q = T x e1``: ``u = T.P / e1.P``,
        ``v = d.Q / e1.P``, ``t = e2.Q / e1.P``. ``ok`` is False for no hit or a hit within
        the tolerance of a triangle edge (the normal is ambiguous there)."""
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        a, b, c = self._corners
        e1, e2 = b - a, c - a
        eps = GEOMETRY_TOLERANCE * self.extent
        t_best = np.full(len(o), np.inf)
        f_best = np.zeros(len(o), dtype=np.intp)
        edge = np.zeros(len(o), dtype=bool)
        for start in range(0, len(o), 256):  # rays x faces in blocks
            sl = slice(start, start + 256)
            P = np.cross(d[sl, None, :], e2[None])
            det = (e1[None] * P).sum(axis=2)
            safe = np.where(np.abs(det) > 1e-300, det, 1.0)
            T = o[sl, None, :] - a[None]
            u = (T * P).sum(axis=2) / safe
            Q = np.cross(T, e1[None])
            v = (d[sl, None, :] * Q).sum(axis=2) / safe
            t = (e2[None] * Q).sum(axis=2) / safe
            tol = GEOMETRY_TOLERANCE
            hit = (np.abs(det) > 1e-300) & (u >= -tol) & (v >= -tol) & (u + v <= 1 + tol)
            t = np.where(hit & (t > eps), t, np.inf)
            j = np.argmin(t, axis=1)
            rows = np.arange(t.shape[0])
            t_best[sl], f_best[sl] = t[rows, j], j
            uj, vj = u[rows, j], v[rows, j]
            margin = np.minimum(np.minimum(uj, vj), 1 - uj - vj)
            edge[sl] = margin < 1e-7
        ok = np.isfinite(t_best) & ~edge
        hits = o + np.where(ok, t_best, 0.0)[:, None] * d
        return hits, self.inward_normals[f_best], ok

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "shape": "mesh",
            "vertices": len(self.vertices),
            "faces": len(self.faces),
            "watertight": self.watertight,
        }


def _is_closed(faces: np.ndarray) -> bool:
    """Every undirected edge shared by exactly two faces, once in each direction."""
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    pairs = {tuple(e) for e in directed.tolist()}
    return len(pairs) == len(directed) and all((b, a) in pairs for a, b in pairs)


def mesh_solid(vertices: Any, faces: Any, name: str = "mesh") -> MeshSolid:
    """A :class:`MeshSolid` from arrays; closed meshes of negative volume are flipped."""
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.intp)
    if v.ndim != 2 or v.shape[1] != 3 or not np.isfinite(v).all():
        raise InputError("vertices", f"shape {v.shape}", "must be finite (V, 3)")
    if f.ndim != 2 or f.shape[1] != 3 or len(f) == 0 or f.min() < 0 or f.max() >= len(v):
        raise InputError("faces", f"shape {f.shape}", "must be (F, 3) indices into vertices")
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    keep = np.linalg.norm(np.cross(b - a, c - a), axis=1) > 1e-300
    f = f[keep]
    if len(f) == 0:
        raise InputError("faces", "all degenerate", "needs a triangle of nonzero area")
    closed = _is_closed(f)
    if closed:
        a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
        if (a * np.cross(b, c)).sum() < 0:
            f = f[:, ::-1].copy()
    v.setflags(write=False)
    f.setflags(write=False)
    return MeshSolid(v, f, closed, name)


def load_mesh(path: str | Path) -> MeshSolid:
    """Read an STL, OBJ or PLY file with trimesh; warn (``UserWarning``) if not watertight."""
    import trimesh

    p = Path(path)
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise FileFormatError(f"{p}: a mesh file must end in {', '.join(MESH_SUFFIXES)}")
    if not p.is_file():
        raise FileFormatError(f"{p}: no such file")
    try:
        mesh = trimesh.load(str(p), force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types on malformed files
        raise FileFormatError(f"{p}: cannot read the mesh ({exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise FileFormatError(f"{p}: holds no triangles")
    solid = mesh_solid(mesh.vertices, mesh.faces, p.stem)
    if not solid.watertight:
        warnings.warn(
            f"{p}: the mesh is not watertight; rays may leave through holes",
            UserWarning,
            stacklevel=2,
        )
    return solid


def mug_mesh(
    radius: float = 0.04,
    height: float = 0.1,
    wall: float = 0.005,
    segments: int = 48,
    name: str = "mug",
    handle: bool = False,
) -> MeshSolid:
    """A mug-like cup: the closed profile (outer wall, rim, inner wall, floor) revolved
    about ``z`` in ``segments`` steps. Vertices on the axis are shared (triangle fans).

    ``handle``: add a C-shaped handle on the ``+x`` side, a closed prism of its own (a
    1.2 cm wide bar ``0.3 height`` out, ``0.6 height`` tall, with two 1 cm struts into the
    wall, sunk 2 mm into it): the cup then has no symmetry about ``z``."""
    r = positive_float(radius, "radius")
    h = positive_float(height, "height")
    w = positive_float(wall, "wall")
    if not (w < r and w < h):
        raise InputError("wall", wall, "must be thinner than the radius and the height")
    n = positive_int(segments, "segments", low=3)
    made = MugParameters(r, h, w, n, bool(handle))
    profile = [(0.0, 0.0), (r, 0.0), (r, h), (r - w, h), (r - w, w), (0.0, w)]
    cup = revolve(profile, n, name)
    if not handle:
        return replace(cup, mug=made)
    from contactmech.perception.shapes import extrude

    x0, x1, bar, z0, z1, width = _handle(r, h, w)
    outline = [
        (x0, z0), (x1, z0), (x1, z1), (x0, z1),
        (x0, z1 - bar), (x1 - bar, z1 - bar), (x1 - bar, z0 + bar), (x0, z0 + bar),
    ]  # fmt: skip
    prism = extrude(np.array(outline), width, "handle")
    # the outline's plane (x, z) and its extrusion along -y: a rotation (x, y, z) -> (x, -z, y)
    v = prism.vertices
    turned = np.column_stack([v[:, 0], -v[:, 2], v[:, 1]])
    vertices = np.concatenate([cup.vertices, turned])
    faces = np.concatenate([cup.faces, prism.faces + len(cup.vertices)])
    return replace(mesh_solid(vertices, faces, name), mug=made)


def _handle(r: float, h: float, w: float) -> tuple[float, float, float, float, float, float]:
    """The handle of :func:`mug_mesh`: its inner and outer ``x`` (the inner sunk 2 mm into
    the wall, at most half the wall), the bar's thickness, its lowest and highest ``z`` and
    its width along ``y``."""
    return r - min(0.002, w / 2), r + 0.3 * h, 0.1 * h, 0.2 * h, 0.8 * h, 0.12 * h


def mug_handle_boxes(radius: float, height: float, wall: float) -> np.ndarray:
    """The handle of :func:`mug_mesh` as three boxes whose union it is (the lower and upper
    struts and the bar between them), rows ``(centre (3,), size (3,))`` ``(3, 6)``.

    >>> mug_handle_boxes(0.04, 0.1, 0.005).round(4).tolist()[2]  # the bar, 4 cm tall
    [0.065, 0.0, 0.05, 0.01, 0.012, 0.04]
    """
    x0, x1, bar, z0, z1, width = _handle(radius, height, wall)
    mid = (x0 + x1) / 2
    return np.array(
        [
            [mid, 0.0, z0 + bar / 2, x1 - x0, width, bar],
            [mid, 0.0, z1 - bar / 2, x1 - x0, width, bar],
            [x1 - bar / 2, 0.0, (z0 + z1) / 2, bar, width, z1 - z0 - 2 * bar],
        ]
    )


def revolve(profile: Any, segments: int, name: str = "mesh") -> MeshSolid:
    """The closed surface of revolution about ``z`` of a profile of ``(radius, z)`` points
    ``(P, 2)`` that starts and ends on the axis, in ``segments`` steps; vertices on the axis
    are shared (triangle fans).

    >>> revolve([(0, 0), (1, 0), (1, 1), (0, 1)], 8).watertight   # a closed cylinder
    True
    """
    n = positive_int(segments, "segments", low=3)
    phi = 2 * math.pi * np.arange(n) / n
    ring = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    vertices: list[np.ndarray] = []
    index: list[np.ndarray] = []
    for rho, z in profile:
        if rho == 0.0:
            index.append(np.full(n, len(vertices)))
            vertices.append(np.array([0.0, 0.0, z]))
        else:
            index.append(np.arange(len(vertices), len(vertices) + n))
            vertices.extend(np.column_stack([rho * ring, np.full(n, z)]))
    faces = []
    for lo, hi in itertools.pairwise(index):
        lo2, hi2 = np.roll(lo, -1), np.roll(hi, -1)
        for tri in (np.stack([lo, lo2, hi2], 1), np.stack([lo, hi2, hi], 1)):
            faces.append(
                tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
            )
    return mesh_solid(np.array(vertices, dtype=float), np.concatenate(faces), name)
