"""Identification files: which model to identify, from which log (YAML or JSON).

```yaml
problem: friction        # friction | limit_surface | inertia | articulation
data: log.csv            # the log, a CSV with a header row (path relative to this file)
tolerance: 0.1           # optional (friction, limit_surface, inertia): accepted misfit
# friction:       slip_threshold: 1e-6   (m/s: slower samples are sticking; default 1e-6)
#                 sensor: box_ft         (read a force/torque sensor's columns, below)
#                 normal: [0, 1]         (with sensor: the contact normal into the sensed body)
#                 slider: box            (with sensor: slip speed from <slider>.vx, .vy)
# limit_surface:  model: poly4           (ellipsoid | poly4; default poly4)
# inertia:        robot: {name, links: [{length, mass, ...}], base, base_angle}
#                 gravity: [0, -9.81]    (a robot as in scene files)
# articulation:   position_noise: 0.005  (m), angle_noise: 0.02 (rad)
```

The CSV's columns, by problem (other columns are ignored, so a wider log can be reused):

* friction: ``normal_force``, ``tangential_force`` (N), or a pusher's force ``force_x``,
  ``force_y`` with the face's inward normal ``normal_x``, ``normal_y`` (as ``push --csv``
  writes them); optional ``slip_speed`` (m/s). With ``sensor: NAME``, a force/torque sensor's
  ``NAME.fx``, ``NAME.fy`` (as ``simulate --csv`` writes them: the force the sensed body
  receives, world frame) against the ``normal`` option (into the sensed body, default
  ``[0, 1]``: a floor), the slip speed from ``<slider>.vx``, ``<slider>.vy`` when ``slider``
  is given; the rows without a reading yet (``nan``, the run's first row) are skipped;
* limit_surface: the applied wrench ``fx``, ``fy`` (N), ``tau`` (N m) and the slider's
  twist ``vx``, ``vy`` (m/s), ``omega`` (rad/s), about its centre of friction in its frame;
* inertia: ``t`` (s) and, for joints ``j = 1..n``, ``q<j>`` (rad), ``tau<j>`` (N m) and
  optionally ``qd<j>``, ``qdd<j>`` (differentiated from ``t`` when absent); each may carry
  the robot's name as a prefix, ``<arm>.q1`` as ``simulate --csv`` writes joint columns;
* articulation: ``x``, ``y``, ``z`` (m) and ``qw``, ``qx``, ``qy``, ``qz``.

Unknown keys, a missing column, NaN in a used column, a ragged row or an option of another
problem are :class:`~contactmech.errors.InputError` s naming the field.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.dynamics.arm import PlanarArm
from contactmech.errors import FileFormatError, InputError
from contactmech.files.robot_file import robots_from_list
from contactmech.schema import (
    check_keys,
    get_choice,
    get_float,
    get_vector,
    read_document,
    read_text,
)
from contactmech.validation import finite_array

__all__ = ["IdentifyKind", "IdentifyProblem", "load_identify", "parse_identify", "read_log"]


class IdentifyKind(enum.Enum):
    """What an identification file asks for."""

    FRICTION = "friction"
    LIMIT_SURFACE = "limit_surface"
    INERTIA = "inertia"
    ARTICULATION = "articulation"


#: Options allowed per problem, besides ``problem`` and ``data``.
OPTIONS = {
    IdentifyKind.FRICTION: ("slip_threshold", "tolerance", "sensor", "normal", "slider"),
    IdentifyKind.LIMIT_SURFACE: ("model", "tolerance"),
    IdentifyKind.INERTIA: ("robot", "gravity", "tolerance"),
    IdentifyKind.ARTICULATION: ("position_noise", "angle_noise"),
}


@dataclass(frozen=True, eq=False, kw_only=True)
class IdentifyProblem:
    """A validated identification file: ``log`` maps the estimator's inputs to arrays,
    ``options`` its keyword arguments; ``robot`` the arm for ``inertia``."""

    source: str
    kind: IdentifyKind
    data: str
    log: dict[str, np.ndarray]
    options: dict[str, Any] = field(default_factory=dict)
    robot: PlanarArm | None = None


def read_log(path: str | Path) -> dict[str, np.ndarray]:
    """A CSV with a header row → ``{column: (T,) values}`` (blank and ``#`` lines skipped)."""
    p = Path(path)
    where = str(p)
    lines = [
        (number, line.strip())
        for number, line in enumerate(read_text(p).splitlines(), start=1)
        if line.strip() and not line.strip().startswith("#")
    ]
    if len(lines) < 2:
        raise FileFormatError(f"{p}: a log needs a header row and at least one sample")
    header = [c.strip() for c in lines[0][1].split(",")]
    if len(set(header)) != len(header) or not all(header):
        raise InputError("header", lines[0][1], "column names must be unique and non-empty", where)
    rows = []
    for number, text in lines[1:]:
        cells = text.split(",")
        if len(cells) != len(header):
            raise InputError(f"line {number}", text, f"must have {len(header)} columns", where)
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise InputError(f"line {number}", text, "must be numbers", where) from None
    table = np.asarray(rows)
    return {name: table[:, k] for k, name in enumerate(header)}


def _columns(table: Mapping[str, np.ndarray], names: list[str], where: str) -> np.ndarray:
    """The named columns as ``(T, k)``, finite."""
    for name in names:
        if name not in table:
            raise InputError("data", name, "column missing from the log", where)
    return finite_array(np.column_stack([table[n] for n in names]), ",".join(names), where)


def _joint(table: Mapping[str, np.ndarray], arm: str, kind: str, j: int) -> str | None:
    for name in (f"{arm}.{kind}{j}", f"{kind}{j}"):
        if name in table:
            return name
    return None


def _sensor_log(table: Mapping[str, np.ndarray], spec: Mapping[str, Any], where: str
                ) -> dict[str, np.ndarray]:  # fmt: skip
    """A friction log from a force/torque sensor's columns (module docstring)."""
    name = spec["sensor"]
    cols = [f"{name}.fx", f"{name}.fy"]
    for col in cols:
        if col not in table:
            raise InputError("data", col, "column missing from the log", where)
    read = np.all(np.isfinite(np.column_stack([table[c] for c in cols])), axis=1)
    rows = {k: v[read] for k, v in table.items()}
    force = _columns(rows, cols, where)
    log = {"force": force, "normal": np.tile(spec["normal"], (len(force), 1))}
    if spec.get("slider") is not None:
        speed = _columns(rows, [f"{spec['slider']}.vx", f"{spec['slider']}.vy"], where)
        log["slip_speed"] = np.hypot(speed[:, 0], speed[:, 1])
    return log


def _log(kind: IdentifyKind, table: Mapping[str, np.ndarray], robot: PlanarArm | None,
         where: str, spec: Mapping[str, Any] | None = None) -> dict[str, np.ndarray]:  # fmt: skip
    if kind is IdentifyKind.FRICTION and spec is not None and "sensor" in spec:
        return _sensor_log(table, spec, where)
    if kind is IdentifyKind.FRICTION:
        if "normal_force" in table or "force_x" not in table:
            cols = ["normal_force", "tangential_force"]
            keys = {"normal_force": 0, "tangential_force": 1}
            arr = _columns(table, cols, where)
            log = {k: arr[:, i] for k, i in keys.items()}
        else:
            arr = _columns(table, ["force_x", "force_y", "normal_x", "normal_y"], where)
            log = {"force": arr[:, :2], "normal": arr[:, 2:]}
        if "slip_speed" in table:
            log["slip_speed"] = _columns(table, ["slip_speed"], where)[:, 0]
        return log
    if kind is IdentifyKind.LIMIT_SURFACE:
        arr = _columns(table, ["fx", "fy", "tau", "vx", "vy", "omega"], where)
        return {"wrenches": arr[:, :3], "twists": arr[:, 3:]}
    if kind is IdentifyKind.ARTICULATION:
        return {"poses": _columns(table, ["x", "y", "z", "qw", "qx", "qy", "qz"], where)}
    assert robot is not None
    n = robot.n_joints
    log = {}
    for key in ("q", "tau", "qd", "qdd"):
        names = [_joint(table, robot.name, key, j + 1) for j in range(n)]
        if all(name is not None for name in names):
            log[key] = _columns(table, [str(name) for name in names], where)
        elif key in ("q", "tau"):
            missing = next(f"{key}{j + 1}" for j, name in enumerate(names) if name is None)
            raise InputError("data", missing, "column missing from the log", where)
    if "t" in table:
        log["t"] = _columns(table, ["t"], where)[:, 0]
    return log


def parse_identify(data: Any, source: str = "identify file", base: Path | None = None
                   ) -> IdentifyProblem:  # fmt: skip
    """Validate an identification document; its log is read relative to ``base``."""
    where = source
    check_keys(data, ("problem", "data", *{k for v in OPTIONS.values() for k in v}), where,
               required=("problem", "data"))  # fmt: skip
    kind = IdentifyKind(get_choice(data, "problem", where, [k.value for k in IdentifyKind], ""))
    for key in data:
        if key not in ("problem", "data", *OPTIONS[kind]):
            raise InputError(key, data[key], f"is not an option of problem {kind.value}", where)
    name = data["data"]
    if not isinstance(name, str) or not name.strip():
        raise InputError("data", name, "must be the path of a CSV file", where)
    csv = (base or Path(".")) / name
    options: dict[str, Any] = {}
    robot = None
    if "tolerance" in data:
        options["tolerance"] = get_float(data, "tolerance", where, strictly_positive=True)
    if kind is IdentifyKind.FRICTION and "slip_threshold" in data:
        options["slip_threshold"] = get_float(data, "slip_threshold", where, minimum=0.0)
    if kind is IdentifyKind.LIMIT_SURFACE:
        options["model"] = get_choice(data, "model", where, ["ellipsoid", "poly4"], "poly4")
    for key in ("position_noise", "angle_noise"):
        if kind is IdentifyKind.ARTICULATION and key in data:
            options[key] = get_float(data, key, where, strictly_positive=True)
    if kind is IdentifyKind.INERTIA:
        if "robot" not in data:
            raise InputError("robot", None, "is required for problem inertia", where)
        gravity = get_vector(data, "gravity", where, dims=(2,), default=[0.0, -9.81])
        options["gravity"] = gravity
        spec = data["robot"]
        robot = robots_from_list([spec], gravity.tolist(), where)[0].arm
    sensor_spec: dict[str, Any] = {}
    if kind is IdentifyKind.FRICTION and "sensor" in data:
        if not isinstance(data["sensor"], str) or not data["sensor"]:
            raise InputError("sensor", data["sensor"], "must be a sensor name", where)
        sensor_spec["sensor"] = data["sensor"]
        sensor_spec["normal"] = get_vector(data, "normal", where, dims=(2,), default=[0.0, 1.0])
        if not np.hypot(*sensor_spec["normal"]) > 0:
            raise InputError("normal", data["normal"], "must be a non-zero vector", where)
        sensor_spec["slider"] = data.get("slider")
        if sensor_spec["slider"] is not None and not isinstance(sensor_spec["slider"], str):
            raise InputError("slider", sensor_spec["slider"], "must be a body name", where)
    elif kind is IdentifyKind.FRICTION:
        for key in ("normal", "slider"):
            if key in data:
                raise InputError(key, data[key], "needs a sensor", where)
    log = _log(kind, read_log(csv), robot, str(csv), sensor_spec)
    return IdentifyProblem(source=source, kind=kind, data=str(csv), log=log, options=options,
                           robot=robot)  # fmt: skip


def load_identify(path: str | Path) -> IdentifyProblem:
    """Read and validate an identification file (``.yaml``/``.yml``/``.json``) and its log."""
    p = Path(path)
    return parse_identify(read_document(p), source=str(p), base=p.parent)
