"""Small helpers shared by the subcommands: JSON output, output files, progress on a terminal.

The progress bar is :class:`contactmech.progress.Progress`, re-exported here.

Every file a command writes is first passed through :func:`ensure_parent` (or a folder
through :func:`ensure_folder`), which refuses a path that is a directory and turns an
OS error creating the parent folder into one :class:`OutputError` naming the path. Whatever
OS error still happens while writing (permission, full disk) is mapped to one line and exit
status 2 by the dispatcher, :func:`contactmech.cli.main`.

:func:`check_outputs` runs these checks on every output path a command was given *before* it
computes, so a long run is not lost to a typo in ``--plot``. :func:`add_strict` adds the
``--strict`` flag of a command whose answer can fail (a solver that did not solve, a run that
did not track, a simulation whose steps failed): :func:`exit_status` then gives exit status 1
when the result's ``success`` is False, 0 otherwise (the answer is printed either way, with
its status).

A command's warnings for the user (bodies overlapping at the start, a mesh that is not
watertight) go through :func:`warn_user`: the dispatcher prints them, one line each, once the
command has succeeded, so that a command that then fails still writes exactly one line on
stderr (its error).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from contactmech.errors import ContactMechError, InputError
from contactmech.progress import Progress  # re-exported: it lives in contactmech.progress

__all__ = [
    "OutputError",
    "Progress",
    "add_strict",
    "check_outputs",
    "dump_json",
    "ensure_folder",
    "ensure_parent",
    "exit_status",
    "flag_names",
    "flush_warnings",
    "jsonable",
    "use_agg_backend",
    "warn_user",
    "write_text",
]

_PENDING_WARNINGS: list[str] = []


class OutputError(ContactMechError):
    """An output file or folder cannot be written (the message names the path)."""


def warn_user(command: str, message: str) -> None:
    """Queue ``contactmech <command>: warning: <message>`` for stderr (module docstring)."""
    _PENDING_WARNINGS.append(f"contactmech {command}: warning: {' '.join(message.split())}")


def flush_warnings(print_them: bool = True) -> None:
    """Print the queued warnings on stderr (or drop them, when the command failed)."""
    if print_them:
        for line in _PENDING_WARNINGS:
            print(line, file=sys.stderr)
    _PENDING_WARNINGS.clear()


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


def dump_json(data: Any, stream: TextIO | None = None) -> None:
    """Print ``data`` as indented JSON on ``stream`` (stdout by default)."""
    out = sys.stdout if stream is None else stream
    json.dump(jsonable(data), out, indent=2)
    out.write("\n")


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


def check_outputs(*paths: str | Path | None) -> None:
    """Check the output files ``paths`` (``None`` skipped) before the command computes.

    :func:`ensure_parent` on each, then the folder must be writable and an existing file
    too; :class:`OutputError` naming the path otherwise.
    """
    for path in paths:
        if path is None:
            continue
        p = ensure_parent(path)
        folder = p.parent if str(p.parent) else Path(".")
        if not os.access(folder, os.W_OK) or (p.exists() and not os.access(p, os.W_OK)):
            raise OutputError(f"cannot write {p}: permission denied")


def add_strict(parser: argparse.ArgumentParser, failure: str) -> None:
    """Add ``--strict``: exit with status 1 when ``failure`` (what an unsuccessful answer is)."""
    parser.add_argument("--strict", action="store_true", help=f"exit with status 1 if {failure}")


def exit_status(args: argparse.Namespace, success: bool) -> int:
    """1 when ``--strict`` was given and the answer failed (``success`` False), else 0."""
    return 1 if getattr(args, "strict", False) and not success else 0


@contextlib.contextmanager
def flag_names(*fields: str) -> Iterator[None]:
    """Name a flag as the user wrote it: an :class:`InputError` about the function argument
    ``field`` (one of ``fields``, raised without a ``where``) is raised again as ``--field``
    (underscores as dashes), so ``--samples 10**8`` is refused as ``field '--samples'``."""
    try:
        yield
    except InputError as exc:
        if exc.where or exc.field not in fields:
            raise
        flag = "--" + exc.field.replace("_", "-")
        raise InputError(flag, exc.value, exc.reason) from None
