"""Operational-space control (Khatib 1987): the closed loop is x_dd = a* in any
non-singular configuration, the error follows the critically damped closed form, and the
singularity-robust inertia (Nakamura & Hanafusa 1986) is exact away from singularities and
bounded at them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from contactmech.control.task_frame import jacobian_dot_qd, robust_inverse
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.control import RobotState, TaskSpace
from contactmech.dynamics.arm import Link, PlanarArm

GRAVITY = np.array([0.0, -9.81])
THREE = PlanarArm(
    "three", links=(Link(0.8, 1.0), Link(0.6, 0.7), Link(0.4, 0.3)), q0=[0.2, 0.9, 0.6]
)


def _task_acceleration(arm, q, qd, tau):
    qdd = arm.forward_dynamics(q, qd, tau, GRAVITY)
    return arm.jacobian(q) @ qdd + jacobian_dot_qd(arm, q, qd)


def test_jacobian_dot_matches_finite_differences():
    # J_dot q_dot = d/dt (J q_dot) along q(t) = q + t q_dot
    q, qd = np.array([0.2, 0.9, 0.6]), np.array([0.7, -1.3, 2.0])
    eps = 1e-6
    fd = (THREE.jacobian(q + eps * qd) - THREE.jacobian(q - eps * qd)) @ qd / (2 * eps)
    assert jacobian_dot_qd(THREE, q, qd) == pytest.approx(fd, abs=1e-7)


@settings(max_examples=40)
@given(
    q=st.tuples(st.floats(-3, 3), st.floats(0.3, 2.8), st.floats(-2, 2)),
    qd=st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2)),
)
def test_closed_loop_is_commanded_acceleration(q, qd):
    # substituting tau into M q_dd + C q_d + g = tau gives x_dd = a* (and J M^-1 N^T = 0)
    for arm, n in ((PlanarArm("two", (Link(1.0, 1.0), Link(1.0, 1.0))), 2), (THREE, 3)):
        ctl = TaskSpace(arm, GRAVITY, kp=30.0, kd=11.0, target=[0.5, 0.7], threshold=0.0)
        state = RobotState.measure(arm, 0.0, q[:n], qd[:n])
        a_star = ctl.command(state)
        assert _task_acceleration(arm, state.q, state.qd, ctl(state)) == pytest.approx(
            a_star, abs=1e-8 * (1 + np.max(np.abs(a_star)))
        )


def test_error_follows_critically_damped_closed_form(two_link, plant):
    # e_dd + K_d e_d + K_p e = 0 with K_d = 2 sqrt(K_p): e(t) = e0 (1 + w t) e^{-w t}
    kp = 25.0
    ctl = TaskSpace(two_link, GRAVITY, kp=kp, kd=2 * math.sqrt(kp), target=[1.2, 0.8])
    run = plant(two_link, ctl, GRAVITY, None, 1.5, h=1e-3)
    e0 = np.array([1.2, 0.8]) - run.ee[0]
    w = math.sqrt(kp)
    closed = np.array([1.2, 0.8]) - e0 * ((1 + w * run.times) * np.exp(-w * run.times))[:, None]
    # semi-implicit Euler with h = 1 ms: first-order error of a few mm at most
    assert np.max(np.abs(run.ee - closed)) < 5e-3 * np.linalg.norm(e0)
    assert run.ee[-1] == pytest.approx([1.2, 0.8], abs=1e-3)


def test_robust_inverse_exact_away_from_singularities():
    a = np.array([[2.0, 0.3], [0.3, 0.5]])
    assert robust_inverse(a, 1e-3) == pytest.approx(np.linalg.inv(a), rel=1e-14)


@given(
    s=st.tuples(st.floats(1e-6, 1e6), st.floats(1e-6, 1e6)),
    angle=st.floats(0.0, np.pi),
    threshold=st.floats(1e-6, 0.5),
)
def test_robust_inverse_exact_or_bounded(s, angle, threshold):
    # Nakamura & Hanafusa's variable damping: the exact inverse while s_min >= threshold s_max,
    # otherwise eigenvalues s / (s^2 + eps^2) <= 1 / (2 eps) with eps^2 = (1 - (s_min/s0)^2) s0^2
    c, n = np.cos(angle), np.sin(angle)
    v = np.array([[c, -n], [n, c]])
    a = v @ np.diag(s) @ v.T
    inv = robust_inverse(a, threshold)
    s0 = threshold * max(s)
    if min(s) >= s0:
        assert inv == pytest.approx(v @ np.diag(1 / np.array(s)) @ v.T, rel=1e-8, abs=1e-8 / min(s))
    else:
        eps = np.sqrt((1 - (min(s) / s0) ** 2) * s0**2)
        assert np.max(np.linalg.eigvalsh(inv)) <= max(1 / (2 * eps), 1 / max(s)) * (1 + 1e-9)
    assert np.allclose(inv, inv.T, rtol=0, atol=1e-12 * np.max(np.abs(inv)))


def test_robust_inverse_bounded_at_singularity():
    # the arm stretched out (q2 = 0): J M^-1 J^T loses rank; Lambda stays finite, <= 1/(2 eps)
    arm = PlanarArm("two", (Link(1.0, 1.0), Link(1.0, 1.0)))
    q = np.array([0.3, 0.0])
    jac = arm.jacobian(q)
    a = jac @ np.linalg.inv(arm.mass_matrix(q)) @ jac.T
    lam = robust_inverse(a, 1e-2)
    s_max = np.max(np.linalg.eigvalsh(a))
    assert np.all(np.isfinite(lam))
    assert np.max(np.linalg.eigvalsh(lam)) <= 1.0 / (2 * 1e-2 * s_max) * (1 + 1e-9)


def test_singular_target_out_of_reach_stays_finite(two_link, plant):
    # a target beyond the workspace drives the arm into the stretched-out singularity
    ctl = TaskSpace(two_link, GRAVITY, kp=25.0, kd=10.0, target=[3.0, 0.0])
    run = plant(two_link, ctl, GRAVITY, None, 2.0)
    assert np.all(np.isfinite(run.q))
    assert np.linalg.norm(run.ee[-1] - [2.0, 0.0]) < 0.05  # reaches as far as it can


def test_redundant_arm_null_space_damping_does_not_disturb_the_task():
    ctl = TaskSpace(THREE, GRAVITY, kp=30.0, kd=11.0, target=[0.5, 0.7], null_damping=5.0)
    free = TaskSpace(THREE, GRAVITY, kp=30.0, kd=11.0, target=[0.5, 0.7], null_damping=0.0)
    state = RobotState.measure(THREE, 0.0, [0.2, 0.9, 0.6], [0.5, -0.4, 1.0])
    a1 = _task_acceleration(THREE, state.q, state.qd, ctl(state))
    a0 = _task_acceleration(THREE, state.q, state.qd, free(state))
    assert a1 == pytest.approx(a0, abs=1e-9)
    assert not np.allclose(ctl(state), free(state))
