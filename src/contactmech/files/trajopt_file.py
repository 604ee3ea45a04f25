"""Plan files with ``problem: trajopt``: contact-implicit trajectory optimisation
(:mod:`contactmech.planning.trajopt`).

A ``model`` names the problem; its other keys are the fields of the problem's dataclass
(:class:`~contactmech.planning.PointMassProblem`, :class:`~contactmech.planning.PushBoxProblem`),
each optional with the dataclass's default (SI units):

.. code-block:: yaml

    problem: trajopt
    model: point_mass          # the point mass of notes §2.4.1 on the ground
    name: point mass, rest to rest   # optional
    mass: 1.0
    mu: 0.3
    start: 0.0
    goal: 1.0
    duration: 2.0
    knots: 40                  # intervals of the time grid
    force_limit: 10.0          # |u| <= force_limit (N)
    gravity: 9.81
    epsilons: [1.0e-2, 1.0e-4, 1.0e-6, 1.0e-8]   # optional relaxation schedule

    problem: trajopt
    model: push_box            # a point finger (velocity input) pushes a box and lets go
    box_size: 0.2
    box_mass: 1.0
    mu: 0.4                    # box-table
    finger_radius: 0.01
    start_gap: 0.1
    goal: 0.3
    release_gap: 0.02
    duration: 2.0
    knots: 50
    speed_limit: 1.0           # |u| <= speed_limit (m/s)

Unknown keys are errors; every error names the file and the field.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from contactmech.errors import InputError
from contactmech.planning.complementarity import EPSILONS
from contactmech.planning.trajopt import MODELS
from contactmech.planning.trajopt_models import PointMassProblem, PushBoxProblem
from contactmech.schema import check_keys, get_float, get_int

__all__ = [
    "MODELS",
    "TrajoptPlan",
    "read_problem",
    "trajopt_from_data",
]


@dataclass(frozen=True)
class TrajoptPlan:
    """A trajopt problem read from a plan file: ``name``, ``setup`` (the model's problem),
    ``epsilons``."""

    name: str
    setup: PointMassProblem | PushBoxProblem
    epsilons: tuple[float, ...]
    problem: ClassVar[str] = "trajopt"


def read_problem(data: Mapping[str, Any], source: str) -> TrajoptPlan:
    """Read the keys of a ``problem: trajopt`` plan file (the plan_file reader protocol)."""
    return trajopt_from_data(data, source)


def trajopt_from_data(data: Mapping[str, Any], source: str = "<data>") -> TrajoptPlan:
    """Build the trajopt plan of a parsed plan document (``problem: trajopt``)."""
    model = data.get("model")
    if model not in MODELS:
        raise InputError("model", model, f"must be one of {', '.join(MODELS)}", source)
    cls = MODELS[model]
    fields = {f.name: f for f in dataclasses.fields(cls)}
    check_keys(data, ("problem", "model", "name", "epsilons", *fields), source)
    name = data.get("name", model.replace("_", " "))
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", source)
    values: dict[str, Any] = {}
    for key in fields:
        if key in data:
            read = get_int if key == "knots" else get_float
            values[key] = read(data, key, source, 0)
    try:
        problem = cls(**values)
    except InputError as exc:  # name the file
        raise InputError(exc.field, exc.value, exc.reason, source) from None
    return TrajoptPlan(name=name, setup=problem, epsilons=_epsilons(data, source))


def _epsilons(data: Mapping[str, Any], source: str) -> tuple[float, ...]:
    if "epsilons" not in data:
        return EPSILONS
    raw = data["epsilons"]
    if not isinstance(raw, list) or not raw:
        raise InputError("epsilons", raw, "must be a non-empty list of numbers", source)
    eps = tuple(get_float({"epsilons": e}, "epsilons", source, strictly_positive=True) for e in raw)
    if any(b > a for a, b in itertools.pairwise(eps)):
        raise InputError("epsilons", raw, "must be decreasing", source)
    return eps
