"""Triangle meshes of the grasp objects, so that any object file can be rendered and fitted.

:func:`object_mesh` turns each object of :mod:`contactmech.files.object_file` into a closed
:class:`~contactmech.grasp.mesh.MeshSolid` in its own frame: a solid box (its 12 triangles), a
cylinder or a sphere (``segments`` facets around), a mesh as it is, and a planar polygon, box
or disk extruded by ``thickness`` along z, centred (``|z| <= thickness / 2``). Polygons are
triangulated by ear clipping (Meisters 1975: a simple polygon always has an ear to cut).

>>> from contactmech.grasp.objects import polygon_object
>>> ell = polygon_object([[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]])
>>> mesh = object_mesh(ell, thickness=0.03)
>>> mesh.watertight, len(mesh.faces)
(True, 20)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.grasp.mesh import MeshSolid, mesh_solid, revolve
from contactmech.grasp.objects import DiskObject, PolygonObject
from contactmech.grasp.solids import BoxSolid, CylinderSolid, SphereSolid
from contactmech.validation import positive_float, positive_int

__all__ = ["ear_clip", "extrude", "object_mesh"]


def ear_clip(vertices: np.ndarray) -> np.ndarray:
    """Triangles ``(V - 2, 3)`` (indices, counter-clockwise) of a simple counter-clockwise
    polygon ``(V, 2)``: repeatedly cut a convex vertex whose triangle holds no other vertex."""
    v = np.asarray(vertices, dtype=float)
    left = list(range(len(v)))
    out = []

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    while len(left) > 3:
        for k in range(len(left)):
            i, j, m_ = left[k - 1], left[k], left[(k + 1) % len(left)]
            if cross(v[i], v[j], v[m_]) <= 0:
                continue  # reflex (or flat): not an ear
            inside = False
            for m in left:
                if m in (i, j, m_):
                    continue
                p = v[m]
                if (
                    cross(v[i], v[j], p) >= 0
                    and cross(v[j], v[m_], p) >= 0
                    and cross(v[m_], v[i], p) >= 0
                ):
                    inside = True
                    break
            if not inside:
                out.append((i, j, m_))
                del left[k]
                break
        else:  # pragma: no cover - a simple polygon always has an ear
            raise InputError("vertices", v.tolist(), "is not a simple polygon")
    out.append((left[0], left[1], left[2]))
    return np.array(out, dtype=np.intp)


def extrude(outline: np.ndarray, thickness: float, name: str) -> MeshSolid:
    """The prism ``outline`` ``(V, 2)`` (counter-clockwise) × ``[-t/2, t/2]``, closed."""
    v2 = np.asarray(outline, dtype=float)
    n = len(v2)
    half = thickness / 2
    verts = np.concatenate(
        [np.column_stack([v2, np.full(n, -half)]), np.column_stack([v2, np.full(n, half)])]
    )
    caps = ear_clip(v2)
    faces = [caps[:, ::-1], caps + n]  # bottom faces down, top faces up
    i = np.arange(n)
    j = (i + 1) % n
    faces.append(np.stack([i, j, j + n], axis=1))
    faces.append(np.stack([i, j + n, i + n], axis=1))
    return mesh_solid(verts, np.concatenate(faces), name)


def object_mesh(obj: Any, thickness: float | None = None, segments: int = 48) -> MeshSolid:
    """The closed mesh of a grasp object (module docstring); ``thickness`` is required for
    the planar ones and refused for the solids."""
    count = positive_int(segments, "segments", low=3)
    planar = isinstance(obj, PolygonObject | DiskObject)
    if planar and thickness is None:
        raise InputError("thickness", None, f"is required to extrude the planar {obj.name}")
    if not planar and thickness is not None:
        raise InputError("thickness", thickness, f"is for planar objects, not a {obj.kind}")
    if isinstance(obj, MeshSolid):
        return obj
    if isinstance(obj, PolygonObject):
        return extrude(obj.vertices, positive_float(thickness, "thickness"), obj.name)
    if isinstance(obj, DiskObject):
        t = positive_float(thickness, "thickness")
        phi = 2 * math.pi * np.arange(count) / count
        outline = obj.center + obj.radius * np.stack([np.cos(phi), np.sin(phi)], axis=1)
        return extrude(outline, t, obj.name)
    if isinstance(obj, BoxSolid):
        h = obj.size / 2
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        faces = [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
            [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]  # fmt: skip
        return mesh_solid(corners, np.array(faces), obj.name)
    if isinstance(obj, CylinderSolid):
        h = obj.height / 2
        return revolve([(0.0, -h), (obj.radius, -h), (obj.radius, h), (0.0, h)], count, obj.name)
    if isinstance(obj, SphereSolid):
        rings = max(count // 2, 2)
        theta = np.linspace(-math.pi / 2, math.pi / 2, rings + 1)
        profile = [
            (0.0 if k in (0, rings) else obj.radius * math.cos(a), obj.radius * math.sin(a))
            for k, a in enumerate(theta)
        ]
        return revolve(profile, count, obj.name)
    raise InputError("object", type(obj).__name__, "is not a grasp object")
