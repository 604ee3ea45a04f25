"""Writing output files and values: JSON-ready values, output paths, the file-only backend.

The library layer the command line and the demo report (:mod:`contactmech.report`) share:
:func:`jsonable` turns numpy values, enums and tuples into plain JSON values;
:func:`ensure_parent`, :func:`ensure_folder` and :func:`write_text` create an output file's
folder and write it, turning an OS error into one :class:`OutputError` naming the path;
:func:`use_agg_backend` selects matplotlib's file-only backend before a figure is drawn.
:mod:`contactmech.cli._common` re-exports them for the subcommands.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import ContactMechError

__all__ = [
    "OutputError",
    "ensure_folder",
    "ensure_parent",
    "jsonable",
    "use_agg_backend",
    "write_text",
]


class OutputError(ContactMechError):
    """An output file or folder cannot be written (the message names the path)."""


def jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays, enums and tuples to plain JSON values (NaN -> None)."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        x = float(value)
        return x if math.isfinite(x) else None
    if hasattr(value, "value") and hasattr(value, "name"):  # enum
        return value.value
    return value


def use_agg_backend() -> None:
    """Select matplotlib's file-only backend (the CLI never opens windows)."""
    import matplotlib

    matplotlib.use("Agg")


def ensure_parent(path: str | Path) -> Path:
    """Create the parent folder of the output file ``path`` if needed; return it as a Path.

    Raises :class:`OutputError` naming the path when it is a directory or its folder cannot
    be created (a file in the way, no permission).
    """
    p = Path(path)
    if p.is_dir():
        raise OutputError(f"cannot write {p}: is a directory, not a file")
    ensure_folder(p.parent)
    return p


def ensure_folder(path: str | Path) -> Path:
    """Create the output folder ``path`` (and its parents) if needed; return it as a Path.

    Raises :class:`OutputError` naming the folder when it cannot be created.
    """
    p = Path(path)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError(f"cannot write into {p}: it is a file, not a folder") from None
    except OSError as exc:
        raise OutputError(f"cannot create folder {p} ({exc.strerror or exc})") from None
    return p


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to the output file ``path``; :class:`OutputError` on failure."""
    p = ensure_parent(path)
    try:
        p.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise OutputError(f"cannot write {p} ({exc.strerror or exc})") from None
    return p
