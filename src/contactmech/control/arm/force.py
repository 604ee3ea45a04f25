"""Explicit force control along a direction: PI on the measured contact force, plus damping
(Whitney, "Historical perspective and state of the art in robot force control", IJRR 6(1),
1987; Lynch & Park, *Modern Robotics*, §11.5):

    e(t) = f_d - f_m,    f_m = -n . f_c,
    F    = n (f_d + k_p e + u_I) - D x_dot,    u_I = clip(k_i int e dt, +-integral_limit),
    tau  = J(q)^T F + g(q),

with ``n`` the unit direction ``(2,)`` (world) along which the end effector pushes, ``f_d``
the desired pushing force (N), ``f_c`` the measured contact force *on* the end-effector link
``(2,)`` (so the end effector pushes on its environment with ``-f_c``), ``k_p``
(dimensionless), ``k_i`` (1/s) and the damping ``D`` (N s/m, :func:`task_gains`). The
feed-forward ``f_d`` makes the static error zero with ``k_p = k_i = 0`` when the arm model is
exact; the integral removes what the model misses.

**Rigid contact.** Against a rigid body the measured force answers the command within one
controller period, so the proportional loop is the map ``e_{k+1} = -k_p e_k``: it converges
only for ``k_p < 1`` (default 0.5). The integral is clamped (anti-windup), so that in free
space, where ``f_m = 0``, the end effector approaches with the bounded force
``(1 + k_p) f_d + integral_limit`` against the damping.

The integral starts at zero and integrates with the measured time between calls; it is reset
when time goes backwards (a new simulation) or by :meth:`ForceControl.reset`.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.0, np.pi / 2])
>>> ctl = ForceControl(arm, np.zeros(2), direction=[1.0, 0.0], force=10.0, kp=0.0, ki=0.0)
>>> ctl(RobotState.measure(arm, 0.0, arm.q0, np.zeros(2))).round(9)   # J^T (10, 0)
array([-10., -10.])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import RobotState, register_controller
from contactmech.control.arm.task_frame import flag, task_gains, unit_direction
from contactmech.dynamics.arm import PlanarArm
from contactmech.schema import check_keys, get_float, get_int
from contactmech.validation import finite_float, vector

__all__ = ["ForceControl", "ForceIntegrator"]


class ForceIntegrator:
    """``u_I = clip(k_i int e dt, +-limit)`` per component, integrated on measured time."""

    def __init__(self, ki: np.ndarray, limit: np.ndarray) -> None:
        self.ki = ki
        self.limit = limit
        self.reset()

    def reset(self) -> None:
        """Forget the integral and the last time."""
        self.value = np.zeros_like(self.ki)
        self.last_time: float | None = None

    def update(self, error: np.ndarray, time: float) -> np.ndarray:
        """Add ``k_i e dt`` (``dt`` since the last call; 0 on the first) and return ``u_I``."""
        if self.last_time is not None and time < self.last_time:
            self.reset()
        dt = 0.0 if self.last_time is None else time - self.last_time
        self.last_time = time
        self.value = np.clip(self.value + self.ki * error * dt, -self.limit, self.limit)
        return self.value.copy()


class ForceControl:
    """Push with ``force`` (N) along ``direction`` ``(2,)``; PI on the measured force."""

    def __init__(
        self,
        arm: PlanarArm,
        gravity: np.ndarray,
        direction: Any,
        force: float,
        kp: float = 0.5,
        ki: float = 20.0,
        damping: Any = 20.0,
        integral_limit: float | None = None,
        gravity_compensation: bool = True,
        period: int = 1,
    ) -> None:
        self.arm = arm
        self.gravity = vector(gravity, "gravity", 2)
        self.direction = unit_direction(direction, "direction")
        self.target_force = finite_float(force, "force")
        self.kp = finite_float(kp, "kp", low=0.0)
        self.ki = finite_float(ki, "ki", low=0.0)
        self.damping = task_gains(damping, "damping")
        limit = abs(self.target_force) if integral_limit is None else integral_limit
        self.integral_limit = finite_float(limit, "integral_limit", low=0.0)
        self.integrator = ForceIntegrator(np.array([self.ki]), np.array([self.integral_limit]))
        self.gravity_compensation = bool(gravity_compensation)
        self.period = int(period)

    def reset(self) -> None:
        """Zero the integral (a new run)."""
        self.integrator.reset()

    def measured_force(self, state: RobotState) -> float:
        """The force ``f_m = -n . f_c`` (N) the end effector applies along ``n``."""
        return float(-self.direction @ state.contact_force)

    def __call__(self, state: RobotState) -> np.ndarray:
        error = self.target_force - self.measured_force(state)
        u_i = float(self.integrator.update(np.array([error]), state.time)[0])
        push = self.target_force + self.kp * error + u_i
        f = self.direction * push - self.damping @ state.ee_velocity[:2]
        tau = self.arm.jacobian(state.q).T @ f
        if self.gravity_compensation:
            tau = tau + self.arm.gravity_torques(state.q, self.gravity)
        return np.asarray(tau)


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> ForceControl:
    keys = (
        "type",
        "direction",
        "force",
        "kp",
        "ki",
        "damping",
        "integral_limit",
        "gravity_compensation",
        "period",
    )
    check_keys(data, keys, where, required=("direction", "force"))
    limit = data.get("integral_limit")
    return ForceControl(
        arm,
        gravity,
        direction=unit_direction(data["direction"], "direction", where),
        force=get_float(data, "force", where),
        kp=get_float(data, "kp", where, 0.5, minimum=0.0),
        ki=get_float(data, "ki", where, 20.0, minimum=0.0),
        damping=task_gains(data.get("damping", 20.0), "damping", where),
        integral_limit=None
        if limit is None
        else get_float(data, "integral_limit", where, minimum=0.0),
        gravity_compensation=flag(data, "gravity_compensation", True, where),
        period=get_int(data, "period", where, 1, minimum=1),
    )


register_controller("force", _from_dict)
