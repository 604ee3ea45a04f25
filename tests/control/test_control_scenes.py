"""The controllers against real contact: the two-link arm in the Stewart–Trinkle simulator
(rigid walls, exact Coulomb friction; closed-form checks)."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.control import (
    ForceControl,
    HybridControl,
    Impedance,
    Reference,
    controller_from_dict,
)
from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.dynamics.bodies import StaticGeometry
from contactmech.dynamics.robot_step import Robot
from contactmech.dynamics.simulate import Scene, simulate

GRAVITY = np.array([0.0, -9.81])
H = 0.01  # the example scenes' step
RADIUS = 0.025  # the default capsule: width 0.05
ARM = PlanarArm(
    "two", links=(Link(1.0, 1.0, mu=0.3), Link(1.0, 1.0, mu=0.3)), q0=np.array([0.0, np.pi / 2])
)


def _run(controller, wall_x: float, duration: float, mu: float = 0.3):
    wall = StaticGeometry.halfplane([wall_x, 0.0], [-1.0, 0.0], mu=mu)
    scene = Scene((), [wall], robots=[Robot(ARM, controller)], timestep=H, duration=duration)
    traj = simulate(scene)
    assert traj.status.name == "SOLVED"
    return traj, traj.robots["two"]


def test_impedance_against_rigid_wall_presses_with_K_times_commanded_penetration():
    # by hand: K = 100 N/m, 5 cm commanded past the wall: f = K (x_d - x_w) = 5 N within 1 %
    x_w = 1.1 - RADIUS  # where the end-effector point stops (the capsule's cap touches)
    ctl = Impedance(ARM, GRAVITY, stiffness=100.0, damping=20.0, target=[x_w + 0.05, 1.0])
    _, run = _run(ctl, 1.1, 1.5)
    assert run.ee_pose[-1, 0] == pytest.approx(x_w, abs=1e-6)
    assert -run.contact_force[-1, 0] == pytest.approx(5.0, rel=1e-2)


def test_critically_damped_impedance_approach_does_not_overshoot():
    # D = 2 sqrt(m K) with m the largest apparent mass (eigenvalue of Lambda) at the start:
    # every direction at least critically damped; the end effector never passes the target
    jac = ARM.jacobian(ARM.q0)
    lam = np.linalg.inv(jac @ np.linalg.inv(ARM.mass_matrix(ARM.q0)) @ jac.T)
    K = 100.0
    D = 2.0 * np.sqrt(np.max(np.linalg.eigvalsh(lam)) * K)
    target = np.array([1.1, 1.0])
    ctl = Impedance(ARM, GRAVITY, stiffness=K, damping=D, target=target)
    _, run = _run(ctl, 2.0, 1.5)  # the wall out of reach: free space
    assert np.max(run.ee_pose[:, 0]) <= target[0] + 1e-6
    assert run.ee_pose[-1, :2] == pytest.approx(target, abs=2e-3)
    ctl_under = Impedance(ARM, GRAVITY, stiffness=K, damping=0.3 * D, target=target)
    _, run_under = _run(ctl_under, 2.0, 1.5)  # the check can fail: under-damped overshoots
    assert np.max(run_under.ee_pose[:, 0]) > target[0] + 1e-3


def test_arm_pressing_with_10_N_applies_J_transpose_f():
    # by hand: l1 = l2 = 1, q = (0, pi/2), J = [[-1, -1], [1, 0]]: f = (10, 0) needs
    # tau = J^T f = (-10, -10) on top of gravity compensation; the wall touches the tip
    ctl = ForceControl(ARM, GRAVITY, direction=[1.0, 0.0], force=10.0)
    _, run = _run(ctl, 1.0 + RADIUS + 1e-4, 1.0)
    q = run.q[-1]
    assert q == pytest.approx(ARM.q0, abs=2e-3)
    assert -run.contact_force[-1] == pytest.approx([10.0, 0.0], abs=1e-2)
    tau = run.tau[-1] - ARM.gravity_torques(run.q[-2], GRAVITY)
    assert tau == pytest.approx(ARM.jacobian(run.q[-2]).T @ [10.0, 0.0], abs=1e-6)
    assert tau == pytest.approx([-10.0, -10.0], abs=0.05)


def test_hybrid_tracks_normal_force_while_sliding_to_its_target_against_friction():
    # Raibert & Craig: force along the wall normal (f_d = 10 N), position along the wall;
    # Coulomb friction mu = 0.3 (wall and links) resists the slide from y = 1.0 to y = 0.7
    x_w = 1.1 - RADIUS
    ref = Reference.path([0.3, 1.5], [[x_w, 1.0], [x_w, 0.7]])
    ctl = HybridControl(
        ARM,
        GRAVITY,
        selection=[0, 1],
        force=[10.0, 0.0],
        stiffness=400.0,
        damping=40.0,
        reference=ref,
        position_ki=2000.0,
        position_integral_limit=5.0,
    )
    _, run = _run(ctl, 1.1, 2.4)
    normal, tangential = -run.contact_force[:, 0], run.contact_force[:, 1]
    assert normal[-1] == pytest.approx(10.0, rel=1e-2)
    assert np.all(np.abs(normal[-int(0.5 / H) :] - 10.0) < 0.1)  # steady over the last 0.5 s
    assert run.ee_pose[-1, 1] == pytest.approx(0.7, abs=1e-3)
    speed = np.abs(np.diff(run.ee_pose[:, 1])) / H
    sliding = (speed > 0.05) & (normal > 1.0)
    assert sliding.sum() > 100
    # kinetic friction on the end effector resists its downward slide: +mu f_n along y
    ratio = tangential[sliding] / normal[sliding]
    assert np.mean(np.abs(ratio - 0.3) < 3e-4) > 0.95


def test_hybrid_without_position_integral_stops_within_the_friction_band():
    # the PD servo sticks where K |e| <= mu f_n: short of the target by at most mu f_n / K
    # (to 1 %: the contact point sits a capsule radius off the end-effector point, so the
    # friction force also has a moment the joints balance)
    x_w = 1.1 - RADIUS
    ctl = HybridControl(
        ARM,
        GRAVITY,
        selection=[0, 1],
        force=[10.0, 0.0],
        stiffness=200.0,
        damping=30.0,
        target=[x_w, 0.7],
    )
    _, run = _run(ctl, 1.1, 1.5)
    short = run.ee_pose[-1, 1] - 0.7
    assert 0.0 < short <= 0.3 * 10.0 / 200.0 * 1.01
    assert short > 1e-3


def test_mode_schedule_switches_at_first_contact():
    data = {
        "type": "schedule",
        "modes": [
            {
                "name": "approach",
                "controller": {
                    "type": "impedance",
                    "stiffness": 100,
                    "damping": 20,
                    "target": [1.2, 1.0],
                },
                "until": {"contact": True},
            },
            {
                "name": "press",
                "controller": {"type": "force", "direction": [1, 0], "force": 5.0},
                "until": {"duration": 0.5},
            },
            {
                "name": "release",
                "controller": {
                    "type": "impedance",
                    "stiffness": 100,
                    "damping": 20,
                    "target": [0.9, 1.0],
                },
            },
        ],
    }
    sched = controller_from_dict(data, ARM, GRAVITY)
    traj, run = _run(sched, 1.1, 1.5)
    first = int(np.argmax(run.in_contact))  # first step with a contact impulse
    assert sched.modes == ["approach", "press", "release"]
    # the controller measures step i's contact before step i + 1
    assert sched.switch_times[0] == pytest.approx(traj.times[first + 1], abs=1e-9)
    assert sched.switch_times[1] == pytest.approx(sched.switch_times[0] + 0.5, abs=H + 1e-9)
    before = (traj.times[:-1] > sched.switch_times[1] - 0.1) & (
        traj.times[:-1] < sched.switch_times[1]
    )
    assert -run.contact_force[before, 0] == pytest.approx(5.0, rel=1e-2)
    assert not run.in_contact[-1]
