"""Explicit force control (PI + feed-forward, Whitney 1987) and hybrid position–force control
(Raibert & Craig 1981) on the two-link arm against an elastic wall with friction mu = 0.3
(the law; the rigid-wall checks run in the simulator, test_control_scenes.py)."""

from __future__ import annotations

import numpy as np
import pytest
from contactmech.control.task_frame import rotation

from contactmech.control import ForceControl, HybridControl, RobotState

GRAVITY = np.array([0.0, -9.81])


def test_force_and_hybrid_press_with_jacobian_transpose(two_link):
    # by hand: at q = (0, pi/2), f = (10, 0) needs tau = J^T f = (-10, -10)
    # in contact, the wall already pushing back with 10 N: no force error
    state = RobotState.measure(two_link, 0.0, two_link.q0, np.zeros(2), [-10.0, 0.0], True)
    g = two_link.gravity_torques(two_link.q0, GRAVITY)
    force = ForceControl(two_link, GRAVITY, direction=[2.0, 0.0], force=10.0, kp=0.5, ki=5.0)
    assert force(state) - g == pytest.approx([-10.0, -10.0], abs=1e-12)
    hybrid = HybridControl(two_link, GRAVITY, selection=[0, 1], force=[10.0, 0.0], target=[1, 1])
    assert hybrid(state) - g == pytest.approx([-10.0, -10.0], abs=1e-12)


def test_force_control_converges_to_the_desired_force(two_link, plant, wall_type):
    wall = wall_type(np.array([1.05, 0.0]), np.array([-1.0, 0.0]), stiffness=5000.0)
    ctl = ForceControl(two_link, GRAVITY, direction=[1.0, 0.0], force=10.0)
    run = plant(two_link, ctl, GRAVITY, wall, 2.0)
    assert -run.forces[-1, 0] == pytest.approx(10.0, rel=1e-4)


@pytest.mark.parametrize("ki", [20.0, 0.0])
def test_force_integral_removes_a_model_error(two_link, plant, wall_type, ki):
    # no gravity compensation: the integral supplies the wall-normal part of J^-T g(q) (the
    # position axis holds the rest); without it (ki = 0, the check can fail) an error stays
    wall = wall_type(np.array([1.05, 0.0]), np.array([-1.0, 0.0]), stiffness=5000.0)
    ctl = HybridControl(
        two_link,
        GRAVITY,
        selection=[0, 1],
        force=[10.0, 0.0],
        stiffness=400.0,
        damping=40.0,
        target=[1.05, 1.0],
        ki=ki,
        integral_limit=50.0,
        gravity_compensation=False,
    )
    run = plant(two_link, ctl, GRAVITY, wall, 2.5)
    error = abs(-run.forces[-1, 0] - 10.0)
    assert error < 1e-3 if ki > 0 else error > 0.1


@pytest.mark.parametrize("angle", [0.0, np.pi / 6])
def test_hybrid_tracks_normal_force_while_sliding_to_target(two_link, plant, wall_type, angle):
    # task x axis: into the wall (force, f_d = 8 N); task y axis: along it (position)
    r = rotation(angle)
    contact = np.array([1.0, 1.0]) + 0.03 * r[:, 0]  # the wall 3 cm ahead of the end effector
    wall = wall_type(contact, -r[:, 0], stiffness=5000.0, mu=0.3)
    target = contact - 0.25 * r[:, 1]  # 25 cm along the wall
    ctl = HybridControl(
        two_link,
        GRAVITY,
        selection=[0, 1],
        force=[8.0, 0.0],
        frame_angle=angle,
        stiffness=200.0,
        damping=30.0,
        target=target,
        position_ki=400.0,
    )
    run = plant(two_link, ctl, GRAVITY, wall, 3.0)
    normal = -(run.forces @ r[:, 0])
    tangential = run.forces @ r[:, 1]
    assert normal[-1] == pytest.approx(8.0, rel=1e-2)
    assert (run.ee[-1] - target) @ r[:, 1] == pytest.approx(0.0, abs=2e-3)
    # while sliding, friction mu f_n opposed the motion (the end effector moves along -t)
    sliding = (normal > 1.0) & (np.abs(np.gradient(run.ee @ r[:, 1], run.times)) > 0.05)
    assert np.any(sliding)
    assert np.median(tangential[sliding] / normal[sliding]) == pytest.approx(0.3, rel=0.05)
