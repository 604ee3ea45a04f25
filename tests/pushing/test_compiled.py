"""The compiled exact limit surface against the Python reference path.

Every compiled kernel is compared with the reference function it sits beside, on every kind
of input it is compiled for: polygons (convex and not), disks (poles at the centre, inside,
near and on the rim, outside) and weighted support points; twists whose rotation centre is
near (closed-form polar moments) or far (far-field rule), pure translations and rotations;
then whole pushes and trajectories (``LimitSurface.with_compiled(False)`` runs the
reference). Agreement is to 1e-9 (wrenches and moments to 1e-12, relative).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from contactmech.pushing import (
    box_support,
    disk_support,
    limit_surface,
    point_support,
    polygon_support,
    push_twist,
    simulate_push,
    stable_pushing,
    twist_from_wrench,
)
from contactmech.pushing.exact_surface import (
    exact_dissipation,
    exact_load_kernel,
    exact_wrench,
    region_arrays,
)
from contactmech.pushing.moments import (
    _gauss_legendre_kernel,
    disk_polar_moments,
    disk_polar_moments_kernel,
    gauss_legendre,
    gauss_table,
    polygon_polar_moments,
    polygon_polar_moments_kernel,
)
from contactmech.pushing.motion_cone import _sticking_omega_kernel, _sticking_twist
from contactmech.pushing.support import boundary_projection, polygon_projection_kernel
from contactmech.pushing.trajectory import _exact_sticking_step, push_step
from contactmech.tolerances import DEFAULT_TOLERANCES

U_SHAPE = [[0, 0], [0.1, 0], [0.1, 0.08], [0.07, 0.08], [0.07, 0.03], [0.03, 0.03], [0.03, 0.08]]
U_SHAPE += [[0, 0.08]]
REGIONS = {
    "box": box_support(0.09, 0.06),
    "u-polygon": polygon_support(U_SHAPE),
    "hexagon": polygon_support(
        [[0.05 * math.cos(a), 0.05 * math.sin(a)] for a in np.arange(6) * math.pi / 3]
    ),
    "disk": disk_support(0.05, (0.01, -0.02)),
    "points": point_support([[0, 0], [0.03, 0.01], [0.01, 0.04]], [1, 2, 1]),
}
coord = st.floats(-0.2, 0.2, allow_nan=False)


def _close(a, b, rel=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(1.0, float(np.abs(b).max()))
    return float(np.abs(a - b).max()) <= rel * scale


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(["box", "u-polygon", "hexagon"]), coord, coord)
def test_polygon_moments_match_the_reference(name, px, py):
    verts = REGIONS[name].vertices
    m_ref, r_ref = polygon_polar_moments(verts, np.array([px, py]), ccw=True)
    mx, my, r = polygon_polar_moments_kernel(verts, px, py)
    assert _close([mx, my, r], [*m_ref, r_ref])


@pytest.mark.parametrize("name", ["box", "u-polygon", "hexagon"])
def test_polygon_moments_at_vertices_and_on_edges(name):
    verts = REGIONS[name].vertices
    for pole in [*verts, 0.5 * (verts[0] + verts[1]), verts.mean(axis=0)]:
        m_ref, r_ref = polygon_polar_moments(verts, pole, ccw=True)
        assert _close(polygon_polar_moments_kernel(verts, *pole), [*m_ref, r_ref])


@pytest.mark.parametrize(
    "distance", [0.0, 1e-17, 0.3, 0.9, 1 - 1e-6, 1 - 1e-10, 1.0, 1 + 1e-10, 1 + 1e-4, 1.5, 10.0]
)
@pytest.mark.parametrize("angle", [0.0, 2.0])
def test_disk_moments_match_the_reference(distance, angle):
    """Poles at the centre, inside, within the rim tolerance, on the rim and outside (both
    quadrature branches and every Gauss order of the table near the rim)."""
    centre, radius = np.array([0.01, -0.02]), 0.05
    pole = centre + distance * radius * np.array([math.cos(angle), math.sin(angle)])
    m_ref, r_ref = disk_polar_moments(centre, radius, pole)
    nodes, weights = gauss_table()
    got = disk_polar_moments_kernel(*centre, radius, *pole, 1e-9, nodes, weights)
    assert _close(got, [*m_ref, r_ref], rel=1e-11)


@pytest.mark.parametrize("n", [12, 64, 96, 512, 1024])
def test_compiled_gauss_legendre_matches_numpy(n):
    x, w = np.zeros(n), np.zeros(n)
    _gauss_legendre_kernel(x, w)
    ref_x, ref_w = gauss_legendre(n)
    assert np.abs(x - ref_x).max() <= 1e-15 and np.abs(w - ref_w).max() <= 1e-13
    assert w.sum() == pytest.approx(2.0, abs=1e-13)


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from(sorted(REGIONS)),
    st.floats(-1, 1),
    st.floats(-1, 1),
    st.sampled_from([0.0, 1e-3, 0.1, 1.0, 10.0, 100.0, -30.0]),
)
@example("box", 0.0, 5e-324, 0.0)  # a subnormal twist: 1 / |v| overflowed to inf (found once)
@example("disk", 1e-310, 0.0, 0.0)
@example("box", 5e-324, 5e-324, 0.0)  # reference and compiled rounded differently
def test_exact_load_matches_the_reference(name, vx, vy, omega):
    """Near poles (closed forms), far poles and translations (far-field rule), points."""
    region = REGIONS[name].shifted(-REGIONS[name].centroid)
    v = np.array([vx, vy, omega])
    load = exact_load_kernel(region_arrays(region), vx, vy, omega)
    assert _close(load[:3], exact_wrench(region, v), rel=1e-11)
    assert load[3] == pytest.approx(exact_dissipation(region, v), rel=1e-11, abs=1e-15)


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(["box", "u-polygon", "hexagon"]), coord, coord)
def test_polygon_projection_matches_the_reference(name, x, y):
    region = REGIONS[name]
    q, n, d = boundary_projection(region, [x, y])
    qx, qy, nx, ny, dist = polygon_projection_kernel(region.vertices, x, y)
    assert _close([qx, qy, nx, ny, dist], [*q, *n, d], rel=1e-14)


def _surfaces(name):
    ls = limit_surface(REGIONS[name], 0.35, 10.0, "exact")
    return ls, ls.with_compiled(False)


@pytest.mark.parametrize("name", sorted(REGIONS))
def test_inverse_map_matches_the_reference(name):
    """Twists (scaled units ``(v_x, v_y, c ω)``) and load factors of 40 wrenches."""
    fast, ref = _surfaces(name)
    scale = np.array([1.0, 1.0, fast.c])
    for w in np.random.default_rng(3).normal(size=(40, 3)) * np.array([1.0, 1.0, fast.c]):
        a, b = twist_from_wrench(fast, w), twist_from_wrench(ref, w)
        assert a.status is b.status
        assert np.abs((a.twist - b.twist) * scale).max() <= 1e-9
        assert a.load_factor == pytest.approx(b.load_factor, abs=1e-9)


@pytest.mark.parametrize("name", sorted(REGIONS))
def test_sticking_twist_matches_the_reference(name):
    fast, ref = _surfaces(name)
    rng = np.random.default_rng(4)
    for _ in range(20):
        r, vp = rng.normal(size=2) * 0.04, rng.normal(size=2) * 0.05
        a, _ = _sticking_twist(fast, r, vp)
        b, _ = _sticking_twist(ref, r, vp)
        assert np.abs((a - b) * np.array([1.0, 1.0, fast.c])).max() <= 1e-9 * np.hypot(*vp)


@pytest.mark.parametrize("name", ["box", "hexagon", "disk"])
@pytest.mark.parametrize("with_cone", [True, False])
def test_point_pushes_match_the_reference(name, with_cone):
    """Sticking, both sliding modes and separation, with and without the motion cone."""
    fast, ref = _surfaces(name)
    region = REGIONS[name]
    q, n, _ = boundary_projection(region, region.centroid + np.array([-1.0, 0.2]))
    for ang in np.linspace(-1.7, 1.7, 9):
        vp = 0.05 * np.array([math.cos(ang), math.sin(ang)])
        a = push_twist(fast, q, n, 0.3, vp, with_cone)
        b = push_twist(ref, q, n, 0.3, vp, with_cone)
        assert a.mode is b.mode and a.status is b.status
        assert np.abs(a.twist - b.twist).max() <= 1e-9
        assert np.abs(a.force - b.force).max() <= 1e-9 * fast.f_max


def test_two_contact_pushes_match_the_reference():
    fast, ref = _surfaces("box")
    pts, nrm = [[-0.045, -0.02], [-0.045, 0.02]], [[1.0, 0.0], [1.0, 0.0]]
    for vp in ([0.05, 0.0, 0.0], [0.05, 0.03, 0.0], [0.05, 0.01, 1.0], [-0.05, 0.0, 0.0]):
        a, b = stable_pushing(fast, pts, nrm, 0.3, vp), stable_pushing(ref, pts, nrm, 0.3, vp)
        assert a.stable == b.stable and a.mode == b.mode
        assert np.abs(a.twist - b.twist).max() <= 1e-9
        assert np.abs(a.motion_cone - b.motion_cone).max() <= 1e-8


@pytest.mark.parametrize(
    ("name", "contacts", "velocity"),
    [
        ("box", [[-0.045, 0.01]], [0.05, 0.01]),  # sticks throughout
        ("box", [[-0.045, 0.01]], [0.05, 0.04]),  # sticks, then slides left
        ("box", [[-0.045, -0.02], [-0.045, 0.02]], [0.05, 0.01]),  # flat pusher
        ("disk", [[-0.04, -0.02]], [0.05, 0.01]),
        ("hexagon", [[-0.0433, 0.0]], [0.05, -0.02]),
        ("u-polygon", [[0.05, -0.01]], [0.01, 0.05]),
        ("disk", [[-0.04, 0.0]], [0.05, -0.05]),  # slides right
        ("points", [[-0.01, 0.02]], [0.05, 0.01]),  # kinks: the general path
    ],
)
def test_trajectories_match_the_reference(name, contacts, velocity):
    fast, ref = _surfaces(name)
    region = REGIONS[name]
    shape = REGIONS["box"] if name == "points" else region
    snapped = [boundary_projection(shape, c)[0] for c in contacts]
    a = simulate_push(fast, shape, snapped, 0.3, velocity, 0.3, 0.01, pose0=(0.1, -0.2, 0.7))
    b = simulate_push(ref, shape, snapped, 0.3, velocity, 0.3, 0.01, pose0=(0.1, -0.2, 0.7))
    assert a.modes == b.modes and a.status is b.status and a.steps > 0
    assert np.abs(a.poses - b.poses).max() <= 1e-9
    assert np.abs(a.pusher - b.pusher).max() <= 1e-9


@pytest.mark.parametrize("name", ["box", "u-polygon", "hexagon", "disk"])
def test_scalar_sticking_step_matches_the_reference_step(name):
    """The scalar sticking step against the reference step (point push + SE(2) update) on
    boundary points and pusher velocities that stick, slide and separate; where it declines
    (None) the reference step must not be a re-checked sticking one."""
    fast, ref = _surfaces(name)
    region = REGIONS[name]
    rng = np.random.default_rng(7)
    taken = 0
    for _ in range(40):
        q, n, _ = boundary_projection(region, region.centroid + rng.normal(size=2) * 0.1)
        vp = 0.05 * rng.normal(size=2)
        pose = rng.normal(size=3)
        fast_step = _exact_sticking_step(fast, q, n, 0.3, pose, vp, 0.01, DEFAULT_TOLERANCES)
        b = push_step(ref, region, q[None, :], 0.3, pose, vp, 0.01)
        if fast_step is None:
            assert not (b.mode == "sticking" and b.solved)
            continue
        taken += 1
        new_pose, point, twist = fast_step
        assert b.mode == "sticking" and b.solved
        assert np.abs(new_pose - b.pose).max() <= 1e-9
        assert np.abs(point - b.points[0]).max() <= 1e-9
        assert np.abs(twist - b.twist).max() <= 1e-9
    assert 5 <= taken < 40  # both branches ran


@pytest.mark.parametrize("name", ["box", "u-polygon", "disk", "points"])
def test_warm_started_sticking_solve_finds_the_same_root(name):
    """A guess near, above or below the root (or none) brackets the same ω."""
    fast, _ = _surfaces(name)
    reg = region_arrays(fast.region)
    rng = np.random.default_rng(11)
    for _ in range(10):
        (x, y), (vx, vy) = rng.normal(size=2) * 0.04, rng.normal(size=2) * 0.05
        span = math.hypot(vx, vy) / fast.c
        root, _, ok = _sticking_omega_kernel(reg, x, y, vx, vy, span, math.nan)
        assert ok
        for guess in (root + 1e-6 * span, root - 0.3 * span, root + 40.0 * span):
            again, _, ok = _sticking_omega_kernel(reg, x, y, vx, vy, span, guess)
            assert ok and abs(again - root) <= 1e-12 * span
