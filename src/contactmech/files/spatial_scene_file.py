"""Scene files in space (``dimension: 3``) for ``contactmech simulate``.

A scene file with ``dimension: 3`` (the default is 2: :mod:`.scene_file`) reads into a
:class:`~contactmech.dynamics.spatial_simulate.SpatialScene`. Format (SI units; optional
keys show their defaults)::

    dimension: 3
    timestep: 0.001
    duration: 1.0
    gravity: [0, 0, -9.81]
    friction: {model: pyramid, edges: 8}    # the inscribed pyramid of `edges` directions,
                                            # or {model: cone}: the exact circular cone
    restitution_threshold: 0.05
    contact_distance: 0.0001
    baumgarte: 0.2
    lcp_method: auto
    description: free text
    static:
      - {type: plane, point: [0, 0, 0], normal: [0, 0, 1], mu: 0.5, restitution: 0.0}
      - {type: box, size: [1, 1, 0.1], position: [0, 0, -0.05], orientation: [1, 0, 0, 0],
         mu: 0.5, restitution: 0.0}              # a fixed box centred on `position`
      - {type: mesh, vertices: [[x, y, z], ...], position: [0, 0, 0],
         orientation: [1, 0, 0, 0], mu: 0.5}     # or file: f.stl (hull: false); the
                                                 # vertices are in the frame that
                                                 # position/orientation place
    bodies:
      - name: box                                  # required, unique
        shape: {type: box, size: [0.1, 0.1, 0.1]}  # or {type: sphere, radius: r},
                                                   # {type: capsule, radius: r, length: l},
                                                   # {type: cylinder, radius: r, length: l},
                                                   # {type: mesh, vertices: [[x, y, z], ...]},
                                                   # {type: mesh, file: f.stl, hull: false},
                                                   # {type: mug, radius: 0.04, height: 0.1,
                                                   #  wall: 0.005, segments: 48,
                                                   #  handle: false} (the shipped cup,
                                                   #  convex pieces),
                                                   # {type: compound, parts: [{shape: {..},
                                                   #  position: [..], orientation: [..]}]}
        mass: 1.0                                  # kg; inertia from the shape
        position: [0, 0, 0.05]                     # m, the centre of mass
        orientation: [1, 0, 0, 0]                  # quaternion w, x, y, z (normalised)
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]                # rad/s, world frame
        mu: 0.5
        restitution: 0.0
        force: [0, 0, 0]                           # N, constant, at the centre of mass
        torque: [0, 0, 0]                          # N m, constant, world frame
      - name: finger                               # prescribed motion, infinite mass
        shape: {type: sphere, radius: 0.01}
        kinematic: true
        path: [[0, -0.2, 0, 0.01, 1, 0, 0, 0], [2, 0, 0, 0.01, 1, 0, 0, 0]]
                                                   # rows [t, x, y, z, qw, qx, qy, qz]

``friction: {model: cone}`` takes no ``edges`` (an error beside it). A mesh must be convex
(``hull: true`` simulates a non-convex mesh's convex hull; no decomposition is made): a
non-convex solid is a ``compound`` of convex parts (each placed in the body's frame; uniform
density, the parts must not overlap), as the ``mug`` is
(:mod:`contactmech.dynamics.spatial_mug`). A compound's or a mug's ``position`` is its
centre of mass.
A kinematic body follows its ``path`` (:mod:`contactmech.dynamics.spatial_kinematic`), so
its ``position``, ``orientation``, velocities, ``force`` and ``torque`` are errors beside one;
``mass`` is optional for it. Every pair of shapes meets
(:mod:`contactmech.dynamics.spatial_collision`). Every error names the file, the body and
the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_mug import mug_shape
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.spatial_step import DEFAULT_FRICTION_EDGES, FrictionModel
from contactmech.dynamics.stewart_trinkle import BAUMGARTE, RESTITUTION_THRESHOLD
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_float, get_int, get_mapping, get_vector
from contactmech.spatial import quaternion_to_matrix
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = ["body_head", "spatial_scene_from_dict"]

_TOP = (
    "dimension",
    "timestep",
    "duration",
    "gravity",
    "friction",
    "static",
    "bodies",
    "restitution_threshold",
    "contact_distance",
    "baumgarte",
    "lcp_method",
    "description",
)
_BODY = (
    "name",
    "shape",
    "mass",
    "position",
    "orientation",
    "velocity",
    "angular_velocity",
    "mu",
    "restitution",
    "force",
    "torque",
    "kinematic",
    "path",
)
#: Keys a kinematic body with a path may not have (its motion is the path's).
_PRESCRIBED = ("position", "orientation", "velocity", "angular_velocity", "force", "torque")
_SHAPES = {
    "sphere": ("type", "radius"),
    "box": ("type", "size"),
    "capsule": ("type", "radius", "length"),
    "cylinder": ("type", "radius", "length"),
    "mesh": ("type", "file", "vertices", "hull"),
    "mug": ("type", "radius", "height", "wall", "segments", "handle"),
    "compound": ("type", "parts"),
}
_PLACED = ("type", "position", "orientation", "mu", "restitution")
_STATICS = {
    "plane": ("type", "point", "normal", "mu", "restitution"),
    "box": (*_PLACED, "size"),
    "mesh": (*_PLACED, "file", "vertices", "hull"),
}


def spatial_scene_from_dict(data: Mapping[str, Any], where: str = "scene") -> SpatialScene:
    """Build a :class:`SpatialScene` from a parsed document (module docstring)."""
    check_keys(data, _TOP, where, required=("bodies",))
    bodies_raw = data.get("bodies")
    if not isinstance(bodies_raw, list) or not bodies_raw:
        raise InputError("bodies", bodies_raw, "must be a non-empty list", where)
    static_raw = data.get("static", [])
    if not isinstance(static_raw, list):
        raise InputError("static", static_raw, "must be a list", where)
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise InputError("description", desc, "must be text", where)
    method = data.get("lcp_method", "auto")
    if not isinstance(method, str):
        raise InputError("lcp_method", method, "must be a method name", where)
    bodies = [_body(item, i, where) for i, item in enumerate(bodies_raw)]
    statics = [_static(item, i, where) for i, item in enumerate(static_raw)]
    baumgarte = get_float(data, "baumgarte", where, default=BAUMGARTE, minimum=0.0)
    if baumgarte > 1.0:
        raise InputError("baumgarte", baumgarte, "must be <= 1", where)
    edges, model = _friction(data, where)
    try:
        return SpatialScene(
            bodies,
            statics,
            timestep=get_float(data, "timestep", where, default=0.001, strictly_positive=True),
            duration=get_float(data, "duration", where, default=1.0, minimum=0.0),
            gravity=tuple(get_vector(data, "gravity", where, dims=(3,), default=[0, 0, -9.81])),
            friction_edges=edges,
            friction_model=model,
            restitution_threshold=get_float(
                data, "restitution_threshold", where, default=RESTITUTION_THRESHOLD, minimum=0.0
            ),
            contact_distance=get_float(
                data,
                "contact_distance",
                where,
                default=DEFAULT_TOLERANCES.contact_distance,
                minimum=0.0,
            ),
            baumgarte=baumgarte,
            lcp_method=method,
        )
    except InputError as exc:  # the scene's own checks: name the file
        if exc.where and exc.where not in ("scene", "scene: friction"):
            raise
        raise InputError(exc.field, exc.value, exc.reason, where) from None


def _friction(data: Mapping[str, Any], where: str) -> tuple[int, FrictionModel]:
    if "friction" not in data:
        return DEFAULT_FRICTION_EDGES, FrictionModel.PYRAMID
    at = f"{where}: friction"
    spec = get_mapping(data, "friction", where)
    model = spec.get("model", "pyramid")
    if model not in tuple(m.value for m in FrictionModel):
        names = ", ".join(m.value for m in FrictionModel)
        raise InputError("model", model, f"must be one of {names}", at)
    if model == FrictionModel.CONE.value:
        check_keys(spec, ("model",), at)
        return DEFAULT_FRICTION_EDGES, FrictionModel.CONE
    check_keys(spec, ("model", "edges"), at)
    edges = get_int(spec, "edges", at, default=DEFAULT_FRICTION_EDGES, minimum=3)
    return edges, FrictionModel.PYRAMID


def _flag(data: Mapping[str, Any], key: str, where: str) -> bool:
    value = data.get(key, False)
    if not isinstance(value, bool):
        raise InputError(key, value, "must be true or false", where)
    return value


def _shape(data: Mapping[str, Any], where: str) -> SpatialShape:
    kind = data.get("type")
    if kind not in _SHAPES:
        raise InputError("type", kind, f"must be one of {', '.join(_SHAPES)}", where)
    if kind == "mesh":
        return _mesh(data, where)
    if kind == "mug":
        check_keys(data, _SHAPES[kind], where)
        return mug_shape(
            get_float(data, "radius", where, default=0.04, strictly_positive=True),
            get_float(data, "height", where, default=0.1, strictly_positive=True),
            get_float(data, "wall", where, default=0.005, strictly_positive=True),
            get_int(data, "segments", where, default=48, minimum=3),
            where,
            handle=_flag(data, "handle", where),
        )
    if kind == "compound":
        return _compound(data, where)
    check_keys(data, _SHAPES[kind], where, required=_SHAPES[kind])
    if kind == "sphere":
        return SpatialShape.sphere(get_float(data, "radius", where, strictly_positive=True), where)
    if kind == "box":
        return SpatialShape.box(get_vector(data, "size", where, dims=(3,)), where)
    radius = get_float(data, "radius", where, strictly_positive=True)
    length = get_float(data, "length", where, strictly_positive=True)
    build = SpatialShape.capsule if kind == "capsule" else SpatialShape.cylinder
    return build(radius, length, where)


def _compound(data: Mapping[str, Any], where: str) -> SpatialShape:
    """``{type: compound, parts: [{shape, position, orientation}, ...]}``: convex shapes
    placed in the body's frame (:meth:`SpatialShape.compound`)."""
    check_keys(data, _SHAPES["compound"], where, required=_SHAPES["compound"])
    raw = data["parts"]
    if not isinstance(raw, list) or not raw:
        raise InputError("parts", raw, "must be a non-empty list", where)
    parts = []
    for k, item in enumerate(raw):
        at = f"{where} part {k}"
        if not isinstance(item, Mapping):
            raise InputError("parts", item, "each part must be a mapping", at)
        check_keys(item, ("shape", "position", "orientation"), at, required=("shape",))
        shape = _shape(get_mapping(item, "shape", at), at)
        q = get_vector(item, "orientation", at, dims=(4,), default=[1.0, 0.0, 0.0, 0.0])
        if float(np.linalg.norm(q)) <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("orientation", list(q), "must be a nonzero quaternion", at)
        turn = quaternion_to_matrix(np.asarray(q) / np.linalg.norm(q))
        position = get_vector(item, "position", at, dims=(3,), default=[0.0, 0.0, 0.0])
        parts.append((shape, np.asarray(position) + turn @ shape.offset, turn))
    return SpatialShape.compound(parts, where)


def _mesh(data: Mapping[str, Any], where: str) -> SpatialShape:
    """``{type: mesh, file: PATH | vertices: [[x, y, z], ...], hull: false}``: a convex mesh
    (a file trimesh reads, relative to the working directory) or the hull of the vertices."""
    check_keys(data, _SHAPES["mesh"], where)
    if ("file" in data) == ("vertices" in data):
        raise InputError("file", data.get("file"), "give exactly one of file and vertices", where)
    hull = _flag(data, "hull", where)
    if "vertices" in data:
        return SpatialShape.mesh(data["vertices"], where=where)
    import trimesh

    name = data["file"]
    if not isinstance(name, str):
        raise InputError("file", name, "must be a path", where)
    try:
        solid = trimesh.load(name, force="mesh")
    except Exception as exc:  # missing, unreadable or not a mesh
        raise InputError("file", name, f"cannot be read as a mesh ({exc})", where) from None
    if not isinstance(solid, trimesh.Trimesh):
        raise InputError("file", name, "holds no triangle mesh", where)
    return SpatialShape.mesh(solid.vertices, solid.faces, hull=hull, where=where)


def body_head(item: Any, index: int, where: str) -> tuple[str, str, bool]:
    """The keys every scene body starts with, planar (:mod:`.scene_file`) or spatial:
    ``(name, at, kinematic)`` with ``at`` the body's place for error messages. ``item`` must
    be a mapping with a non-empty ``name``; ``kinematic`` a boolean (default false); a
    ``path`` needs it.

    >>> body_head({"name": "box", "kinematic": True, "path": []}, 0, "s.yaml")
    ('box', "s.yaml: body 'box'", True)
    """
    if not isinstance(item, Mapping):
        raise InputError("bodies", item, "each body must be a mapping", f"{where}: body {index}")
    name = item.get("name")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "is required (a non-empty text)", f"{where}: body {index}")
    at = f"{where}: body '{name}'"
    kinematic = item.get("kinematic", False)
    if not isinstance(kinematic, bool):
        raise InputError("kinematic", kinematic, "must be true or false", at)
    if "path" in item and not kinematic:
        raise InputError("path", "...", "needs kinematic: true", at)
    return name, at, kinematic


def _body(item: Any, index: int, where: str) -> SpatialBody:
    name, at, kinematic = body_head(item, index, where)
    required: tuple[str, ...] = ("name", "shape", "mass", "position")
    if kinematic:
        required = ("name", "shape", "path") if "path" in item else ("name", "shape", "position")
        for key in _PRESCRIBED if "path" in item else ():
            if key in item:
                raise InputError(key, item[key], "is set by the path of a kinematic body", at)
    check_keys(item, _BODY, at, required=required)
    shape = _shape(get_mapping(item, "shape", at), f"{at}, shape")

    def vec(key: str, default: Any) -> Any:
        return get_vector(item, key, at, dims=(len(default),), default=list(default))

    fields = dict(
        name=name,
        shape=shape,
        mass=get_float(
            item, "mass", at, default=1.0 if kinematic else None, strictly_positive=True
        ),
        position=vec("position", (0.0, 0.0, 0.0)),
        orientation=vec("orientation", (1.0, 0.0, 0.0, 0.0)),
        velocity=vec("velocity", (0.0, 0.0, 0.0)),
        angular_velocity=vec("angular_velocity", (0.0, 0.0, 0.0)),
        mu=get_float(item, "mu", at, default=0.5, minimum=0.0),
        restitution=get_float(item, "restitution", at, default=0.0, minimum=0.0),
        force=vec("force", (0.0, 0.0, 0.0)),
        torque=vec("torque", (0.0, 0.0, 0.0)),
        kinematic=kinematic,
        path=item.get("path"),
    )
    try:
        return SpatialBody(**fields)
    except InputError as exc:  # the body's own checks: name the file
        raise InputError(exc.field, exc.value, exc.reason, at) from None


def _static(item: Any, index: int, where: str) -> SpatialStatic:
    at = f"{where}: static {index}"
    if not isinstance(item, Mapping):
        raise InputError("static", item, "each static item must be a mapping", at)
    kind = item.get("type")
    if kind not in _STATICS:
        raise InputError("type", kind, f"must be one of {', '.join(_STATICS)}", at)
    check_keys(item, _STATICS[kind], at, required=("type", "size") if kind == "box" else ())
    mu = get_float(item, "mu", at, default=0.5, minimum=0.0)
    restitution = get_float(item, "restitution", at, default=0.0, minimum=0.0)
    if kind == "plane":
        return SpatialStatic.plane(
            get_vector(item, "point", at, dims=(3,), default=[0.0, 0.0, 0.0]),
            get_vector(item, "normal", at, dims=(3,), default=[0.0, 0.0, 1.0]),
            mu,
            restitution,
            at,
        )
    if kind == "box":
        shape = SpatialShape.box(get_vector(item, "size", at, dims=(3,)), at)
    else:
        shape = _mesh({k: item[k] for k in ("type", "file", "vertices", "hull") if k in item}, at)
    return SpatialStatic.solid(
        shape,
        get_vector(item, "position", at, dims=(3,), default=[0.0, 0.0, 0.0]),
        get_vector(item, "orientation", at, dims=(4,), default=[1.0, 0.0, 0.0, 0.0]),
        mu,
        restitution,
        at,
    )
