"""Push-plan files: a push file's slider and pusher, a start and a goal pose, obstacles.

```yaml
problem: push                              # optional: lets `contactmech plan` read the file
slider:                                    # as in a push file (contactmech.files.push_file)
  shape: {type: box, size: [0.09, 0.09]}   # box or polygon (planning needs named faces)
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
limit_surface: exact                       # the surface planned with (default exact; the
                                           # replay always uses the exact one)
pusher:
  mu: 0.3                                  # pusher friction, > 0
  face: left                               # one of left, right, top, bottom; or
  # faces: [left, right, top, bottom]      # the faces allowed (default: every face)
  speed: 0.05                              # optional: pusher speed (m/s), default 0.05
start: [0.0, 0.0, 0.0]                     # x, y, theta (m, m, rad), world
goal: [0.45, 0.1, 0.5]
obstacles:                                 # optional, world frame
  - {type: circle, center: [0.22, 0.0], radius: 0.05}
  - {type: polygon, vertices: [[0.3, 0.2], [0.4, 0.2], [0.4, 0.3]]}
timestep: 0.05                             # optional: longest sampling interval of the plan (s)
clearance: 0.001                           # optional: distance kept from obstacles (m),
                                           # default 1 % of the slider's size
```

A ``face`` (or every entry of ``faces``) must be an edge of the slider facing that way (see
:func:`~contactmech.planning.push.primitives.slider_faces`); ``face: left`` keeps the plan on
that face. Unknown keys, NaN and out-of-range numbers are :class:`InputError` s naming the
field. The reader returns a :class:`~contactmech.planning.push.plan.PushPlanProblem`;
:func:`~contactmech.planning.push.plan.plan_pushes` plans it (both importable from here too,
where they were first).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files.push_file import read_slider
from contactmech.planning.obstacles import CircleObstacle, Obstacle, PolygonObstacle
from contactmech.planning.push.plan import PushPlanProblem, plan_pushes
from contactmech.planning.push.primitives import FACE_NAMES, slider_faces
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.report import PushSetup
from contactmech.schema import (
    check_keys,
    get_array,
    get_choice,
    get_float,
    get_mapping,
    get_vector,
    read_document,
)

__all__ = ["PushPlanProblem", "load_push_plan", "parse_push_plan", "plan_pushes", "read_problem"]

DEFAULT_SPEED = 0.05
DEFAULT_TIMESTEP = 0.05


def _obstacle(item: Any, index: int, where: str) -> Obstacle:
    here = f"{where}, obstacle {index}"
    if not isinstance(item, dict):
        raise InputError("obstacles", item, "each obstacle must be a mapping with a 'type'", where)
    kind = get_choice(item, "type", here, ("circle", "polygon"), default="")
    try:
        if kind == "circle":
            check_keys(item, ("type", "center", "radius"), here, required=("center", "radius"))
            return CircleObstacle(
                get_vector(item, "center", here, dims=(2,)),
                get_float(item, "radius", here, strictly_positive=True),
            )
        check_keys(item, ("type", "vertices"), here, required=("vertices",))
        return PolygonObstacle(get_array(item["vertices"], "vertices", here, ndim=2))
    except InputError as exc:
        if exc.where:
            raise
        raise InputError(exc.field, exc.value, exc.reason, here) from None


def _faces(pusher: Any, where: str) -> tuple[str, ...] | None:
    if "face" in pusher and "faces" in pusher:
        raise InputError("faces", pusher["faces"], "give face or faces, not both", where)
    if "face" in pusher:
        face = pusher["face"]
        if not isinstance(face, str) or face not in FACE_NAMES:
            raise InputError(
                "face", face, f"must be one of {', '.join(FACE_NAMES)} for planning", where
            )
        return (face,)
    if "faces" not in pusher:
        return None
    raw = pusher["faces"]
    if not isinstance(raw, list) or not raw:
        raise InputError("faces", raw, "must be a list of face names", where)
    for face in raw:
        if not isinstance(face, str) or face not in FACE_NAMES:
            raise InputError("faces", face, f"must be one of {', '.join(FACE_NAMES)}", where)
    return tuple(dict.fromkeys(raw))


def parse_push_plan(data: Any, source: str = "push-plan file") -> PushPlanProblem:
    """Validate a push-plan document (a mapping) and build its :class:`PushPlanProblem`."""
    if isinstance(data, dict) and data.get("problem", "push") != "push":
        raise InputError("problem", data["problem"], "must be push in a push-plan file", source)
    top = check_keys(
        data,
        (
            "problem",
            "slider",
            "limit_surface",
            "pusher",
            "start",
            "goal",
            "obstacles",
            "timestep",
            "clearance",
        ),
        source,
        required=("slider", "pusher", "start", "goal"),
    )
    slider = read_slider(top, source)
    shape = slider.shape
    model = LimitSurfaceModel(
        get_choice(top, "limit_surface", source, ("ellipsoid", "exact"), default="exact")
    )
    ls = slider.surface(model)
    try:
        available = slider_faces(shape)
    except InputError as exc:
        field = "shape" if exc.field == "slider" else exc.field
        raise InputError(field, exc.value, exc.reason, slider.where) from None
    where = f"{source}: pusher"
    pusher = check_keys(
        get_mapping(top, "pusher", source),
        ("mu", "face", "faces", "speed"),
        where,
        required=("mu",),
    )
    mu_p = get_float(pusher, "mu", where, strictly_positive=True)
    faces = _faces(pusher, where) or tuple(available)
    for face in faces:
        if face not in available:
            raise InputError("faces", face, "the slider has no edge facing that way", where)
    speed = get_float(pusher, "speed", where, default=DEFAULT_SPEED, strictly_positive=True)
    first = available[faces[0]]
    contact = Contact(point=first.midpoint, normal=first.normal, mu=mu_p, where=where)
    setup = PushSetup(
        shape, ls, (contact,), velocity=speed * first.normal, name=source, timestep=1.0
    )
    start = get_vector(top, "start", source, dims=(3,))
    goal = get_vector(top, "goal", source, dims=(3,))
    raw = top.get("obstacles") or []
    if not isinstance(raw, list):
        raise InputError("obstacles", raw, "must be a list of obstacles", source)
    obstacles = tuple(_obstacle(item, i, source) for i, item in enumerate(raw))
    timestep = get_float(top, "timestep", source, default=DEFAULT_TIMESTEP, strictly_positive=True)
    clearance = None
    if top.get("clearance") is not None:
        clearance = get_float(top, "clearance", source, strictly_positive=True)
    return PushPlanProblem(
        source=source,
        setup=setup,
        start=start,
        goal=goal,
        faces=faces,
        obstacles=obstacles,
        speed=speed,
        timestep=timestep,
        clearance=clearance,
        model=model,
    )


def read_problem(data: Any, source: str) -> PushPlanProblem:
    """Read a ``problem: push`` plan file (the plan_file reader protocol): a push-plan file."""
    return parse_push_plan(data, source)


def load_push_plan(path: str | Path) -> PushPlanProblem:
    """Read and validate a push-plan file (``.yaml``/``.yml``/``.json``)."""
    return parse_push_plan(read_document(path), source=str(path))
