"""The compiled robot step (contactmech.dynamics.robot_kernels, robot_packed) against its oracle,
the reference robot step (robot_step.step_robots): the shipped robot examples and scenes built to
reach every row kind (capsule and box links against bodies, static geometry and another arm, joint
limits, clipped and held torques, both compiled controllers) agree to 1e-10 over a few hundred
steps; controllers written in Python keep the reference step and say so. The fidelity of the robot
step itself (pendulum period, Spong's two-link closed form, ...) is tested in test_robots.py,
whose scenes now run on the compiled step under ``engine="auto"``."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from contactmech.control.arm.impedance import Impedance
from contactmech.control.arm.joint_pd import JointPD
from contactmech.control.arm.task_frame import Reference
from contactmech.control.arm.task_space import TaskSpace
from contactmech.dynamics.arm import Link, LinkShape, PlanarArm
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.controller import RobotState
from contactmech.dynamics.robot_packed import robot_compile_reason
from contactmech.dynamics.robot_step import Robot
from contactmech.dynamics.sensors import ForceTorqueSensor, TactileSensor
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate
from contactmech.errors import InputError
from contactmech.files.scene_file import load_scene

G = np.array([0.0, -9.81])
FLOOR = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.5)
EXAMPLES = sorted(
    p
    for p in (Path(__file__).parents[2] / "src/contactmech/examples").glob("scene_*.yaml")
    if "\nrobots:" in p.read_text()
)


def both(scene: Scene, duration: float) -> tuple[Trajectory, Trajectory]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OverlapWarning)
        fast = simulate(scene, duration, engine="compiled")
        return fast, simulate(scene, duration, engine="reference")


def assert_agree(fast: Trajectory, ref: Trajectory, tol: float = 1e-9) -> None:
    assert fast.engine == "compiled" and ref.engine == "reference"
    np.testing.assert_allclose(fast.poses, ref.poses, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.twists, ref.twists, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.energy, ref.energy, rtol=0, atol=10 * tol)
    np.testing.assert_array_equal(fast.contact_counts, ref.contact_counts)
    np.testing.assert_allclose(fast.penetration, ref.penetration, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.correction_energy, ref.correction_energy, rtol=0, atol=tol)
    assert (fast.lcp_failures, fast.failed_steps, fast.max_lcp_size) == (
        ref.lcp_failures,
        ref.failed_steps,
        ref.max_lcp_size,
    )
    assert fast.messages == ref.messages
    h = ref.times[1]
    for name, arm in ref.robots.items():
        mine = fast.robots[name]
        np.testing.assert_allclose(mine.q, arm.q, rtol=0, atol=tol)
        np.testing.assert_allclose(mine.qd, arm.qd, rtol=0, atol=tol)
        np.testing.assert_allclose(mine.ee_pose, arm.ee_pose, rtol=0, atol=tol)
        np.testing.assert_allclose(mine.tau, arm.tau, rtol=0, atol=100 * tol)
        # the contact impulses (force times h) to the tolerance
        np.testing.assert_allclose(mine.link_forces * h, arm.link_forces * h, rtol=0, atol=tol)
        np.testing.assert_array_equal(mine.in_contact, arm.in_contact)
        np.testing.assert_array_equal(mine.controller_calls, arm.controller_calls)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_the_shipped_robot_examples_agree_with_the_reference_step(path: Path) -> None:
    scene = load_scene(path)
    reason = robot_compile_reason(scene)
    if reason is not None:  # a controller written in Python: auto keeps the reference step
        assert "is Python code" in reason
        assert simulate(scene, 0.002).engine == f"reference ({reason})"
        return
    steps = 300
    fast, ref = both(scene, steps * scene.timestep)
    assert fast.steps == steps
    assert_agree(fast, ref)


def test_the_compiled_examples_cover_contacts_and_both_controllers() -> None:
    # the loop above compares scenes that reach the contact rows and both controllers
    compiled = [load_scene(p) for p in EXAMPLES]
    compiled = [s for s in compiled if robot_compile_reason(s) is None]
    kinds = {type(r.controller).__name__ for s in compiled for r in s.robots}
    assert {"JointPD", "TaskSpace", "Impedance", "NoneType"} <= kinds
    assert any(s.bodies and s.static for s in compiled)


def test_limits_clipped_held_torques_and_box_links_agree() -> None:
    # a PD target beyond the joint limits, torques clipped and held over 3 steps, a box link
    # pressed down onto a box on the floor
    arm = PlanarArm(
        "a",
        links=(Link(0.5, 1.0, shape=LinkShape.BOX, width=0.06), Link(0.4, 0.5, width=0.04)),
        base=[0.0, 0.4],
        q0=[-0.4, -0.6],
        joint_limits=[[-1.2, 1.2], [-1.0, 0.2]],
        torque_limits=[25.0, 6.0],
    )
    pd = JointPD(arm, G, kp=[40.0, 15.0], kd=[4.0, 1.0], target=[-1.6, 0.8], period=3)
    box = Body("box", Shape.box(0.2, 0.1), 0.5, position=[0.45, 0.05], mu=0.4)
    scene = Scene((box,), (FLOOR,), robots=[Robot(arm, pd)], timestep=1e-3, gravity=G)
    fast, ref = both(scene, 0.4)
    limits = np.asarray(arm.joint_limits)
    assert np.any(np.abs(ref.robots["a"].tau) == [25.0, 6.0])  # the clip acted
    assert ref.robots["a"].in_contact.any()  # the link pushed the box
    q = ref.robots["a"].q
    assert np.any(q.max(axis=0) > limits[:, 1] - 1e-3)  # a limit engaged
    assert_agree(fast, ref)


def test_two_arms_colliding_and_a_redundant_arm_on_a_path_agree() -> None:
    left = PlanarArm("left", links=(Link(0.5, 1.0, width=0.06),), base=[-0.48, 0.0], q0=[0.5])
    right = PlanarArm(
        "right", links=(Link(0.5, 1.0, width=0.06),), base=[0.48, 0.0], q0=[np.pi - 0.5]
    )
    three = PlanarArm(
        "three",
        links=(Link(0.3, 1.0), Link(0.3, 0.6), Link(0.2, 0.3)),
        base=[0.0, 1.0],
        q0=[-0.3, -0.5, -0.4],
    )
    start = three.end_effector(three.q0)[:2]
    path = Reference.path([0.0, 0.3], [start, start + np.array([0.1, -0.15])])
    ctrl = TaskSpace(three, G, kp=80.0, kd=18.0, reference=path, null_damping=0.5)
    robots = [Robot(left), Robot(right), Robot(three, ctrl)]
    scene = Scene((), robots=robots, timestep=1e-3, gravity=G)
    fast, ref = both(scene, 0.5)
    assert ref.contact_counts.max() > 0  # the two links met
    assert_agree(fast, ref)


class Hold:
    """A controller written in Python: constant torques."""

    period = 1

    def __call__(self, state: RobotState) -> np.ndarray:
        return np.full(len(state.q), 0.5)


def test_python_controllers_keep_the_reference_step_and_compiled_refuses_them() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0), Link(0.5, 0.5)), q0=[-1.0, 0.3])
    scene = Scene((), robots=[Robot(arm, Hold())], timestep=1e-3, duration=0.01)
    reason = robot_compile_reason(scene)
    assert reason is not None and "'p' (Hold) is Python code" in reason
    auto = simulate(scene)
    assert auto.engine == f"reference ({reason})"
    ref = simulate(scene, engine="reference")
    np.testing.assert_array_equal(auto.robots["p"].q, ref.robots["p"].q)
    with pytest.raises(InputError, match="Hold"):
        simulate(scene, engine="compiled")

    class Louder(JointPD):  # a subclass that changes the torques is Python code too
        def __call__(self, state):  # type: ignore[no-untyped-def]
            return 2.0 * super().__call__(state)

    class Softer(Impedance):  # ... as is one that changes a method the torques use
        def force(self, x, x_dot, time):  # type: ignore[no-untyped-def]
            return 0.5 * super().force(x, x_dot, time)

    for ctrl in (Louder(arm, G), Softer(arm, G)):
        scene = Scene((), robots=[Robot(arm, ctrl)], timestep=1e-3, duration=0.01)
        assert type(ctrl).__name__ in str(robot_compile_reason(scene))


def test_a_controller_returning_nan_is_an_input_error_on_the_compiled_step() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0),))
    pd = JointPD(arm, G, kp=0.0, kd=0.0)
    pd.feedforward[:] = np.nan  # (the constructor refuses it)
    scene = Scene((), robots=[Robot(arm, pd)], timestep=1e-3, duration=0.01)
    with pytest.raises(InputError, match="finite torques") as err:
        simulate(scene, engine="compiled")
    assert err.value.field == "tau"


def test_a_four_link_arm_sweeping_a_box_agrees() -> None:
    # more joints than a body has coordinates: every island slot is padded to the arm's four
    four = PlanarArm(
        "four",
        links=(Link(0.3, 1.0), Link(0.25, 0.7), Link(0.2, 0.4), Link(0.15, 0.2, width=0.03)),
        base=[0.0, 0.6],
        q0=[-0.6, -0.5, -0.4, -0.3],
        joint_limits=[[-2.0, 2.0]] * 4,
    )
    start = four.end_effector(four.q0)[:2]
    path = Reference.path([0.0, 0.4], [start, start + np.array([0.05, -0.3])])
    ctrl = TaskSpace(four, G, kp=60.0, kd=15.0, reference=path, null_damping=0.3)
    box = Body("box", Shape.box(0.12, 0.08), 0.3, position=[start[0] + 0.15, 0.04], mu=0.4)
    scene = Scene((box,), (FLOOR,), robots=[Robot(four, ctrl)], timestep=1e-3, gravity=G)
    fast, ref = both(scene, 0.5)
    assert ref.contact_counts.max() > 2  # links touched the box or the floor
    assert_agree(fast, ref)


def test_sensors_on_links_and_bodies_read_the_same_on_both_steps() -> None:
    # the compiled step records each step's contacts and impulses for the sensors, as the
    # reference loop does (tests/dynamics/test_sensors.py has their closed forms)
    arm = PlanarArm(
        "arm",
        links=(Link(0.5, 1.0, width=0.05), Link(0.4, 0.5, width=0.04)),
        base=[0.0, 0.35],
        q0=[0.47, -2.37],
        torque_limits=[40.0, 20.0],
    )
    pd = JointPD(arm, G, kp=[25.0, 12.0], kd=[3.0, 1.5], target=[-0.17, -0.48])
    box = Body("box", Shape.box(0.15, 0.15), 0.4, position=[0.55, 0.075], mu=0.4)
    sensors = [
        ForceTorqueSensor("wrist", "arm.link1", noise=[0.1, 0.01], seed=3),
        TactileSensor("pad", "arm.link1", taxels=4, spacing=0.1),
        ForceTorqueSensor("box_ft", "box"),
    ]
    scene = Scene(
        (box,), (FLOOR,), robots=[Robot(arm, pd)], timestep=1e-3, gravity=G, sensors=sensors
    )
    fast, ref = both(scene, 0.4)
    assert np.abs(ref.sensors["pad"]).max() > 0.0  # the link touched something
    assert_agree(fast, ref)
    for name, reading in ref.sensors.items():
        np.testing.assert_allclose(fast.sensors[name], reading, rtol=0, atol=1e-6)
