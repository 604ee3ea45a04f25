"""Sweep files (YAML or JSON) for ``contactmech simulate SCENE --sweep SWEEP``.

The format is that of :mod:`contactmech.dynamics.sweep` (``vary``, ``samples``, ``seed``);
an error names the file, the key and the value.
"""

from __future__ import annotations

from pathlib import Path

from contactmech.dynamics.sweep import SweepSpec, sweep_spec
from contactmech.errors import InputError
from contactmech.schema import read_document

__all__ = ["load_sweep"]


def load_sweep(path: str | Path, seed: int = 0) -> SweepSpec:
    """Read and validate a sweep file; ``seed`` unless the file names its own."""
    p = Path(path)
    try:
        return sweep_spec(read_document(p), seed)
    except InputError as exc:
        raise InputError(exc.field, exc.value, exc.reason, p.name) from None
