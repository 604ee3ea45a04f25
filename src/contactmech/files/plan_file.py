"""Plan files (YAML or JSON, by extension): planning through contact (balance, pivoting,
trajectory optimisation), push planning and grasp planning (docs/file-formats.md, plan files).

A plan file names its ``problem``; each problem's keys are read by its own module, listed
with its solver, report and figures in the one registry
:data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`:

- ``balance``: :mod:`contactmech.files.plan_balance` (static balance);
- ``pivot``: :mod:`contactmech.files.plan_pivot` (quasi-dynamic pivoting);
- ``trajopt``: :mod:`contactmech.files.trajopt_file` (contact-implicit trajectory
  optimisation);
- ``push``: :mod:`contactmech.files.push_plan_file` (a push-plan file, sticking pushes to a
  goal);
- ``grasp``: :mod:`contactmech.files.object_file` (a grasp-object file, grasps sampled and
  ranked with the default settings of ``contactmech plan-grasp``).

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
from contactmech.files.plan_problems import PLAN_PROBLEMS
from contactmech.schema import get_array, get_float, read_document

__all__ = ["PROBLEMS", "PlanProblem", "load_plan", "plan_from_data", "read_weight"]

#: Every problem a plan file may name, and the module that reads it: the ``reader`` column of
#: :data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`.
PROBLEMS: dict[str, str] = {name: kind.reader for name, kind in PLAN_PROBLEMS.items()}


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
    return importlib.import_module(PROBLEMS[problem]).read_problem(data, source)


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
