"""One point pusher: motion cones, contact modes and slider twists (notes §2.3.2, errata §2.3).

Reference solutions are written out here, independently of the code:

* the ellipsoid closed forms of Lynch, Salisbury & Mason (1992): sticking twist, edge twists
  ``∝ (f_x, f_y, (x f_y - y f_x)/c²)`` and the sliding twist ``κ v_edge`` (errata §2.3);
* the frictionless closed form ``v = (v_p·n)/(1 + (r×n)²/c²) (n, (r×n)/c²)``;
* the small-angle limit of the exact disk surface (``ω/v_py → -4/(5R)``, derived below);
* a midpoint-grid integral of the exact limit surface.

Conventions (motion_cone module docstring): ``n`` inward, ``t = z × n = (-n_y, n_x)``; the
left edge of the friction cone is ``n + μ t``; twists are about the centre of friction.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech.pushing.limit_surface import (
    LimitSurfaceModel,
    SolveStatus,
    limit_surface,
    limit_surface_wrench,
)
from contactmech.pushing.motion_cone import ContactMode, motion_cone, push_twist
from contactmech.pushing.support import (
    box_support,
    disk_support,
    point_support,
    polygon_support,
)

MODELS = ["ellipsoid", "exact"]
LEFT, RIGHT, STICK, SEP = "sliding_left", "sliding_right", "sticking", "separating"
SQUARE_C = 0.09 * (math.sqrt(2) + math.log(1 + math.sqrt(2))) / 6  # Lynch et al. 1992


def rot(v, a):
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def tangent(n):
    return np.array([-n[1], n[0]])


def point_velocity(tw, r):
    """Velocity of the body point r (relative to the centre of friction)."""
    return np.array([tw[0] - tw[2] * r[1], tw[1] + tw[2] * r[0]])


def lsm_sticking(c, r, vp):
    """Lynch, Salisbury & Mason (1992) sticking twist, contact r = (x, y) about the CoF."""
    x, y = r
    den = c * c + x * x + y * y
    vx = ((c * c + x * x) * vp[0] + x * y * vp[1]) / den
    vy = (x * y * vp[0] + (c * c + y * y) * vp[1]) / den
    return np.array([vx, vy, (x * vy - y * vx) / (c * c)])


def lsm_edge_twist(c, r, f):
    """Ellipsoid normal of the wrench (f, r × f): ∝ (f_x, f_y, (x f_y - y f_x)/c²)."""
    return np.array([f[0], f[1], (r[0] * f[1] - r[1] * f[0]) / c**2])


def lsm_push(c, r, n, mu, vp):
    """Complete independent ellipsoid point push: (mode, twist).

    For the ellipsoid the force of a twist is ∝ (v_x, v_y) (equal force axes), so the
    sticking hypothesis sticks iff its (v_x, v_y) lies in the friction cone; otherwise the
    twist is κ v_edge with κ = (v_p·n)/(v_c,edge·n) (errata §2.3)."""
    t = tangent(n)
    if vp @ n <= 0:
        return SEP, np.zeros(3)
    v = lsm_sticking(c, r, vp)
    fn, ft = v[:2] @ n, v[:2] @ t
    if fn > 0 and abs(ft) <= mu * fn:
        return STICK, v
    side = 1.0 if ft > 0 else -1.0
    edge = lsm_edge_twist(c, r, n + side * mu * t)
    return (LEFT if side > 0 else RIGHT), edge * (vp @ n) / (point_velocity(edge, r) @ n)


def lsm_cone(c, r, n, mu):
    """Unit motion-cone edges (left, right) of the ellipsoid, closed form."""
    t = tangent(n)
    out = []
    for side in (1.0, -1.0):
        vc = point_velocity(lsm_edge_twist(c, r, n + side * mu * t), r)
        out.append(vc / np.linalg.norm(vc))
    return np.array(out)


def scaled_angle(a, b, c):
    """Angle between two twists in the scale-free coordinates (v_x, v_y, c ω)."""
    s = np.array([1.0, 1.0, c])
    a, b = a * s, b * s
    return math.atan2(np.linalg.norm(np.cross(a, b)), a @ b)


# three sliders, each with a contact on its boundary (slider frame)
U_SHAPE = [[0, 0], [0.1, 0], [0.1, 0.08], [0.07, 0.08], [0.07, 0.03], [0.03, 0.03]]
U_SHAPE += [[0.03, 0.08], [0, 0.08]]
SLIDERS = {
    "square": (box_support(0.09, 0.09), [-0.045, 0.02], [1.0, 0.0]),
    "disk": (
        disk_support(0.05),
        [-0.05 * math.cos(0.4), -0.05 * math.sin(0.4)],
        [math.cos(0.4), math.sin(0.4)],
    ),
    # non-convex U: the pusher presses on the floor of the notch, normal into the material
    "U": (polygon_support(U_SHAPE), [0.045, 0.03], [0.0, -1.0]),
    # regression: with_cone=False used a 1e-6 friction-ratio slack and stuck 1e-6 rad outside
    "flat box": (box_support(0.2, 0.05), [-0.1, 0.02], [1.0, 0.0]),
}


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("name", list(SLIDERS))
def test_modes_switch_exactly_at_the_motion_cone_edges(name, model):
    """Notes §2.3.2: a pusher velocity 1e-6 rad inside an edge sticks, 1e-6 rad outside slides
    to that side; the cone-free route (with_cone=False, friction ratio of the sticking
    hypothesis) agrees. Ellipsoid edges: the closed form (Lynch et al. 1992)."""
    region, point, normal = SLIDERS[name]
    ls = limit_surface(region, 0.35, 10.0, model)
    n, mu = np.array(normal), 0.3
    cone = motion_cone(ls, point, n, mu)
    assert cone.status is SolveStatus.SOLVED
    if model == "ellipsoid":
        r = np.array(point) - ls.center
        assert cone.velocities == pytest.approx(lsm_cone(ls.c, r, n, mu), abs=1e-12)
    for k, (side, sign) in enumerate(((LEFT, 1.0), (RIGHT, -1.0))):
        edge = cone.velocities[k]
        assert edge @ n > 0
        for eps, want in ((-1e-6, STICK), (1e-6, side)):
            vp = 0.05 * rot(edge, sign * eps)
            for with_cone in (True, False):
                res = push_twist(ls, point, n, mu, vp, with_cone=with_cone)
                assert res.mode.value == want, (k, eps, with_cone, res.friction_ratio)
                assert res.status is SolveStatus.SOLVED, res.message
            # the friction ratio straddles mu: just inside / on the edge
            if want == STICK:
                assert mu - 1e-5 < abs(res.friction_ratio) < mu
            else:
                assert abs(res.friction_ratio) == pytest.approx(mu, rel=1e-9)


def _grid_box_wrench(a, b, twist, n=1200):
    """Exact limit-surface wrench of a uniform a x b box by a midpoint grid (μ f_n = 1)."""
    xs = ((np.arange(n) + 0.5) / n - 0.5) * a
    ys = ((np.arange(n) + 0.5) / n - 0.5) * b
    x, y = np.meshgrid(xs, ys)
    vx, vy = twist[0] - twist[2] * y, twist[1] + twist[2] * x
    m = np.hypot(vx, vy)
    ux, uy = vx / m, vy / m
    return np.array([ux.mean(), uy.mean(), (x * uy - y * ux).mean()])


def test_exact_edges_are_normals_of_the_friction_cone_edges():
    """Exact surface on the square: each edge twist's wrench, integrated on a grid
    independently, is parallel to its friction-cone edge (f, r × f) (Mason 1986)."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.0, "exact")
    r = np.array([-0.045, 0.02])
    cone = motion_cone(ls, r, [1.0, 0.0], 0.3)
    for tw, f in zip(cone.twists, cone.forces):
        w = _grid_box_wrench(0.09, 0.09, tw)
        target = np.array([f[0], f[1], r[0] * f[1] - r[1] * f[0]])
        assert w / np.linalg.norm(w) == pytest.approx(target / np.linalg.norm(target), abs=2e-5)


def test_square_example_numbers():
    """push_square.yaml: c = 0.09 (√2 + ln(1+√2))/6, contact (-0.045, 0.02),
    v_p = (0.05, 0): the twist printed in the push_twist doctest, from the closed form."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 1.053 * 9.81)
    assert ls.c == pytest.approx(SQUARE_C, rel=1e-12)
    r, vp = np.array([-0.045, 0.02]), np.array([0.05, 0.0])
    expected = lsm_sticking(SQUARE_C, r, vp)
    assert expected.round(5).tolist() == [0.04446, -0.01246, -0.27696]  # the doctest
    res = push_twist(ls, r, [1.0, 0.0], 0.3, vp)
    assert res.mode is ContactMode.STICKING and res.status is SolveStatus.SOLVED
    assert res.twist == pytest.approx(expected, rel=1e-12, abs=1e-15)
    # the contact point moves with the pusher; the force goes through the contact
    assert point_velocity(res.twist, r) == pytest.approx(vp, abs=1e-15)
    w = limit_surface_wrench(ls, res.twist)
    assert res.force == pytest.approx(w[:2], rel=1e-12)
    assert w[2] == pytest.approx(r[0] * w[1] - r[1] * w[0], rel=1e-10)


def test_motion_cone_edges_match_the_closed_form():
    """Edge twists ∝ (f_x, f_y, (x f_y - y f_x)/c²) for f = (n ± μ t)/√(1+μ²), normalised to
    |(v_x, v_y, c ω)| = 1; the cone edges are their contact velocities."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)
    r, n, mu = np.array([-0.045, 0.0]), np.array([1.0, 0.0]), 0.3
    cone = motion_cone(ls, r, n, mu)
    for k, side in enumerate((1.0, -1.0)):
        f = (n + side * mu * tangent(n)) / math.hypot(1, mu)
        assert cone.forces[k] == pytest.approx(f, abs=1e-15)
        tw = lsm_edge_twist(SQUARE_C, r, f)
        tw = tw / np.linalg.norm(tw * [1, 1, SQUARE_C])
        assert cone.twists[k] == pytest.approx(tw, rel=1e-12)
    # centred contact, closed form: v_c ∝ (1, ±μ (1 + x²/c²))
    slope = mu * (1 + 0.045**2 / SQUARE_C**2)
    expected = np.array([[1.0, slope], [1.0, -slope]]) / math.hypot(1, slope)
    assert cone.velocities == pytest.approx(expected, abs=1e-14)
    assert expected.round(4).tolist() == [[0.7762, 0.6305], [0.7762, -0.6305]]  # doctest


BOX_SIDES = st.tuples(
    st.floats(0.02, 0.3), st.floats(0.02, 0.3), st.integers(0, 3), st.floats(-0.45, 0.45)
)


def _box_contact(w, h, side, s):
    return [
        ([-w / 2, s * h], [1.0, 0.0]),
        ([w / 2, s * h], [-1.0, 0.0]),
        ([s * w, -h / 2], [0.0, 1.0]),
        ([s * w, h / 2], [0.0, -1.0]),
    ][side]


@settings(max_examples=60, deadline=None)
@given(BOX_SIDES, st.floats(0.0, 2.0), st.floats(-1.5, 1.5), st.booleans())
def test_ellipsoid_push_matches_the_independent_closed_form(box, mu, beta, with_cone):
    """Any box, contact, μ and pusher direction: mode and twist equal the complete closed-form
    solution of Lynch et al. (1992) (sticking formula, or κ v_edge when sliding)."""
    w, h, side, s = box
    point, normal = _box_contact(w, h, side, s)
    ls = limit_surface(box_support(w, h), 0.5, 3.0)
    n = np.array(normal)
    vp = 0.07 * rot(n, beta)
    mode, expected = lsm_push(ls.c, np.array(point), n, mu, vp)
    v = lsm_sticking(ls.c, np.array(point), vp)
    ratio = abs(v[:2] @ tangent(n)) / (v[:2] @ n)
    assume(abs(ratio - mu) > 1e-7)  # leave the edges themselves to the test above
    res = push_twist(ls, point, n, mu, vp, with_cone=with_cone)
    assert res.mode.value == mode
    assert res.status is SolveStatus.SOLVED, res.message
    assert res.twist == pytest.approx(expected, rel=1e-9, abs=1e-13)


SYMMETRIC = {  # sliders symmetric about the slider's x axis
    "box": box_support(0.12, 0.08),
    "disk": disk_support(0.05),
    # non-convex: a rectangle with a V notch in its left side
    "notched": polygon_support(
        [[-0.05, -0.04], [0.05, -0.04], [0.05, 0.04], [-0.05, 0.04], [0, 0]]
    ),
}


def _boundary_point(region, u):
    """Point on the boundary at parameter u in [0, 1) with its inward normal."""
    if region.radius:
        a = 2 * math.pi * u
        return region.radius * np.array([math.cos(a), math.sin(a)]), -np.array(
            [math.cos(a), math.sin(a)]
        )
    v = region.vertices
    k = len(v)
    i, frac = int(u * k) % k, 0.1 + 0.8 * ((u * k) % 1.0)
    a, b = v[i], v[(i + 1) % k]
    e = (b - a) / np.linalg.norm(b - a)
    return a + frac * (b - a), tangent(e)  # counter-clockwise: inward = z × edge


@settings(max_examples=24, deadline=None)
@given(
    st.sampled_from(sorted(SYMMETRIC)),
    st.sampled_from(MODELS),
    st.floats(0.0, 0.999),
    st.floats(-1.4, 1.4),
    st.floats(0.05, 1.0),
)
def test_mirror_symmetry(name, model, u, beta, mu):
    """Mirroring contact, normal and pusher velocity about the x axis of a symmetric slider
    mirrors the twist to (v_x, -v_y, -ω) and swaps sliding_left and sliding_right (the
    tangent z × n flips under a reflection)."""
    ls = limit_surface(SYMMETRIC[name], 0.4, 5.0, model)
    p, n = _boundary_point(SYMMETRIC[name], u)
    vp = 0.05 * rot(n, beta)
    m = np.array([1.0, -1.0])
    a = push_twist(ls, p, n, mu, vp)
    b = push_twist(ls, p * m, n * m, mu, vp * m)
    swap = {LEFT: RIGHT, RIGHT: LEFT, STICK: STICK, SEP: SEP}
    assert b.mode.value == swap[a.mode.value]
    assert a.status is SolveStatus.SOLVED and b.status is SolveStatus.SOLVED
    scale = np.linalg.norm(a.twist * [1, 1, ls.c]) + 1e-300
    tol = 1e-12 if model == "ellipsoid" else 1e-6
    assert b.twist * [1, 1, ls.c] == pytest.approx(
        a.twist * [1, -1, -ls.c], abs=tol * scale + 1e-15
    )


L_SHAPE = np.array(
    [[0.01, 0.0], [0.09, 0.0], [0.09, 0.03], [0.04, 0.03], [0.04, 0.07], [0.01, 0.07]]
)


@settings(max_examples=16, deadline=None)
@given(
    st.sampled_from(["L", "disk"]),
    st.sampled_from(MODELS),
    st.floats(-math.pi, math.pi),
    st.floats(0.0, 0.999),
    st.floats(-1.4, 1.4),
)
def test_rotating_the_slider_frame_rotates_the_twist(shape, model, alpha, u, beta):
    """Rotate shape, contact, normal and velocity by α about the slider origin: the twist's
    linear part rotates by α and ω is unchanged (off-origin slider, non-convex L or disk)."""

    def build(angle):
        if shape == "disk":
            return disk_support(0.04, rot([0.02, 0.01], angle))
        return polygon_support(np.array([rot(v, angle) for v in L_SHAPE]))

    base, turned = build(0.0), build(alpha)
    p, n = _boundary_point(base, u)
    if shape == "disk":
        p = p + base.vertices[0]
    vp = 0.05 * rot(n, beta)
    a = push_twist(limit_surface(base, 0.4, 5.0, model), p, n, 0.5, vp)
    ls_b = limit_surface(turned, 0.4, 5.0, model)
    b = push_twist(ls_b, rot(p, alpha), rot(n, alpha), 0.5, rot(vp, alpha))
    assert b.mode is a.mode and b.status is SolveStatus.SOLVED
    expected = np.array([*rot(a.twist[:2], alpha), a.twist[2]])
    scale = np.linalg.norm(a.twist * [1, 1, ls_b.c]) + 1e-300
    tol = 1e-11 if model == "ellipsoid" else 1e-6
    assert b.twist * [1, 1, ls_b.c] == pytest.approx(expected * [1, 1, ls_b.c], abs=tol * scale)


@pytest.mark.parametrize("model", MODELS)
def test_frictionless_pusher(model):
    """μ = 0: the contact force is along n; the cone degenerates to one direction; any other
    pusher direction slides (left when it has more +t than the cone); the contact velocity's
    normal part is v_p·n. Ellipsoid closed form: v = (v_p·n)/(1 + (r×n)²/c²) (n, (r×n)/c²)."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.0, model)
    r, n = np.array([-0.045, 0.02]), np.array([1.0, 0.0])
    t = tangent(n)
    cone = motion_cone(ls, r, n, 0.0)
    assert cone.velocities[0] == pytest.approx(cone.velocities[1], abs=1e-12)
    cone_angle = math.atan2(cone.velocities[0] @ t, cone.velocities[0] @ n)
    rxn = r[0] * n[1] - r[1] * n[0]
    unit = None
    for beta in (-1.2, -0.3, cone_angle - 1e-6, cone_angle + 1e-6, 0.0, 0.4, 1.3):
        vp = 0.05 * rot(n, beta)
        for with_cone in (True, False):
            res = push_twist(ls, r, n, 0.0, vp, with_cone=with_cone)
            assert res.mode.value == (LEFT if beta > cone_angle else RIGHT)
            assert res.status is SolveStatus.SOLVED
            assert abs(res.force @ t) <= 1e-12 * (res.force @ n)
            assert point_velocity(res.twist, r) @ n == pytest.approx(vp @ n, rel=1e-12)
            if model == "ellipsoid":
                expected = (vp @ n) / (1 + rxn**2 / ls.c**2) * np.array([*n, rxn / ls.c**2])
                assert res.twist == pytest.approx(expected, rel=1e-12)
            else:  # one twist direction, scaled by v_p·n
                now = res.twist / (vp @ n)
                unit = now if unit is None else unit
                assert now == pytest.approx(unit, rel=1e-9)
    assert cone_angle > 0  # offset contact: the slider turns, its contact point moves to +t


@pytest.mark.parametrize("model", MODELS)
def test_frictionless_disk_translates(model):
    """μ = 0 on a disk: the normal force passes through the centre, so every push translates
    along n with speed v_p·n (both surfaces: pure force through the centre of friction)."""
    ls = limit_surface(disk_support(0.05), 0.35, 10.0, model)
    p, n = np.array([-0.05 * math.cos(1.0), -0.05 * math.sin(1.0)]), rot([1.0, 0.0], 1.0)
    for beta in (-1.0, 0.3, 0.9):
        vp = 0.04 * rot(n, beta)
        res = push_twist(ls, p, n, 0.0, vp)
        assert res.twist == pytest.approx([*(vp @ n) * n, 0.0], abs=1e-14)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("beta", [math.pi / 2, -math.pi / 2, 2.0, math.pi])
def test_separation(model, beta):
    """v_p·n <= 0 (tangential included): separating, zero twist and force, all slip."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.0, model)
    n = np.array([1.0, 0.0])
    vp = 0.05 * rot(n, beta)
    for with_cone in (True, False):
        res = push_twist(ls, [-0.045, 0.01], n, 0.3, vp, with_cone=with_cone)
        assert res.mode is ContactMode.SEPARATING
        assert res.twist.tolist() == [0.0, 0.0, 0.0] and res.force.tolist() == [0.0, 0.0]
        assert res.slip == pytest.approx(vp, abs=1e-15)


def test_rotation_centre_on_a_support_point():
    """Weighted support points (exact surface), the pusher moving so that the
    sticking twist rotates about the support point p. The dissipation has a kink there; the
    applied wrench is an element W₀ + a (u, p × u), |u| <= 1, of its subdifferential
    (Goyal et al. 1991). The twist is the rotation about p (closed form); the force found is
    re-checked here with the other points' load W₀ summed independently."""
    pts = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]])
    weights = np.full(4, 0.25)
    ls = limit_surface(point_support(pts, weights), 0.5, 10.0, "exact")
    c = ls.center
    assert c == pytest.approx([0.05, 0.05])
    contact, n, p = np.array([0.0, 0.08]), np.array([1.0, 0.0]), pts[1]
    omega = -1.0
    vp = omega * tangent(contact - p)  # contact velocity of the rotation about p
    expected = np.array([*(omega * tangent(c - p)), omega])  # the same rotation, at the CoF
    for mu in (1.0, 5.0):
        for with_cone in (True, False):
            res = push_twist(ls, contact, n, mu, vp, with_cone=with_cone)
            assert res.mode is ContactMode.STICKING
            assert res.status is SolveStatus.SOLVED, res.message
            assert np.all(np.isfinite(res.twist))
            assert res.twist == pytest.approx(expected, abs=1e-12)
            f = res.force
            assert abs(f[1]) <= mu * f[0] + 1e-12
            # independent re-check: the other three points' load, then the kink's share
            vel = np.array([omega * tangent(x - p) for x in pts[[0, 2, 3]]])
            unit = vel / np.linalg.norm(vel, axis=1)[:, None]
            f0 = ls.f_max * 0.25 * unit.sum(axis=0)
            tau0 = (
                ls.f_max
                * 0.25
                * sum((x - p)[0] * u[1] - (x - p)[1] * u[0] for x, u in zip(pts[[0, 2, 3]], unit))
            )
            u = (f - f0) / (ls.f_max * 0.25)
            assert np.linalg.norm(u) <= 1 + 1e-12  # inside the subdifferential
            # moments about p: the kink point has no arm, the force acts at the contact
            arm = contact - p
            assert arm[0] * f[1] - arm[1] * f[0] == pytest.approx(tau0, rel=1e-10)
    # a little off the rotation about p, the motion is smooth again and still re-checked
    res = push_twist(ls, contact, n, 1.0, rot(vp, -0.01))
    assert res.mode is ContactMode.STICKING and res.status is SolveStatus.SOLVED


def test_exact_and_ellipsoid_agree_on_normal_pushes_through_the_centre():
    """A normal push through the centre of friction translates exactly, both surfaces
    (W of a translation passes through the centroid: ∫ x × v̂ = (∫ x) × v̂ = 0)."""
    for region, p, n in (
        (disk_support(0.05), [0.0, -0.05], [0.0, 1.0]),
        (box_support(0.09, 0.06), [-0.045, 0.0], [1.0, 0.0]),
        (box_support(0.09, 0.06), [0.0, 0.03], [0.0, -1.0]),
    ):
        for model in MODELS:
            ls = limit_surface(region, 0.35, 10.0, model)
            res = push_twist(ls, p, n, 0.3, 0.05 * np.array(n))
            assert res.mode is ContactMode.STICKING
            assert res.twist == pytest.approx([*(0.05 * np.array(n)), 0.0], abs=1e-15)


def test_exact_vs_ellipsoid_on_a_disk_quantified():
    """Quantified: disk of radius R, contact (-R, 0), v_p = (1, ε).

    Near pure translation the exact surface gives τ = μ f_n E[x²] ω = μ f_n (R²/4) ω (first
    order in ω), the ellipsoid τ = μ f_n c² ω with c² = 4R²/9. With the force through the
    contact (τ = -R f_y, f_y = μ f_n v_y) and the contact velocity v_y - R ω = ε:
    exact ω = -ε/(R (1 + 1/4)) = -4ε/(5R), ellipsoid ω = -9ε/(13R): the ellipsoid turns the
    disk 45/52 as fast, 13.5 % slower -- not "a few %". Over all pushes (μ = 0.2) the twist
    directions (v_x, v_y, cω) differ by up to 0.15 rad; the translation parts agree."""
    big_r = 0.05
    ell = limit_surface(disk_support(big_r), 0.4, 5.0)
    ex = ell.with_model(LimitSurfaceModel.EXACT)
    p, n = [-big_r, 0.0], [1.0, 0.0]
    eps = 1e-4
    a = push_twist(ell, p, n, 0.5, [1.0, eps])
    b = push_twist(ex, p, n, 0.5, [1.0, eps])
    assert a.twist[2] == pytest.approx(-9 * eps / (13 * big_r), rel=1e-12)
    assert b.twist[2] == pytest.approx(-4 * eps / (5 * big_r), rel=1e-4)
    assert a.twist[0] == b.twist[0] == pytest.approx(1.0, abs=1e-15)  # v_cx = v_x here
    worst = {}
    for mu in (0.2, 0.5, 1.0):
        for beta in np.linspace(-1.5, 1.5, 31):
            vp = 0.05 * rot(n, beta)
            ra, rb = push_twist(ell, p, n, mu, vp, False), push_twist(ex, p, n, mu, vp, False)
            assert ra.status is SolveStatus.SOLVED and rb.status is SolveStatus.SOLVED
            ang = scaled_angle(ra.twist, rb.twist, ell.c)
            worst[mu] = max(worst.get(mu, 0.0), ang)
    assert 0.14 < worst[0.2] < 0.16
    assert 0.05 < worst[0.5] < 0.1 and 0.05 < worst[1.0] < 0.1


# Moved from test_edge_cases.py (edge cases found in review).
REVIEW_SQUARE = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)


@pytest.mark.parametrize("mu", [1e3, 1e4, 1e6])
def test_huge_pusher_friction_is_rechecked_by_angle(mu):
    """μ → ∞ is a pusher that cannot slip: every push into the box sticks or slides on an
    edge whose check is an angle, not a ratio f_t / f_n that loses accuracy like μ."""
    ls = REVIEW_SQUARE.with_model(REVIEW_SQUARE.model.EXACT)
    for ang in np.linspace(-1.5, 1.5, 7):
        vp = 0.05 * np.array([math.cos(ang), math.sin(ang)])
        res = push_twist(ls, [-0.045, -0.022], [1.0, 0.0], mu, vp, with_cone=False)
        assert res.status.value == "solved", res.message
