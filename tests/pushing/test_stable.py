"""Two-point (line) pushers: composite wrench cone and stable pushing (Lynch & Mason 1996).

The stable translation range of stable.py's docstring, derived here from first principles.
A flat pusher touches the slider at (-l, ±d) with normals (1, 0) and friction μ; it
translates in the direction β. Moving with the pusher (all contacts sticking) the slider
translates with v = (cos β, sin β, 0), and both surfaces give a pure force along v through the
centre of friction (ellipsoid: Λ v ∥ (v_x, v_y, 0); exact: ∫ x × v̂ dA = (∫ x dA) × v̂ = 0).
Forces f_1, f_2 in the friction cone K at (-l, y_i) add to a force F ∈ K whose line of action
crosses x = -l at y* = Σ y_i f_ix / Σ f_ix, a weighted mean of the y_i, so y* ∈ [-d, d]; and
every such (F, y*) is reached (f_i = λ_i F). The line through the origin along β crosses
x = -l at y* = -l tan β. Hence stable ⇔ cos β > 0, |tan β| <= μ (F ∈ K) and
|tan β| <= d/l: |tan β| <= min(μ, d/l). The docstring's formula is right (for contacts
symmetric about the line through the centre of friction along the normal).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech.pushing.limit_surface import SolveStatus, limit_surface, limit_surface_wrench
from contactmech.pushing.motion_cone import ContactMode
from contactmech.pushing.stable import (
    composite_wrench_cone,
    stable_pushing,
    stable_translation_range,
)
from contactmech.pushing.support import box_support

A = 0.09  # square side (push_line.yaml)
L = A / 2
NORMALS = [[1.0, 0.0], [1.0, 0.0]]
MODELS = ["ellipsoid", "exact"]


def square(model):
    return limit_surface(box_support(A, A), 0.35, 1.053 * 9.81, model)


def flat(d):
    return [[-L, -d], [-L, d]]


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def twist_of(beta, speed=0.05, omega=0.0):
    return np.array([speed * math.cos(beta), speed * math.sin(beta), omega])


def check_consistent(ls, points, normals, mu, pusher, res, tol=1e-7):
    """Independent check of a reported two-point push: per-contact kinematics and friction
    for its modes, and force balance Σ (f_j, r_j × f_j) = W(twist)."""
    pusher = np.asarray(pusher, float)
    twist = res.twist
    scale = np.linalg.norm(pusher * [1, 1, ls.c])
    total = np.zeros(3)
    for p, nrm, mode, f in zip(np.asarray(points), np.asarray(normals), res.modes, res.forces):
        r = p - ls.center
        t = np.array([-nrm[1], nrm[0]])
        v_slider = np.array([twist[0] - twist[2] * r[1], twist[1] + twist[2] * r[0]])
        v_pusher = np.array([pusher[0] - pusher[2] * r[1], pusher[1] + pusher[2] * r[0]])
        slip = v_pusher - v_slider
        fn, ft = f @ nrm, f @ t
        if mode is ContactMode.SEPARATING:
            assert slip @ nrm <= tol * scale and np.all(f == 0)
            continue
        assert abs(slip @ nrm) <= tol * scale  # in contact
        assert fn >= 0
        if mode is ContactMode.STICKING:
            assert np.linalg.norm(slip) <= tol * scale
            assert abs(ft) <= mu * fn * (1 + 1e-9) + 1e-12
        else:
            side = 1.0 if mode is ContactMode.SLIDING_LEFT else -1.0
            assert side * (slip @ t) > 0  # pusher slides towards ±t
            assert ft == pytest.approx(side * mu * fn, rel=1e-7)
        total += [f[0], f[1], cross(r, f)]
    if any(m is not ContactMode.SEPARATING for m in res.modes):
        w = limit_surface_wrench(ls, twist)
        assert total == pytest.approx(w, rel=1e-6, abs=1e-9 * ls.f_max)


def test_composite_wrench_cone_generators():
    """Rows (n ± μ t)/√(1+μ²) with moments r × f about the centre of friction, t = (-n_y, n_x)."""
    ls = square("ellipsoid")
    gens = composite_wrench_cone(ls, flat(0.02), NORMALS, 0.3)
    k = math.hypot(1, 0.3)
    expected = []
    for y in (-0.02, 0.02):
        for side in (1, -1):
            f = np.array([1.0, side * 0.3]) / k
            expected.append([f[0], f[1], cross([-L, y], f)])
    assert gens == pytest.approx(np.array(expected), abs=1e-15)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize(
    ("d", "mu"),
    [(0.02, 0.3), (0.01, 0.3), (0.02, 0.6), (0.044, 1.0), (0.005, 2.0)],
    ids=["d/l>mu", "d/l<mu", "d/l<mu-2", "wide", "narrow"],
)
def test_stable_translation_range_is_min_mu_d_over_l(model, d, mu):
    """|tan β| <= min(μ, d/l) (module docstring, derived above), both surfaces."""
    ls = square(model)
    rng = stable_translation_range(ls, flat(d), NORMALS, mu)
    edge = math.atan(min(mu, d / L))
    assert len(rng.intervals) == 1
    lo, hi = rng.intervals[0]
    assert lo == pytest.approx(-edge, abs=2 * rng.resolution)
    assert hi == pytest.approx(edge, abs=2 * rng.resolution)


@pytest.mark.parametrize("model", MODELS)
def test_straight_ahead_is_stable_and_the_forces_balance(model):
    """Pushing straight ahead: stable, the slider moves with the pusher, the contact forces
    are in their cones and add up to W(v) = (f_max, 0, 0) (pure translation)."""
    ls = square(model)
    vp = [0.05, 0.0, 0.0]
    res = stable_pushing(ls, flat(0.02), NORMALS, 0.3, vp)
    assert res.stable and res.mode == "sticking" and res.status is SolveStatus.SOLVED
    assert res.twist.tolist() == vp
    total = res.forces.sum(axis=0)
    moment = sum(cross(p, f) for p, f in zip(flat(0.02), res.forces))
    assert total == pytest.approx([ls.f_max, 0.0], abs=1e-12)
    assert moment == pytest.approx(0.0, abs=1e-14)
    assert res.residual <= 1e-9
    check_consistent(ls, flat(0.02), NORMALS, 0.3, vp, res)
    # the composite motion cone: the generators' limit-surface normals (both contacts)
    assert res.motion_cone.shape == (4, 3)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_push_beyond_mu_slides_both_contacts(model, sign):
    """tan β = ±0.6 > μ = 0.3 (d/l > μ): not stable. Both contacts keep their normal velocity
    v_px, and they sit at different y, so ω = 0 and v_x = v_px; the forces sit on the edges
    n ± μ t and their sum is along the translation, so v_y = ±μ v_px:
    twist (0.05, ±0.015, 0), both sliding left (right)."""
    ls = square(model)
    vp = [0.05, sign * 0.03, 0.0]
    res = stable_pushing(ls, flat(0.02), NORMALS, 0.3, vp)
    assert not res.stable and res.status is SolveStatus.SOLVED
    assert res.mode == ("sliding_left" if sign > 0 else "sliding_right")
    assert res.twist == pytest.approx([0.05, sign * 0.015, 0.0], abs=1e-12)
    check_consistent(ls, flat(0.02), NORMALS, 0.3, vp, res)


@pytest.mark.parametrize("model", MODELS)
def test_push_between_d_over_l_and_mu_pivots_on_one_contact(model):
    """d/l = 0.222 < tan β = 0.26 < μ = 0.3: the force line through the centre would cross
    the pusher below the lower contact, so the push is not stable; the slider turns clockwise
    on the lower contact (sticking) and leaves the upper one (separating)."""
    ls = square(model)
    beta = math.atan(0.26)
    vp = twist_of(beta)
    res = stable_pushing(ls, flat(0.01), NORMALS, 0.3, vp)
    assert not res.stable
    assert res.modes == (ContactMode.STICKING, ContactMode.SEPARATING)
    assert res.twist[2] < 0
    check_consistent(ls, flat(0.01), NORMALS, 0.3, vp, res)
    # the mirror image pivots on the upper contact and turns the other way
    mirrored = stable_pushing(ls, flat(0.01), NORMALS, 0.3, vp * [1, -1, 1])
    assert mirrored.modes == (ContactMode.SEPARATING, ContactMode.STICKING)
    assert mirrored.twist == pytest.approx(res.twist * [1, -1, -1], rel=1e-6, abs=1e-12)


@pytest.mark.parametrize("vp", [[-0.05, 0.0, 0.0], [0.0, 0.05, 0.0], [-0.01, -0.05, 0.0]])
def test_pusher_moving_away_separates(vp):
    res = stable_pushing(square("ellipsoid"), flat(0.02), NORMALS, 0.3, vp)
    assert not res.stable and res.mode == "separating"
    assert res.twist.tolist() == [0.0, 0.0, 0.0] and not res.forces.any()


@settings(max_examples=30, deadline=None)
@given(
    st.floats(0.003, 0.044),
    st.floats(0.05, 1.5),
    st.floats(-1.5, 1.5),
    st.sampled_from(MODELS),
)
def test_stability_verdict_matches_the_formula(d, mu, beta, model):
    """Random flat pushers and translation directions: stable iff |tan β| <= min(μ, d/l)
    (away from the boundary); every verdict comes with a consistent contact-mode solution."""
    bound = min(mu, d / L)
    assume(abs(abs(math.tan(beta)) - bound) > 1e-6)  # the boundary is tested above
    ls = square(model)
    vp = twist_of(beta)
    res = stable_pushing(ls, flat(d), NORMALS, mu, vp, with_cone=False)
    assert res.stable == (abs(math.tan(beta)) < bound)
    assert res.status is SolveStatus.SOLVED, res.message
    check_consistent(ls, flat(d), NORMALS, mu, vp, res)
    if res.stable:
        assert res.twist == pytest.approx(vp, abs=1e-15)


# Moved from test_edge_cases.py (edge cases found in review).
REVIEW_SQUARE = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)


def test_corner_pusher_receding_from_one_edge_can_still_push_stably():
    """Stable pushing is W(v_p) in the composite cone (Lynch & Mason 1996), whatever the
    pusher's normal speed at each contact: a V pusher on two edges of a square moving slightly
    away from the bottom edge holds it by friction. Checked by an independent NNLS."""
    from scipy.optimize import nnls

    pts, nrm, mu = [[-0.045, 0.0326], [-0.0188, -0.045]], [[1.0, 0.0], [0.0, 1.0]], 1.3
    vp = np.array([0.9911, -0.1331, 0.0])
    gens = composite_wrench_cone(REVIEW_SQUARE, pts, nrm, mu)
    weights, residual = nnls(gens.T, limit_surface_wrench(REVIEW_SQUARE, vp))
    assert residual < 1e-12 and weights[2:].sum() > 0  # the bottom contact carries load
    res = stable_pushing(REVIEW_SQUARE, pts, nrm, mu, vp)
    assert res.stable and res.mode == "sticking"
    balance = res.forces.sum(axis=0) - limit_surface_wrench(REVIEW_SQUARE, vp)[:2]
    assert np.abs(balance).max() < 1e-9


def test_stable_interval_around_the_back_of_the_slider_is_one_interval():
    """A flat pusher on the +x face pushing towards -x: |β - π| <= atan(min(μ, d/l)) with
    d/l = 0.02/0.045 > μ = 0.3, one interval across ±π, and the CLI's cone edges match."""
    pts, nrm = [[0.045, -0.02], [0.045, 0.02]], [[-1.0, 0.0], [-1.0, 0.0]]
    [(lo, hi)] = stable_translation_range(REVIEW_SQUARE, pts, nrm, 0.3).intervals
    assert lo == pytest.approx(math.pi - math.atan(0.3), abs=2e-7)
    assert hi == pytest.approx(math.pi + math.atan(0.3), abs=2e-7)
