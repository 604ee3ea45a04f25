"""Plan files, ``problem: balance``: a static-balance problem (:mod:`contactmech.planning.balance`).

Read through :func:`contactmech.files.plan_file.load_plan`. The keys (SI units, radians):

.. code-block:: yaml

    problem: balance
    name: square on its corner        # optional
    center: [0, 0]                    # optional: where the robot's wrench acts (default: origin)
    contacts:                         # as in grasp files: normals into the object
      - {point: [-0.5, -0.5], normal: [0.5, 0.8660254037844386], mu: 0.3}
    # the external wrench about the center: either given ...
    external_wrench: [-8.660254037844386, -5.0, 0.0]
    # ... or gravity through the center: -mass * gravity * (cos angle, sin angle[, 0])
    # mass: 1
    # gravity: 10                     # default STANDARD_GRAVITY (9.81)
    # angle: 0.5235987755982988       # radians, default pi/2 (gravity along -y)
    Q_w: 1                            # optional: a number (times I) or a matrix; default I
    Q_f: 1                            # optional: the same for the contact forces

Unknown keys are errors; every error names the file and the field.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.errors import InputError
from contactmech.files.grasp_file import read_contacts
from contactmech.files.plan_file import read_weight
from contactmech.grasp.model import Grasp
from contactmech.schema import check_keys, get_float, get_vector
from contactmech.validation import MAX_MAGNITUDE

__all__ = ["BALANCE_KEYS", "BalanceProblem", "read_problem"]

BALANCE_KEYS = (
    "problem",
    "name",
    "center",
    "contacts",
    "external_wrench",
    "mass",
    "gravity",
    "angle",
    "Q_w",
    "Q_f",
)
GRAVITY_KEYS = ("mass", "gravity", "angle")


@dataclass(frozen=True)
class BalanceProblem:
    """A static-balance problem read from a file: the arguments of
    :func:`~contactmech.planning.static_balance`."""

    name: str
    grasp: Grasp
    external_wrench: np.ndarray
    Q_w: np.ndarray
    Q_f: np.ndarray
    problem: ClassVar[str] = "balance"


def read_problem(data: Mapping[str, Any], source: str) -> BalanceProblem:
    """Read the keys of a ``problem: balance`` plan file (module docstring)."""
    check_keys(data, BALANCE_KEYS, source, required=("contacts",))
    name = data.get("name", "balance")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", source)
    contacts = read_contacts(data["contacts"], source)
    dim = contacts[0].dim
    center = get_vector(data, "center", source, dims=(dim,), default=[0.0] * dim)
    grasp = Grasp(tuple(contacts), center=center, name=name, where=source)
    m = grasp.wrench_dim
    k = sum(c.num_components for c in contacts)
    return BalanceProblem(
        name=name,
        grasp=grasp,
        external_wrench=_external_wrench(data, dim, source),
        Q_w=read_weight(data, "Q_w", m, source),
        Q_f=read_weight(data, "Q_f", k, source),
    )


def _external_wrench(data: Mapping[str, Any], dim: int, source: str) -> np.ndarray:
    """``external_wrench``, or gravity ``-m g (cos angle, sin angle[, 0])`` with no torque."""
    m = 3 if dim == 2 else 6
    given = [key for key in GRAVITY_KEYS if key in data]
    if "external_wrench" in data:
        if given:
            raise InputError(
                given[0], data[given[0]], "cannot be combined with external_wrench", source
            )
        return get_vector(data, "external_wrench", source, dims=(m,))
    if "mass" not in data:
        raise InputError("external_wrench", None, "is required (or mass, gravity, angle)", source)
    mass = get_float(data, "mass", source, strictly_positive=True)
    gravity = get_float(data, "gravity", source, default=STANDARD_GRAVITY, minimum=0.0)
    angle = get_float(data, "angle", source, default=math.pi / 2)
    wrench = np.zeros(m)
    weight = mass * gravity
    if not weight <= MAX_MAGNITUDE:
        raise InputError("mass", data["mass"], f"times gravity is beyond {MAX_MAGNITUDE:g}", source)
    wrench[:2] = -weight * np.array([math.cos(angle), math.sin(angle)])
    return wrench
