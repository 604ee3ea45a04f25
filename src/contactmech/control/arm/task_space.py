"""Task-space (operational-space) control of the end-effector position (Khatib, "A unified
approach for motion and force control of robot manipulators: the operational space
formulation", IEEE J. Robotics and Automation 3(1), 1987):

    a*  = x_d_ddot + K_p (x_d - x) + K_d (x_d_dot - x_dot)
    tau = J^T Lambda (a* - J_dot q_dot) + C(q, q_dot) q_dot + g(q) + N^T tau_0,

with ``Lambda = (J M^-1 J^T)^-1`` the ``(2, 2)`` operational-space inertia, ``J_dot q_dot``
from :func:`~contactmech.control.arm.task_frame.jacobian_dot_qd`, and, for a redundant arm
(``n > 2``), the dynamically consistent null-space projector ``N^T = I - J^T J_bar^T``,
``J_bar = M^-1 J^T Lambda``, applied to joint damping ``tau_0 = -d_null q_dot``.

Without contact the closed loop is exactly ``x_ddot = a*`` (substitute in
``M q_dd + C q_d + g = tau`` and use ``x_dd = J q_dd + J_dot q_d`` and ``J M^-1 N^T = 0``),
so the position error obeys ``e_dd + K_d e_d + K_p e = 0`` whatever the configuration: with
``K_d = 2 sqrt(K_p)`` it is critically damped. ``K_p`` (1/s^2) and ``K_d`` (1/s) are
acceleration gains, scalars, ``(2,)`` or ``(2, 2)`` (:func:`task_gains`).

**Singularities.** ``Lambda`` is computed with
:func:`~contactmech.control.arm.task_frame.robust_inverse` (Nakamura & Hanafusa's variable
damping, relative threshold ``threshold``): exact away from singular configurations, bounded
at them (the lost direction is then simply not driven).

>>> from contactmech.control.arm.task_frame import jacobian_dot_qd
>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.3, 1.2])
>>> ctl = TaskSpace(arm, np.array([0.0, -9.81]), kp=25.0, kd=10.0, target=[1.0, 1.0])
>>> state = RobotState.measure(arm, 0.0, arm.q0, [0.2, -0.1])
>>> qdd = arm.forward_dynamics(state.q, state.qd, ctl(state), [0.0, -9.81])
>>> xdd = arm.jacobian(state.q) @ qdd + jacobian_dot_qd(arm, state.q, state.qd)
>>> bool(np.allclose(xdd, ctl.command(state)))   # the closed loop is x_dd = a*
True
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import RobotState, register_controller
from contactmech.control.arm.task_frame import (
    DEFAULT_THRESHOLD,
    Reference,
    reference_from,
    task_gains,
)
from contactmech.dynamics.arm import PlanarArm
from contactmech.dynamics.robot_control_kernels import (
    CTRL_TASK_SPACE,
    N_PAR,
    PackedController,
    torques_packed,
)
from contactmech.schema import check_keys, get_float, get_int
from contactmech.validation import finite_float, vector

__all__ = ["TaskSpace"]


class TaskSpace:
    """Operational-space PD control of the end-effector position (module docstring), its
    torques those of :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`
    (which the compiled robot step runs from :meth:`packed`).

    ``target`` ``(2,)`` or ``reference`` (default: hold the initial end-effector position);
    ``null_damping`` (N m s/rad) damps the null-space motion of a redundant arm;
    ``threshold`` is the relative eigenvalue below which ``Lambda`` is damped.
    """

    def __init__(
        self,
        arm: PlanarArm,
        gravity: np.ndarray,
        kp: Any = 100.0,
        kd: Any = 20.0,
        target: Any = None,
        reference: Reference | None = None,
        null_damping: float = 1.0,
        threshold: float = DEFAULT_THRESHOLD,
        period: int = 1,
    ) -> None:
        self.arm = arm
        self.gravity = vector(gravity, "gravity", 2)
        self.kp = task_gains(kp, "kp")
        self.kd = task_gains(kd, "kd")
        self.reference = Reference.given_or_hold(reference, target, arm)
        self.null_damping = finite_float(null_damping, "null_damping", low=0.0)
        self.threshold = finite_float(threshold, "threshold", low=0.0, high=1.0)
        self.period = int(period)

    def gain_rates(self) -> tuple[float, float]:
        """``(k, d)``: the largest eigenvalues of ``K_p`` and ``K_d`` (1/s², 1/s; the closed
        loop is ``e_dd + K_d e_d + K_p e = 0``), ``d`` at least the null-space damping's rate
        ``d_null λ_max(M(q0)^-1)`` (:mod:`contactmech.control.arm.stability`)."""
        k = float(np.linalg.eigvalsh(self.kp).max())
        d = float(np.linalg.eigvalsh(self.kd).max())
        if self.arm.n_joints > 2 and self.null_damping > 0.0 and self.arm.q0 is not None:
            m_min = float(np.linalg.eigvalsh(self.arm.mass_matrix(self.arm.q0)).min())
            d = max(d, self.null_damping / m_min)
        return k, d

    def command(self, state: RobotState) -> np.ndarray:
        """The commanded end-effector acceleration ``a*`` ``(2,)``."""
        x_d, v_d, a_d = self.reference.at(state.time)
        e = x_d - state.ee_pose[:2]
        e_dot = v_d - state.ee_velocity[:2]
        return np.asarray(a_d + self.kp @ e + self.kd @ e_dot)

    def packed(self) -> PackedController:
        """The parameters :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`
        reads (``par``: ``K_p``, ``K_d`` row-major, ``d_null``, ``threshold``; ``ref`` the
        reference's samples): the compiled robot step runs this controller from them."""
        par = np.zeros(N_PAR)
        par[0:4] = self.kp.ravel()
        par[4:8] = self.kd.ravel()
        par[8], par[9] = self.null_damping, self.threshold
        n = self.arm.n_joints
        return PackedController(
            CTRL_TASK_SPACE, max(self.period, 1), np.zeros((n, 4)), par, self.reference.packed,
            self.gravity,
        )  # fmt: skip

    def __call__(self, state: RobotState) -> np.ndarray:
        return torques_packed(self.arm, self.packed(), state)


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> TaskSpace:
    keys = ("type", "kp", "kd", "target", "path", "null_damping", "threshold", "period")
    check_keys(data, keys, where)
    threshold = get_float(data, "threshold", where, DEFAULT_THRESHOLD, minimum=0.0)
    return TaskSpace(
        arm,
        gravity,
        kp=task_gains(data.get("kp", 100.0), "kp", where),
        kd=task_gains(data.get("kd", 20.0), "kd", where),
        reference=reference_from(data, where) if ("target" in data or "path" in data) else None,
        null_damping=get_float(data, "null_damping", where, 1.0, minimum=0.0),
        threshold=finite_float(threshold, "threshold", where, high=1.0),
        period=get_int(data, "period", where, 1, minimum=1),
    )


register_controller("task_space", _from_dict)
