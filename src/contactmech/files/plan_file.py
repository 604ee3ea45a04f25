"""Plan files (YAML or JSON, by extension): the planning-through-contact problems
(docs/file-formats.md, plan files).

A plan file names its ``problem``; each problem's keys are read by its own module, listed
in :data:`PROBLEMS`:

- ``balance``: :mod:`contactmech.files.plan_balance` (static balance, §1);
- ``pivot``: :mod:`contactmech.files.plan_pivot` (quasi-dynamic pivoting, §2);
- ``trajopt``: :mod:`contactmech.files.trajopt_file` (contact-implicit trajectory
  optimisation, §3).

Every reader module provides ``read_problem(data, source)``, which returns a frozen problem
object with the attributes ``problem`` (its name above) and ``name``. Unknown keys are
errors; every error names the file and the field.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from contactmech.errors import InputError
from contactmech.files._schema import get_array, get_float, read_document

__all__ = ["PROBLEMS", "PlanProblem", "load_plan", "plan_from_data", "read_weight"]

#: Every problem a plan file may name, and the module that reads it (``None``: not built).
PROBLEMS: dict[str, str | None] = {
    "balance": "contactmech.files.plan_balance",
    "pivot": "contactmech.files.plan_pivot",
    "trajopt": "contactmech.files.trajopt_file",
}


class PlanProblem(Protocol):
    """What every problem read from a plan file has."""

    @property
    def problem(self) -> str:
        """The problem's key in :data:`PROBLEMS`."""

    @property
    def name(self) -> str:
        """The file's ``name`` (or the problem's default name)."""


def load_plan(path: str | Path) -> Any:
    """Read a plan file (``.yaml``, ``.yml`` or ``.json``); returns its problem object."""
    return plan_from_data(read_document(path), source=str(path))


def plan_from_data(data: Mapping[str, Any], source: str = "<data>") -> Any:
    """Build the problem of an already-parsed plan document (a :class:`PlanProblem`)."""
    names = ", ".join(PROBLEMS)
    if not isinstance(data, Mapping) or "problem" not in data:
        raise InputError("problem", None, f"is required ({names})", source)
    problem = data["problem"]
    if not isinstance(problem, str) or problem not in PROBLEMS:
        raise InputError("problem", problem, f"must be one of {names}", source)
    module = PROBLEMS[problem]
    if module is None:
        built = ", ".join(k for k, v in PROBLEMS.items() if v is not None)
        raise InputError("problem", problem, f"is not built yet (built: {built})", source)
    return importlib.import_module(module).read_problem(data, source)


def read_weight(data: Mapping[str, Any], key: str, size: int, source: str) -> np.ndarray:
    """A weight: absent (identity), a number ``>= 0`` (times identity) or a matrix."""
    if key not in data or data[key] is None:
        return np.eye(size)
    value = data[key]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return get_float(data, key, source, minimum=0.0) * np.eye(size)
    q = get_array(value, key, source, ndim=2)
    if q.shape != (size, size):
        raise InputError(key, value, f"must be a {size} x {size} matrix (or a number)", source)
    return q


def __getattr__(name: str) -> Any:
    """``BalanceProblem`` lived here before each problem had its own module."""
    if name == "BalanceProblem":
        from contactmech.files.plan_balance import BalanceProblem

        return BalanceProblem
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
