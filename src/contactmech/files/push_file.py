"""Push files: a slider, its limit-surface model and a pusher (YAML or JSON).

```yaml
slider:
  shape: {type: box, size: [0.09, 0.09]}   # or {type: circle, radius: R}
                                           # or {type: polygon, vertices: [[x, y], ...]}
  mass: 1.053                              # kg, > 0 (normal force m g, g = STANDARD_GRAVITY)
  mu_ground: 0.35                          # table friction, > 0
  pressure: uniform                        # or {points: [[x, y], ...], weights: [...]}:
                                           # weighted support points (slider frame)
limit_surface: ellipsoid                   # or exact
pusher:
  mu: 0.3                                  # pusher friction, >= 0
  contacts: [[-0.045, 0.02]]               # one or two points on the boundary, slider frame
  velocity: [0.05, 0.0]                    # pusher translation, slider frame at the start
  # force: [2.0, 0.5]                      # or force control (N, slider frame, one contact,
                                           # no velocity, path or duration): reports the
                                           # mode and the slider's unit twist direction
  frame: world                             # optional: keep the velocity constant in the
                                           # world (default) or in the slider frame
  path: [[0, 0, 0], [1, 0.05, 0], [2, 0.05, 0.05]]  # optional: pusher waypoints [t, x, y]
                                           # (world = slider frame at the start); then
                                           # velocity defaults to the first leg's and
                                           # duration to the last time
duration: 2.0                              # optional: simulate a trajectory (s)
timestep: 0.01                             # optional (s), default 0.01
sensors:                                   # optional: force/torque sensors on the pusher
  - {type: force_torque, frame: world, noise: [0.05, 0.001]}   # (files.sensor_file)
```

Box and circle are centred on the slider-frame origin; a polygon's vertices are in the slider
frame. A contact must lie within ``DEFAULT_TOLERANCES.contact_distance`` (1e-4 m) of the
boundary and not at a polygon corner (where the normal is undefined); it is snapped onto the
boundary. For sliders under 1 cm across the distance is 1 % of their size instead, and for
huge ones at least ``1e-12`` of their coordinates (the rounding of the numbers): see
:func:`contact_tolerance`. Unknown keys, NaN, negative numbers and unknown shapes are
:class:`InputError` s naming the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.contact import Contact
from contactmech.dynamics.sensors import ForceTorqueSensor, SensorKind
from contactmech.errors import InputError
from contactmech.files.sensor_file import sensors_from_list
from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceModel,
    limit_surface,
)
from contactmech.pushing.pusher_sensing import PUSHER
from contactmech.pushing.report import PushSetup
from contactmech.pushing.support import (
    SupportKind,
    SupportRegion,
    boundary_projection,
    box_support,
    disk_support,
    point_support,
    polygon_support,
)
from contactmech.pushing.trajectory import PusherFrame
from contactmech.schema import (
    check_keys,
    get_choice,
    get_float,
    get_mapping,
    get_vector,
    read_document,
)
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = ["PushProblem", "Slider", "contact_tolerance", "load_push", "parse_push", "read_slider"]

DEFAULT_TIMESTEP = 0.01
#: Most trajectory steps a push file may ask for, so that a typo in the timestep does not
#: hang (1e5 steps take about 10 s, with either limit surface).
MAX_STEPS = 100_000


@dataclass(frozen=True, eq=False, kw_only=True)
class PushProblem:
    """A validated push file.

    ``shape``: the slider outline (and its support under uniform pressure; ``ls.region``
    is the support actually used, e.g. weighted support points); ``contacts`` and
    ``normals``: ``(k, 2)`` (snapped onto the boundary; normals point into the slider);
    ``velocity``: ``(2,)`` (None under force control); ``duration``: None when no trajectory
    is asked for; ``path``: pusher waypoints ``(K, 3)`` rows ``(t, x, y)`` (world), or None;
    ``force``: the pusher force ``(2,)`` (N, slider frame) under force control, else None.
    :attr:`setup` is the :class:`~contactmech.pushing.PushSetup` to analyse.
    """

    source: str
    shape_type: str
    shape: SupportRegion
    mass: float
    mu_ground: float
    ls: LimitSurface
    mu_pusher: float
    contacts: np.ndarray
    normals: np.ndarray
    velocity: np.ndarray | None
    frame: PusherFrame
    duration: float | None
    timestep: float
    path: np.ndarray | None = None
    force: np.ndarray | None = None
    sensors: tuple[ForceTorqueSensor, ...] = ()

    @property
    def setup(self) -> PushSetup:
        """The :class:`~contactmech.pushing.PushSetup` of this file."""
        contacts = tuple(
            Contact(point=p, normal=n, mu=self.mu_pusher, where=f"{self.source}, contact {i}")
            for i, (p, n) in enumerate(zip(self.contacts, self.normals))
        )
        return PushSetup(
            self.shape,
            self.ls,
            contacts,
            velocity=self.velocity,
            force=self.force,
            frame=self.frame,
            duration=self.duration,
            timestep=self.timestep,
            path=self.path,
            name=self.source,
            sensors=self.sensors,
        )


@dataclass(frozen=True, eq=False)
class Slider:
    """A file's validated ``slider`` block (push, push-plan and push-MPC files share it):
    its outline ``shape`` (of type ``shape_type``), ``mass`` (kg), ``mu_ground`` and the
    ``support`` its pressure acts on; ``where`` names the block in error messages."""

    shape_type: str
    shape: SupportRegion
    mass: float
    mu_ground: float
    support: SupportRegion
    where: str

    def surface(self, model: LimitSurfaceModel) -> LimitSurface:
        """The slider's limit surface under its weight ``m g``, errors named by file key."""
        try:
            return limit_surface(self.support, self.mu_ground, self.mass * STANDARD_GRAVITY, model)
        except InputError as exc:  # name the file's field: the load comes from the mass
            field = {"normal_force": "mass", "support": "pressure"}.get(exc.field, exc.field)
            value = self.mass if field == "mass" else exc.value
            raise InputError(field, value, exc.reason, self.where) from None


def read_slider(top: Mapping[str, Any], source: str) -> Slider:
    """The ``slider`` block of a push-type document ``top`` (keys ``shape``, ``mass``,
    ``mu_ground``, optional ``pressure``)."""
    where = f"{source}: slider"
    slider = check_keys(
        get_mapping(top, "slider", source),
        ("shape", "mass", "mu_ground", "pressure"),
        where,
        required=("shape", "mass", "mu_ground"),
    )
    shape_type, shape = _shape(slider["shape"], where)
    mass = get_float(slider, "mass", where, strictly_positive=True)
    mu_ground = get_float(slider, "mu_ground", where, strictly_positive=True)
    support = _pressure(slider.get("pressure", "uniform"), shape, where)
    return Slider(shape_type, shape, mass, mu_ground, support, where)


def _shape(data: Any, where: str) -> tuple[str, SupportRegion]:
    where = f"{where}, shape"
    if not isinstance(data, dict):
        raise InputError("shape", data, "must be a mapping with a 'type'", where)
    kind = get_choice(data, "type", where, ("box", "circle", "polygon"), default="")
    if kind == "box":
        check_keys(data, ("type", "size"), where, required=("size",))
        size = get_vector(data, "size", where, dims=(2,))
        if np.any(size <= 0):
            raise InputError("size", data["size"], "must be two numbers > 0", where)
        try:
            return kind, box_support(float(size[0]), float(size[1]))
        except InputError as exc:
            raise InputError("size", data["size"], exc.reason, where) from None
    if kind == "circle":
        check_keys(data, ("type", "radius"), where, required=("radius",))
        return kind, disk_support(get_float(data, "radius", where, strictly_positive=True))
    check_keys(data, ("type", "vertices"), where, required=("vertices",))
    raw = data["vertices"]
    if not isinstance(raw, list) or len(raw) < 3:
        raise InputError("vertices", raw, "must be a list of at least 3 [x, y] points", where)
    verts = [get_vector({"vertices": v}, "vertices", where, dims=(2,)) for v in raw]
    try:
        return kind, polygon_support(np.array(verts))
    except InputError as exc:
        raise InputError("vertices", raw, exc.reason, where) from None


def _pressure(data: Any, shape: SupportRegion, where: str) -> SupportRegion:
    """``uniform`` over the outline, or ``{points: [[x, y], ...], weights: [...]}``."""
    here = f"{where}, pressure"
    if data == "uniform":
        return shape
    if not isinstance(data, dict):
        raise InputError("pressure", data, "must be 'uniform' or {points, weights}", where)
    check_keys(data, ("points", "weights"), here, required=("points",))
    raw = data["points"]
    if not isinstance(raw, list) or not raw:
        raise InputError("points", raw, "must be a list of [x, y] support points", here)
    pts = np.array([get_vector({"points": p}, "points", here, dims=(2,)) for p in raw])
    weights = data.get("weights")
    if weights is not None:
        if not isinstance(weights, list) or len(weights) != len(pts):
            raise InputError("weights", weights, f"must be a list of {len(pts)} numbers", here)
        weights = [get_float({"weights": w}, "weights", here, minimum=0.0) for w in weights]
    for i, p in enumerate(pts):
        if boundary_projection(shape, p)[2] > contact_tolerance(shape):
            raise InputError("points", p.tolist(), f"support point {i} is outside the slider", here)
    try:
        return point_support(pts, weights)
    except InputError as exc:
        raise InputError(exc.field, exc.value, exc.reason, here) from None


def _path(pusher: Any, frame: PusherFrame, where: str) -> np.ndarray | None:
    """``path: [[t, x, y], ...]``: pusher waypoints in the world, times increasing from 0."""
    raw = pusher.get("path")
    if raw is None:
        return None
    if frame is not PusherFrame.WORLD:
        raise InputError("frame", frame.value, "a path is given in the world frame", where)
    if not isinstance(raw, list) or len(raw) < 2:
        raise InputError("path", raw, "must be a list of at least two [t, x, y] waypoints", where)
    rows = np.array([get_vector({"path": r}, "path", where, dims=(3,)) for r in raw])
    if rows[0, 0] != 0.0 or np.any(np.diff(rows[:, 0]) <= 0):
        raise InputError("path", raw, "times must start at 0 and increase", where)
    return rows


def contact_tolerance(shape: SupportRegion) -> float:
    """Distance (m) within which a point counts as on the slider's outline ``shape``.

    ``DEFAULT_TOLERANCES.contact_distance`` (1e-4 m), but at most 1 % of the slider's size
    (a 1e-100 m slider is not all boundary) and at least ``1e-12`` of its largest
    coordinate (a 1e140 m slider's points are only known to that).

    >>> from contactmech.pushing.support import box_support
    >>> contact_tolerance(box_support(0.1, 0.1)), contact_tolerance(box_support(2e-4, 2e-4))
    (0.0001, 1.4142135623730952e-06)
    """
    tol = min(DEFAULT_TOLERANCES.contact_distance, 0.01 * shape.size)
    return max(tol, 1e-12 * shape.unit)


def _contact(
    shape: SupportRegion, point: np.ndarray, index: int, where: str
) -> tuple[np.ndarray, np.ndarray]:
    tol = contact_tolerance(shape)
    q, normal, dist = boundary_projection(shape, point)
    here = f"{where}, contact {index}"
    if abs(dist) > tol:
        raise InputError(
            "contacts",
            point.tolist(),
            f"is not on the slider boundary (distance {abs(dist):.3g} m > {tol:g} m)",
            here,
        )
    if shape.kind is SupportKind.POLYGON:
        corner = np.min(np.hypot(*(shape.vertices - q).T))
        if corner <= tol:
            raise InputError(
                "contacts",
                point.tolist(),
                "is at a corner of the slider, where the contact normal is undefined",
                here,
            )
    return q, normal


def _force(pusher: Any, top: Any, contacts: int, where: str) -> np.ndarray | None:
    """``force: [fx, fy]`` (N, slider frame): force control, one contact, no motion keys."""
    if pusher.get("force") is None:
        return None
    force = get_vector(pusher, "force", where, dims=(2,))
    for key, holder in (("velocity", pusher), ("path", pusher), ("duration", top)):
        if holder.get(key) is not None:
            raise InputError(
                key, holder[key], "is for position control: a push file gives force or it", where
            )
    if contacts != 1:
        raise InputError("force", pusher["force"], "force control takes one contact", where)
    return force


def parse_push(data: Any, source: str = "push file") -> PushProblem:
    """Validate a push document (a mapping) and build its :class:`PushProblem`."""
    top = check_keys(
        data,
        ("slider", "limit_surface", "pusher", "duration", "timestep", "sensors"),
        source,
        required=("slider", "pusher"),
    )
    slider = read_slider(top, source)
    shape_type, shape = slider.shape_type, slider.shape
    model = LimitSurfaceModel(
        get_choice(top, "limit_surface", source, ("ellipsoid", "exact"), default="ellipsoid")
    )
    ls = slider.surface(model)
    where = f"{source}: pusher"
    pusher = check_keys(
        get_mapping(top, "pusher", source),
        ("mu", "contacts", "velocity", "force", "frame", "path"),
        where,
        required=("mu", "contacts"),
    )
    mu_p = get_float(pusher, "mu", where, minimum=0.0)
    raw = pusher["contacts"]
    if not isinstance(raw, list) or len(raw) not in (1, 2):
        raise InputError("contacts", raw, "must be a list of one or two [x, y] points", where)
    pts, nrms = [], []
    for i, item in enumerate(raw):
        p = get_vector({"contacts": item}, "contacts", f"{where}, contact {i}", dims=(2,))
        q, nrm = _contact(shape, p, i, where)
        pts.append(q)
        nrms.append(nrm)
    if len(pts) == 2 and float(np.hypot(*(pts[0] - pts[1]))) <= contact_tolerance(shape):
        raise InputError("contacts", raw, "the two contacts coincide", where)
    frame = PusherFrame(get_choice(pusher, "frame", where, ("world", "slider"), default="world"))
    path = _path(pusher, frame, where)
    force = _force(pusher, top, len(pts), where)
    velocity: np.ndarray | None = None
    if force is None and (path is None or pusher.get("velocity") is not None):
        velocity = get_vector(pusher, "velocity", where, dims=(2,))
    elif force is None and path is not None:  # the first leg (world = slider frame at t = 0)
        velocity = (path[1, 1:] - path[0, 1:]) / (path[1, 0] - path[0, 0])
    duration = None if path is None else float(path[-1, 0])
    if top.get("duration") is not None:
        duration = get_float(top, "duration", source, minimum=0.0)
    timestep = get_float(top, "timestep", source, default=DEFAULT_TIMESTEP, strictly_positive=True)
    if duration is not None and duration / timestep > MAX_STEPS:
        raise InputError(
            "timestep", timestep, f"gives more than {MAX_STEPS} steps over {duration:g} s", source
        )
    return PushProblem(
        source=source,
        shape_type=shape_type,
        shape=shape,
        mass=slider.mass,
        mu_ground=slider.mu_ground,
        ls=ls,
        mu_pusher=mu_p,
        contacts=np.array(pts),
        normals=np.array(nrms),
        velocity=velocity,
        frame=frame,
        duration=duration,
        timestep=timestep,
        path=path,
        force=force,
        sensors=pusher_sensors(top, source),
    )


def pusher_sensors(top: Mapping[str, Any], source: str) -> tuple[ForceTorqueSensor, ...]:
    """A push or push-MPC file's ``sensors:``: force/torque sensors on the pusher
    (:mod:`.sensor_file`, ``body: pusher``, the default)."""
    found = sensors_from_list(top.get("sensors", []), source, (SensorKind.FORCE_TORQUE,), PUSHER)
    return tuple(s for s in found if isinstance(s, ForceTorqueSensor))


def load_push(path: str | Path) -> PushProblem:
    """Read and validate a push file (``.yaml``/``.yml``/``.json``)."""
    return parse_push(read_document(path), source=str(path))
