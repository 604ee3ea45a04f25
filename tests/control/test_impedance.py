"""Impedance control F = K (x_d - x) + D (x_d_dot - x_dot), tau = J^T F + g (Hogan 1985;
Lynch & Park, Modern Robotics §11.6): closed forms of the law against an elastic wall,
critical damping, and tau = J^T f on the two-link arm (by hand)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from contactmech.control import Impedance, RobotState

GRAVITY = np.array([0.0, -9.81])


def _point_mass(ctl: Impedance, m: float, x0: float, k_e: float, x_w: float, t_end: float):
    """A point mass m on the x axis under the controller's force, a wall k_e at x > x_w."""

    def rhs(t, s):
        x, v = s
        f = ctl.force(np.array([x, 0.0]), np.array([v, 0.0]), t)[0]
        wall = -k_e * (x - x_w) if x > x_w else 0.0
        return [v, (f + wall) / m]

    return solve_ivp(rhs, (0.0, t_end), [x0, 0.0], rtol=1e-10, atol=1e-12, dense_output=True)


@settings(max_examples=15)
@given(
    K=st.floats(10.0, 1000.0),
    k_e=st.floats(10.0, 1e4),
    depth=st.floats(1e-3, 0.1),
)
def test_point_mass_against_elastic_wall_settles_at_closed_form(two_link, K, k_e, depth):
    # x_ss = (K x_d + k_e x_w) / (K + k_e), f = K k_e (x_d - x_w) / (K + k_e) (springs in series)
    x_w, m = 0.05, 1.0
    x_d = x_w + depth
    ctl = Impedance(two_link, GRAVITY, stiffness=K, damping=2 * math.sqrt(m * K), target=[x_d, 0])
    # critically damped in free space; against the wall the spring K + k_e is under-damped
    # at worst with ratio sqrt(K / (K + k_e)): settle for 40 of its time constants
    t_end = 40.0 / (math.sqrt(m * K) / m)
    sol = _point_mass(ctl, m, 0.0, k_e, x_w, t_end)
    x_ss = (K * x_d + k_e * x_w) / (K + k_e)
    assert sol.y[0, -1] == pytest.approx(x_ss, rel=1e-7)
    assert k_e * (sol.y[0, -1] - x_w) == pytest.approx(K * k_e * (x_d - x_w) / (K + k_e), rel=1e-6)


@settings(max_examples=30)
@given(
    m=st.floats(0.1, 10.0),
    K=st.floats(1.0, 1e4),
    x0=st.floats(-1.0, 1.0),
)
def test_critical_damping_never_overshoots(two_link, m, K, x0):
    # D = 2 sqrt(m K): x(t) = x_d + (x0 - x_d)(1 + w t) e^{-w t}, w = sqrt(K/m), monotone
    x_d = 0.0 if abs(x0) > 1e-3 else 0.5
    ctl = Impedance(two_link, GRAVITY, stiffness=K, damping=2 * math.sqrt(m * K), target=[x_d, 0])
    w = math.sqrt(K / m)
    sol = _point_mass(ctl, m, x0, 0.0, math.inf, 10.0 / w)
    t = np.linspace(0.0, 10.0 / w, 400)
    x = sol.sol(t)[0]
    closed = x_d + (x0 - x_d) * (1 + w * t) * np.exp(-w * t)
    assert np.max(np.abs(x - closed)) <= 1e-6 * abs(x0 - x_d)
    assert np.all((x - x_d) * np.sign(x0 - x_d) >= -1e-9 * abs(x0 - x_d))  # never past x_d


def test_under_damping_does_overshoot(two_link):
    # the check above can fail: D = 0.5 critical overshoots by exp(-zeta pi / sqrt(1 - zeta^2))
    m, K = 1.0, 100.0
    ctl = Impedance(
        two_link, GRAVITY, stiffness=K, damping=0.5 * 2 * math.sqrt(m * K), target=[0, 0]
    )
    sol = _point_mass(ctl, m, -0.1, 0.0, math.inf, 2.0)
    overshoot = np.max(sol.sol(np.linspace(0, 2, 2000))[0]) / 0.1
    assert overshoot == pytest.approx(math.exp(-0.5 * math.pi / math.sqrt(0.75)), rel=1e-4)


def test_two_link_arm_pressing_needs_jacobian_transpose(two_link):
    # by hand: l1 = l2 = 1, q = (0, pi/2), J = [[-1, -1], [1, 0]], f = (10, 0): tau = (-10, -10)
    ctl = Impedance(two_link, GRAVITY, stiffness=[100.0, 100.0], damping=0.0, target=[1.1, 1.0])
    state = RobotState.measure(two_link, 0.0, two_link.q0, np.zeros(2))
    tau = ctl(state) - two_link.gravity_torques(two_link.q0, GRAVITY)
    assert tau == pytest.approx([-10.0, -10.0], abs=1e-12)
    ctl_no_g = Impedance(two_link, GRAVITY, 100.0, 0.0, [1.1, 1.0], gravity_compensation=False)
    assert ctl_no_g(state) == pytest.approx([-10.0, -10.0], abs=1e-12)


def test_arm_against_elastic_wall_settles_at_closed_form(two_link, plant, wall_type):
    # the arm at rest: J^T (K (x_d - x) + f_wall) = 0 with J invertible, so the same x_ss
    K, k_e, x_w = 100.0, 2000.0, 1.05
    wall = wall_type(np.array([x_w, 0.0]), np.array([-1.0, 0.0]), stiffness=k_e)
    ctl = Impedance(two_link, GRAVITY, stiffness=K, damping=20.0, target=[1.10, 1.0])
    run = plant(two_link, ctl, GRAVITY, wall, 2.5)
    x_ss = (K * 1.10 + k_e * x_w) / (K + k_e)
    assert run.ee[-1] == pytest.approx([x_ss, 1.0], abs=1e-6)
    assert -run.forces[-1, 0] == pytest.approx(K * k_e * 0.05 / (K + k_e), rel=1e-4)


def test_reference_velocity_is_damped_relative(two_link):
    # with a moving reference the damping acts on x_d_dot - x_dot: tracking at the reference's
    # speed costs no damping force
    from contactmech.control import Reference

    ref = Reference.path([0.0, 1.0], [[1.0, 1.0], [1.0, 2.0]])
    ctl = Impedance(two_link, GRAVITY, stiffness=100.0, damping=20.0, reference=ref)
    f = ctl.force(np.array([1.0, 1.5]), np.array([0.0, 1.0]), 0.5)
    assert f == pytest.approx([0.0, 0.0], abs=1e-12)
