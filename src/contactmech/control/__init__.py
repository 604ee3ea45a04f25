"""Control for manipulation: robot controllers and Dynamic Movement Primitives.

Controllers (:mod:`~contactmech.control.base`) map a measured :class:`RobotState` to joint
torques; each controller module registers its scene-file ``type``.

>>> from contactmech.control import DMP
>>> DMP(2).n_basis
30
"""

from __future__ import annotations

from contactmech.control import dmp_hybrid as _dmp_hybrid  # noqa: F401  (registers dmp_hybrid)
from contactmech.control.base import (
    CONTROLLER_TYPES,
    Controller,
    RobotState,
    controller_from_dict,
    register_controller,
)
from contactmech.control.dmp import DMP
from contactmech.control.dmp_impedance import dmp_reference
from contactmech.control.force import ForceControl
from contactmech.control.hybrid import HybridControl
from contactmech.control.impedance import Impedance
from contactmech.control.joint_pd import JointPD
from contactmech.control.schedule import Mode, ModeSchedule, Until
from contactmech.control.task_frame import Reference
from contactmech.control.task_space import TaskSpace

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
