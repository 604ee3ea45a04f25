"""Small helpers shared by the subcommands: JSON output, output files, progress on a terminal.

The progress bar is :class:`contactmech.progress.Progress`, and the output helpers
(:func:`jsonable`, :func:`ensure_parent`, :func:`write_text`, ...) live in
:mod:`contactmech.output`; both are re-exported here.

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
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

from contactmech.errors import InputError
from contactmech.output import (  # re-exported: they live in contactmech.output
    OutputError,
    ensure_folder,
    ensure_parent,
    jsonable,
    use_agg_backend,
    write_text,
)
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


def warn_user(command: str, message: str) -> None:
    """Queue ``contactmech <command>: warning: <message>`` for stderr (module docstring)."""
    _PENDING_WARNINGS.append(f"contactmech {command}: warning: {' '.join(message.split())}")


def flush_warnings(print_them: bool = True) -> None:
    """Print the queued warnings on stderr (or drop them, when the command failed)."""
    if print_them:
        for line in _PENDING_WARNINGS:
            print(line, file=sys.stderr)
    _PENDING_WARNINGS.clear()


def dump_json(data: Any, stream: TextIO | None = None) -> None:
    """Print ``data`` as indented JSON on ``stream`` (stdout by default)."""
    out = sys.stdout if stream is None else stream
    json.dump(jsonable(data), out, indent=2)
    out.write("\n")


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
