"""Scene files (YAML or JSON) for ``contactmech simulate``.

Format (SI units, radians; optional keys show their defaults)::

    dimension: 2                    # 2 (this format) or 3 (files.spatial_scene_file)
    timestep: 0.001                 # s, > 0
    duration: 2.0                   # s, >= 0
    gravity: [0, -9.81]             # m/s^2
    restitution_threshold: 0.05     # m/s: restitution only at impacts faster than this
    contact_distance: 0.0001        # m: "in contact" below this signed distance
    baumgarte: 0.2                  # fraction of a penetration removed per step (positions)
    lcp_method: auto                # auto | lemke | enumerate (pgs cannot solve these LCPs)
    lcp_tolerance: 1.0e-5           # largest natural-map residual of a step's answer, (0, 1]
    lcp_max_iterations: 2000        # NSGS sweeps per island and step at most, >= 1
    description: free text
    static:                         # immovable geometry, world coordinates
      - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.5, restitution: 0.0}
      - {type: polygon, vertices: [[x, y], ...], mu: 0.5}
    bodies:
      - name: box                   # required, unique
        shape: {type: box, size: [0.2, 0.1]}   # or {type: circle, radius: r}
                                    # or {type: polygon, vertices: [[x, y], ...]} (convex)
        mass: 1.0                   # kg, > 0 (inertia follows from the shape)
        position: [0, 0.05]         # m, the centroid (polygon vertices are re-centred on it)
        angle: 0.0
        velocity: [1.0, 0.0]
        angular_velocity: 0.0
        mu: 0.5                     # >= 0
        restitution: 0.0            # in [0, 1]
        force: [0, 0]               # N, constant, world frame ...
        force_point: [0, 0]         # ... applied at this body-frame point (from the centroid)
        torque: 0.0                 # N m, constant
      - name: finger                # a kinematic body: prescribed motion, infinite mass
        shape: {type: circle, radius: 0.01}
        kinematic: true
        path: [[0, -0.2, 0.1, 0], [1, 0, 0.1, 0]]   # rows [t, x, y, theta], t increasing

A kinematic body follows its ``path`` (linear between rows, held at the last pose after the
end; :mod:`contactmech.dynamics.kinematic`): it pushes the other bodies, nothing pushes it,
gravity does not act on it, and it does not touch static geometry or other kinematic
bodies. Its pose comes from the path, so ``position``, ``angle``, ``velocity``,
``angular_velocity``, ``force``, ``force_point`` and ``torque`` are errors beside a
``path``; ``mass`` is optional (unused). Without a path it holds ``position`` and ``angle``,
and ``velocity``, ``angular_velocity``, ``force``, ``force_point`` and ``torque`` are errors
(they would have no effect).
    robots:                         # planar arms with controllers: files.robot_file
      - {name: arm, base: [0, 0], links: [{length: 0.5, mass: 1.0}], controller: {...}}

    sensors:                        # force/torque and tactile sensors: files.sensor_file
      - {type: force_torque, body: box, frame: world, noise: [0.05, 0.001]}
      - {type: tactile, link: arm.link1, taxels: 8, spacing: 0.01, noise: 0.01}

``bodies`` may be left out (or empty) when the scene has ``robots``.
Two surfaces in contact use ``mu = sqrt(mu_a mu_b)`` (so a body on geometry with the same
``mu`` sees exactly that ``mu``) and ``restitution = max(e_a, e_b)``. Bodies may overlap at
the start: they are pushed apart at the position level, without gaining speed, and the run
warns once naming them and the depth. Every error (unknown key, NaN, negative mass, unknown
shape, non-convex polygon, ...) is one :class:`~contactmech.errors.InputError` naming the
file, the body and the field.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.control.arm.stability import check_gains
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.kinematic import path_pose, validate_path
from contactmech.dynamics.settings import LCP_MAX_ITERATIONS
from contactmech.dynamics.simulate import Scene
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.stewart_trinkle import BAUMGARTE, RESTITUTION_THRESHOLD
from contactmech.errors import InputError
from contactmech.files.robot_file import robots_from_list
from contactmech.files.sensor_file import sensors_from_list
from contactmech.files.spatial_scene_file import body_head, spatial_scene_from_dict
from contactmech.schema import (
    check_keys,
    get_choice,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
)
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = ["load_planar_scene", "load_scene", "scene_from_dict"]

_TOP = (
    "dimension",
    "timestep",
    "duration",
    "gravity",
    "static",
    "bodies",
    "restitution_threshold",
    "contact_distance",
    "baumgarte",
    "lcp_method",
    "lcp_tolerance",
    "lcp_max_iterations",
    "description",
    "robots",
    "sensors",
)
_BODY = (
    "name",
    "shape",
    "mass",
    "position",
    "angle",
    "velocity",
    "angular_velocity",
    "mu",
    "restitution",
    "force",
    "force_point",
    "torque",
    "kinematic",
    "path",
)
#: Keys a kinematic body with a path may not have (its motion is the path's).
_PRESCRIBED = (
    "position",
    "angle",
    "velocity",
    "angular_velocity",
    "force",
    "force_point",
    "torque",
)
#: Of those, the keys a kinematic body may repeat if they equal its path's pose at ``t = 0``.
_PATH_POSE = ("position", "angle")
_REQUIRED = ("name", "shape", "mass", "position")
_STATIC_KEYS = {
    "halfplane": ("type", "point", "normal", "mu", "restitution"),
    "polygon": ("type", "vertices", "mu", "restitution"),
}


def load_scene(path: str | Path) -> Scene | SpatialScene:
    """Read and validate a scene file (``.yaml``, ``.yml`` or ``.json``); one with
    ``dimension: 3`` reads into a :class:`SpatialScene` (:mod:`.spatial_scene_file`)."""
    p = Path(path)
    return scene_from_dict(read_document(p), where=p.name)


def load_planar_scene(path: str | Path) -> Scene:
    """:func:`load_scene` for callers that need a planar :class:`Scene` (arms, controllers,
    the planar figures): a ``dimension: 3`` file is an InputError naming the file."""
    scene = load_scene(path)
    if not isinstance(scene, Scene):
        raise InputError("dimension", 3, "a planar scene is needed here", Path(path).name)
    return scene


def scene_from_dict(data: Mapping[str, Any], where: str = "scene") -> Scene | SpatialScene:
    """Build a :class:`Scene` from a parsed document (see the module docstring), or a
    :class:`SpatialScene` when it says ``dimension: 3``."""
    if isinstance(data, Mapping) and "dimension" in data:
        dimension = get_int(data, "dimension", where, default=2)
        if dimension == 3:
            return spatial_scene_from_dict(data, where)
        if dimension != 2:
            raise InputError("dimension", data["dimension"], "must be 2 or 3", where)
    check_keys(data, _TOP, where, required=() if data.get("robots") else ("bodies",))
    bodies_raw = data.get("bodies", [])
    if not isinstance(bodies_raw, list) or not (bodies_raw or data.get("robots")):
        raise InputError("bodies", bodies_raw, "must be a non-empty list", where)
    static_raw = data.get("static", [])
    if not isinstance(static_raw, list):
        raise InputError("static", static_raw, "must be a list", where)
    bodies = [_body(item, i, where) for i, item in enumerate(bodies_raw)]
    names = [b.name for b in bodies]
    for name in names:
        if names.count(name) > 1:
            raise InputError("name", name, "body names must be unique", f"{where}: body '{name}'")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise InputError("description", desc, "must be text", where)
    method = data.get("lcp_method", "auto")
    if not isinstance(method, str):
        raise InputError("lcp_method", method, "must be a method name", where)
    try:
        return _scene(data, bodies, static_raw, method, where)
    except InputError as exc:  # the scene's own checks: name the file
        if exc.where and exc.where != "scene" and not exc.where.startswith("scene: sensor"):
            raise
        place = where + exc.where[len("scene") :] if exc.where else where
        raise InputError(exc.field, exc.value, exc.reason, place) from None


def _scene(
    data: Mapping[str, Any], bodies: list[Body], static_raw: list[Any], method: str, where: str
) -> Scene:
    gravity = tuple(get_vector(data, "gravity", where, dims=(2,), default=[0.0, -9.81]))
    robots = robots_from_list(data.get("robots", []), gravity, where)
    timestep = get_float(data, "timestep", where, default=0.001, strictly_positive=True)
    for robot in robots:
        check_gains(robot.controller, timestep, f"{where}: robot '{robot.name}', controller")
    return Scene(
        bodies=tuple(bodies),
        robots=robots,
        static=tuple(_static(item, i, where) for i, item in enumerate(static_raw)),
        timestep=timestep,
        duration=get_float(data, "duration", where, default=1.0, minimum=0.0),
        gravity=gravity,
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
        baumgarte=_fraction(data, "baumgarte", where, BAUMGARTE),
        lcp_method=method,
        lcp_tolerance=data.get("lcp_tolerance", DEFAULT_TOLERANCES.island_residual),
        lcp_max_iterations=data.get("lcp_max_iterations", LCP_MAX_ITERATIONS),
        sensors=sensors_from_list(data.get("sensors", []), where),
    )


def _fraction(data: Mapping[str, Any], key: str, where: str, default: float) -> float:
    x = get_float(data, key, where, default=default, minimum=0.0)
    if x > 1.0:
        raise InputError(key, data[key], "must be <= 1", where)
    return x


def _body(item: Any, index: int, where: str) -> Body:
    name, at, kinematic = body_head(item, index, where)
    if kinematic and "path" in item:
        required: tuple[str, ...] = ("name", "shape", "path")
        _check_path_pose(item, at)
        for key in _PRESCRIBED:
            if key in item and key not in _PATH_POSE:
                raise InputError(key, item[key], "is set by the path of a kinematic body", at)
    else:
        required = ("name", "shape", "position") if kinematic else _REQUIRED
        for key in _PRESCRIBED[2:] if kinematic else ():
            if key in item:
                raise InputError(
                    key,
                    item[key],
                    "has no effect on a kinematic body without a path (it holds its position "
                    "and angle): give it a path",
                    at,
                )
    check_keys(item, _BODY, at, required=required)
    shape = _shape(get_mapping(item, "shape", at), f"{at}, shape")

    def vec(key: str, default: Any = (0.0, 0.0)) -> Any:
        return get_vector(item, key, at, dims=(2,), default=list(default))

    def num(key: str, default: float, **kw: Any) -> float:
        return get_float(item, key, at, default=default, **kw)

    restitution = num("restitution", 0.0, minimum=0.0)
    if restitution > 1.0:
        raise InputError("restitution", restitution, "must be <= 1", at)
    return Body(
        name=name,
        shape=shape,
        mass=get_float(
            item, "mass", at, default=1.0 if kinematic else None, strictly_positive=True
        ),
        position=vec("position"),
        angle=num("angle", 0.0),
        velocity=vec("velocity"),
        angular_velocity=num("angular_velocity", 0.0),
        mu=num("mu", 0.5, minimum=0.0),
        restitution=restitution,
        force=vec("force"),
        force_point=vec("force_point"),
        torque=num("torque", 0.0),
        kinematic=kinematic,
        path=validate_path(item["path"], at) if "path" in item else None,
    )


def _check_path_pose(item: Mapping[str, Any], at: str) -> None:
    """A kinematic body's ``position`` and ``angle``, when given, must be its path's pose at
    ``t = 0`` (:func:`~contactmech.dynamics.kinematic.path_pose`, to 1e-9 relative): the path
    sets them, so a consistent value is accepted and an inconsistent one names both."""
    pose = path_pose(validate_path(item["path"], at), 0.0)
    given = {}
    if "position" in item:
        given["position"] = (get_vector(item, "position", at, dims=(2,)), pose[:2])
    if "angle" in item:
        given["angle"] = (np.array([get_float(item, "angle", at)]), pose[2:])
    for key, (value, expected) in given.items():
        if not np.allclose(value, expected, rtol=1e-9, atol=1e-12):
            shown = expected.tolist() if key == "position" else float(expected[0])
            raise InputError(
                key,
                item[key],
                f"is set by the path of a kinematic body: its pose at t = 0 has {key} {shown}",
                at,
            )


def _circle(data: Mapping[str, Any], where: str) -> Shape:
    return Shape.circle(get_float(data, "radius", where, strictly_positive=True), where)


def _box(data: Mapping[str, Any], where: str) -> Shape:
    size = get_vector(data, "size", where, dims=(2,))
    for x in size:
        if not x > 0:
            raise InputError("size", data["size"], "entries must be > 0", where)
    return Shape.box(float(size[0]), float(size[1]), where)


def _polygon(data: Mapping[str, Any], where: str) -> Shape:
    return Shape.polygon(_points(data, "vertices", where), where)


#: Body shapes of the file: ``type`` -> (its keys, all required; its reader).
_SHAPES: dict[str, tuple[tuple[str, ...], Callable[[Mapping[str, Any], str], Shape]]] = {
    "circle": (("type", "radius"), _circle),
    "box": (("type", "size"), _box),
    "polygon": (("type", "vertices"), _polygon),
}


def _shape(data: Mapping[str, Any], where: str) -> Shape:
    kind = get_choice(data, "type", where, tuple(_SHAPES), default="")
    keys, reader = _SHAPES[kind]
    check_keys(data, keys, where, required=keys)
    return reader(data, where)


def _static(item: Any, index: int, where: str) -> StaticGeometry:
    at = f"{where}: static {index}"
    if not isinstance(item, Mapping):
        raise InputError("static", item, "each static item must be a mapping", at)
    kind = get_choice(item, "type", at, tuple(_STATIC_KEYS), default="")
    at = f"{at} ({kind})"
    required = ("type", "point", "normal") if kind == "halfplane" else ("type", "vertices")
    check_keys(item, _STATIC_KEYS[kind], at, required=required)
    mu = get_float(item, "mu", at, default=0.5, minimum=0.0)
    e = get_float(item, "restitution", at, default=0.0, minimum=0.0)
    if kind == "halfplane":
        return StaticGeometry.halfplane(
            get_vector(item, "point", at, dims=(2,)),
            get_vector(item, "normal", at, dims=(2,)),
            mu,
            e,
            at,
        )
    return StaticGeometry.polygon(_points(item, "vertices", at), mu, e, at)


def _points(data: Mapping[str, Any], key: str, where: str) -> list[list[float]]:
    value = data[key]
    if not isinstance(value, list) or len(value) < 3:
        raise InputError(key, value, "must be a list of at least 3 points [x, y]", where)
    return [get_vector({key: v}, key, where, dims=(2,)).tolist() for v in value]
