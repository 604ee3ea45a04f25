"""Hybrid position–force control (Raibert & Craig, "Hybrid position/force control of
manipulators", ASME J. Dyn. Syst. Meas. Control 103(2), 1981; Lynch & Park, *Modern
Robotics*, §11.6).

**Task frame.** The constraint frame is the world frame turned by ``frame_angle`` ``theta``:
its axes are the columns of ``R = R(theta)``, task coordinates of a world vector ``v`` are
``R^T v``. The selection ``S = diag(s)``, ``s_i in {0, 1}``, marks the task axes that are
*position* controlled (``s_i = 1``, the free directions); ``I - S`` the *force* controlled
ones (the constrained directions). For a wall with inward normal ``n`` choose ``theta`` so
that a task axis is along ``-n`` (the pushing direction) and select it for force.

**Law**, with every quantity in task coordinates (``~``):

    F~_pos   = K (x~_d - x~) + D (x~_d_dot - x~_dot) + clip(k_ip int (x~_d - x~) dt, +-lim_p)
    F~_force = f~_d + k_p e~ + u~_I - D x~_dot,   e~ = f~_d - f~_m,  f~_m = -R^T f_c,
    F        = R (S F~_pos + (I - S) F~_force),    tau = J(q)^T F + g(q),

with ``K``, ``D`` (N/m, N s/m) diagonal in the task frame, ``f~_d`` the desired force the end
effector applies on the environment along the force axes (N), ``f_c`` the measured contact
force on the end-effector link, ``u~_I = clip(k_i int e~ dt, +-lim)`` and ``lim`` the
``integral_limit`` (N). Each axis is either a PD (PID with ``position_ki`` ``k_ip`` > 0,
N/(m s)) position servo or the PI force servo of :mod:`~contactmech.control.arm.force`, so at
rest the applied force along the force axes is ``f~_d`` exactly once the integral has
settled. Along the position axes, Coulomb friction ``mu f_n`` stops a PD servo anywhere
within ``mu f_n / K`` of the target; the position integral (default 0: off) removes that
error (clamped at ``lim_p``, ``position_integral_limit``, default ``lim``; a bound near
the friction force ``mu f_d`` limits the overshoot the wound-up integral causes once the end
effector breaks free).

**Decoupling** (``decoupling``, default off). The arm's end-effector dynamics couple the
axes: with ``G = R^T J M^-1 J^T R`` (the inverse operational-space inertia, Khatib 1987) and
``b = R^T (J_dot q_dot - J M^-1 C q_dot)``, the task acceleration is
``x~_dd = G (F~ + f~_c) + b``. Against a rigid surface ``x~_dd`` vanishes along the force
axes ``c``, so the contact force there is
``f~_c,c = -F~_c - G_cc^-1 (G_cp (F~_p + f~_c,p) + b_c)``: a tangential force the contact
does not balance (the stroke's inertia, friction) leaks into the normal force (here by
``|G_cp / G_cc|`` up to about 1). With decoupling on the law adds, while the end effector
slides along the free axes ``p`` (speed above :data:`STICK_SPEED`), the feedforward
and friction cancellation ``F~_p += Lambda_pp a~_d,p - f~_c,p`` (``Lambda = G^-1``, the
reference acceleration ``a~_d``, the measured tangential contact force) and on the force axes
``F~_c -= G_cc^-1 (G_cp (F~_p + f~_c,p) + b_c)``, which makes ``f~_c,c = -F~_c`` up to the
change of friction over one step; while sticking ``F~_p + f~_c,p = 0`` and only ``b_c`` is
cancelled. ``f~_c`` is measured a step late, so keep ``kp`` small (0 in
``scene_dmp_wipe.yaml``): the force loop already has unit feed-through.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.0, np.pi / 2])
>>> ctl = HybridControl(arm, np.zeros(2), selection=[0, 1], force=[10.0, 0.0],
...                     stiffness=100.0, target=[1.0, 1.0], kp=0.0, ki=0.0)
>>> ctl(RobotState.measure(arm, 0.0, arm.q0, np.zeros(2))).round(9)  # J^T (10, 0)
array([-10., -10.])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import RobotState, register_controller
from contactmech.control.arm.force import ForceIntegrator
from contactmech.control.arm.joint_pd import gains
from contactmech.control.arm.task_frame import (
    Reference,
    flag,
    jacobian_dot_qd,
    reference_from,
    robust_inverse,
    rotation,
)
from contactmech.dynamics.arm import PlanarArm
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_float, get_int
from contactmech.validation import finite_float, vector

__all__ = ["STICK_SPEED", "HybridControl"]

#: Tangential end-effector speed (m/s) below which ``decoupling`` treats the contact as sticking.
STICK_SPEED = 1e-3


def _selection(value: Any, where: str = "") -> np.ndarray:
    s = vector(value, "selection", 2, where)
    if not np.all((s == 0.0) | (s == 1.0)):
        raise InputError("selection", value, "entries must be 0 (force) or 1 (position)", where)
    return s.copy()


class HybridControl:
    """Position along the selected task axes, force along the others (module docstring).

    ``selection`` ``(2,)`` of 0/1; ``frame_angle`` (rad); ``stiffness``, ``damping``
    ``(2,)`` or scalars in the task frame; ``force`` ``(2,)`` the task-frame ``f~_d`` (only
    its force-axis entries are used); ``target``/``reference`` in world coordinates
    (default: hold the initial end-effector position); ``decoupling`` adds the inertial
    decoupling and friction cancellation of the module docstring.
    """

    def __init__(
        self,
        arm: PlanarArm,
        gravity: np.ndarray,
        selection: Any,
        force: Any,
        frame_angle: float = 0.0,
        stiffness: Any = 100.0,
        damping: Any = 20.0,
        target: Any = None,
        reference: Reference | None = None,
        kp: float = 0.5,
        ki: float = 20.0,
        integral_limit: float | None = None,
        position_ki: float = 0.0,
        position_integral_limit: float | None = None,
        gravity_compensation: bool = True,
        decoupling: bool = False,
        period: int = 1,
    ) -> None:
        self.arm = arm
        self.gravity = vector(gravity, "gravity", 2)
        self.selection = _selection(selection)
        self.frame_angle = finite_float(frame_angle, "frame_angle")
        self.rotation = rotation(self.frame_angle)
        self.target_force = vector(force, "force", 2).copy() * (1.0 - self.selection)
        self.stiffness = gains(stiffness, "stiffness", 2)
        self.damping = gains(damping, "damping", 2)
        self.reference = Reference.given_or_hold(reference, target, arm)
        self.kp = finite_float(kp, "kp", low=0.0)
        self.ki = finite_float(ki, "ki", low=0.0)
        limit = (
            float(np.max(np.abs(self.target_force))) if integral_limit is None else integral_limit
        )
        self.integral_limit = finite_float(limit, "integral_limit", low=0.0)
        self.integrator = ForceIntegrator(np.full(2, self.ki), np.full(2, self.integral_limit))
        self.position_ki = finite_float(position_ki, "position_ki", low=0.0)
        p_limit = (
            self.integral_limit if position_integral_limit is None else position_integral_limit
        )
        self.position_integral_limit = finite_float(p_limit, "position_integral_limit", low=0.0)
        self.position_integrator = ForceIntegrator(
            np.full(2, self.position_ki), np.full(2, self.position_integral_limit)
        )
        self.gravity_compensation = bool(gravity_compensation)
        self.decoupling = bool(decoupling)
        self.period = int(period)

    def reset(self) -> None:
        """Zero the force and position integrals (a new run)."""
        self.integrator.reset()
        self.position_integrator.reset()

    def measured_force(self, state: RobotState) -> np.ndarray:
        """Task-frame force ``f~_m = -R^T f_c`` ``(2,)`` the end effector applies."""
        return np.asarray(-self.rotation.T @ state.contact_force)

    def task_force(self, state: RobotState) -> np.ndarray:
        """The commanded end-effector force in task coordinates ``(2,)``."""
        r, s = self.rotation, self.selection
        x_d, v_d, _ = self.reference.at(state.time)
        x, v = r.T @ state.ee_pose[:2], r.T @ state.ee_velocity[:2]
        e_pos = (r.T @ x_d - x) * s
        f_pos = self.stiffness * e_pos + self.damping * (r.T @ v_d - v)
        f_pos = f_pos + self.position_integrator.update(e_pos, state.time)
        error = (self.target_force - self.measured_force(state)) * (1.0 - s)
        u_i = self.integrator.update(error, state.time)
        f_force = self.target_force + self.kp * error + u_i - self.damping * v
        return np.asarray(s * f_pos + (1.0 - s) * f_force)

    def decoupled(self, state: RobotState, task: np.ndarray) -> np.ndarray:
        """``task`` ``(2,)`` (task frame) with the ``decoupling`` terms (module docstring)."""
        p, c = self.selection == 1.0, self.selection == 0.0
        if not (p.any() and c.any()):
            return task
        r, q, qd = self.rotation, state.q, state.qd
        jac = self.arm.jacobian(q)
        m_inv = np.linalg.inv(self.arm.mass_matrix(q))
        g = r.T @ jac @ m_inv @ jac.T @ r
        b = r.T @ (jacobian_dot_qd(self.arm, q, qd) - jac @ m_inv @ self.arm.coriolis(q, qd))
        lam = robust_inverse(g)
        f_c = r.T[p] @ state.contact_force
        sliding = np.abs(r.T[p] @ state.ee_velocity[:2]) > STICK_SPEED
        a_d = (r.T @ self.reference.at(state.time)[2])[p]
        out = task.copy()
        out[p] = task[p] + lam[np.ix_(p, p)] @ a_d - np.where(sliding, f_c, 0.0)
        f_free = np.where(sliding, out[p] + f_c, 0.0)
        out[c] = task[c] - np.linalg.solve(g[np.ix_(c, c)], g[np.ix_(c, p)] @ f_free + b[c])
        return out

    def __call__(self, state: RobotState) -> np.ndarray:
        task = self.task_force(state)
        if self.decoupling:
            task = self.decoupled(state, task)
        tau = self.arm.jacobian(state.q).T @ (self.rotation @ task)
        if self.gravity_compensation:
            tau = tau + self.arm.gravity_torques(state.q, self.gravity)
        return np.asarray(tau)


#: The scene-file keys of the hybrid law's gains (shared with ``dmp_hybrid``).
HYBRID_KEYS = (
    "selection",
    "force",
    "frame_angle",
    "stiffness",
    "damping",
    "kp",
    "ki",
    "integral_limit",
    "position_ki",
    "position_integral_limit",
    "gravity_compensation",
    "decoupling",
    "period",
)


def hybrid_options(data: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The :class:`HybridControl` keyword arguments read from :data:`HYBRID_KEYS` of ``data``."""
    limit = data.get("integral_limit")
    p_limit = data.get("position_integral_limit")
    return {
        "selection": _selection(data["selection"], where),
        "force": vector(data["force"], "force", 2, where),
        "frame_angle": get_float(data, "frame_angle", where, 0.0),
        "stiffness": gains(data.get("stiffness", 100.0), "stiffness", 2, where),
        "damping": gains(data.get("damping", 20.0), "damping", 2, where),
        "kp": get_float(data, "kp", where, 0.5, minimum=0.0),
        "ki": get_float(data, "ki", where, 20.0, minimum=0.0),
        "integral_limit": None
        if limit is None
        else get_float(data, "integral_limit", where, minimum=0.0),
        "position_ki": get_float(data, "position_ki", where, 0.0, minimum=0.0),
        "position_integral_limit": None
        if p_limit is None
        else get_float(data, "position_integral_limit", where, minimum=0.0),
        "gravity_compensation": flag(data, "gravity_compensation", True, where),
        "decoupling": flag(data, "decoupling", False, where),
        "period": get_int(data, "period", where, 1, minimum=1),
    }


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> HybridControl:
    check_keys(
        data, ("type", "target", "path", *HYBRID_KEYS), where, required=("selection", "force")
    )
    return HybridControl(
        arm,
        gravity,
        reference=reference_from(data, where) if ("target" in data or "path" in data) else None,
        **hybrid_options(data, where),
    )


register_controller("hybrid", _from_dict)
