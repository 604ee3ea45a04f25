"""Impedance control at the end effector (Hogan, "Impedance control: an approach to
manipulation", ASME J. Dyn. Syst. Meas. Control 107, 1985; Lynch & Park, *Modern Robotics*,
§11.6):

    F = K (x_d - x) + D (x_d_dot - x_dot) + f_ff,      tau = J(q)^T F + g(q),

with ``x, x_dot`` the measured end-effector position and velocity ``(2,)`` (world, m),
stiffness ``K`` (N/m) and damping ``D`` (N s/m) as ``(2, 2)`` matrices
(:func:`~contactmech.control.arm.task_frame.task_gains`), the reference ``x_d(t)`` of a
:class:`~contactmech.control.arm.task_frame.Reference` and a constant feed-forward force
``f_ff`` ``(2,)`` (N). For a constant target ``x_d_dot = 0`` and the law is the textbook
``F = K (x_d - x) - D x_dot``.

Closed forms (tests/control/test_impedance.py): at rest against a wall of stiffness ``k_e`` at
``x_w`` the end effector settles where ``K (x_d - x) = k_e (x - x_w)``, i.e.
``x_ss = (K x_d + k_e x_w) / (K + k_e)`` with contact force ``K k_e (x_d - x_w) / (K + k_e)``;
a rigid wall (``k_e -> inf``) takes ``K (x_d - x_w)``. On a point mass ``m``,
``D = 2 sqrt(m K)`` is critical damping: the approach never overshoots. On an arm the
apparent mass ``Lambda(q) = (J M^-1 J^T)^-1`` varies with the configuration, so this is a
guide rather than a guarantee.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.0, np.pi / 2])
>>> ctl = Impedance(arm, np.zeros(2), stiffness=100.0, damping=0.0, target=[1.1, 1.0])
>>> ctl(RobotState.measure(arm, 0.0, arm.q0, np.zeros(2))).round(9)  # J^T (10, 0)
array([-10., -10.])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import RobotState, register_controller
from contactmech.control.arm.task_frame import Reference, flag, reference_from, task_gains
from contactmech.dynamics.arm import PlanarArm
from contactmech.dynamics.robot_control_kernels import (
    CTRL_IMPEDANCE,
    N_PAR,
    PackedController,
    torques_packed,
)
from contactmech.schema import check_keys, get_int
from contactmech.validation import vector

__all__ = ["Impedance"]


class Impedance:
    """``tau = J^T (K (x_d - x) + D (x_d_dot - x_dot) + f_ff) + g(q)`` (module docstring),
    the torques of :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`
    (which the compiled robot step runs from :meth:`packed`; :meth:`force` is its ``F``).

    ``target`` ``(2,)`` or ``reference`` (a :class:`Reference`; default: hold the initial
    end-effector position); ``force`` ``(2,)`` the feed-forward ``f_ff``.
    """

    def __init__(
        self,
        arm: PlanarArm,
        gravity: np.ndarray,
        stiffness: Any = 100.0,
        damping: Any = 20.0,
        target: Any = None,
        reference: Reference | None = None,
        force: Any = None,
        gravity_compensation: bool = True,
        period: int = 1,
    ) -> None:
        self.arm = arm
        self.gravity = vector(gravity, "gravity", 2)
        self.stiffness = task_gains(stiffness, "stiffness")
        self.damping = task_gains(damping, "damping")
        self.reference = Reference.given_or_hold(reference, target, arm)
        self.feedforward = np.zeros(2) if force is None else vector(force, "force", 2).copy()
        self.gravity_compensation = bool(gravity_compensation)
        self.period = int(period)

    def force(self, x: np.ndarray, x_dot: np.ndarray, time: float) -> np.ndarray:
        """The commanded end-effector force ``F`` ``(2,)`` at position ``x``, velocity ``x_dot``."""
        x_d, v_d, _ = self.reference.at(time)
        return np.asarray(
            self.stiffness @ (x_d - x) + self.damping @ (v_d - x_dot) + self.feedforward
        )

    def packed(self) -> PackedController:
        """The parameters :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`
        reads (``par``: ``K``, ``D`` row-major, ``f_ff``, the compensation flag; ``ref`` the
        reference's samples): the compiled robot step runs this controller from them."""
        par = np.zeros(N_PAR)
        par[0:4] = self.stiffness.ravel()
        par[4:8] = self.damping.ravel()
        par[8:10] = self.feedforward
        par[10] = float(self.gravity_compensation)
        n = self.arm.n_joints
        return PackedController(
            CTRL_IMPEDANCE, max(self.period, 1), np.zeros((n, 4)), par, self.reference.packed,
            self.gravity,
        )  # fmt: skip

    def __call__(self, state: RobotState) -> np.ndarray:
        return torques_packed(self.arm, self.packed(), state)


#: Keys of an ``impedance`` controller in a scene file.
IMPEDANCE_KEYS = (
    "type",
    "stiffness",
    "damping",
    "target",
    "path",
    "force",
    "gravity_compensation",
    "period",
)


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> Impedance:
    check_keys(data, IMPEDANCE_KEYS, where)
    return Impedance(
        arm,
        gravity,
        stiffness=task_gains(data.get("stiffness", 100.0), "stiffness", where),
        damping=task_gains(data.get("damping", 20.0), "damping", where),
        reference=reference_from(data, where) if ("target" in data or "path" in data) else None,
        force=None if data.get("force") is None else vector(data["force"], "force", 2, where),
        gravity_compensation=flag(data, "gravity_compensation", True, where),
        period=get_int(data, "period", where, 1, minimum=1),
    )


register_controller("impedance", _from_dict)
