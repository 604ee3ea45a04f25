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
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from contactmech.cone_models import ContactModel, cone_model
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files._schema import (
    check_keys,
    get_choice,
    get_float,
    get_int,
    get_vector,
    read_document,
)
from contactmech.friction import DEFAULT_EDGES, MAX_EDGES
from contactmech.grasp.model import Grasp

__all__ = ["grasps_from_data", "load_grasps", "read_contacts"]

GRASP_KEYS = ("name", "center", "friction_edges", "contacts")
CONTACT_KEYS = ("point", "normal", "mu", "model", "torsion", "tangent")


def load_grasps(path: str | Path) -> list[Grasp]:
    """Read every grasp of a grasp file (``.yaml``, ``.yml`` or ``.json``).

    Raises :class:`~contactmech.errors.ContactMechError` naming the file, grasp, contact
    index and field for any problem.
    """
    data = read_document(path)
    return grasps_from_data(data, source=str(path))


def grasps_from_data(data: Mapping[str, Any], source: str = "<data>") -> list[Grasp]:
    """Build grasps from an already-parsed document (the mapping with key ``grasps``)."""
    check_keys(data, ("grasps",), source, required=("grasps",))
    entries = data["grasps"]
    if not isinstance(entries, list) or not entries:
        raise InputError("grasps", entries, "must be a non-empty list of grasps", source)
    grasps = []
    names: set[str] = set()
    for index, entry in enumerate(entries):
        grasp = _grasp(entry, index, source)
        if grasp.name in names:
            raise InputError(
                "name", grasp.name, "is used by two grasps", f"{source}: grasp {index}"
            )
        names.add(grasp.name)
        grasps.append(grasp)
    return grasps


def _grasp(entry: Any, index: int, source: str) -> Grasp:
    where = f"{source}: grasp {index}"
    name = entry.get("name", f"grasp{index}") if isinstance(entry, dict) else None
    if isinstance(name, str) and name:  # repr: a name holding a line break stays one line
        where = f"{source}: grasp {name!r}"
    check_keys(entry, GRASP_KEYS, where, required=("contacts",))
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", where)
    contacts = read_contacts(entry["contacts"], where)
    dim = contacts[0].dim
    center = get_vector(entry, "center", where, dims=(dim,), default=[0.0] * dim)
    edges = get_int(
        entry, "friction_edges", where, default=DEFAULT_EDGES, minimum=3, maximum=MAX_EDGES
    )
    return Grasp(tuple(contacts), center=center, friction_edges=edges, name=name, where=where)


def read_contacts(entries: Any, where: str) -> list[Contact]:
    """The ``contacts`` list of a file: a non-empty list of contacts, all planar or all
    spatial (:class:`InputError` naming the key and the contact otherwise)."""
    if not isinstance(entries, list) or not entries:
        raise InputError("contacts", entries, "must be a non-empty list", where)
    contacts = [_contact(c, i, where) for i, c in enumerate(entries)]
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


def _contact(entry: Any, index: int, grasp_where: str) -> Contact:
    where = f"{grasp_where}, contact {index}"
    check_keys(entry, CONTACT_KEYS, where, required=("point", "normal"))
    model = ContactModel(get_choice(entry, "model", where, [m.value for m in ContactModel], "hard"))
    spec = cone_model(model)
    point = get_vector(entry, "point", where)
    normal = get_vector(entry, "normal", where, dims=(point.shape[0],))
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
