"""Control for manipulation, in three families, one place each:

- :mod:`contactmech.control.arm`: controllers of the simulator's robot arms. Each maps a
  measured :class:`RobotState` to joint torques (the interface of
  :mod:`contactmech.dynamics.controller`) and registers its scene-file ``type`` in the registry
  of :mod:`~contactmech.control.arm.base`;
- :mod:`contactmech.control.dmp`: Dynamic Movement Primitives (the arm family's
  ``dmp_impedance`` and ``dmp_hybrid`` controllers follow a DMP rollout);
- :mod:`contactmech.control.push`: model-predictive control of the pusher-slider, with its own
  table of controllers (:data:`~contactmech.control.push.loop.CONTROLLERS`) and closed loop.

The modules lived directly in this package in contactmech 0.1 (``control.joint_pd``,
``control.push_mpc``, ...); those names still import the same modules (``MOVED``), so code
written against them keeps working.

>>> from contactmech.control import DMP
>>> DMP(2).n_basis
30
"""

from __future__ import annotations

import importlib
import sys

from contactmech.control.arm import dmp_hybrid as _dmp_hybrid  # noqa: F401  (registers it)
from contactmech.control.arm.base import (
    CONTROLLER_TYPES,
    Controller,
    RobotState,
    controller_from_dict,
    register_controller,
)
from contactmech.control.arm.dmp_impedance import dmp_reference
from contactmech.control.arm.force import ForceControl
from contactmech.control.arm.hybrid import HybridControl
from contactmech.control.arm.impedance import Impedance
from contactmech.control.arm.joint_pd import JointPD
from contactmech.control.arm.schedule import Mode, ModeSchedule, Until
from contactmech.control.arm.task_frame import Reference
from contactmech.control.arm.task_space import TaskSpace
from contactmech.control.dmp import DMP

__all__ = [
    "CONTROLLER_TYPES",
    "DMP",
    "Controller",
    "ForceControl",
    "HybridControl",
    "Impedance",
    "JointPD",
    "Mode",
    "ModeSchedule",
    "Reference",
    "RobotState",
    "TaskSpace",
    "Until",
    "controller_from_dict",
    "dmp_reference",
    "register_controller",
]

#: The 0.1 module names and the family module each now is (the same module object).
MOVED = {
    **{name: f"arm.{name}" for name in ("base", "joint_pd", "task_space", "impedance", "force")},
    **{name: f"arm.{name}" for name in ("hybrid", "schedule", "task_frame")},
    **{name: f"arm.{name}" for name in ("dmp_impedance", "dmp_hybrid")},
    **{f"push_{name}": f"push.{name}" for name in ("mpc", "miqp", "loop", "reference", "task")},
}
for _old, _new in MOVED.items():
    sys.modules[f"{__name__}.{_old}"] = importlib.import_module(f"{__name__}.{_new}")
