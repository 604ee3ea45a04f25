"""What a robot controller sees and returns, and the registry that builds controllers from files.

The interface itself, :class:`~contactmech.dynamics.controller.Controller` and
:class:`~contactmech.dynamics.controller.RobotState`, lives beside the step that calls it
(:mod:`contactmech.dynamics.controller`); it is importable from here too. A controller is
called by the simulator every ``period`` time steps (its rate is
``1 / (period h)``) with a :class:`RobotState` — the *measured* state of one arm — and returns
joint torques ``tau`` ``(n,)`` that the simulator holds until the next call (zero-order hold)
and clips to the arm's ``torque_limits``. A controller knows the arm's model (the
:class:`~contactmech.dynamics.arm.PlanarArm` it was built for: kinematics, ``M(q)``, ``g(q)``)
but nothing of the simulator's internals.

Scene files name a controller by its ``type``; each controller module registers a factory
``(data, arm, gravity, where) -> Controller`` with :func:`register_controller`, and
:func:`controller_from_dict` builds one, refusing unknown types and (in each factory) unknown
keys.

>>> "joint_pd" in CONTROLLER_TYPES
True
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from contactmech.dynamics.arm import PlanarArm
from contactmech.dynamics.controller import Controller, RobotState
from contactmech.errors import InputError

__all__ = [
    "CONTROLLER_TYPES",
    "Controller",
    "ControllerFactory",
    "RobotState",
    "controller_from_dict",
    "register_controller",
]


ControllerFactory = Callable[[Mapping[str, Any], PlanarArm, np.ndarray, str], Controller]
"""Builds a controller from a file's mapping for ``arm`` under world ``gravity`` ``(2,)``."""

CONTROLLER_TYPES: dict[str, ControllerFactory] = {}
"""Registered controller types, by the ``type`` name a scene file uses."""


def register_controller(name: str, factory: ControllerFactory) -> None:
    """Make ``type: name`` in scene files build a controller with ``factory``."""
    CONTROLLER_TYPES[name] = factory


def controller_from_dict(
    data: Any, arm: PlanarArm, gravity: np.ndarray, where: str = "controller"
) -> Controller:
    """The controller a scene file describes (a mapping with a ``type`` key)."""
    if not isinstance(data, Mapping):
        raise InputError("controller", data, "must be a mapping with a 'type' key", where)
    kind = data.get("type")
    if not isinstance(kind, str) or kind not in CONTROLLER_TYPES:
        known = ", ".join(sorted(CONTROLLER_TYPES))
        raise InputError("type", kind, f"must be one of: {known}", where)
    return CONTROLLER_TYPES[kind](data, arm, np.asarray(gravity, dtype=float), where)
