"""Push-MPC files: a push file's slider and pusher face, a reference, the controller, the plant.

```yaml
slider:                                    # as in a push file (contactmech.files.push_file)
  shape: {type: box, size: [0.09, 0.09]}   # box or polygon
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
pusher:
  mu: 0.3
  face: left                               # left, right, top, bottom, or a point [x, y] on
                                           # the boundary (its edge is the face)
reference: {type: line, speed: 0.05, heading: 0.0}
  # or {type: figure8, radius: 0.15, speed: 0.05}      (optional heading, default 0)
  # or {type: plan, goal: [x, y, theta]}               (contactmech.planning.plan_push on
  #                                                     this face, from the origin pose)
initial_offset: [0.0, 0.0, 0.2618, 0.0]    # x, y, theta, p_y from the reference's start
plant: exact                               # or ellipsoid (the controller always uses the
                                           # ellipsoid)
mpc: {method: fom, horizon: 35, dt: 0.03, Q: [30, 30, 1, 0], Q_N: [6000, 6000, 200, 0],
      R: [0.5, 0.5, 0.005]}                # every key optional (these are the defaults);
                                           # also v_max (m/s, default 0.1)
duration: 10.0                             # s
noise: [0.0, 0.0, 0.0]                     # optional: std of the measured x, y, theta
seed: 0                                    # optional: the noise's seed
sensors: [{type: force_torque, noise: 0.05}] # optional: force/torque sensors on the pusher
```

The reader returns a :class:`~contactmech.control.push.task.PushMPCProblem`;
:func:`~contactmech.control.push.task.run_push_mpc` runs it (``PushMPCProblem``,
``run_push_mpc`` and ``control_steps`` are importable from here too, where they were first).

``limit_surface`` (the push file's key) is accepted as the default of ``plant``. ``p_y`` is the
contact's offset along the face from the point in line with the centre of friction
(:func:`~contactmech.pushing.pusher_slider.face_of`). A ``pusher.face`` point puts the
starting contact there (its offset is added to ``initial_offset``'s ``p_y``). Unknown keys
(``pusher.velocity``, ``timestep``: the MPC's ``dt`` is the step) are :class:`InputError` s.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from contactmech.control.push.mpc import MPCMethod, MPCSettings
from contactmech.control.push.task import PushMPCProblem, control_steps, run_push_mpc
from contactmech.errors import InputError
from contactmech.files.push_file import pusher_sensors, read_slider
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.schema import (
    check_keys,
    get_choice,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
)

__all__ = ["PushMPCProblem", "control_steps", "load_push_mpc", "parse_push_mpc", "run_push_mpc"]

#: Most control steps a file may ask for (a typo in ``duration`` must not hang).
MAX_STEPS = 20_000


def _reference(data: Any, where: str) -> dict[str, Any]:
    here = f"{where}: reference"
    if not isinstance(data, dict):
        raise InputError("reference", data, "must be a mapping with a 'type'", where)
    kind = get_choice(data, "type", here, ("line", "figure8", "plan"), default="")
    if kind == "line":
        check_keys(data, ("type", "speed", "heading"), here)
        return {
            "type": kind,
            "speed": get_float(data, "speed", here, default=0.05, strictly_positive=True),
            "heading": get_float(data, "heading", here, default=0.0),
        }
    if kind == "figure8":
        check_keys(data, ("type", "radius", "speed", "heading"), here)
        return {
            "type": kind,
            "radius": get_float(data, "radius", here, default=0.15, strictly_positive=True),
            "speed": get_float(data, "speed", here, default=0.05, strictly_positive=True),
            "heading": get_float(data, "heading", here, default=0.0),
        }
    check_keys(data, ("type", "goal"), here, required=("goal",))
    return {"type": kind, "goal": get_vector(data, "goal", here, dims=(3,)).tolist()}


def _settings(data: Any, where: str) -> MPCSettings:
    here = f"{where}: mpc"
    if data is None:
        return MPCSettings()
    check_keys(data, ("method", "horizon", "dt", "Q", "Q_N", "R", "v_max"), here)
    d = MPCSettings()
    method = get_choice(data, "method", here, [m.value for m in MPCMethod], default="fom")
    weights = {}
    for key, size in (("Q", 4), ("Q_N", 4), ("R", 3)):
        w = get_vector(data, key, here, dims=(size,), default=getattr(d, key))
        if np.any(w < 0):
            raise InputError(key, data[key], "weights must be >= 0", here)
        weights[key] = w
    if weights["R"][0] <= 0 or weights["R"][1] <= 0:
        raise InputError("R", data.get("R"), "the weights of v_n and v_t must be > 0", here)
    return MPCSettings(
        horizon=get_int(data, "horizon", here, default=d.horizon, minimum=1, maximum=500),
        dt=get_float(data, "dt", here, default=d.dt, strictly_positive=True),
        Q=weights["Q"],
        Q_N=weights["Q_N"],
        R=weights["R"],
        v_max=get_float(data, "v_max", here, default=d.v_max, strictly_positive=True),
        method=MPCMethod(method),
    )


def parse_push_mpc(data: Any, source: str = "push-mpc file") -> PushMPCProblem:
    """Validate a push-mpc document (a mapping) and build its :class:`PushMPCProblem`."""
    top = check_keys(
        data,
        (
            "slider",
            "limit_surface",
            "pusher",
            "reference",
            "initial_offset",
            "plant",
            "mpc",
            "duration",
            "noise",
            "seed",
            "sensors",
        ),
        source,
        required=("slider", "pusher", "reference", "duration"),
    )
    slider = read_slider(top, source)
    shape = slider.shape
    default_plant = get_choice(
        top, "limit_surface", source, ("ellipsoid", "exact"), default="exact"
    )
    plant_model = get_choice(top, "plant", source, ("exact", "ellipsoid"), default=default_plant)
    plant = slider.surface(LimitSurfaceModel(plant_model))
    here = f"{source}: pusher"
    pusher = check_keys(
        get_mapping(top, "pusher", source), ("mu", "face"), here, required=("mu", "face")
    )
    mu_p = get_float(pusher, "mu", here, minimum=0.0)
    raw_face = pusher["face"]
    face_point = None
    if not isinstance(raw_face, str):
        face_point = get_vector(pusher, "face", here, dims=(2,))
    try:
        model = pusher_slider(plant, shape, raw_face if face_point is None else face_point, mu_p)
    except InputError as exc:
        raise InputError("face", raw_face, exc.reason, here) from None
    offset = get_vector(top, "initial_offset", source, dims=(4,), default=np.zeros(4))
    if face_point is not None:
        offset = offset + np.array([0.0, 0.0, 0.0, model.face.offset(face_point)])
    settings = _settings(top.get("mpc"), source)
    duration = get_float(top, "duration", source, minimum=0.0)
    if duration / settings.dt > MAX_STEPS:
        raise InputError("duration", duration, f"gives more than {MAX_STEPS} control steps", source)
    noise = get_vector(top, "noise", source, dims=(3,), default=np.zeros(3))
    if np.any(noise < 0):
        raise InputError("noise", top["noise"], "standard deviations must be >= 0", source)
    if not model.face.low < offset[3] < model.face.high:
        raise InputError("initial_offset", offset.tolist(), "puts the contact off the face", source)
    return PushMPCProblem(
        source=source,
        shape=shape,
        model=model,
        plant=plant,
        reference_spec=_reference(top["reference"], source),
        initial_offset=offset,
        settings=settings,
        duration=duration,
        noise=noise,
        seed=get_int(top, "seed", source, default=0, minimum=0),
        sensors=pusher_sensors(top, source),
    )


def load_push_mpc(path: str | Path) -> PushMPCProblem:
    """Read and validate a push-mpc file (``.yaml``/``.yml``/``.json``)."""
    return parse_push_mpc(read_document(path), source=str(path))
