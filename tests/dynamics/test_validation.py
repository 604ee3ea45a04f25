"""Textbook validation of the simulator. Each test states its analytic answer.

Semi-implicit Euler moves a body under constant acceleration a by
``x_n = a h^2 n (n + 1) / 2 = a t^2 (1 + h / t) / 2``: a relative error ``h / t``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import Scene, simulate

G = 9.81


def incline(theta: float, mu: float) -> StaticGeometry:
    """The half-plane below a line through the origin rising at angle ``theta``."""
    return StaticGeometry.halfplane([0.0, 0.0], [-math.sin(theta), math.cos(theta)], mu=mu)


def on_incline(theta: float, s: float, height: float) -> np.ndarray:
    """World point at distance ``s`` along the incline and ``height`` above it."""
    tangent = np.array([math.cos(theta), math.sin(theta)])
    normal = np.array([-math.sin(theta), math.cos(theta)])
    return s * tangent + height * normal


def block_on_incline(theta: float, mu: float, h: float, duration: float) -> Scene:
    size = (0.2, 0.1)
    block = Body(
        "block",
        Shape.box(*size),
        mass=1.0,
        position=on_incline(theta, 0.0, size[1] / 2),
        angle=theta,
        mu=mu,
    )
    return Scene((block,), (incline(theta, mu),), timestep=h, duration=duration, gravity=(0.0, -G))


def disk_on_incline(theta: float, mu: float, h: float, duration: float, r: float = 0.1) -> Scene:
    disk = Body("disk", Shape.circle(r), mass=1.0, position=on_incline(theta, 0.0, r), mu=mu)
    return Scene((disk,), (incline(theta, mu),), timestep=h, duration=duration, gravity=(0.0, -G))


def ground(mu: float = 0.5, restitution: float = 0.0) -> StaticGeometry:
    return StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=mu, restitution=restitution)


def displacement(traj, body: int = 0) -> np.ndarray:
    return traj.poses[:, body, :2] - traj.poses[0, body, :2]


@pytest.mark.parametrize("tan_theta, mu", [(0.5, 0.5), (0.3, 0.5), (0.7, 0.7)])
def test_block_on_incline_sticks_without_creep(tan_theta: float, mu: float) -> None:
    """tan(theta) <= mu: static friction holds the block (no creep at all: < 1e-9 m in 10 s),
    including the threshold case tan(theta) = mu."""
    traj = simulate(block_on_incline(math.atan(tan_theta), mu, h=0.01, duration=10.0))
    assert traj.lcp_failures == 0
    assert np.abs(displacement(traj)).max() < 1e-9
    assert abs(traj.poses[-1, 0, 2] - traj.poses[0, 0, 2]) < 1e-9


def test_block_on_incline_slides_with_closed_form_acceleration() -> None:
    """tan(theta) > mu: a = g (sin(theta) - mu cos(theta)); distance a t^2 / 2 within 0.5 %
    at h = 1 ms (expected discretisation error h / t = 0.1 %)."""
    theta, mu, t = math.radians(30), 0.3, 1.0
    traj = simulate(block_on_incline(theta, mu, h=0.001, duration=t))
    a = G * (math.sin(theta) - mu * math.cos(theta))
    d = displacement(traj)[-1]
    assert np.linalg.norm(d) == pytest.approx(a * t * t / 2, rel=5e-3)
    assert d @ [math.cos(theta), math.sin(theta)] < 0  # downhill
    assert abs(traj.poses[-1, 0, 2] - theta) < 1e-9  # slides flat, no tipping
    assert traj.lcp_failures == 0


def test_sliding_block_stops_after_v0_squared_over_2_mu_g() -> None:
    """Coulomb deceleration mu g: stopping distance v0^2 / (2 mu g); the discrete stop is
    short by about v0 h / 2, so h = 1 ms gives well under 1 %."""
    v0, mu = 2.0, 0.4
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05], velocity=[v0, 0], mu=mu)
    traj = simulate(Scene((box,), (ground(mu),), timestep=0.001, duration=0.7))
    expected = v0 * v0 / (2 * mu * G)
    assert traj.poses[-1, 0, 0] == pytest.approx(expected, rel=0.01)
    assert abs(traj.poses[-1, 0, 0] - expected) <= v0 * 0.001
    assert traj.twists[-1, 0] == pytest.approx([0, 0, 0], abs=1e-12)  # stopped, and stays


def test_bouncing_ball_rebounds_and_comes_to_rest_at_the_zeno_time() -> None:
    """Restitution e: rebound speed e u, rebound height e^(2k) H; the bounces end at the
    Zeno time t0 (1 + e) / (1 - e), t0 = sqrt(2 H / g) (sum of the geometric flight times);
    after that the ball rests with no jitter."""
    e, height, r, h = 0.5, 1.0, 0.05, 0.001
    ball = Body("ball", Shape.circle(r), 1.0, position=[0, height + r], restitution=e)
    traj = simulate(Scene((ball,), (ground(),), timestep=h, duration=1.6))
    vy = traj.twists[:, 0, 1]
    bounce = np.flatnonzero((vy[:-1] < 0) & (vy[1:] > 0))
    assert len(bounce) >= 5
    # Newton's law: the rebound speed is exactly e times the approach speed
    np.testing.assert_allclose(vy[bounce + 1] / -vy[bounce], e, rtol=1e-12)
    u0 = math.sqrt(2 * G * height)
    for k, i in enumerate(bounce[:4], start=1):
        expected = height * e ** (2 * k)
        # rebound speed e^k u0 (height e^(2k) H); each discrete flight may miss the
        # continuous landing speed by up to g h (gravity acts in steps of g h)
        assert abs(vy[i + 1] - e**k * u0) <= k * G * h
        # apex measured from positions: off by at most the step's travel (1 + e) u h
        end = bounce[k] + 1 if k < len(bounce) else len(vy)
        apex = traj.poses[i + 1 : end, 0, 1].max() - r
        assert abs(apex - expected) <= (1 + e) * (-vy[i]) * h + k * G * h * h + 1e-3 * expected
    t0 = math.sqrt(2 * height / G)
    zeno = t0 * (1 + e) / (1 - e)
    moving = np.flatnonzero(np.abs(traj.twists[:, 0]).max(axis=1) > 0)
    t_rest = traj.times[moving[-1] + 1]
    assert t_rest == pytest.approx(zeno, rel=0.02)
    rest = traj.poses[moving[-1] + 1 :, 0]
    assert np.all(rest == rest[0]) and rest[0, 1] == pytest.approx(r, abs=1e-12)


@pytest.mark.parametrize("factor", [1.05, 0.95])
def test_disk_on_incline_rolls_iff_mu_at_least_tan_over_3(factor: float) -> None:
    """Uniform disk: rolling needs mu >= tan(theta) / 3 and then a = (2/3) g sin(theta);
    below it the disk slips with a = g (sin(theta) - mu cos(theta)) (Meriam, Dynamics)."""
    theta, r, t = math.radians(30), 0.1, 0.5
    mu = factor * math.tan(theta) / 3
    traj = simulate(disk_on_incline(theta, mu, h=0.001, duration=t, r=r))
    v = traj.twists[-1, 0]
    speed = -(v[0] * math.cos(theta) + v[1] * math.sin(theta))  # downhill
    slip = speed - v[2] * r  # contact-point speed; omega > 0 rolls downhill (-x)
    if factor >= 1:
        assert speed / t == pytest.approx(2 / 3 * G * math.sin(theta), rel=1e-9)
        assert abs(slip) < 1e-9
    else:
        assert speed / t == pytest.approx(G * (math.sin(theta) - mu * math.cos(theta)), rel=1e-9)
        assert slip > 0.05


@pytest.mark.parametrize("ratio", [0.95, 1.05])
def test_box_pushed_at_height_slides_or_tips(ratio: float) -> None:
    """Box of width w pushed horizontally at height H: quasi-statically it slides if
    mu < w / (2 H) (sliding force mu m g is reached first) and tips about its front corner
    otherwise (tipping force m g w / (2 H)); Mason, Mechanics of Robotic Manipulation, §5."""
    w, height, push_h, m = 0.2, 0.2, 0.15, 1.0
    mu = ratio * w / (2 * push_h)
    force = 1.02 * m * G * min(mu, w / (2 * push_h))  # just above the lower threshold
    box = Body(
        "box",
        Shape.box(w, height),
        m,
        position=[0, height / 2],
        mu=mu,
        force=[force, 0],
        force_point=[-w / 2, push_h - height / 2],
    )
    traj = simulate(Scene((box,), (ground(mu),), timestep=0.002, duration=0.4))
    x, theta = traj.poses[-1, 0, 0], traj.poses[-1, 0, 2]
    if ratio < 1:  # slides flat with a = F / m - mu g
        assert abs(theta) < 1e-9
        a = force / m - mu * G
        assert x == pytest.approx(a * 0.4**2 / 2, rel=0.01)
    else:  # tips (turns clockwise) about the front corner, which does not slide
        assert theta < -0.05
        front = traj.poses[:, 0, :2] + np.column_stack(
            [
                w / 2 * np.cos(traj.poses[:, 0, 2]) + height / 2 * np.sin(traj.poses[:, 0, 2]),
                w / 2 * np.sin(traj.poses[:, 0, 2]) - height / 2 * np.cos(traj.poses[:, 0, 2]),
            ]
        )
        # (first-order stepping of the rotation lets the pivot drift by O(omega^2 h^2 R))
        assert np.abs(front - front[0]).max() < 1e-4
    assert traj.lcp_failures == 0


def test_resting_stack_stays_put_for_ten_seconds() -> None:
    """Three boxes stacked on the ground: static equilibrium, nothing moves in 10 s."""
    bodies = tuple(
        Body(f"b{i}", Shape.box(0.4 - 0.1 * i, 0.1), 1.0 + i, position=[0.02 * i, 0.05 + 0.1 * i])
        for i in range(3)
    )
    traj = simulate(Scene(bodies, (ground(),), timestep=0.02, duration=10.0))
    assert np.abs(traj.poses[-1] - traj.poses[0]).max() < 1e-9
    assert traj.lcp_failures == 0 and traj.max_penetration < 1e-12
    assert np.diff(traj.energy).max() <= 1e-12


@st.composite
def drops(draw: st.DrawFn, restitution: bool) -> Scene:
    bodies = []
    for i in range(draw(st.integers(1, 3))):
        if draw(st.booleans()):
            shape = Shape.circle(draw(st.floats(0.03, 0.1)))
        else:
            shape = Shape.box(draw(st.floats(0.05, 0.3)), draw(st.floats(0.05, 0.3)))
        bodies.append(
            Body(
                f"b{i}",
                shape,
                draw(st.floats(0.2, 3.0)),
                position=[0.3 * i + draw(st.floats(-0.05, 0.05)), 0.3 + 0.4 * i],
                angle=draw(st.floats(-3, 3)),
                velocity=[draw(st.floats(-1, 1)), 0.0],
                angular_velocity=draw(st.floats(-2, 2)),
                mu=draw(st.floats(0, 1)),
                restitution=draw(st.floats(0, 1)) if restitution else 0.0,
            )
        )
    return Scene(tuple(bodies), (ground(draw(st.floats(0, 1))),), timestep=0.01, duration=0.8)


@settings(max_examples=12, deadline=None)
@given(drops(restitution=False))
def test_energy_never_increases_in_inelastic_drops(scene: Scene) -> None:
    """Without restitution and penetration the step is provably dissipative:
    E+ - E = c^T J^T v+ - |p + h M g|^2_W / 2 <= -c_n phi / h - mu lambda c_n <= 0
    (p = J c the contact impulse). Checked on every step that starts without penetration."""
    traj = simulate(scene)
    d_energy = np.diff(traj.energy)
    clean = traj.penetration <= 1e-12
    assert np.all(d_energy[clean] <= 1e-9 * (1 + np.abs(traj.energy[:-1][clean])))


@settings(max_examples=12, deadline=None)
@given(drops(restitution=True))
def test_energy_with_restitution_bounded_by_the_integrator(scene: Scene) -> None:
    """With restitution e <= 1 the discrete energy may grow only by the semi-implicit
    integrator's O(h) term: the energy guard keeps K(v+) <= K(v*), so (derivation in
    test_penetration.py) dE <= h |g| sum_i p_i,y - h^2 |g|^2 sum_i m_i / 2 (the impulse
    p_i = m_i dv_i - h m_i g lifts the body during its step), and |p_i| <= m_i |dv_i| +
    h m_i |g|: per step dE <= h |g| sum_i m_i |dv_i| + h^2 |g|^2 sum_i m_i / 2, on every step
    that starts without penetration (removing a penetration lifts bodies on purpose), and so
    in total. With e = 1 the total may exceed the initial energy by up to that allowance (a
    box dropped 0.24 m with e = 1 ends 1 % above it at h = 0.01 s), so the final check is
    against the accumulated bound."""
    traj = simulate(scene)
    masses = np.array([b.mass for b in scene.bodies])
    dv = np.linalg.norm(np.diff(traj.twists[:, :, :2], axis=0), axis=2)
    h = scene.timestep
    bound = h * G * (dv * masses).sum(axis=1) + 0.5 * (h * G) ** 2 * masses.sum()
    clean = traj.penetration <= 1e-12
    assert np.all(np.diff(traj.energy)[clean] <= bound[clean] + 1e-9)
    assert traj.energy[-1] <= traj.energy[0] + bound.sum() + 1e-9
