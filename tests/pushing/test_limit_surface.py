"""Limit surfaces: closed-form c values, exact integrals, the ellipsoid, normality."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.pushing.limit_surface import (
    LimitSurfaceModel,
    SolveStatus,
    limit_surface,
    limit_surface_distance,
    limit_surface_wrench,
    twist_from_wrench,
    unit_twist,
)
from contactmech.pushing.support import (
    box_support,
    c_disk,
    c_rectangle,
    c_regular_polygon,
    disk_support,
    point_support,
    polygon_support,
)
from contactmech.spatial import cross2


def _grid_mean_distance(a: float, b: float, n: int = 1500) -> float:
    xs = ((np.arange(n) + 0.5) / n - 0.5) * a
    ys = ((np.arange(n) + 0.5) / n - 0.5) * b
    x, y = np.meshgrid(xs, ys)
    return float(np.hypot(x, y).mean())


def test_square_c_matches_lynch_1992_closed_form():
    """Square of side a: c = a(√2 + ln(1+√2))/6 = 0.3825978582 a (Lynch, Salisbury & Mason
    1992; reference/README "Planar pushing")."""
    a = 0.09
    assert c_rectangle(a, a) == pytest.approx(0.3825978582 * a, rel=1e-10)
    assert box_support(a, a).mean_distance() == pytest.approx(c_rectangle(a, a), rel=1e-12)
    assert _grid_mean_distance(a, a) == pytest.approx(0.3825978582 * a, rel=1e-6)


def test_coarse_gauss_rule_is_what_the_errata_warn_about():
    """Errata §2.3: a 2x2 Gauss rule overestimates c of a square by 6.7 %."""
    g = 1 / (2 * math.sqrt(3))
    coarse = float(np.mean([math.hypot(sx * g, sy * g) for sx in (-1, 1) for sy in (-1, 1)]))
    exact = box_support(1.0, 1.0).mean_distance()
    assert coarse / exact - 1 == pytest.approx(0.067, abs=0.001)


@pytest.mark.parametrize("a,b", [(1.0, 2.0), (0.3, 0.05), (2.0, 2.0)])
def test_rectangle_c_closed_form_vs_polygon_and_grid(a, b):
    """Rectangle: our closed form vs the triangle-fan polygon formula vs a midpoint grid."""
    assert box_support(a, b).mean_distance() == pytest.approx(c_rectangle(a, b), rel=1e-12)
    assert _grid_mean_distance(a, b) == pytest.approx(c_rectangle(a, b), rel=1e-5)


def test_disk_c_is_two_thirds_radius():
    """Disk: c = 2R/3, τ_max = (2/3) μ f_n R (Lynch et al. 1992; Howe & Cutkosky 1996)."""
    assert disk_support(0.05).mean_distance() == pytest.approx(c_disk(0.05), rel=1e-14)
    ls = limit_surface(disk_support(0.05), 0.4, 3.0)
    assert ls.tau_max == pytest.approx(2 / 3 * 0.4 * 3.0 * 0.05, rel=1e-14)
    # a regular polygon with many sides tends to the disk
    assert c_regular_polygon(4096, 1.0) == pytest.approx(2 / 3, rel=1e-6)


@pytest.mark.parametrize("n", [3, 5, 6, 8])
def test_regular_polygon_c_closed_form_vs_vertices(n):
    """Regular n-gon: closed form (2n right triangles) vs the general polygon formula."""
    ang = 2 * math.pi * np.arange(n) / n + 0.3
    verts = np.column_stack([np.cos(ang), np.sin(ang)]) * 0.7
    assert polygon_support(verts).mean_distance() == pytest.approx(
        c_regular_polygon(n, 0.7), rel=1e-12
    )


def test_disk_quadrature_about_off_centre_poles_matches_fine_polygon():
    """∫|x - x0| dA of a disk for poles inside, on and outside the rim vs a 40000-gon."""
    k = 40000
    ang = np.linspace(0, 2 * math.pi, k, endpoint=False)
    poly = polygon_support(np.column_stack([np.cos(ang), np.sin(ang)]))
    disk = disk_support(1.0)
    for d in (0.2, 0.9, 1.0, 1.3, 4.0):
        pole = np.array([d, 0.3 * d])
        assert disk.mean_distance(pole) == pytest.approx(poly.mean_distance(pole), rel=1e-7)


def test_example_numbers_of_push_square():
    """f_max = μ m g with g = 9.81, τ_max = f_max c, c = 0.3825978582 a, a = 0.09."""
    ls = limit_surface(box_support(0.09, 0.09), 0.35, 1.053 * 9.81)
    assert ls.f_max == pytest.approx(3.6155, abs=5e-5)
    assert ls.tau_max == pytest.approx(0.12449, abs=5e-6)
    assert ls.c == pytest.approx(0.034434, abs=5e-7)


def test_exact_pure_rotation_and_translation():
    """Pure translation: W = μ f_n v̂ through the centroid; rotation about the centroid:
    τ = μ f_n c (Goyal, Ruina & Papadopoulos 1991)."""
    ls = limit_surface(box_support(0.2, 0.1), 0.5, 4.0, "exact")
    w = limit_surface_wrench(ls, [0.0, 0.0, -3.0])
    assert w == pytest.approx([0.0, 0.0, -ls.tau_max], abs=1e-14)
    w = limit_surface_wrench(ls, [0.6, 0.8, 0.0])
    assert w == pytest.approx([0.6 * ls.f_max, 0.8 * ls.f_max, 0.0], abs=1e-14)


def test_rotation_centre_at_a_corner_of_the_support():
    """Rotation about a corner of a unit square: τ = μ f_n E|x - corner|,
    E = (√2 + asinh 1)/3 (the kink sits on the boundary); force ⟂ the diagonal by symmetry."""
    ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0, "exact")
    # rotation ω = 1 about x0 = (-0.5, -0.5): the CoF moves with ω z × (0 - x0) = (-0.5, 0.5)
    w = limit_surface_wrench(ls, [-0.5, 0.5, 1.0])
    corner_moment = w[2] - float(cross2(np.array([-0.5, -0.5]), w[:2]))
    assert corner_moment == pytest.approx((math.sqrt(2) + math.asinh(1)) / 3, rel=1e-12)
    assert w[0] == pytest.approx(-w[1], rel=1e-12)


def test_rotation_centre_on_a_support_point():
    """Weighted support points rotating about one of them: that point has no velocity and
    contributes nothing (exact finite sum, Goyal et al. 1991)."""
    sup = point_support([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [1.0, 1.0, 2.0])
    ls = limit_surface(sup, 1.0, 1.0, "exact")
    c = ls.center
    # rotation ω = 1 about the support point (0, 0): twist at the CoF
    twist = np.array([-c[1], c[0], 1.0])  # ω z × (c - 0)
    w = limit_surface_wrench(ls, twist)
    # point (1,0) moves (0, 1), point (0,1) moves (-1, 0)
    expected_f = 0.25 * np.array([0.0, 1.0]) + 0.5 * np.array([-1.0, 0.0])
    expected_tau0 = 0.25 * 1.0 + 0.5 * 1.0  # moments about (0, 0)
    assert w[:2] == pytest.approx(expected_f, abs=1e-15)
    assert w[2] - float(cross2(-c, w[:2])) == pytest.approx(expected_tau0, abs=1e-15)


def test_ellipsoid_distance_is_small_for_a_square_and_zero_at_the_axes():
    """Howe & Cutkosky (1996): the ellipsoid is close to the exact surface; it is exact at
    pure translation and pure rotation about the centre."""
    ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0)
    d = limit_surface_distance(ls, 300)
    assert 0.01 < d.max_radial_error < 0.1
    assert d.mean_radial_error < d.max_radial_error
    ex = ls.with_model(LimitSurfaceModel.EXACT)
    for v in ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]):
        assert limit_surface_wrench(ex, v) == pytest.approx(limit_surface_wrench(ls, v), abs=1e-14)


REGIONS = [
    box_support(0.09, 0.09),
    polygon_support([[0, 0], [2, 0], [2, 1], [1, 0.3], [0, 1]]),  # non-convex
    disk_support(0.05, (0.01, 0.0)),
    point_support([[0, 0], [1, 0], [0, 1], [1, 1.2]], [1, 2, 3, 1]),
]


@settings(max_examples=25, deadline=None)
@given(
    st.integers(0, len(REGIONS) - 1),
    st.tuples(*[st.floats(-1, 1, allow_nan=False) for _ in range(3)]).filter(
        lambda t: math.hypot(*t) > 0.1
    ),
)
def test_normality_round_trip(index, direction):
    """LS normality (Goyal et al. 1991): the twist of W(v) is v again, on the surface."""
    ls = limit_surface(REGIONS[index], 0.35, 10.0, "exact")
    v = np.array(direction) * np.array([1.0, 1.0, 1.0 / ls.c])
    res = twist_from_wrench(ls, limit_surface_wrench(ls, v))
    assert res.status is SolveStatus.SOLVED
    assert res.twist == pytest.approx(unit_twist(ls, v), abs=1e-6)
    assert res.load_factor == pytest.approx(1.0, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    st.tuples(*[st.floats(-1, 1, allow_nan=False) for _ in range(3)]).filter(
        lambda t: math.hypot(*t) > 0.1
    ),
    st.floats(0.1, 10.0),
)
def test_scaling_and_convexity(direction, k):
    """W is homogeneous of degree 0; μ scales it linearly; (W(a) - W(b))·(a - b) >= 0
    (monotone gradient of the convex dissipation)."""
    base = limit_surface(box_support(0.3, 0.1), 0.5, 2.0, "exact")
    v = np.array(direction)
    w = limit_surface_wrench(base, v)
    assert limit_surface_wrench(base, k * v) == pytest.approx(w, rel=1e-9, abs=1e-12)
    double = limit_surface(box_support(0.3, 0.1), 1.0, 2.0, "exact")
    assert limit_surface_wrench(double, v) == pytest.approx(2 * w, rel=1e-12, abs=1e-14)
    other = np.array([0.2, -0.4, 3.0])
    assert float((w - limit_surface_wrench(base, other)) @ (v - other)) >= -1e-12


def test_wrench_inside_the_surface_does_not_move():
    ls = limit_surface(box_support(1.0, 1.0), 1.0, 1.0, "exact")
    res = twist_from_wrench(ls, [0.3, 0.0, 0.0])
    assert not res.moves and res.load_factor == pytest.approx(0.3, rel=1e-9)


def test_wrench_on_a_facet_maps_to_the_rotation_about_the_support_point():
    """Weighted support points: rotating about the point p is a kink of D; every wrench
    W₀ + a (u, p × u), |u| <= 1 (W₀ the other points' load, a = μ f_n w_p) is on the flat
    facet whose normal is that rotation (Goyal et al. 1991). Built here independently."""
    pts = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]])
    ls = limit_surface(point_support(pts, [1, 2, 3, 4]), 0.5, 10.0, "exact")
    w = np.array([0.1, 0.2, 0.3, 0.4])
    p_index, omega = 2, 1.0
    p = pts[p_index] - ls.center  # about the centre of friction
    others = [i for i in range(4) if i != p_index]
    rel = pts[others] - ls.center
    vel = omega * np.column_stack([-(rel - p)[:, 1], (rel - p)[:, 0]])
    unit = vel / np.linalg.norm(vel, axis=1)[:, None]
    w0 = ls.f_max * np.array([*(w[others] @ unit), float(w[others] @ cross2(rel, unit))])
    a = ls.f_max * w[p_index]
    for u in ([0.0, 0.0], [0.5, -0.3], [-0.9, 0.1]):
        u = np.array(u)
        wrench = 0.7 * (w0 + a * np.array([u[0], u[1], float(cross2(p, u))]))
        res = twist_from_wrench(ls, wrench)
        assert res.status is SolveStatus.SOLVED, res.message
        expected = omega * np.array([p[1], -p[0], 1.0])  # rotation about p, at the CoF
        assert res.twist == pytest.approx(unit_twist(ls, expected), abs=1e-6)
        assert res.load_factor == pytest.approx(0.7, rel=1e-9)


@pytest.mark.parametrize("model", ["ellipsoid", "exact"])
@pytest.mark.parametrize(
    "region",
    [
        box_support(0.09, 0.06),
        polygon_support([[0, 0], [0.09, 0], [0.09, 0.03], [0.04, 0.03], [0.04, 0.07], [0, 0.07]]),
    ],
    ids=["box", "L"],
)
def test_force_through_the_centre_translates(model, region):
    """Force control (notes §2.3.2): a force through the centre of friction balances the
    translation wrench f_max v̂ (∫ x × v̂ = 0 about the centroid), so the twist is a pure
    translation along f; the load factor is |f|/f_max (moves iff |f| >= f_max)."""
    from contactmech.pushing.motion_cone import force_push

    ls = limit_surface(region, 0.35, 10.0, model)
    f_dir = np.array([0.8, 0.6])
    for magnitude, moves in ((1.5 * ls.f_max, True), (0.4 * ls.f_max, False)):
        # apply at a point on the line through the centre of friction along f
        res = force_push(ls, ls.center - 0.03 * f_dir, magnitude * f_dir)
        assert res.status is SolveStatus.SOLVED
        assert res.twist == pytest.approx([0.8, 0.6, 0.0], abs=1e-9)
        assert res.load_factor == pytest.approx(magnitude / ls.f_max, rel=1e-9)
        assert res.moves is moves


def test_force_push_off_centre_ellipsoid_closed_form():
    """Ellipsoid: twist ∝ (f_x/f_max², f_y/f_max², τ/τ_max²) with τ = r × f; load factor
    √((|f|/f_max)² + (τ/τ_max)²) (< 1: the slider stays put)."""
    from contactmech.pushing.motion_cone import force_push

    ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.0)
    r, f = np.array([-0.045, 0.02]), np.array([1.0, 0.2])
    tau = float(cross2(r, f))
    load = math.hypot(math.hypot(*f) / ls.f_max, tau / ls.tau_max)
    res = force_push(ls, r, f)
    v = np.array([f[0] / ls.f_max**2, f[1] / ls.f_max**2, tau / ls.tau_max**2])
    assert res.twist == pytest.approx(v / np.linalg.norm(v * [1, 1, ls.c]), rel=1e-12)
    assert res.load_factor == pytest.approx(load, rel=1e-12)
    assert load < 1 and not res.moves
    big = force_push(ls, r, 10 * f)
    assert big.moves and big.load_factor == pytest.approx(10 * load, rel=1e-12)


# Moved from test_edge_cases.py (edge cases found in review).


def test_a_vertex_in_the_middle_of_an_edge_is_not_a_corner():
    shape = polygon_support([[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1]])
    assert shape.vertices.tolist() == [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
