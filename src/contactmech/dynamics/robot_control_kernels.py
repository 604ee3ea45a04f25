"""The built-in robot controllers as kernels: the one implementation of their torque laws.

:func:`controller_kernel` computes the joint torques of a controller from its parameters
packed as arrays (:class:`PackedController`); the Python controllers of
:mod:`contactmech.control.arm` (:class:`~contactmech.control.arm.joint_pd.JointPD`,
:class:`~contactmech.control.arm.task_space.TaskSpace`) call it for their torques and pack
themselves (their ``packed()``), and the compiled robot step (:mod:`.robot_kernels`) calls it
inside its loop. The kernels live in ``dynamics`` because the step calls them;
``control`` builds on them and never the reverse.

>>> pd = PackedController(CTRL_JOINT_PD, 1, np.array([[0.0, 0.0, 0.0, 0.0]]),
...                       np.array([1.0] + [0.0] * 9), np.zeros((1, 7)), np.array([0.0, -9.81]))
>>> out = np.zeros(1)
>>> controller_kernel(pd.kind, np.ones(1), np.array([2.0]), np.array([1 / 6]), np.zeros(2), 0.0,
...                   0.0, np.zeros(1), np.zeros(1), pd.gains, pd.par, pd.ref, pd.gravity, out)
>>> out.round(6).tolist()  # holds a horizontal 2 kg, 1 m link: m g l / 2
[9.81]
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from contactmech.dynamics.arm import PlanarArm, arm_joints_kernel, arm_terms_kernel
from contactmech.dynamics.controller import RobotState

__all__ = [
    "CTRL_IMPEDANCE",
    "CTRL_JOINT_PD",
    "CTRL_NONE",
    "CTRL_TASK_SPACE",
    "N_PAR",
    "PackedController",
    "controller_kernel",
    "jacobian_dot_qd_kernel",
    "reference_at_kernel",
    "robust_inverse_kernel",
    "torques_packed",
]

#: Controller codes (:func:`controller_kernel`): none (zero torques), joint-space PD,
#: operational-space PD, end-effector impedance.
CTRL_NONE, CTRL_JOINT_PD, CTRL_TASK_SPACE, CTRL_IMPEDANCE = 0, 1, 2, 3
#: Float parameters per controller (``par`` of :func:`controller_kernel`).
N_PAR = 11


class PackedController(NamedTuple):
    """A controller as :func:`controller_kernel` reads it: its ``kind`` (``CTRL_*``),
    ``period`` (steps), ``gains (n, 4)``, ``par (N_PAR,)``, desired end-effector path ``ref
    (T, 7)`` (rows ``t, x, y, vx, vy, ax, ay``) and ``gravity (2,)`` (the controller's model
    of it)."""

    kind: int
    period: int
    gains: np.ndarray
    par: np.ndarray
    ref: np.ndarray
    gravity: np.ndarray


@njit(cache=True)
def reference_at_kernel(ref: np.ndarray, t: float, out: np.ndarray) -> None:
    """``out (6,) = (x_d, x_d_dot, x_d_ddot)`` of a sampled path ``ref (T, 7)`` (rows ``t, x,
    y, vx, vy, ax, ay``) at time ``t``: linear interpolation, the end samples held with zero
    rates outside (:meth:`~contactmech.control.arm.task_frame.Reference.at`)."""
    n = ref.shape[0]
    out[:] = 0.0
    if n == 1 or t >= ref[n - 1, 0]:
        out[0], out[1] = ref[n - 1, 1], ref[n - 1, 2]
        return
    if t <= ref[0, 0]:
        out[0], out[1] = ref[0, 1], ref[0, 2]
        return
    for u in range(6):
        out[u] = np.interp(t, ref[:, 0], ref[:, 1 + u])


@njit(cache=True)
def robust_inverse_kernel(a: np.ndarray, threshold: float) -> np.ndarray:
    """Nakamura and Hanafusa's damped inverse of a symmetric PSD ``a (k, k)``
    (:func:`~contactmech.control.arm.task_frame.robust_inverse`)."""
    s, v = np.linalg.eigh(0.5 * (a + a.T))
    s = np.maximum(s, 0.0)
    s0 = threshold * np.max(s)
    s_min = np.min(s)
    eps2 = 0.0 if s_min >= s0 or s0 == 0.0 else (1.0 - (s_min / s0) ** 2) * s0**2
    inv = np.zeros_like(s)
    for i in range(s.shape[0]):
        denom = s[i] ** 2 + eps2
        if denom > 0:
            inv[i] = s[i] / denom
    return (v * inv) @ v.T


@njit(cache=True)
def jacobian_dot_qd_kernel(lengths: np.ndarray, phi: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """``J_dot q_d (2,) = -sum_k l_k phi_dot_k^2 u_k`` of the end effector for absolute link
    angles ``phi (n,)`` (``u_k = (cos phi_k, sin phi_k)``, ``phi_dot_k = q_d_1 + .. + q_d_k``:
    the tip ``p = base + sum_k l_k u_k`` has ``p_dd = J q_dd - sum_k l_k phi_dot_k^2 u_k``)."""
    rates = np.cumsum(qd)
    out = np.zeros(2)
    for k in range(lengths.shape[0]):
        c = lengths[k] * rates[k] ** 2
        out[0] -= c * math.cos(phi[k])
        out[1] -= c * math.sin(phi[k])
    return out


@njit(cache=True)
def controller_kernel(
    kind: int,
    lengths: np.ndarray,
    masses: np.ndarray,
    moments: np.ndarray,
    base: np.ndarray,
    base_angle: float,
    time: float,
    q: np.ndarray,
    qd: np.ndarray,
    gains: np.ndarray,
    par: np.ndarray,
    ref: np.ndarray,
    gravity: np.ndarray,
    out: np.ndarray,
) -> None:
    """Joint torques ``out (n,)`` of a packed controller at time ``time`` and the measured
    ``q, qd (n,)``, for the controller's ``gravity (2,)``:

    * ``CTRL_JOINT_PD``: ``tau = K_p (q_d - q) - K_d q_dot + g(q) + tau_ff`` (Lynch & Park,
      *Modern Robotics*, §11.4.1; :class:`~contactmech.control.arm.joint_pd.JointPD`) with
      ``gains (n, 4)`` the columns ``K_p, K_d, q_d, tau_ff`` and ``par[0]`` 1 to add
      ``g(q)``;
    * ``CTRL_TASK_SPACE``: Khatib's operational-space PD on the end-effector position,
      ``tau = J^T Lambda (a* - J_dot q_dot) + C q_dot + g + N^T (-d_null q_dot)`` with
      ``a* = x_d_ddot + K_p e + K_d e_dot`` (:class:`~contactmech.control.arm.task_space.
      TaskSpace`): ``par`` holds ``K_p, K_d`` (row-major ``2 x 2`` each), ``d_null`` and
      the robust inverse's threshold; ``ref (T, 7)`` the desired path;
    * ``CTRL_IMPEDANCE``: Hogan's impedance at the end effector, ``tau = J^T (K (x_d - x) +
      D (x_d_dot - x_dot) + f_ff) + g(q)`` (:class:`~contactmech.control.arm.impedance.
      Impedance`): ``par`` holds ``K, D`` (row-major ``2 x 2`` each), ``f_ff (2)`` and 1 to
      add ``g(q)``; ``ref`` the reference path;
    * ``CTRL_NONE``: zeros.
    """
    n = q.shape[0]
    out[:] = 0.0
    if kind == CTRL_NONE:
        return
    m, cor, g = arm_terms_kernel(lengths, masses, moments, base_angle, q, qd, gravity)
    if kind == CTRL_JOINT_PD:
        for j in range(n):
            out[j] = gains[j, 0] * (gains[j, 2] - q[j]) - gains[j, 1] * qd[j]
        if par[0] != 0.0:
            for j in range(n):
                out[j] = out[j] + g[j]
        for j in range(n):
            out[j] = out[j] + gains[j, 3]
        return
    phi = base_angle + np.cumsum(q)
    joints = arm_joints_kernel(base, lengths, phi)
    jac = np.zeros((2, n))
    for j in range(n):
        jac[0, j] = -(joints[n, 1] - joints[j, 1])
        jac[1, j] = joints[n, 0] - joints[j, 0]
    x_dot = jac @ qd
    target = np.empty(6)
    reference_at_kernel(ref, time, target)
    if kind == CTRL_IMPEDANCE:
        f = np.empty(2)
        for i in range(2):
            spring = par[2 * i] * (target[0] - joints[n, 0])
            spring += par[2 * i + 1] * (target[1] - joints[n, 1])
            damper = par[4 + 2 * i] * (target[2] - x_dot[0])
            damper += par[4 + 2 * i + 1] * (target[3] - x_dot[1])
            f[i] = spring + damper + par[8 + i]
        tau = jac.T @ f
        out[:] = tau + g if par[10] != 0.0 else tau
        return
    a_star = np.empty(2)
    for i in range(2):
        e0, e1 = target[0] - joints[n, 0], target[1] - joints[n, 1]
        d0, d1 = target[2] - x_dot[0], target[3] - x_dot[1]
        a_star[i] = target[4 + i] + (par[2 * i] * e0 + par[2 * i + 1] * e1)
        a_star[i] += par[4 + 2 * i] * d0 + par[4 + 2 * i + 1] * d1
    jdot = jacobian_dot_qd_kernel(lengths, phi, qd)
    m_inv = np.linalg.inv(m)
    lam = robust_inverse_kernel(jac @ m_inv @ jac.T, par[9])
    f = lam @ (a_star - jdot)
    tau = jac.T @ f + cor + g
    if n > 2 and par[8] > 0.0:
        j_bar = m_inv @ jac.T @ lam
        n_t = np.eye(n) - jac.T @ j_bar.T
        tau = tau + n_t @ (-par[8] * qd)
    out[:] = tau


def torques_packed(arm: PlanarArm, controller: PackedController, state: RobotState) -> np.ndarray:
    """The torques ``(n,)`` of a packed controller of ``arm`` at the measured ``state`` (its
    ``time``, ``q`` and ``qd``; the rest of the state follows from them):
    :func:`controller_kernel`, as the compiled robot step calls it."""
    out = np.zeros(arm.n_joints)
    controller_kernel(
        controller.kind, arm.lengths, arm.masses, arm.moments, arm.base, arm.base_angle,
        float(state.time), np.asarray(state.q, dtype=float), np.asarray(state.qd, dtype=float),
        controller.gains, controller.par, controller.ref, controller.gravity, out,
    )  # fmt: skip
    return out
