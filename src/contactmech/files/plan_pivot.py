"""Plan files, ``problem: pivot``: a quasi-dynamic pivot of a block
(:mod:`contactmech.planning.pivot`).

Read through :func:`contactmech.files.plan_file.load_plan`; the keys are the arguments of
:func:`~contactmech.planning.plan_pivot` (SI units, radians):

.. code-block:: yaml

    problem: pivot
    name: pivot a cube                # optional
    variant: wrench                   # optional: wrench (default) or finger
    size: [0.1, 0.1]                  # block (a, b), m; it pivots about its lower-left corner
    mass: 0.5                         # kg
    inertia: 0.000833                 # optional: about the centre, default m (a² + b²) / 12
    corner: [0, 0]                    # optional: the pivot corner's world position (table height)
    start_angle: 0                    # optional, radians (0: flat on the table)
    goal_angle: 0.7853981633974483    # radians, 0 ... pi/2
    steps: 20                         # optional, default 20
    time_step: 0.05                   # optional, s, default 0.05
    mu: 0.5                           # optional: the table's friction at the corner, default 0.5
    gravity: 9.81                     # optional, default STANDARD_GRAVITY
    Q_w: 1                            # optional (wrench variant only): number or 3 x 3 matrix
    Q_f: 1                            # optional: number or k x k matrix (k = 2, or 4 with a finger)
    finger:                           # finger variant only (required there)
      point: [0.05, 0.03]             # body frame (from the centre), on a face of the block
      mu: 0.5                         # optional, default 0.5

Unknown keys are errors; every error names the file and the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from contactmech.constants import STANDARD_GRAVITY
from contactmech.errors import InputError
from contactmech.files.plan_file import read_weight
from contactmech.planning.pivot_model import MAX_STEPS, PivotSetup, pivot_setup
from contactmech.schema import (
    check_keys,
    get_choice,
    get_float,
    get_int,
    get_mapping,
    get_vector,
)

__all__ = ["FINGER_KEYS", "PIVOT_KEYS", "PivotProblem", "read_problem"]

PIVOT_KEYS = (
    "problem",
    "name",
    "variant",
    "size",
    "mass",
    "inertia",
    "corner",
    "start_angle",
    "goal_angle",
    "steps",
    "time_step",
    "mu",
    "gravity",
    "Q_w",
    "Q_f",
    "finger",
)
FINGER_KEYS = ("point", "mu")

#: ``pivot_setup``'s argument names as the file spells them.
_FILE_FIELD = {"finger_point": "finger.point", "finger_mu": "finger.mu"}


@dataclass(frozen=True)
class PivotProblem:
    """A pivoting problem read from a file: its name and validated setup."""

    name: str
    setup: PivotSetup
    problem: ClassVar[str] = "pivot"


def read_problem(data: Mapping[str, Any], source: str) -> PivotProblem:
    """Read the keys of a ``problem: pivot`` plan file (module docstring)."""
    check_keys(data, PIVOT_KEYS, source, required=("size", "mass", "goal_angle"))
    name = data.get("name", "pivot")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "must be a non-empty string", source)
    variant = get_choice(data, "variant", source, ("wrench", "finger"), "wrench")
    finger_point = finger_mu = None
    if "finger" in data:
        if variant != "finger":
            raise InputError("finger", data["finger"], "needs variant: finger", source)
        finger = get_mapping(data, "finger", source)
        where = f"{source}, finger"
        check_keys(finger, FINGER_KEYS, where, required=("point",))
        finger_point = get_vector(finger, "point", where, dims=(2,))
        finger_mu = get_float(finger, "mu", where, default=0.5, minimum=0.0)
    elif variant == "finger":
        raise InputError("finger", None, "is required for variant: finger", source)
    k = 4 if variant == "finger" else 2
    if variant == "finger" and "Q_w" in data:
        raise InputError("Q_w", data["Q_w"], "has no use in the finger variant", source)
    inertia = None
    if data.get("inertia") is not None:
        inertia = get_float(data, "inertia", source, strictly_positive=True)
    try:
        setup = pivot_setup(
            get_vector(data, "size", source, dims=(2,)),
            get_float(data, "mass", source, strictly_positive=True),
            get_float(data, "goal_angle", source),
            inertia=inertia,
            start_angle=get_float(data, "start_angle", source, default=0.0),
            steps=get_int(data, "steps", source, 20, minimum=1, maximum=MAX_STEPS),
            time_step=get_float(data, "time_step", source, default=0.05, strictly_positive=True),
            mu=get_float(data, "mu", source, default=0.5, minimum=0.0),
            corner=get_vector(data, "corner", source, dims=(2,), default=[0.0, 0.0]),
            variant=variant,
            finger_point=finger_point,
            finger_mu=finger_mu,
            gravity=get_float(data, "gravity", source, default=STANDARD_GRAVITY, minimum=0.0),
            Q_w=None if variant == "finger" else read_weight(data, "Q_w", 3, source),
            Q_f=read_weight(data, "Q_f", k, source),
        )
    except InputError as error:
        if error.where:
            raise
        field = _FILE_FIELD.get(error.field, error.field)
        raise InputError(field, error.value, error.reason, source) from None
    return PivotProblem(name=name, setup=setup)
