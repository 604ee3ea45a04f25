"""Track files: a push to run, its sensors and the tracker's noise model (YAML or JSON).

```yaml
task: push_mpc_line.yaml        # a push-MPC file (path relative to this file): the truth
duration: 4.0                   # optional: override the task's duration (s)
vision:
  sigma: [0.002, 0.002, 0.035]  # m, m, rad: the pose's noise
  rate: 11                      # Hz (rounded to a whole number of control steps)
  dropout: [1.5, 2.5]           # optional: no frames from t0 to t1 (s)
force_torque: {noise: 0.05}     # the pusher's sensor, N (> 0); false: no sensor
tracker:                        # optional
  process_sigma: [0.003, 0.003, 0.03, 0.01]    # per sqrt(s), x, y, theta, p_y
  initial_sigma: [0.002, 0.002, 0.035, 0.01]   # prior about the first frame (default:
                                               # vision's sigma, and 0.01 m for p_y)
seed: 0                         # optional: the sensors' noise
```

Unknown keys, a missing key, negative or non-finite noise, a dropout that ends before it
starts and the task file's own errors are :class:`~contactmech.errors.InputError` s naming
the file and the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.track_run import TrackProblem
from contactmech.files.push_mpc_file import load_push_mpc
from contactmech.schema import (
    check_keys,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
)

__all__ = ["load_track", "parse_track"]

_DEFAULT_PROCESS = (0.003, 0.003, 0.03, 0.01)


def _positive(values: np.ndarray, key: str, where: str, raw: Any) -> np.ndarray:
    if np.any(values <= 0):
        raise InputError(key, raw, "must be > 0", where)
    return values


def parse_track(data: Any, source: str = "track file", base: Path | None = None) -> TrackProblem:
    """Validate a track document; its task file is read relative to ``base``."""
    top = check_keys(data, ("task", "duration", "vision", "force_torque", "tracker", "seed"),
                     source, required=("task", "vision", "force_torque"))  # fmt: skip
    name = top["task"]
    if not isinstance(name, str) or not name.strip():
        raise InputError("task", name, "must be the path of a push-MPC file", source)
    path = (base or Path(".")) / name
    if not path.is_file():
        raise InputError("task", name, f"no such file ({path})", source)
    task = load_push_mpc(path)
    if "duration" in top:
        import dataclasses

        task = dataclasses.replace(task, duration=get_float(top, "duration", source, minimum=0.0))
    here = f"{source}: vision"
    vision = check_keys(get_mapping(top, "vision", source), ("sigma", "rate", "dropout"), here,
                        required=("sigma", "rate"))  # fmt: skip
    sigma = _positive(get_vector(vision, "sigma", here, dims=(3,)), "sigma", here, vision["sigma"])
    rate = get_float(vision, "rate", here, strictly_positive=True)
    dropout = None
    if "dropout" in vision:
        d = get_vector(vision, "dropout", here, dims=(2,))
        if not 0 <= d[0] < d[1]:
            raise InputError("dropout", vision["dropout"], "must be [t0, t1] with 0 <= t0 < t1",
                             here)  # fmt: skip
        dropout = (float(d[0]), float(d[1]))
    ft = top["force_torque"]
    force_noise = None
    if ft is not False:
        here_ft = f"{source}: force_torque"
        if not isinstance(ft, Mapping):
            raise InputError("force_torque", ft, "must be {noise: N} or false", source)
        check_keys(ft, ("noise",), here_ft, required=("noise",))
        force_noise = get_float(ft, "noise", here_ft, strictly_positive=True)
    tracker = top.get("tracker", {})
    here = f"{source}: tracker"
    check_keys(tracker, ("process_sigma", "initial_sigma"), here)
    process = get_vector(tracker, "process_sigma", here, dims=(4,), default=_DEFAULT_PROCESS)
    initial = get_vector(tracker, "initial_sigma", here, dims=(4,), default=[*sigma, 0.01])
    return TrackProblem(
        source=source, task=task, vision_sigma=sigma, vision_rate=rate, dropout=dropout,
        force_noise=force_noise,
        process_sigma=_positive(process, "process_sigma", here, tracker.get("process_sigma")),
        initial_sigma=_positive(initial, "initial_sigma", here, tracker.get("initial_sigma")),
        seed=get_int(top, "seed", source, default=0, minimum=0),
    )  # fmt: skip


def load_track(path: str | Path) -> TrackProblem:
    """Read and validate a track file (``.yaml``/``.yml``/``.json``) and its task."""
    p = Path(path)
    return parse_track(read_document(p), source=str(p), base=p.parent)
