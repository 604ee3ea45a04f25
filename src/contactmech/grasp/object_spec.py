"""Grasp objects from a mapping or a file: the builder the object-file reader and
:func:`~contactmech.grasp.dataset.grasp_dataset` share.

The keys are those of a grasp-object file (docs/file-formats.md, grasp-object files;
:mod:`contactmech.files.object_file`, which reads such files for the command line, documents
them with an example). The checks are the parsing layer's (:mod:`contactmech.schema`), so every
error names the field and the value, and :mod:`contactmech.grasp` never imports
:mod:`contactmech.files`.

>>> parse_object({"shape": "box", "size": [0.1, 0.06]}).name
'box'
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from contactmech.errors import InputError
from contactmech.grasp.mesh import MESH_SUFFIXES, MeshSolid, load_mesh, mesh_solid, mug_mesh
from contactmech.grasp.objects import GraspObject, box_object, disk_object, polygon_object
from contactmech.grasp.solids import Solid, box_solid, cylinder_solid, sphere_solid
from contactmech.schema import (
    check_keys,
    get_array,
    get_choice,
    get_float,
    get_vector,
    read_document,
)

__all__ = ["SHAPES", "load_object", "parse_object"]

#: Values of the ``shape`` key.
SHAPES = ("polygon", "box", "disk", "sphere", "cylinder", "mug", "mesh")

_KEYS = {
    "polygon": ("vertices",),
    "box": ("size",),
    "disk": ("radius", "center"),
    "sphere": ("radius",),
    "cylinder": ("radius", "height"),
    "mug": ("radius", "height", "wall", "handle"),
    "mesh": ("path",),
}


def _flag(doc: Mapping[str, object], key: str, where: str) -> bool:
    value = doc.get(key, False)
    if not isinstance(value, bool):
        raise InputError(key, value, "must be true or false", where)
    return value


def parse_object(
    data: object, where: str = "object", base: Path | None = None
) -> GraspObject | Solid | MeshSolid:
    """The grasp object described by a mapping (the document of an object file); a mesh
    ``path`` is relative to ``base`` (the file's folder) when given."""
    keys = ("problem", "name", "shape", "vertices", "size", "radius", "center", "height")
    doc = check_keys(data, (*keys, "wall", "handle", "path"), where)
    if doc.get("problem", "grasp") != "grasp":
        raise InputError("problem", doc["problem"], "must be grasp in a grasp-object file", where)
    shape = get_choice(doc, "shape", where, SHAPES, default="")
    for key in doc:
        if key not in ("problem", "name", "shape", *_KEYS[shape]):
            raise InputError(str(key), doc[key], f"is not a key of a {shape}", where)
    name = doc.get("name", shape)
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", where)
    if shape == "polygon":
        if "vertices" not in doc:
            raise InputError("vertices", None, "is required", where)
        vertices = get_array(doc["vertices"], "vertices", where, ndim=2)
        return polygon_object(vertices, name, where)
    if shape == "box":
        size = get_vector(doc, "size", where, dims=(2, 3))
        for value in size:
            if not value > 0:
                raise InputError("size", size.tolist(), "entries must be > 0", where)
        if size.size == 3:
            return box_solid(size, name)
        return box_object(float(size[0]), float(size[1]), name)
    if shape == "mesh":
        target = doc.get("path")
        if not isinstance(target, str) or not target:
            raise InputError("path", target, "must name a mesh file (.stl, .obj, .ply)", where)
        mesh = load_mesh(Path(base) / target if base is not None else target)
        return mesh if "name" not in doc else mesh_solid(mesh.vertices, mesh.faces, name)
    if shape == "mug":
        return mug_mesh(
            get_float(doc, "radius", where, default=0.04, strictly_positive=True),
            get_float(doc, "height", where, default=0.1, strictly_positive=True),
            get_float(doc, "wall", where, default=0.005, strictly_positive=True),
            name=name,
            handle=_flag(doc, "handle", where),
        )
    radius = get_float(doc, "radius", where, strictly_positive=True)
    if shape == "sphere":
        return sphere_solid(radius, name)
    if shape == "cylinder":
        return cylinder_solid(radius, get_float(doc, "height", where, strictly_positive=True), name)
    center = get_vector(doc, "center", where, dims=(2,), default=(0.0, 0.0))
    return disk_object(radius, center, name)


def load_object(path: str | Path) -> GraspObject | Solid | MeshSolid:
    """Read a grasp-object file (see the module docstring for its keys), or a mesh file
    (``.stl``, ``.obj``, ``.ply``: :func:`~contactmech.grasp.mesh.load_mesh`)."""
    if Path(path).suffix.lower() in MESH_SUFFIXES:
        return load_mesh(path)
    return parse_object(read_document(path), str(path), Path(path).parent)
