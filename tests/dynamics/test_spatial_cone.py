"""The exact friction cone in space (dynamics/coulomb_cone.py, spatial_cone.py, the NSGS of
dynamics/nsgs.py) against closed forms, h = 1 ms.

Sources: Coulomb's law with maximal dissipation (Acary and Brogliato, *Numerical Methods for
Nonsmooth Dynamical Systems*, §13.7): a block on an incline sticks iff tan(theta) <= mu, in
every direction of the tangent plane, and otherwise slides straight downhill with a = g (sin
theta - mu cos theta) (Meriam & Kraige, Engineering Mechanics: Dynamics, §3/5); the pyramid of
d edges sticks halfway between two edges only up to mu cos(pi / d) (the inradius of the
regular d-gon); a ball launched sliding without spin rolls from t* = 2 v0 / (7 mu g) at
v = 5 v0 / 7, in the launch direction (Routh, Dynamics of a System of Rigid Bodies); the
cone's natural map is zero exactly at a solution of the cone complementarity problem (De
Saxcé's bipotential; Acary and Brogliato §13.7).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.coulomb_cone import cone_natural_map, local_coulomb_cone
from contactmech.dynamics.nsgs import local_coulomb
from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene

G = 9.81
CUBE = SpatialShape.box([0.1, 0.1, 0.1])
#: t1, t2 of the normal z are +y and -x (spatial_tangents): the 8-edge pyramid's edges lie at
#: azimuths 90 deg + 45 k deg, and halfway between two of them at 90 + 22.5 deg.
BETWEEN = math.radians(90.0 + 22.5)


def _gravity(theta: float, azimuth: float) -> tuple[float, float, float]:
    """Gravity on the plane z = 0 tilted by ``theta``, downhill along ``azimuth`` (an
    incline of angle ``theta`` seen in its own frame)."""
    along = G * math.sin(theta)
    return (along * math.cos(azimuth), along * math.sin(azimuth), -G * math.cos(theta))


def _block(theta: float, mu: float, seconds: float, azimuth: float, model: str = "cone"):
    block = SpatialBody("block", CUBE, 1.0, position=[0, 0, 0.05], mu=mu)
    scene = SpatialScene(
        (block,),
        (SpatialStatic.plane(mu=mu),),
        timestep=1e-3,
        duration=seconds,
        gravity=_gravity(theta, azimuth),
        friction_model=model,
    )
    return simulate(scene)


def _certified(traj) -> None:
    assert traj.lcp_failures == 0
    assert len(traj.lcp_residuals) == traj.steps
    assert traj.residual <= traj.lcp_tolerance
    assert set(traj.lcp_methods.tolist()) <= {"nsgs", "trivial"}


def test_cone_block_on_a_20_degree_incline_stays_put_for_2_s_halfway_between_edges() -> None:
    traj = _block(math.radians(20.0), 0.5, 2.0, BETWEEN)
    _certified(traj)
    moved = np.linalg.norm(traj.poses[:, 0, :3] - traj.poses[0, 0, :3], axis=1).max()
    assert moved < 1e-9


def test_cone_block_on_a_30_degree_incline_slides_straight_downhill_at_coulomb_a() -> None:
    theta, mu, t, azimuth = math.radians(30.0), 0.5, 0.3, 0.3
    traj = _block(theta, mu, t, azimuth)
    _certified(traj)
    a = G * (math.sin(theta) - mu * math.cos(theta))
    v = traj.twists[-1, 0, :2]
    downhill = np.array([math.cos(azimuth), math.sin(azimuth)])
    # semi-implicit Euler from rest: the velocity after n steps is exactly a t
    assert v @ downhill == pytest.approx(a * t, rel=2e-3)
    # friction opposes the slip: no sideways drift
    assert abs(downhill[0] * v[1] - downhill[1] * v[0]) < 1e-9
    assert abs(traj.poses[-1, 0, 2] - 0.05) < 1e-9


def test_the_cone_sticks_isotropically_where_the_pyramid_slips() -> None:
    mu = 0.5
    below = math.atan(0.98 * mu)  # above the 8-edge pyramid's mu cos(pi / 8) = 0.924 mu
    above = math.atan(1.02 * mu)
    cone = _block(below, mu, 0.2, BETWEEN)
    pyramid = _block(below, mu, 0.2, BETWEEN, model="pyramid")
    slid = _block(above, mu, 0.2, BETWEEN)
    assert np.abs(cone.poses[-1, 0, :3] - cone.poses[0, 0, :3]).max() < 1e-9
    assert np.linalg.norm(pyramid.twists[-1, 0, :2]) > 1e-3
    expected = G * (math.sin(above) - mu * math.cos(above)) * 0.2
    assert np.linalg.norm(slid.twists[-1, 0, :2]) == pytest.approx(expected, rel=2e-3)


def test_a_ball_launched_obliquely_without_spin_rolls_at_5_7_of_v0_from_t_star() -> None:
    mu, v0, r, h, azimuth = 0.3, 1.0, 0.05, 1e-3, 0.4  # not along a pyramid edge
    launch = v0 * np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
    ball = SpatialBody(
        "ball", SpatialShape.sphere(r), 1.0, position=[0, 0, r], velocity=launch, mu=mu
    )
    plane = (SpatialStatic.plane(mu=mu),)
    traj = simulate(SpatialScene((ball,), plane, timestep=h, duration=0.12, friction_model="cone"))
    _certified(traj)
    v = traj.twists[:, 0, :3]
    slip = v + np.cross(traj.twists[:, 0, 3:], [0.0, 0.0, -r])
    rolling = np.flatnonzero(np.linalg.norm(slip, axis=1) < 1e-9)
    assert abs(traj.times[rolling[0]] - 2 * v0 / (7 * mu * G)) <= 2 * h
    assert np.all(np.diff(rolling) == 1)
    assert v[-1] == pytest.approx(5 / 7 * launch, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize(("boxes", "seconds"), [(5, 0.2), (10, 0.05)])
def test_a_stack_of_cubes_rests_on_the_cone(boxes: int, seconds: float) -> None:
    # cold start from the frictionless answer, then warm starts: 10 s runs live in the
    # benchmark (benchmarks/bench_spatial.py), the tests keep to a short rest
    cubes = [
        SpatialBody(f"c{i}", CUBE, 1.0, position=[0, 0, 0.05 + 0.1 * i], mu=0.5)
        for i in range(boxes)
    ]
    plane = (SpatialStatic.plane(mu=0.5),)
    scene = SpatialScene(cubes, plane, timestep=1e-3, duration=seconds, friction_model="cone")
    traj = simulate(scene)
    _certified(traj)
    assert np.abs(traj.poses[:, :, :2] - traj.poses[0, :, :2]).max() <= 1e-9
    assert (traj.poses[0, :, 2] - traj.poses[:, :, 2]).max() <= 1e-6


def _spd(entries: list[float]) -> np.ndarray:
    a = np.array(entries).reshape(3, 3)
    return a @ a.T + 0.1 * np.eye(3)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-1.0, 1.0), min_size=9, max_size=9),
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    st.floats(0.0, 2.0),
)
def test_the_local_cone_solve_satisfies_coulombs_law_exactly(
    entries: list[float], u0: list[float], mu: float
) -> None:
    g = _spd(entries)
    r = np.array(local_coulomb_cone(*g[np.triu_indices(3)], *u0, mu))
    u = np.array(u0) + g @ r
    scale = max(1.0, float(np.abs(u0).max()))
    assert cone_natural_map(*(r / scale), *(u / scale), mu) < 1e-9


@settings(max_examples=100, deadline=None)
@given(
    st.floats(0.1, 2.0), st.floats(-0.5, 0.5), st.floats(0.1, 2.0),
    st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.0, 2.0),
)  # fmt: skip
def test_a_planar_problem_gets_the_planar_exact_answer(
    gnn: float, gnt: float, gtt: float, un: float, ut: float, mu: float
) -> None:
    if gnn * gtt - gnt * gnt < 1e-3:
        return
    cn, f1, f2 = local_coulomb_cone(gnn, gnt, 0.0, gtt, 0.0, 1.0, un, ut, 0.0, mu)
    planar = local_coulomb(gnn, gnt, gtt, un, ut, mu)
    assert (cn, f1) == pytest.approx(planar, abs=1e-12)
    assert abs(f2) < 1e-12


def test_the_cone_residual_is_zero_only_at_the_law() -> None:
    # sliding along t1 with the full friction opposing: a solution; pushing along: not
    assert cone_natural_map(1.0, -0.5, 0.0, 0.0, 2.0, 0.0, 0.5) == 0.0
    assert cone_natural_map(1.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.5) > 0.1
    assert cone_natural_map(1.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.5) == 0.0  # sticking inside
    assert cone_natural_map(1.0, -0.3, 0.0, 0.0, 0.1, 0.0, 0.5) > 0.01  # slips while inside


@pytest.mark.parametrize("angle", [0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi, 0.3])
def test_an_isotropic_slide_along_any_direction_gets_mu_c_n_against_it(angle: float) -> None:
    # a ball's block on a plane (diagonal, tangential 7/2 of the normal): the slip along an
    # axis put the slip equation's root on the scan's first angle
    slip = np.array([math.cos(angle), math.sin(angle)])
    cn, f1, f2 = local_coulomb_cone(2.0, 0.0, 0.0, 7.0, 0.0, 7.0, -0.0049, *(0.5 * slip), 0.447)
    assert cn == pytest.approx(0.00245, rel=1e-12)
    assert [f1, f2] == pytest.approx(list(-0.447 * cn * slip), abs=1e-15)
