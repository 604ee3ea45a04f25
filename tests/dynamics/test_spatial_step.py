"""The Stewart–Trinkle step in space (dynamics/spatial_step.py) against closed forms, h = 1 ms.

Sources: a block on an incline sticks iff tan(theta) <= mu and otherwise slides with
a = g (sin theta - mu cos theta) (any statics text, e.g. Meriam & Kraige, Engineering
Mechanics: Dynamics, §3/5); the inscribed pyramid of d edges has inradius mu cos(pi / d)
(elementary geometry of the regular d-gon), which is its stick threshold halfway between
two edges; a ball launched sliding without spin starts rolling at t* = 2 v0 / (7 mu g) with
v = 5 v0 / 7 (Routh, Dynamics of a System of Rigid Bodies, §§ on the billiard ball; any
text's sliding-to-rolling example); Newton's restitution law gives apex heights h_k = e^(2k) h_0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.spatial import quaternion_to_matrix, rotvec_to_quaternion

G = 9.81
CUBE = SpatialShape.box([0.1, 0.1, 0.1])


def _incline_gravity(theta: float, azimuth: float = 0.0) -> tuple[float, float, float]:
    """Gravity on the plane z = 0 tilted by ``theta``, downhill along ``azimuth`` in x-y."""
    along = G * math.sin(theta)
    return (along * math.cos(azimuth), along * math.sin(azimuth), -G * math.cos(theta))


def _block_run(theta: float, mu: float, seconds: float, edges: int = 8, azimuth: float = 0.0):
    block = SpatialBody("block", CUBE, 1.0, position=[0, 0, 0.05], mu=mu)
    scene = SpatialScene(
        (block,),
        (SpatialStatic.plane(mu=mu),),
        timestep=1e-3,
        duration=seconds,
        gravity=_incline_gravity(theta, azimuth),
        friction_edges=edges,
    )
    return simulate(scene)


def test_block_on_a_20_degree_incline_stays_put_for_2_s() -> None:
    traj = _block_run(math.radians(20.0), 0.5, 2.0)
    assert traj.lcp_failures == 0
    moved = np.linalg.norm(traj.poses[:, 0, :3] - traj.poses[0, 0, :3], axis=1).max()
    assert moved < 1e-9


def test_block_on_a_30_degree_incline_slides_at_the_coulomb_acceleration() -> None:
    theta, mu, t = math.radians(30.0), 0.5, 0.3
    traj = _block_run(theta, mu, t)
    a = G * (math.sin(theta) - mu * math.cos(theta))
    # the velocity after n steps of semi-implicit Euler is exact: a t
    assert traj.twists[-1, 0, 0] == pytest.approx(a * t, rel=2e-3)
    assert abs(traj.poses[-1, 0, 2] - 0.05) < 1e-9  # it slides flat, neither sinks nor lifts


@pytest.mark.parametrize("edges", [4, 6])
def test_pyramid_threshold_halfway_between_edges_is_mu_cos_pi_over_d(edges: int) -> None:
    mu = 0.5
    inradius = mu * math.cos(math.pi / edges)
    # t1, t2 of the normal z are +y and -x (spatial_tangents), so the edges lie at azimuths
    # 90 deg + 360 k / d; halfway between two of them is 90 deg + 180 / d
    between = math.radians(90.0 + 180.0 / edges)
    below = math.atan(0.97 * inradius)
    above = math.atan(1.03 * inradius)
    stuck = _block_run(below, mu, 0.2, edges, between)
    slid = _block_run(above, mu, 0.2, edges, between)
    along_edge = _block_run(above, mu, 0.2, edges, math.radians(90.0))  # exact mu there
    assert np.abs(stuck.poses[-1, 0, :3] - stuck.poses[0, 0, :3]).max() < 1e-9
    assert np.abs(along_edge.poses[-1, 0, :3] - along_edge.poses[0, 0, :3]).max() < 1e-9
    speed = np.linalg.norm(slid.twists[-1, 0, :2])
    expected = G * (math.sin(above) - inradius * math.cos(above)) * 0.2
    assert speed == pytest.approx(expected, rel=0.02)


def test_a_ball_launched_without_spin_rolls_at_5_7_of_v0_from_t_star() -> None:
    mu, v0, r, h = 0.3, 1.0, 0.05, 1e-3
    ball = SpatialBody(
        "ball", SpatialShape.sphere(r), 1.0, position=[0, 0, r], velocity=[v0, 0, 0], mu=mu
    )
    scene = SpatialScene((ball,), (SpatialStatic.plane(mu=mu),), timestep=h, duration=0.15)
    traj = simulate(scene)
    v = traj.twists[:, 0, :3]
    omega = traj.twists[:, 0, 3:]
    slip = v + np.cross(omega, [0.0, 0.0, -r])  # velocity of the contact point
    rolling = np.flatnonzero(np.linalg.norm(slip, axis=1) < 1e-9)
    t_star = 2 * v0 / (7 * mu * G)
    assert abs(traj.times[rolling[0]] - t_star) <= 2 * h
    assert np.all(np.diff(rolling) == 1)  # it keeps rolling
    assert v[-1, 0] == pytest.approx(5 * v0 / 7, rel=1e-9)


def test_a_cube_dropped_on_a_corner_comes_to_rest_flat() -> None:
    q = rotvec_to_quaternion(np.array([0.6, 0.4, 0.0]))  # about 41 deg: a corner lowest
    tilt = quaternion_to_matrix(q)
    lowest = float(-(np.abs(tilt[2]) @ np.full(3, 0.05)))
    cube = SpatialBody("cube", CUBE, 1.0, position=[0, 0, -lowest + 0.01], orientation=q, mu=0.5)
    scene = SpatialScene((cube,), (SpatialStatic.plane(mu=0.5),), timestep=1e-3, duration=1.5)
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    final = quaternion_to_matrix(traj.poses[-1, 0, 3:])
    assert np.abs(final[2]).max() > 1 - 1e-9  # flat: one body axis is vertical
    assert traj.poses[-1, 0, 2] == pytest.approx(0.05, abs=1e-6)
    assert np.abs(traj.twists[-1, 0]).max() < 1e-6
    assert traj.max_penetration < 1e-3


def test_apex_heights_of_a_bouncing_ball_follow_e_to_the_2k() -> None:
    e, r, h0 = 0.8, 0.02, 0.1
    ball = SpatialBody("ball", SpatialShape.sphere(r), 1.0, position=[0, 0, r + h0], restitution=e)
    scene = SpatialScene(
        (ball,), (SpatialStatic.plane(restitution=e),), timestep=1e-3, duration=0.9
    )
    traj = simulate(scene)
    z = traj.poses[:, 0, 2] - r
    vz = traj.twists[:, 0, 2]
    apexes = [z[i] for i in range(1, len(z) - 1) if vz[i - 1] > 0 >= vz[i]]
    assert len(apexes) >= 2
    for k, apex in enumerate(apexes[:2], start=1):
        assert apex / h0 == pytest.approx(e ** (2 * k), rel=0.03)


def test_a_stack_of_five_cubes_neither_drifts_nor_sinks() -> None:
    cubes = [
        SpatialBody(f"c{i}", CUBE, 1.0, position=[0, 0, 0.05 + 0.1 * i], mu=0.5) for i in range(5)
    ]
    scene = SpatialScene(cubes, (SpatialStatic.plane(mu=0.5),), timestep=1e-3, duration=0.2)
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    drift = np.abs(traj.poses[:, :, :2] - traj.poses[0, :, :2]).max()
    sink = (traj.poses[0, :, 2] - traj.poses[:, :, 2]).max()
    assert drift <= 1e-9
    assert sink <= 1e-6
    assert traj.contact_counts.min() == 20  # four corners per face pair


def test_a_free_body_keeps_energy_and_angular_momentum_through_the_step() -> None:
    body = SpatialBody(
        "spinner",
        SpatialShape.box([0.1, 0.2, 0.3]),
        2.0,
        position=[0, 0, 1],
        velocity=[0.1, 0, 0],
        angular_velocity=[0.01, 4.0, 0.01],
    )
    scene = SpatialScene((body,), (), timestep=1e-3, duration=1.0, gravity=(0.0, 0.0, 0.0))
    traj = simulate(scene)
    assert np.abs(traj.energy / traj.energy[0] - 1).max() < 1e-10
    for t in (0, -1):
        R = quaternion_to_matrix(traj.poses[t, 0, 3:])
        omega_body = R.T @ traj.twists[t, 0, 3:]
        if t == 0:
            l0 = np.linalg.norm(body.inertia @ omega_body)
    assert np.linalg.norm(body.inertia @ omega_body) == pytest.approx(l0, rel=1e-10)


def test_body_order_does_not_change_the_motion() -> None:
    a = SpatialBody("a", SpatialShape.sphere(0.05), 1.0, position=[0, 0, 0.2], velocity=[0.3, 0, 0])
    b = SpatialBody("b", CUBE, 2.0, position=[0.5, 0, 0.06], velocity=[-0.2, 0.1, 0])
    plane = (SpatialStatic.plane(),)
    one = simulate(SpatialScene((a, b), plane, timestep=1e-3, duration=0.2))
    two = simulate(SpatialScene((b, a), plane, timestep=1e-3, duration=0.2))
    np.testing.assert_allclose(one.poses[:, ::-1], two.poses, atol=1e-12)


def test_a_kinematic_pusher_follows_its_path_and_pushes_a_cube_along() -> None:
    # a prescribed paddle moving at 0.1 m/s meets a cube at rest on the floor: from contact
    # on, the cube moves with it (the paddle cannot be slowed), and the paddle stays exactly
    # on its path (kinematic bodies have infinite mass; notes §2.4.2)
    path = [[0.0, -0.08, 0, 0.05, 1, 0, 0, 0], [0.5, -0.03, 0, 0.05, 1, 0, 0, 0]]
    paddle = SpatialBody(
        "paddle", SpatialShape.box([0.02, 0.1, 0.08]), 1.0, mu=0.3, kinematic=True, path=path
    )
    cube = SpatialBody("cube", CUBE, 1.0, position=[0, 0, 0.05], mu=0.3)
    scene = SpatialScene(
        (paddle, cube), (SpatialStatic.plane(mu=0.3),), timestep=1e-3, duration=0.5
    )
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    np.testing.assert_allclose(traj.poses[:, 0, 0], -0.08 + 0.1 * traj.times, atol=1e-12)
    assert traj.poses[:, 0, 2] == pytest.approx(0.05, abs=1e-15)
    late = traj.times > 0.35  # contact at t = 0.3 s (the 4 cm gap closes)
    assert traj.twists[late, 1, 0] == pytest.approx(0.1, abs=1e-9)
    assert traj.max_penetration < 1e-6
