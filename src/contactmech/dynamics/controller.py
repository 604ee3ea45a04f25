"""The interface the simulator calls to drive a robot arm: :class:`RobotState` in, torques out.

The step (:mod:`.robot_step`, :mod:`.robot_simulate`) calls a :class:`Controller` every
``period`` time steps with the *measured* :class:`RobotState` of one arm and holds the joint
torques it returns (zero-order hold), clipped to the arm's ``torque_limits``. The interface
lives here, beside the step that calls it; :mod:`contactmech.control` implements it (and
builds controllers from files), so ``control`` depends on ``dynamics`` and never the reverse.

>>> from contactmech.dynamics.arm import Link
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)))
>>> RobotState.measure(arm, 0.0, [0.0, 0.0], [0.0, 1.0]).ee_velocity.round(12).tolist()
[0.0, 1.0, 1.0]
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from contactmech.dynamics.arm import PlanarArm
from contactmech.validation import vector

__all__ = ["Controller", "RobotState"]


@dataclass(frozen=True, eq=False)
class RobotState:
    """The measured state of one arm at time ``time`` (s).

    ``q``, ``qd``: ``(n,)`` joint angles and rates; ``ee_pose``: ``(3,)`` end-effector
    ``(x, y, phi)``; ``ee_velocity``: ``(3,)`` its rate ``J(q) q_d`` (with ``phi_dot``);
    ``contact_force``: ``(2,)`` world-frame force that contacts applied to the end-effector
    link over the last step (impulse / h); ``in_contact``: whether any link touches anything;
    ``sensors``: the scene's sensor readings of the last step by sensor name (``(3,)`` or
    ``(taxels,)``, noise included; :mod:`.sensors`; empty before the first step).
    """

    time: float
    q: np.ndarray
    qd: np.ndarray
    ee_pose: np.ndarray
    ee_velocity: np.ndarray
    contact_force: np.ndarray
    in_contact: bool
    sensors: Mapping[str, np.ndarray] = field(default_factory=dict)

    @classmethod
    def measure(
        cls,
        arm: PlanarArm,
        time: float,
        q: np.ndarray,
        qd: np.ndarray,
        contact_force: np.ndarray | None = None,
        in_contact: bool = False,
        sensors: Mapping[str, np.ndarray] | None = None,
    ) -> RobotState:
        """The state of ``arm`` at joint state ``(q, qd)`` with the given contact reading
        (``q`` and ``qd`` checked here, then :meth:`measure_checked`)."""
        force = np.zeros(2) if contact_force is None else np.asarray(contact_force, float)
        qd = vector(qd, "qd", arm.n_joints, f"robot {arm.name!r}").copy()
        return cls.measure_checked(
            arm, time, arm._q(q).copy(), qd, force.copy(), bool(in_contact), sensors
        )

    @classmethod
    def measure_checked(
        cls,
        arm: PlanarArm,
        time: float,
        q: np.ndarray,
        qd: np.ndarray,
        contact_force: np.ndarray,
        in_contact: bool,
        sensors: Mapping[str, np.ndarray] | None = None,
    ) -> RobotState:
        """:meth:`measure` of checked float arrays ``q, qd (n,)`` and ``contact_force (2,)``,
        kept as they are (the simulator's loop passes rows of its trajectory)."""
        phi = arm.link_angles_checked(q)
        joints = arm._joints(phi)
        tip = joints[-1]
        linear = arm._point_jacobian(joints, arm.n_joints - 1, tip) @ qd
        return cls(
            time=time,
            q=q,
            qd=qd,
            ee_pose=np.array([tip[0], tip[1], phi[-1]]),
            ee_velocity=np.array([linear[0], linear[1], qd.sum()]),
            contact_force=contact_force,
            in_contact=in_contact,
            sensors=dict(sensors) if sensors else {},
        )


@runtime_checkable
class Controller(Protocol):
    """Joint torques from a measured state, run every ``period`` simulator steps.

    A controller may also offer ``packed()``, returning the
    :class:`~contactmech.dynamics.robot_control_kernels.PackedController` whose
    :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel` torques its
    ``__call__`` returns: the compiled robot step (:mod:`.robot_packed`) then runs it inside
    its loop. Any other controller is called from Python on the reference step."""

    period: int

    def __call__(self, state: RobotState) -> np.ndarray:
        """Joint torques ``(n,)`` (N m) for the measured ``state``."""
        ...
