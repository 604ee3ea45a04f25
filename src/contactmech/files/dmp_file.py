"""DMP files: a demonstration to imitate and the rollout to make of it (YAML or JSON).

```yaml
demonstration: dmp_wave.csv   # CSV of rows t, y1, y2, ... (path relative to this file)
start: [0.0, 0.2]             # optional: new start y0 (default: the demonstration's first row)
goal: [1.5, 0.2]              # optional: new goal g (default: its last row)
tau: 2.0                      # optional: duration of the rollout, s (default: the
                              # demonstration's duration; a larger tau is slower)
dt: 0.001                     # optional: integration step, s (default 0.001)
n_basis: 30                   # optional: basis functions per dimension (default 30)
```

The CSV holds one sample per line, ``t, y1, ..., yn`` separated by commas; blank lines and
lines starting with ``#`` are skipped, and a first line that is not numbers is a header.
It needs at least 3 samples with strictly increasing times. Unknown keys, NaN, a
non-positive ``tau`` or ``dt``, ``start``/``goal`` of the wrong length and a bad CSV are
:class:`~contactmech.errors.InputError` s naming the field (and the CSV line). ``tau / dt`` is
at most :data:`MAX_STEPS` (10⁶ steps, seconds compiled) and ``dt`` at most ``2 tau / α_z``
(the rollout's stable RK4 step, with the file's ``tau``; the reproduction of the
demonstration takes its own step). The command warns when ``n_basis`` exceeds half the
demonstration's samples (the fit is then underdetermined between samples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import FileFormatError, InputError
from contactmech.schema import (
    check_keys,
    check_tiny,
    get_float,
    get_int,
    get_vector,
    read_document,
    read_text,
)
from contactmech.validation import finite_array

__all__ = ["DmpProblem", "load_dmp", "parse_dmp", "read_demonstration"]

DEFAULT_DT = 0.001
#: The DMP's spring gain (the default of :class:`~contactmech.control.dmp.DMP`).
ALPHA_Z = 25.0

#: Most rollout steps (``tau / dt``) a DMP file may ask for, so that a typo does not hang.
MAX_STEPS = 1_000_000
#: Most basis functions per dimension a DMP file may ask for.
MAX_BASIS = 1000

_KEYS = ("demonstration", "start", "goal", "tau", "dt", "n_basis")


@dataclass(frozen=True, eq=False, kw_only=True)
class DmpProblem:
    """A validated DMP file.

    ``times``: ``(T,)`` and ``path``: ``(T, n_dims)``, the demonstration; ``start``,
    ``goal``: ``(n_dims,)``; ``tau``, ``dt`` in seconds.
    """

    source: str
    demonstration: str
    times: np.ndarray
    path: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    tau: float
    dt: float
    n_basis: int

    @property
    def n_dims(self) -> int:
        """Number of dimensions of the demonstration."""
        return int(self.path.shape[1])


def read_demonstration(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a demonstration CSV: ``(times (T,), path (T, n_dims))``."""
    p = Path(path)
    where = str(p)
    rows: list[list[float]] = []
    first = True
    for number, line in enumerate(read_text(p).splitlines(), start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        cells = [c.strip() for c in text.split(",")]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if first:  # a header
                first = False
                continue
            raise InputError(f"line {number}", text, "must be numbers t, y1, ...", where) from None
        first = False
        if rows and len(values) != len(rows[0]):
            raise InputError(
                f"line {number}", text, f"must have {len(rows[0])} columns like line 1", where
            )
        rows.append(values)
    if len(rows) < 3:
        raise FileFormatError(f"{p}: a demonstration needs at least 3 samples")
    data = np.asarray(rows)
    if data.shape[1] < 2:
        raise FileFormatError(f"{p}: rows must be t, y1, ... (at least 2 columns)")
    data = finite_array(data, "demonstration", where)
    check_tiny(data, "demonstration", where)
    times = data[:, 0]
    bad = np.flatnonzero(np.diff(times) <= 0.0)
    if bad.size:
        raise InputError("t", float(times[bad[0] + 1]), "times must be strictly increasing", where)
    return times, data[:, 1:]


def parse_dmp(data: Any, source: str = "DMP file", base: Path | None = None) -> DmpProblem:
    """Validate a DMP document; the demonstration is read relative to ``base``."""
    where = source
    check_keys(data, _KEYS, where, required=("demonstration",))
    name = data["demonstration"]
    if not isinstance(name, str) or not name.strip():
        raise InputError("demonstration", name, "must be the path of a CSV file", where)
    csv = (base or Path(".")) / name
    times, path = read_demonstration(csv)
    n = path.shape[1]
    start = get_vector(data, "start", where, dims=(n,), default=path[0])
    goal = get_vector(data, "goal", where, dims=(n,), default=path[-1])
    duration = float(times[-1] - times[0])
    tau = get_float(data, "tau", where, default=duration, strictly_positive=True)
    dt = get_float(data, "dt", where, default=DEFAULT_DT, strictly_positive=True)
    if not tau / dt <= MAX_STEPS:
        raise InputError(
            "dt", dt, f"gives more than {MAX_STEPS:,} steps for tau = {tau:g} s", where
        )
    if dt * ALPHA_Z > 2.0 * tau:  # the rollout's RK4 bound (DMP.rollout), with this tau
        raise InputError(
            "dt",
            dt,
            f"must be <= 2 tau / alpha_z = {2.0 * tau / ALPHA_Z:g} s for a stable rollout "
            f"(tau = {tau:g} s)",
            where,
        )
    n_basis = get_int(data, "n_basis", where, default=30, minimum=2, maximum=MAX_BASIS)
    if math.isclose(duration, 0.0):
        raise InputError("demonstration", name, "must last longer than 0 s", where)
    return DmpProblem(
        source=source,
        demonstration=str(csv),
        times=times,
        path=path,
        start=start,
        goal=goal,
        tau=tau,
        dt=dt,
        n_basis=n_basis,
    )


def load_dmp(path: str | Path) -> DmpProblem:
    """Read and validate a DMP file (``.yaml``/``.yml``/``.json``) and its demonstration."""
    p = Path(path)
    return parse_dmp(read_document(p), source=str(p), base=p.parent)
