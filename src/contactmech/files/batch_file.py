"""Grasp batch files (``.npz``) for ``contactmech grasp --batch``, and verdict files.

A batch file is a NumPy ``.npz`` archive with these arrays (any other name is an error):

=============  ======================  ==============================================
array          shape                   meaning
=============  ======================  ==============================================
``points``     ``(B, N, d)``           contact points, ``d = 2`` or ``3`` (required)
``normals``    ``(B, N, d)``           contact normals into the object (required)
``mu``         scalar or ``(B, N)``    Coulomb coefficient (required unless frictionless)
``torsion``    scalar or ``(B, N)``    soft contacts: torsional capacity (a length)
``center``     ``(d,)`` or ``(B, d)``  reference point (closure does not depend on it)
``model``      scalar string           ``hard`` (default), ``frictionless`` or ``soft``
=============  ======================  ==============================================

The verdict file written by :func:`save_verdicts` holds ``closed`` (bool), ``d_star``
(float64), ``rank`` (int8) and ``status`` (int8, codes of
:data:`contactmech.grasp.batch.BATCH_STATUSES`), each of length ``B``.
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.contact import ContactModel
from contactmech.errors import FileFormatError, InputError
from contactmech.grasp.batch import BatchClosureResult

__all__ = ["ARRAYS", "GraspBatch", "load_grasp_batch", "save_verdicts"]

#: The array names a batch file may hold.
ARRAYS = ("points", "normals", "mu", "torsion", "center", "model")


@dataclass(frozen=True, eq=False)
class GraspBatch:
    """The arrays of a batch file, unchecked beyond their names (the analysis checks them)."""

    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray | None
    torsion: np.ndarray | None
    center: np.ndarray | None
    model: ContactModel
    source: str


def load_grasp_batch(path: str | Path) -> GraspBatch:
    """Read a batch file; a missing, unreadable or ill-named archive is a FileFormatError."""
    p = Path(path)
    try:
        archive = np.load(p, allow_pickle=False)
    except FileNotFoundError:
        raise FileFormatError(f"{p}: no such file") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise FileFormatError(f"{p}: not a readable .npz archive ({exc})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise FileFormatError(f"{p}: a single .npy array, not an .npz archive of named arrays")
    with archive:
        names = list(archive.files)
        unknown = [n for n in names if n not in ARRAYS]
        if unknown:
            raise FileFormatError(
                f"{p}: unknown array(s) {', '.join(map(repr, unknown))} "
                f"(allowed: {', '.join(ARRAYS)})"
            )
        for name in ("points", "normals"):
            if name not in names:
                raise FileFormatError(f"{p}: array '{name}' is missing")
        arrays: dict[str, Any] = {}
        for name in names:
            try:
                arrays[name] = archive[name]
            except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
                raise FileFormatError(f"{p}: array '{name}' cannot be read ({exc})") from None
    model = _model(arrays.get("model"), str(p))
    if "mu" not in arrays and model is not ContactModel.FRICTIONLESS:
        raise FileFormatError(f"{p}: array 'mu' is missing (needed for {model.value} contacts)")
    return GraspBatch(
        points=arrays["points"],
        normals=arrays["normals"],
        mu=arrays.get("mu"),
        torsion=arrays.get("torsion"),
        center=arrays.get("center"),
        model=model,
        source=str(p),
    )


def _model(value: np.ndarray | None, where: str) -> ContactModel:
    if value is None:
        return ContactModel.HARD
    if value.ndim != 0 or value.dtype.kind not in "US":
        raise InputError("model", value, "must be one string (hard, frictionless or soft)", where)
    text = value.item()
    return ContactModel.parse(text.decode() if isinstance(text, bytes) else text, where)


def save_verdicts(path: str | Path, result: BatchClosureResult) -> Path:
    """Write ``closed``, ``d_star``, ``rank``, ``status`` to an ``.npz`` file; returns its path."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        with p.open("wb") as stream:
            np.savez(
                stream,
                closed=result.closed,
                d_star=result.d_star,
                rank=result.rank,
                status=result.status,
            )
    except OSError as exc:
        raise FileFormatError(f"{p}: cannot write file ({exc.strerror or exc})") from None
    return p
