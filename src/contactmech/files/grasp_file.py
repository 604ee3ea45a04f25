"""Grasp files (YAML or JSON, by extension): schema, loading and clear errors.

.. code-block:: yaml

    grasps:
      - name: pinch
        center: [0, 0]             # optional: reference point for torques (default: origin)
        friction_edges: 8          # optional: edges of the 3-D polyhedral cones (8; 3..1024)
        contacts:
          - {point: [-1, 0], normal: [1, 0], mu: 0.5, model: hard}
          - {point: [1, 0], normal: [-1, 0], mu: 0.5, model: hard}

Contact keys: ``point``, ``normal`` (into the object; normalised), ``mu`` (required unless
``model: frictionless``), ``model`` (``hard`` by default, ``frictionless``, ``soft``,
``soft_elliptic``), ``torsion`` (required for ``soft`` and ``soft_elliptic``, an error for the
others), ``tangent`` (optional, spatial: first tangent of the contact frame). Unknown keys
are errors; every error names the file, the grasp, the contact index and the field.
``friction_edges`` is at most :data:`~contactmech.friction.MAX_EDGES` (1024), and a
``soft_elliptic`` contact, whose cone has ``2 + edges (ceil(edges / 2) - 1)`` generators, takes
at most 46 (:data:`~contactmech.friction.MAX_GENERATORS` generators per cone).

A grasp may name the ``object`` it holds (also accepted once at the top level, for every grasp
that gives none): a mapping in the vocabulary of grasp-object files
(:func:`~contactmech.files.object_file.parse_object`: ``{shape: polygon, vertices: ...}``,
``box``, ``disk``, ``sphere``, ``cylinder``, ``mug``, ``{shape: mesh, path: cup.stl}``) or a
string, the path of a mesh or grasp-object file; paths are relative to the grasp file. With
an object, every contact point must lie on its surface (within
:data:`~contactmech.grasp.surface.SURFACE_TOLERANCE` of the object's size, else an error
giving the distance), a contact may omit ``normal`` (the inward surface normal at the point
is used; a point on a vertex, edge or rim, where the normal is ambiguous, is an error: give
the normal there) and ``center`` defaults to the object's centroid.

.. code-block:: yaml

    grasps:
      - name: box-pinch
        object: {shape: box, size: [0.1, 0.06]}
        contacts:
          - {point: [-0.05, 0.01], mu: 0.5}
          - {point: [0.05, 0.01], mu: 0.5}
        fingers:                  # optional, planar: LP3 (grasp.fingers.finger_closure)
          - {base: [-0.1, -0.03], lengths: [0.03, 0.05], angles: [1.5708, -1.5708], contact: 0}

Finger keys: ``base`` (``[x, y]``), ``lengths`` (positive link lengths), ``angles`` (joint
angles in radians, each relative to the previous link, one per link), ``contact`` (the index
of the contact its tip touches; the tip must lie on it, see
:data:`~contactmech.grasp.fingers.FINGERTIP_TOLERANCE`), ``name`` (optional).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cone_models import ContactModel, cone_model
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files.object_file import load_object, parse_object
from contactmech.friction import DEFAULT_EDGES, MAX_EDGES
from contactmech.grasp.fingers import GraspFinger, check_fingers
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.model import Grasp
from contactmech.grasp.objects import GraspObject
from contactmech.grasp.solids import Solid
from contactmech.grasp.surface import surface_normals
from contactmech.kinematics import PlanarFinger
from contactmech.schema import (
    check_keys,
    get_array,
    get_choice,
    get_float,
    get_int,
    get_vector,
    read_document,
)

__all__ = [
    "GraspEntry",
    "entries_from_data",
    "grasps_from_data",
    "load_grasp_file",
    "load_grasps",
    "read_contacts",
]

GRASP_KEYS = ("name", "center", "friction_edges", "contacts", "object", "fingers")
CONTACT_KEYS = ("point", "normal", "mu", "model", "torsion", "tangent")
FINGER_KEYS = ("name", "base", "lengths", "angles", "contact")

AnyObject = GraspObject | Solid | MeshSolid


@dataclass(frozen=True, eq=False)
class GraspEntry:
    """One grasp of a file with what came with it: its ``object`` (or ``None``) and the
    ``fingers`` holding it (empty when none were given)."""

    grasp: Grasp
    object: AnyObject | None = None
    fingers: tuple[GraspFinger, ...] = ()
    where: str = ""


def load_grasps(path: str | Path) -> list[Grasp]:
    """Read every grasp of a grasp file (``.yaml``, ``.yml`` or ``.json``).

    Raises :class:`~contactmech.errors.ContactMechError` naming the file, grasp, contact
    index and field for any problem.
    """
    return [e.grasp for e in load_grasp_file(path)]


def load_grasp_file(path: str | Path) -> list[GraspEntry]:
    """Every grasp of a grasp file with its ``object`` and ``fingers`` (:class:`GraspEntry`)."""
    data = read_document(path)
    return entries_from_data(data, source=str(path), base=Path(path).parent)


def grasps_from_data(data: Mapping[str, Any], source: str = "<data>") -> list[Grasp]:
    """Build grasps from an already-parsed document (the mapping with key ``grasps``)."""
    return [e.grasp for e in entries_from_data(data, source)]


def entries_from_data(
    data: Mapping[str, Any], source: str = "<data>", base: Path | None = None
) -> list[GraspEntry]:
    """:class:`GraspEntry` s from a parsed document; object paths are relative to ``base``."""
    check_keys(data, ("grasps", "object"), source, required=("grasps",))
    entries = data["grasps"]
    if not isinstance(entries, list) or not entries:
        raise InputError("grasps", entries, "must be a non-empty list of grasps", source)
    shared = _object(data["object"], f"{source}: object", base) if "object" in data else None
    out = []
    names: set[str] = set()
    for index, entry in enumerate(entries):
        item = _grasp(entry, index, source, base, shared)
        if item.grasp.name in names:
            raise InputError(
                "name", item.grasp.name, "is used by two grasps", f"{source}: grasp {index}"
            )
        names.add(item.grasp.name)
        out.append(item)
    return out


def _object(value: Any, where: str, base: Path | None) -> AnyObject:
    """A grasp object given inline (a mapping) or as a path (a string)."""
    if isinstance(value, str) and value:
        return load_object(Path(base) / value if base is not None else value)
    if not isinstance(value, Mapping):
        raise InputError(
            "object", value, "must be a mapping (shape: ...) or the path of an object file", where
        )
    return parse_object(value, where, base)


def _grasp(
    entry: Any, index: int, source: str, base: Path | None, shared: AnyObject | None
) -> GraspEntry:
    where = f"{source}: grasp {index}"
    name = entry.get("name", f"grasp{index}") if isinstance(entry, dict) else None
    if isinstance(name, str) and name:  # repr: a name holding a line break stays one line
        where = f"{source}: grasp {name!r}"
    check_keys(entry, GRASP_KEYS, where, required=("contacts",))
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", where)
    obj = _object(entry["object"], f"{where}, object", base) if "object" in entry else shared
    contacts = read_contacts(entry["contacts"], where, obj)
    dim = contacts[0].dim
    default = [0.0] * dim if obj is None else np.asarray(obj.centroid, dtype=float)
    center = get_vector(entry, "center", where, dims=(dim,), default=default)
    edges = get_int(
        entry, "friction_edges", where, default=DEFAULT_EDGES, minimum=3, maximum=MAX_EDGES
    )
    grasp = Grasp(tuple(contacts), center=center, friction_edges=edges, name=name, where=where)
    fingers = _fingers(entry["fingers"], where) if "fingers" in entry else ()
    if fingers:
        check_fingers(grasp, fingers, where)
    return GraspEntry(grasp, obj, fingers, where)


def _fingers(entries: Any, where: str) -> tuple[GraspFinger, ...]:
    if not isinstance(entries, list) or not entries:
        raise InputError("fingers", entries, "must be a non-empty list of fingers", where)
    out = []
    for k, entry in enumerate(entries):
        at = f"{where}, finger {k}"
        check_keys(entry, FINGER_KEYS, at, required=("base", "lengths", "angles", "contact"))
        name = entry.get("name", f"finger{k}")
        if not isinstance(name, str) or not name:
            raise InputError("name", name, "must be a non-empty string", at)
        base = get_vector(entry, "base", at, dims=(2,))
        lengths = get_array(entry["lengths"], "lengths", at, ndim=1)
        if lengths.size == 0 or np.any(lengths <= 0):
            raise InputError("lengths", entry["lengths"], "must be a list of lengths > 0", at)
        angles = get_array(entry["angles"], "angles", at, ndim=1)
        if angles.size != lengths.size:
            raise InputError(
                "angles", entry["angles"], f"needs one angle per link ({lengths.size})", at
            )
        contact = entry["contact"]
        if isinstance(contact, bool) or not isinstance(contact, int):
            raise InputError("contact", contact, "must be a contact index (an integer)", at)
        out.append(GraspFinger(PlanarFinger(lengths, base=base), angles, contact, name))
    return tuple(out)


def read_contacts(entries: Any, where: str, obj: AnyObject | None = None) -> list[Contact]:
    """The ``contacts`` list of a file: a non-empty list of contacts, all planar or all
    spatial (:class:`InputError` naming the key and the contact otherwise). With ``obj``,
    points must lie on its surface and a missing ``normal`` is the inward surface normal."""
    if not isinstance(entries, list) or not entries:
        raise InputError("contacts", entries, "must be a non-empty list", where)
    contacts = [_contact(c, i, where, obj) for i, c in enumerate(entries)]
    dim = contacts[0].dim
    for i, c in enumerate(contacts):
        if c.dim != dim:
            raise InputError(
                "point",
                c.point.tolist(),
                f"is {c.dim}-D but contact 0 is {dim}-D (do not mix planar and spatial)",
                f"{where}, contact {i}",
            )
    return contacts


def _contact(entry: Any, index: int, grasp_where: str, obj: AnyObject | None) -> Contact:
    where = f"{grasp_where}, contact {index}"
    check_keys(entry, CONTACT_KEYS, where, required=("point",) if obj else ("point", "normal"))
    model = ContactModel(get_choice(entry, "model", where, [m.value for m in ContactModel], "hard"))
    spec = cone_model(model)
    point = get_vector(entry, "point", where, dims=(2, 3) if obj is None else (obj.dim,))
    if obj is None or entry.get("normal") is not None:
        normal = get_vector(entry, "normal", where, dims=(point.shape[0],))
    if obj is not None:
        surface = surface_normals(obj, point[None])
        if not surface.on_surface[0]:
            raise InputError(
                "point",
                point.tolist(),
                f"is {float(surface.distance[0]):.3g} off the surface of the object "
                f"'{obj.name}' (tolerance {surface.tolerance:.3g})",
                where,
            )
        if entry.get("normal") is None:
            if surface.ambiguous[0]:
                raise InputError(
                    "normal",
                    None,
                    f"is ambiguous at this point (a vertex, edge or rim of the object "
                    f"'{obj.name}'): give it",
                    where,
                )
            normal = np.array(surface.normals[0])
    # what each parameter means, and whether it is required, is the model's (cone_models)
    mu = get_float(entry, "mu", where, default=None if spec.friction else 0.0)
    if spec.torsional:
        torsion = get_float(entry, "torsion", where)
    elif "torsion" in entry:  # whatever its value: the key means nothing here
        raise spec.torsion_error(entry["torsion"], where)
    else:
        torsion = 0.0
    tangent = None
    if entry.get("tangent") is not None:
        tangent = get_vector(entry, "tangent", where, dims=(3,))
    return Contact(
        point=point,
        normal=normal,
        mu=mu,
        model=model,
        torsion=torsion,
        tangent=tangent,
        where=where,
    )
