"""Push–grasp task files (``problem: push_grasp``): an object on the table, a parallel-jaw
gripper, the object's pose and its uncertainty, obstacles.

```yaml
problem: push_grasp
slider:                                   # the object, as in a push file
  shape: {type: box, size: [0.14, 0.06]}  # box or convex polygon (m)
  mass: 0.5                               # kg
  mu_ground: 0.35                         # object–table friction
  pressure: uniform
pose: [0.0, 0.0, 0.0]                     # x, y, theta of the slider frame (m, m, rad)
uncertainty: [0.02, 0.02, 0.2618]         # optional: ± bounds of the pose (default 0)
gripper:
  max_opening: 0.08                       # between the fingers' inner faces (m)
  finger: [0.01, 0.04]                    # finger width (closing axis) and length (m)
  mu: 0.5                                 # finger–object friction
  yaw: [1.2, 1.9]                         # optional: reachable hand angles (rad, world)
  speed: 0.05                             # optional: hand speed when pushing (m/s)
obstacles:                                # optional, world frame, as in a push-plan file
  - {type: polygon, vertices: [[0.3, -0.2], [0.32, -0.2], [0.32, 0.2], [0.3, 0.2]]}
clearance: 0.002                          # optional: distance kept from obstacles (m)
capture: 0.99                             # optional: fraction of the uncertainty a grasp
                                          # must capture
samples: 200                              # optional: Monte Carlo samples of the planner
seed: 0
timestep: 0.002                           # optional: step of the Stewart–Trinkle replay (s)
```

The hand's angle is that of its closing axis (the fingers point along the axis turned by
+90°; :mod:`contactmech.planning.push_grasp.gripper`). Unknown keys, NaN and out-of-range
numbers are :class:`~contactmech.errors.InputError` s naming the field. The reader returns a
:class:`~contactmech.planning.push_grasp.plan.PushGraspProblem`, planned by
:func:`~contactmech.planning.push_grasp.plan.plan_push_grasp`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files.push_file import read_slider
from contactmech.files.push_plan_file import _obstacle
from contactmech.planning.push.primitives import slider_faces
from contactmech.planning.push_grasp.gripper import ParallelJawGripper
from contactmech.planning.push_grasp.plan import PushGraspProblem
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.report import PushSetup
from contactmech.schema import (
    check_keys,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
)

__all__ = ["load_push_grasp", "parse_push_grasp", "read_problem"]

KEYS = (
    "problem",
    "slider",
    "pose",
    "uncertainty",
    "gripper",
    "obstacles",
    "clearance",
    "capture",
    "samples",
    "seed",
    "timestep",
)
#: Most Monte Carlo samples the planner's checks may take.
MAX_SAMPLES = 100_000


def _gripper(top: Any, source: str) -> ParallelJawGripper:
    where = f"{source}: gripper"
    data = check_keys(
        get_mapping(top, "gripper", source),
        ("max_opening", "finger", "mu", "yaw", "speed"),
        where,
        required=("max_opening", "finger", "mu"),
    )
    finger = get_vector(data, "finger", where, dims=(2,))
    if np.any(finger <= 0):
        raise InputError("finger", data["finger"], "must be [width, length], both > 0", where)
    yaw = (-math.pi, math.pi)
    if data.get("yaw") is not None:
        raw = get_vector(data, "yaw", where, dims=(2,))
        if not raw[0] <= raw[1]:
            raise InputError("yaw", data["yaw"], "must be [low, high] with low <= high", where)
        yaw = (float(raw[0]), float(raw[1]))
    return ParallelJawGripper(
        max_opening=get_float(data, "max_opening", where, strictly_positive=True),
        finger_width=float(finger[0]),
        finger_length=float(finger[1]),
        mu=get_float(data, "mu", where, minimum=0.0),
        yaw=yaw,
        speed=get_float(data, "speed", where, default=0.05, strictly_positive=True),
    )


def parse_push_grasp(data: Any, source: str = "push-grasp file") -> PushGraspProblem:
    """Validate a push–grasp document (a mapping) and build its problem."""
    if isinstance(data, dict) and data.get("problem", "push_grasp") != "push_grasp":
        raise InputError("problem", data["problem"], "must be push_grasp in this file", source)
    top = check_keys(data, KEYS, source, required=("slider", "pose", "gripper"))
    slider = read_slider(top, source)
    try:
        faces = slider_faces(slider.shape)
    except InputError as exc:
        raise InputError("shape", exc.value, exc.reason, slider.where) from None
    gripper = _gripper(top, source)
    first = next(iter(faces.values()))
    contact = Contact(point=first.midpoint, normal=first.normal, mu=gripper.mu, where=source)
    setup = PushSetup(
        slider.shape,
        slider.surface(LimitSurfaceModel.EXACT),
        (contact,),
        velocity=gripper.speed * first.normal,
        name=source,
        timestep=1.0,
    )
    pose = get_vector(top, "pose", source, dims=(3,))
    uncertainty = np.zeros(3)
    if top.get("uncertainty") is not None:
        uncertainty = get_vector(top, "uncertainty", source, dims=(3,))
        if np.any(uncertainty < 0) or uncertainty[2] >= math.pi / 2:
            raise InputError(
                "uncertainty",
                top["uncertainty"],
                "must be [dx, dy, dtheta] >= 0 with dtheta < pi/2 rad",
                source,
            )
    raw = top.get("obstacles") or []
    if not isinstance(raw, list):
        raise InputError("obstacles", raw, "must be a list of obstacles", source)
    capture = get_float(top, "capture", source, default=0.99, strictly_positive=True)
    if capture > 1:
        raise InputError("capture", top["capture"], "must be in (0, 1]", source)
    return PushGraspProblem(
        source=source,
        setup=setup,
        mass=slider.mass,
        pose=pose,
        uncertainty=uncertainty,
        gripper=gripper,
        obstacles=tuple(_obstacle(item, i, source) for i, item in enumerate(raw)),
        clearance=get_float(top, "clearance", source, default=0.002, strictly_positive=True),
        capture=capture,
        samples=get_int(top, "samples", source, default=200, minimum=1, maximum=MAX_SAMPLES),
        seed=get_int(top, "seed", source, default=0, minimum=0),
        timestep=get_float(top, "timestep", source, default=0.002, strictly_positive=True),
    )


def read_problem(data: Any, source: str) -> PushGraspProblem:
    """Read a ``problem: push_grasp`` plan file (the plan_file reader protocol)."""
    return parse_push_grasp(data, source)


def load_push_grasp(path: str | Path) -> PushGraspProblem:
    """Read and validate a push–grasp file (``.yaml``/``.yml``/``.json``)."""
    return parse_push_grasp(read_document(path), source=str(path))
