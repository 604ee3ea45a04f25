"""Planar arms in the Stewart–Trinkle step (contactmech.dynamics.robot_step): closed forms and
invariants."""

from __future__ import annotations

import numpy as np
import pytest
from contactmech.control.joint_pd import JointPD
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.robot_contacts import element_margins, link_geometry
from contactmech.dynamics.robot_step import Robot, step_robots
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.errors import InputError
from contactmech.kinematics import PlanarFinger, joint_torques

G = np.array([0.0, -9.81])


class ConstantTorque(JointPD):
    """``tau = tau_0 + g(q)``: a static torque on top of gravity compensation (JointPD with
    no gains and the feed-forward torque ``tau_0``)."""

    def __init__(self, arm: PlanarArm, tau0: np.ndarray) -> None:
        super().__init__(arm, G, kp=0.0, kd=0.0, feedforward=tau0)


def _pendulum(amplitude: float) -> tuple[PlanarArm, float]:
    """A 1 kg, 1 m, 5 cm wide link hanging from the origin, released ``amplitude`` from the
    bottom; returns the arm and its small-angle angular frequency ``sqrt(m g l_c / I_pivot)``."""
    m, length, width = 1.0, 1.0, 0.05
    arm = PlanarArm("p", links=(Link(length, m, width=width),), q0=[-np.pi / 2 + amplitude])
    i_pivot = m * (length**2 + width**2) / 12.0 + m * (length / 2) ** 2
    return arm, float(np.sqrt(m * 9.81 * (length / 2) / i_pivot))


def test_pendulum_period_matches_small_angle_formula() -> None:
    # T = 2 pi sqrt(I_pivot / (m g l_c)) (compound pendulum, e.g. Halliday, Resnick & Walker
    # §15-6). At amplitude 0.05 rad the finite-amplitude correction is theta0^2 / 16 =
    # 1.6e-4 and semi-implicit Euler's frequency error (omega h)^2 / 24 = 6e-7 at h = 1 ms:
    # the stated tolerance is 1e-3 relative.
    arm, omega = _pendulum(0.05)
    h = 1e-3
    traj = simulate(Scene((), robots=[Robot(arm)], timestep=h, duration=3.4))
    theta = traj.robots["p"].q[:, 0] + np.pi / 2
    up = np.flatnonzero((theta[:-1] < 0) & (theta[1:] >= 0))
    crossings = traj.times[up] - theta[up] / (theta[up + 1] - theta[up]) * h
    period = float(np.diff(crossings).mean())
    assert len(crossings) >= 2
    assert period == pytest.approx(2 * np.pi / omega, rel=1e-3)


@pytest.mark.parametrize("amplitude", [0.05, 1.0])
def test_pendulum_energy_stays_within_the_semi_implicit_euler_bound(amplitude: float) -> None:
    # Semi-implicit (symplectic) Euler on q'' = -omega^2 q conserves the modified energy
    # H~ = H - (h/2) omega^2 q v exactly; since |(h/2) omega^2 q v| <= (h omega / 2) H,
    # H(t) stays within h omega H of H(0), with no drift. The potential's curvature is at
    # most omega^2 (sin), so the same bound holds at large amplitude. E_osc = E(0) - E_min.
    arm, omega = _pendulum(amplitude)
    h = 1e-3
    traj = simulate(Scene((), robots=[Robot(arm)], timestep=h, duration=2.0))
    e_min = arm.energy([-np.pi / 2], [0.0], G)
    e_osc = traj.energy[0] - e_min
    deviation = np.abs(traj.energy - traj.energy[0]).max()
    assert deviation <= h * omega * e_osc
    assert deviation > 0.1 * h * omega * e_osc  # the bound is tight (not a vacuous test)


def test_two_link_arm_under_gravity_compensation_stays_put() -> None:
    arm = PlanarArm("two", links=(Link(1.0, 2.0), Link(0.7, 1.0, shape="box")), q0=[0.4, 0.9])
    pd = JointPD(arm, G, kp=0.0, kd=0.0)
    traj = simulate(Scene((), robots=[Robot(arm, pd)], timestep=1e-3, duration=0.5))
    rt = traj.robots["two"]
    np.testing.assert_allclose(rt.q, np.broadcast_to(arm.q0, rt.q.shape), atol=1e-12)
    np.testing.assert_allclose(rt.qd, 0.0, atol=1e-12)
    np.testing.assert_allclose(rt.tau[0], arm.gravity_torques(arm.q0, G))


def test_without_compensation_the_arm_falls_as_forward_dynamics_says() -> None:
    arm = PlanarArm("two", links=(Link(1.0, 2.0), Link(0.7, 1.0)), q0=[0.4, 0.9], qd0=[1, -2])
    h = 1e-3
    out = step_robots((), (), [arm], Scene(()).settings.__class__(h), np.zeros((0, 3)),
                      np.zeros((0, 3)), [arm.q0], [arm.qd0], [np.zeros(2)])  # fmt: skip
    expected = arm.qd0 + h * arm.forward_dynamics(arm.q0, arm.qd0, np.zeros(2), G)
    np.testing.assert_allclose(out.joint_velocities[0], expected, rtol=1e-12)
    np.testing.assert_allclose(out.joint_angles[0], arm.q0 + h * expected, rtol=1e-12)


def _pressing_arm(force: np.ndarray) -> tuple[PlanarArm, np.ndarray]:
    """Link 1 horizontal at height l2 + r, link 2 straight down: the capsule's end touches
    the floor y = 0 at the point ``(l1, 0)``, the tip of a finger with lengths (l1, l2 + r).
    Returns the arm and the static torque that presses with ``force``
    (contactmech.kinematics.joint_torques)."""
    r, l1, l2 = 0.025, 0.8, 0.6
    links = (Link(l1, 1.0, width=2 * r), Link(l2, 0.5, width=2 * r))
    arm = PlanarArm("arm", links=links, base=[0.0, l2 + r], q0=[0.0, -np.pi / 2])
    finger = PlanarFinger(lengths=[l1, l2 + r], base=[0.0, l2 + r])
    return arm, joint_torques([finger], [arm.q0], force[None, :])


@pytest.mark.parametrize("force", [[0.0, -10.0], [2.0, -10.0], [-4.0, -10.0]])
def test_arm_pressing_on_the_floor_gets_the_impulse_joint_torques_predicts(force: list) -> None:
    # At rest tau_0 + J_p^T f_c = 0 (gravity compensated), so the floor's force on the arm is
    # f_c = -f where tau_0 = J_f f = joint_torques(f) for the force f the arm applies; the
    # LCP's impulse over one step is lambda = h f_c (exact: the contact sticks, mu = 0.5 and
    # |f_x| <= mu |f_y|; J_p is square and invertible, so f_c is unique).
    f = np.array(force)
    arm, tau0 = _pressing_arm(f)
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    h = 1e-3
    robot = Robot(arm, ConstantTorque(arm, tau0))
    traj = simulate(Scene((), (floor,), robots=[robot], timestep=h, duration=0.05))
    rt = traj.robots["arm"]
    np.testing.assert_allclose(rt.contact_force, np.broadcast_to(-f, rt.contact_force.shape),
                               rtol=1e-9, atol=1e-9)  # fmt: skip
    np.testing.assert_allclose(rt.q[-1], arm.q0, atol=1e-12)
    assert traj.lcp_failures == 0 and rt.in_contact.all()


def test_pressing_outside_the_friction_cone_slides() -> None:
    f = np.array([8.0, -10.0])  # |f_x| > mu |f_y| = 5: no static solution, the end slides
    arm, tau0 = _pressing_arm(f)
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    robot = Robot(arm, ConstantTorque(arm, tau0))
    traj = simulate(Scene((), (floor,), robots=[robot], timestep=1e-3, duration=0.05))
    force = traj.robots["arm"].contact_force[0]
    assert abs(force[0]) == pytest.approx(0.5 * force[1], rel=1e-9)  # on the cone's edge
    assert traj.robots["arm"].ee_pose[-1, 0] > traj.robots["arm"].ee_pose[0, 0]


def _swing_scene(shape: str) -> Scene:
    """A 0.5 m link released horizontally from (0, 0.6) swings down onto a box on the floor."""
    arm = PlanarArm(
        "bat", links=(Link(0.5, 2.0, shape=shape, width=0.04),), base=[0.0, 0.6], q0=[np.pi]
    )
    box = Body("box", Shape.box(0.2, 0.2), mass=0.5, position=[0.15, 0.1], mu=0.3)
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.3)
    return Scene((box,), (floor,), robots=[Robot(arm)], timestep=1e-3, duration=0.6)


@pytest.mark.parametrize("shape", ["capsule", "box"])
def test_a_swinging_link_pushes_a_free_box_without_adding_energy(shape: str) -> None:
    scene = _swing_scene(shape)
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    assert traj.poses[-1, 0, 0] > 0.2  # pushed to the right
    assert traj.twists[:, 0, 0].max() > 0.5
    hit = np.flatnonzero(traj.robots["bat"].in_contact)
    assert len(hit) > 0
    # contacts dissipate: the total energy never exceeds its start by more than the
    # integrator's bound (h omega E_osc of the free swing, omega^2 = m g l_c / I_pivot)
    arm = scene.robots[0].arm
    i_pivot = arm.links[0].moment + 2.0 * 0.25**2
    omega = np.sqrt(2.0 * 9.81 * 0.25 / i_pivot)
    bound = 1e-3 * omega * 2.0 * 9.81 * 0.25
    assert traj.energy.max() <= traj.energy[0] + bound
    assert traj.max_penetration < 5e-3


def test_joint_limits_stop_the_joint() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0),), q0=[0.0], joint_limits=[[-0.5, 0.5]])
    traj = simulate(Scene((), robots=[Robot(arm)], timestep=1e-3, duration=1.0))
    q = traj.robots["p"].q[:, 0]
    assert q.min() >= -0.5 - 1e-3  # within one step's travel, then corrected
    assert q[-1] == pytest.approx(-0.5, abs=1e-3)
    assert abs(traj.robots["p"].qd[-1, 0]) < 1e-6


def test_torque_limits_clip_the_controller() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0),), torque_limits=[2.0])
    pd = JointPD(arm, G, kp=0.0, kd=0.0)  # asks for m g l / 2 = 4.905 N m
    traj = simulate(Scene((), robots=[Robot(arm, pd)], timestep=1e-3, duration=0.01))
    np.testing.assert_allclose(traj.robots["p"].tau, 2.0)


def test_controller_period_and_final_state() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0),))
    pd = JointPD(arm, G, kp=10.0, kd=1.0, period=5)
    traj = simulate(Scene((), robots=[Robot(arm, pd)], timestep=1e-3, duration=0.02))
    rt = traj.robots["p"]
    assert rt.controller_calls.tolist() == [0, 5, 10, 15]
    assert np.all(rt.tau[0] == rt.tau[4]) and np.all(rt.tau[5] == rt.tau[9])
    state = traj.robot_final_state()["p"]
    assert state["joint_angles"] == rt.q[-1].tolist()
    assert traj.final_state()[-1]["name"] == "p"


def test_auto_runs_robots_on_the_compiled_step_and_reference_on_request() -> None:
    # the compiled robot step agrees with this module's reference step
    # (tests/dynamics/test_robot_kernels.py); auto picks it for a scene it can run
    arm = PlanarArm("p", links=(Link(1.0, 1.0),))
    scene = Scene((), robots=[Robot(arm)], timestep=1e-3, duration=0.01)
    auto = simulate(scene, engine="auto")
    ref = simulate(scene, engine="reference")
    assert (auto.engine, ref.engine) == ("compiled", "reference")
    np.testing.assert_allclose(auto.robots["p"].q, ref.robots["p"].q, rtol=0, atol=1e-12)


def test_robot_and_body_names_must_be_unique() -> None:
    box = Body("p", Shape.circle(0.1), 1.0)
    with pytest.raises(InputError, match="unique"):
        Scene((box,), robots=[Robot(PlanarArm("p", links=(Link(1.0, 1.0),)))])


def test_a_controller_returning_nan_is_an_input_error() -> None:
    arm = PlanarArm("p", links=(Link(1.0, 1.0),))

    class Bad:
        period = 1

        def __call__(self, state: object) -> np.ndarray:
            return np.array([np.nan])

    with pytest.raises(InputError, match="finite torques"):
        simulate(Scene((), robots=[Robot(arm, Bad())], timestep=1e-3, duration=0.01))


# --- one step against the floor: the LCP's guarantees in generalized coordinates -------------

from hypothesis import assume  # noqa: E402

from contactmech.dynamics.robot_step import arm_free_velocity  # noqa: E402
from contactmech.dynamics.settings import StepSettings  # noqa: E402

angles = st.floats(-3.0, 3.0)
rates = st.floats(-4.0, 4.0)


@settings(max_examples=40, deadline=None)
@given(
    q=st.lists(angles, min_size=2, max_size=3),
    qd=st.lists(rates, min_size=3, max_size=3),
    gap=st.floats(-0.002, 0.002),
    mu=st.floats(0.0, 1.0),
    shape=st.sampled_from(["capsule", "box"]),
)
def test_a_step_against_the_floor_keeps_coulomb_no_penetration_and_dissipation(
    q: list, qd: list, gap: float, mu: float, shape: str
) -> None:
    # The floor is placed ``gap`` below the arm's lowest point. Whatever the state, the
    # impulses lie in the friction cone, the linearised gap of every contact that started
    # apart stays >= 0 (phi + h J_n q_d+ >= 0), and contacts only remove kinetic energy
    # from the free velocity (errata §2.4: with bias >= 0, c^T J v+ <= 0).
    n = len(q)
    links = tuple(Link(0.4, 1.0 + 0.5 * i, shape=shape, width=0.04) for i in range(n))
    arm = PlanarArm("a", links=links, base=[0.0, 1.0], q0=q, qd0=qd[:n])
    lowest = min(o[:, 1].min() for o in _outlines(arm, arm.q0))
    # A floor through the fixed base cannot be resolved: the base end's two corners move in
    # opposite directions whatever the joints do (test_a_floor_through_the_base_is_reported).
    assume(lowest - gap < 1.0 - 0.03)
    floor = StaticGeometry.halfplane([0.0, lowest - gap], [0.0, 1.0], mu=mu)
    h = 1e-3
    s = StepSettings(h, gravity=(0.0, 0.0))
    out = step_robots((), (floor,), [arm], s, np.zeros((0, 3)), np.zeros((0, 3)),
                      [arm.q0], [arm.qd0], [np.zeros(n)])  # fmt: skip
    assert out.lcp_failures == 0
    m, qd_star = arm_free_velocity(arm, arm.q0, arm.qd0, np.zeros(n), s)
    v = out.joint_velocities[0]
    assert 0.5 * v @ m @ v <= 0.5 * qd_star @ m @ qd_star * (1 + 1e-9) + 1e-12
    c = out.contacts
    assert np.all(out.impulses[:, 0] >= -1e-12)
    assert np.all(np.abs(out.impulses[:, 1]) <= c.mu * out.impulses[:, 0] + 1e-10)
    for k in range(len(c)):
        e = int(c.body_a[k])  # the link element (the floor is static)
        link = int(out.geometry.link[e])
        jn = c.normal[k] @ arm.point_jacobian(arm.q0, link, c.point[k])
        if c.phi[k] >= 0:
            assert c.phi[k] + h * jn @ v >= -1e-9


def test_a_floor_through_the_base_is_reported() -> None:
    """Found by the property test above: the floor 2 mm into the base end of a box link that
    points up. The two corners beside the fixed joint can only move in opposite directions
    (rotation about the base), so no joint motion separates both: the position-correction
    LCP has no solution. The step says so (a failure with its message), and the velocity
    step still keeps the contact from going deeper."""
    links = (Link(0.4, 1.0, shape="box", width=0.04), Link(0.4, 1.5, shape="box", width=0.04))
    arm = PlanarArm("a", links=links, base=[0.0, 1.0], q0=[1.53125, 1.0], qd0=[4.0, 0.0])
    lowest = min(o[:, 1].min() for o in _outlines(arm, arm.q0))
    assert lowest > 1.0 - 0.03  # the lowest point is a base-end corner
    floor = StaticGeometry.halfplane([0.0, lowest + 0.00195], [0.0, 1.0], mu=0.0)
    s = StepSettings(1e-3, gravity=(0.0, 0.0))
    out = step_robots((), (floor,), [arm], s, np.zeros((0, 3)), np.zeros((0, 3)),
                      [arm.q0], [arm.qd0], [np.zeros(2)])  # fmt: skip
    assert out.lcp_failures == 1
    assert "position-correction LCP" in out.messages[0] and "not corrected" in out.messages[0]
    assert np.all(np.isfinite(out.joint_angles[0])) and np.all(np.isfinite(out.joint_velocities[0]))


def _outlines(arm: PlanarArm, q: np.ndarray) -> list[np.ndarray]:
    from contactmech.viz.robots import arm_outlines

    return arm_outlines(arm, q)


def test_scaled_rows_give_the_delassus_matrix_of_the_arm() -> None:
    # The step's Cholesky scaling: rows j L^-T with M = L L^T give (J L^-T)(J L^-T)^T =
    # J M^-1 J^T, the effective inverse mass of the contacts.
    rng = np.random.default_rng(3)
    arm = PlanarArm("a", links=(Link(0.5, 1.0), Link(0.4, 2.0), Link(0.3, 0.5)))
    q = rng.uniform(-2, 2, 3)
    m = arm.mass_matrix(q)
    lower = np.linalg.cholesky(m)
    jac = np.vstack([arm.point_jacobian(q, 2, arm.end_effector(q)[:2]), rng.normal(size=(2, 3))])
    scaled = jac @ np.linalg.inv(lower).T
    np.testing.assert_allclose(scaled @ scaled.T, jac @ np.linalg.solve(m, jac.T), rtol=1e-12)


# --- what controllers see, arms against arms, start-up checks --------------------------------


def test_the_controller_sees_the_previous_steps_contact_force() -> None:
    f = np.array([0.0, -10.0])
    arm, tau0 = _pressing_arm(f)
    seen: list = []

    class Recorder(ConstantTorque):
        def __call__(self, state: object) -> np.ndarray:
            seen.append(state)
            return super().__call__(state)

    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    robot = Robot(arm, Recorder(arm, tau0))
    traj = simulate(Scene((), (floor,), robots=[robot], timestep=1e-3, duration=0.005))
    rt = traj.robots["arm"]
    assert [s.time for s in seen] == pytest.approx(traj.times[:-1].tolist())
    assert not seen[0].in_contact and np.all(seen[0].contact_force == 0.0)
    for i in range(1, len(seen)):
        np.testing.assert_array_equal(seen[i].contact_force, rt.contact_force[i - 1])
        assert seen[i].in_contact
        np.testing.assert_array_equal(seen[i].q, rt.q[i])
        np.testing.assert_allclose(seen[i].ee_pose, rt.ee_pose[i])


def test_two_arms_collide_with_each_other_but_not_with_themselves() -> None:
    # two one-link arms released towards each other: their links meet and stop each other
    left = PlanarArm("left", links=(Link(0.5, 1.0, width=0.06),), base=[-0.48, 0.0], q0=[0.5])
    right = PlanarArm(
        "right", links=(Link(0.5, 1.0, width=0.06),), base=[0.48, 0.0], q0=[np.pi - 0.5]
    )
    scene = Scene(
        (), robots=[Robot(left), Robot(right)], timestep=1e-3, duration=0.6, gravity=[0, -9.81]
    )
    traj = simulate(scene)
    assert traj.contact_counts.max() > 0 and traj.lcp_failures == 0
    tips = traj.robots["left"].ee_pose[:, 0], traj.robots["right"].ee_pose[:, 0]
    assert np.all(tips[0] < tips[1] + 0.06)  # never pass through each other
    # the swing's integrator bound (test above), h omega m g l_c per arm, and no more
    omega = np.sqrt(9.81 * 0.25 / (left.links[0].moment / 1.0 + 0.25**2))
    assert traj.energy.max() <= traj.energy[0] + 2 * 1e-3 * omega * 9.81 * 0.25
    # a folded two-link arm whose links overlap each other has no contacts at all
    folded = PlanarArm("f", links=(Link(0.5, 1.0), Link(0.5, 1.0)), q0=[0.0, 3.1])
    alone = simulate(Scene((), robots=[Robot(folded)], timestep=1e-3, duration=0.01))
    assert alone.contact_counts.max() == 0


def test_links_overlapping_static_geometry_at_the_start_warn_once() -> None:
    from contactmech.dynamics.simulate import OverlapWarning

    # tilted: a link hanging straight down could not lift its tip at first order
    arm = PlanarArm("a", links=(Link(0.5, 1.0),), base=[0.0, 0.3], q0=[-np.pi / 2 + 0.6])
    floor = StaticGeometry.halfplane([0, 0], [0, 1])
    with pytest.warns(OverlapWarning, match=r"'a\.link0' and static 0"):
        traj = simulate(Scene((), (floor,), robots=[Robot(arm)], timestep=1e-3, duration=0.2))
    assert traj.initial_overlaps[0][2] == pytest.approx(0.5 * np.cos(0.6) - 0.3 + 0.025)
    assert traj.robots["a"].ee_pose[-1, 1] > -0.01  # pushed out at the position level


def test_arm_jacobian_is_the_kinematics_finger_jacobian() -> None:
    arm = PlanarArm("a", links=(Link(0.5, 1.0), Link(0.4, 1.0), Link(0.3, 1.0)), base=[1, 2])
    finger = PlanarFinger(lengths=[0.5, 0.4, 0.3], base=[1, 2])
    q = np.array([0.3, -1.2, 2.0])
    np.testing.assert_allclose(arm.jacobian(q), finger.jacobian(q), atol=1e-14)
    np.testing.assert_allclose(arm.end_effector(q)[:2], finger.tip(q), atol=1e-14)


def test_a_ball_bounces_off_a_link_by_newtons_law_and_keeps_angular_momentum() -> None:
    # A frictionless ball (e = 0.5) falls on a horizontal link held by gravity compensation.
    # At the impact step the relative normal velocity reverses to -e times its approach
    # (Newton's law, errata §2.4), and the angular momentum about the pivot, I q_dot +
    # m x v_y, changes only by the ball's gravity impulse -h m g x (the pivot's reaction and
    # the compensated weight of the link have no moment about it).
    arm = PlanarArm("a", links=(Link(1.0, 2.0, shape="box", width=0.05, mu=0.0),), q0=[0.0])
    ball = Body(
        "ball", Shape.circle(0.05), 0.2, position=[0.6, 0.2], velocity=[0, -2], restitution=0.5
    )
    h, m, x = 1e-3, 0.2, 0.6
    scene = Scene((ball,), robots=[Robot(arm, JointPD(arm, G, kp=0.0, kd=0.0))], timestep=h,
                  duration=0.1)  # fmt: skip
    traj = simulate(scene)
    rt = traj.robots["a"]
    i = int(np.flatnonzero(rt.in_contact)[0])
    before = traj.twists[i, 0, 1] - x * rt.qd[i, 0]
    after = traj.twists[i + 1, 0, 1] - x * rt.qd[i + 1, 0]
    assert after == pytest.approx(-0.5 * before, rel=1e-9)
    inertia = arm.mass_matrix([0.0])[0, 0]
    momentum = inertia * rt.qd[:, 0] + m * x * traj.twists[:, 0, 1]
    assert momentum[i + 1] - momentum[i] == pytest.approx(-h * m * 9.81 * x, rel=1e-9)


def test_double_pendulum_energy_error_is_first_order_in_the_timestep() -> None:
    # A two-link arm released horizontally swings chaotically. With M(q) and the Coriolis
    # torques the semi-implicit step is no longer symplectic, but it is consistent: the energy
    # error falls like h (measured 1.9 % at h = 4 ms, 0.94 % at 2 ms over 1 s). A wrong
    # C(q, q_dot) q_dot would leave an error that does not shrink with h.
    def deviation(h: float) -> float:
        arm = PlanarArm("d", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.0, 0.0])
        traj = simulate(Scene((), robots=[Robot(arm)], timestep=h, duration=1.0))
        swing = traj.energy[0] - arm.energy([-np.pi / 2, 0.0], [0.0, 0.0], G)
        return float(np.abs(traj.energy - traj.energy[0]).max() / swing)

    coarse, fine = deviation(4e-3), deviation(2e-3)
    assert fine < 0.012
    assert 1.8 < coarse / fine < 2.2


def test_two_link_dynamics_terms_match_the_textbook_closed_form() -> None:
    # Spong, Hutchinson and Vidyasagar, Robot Modeling and Control, §7.3 (two-link planar
    # arm, angles from the x axis, gravity along -y): d11 = m1 lc1² + m2 (l1² + lc2² +
    # 2 l1 lc2 cos q2) + I1 + I2, d12 = m2 (lc2² + l1 lc2 cos q2) + I2, d22 = m2 lc2² + I2,
    # h = -m2 l1 lc2 sin q2: C q_d = (h (2 q_d1 q_d2 + q_d2²), -h q_d1²),
    # g = ((m1 lc1 + m2 l1) g c1 + m2 lc2 g c12, m2 lc2 g c12)
    l1, l2, m1, m2 = 0.7, 0.45, 1.3, 0.6
    arm = PlanarArm("two", links=(Link(l1, m1, width=0.06), Link(l2, m2, width=0.04)))
    i1, i2 = (link.moment for link in arm.links)
    lc1, lc2 = l1 / 2, l2 / 2
    q, qd = np.array([0.4, -1.1]), np.array([1.7, -2.3])
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    d11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + i1 + i2
    d12 = m2 * (lc2**2 + l1 * lc2 * c2) + i2
    d22 = m2 * lc2**2 + i2
    h = -m2 * l1 * lc2 * s2
    coriolis = [h * (2 * qd[0] * qd[1] + qd[1] ** 2), -h * qd[0] ** 2]
    g = 9.81
    c1, c12 = np.cos(q[0]), np.cos(q.sum())
    gravity = [(m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12, m2 * lc2 * g * c12]
    m, c, grav = arm.dynamics_terms(q, qd, G)
    np.testing.assert_allclose(m, [[d11, d12], [d12, d22]], rtol=1e-13)
    np.testing.assert_allclose(c, coriolis, rtol=1e-12)
    np.testing.assert_allclose(grav, gravity, rtol=1e-13)


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, 4),
    seed=st.integers(0, 2**16),
)
def test_coriolis_is_lagranges_from_the_mass_matrix(n: int, seed: int) -> None:
    # C(q, q_d) q_d = M_dot q_d - grad_q (q_d^T M q_d) / 2 (Lagrange), M_dot = sum_m dM/dq_m
    # q_d_m, with dM/dq by central differences; and M is symmetric positive definite
    rng = np.random.default_rng(seed)
    links = tuple(
        Link(float(rng.uniform(0.2, 1.5)), float(rng.uniform(0.1, 3.0))) for _ in range(n)
    )
    arm = PlanarArm("a", links=links, base_angle=float(rng.uniform(-3, 3)))
    q, qd = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
    step = 1e-6
    dm = [
        (arm.mass_matrix(q + step * e) - arm.mass_matrix(q - step * e)) / (2 * step)
        for e in np.eye(n)
    ]
    m_dot = sum(d * r for d, r in zip(dm, qd, strict=True))
    expected = m_dot @ qd - 0.5 * np.array([qd @ d @ qd for d in dm])
    scale = float(np.abs(m_dot).max() * np.abs(qd).max()) + 1.0
    np.testing.assert_allclose(arm.coriolis(q, qd), expected, atol=1e-7 * scale)
    m = arm.mass_matrix(q)
    np.testing.assert_allclose(m, m.T, atol=0.0)
    assert np.linalg.eigvalsh(m).min() > 0.0


@settings(max_examples=25, deadline=None)
@given(n=st.integers(1, 4), seed=st.integers(0, 2**16))
def test_link_margins_bound_how_far_any_point_of_a_link_moves_in_a_step(n: int, seed: int) -> None:
    # the speculative margin of element_margins: a point of link i at offset s along it and
    # d across it moves at J_p q_d; over a step of h it moves h |J_p q_d| (to first order),
    # never more than the margin; the bound is attained at a joint or the rim's extreme
    rng = np.random.default_rng(seed)
    links = tuple(
        Link(float(rng.uniform(0.2, 1.0)), 1.0, width=float(rng.uniform(0.01, 0.1)))
        for _ in range(n)
    )
    arm = PlanarArm("a", links=links)
    geometry = link_geometry([arm])
    q, qd = rng.uniform(-3, 3, n), rng.uniform(-5, 5, n)
    h = 1e-3
    margins = element_margins(geometry, [arm], [q], [[qd]], h)
    joints = arm.joint_positions(q)
    phi = arm.link_angles(q)
    for e in range(len(geometry)):
        i = int(geometry.link[e])
        u = np.array([np.cos(phi[i]), np.sin(phi[i])])
        perp = np.array([-u[1], u[0]])
        fastest = 0.0
        for s in np.linspace(0.0, links[i].length, 9):
            for d in (-links[i].width / 2, 0.0, links[i].width / 2):
                p = joints[i] + s * u + d * perp
                fastest = max(fastest, h * float(np.hypot(*(arm.point_jacobian(q, i, p) @ qd))))
        assert fastest <= margins[e] * (1 + 1e-12)
        # and the margin is no looser than the rim term over the fastest joint
        assert margins[e] <= fastest + h * abs(qd[: i + 1].sum()) * links[i].width / 2 + 1e-15


def test_measure_checks_the_joint_state_once_and_names_the_field() -> None:
    from contactmech.dynamics.controller import RobotState

    arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)))
    with pytest.raises(InputError, match="qd"):
        RobotState.measure(arm, 0.0, [0.0, 0.0], [0.0])
    with pytest.raises(InputError, match="'q'"):
        RobotState.measure(arm, 0.0, [0.0, float("nan")], [0.0, 0.0])
    state = RobotState.measure(arm, 0.0, [0.0, np.pi / 2], [1.0, 0.0])
    checked = RobotState.measure_checked(
        arm, 0.0, np.array([0.0, np.pi / 2]), np.array([1.0, 0.0]), np.zeros(2), False
    )
    np.testing.assert_allclose(state.ee_velocity, [-1.0, 1.0, 1.0], atol=1e-15)
    np.testing.assert_array_equal(checked.ee_velocity, state.ee_velocity)
