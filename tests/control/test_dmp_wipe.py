"""The DMP-driven hybrid wipe (a DMP drives an arm "to wipe along a surface with
constant normal force"): ``scene_dmp_wipe.yaml`` run in the Stewart–Trinkle simulator against
a rigid floor with exact Coulomb friction mu = 0.3."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
from contactmech.control.hybrid import STICK_SPEED
from contactmech.control.task_frame import jacobian_dot_qd, rotation

from contactmech.control import HybridControl, Reference, RobotState, controller_from_dict
from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.dynamics.simulate import simulate
from contactmech.errors import InputError
from contactmech.files.scene_file import load_scene

F_D = 5.0  # N, the scene's desired normal force
MU = 0.3


def _scene():
    path = resources.files("contactmech") / "examples" / "scene_dmp_wipe.yaml"
    with resources.as_file(path) as p:
        return load_scene(p)


def _stroke(scene):
    """Run ``scene``; the samples of the stroke (the DMP's rollout, start_time .. + tau)."""
    traj = simulate(scene)
    assert traj.status.name == "SOLVED"
    ctl = scene.robots[0].controller
    run = traj.robots["arm"]
    times = traj.times[:-1]
    start = ctl.reference.times[0]
    end = start + 0.5 * (ctl.reference.times[-1] - start)  # the rollout, then its rest tail
    return ctl, run, times, (times >= start) & (times <= end)


@pytest.fixture(scope="module")
def wipe():
    scene = _scene()
    return (scene, *_stroke(scene))


def test_wipe_is_hybrid_control_driven_by_the_dmp(wipe):
    ctl = wipe[1]
    assert isinstance(ctl, HybridControl)
    assert ctl.decoupling and ctl.selection.tolist() == [1.0, 0.0]
    assert -ctl.target_force[1] == pytest.approx(F_D)
    # the free-axis reference is the DMP rollout from (0.3, 0) to (0.8, 0)
    assert ctl.reference.at(ctl.reference.times[0])[0] == pytest.approx([0.3, 0.0], abs=1e-9)
    assert ctl.reference.end == pytest.approx([0.8, 0.0], abs=1e-4)


def test_normal_force_stays_within_5_percent_of_f_d_over_the_stroke(wipe):
    _, _, run, _, stroke = wipe
    normal = run.contact_force[stroke, 1]
    assert stroke.sum() > 150 and np.all(run.in_contact[stroke])
    assert np.max(np.abs(normal - F_D)) < 0.05 * F_D
    assert np.mean(normal) == pytest.approx(F_D, rel=2e-3)


def test_end_effector_follows_the_dmp_along_the_floor_against_friction(wipe):
    _, ctl, run, times, stroke = wipe
    x_ref = np.array([ctl.reference.at(t)[0][0] for t in times[stroke]])
    x = run.ee_pose[:-1][stroke, 0]
    assert np.max(np.abs(x - x_ref)) < 3e-3  # within a few mm
    assert np.max(x) - np.min(x) > 0.45  # the stroke covers 0.3 .. 0.8
    # kinetic Coulomb friction mu f_n opposes the slide (the wipe moves forward: f_t < 0)
    speed = np.diff(run.ee_pose[:, 0])[stroke] / (times[1] - times[0])
    sliding = speed > 0.05
    assert sliding.sum() > 100
    ratio = run.contact_force[stroke, 0][sliding] / run.contact_force[stroke, 1][sliding]
    assert np.mean(np.abs(ratio + MU) < 1e-3) > 0.95


def test_without_decoupling_the_stroke_disturbs_the_normal_force():
    # the check above can fail: the arm's inertia couples the tangential force into the
    # normal one (|G_cp / G_cc| ~ 1 on this arm): the plain hybrid law leaves 6.7 % here
    scene = _scene()
    scene.robots[0].controller.decoupling = False
    _, run, _, stroke = _stroke(scene)
    assert np.max(np.abs(run.contact_force[stroke, 1] - F_D)) > 0.05 * F_D


def test_dmp_hybrid_entry_rejects_bad_keys(wipe):
    scene = wipe[0]
    arm, gravity = scene.robots[0].arm, np.array([0.0, -9.81])
    entry = {
        "type": "dmp_hybrid",
        "selection": [1, 0],
        "force": [0.0, -5.0],
        "demonstration": [[0.0, 0.0, 0.0], [0.5, 0.2, 0.0], [1.0, 0.4, 0.0]],
        "start": [0.3, 0.0],
        "goal": [0.8, 0.0],
        "tau": 2.0,
        "n_basis": 5,
    }
    assert isinstance(controller_from_dict(entry, arm, gravity), HybridControl)
    for bad in ({"target": [1.0, 0.0]}, {"stiffnes": 100}, {"tau": 0.0}, {"selection": [1, 2]}):
        with pytest.raises(InputError):
            controller_from_dict({**entry, **bad}, arm, gravity)
    with pytest.raises(InputError, match="demonstration"):
        controller_from_dict({k: v for k, v in entry.items() if k != "demonstration"}, arm, gravity)


@pytest.mark.parametrize("frame_angle", [0.0, 0.4])
def test_decoupling_makes_the_constrained_acceleration_depend_on_the_force_axis_only(
    frame_angle,
):
    # closed form (hybrid.py): x~_dd = G (F~ + f~_c) + b; with decoupling, while sliding and
    # with the measured tangential force equal to the true one, the constrained row is
    # x~_dd,c = G_cc (F~_c + f~_c,c): zero exactly when the contact pushes back with -F~_c,
    # whatever the free axis commands (checked here with the arm's own forward dynamics)
    arm = PlanarArm("two", links=(Link(0.5, 1.0), Link(0.5, 0.5)), q0=[-0.02, -1.6])
    gravity = np.array([0.0, -9.81])
    ref = Reference.path([0.0, 0.5, 1.0], [[0.3, 0.0], [0.5, 0.1], [0.6, 0.0]])
    ctl = HybridControl(
        arm,
        gravity,
        selection=[1, 0],
        force=[0.0, -5.0],
        frame_angle=frame_angle,
        stiffness=400.0,
        damping=30.0,
        reference=ref,
        kp=0.0,
        ki=0.0,
        decoupling=True,
    )
    q, qd = np.array([-0.02, -1.6]), np.array([0.3, -0.5])
    r = rotation(frame_angle)
    f_c = r @ np.array([-1.5, 5.0])  # world contact force on the end effector
    state = RobotState.measure(arm, 0.3, q, qd, contact_force=f_c, in_contact=True)
    assert abs((r.T @ state.ee_velocity[:2])[0]) > STICK_SPEED  # sliding along the free axis
    task = ctl.task_force(state)
    qdd = arm.forward_dynamics(q, qd, ctl(state) + arm.jacobian(q).T @ f_c, gravity)
    xdd = r.T @ (arm.jacobian(q) @ qdd + jacobian_dot_qd(arm, q, qd))
    jac = arm.jacobian(q)
    g = r.T @ jac @ np.linalg.inv(arm.mass_matrix(q)) @ jac.T @ r
    assert xdd[1] == pytest.approx(g[1, 1] * (task[1] + (r.T @ f_c)[1]), rel=1e-9, abs=1e-12)
    assert abs(g[1, 0] / g[1, 1]) > 0.1  # the coupling it removes is there
    ctl.decoupling = False  # the check can fail: without it the free axis leaks into x~_dd,c
    qdd = arm.forward_dynamics(q, qd, ctl(state) + arm.jacobian(q).T @ f_c, gravity)
    xdd = r.T @ (arm.jacobian(q) @ qdd + jacobian_dot_qd(arm, q, qd))
    assert abs(xdd[1] - g[1, 1] * (task[1] + (r.T @ f_c)[1])) > 1e-2
