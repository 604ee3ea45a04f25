"""The ``sensors:`` list of scene and push files (:mod:`contactmech.dynamics.sensors`).

```yaml
sensors:
  - type: force_torque      # the contact wrench (f_x, f_y, tau) on a body or link
    body: box               # or link: arm.link1 (links numbered from 0)
    frame: world            # world | body (the force in the target's axes)
    noise: [0.05, 0.001]    # sigma (N, N m); one number for both; default 0
    name: box_ft            # optional: default <target>_force_torque
    seed: 0                 # optional: the noise generator's seed (default: the list index)
  - type: tactile           # a row of pressure cells, the contact normal force shared
    link: arm.link1         #   linearly between the two nearest cells (N per cell)
    taxels: 8               # cells, >= 1
    spacing: 0.01           # m between cell centres, > 0
    origin: [0, 0]          # optional: the row's centre in the target frame (m)
    direction: [1, 0]       # optional: along the row, target frame
    noise: 0.01             # sigma (N per cell)
```

Exactly one of ``body`` and ``link``; push files take only force/torque sensors, on
``body: pusher`` (the default there). Unknown keys, a missing key, a bad type or an unknown
target are :class:`~contactmech.errors.InputError` s naming the sensor and the field.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from contactmech.dynamics.sensors import (
    ForceTorqueSensor,
    Sensor,
    SensorFrame,
    SensorKind,
    TactileSensor,
)
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_choice, get_float, get_int, get_vector

__all__ = ["sensors_from_list"]

_COMMON = ("type", "body", "link", "name", "noise", "seed")
_KEYS = {
    SensorKind.FORCE_TORQUE: (*_COMMON, "frame"),
    SensorKind.TACTILE: (*_COMMON, "taxels", "spacing", "origin", "direction"),
}


def sensors_from_list(
    raw: Any,
    where: str,
    kinds: Sequence[SensorKind] = tuple(SensorKind),
    default_body: str | None = None,
) -> tuple[Sensor, ...]:
    """The sensors of a file's ``sensors:`` list (module docstring); ``kinds`` the types the
    file allows; ``default_body`` the target when neither ``body`` nor ``link`` is given."""
    if not isinstance(raw, list):
        raise InputError("sensors", raw, "must be a list", where)
    return tuple(_sensor(item, i, where, kinds, default_body) for i, item in enumerate(raw))


def _sensor(item: Any, index: int, where: str, kinds: Sequence[SensorKind],
            default_body: str | None) -> Sensor:  # fmt: skip
    at = f"{where}: sensor {index}"
    if not isinstance(item, Mapping):
        raise InputError("sensors", item, "each sensor must be a mapping", at)
    kind = SensorKind(get_choice(item, "type", at, [k.value for k in kinds], default=""))
    required = ("type", "taxels", "spacing") if kind is SensorKind.TACTILE else ("type",)
    check_keys(item, _KEYS[kind], at, required=required)
    given = [k for k in ("body", "link") if k in item]
    if len(given) > 1:
        raise InputError("link", item["link"], "give one of body and link, not both", at)
    if not given and default_body is None:
        raise InputError("body", None, "a sensor needs a body or a link", at)
    key = given[0] if given else "body"
    target = item.get(key, default_body)
    if not isinstance(target, str) or not target:
        raise InputError(key, target, "must be a body or link name", at)
    if default_body is not None and target != default_body:
        raise InputError(key, target, f"the only sensed body here is '{default_body}'", at)
    name = item.get("name", f"{target}_{kind.value}")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty text", at)
    at = f"{where}: sensor '{name}'"
    noise = item.get("noise", 0.0)
    if isinstance(noise, list):
        dims = (2,) if kind is SensorKind.FORCE_TORQUE else (1,)
        noise = get_vector(item, "noise", at, dims=dims)
    elif "noise" in item:
        noise = get_float(item, "noise", at, minimum=0.0)
    seed = get_int(item, "seed", at, default=index, minimum=0)
    try:
        if kind is SensorKind.FORCE_TORQUE:
            frame = get_choice(item, "frame", at, ["world", "body"], default="world")
            return ForceTorqueSensor(name, target, SensorFrame(frame), noise, seed)
        return TactileSensor(
            name,
            target,
            get_int(item, "taxels", at, default=0, minimum=1),
            get_float(item, "spacing", at, strictly_positive=True),
            get_vector(item, "origin", at, dims=(2,), default=[0.0, 0.0]),
            get_vector(item, "direction", at, dims=(2,), default=[1.0, 0.0]),
            noise,
            seed,
        )
    except InputError as exc:  # the sensor's own checks: name the file
        raise InputError(exc.field, exc.value, exc.reason, at) from None
