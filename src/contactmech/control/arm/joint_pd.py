"""Joint-space PD control with gravity compensation and a feed-forward torque.

    tau = K_p (q_d - q) - K_d q_d_dot + g(q) + tau_ff

with diagonal gains ``K_p``, ``K_d`` (N m/rad, N m s/rad) and ``g(q)`` the arm's gravity
torques (Lynch & Park, *Modern Robotics*, §11.4.1). With ``K_p = K_d = 0`` it is pure gravity
compensation: an arm at rest stays at rest (``M q_dd = tau - g = 0``). For ``K_p, K_d > 0`` the
set point ``q_d`` is globally asymptotically stable (Takegaki & Arimoto 1981). With
``K_p = K_d = 0`` and a constant ``tau_ff = J^T f`` (notes §2.1, joint torques from contact
forces) an arm pressing on a surface holds the contact force ``f`` in a static equilibrium
(tests/dynamics/test_robots.py, the demo's robot section).

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("one", links=(Link(1.0, 2.0),))
>>> pd = JointPD(arm, gravity=np.array([0.0, -9.81]), kp=0.0, kd=0.0)
>>> state = RobotState.measure(arm, 0.0, np.zeros(1), np.zeros(1))
>>> pd(state).round(6)  # holds a horizontal 2 kg, 1 m link: m g l / 2
array([9.81])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.linalg import eigh

from contactmech.control.arm.base import RobotState, register_controller
from contactmech.dynamics.arm import PlanarArm
from contactmech.dynamics.robot_control_kernels import (
    CTRL_JOINT_PD,
    N_PAR,
    PackedController,
    torques_packed,
)
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_int
from contactmech.validation import finite_float, vector

__all__ = ["JointPD", "gains"]


def gains(value: Any, field: str, n: int, where: str = "") -> np.ndarray:
    """A scalar or ``(n,)`` list of non-negative gains as an ``(n,)`` array."""
    try:
        scalar = np.ndim(value) == 0
    except ValueError:  # a ragged list such as [3, []]
        raise InputError(field, value, "must be a number or a list of numbers", where) from None
    if scalar:
        return np.full(n, finite_float(value, field, where, low=0.0))
    g = vector(value, field, n, where)
    if np.any(g < 0):
        raise InputError(field, value, "must all be >= 0", where)
    return g.copy()


class JointPD:
    """``tau = K_p (q_d - q) - K_d q_dot + g(q) + tau_ff`` (``gravity_compensation`` adds
    ``g``; ``feedforward`` is ``tau_ff`` ``(n,)``, zero by default). The torques are those
    of :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`, which the
    compiled robot step runs from :meth:`packed`."""

    def __init__(
        self,
        arm: PlanarArm,
        gravity: np.ndarray,
        kp: Any = 100.0,
        kd: Any = 20.0,
        target: Any = None,
        gravity_compensation: bool = True,
        period: int = 1,
        feedforward: Any = None,
    ) -> None:
        n = arm.n_joints
        self.arm = arm
        self.gravity = vector(gravity, "gravity", 2)
        self.kp = gains(kp, "kp", n)
        self.kd = gains(kd, "kd", n)
        assert arm.q0 is not None
        self.target = arm.q0.copy() if target is None else vector(target, "target", n).copy()
        self.gravity_compensation = bool(gravity_compensation)
        self.period = int(period)
        self.feedforward = (
            np.zeros(n) if feedforward is None else vector(feedforward, "feedforward", n).copy()
        )

    def gain_rates(self) -> tuple[float, float]:
        """``(k, d)``: the largest eigenvalues of ``M(q)^-1 K_p`` and ``M(q)^-1 K_d`` (1/s², 1/s)
        over the start ``q0`` and the target (:mod:`contactmech.control.arm.stability`)."""
        assert self.arm.q0 is not None
        k = d = 0.0
        for q in (self.arm.q0, self.target):
            m = self.arm.mass_matrix(q)
            k = max(k, float(eigh(np.diag(self.kp), m, eigvals_only=True).max()))
            d = max(d, float(eigh(np.diag(self.kd), m, eigvals_only=True).max()))
        return k, d

    def packed(self) -> PackedController:
        """The parameters :func:`~contactmech.dynamics.robot_control_kernels.controller_kernel`
        reads (``gains`` the columns ``K_p, K_d, q_d, tau_ff``; ``par[0]`` the compensation
        flag): the compiled robot step runs this controller from them."""
        gains = np.column_stack([self.kp, self.kd, self.target, self.feedforward])
        par = np.zeros(N_PAR)
        par[0] = float(self.gravity_compensation)
        return PackedController(
            CTRL_JOINT_PD, max(self.period, 1), gains, par, np.zeros((1, 7)), self.gravity
        )

    def __call__(self, state: RobotState) -> np.ndarray:
        return torques_packed(self.arm, self.packed(), state)


def _from_dict(data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str) -> JointPD:
    keys = ("type", "kp", "kd", "target", "gravity_compensation", "period")
    check_keys(data, keys, where)
    compensate = data.get("gravity_compensation", True)
    if not isinstance(compensate, bool):
        raise InputError("gravity_compensation", compensate, "must be true or false", where)
    n = arm.n_joints
    return JointPD(
        arm,
        gravity,
        kp=gains(data.get("kp", 100.0), "kp", n, where),
        kd=gains(data.get("kd", 20.0), "kd", n, where),
        target=None if data.get("target") is None else vector(data["target"], "target", n, where),
        gravity_compensation=compensate,
        period=get_int(data, "period", where, 1, minimum=1),
    )


register_controller("joint_pd", _from_dict)
