"""Limit-surface identification against our exact limit surface (pushes with known truth).

Sources: a uniform square of side a has c = E|x| = a (√2 + ln(1 + √2)) / 6 = 0.3826 a
(Lynch, Salisbury & Mason 1992; the notes §2.3.2); an ellipsoid's wrenches are fitted exactly
by the degree-2 model; the quartic is convex by construction (SOS-convexity, Ahmadi & Parrilo
2013) and should beat the ellipsoid on held-out twist directions (Zhou et al. 2018, Table I).
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import EstimateStatus, identify_limit_surface
from contactmech.estimation.limit_surface_id import _exponents, _gradients
from contactmech.pushing.limit_surface import limit_surface, limit_surface_wrench
from contactmech.pushing.motion_cone import push_twist
from contactmech.pushing.support import box_support

SIDE, MU, FN = 0.1, 0.4, 5.0
SQUARE_C = (np.sqrt(2.0) + np.log(1.0 + np.sqrt(2.0))) / 6.0  # 0.38260 (c / a)


def _pushes(model: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray, float]:
    ls = limit_surface(box_support(SIDE, SIDE), MU, FN, model)
    u = np.random.default_rng(seed).normal(size=(n, 3))
    v = u / np.linalg.norm(u, axis=1, keepdims=True) * np.array([1.0, 1.0, 1.0 / ls.c])
    return np.array([limit_surface_wrench(ls, x) for x in v]), v, ls.c


def _mean_angle(pred: np.ndarray, true: np.ndarray, c: float) -> float:
    a, b = pred * [1, 1, c], true * [1, 1, c]
    cos = np.sum(a * b, 1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    return float(np.mean(np.arccos(np.clip(cos, -1.0, 1.0))))


def test_square_poly4_tau_max_and_held_out_twists_beat_the_ellipsoid() -> None:
    w, v, c = _pushes("exact", 150, 0)
    w_test, v_test, _ = _pushes("exact", 80, 1)
    assert c / SIDE == pytest.approx(SQUARE_C, rel=1e-6)  # the truth itself
    poly = identify_limit_surface(w, v, model="poly4")
    ellipse = identify_limit_surface(w, v, model="ellipsoid")
    assert poly.success and ellipse.success
    assert poly.tau_max / (MU * FN * SIDE) == pytest.approx(0.3826, rel=0.01)
    assert poly.f_max == pytest.approx(MU * FN, rel=0.01)
    err_poly = _mean_angle(poly.twist(w_test), v_test, c)
    err_ellipse = _mean_angle(ellipse.twist(w_test), v_test, c)
    assert err_poly < 0.5 * err_ellipse, (err_poly, err_ellipse)
    assert np.max(np.abs(poly.gauge(w_test) - 1.0)) < 0.03
    assert poly.residual < ellipse.residual


def test_poly4_stays_convex_on_noisy_pushes() -> None:
    """5 % wrench noise: the quartic's Hessian is still positive semidefinite everywhere."""
    w, v, _ = _pushes("exact", 60, 2)
    rng = np.random.default_rng(3)
    fit = identify_limit_surface(w * (1 + 0.05 * rng.normal(size=w.shape)), v, model="poly4")
    assert fit.success
    x = rng.normal(size=(400, 3))
    h = 1e-4
    cols = [(_gradients(x + h * e, _exponents(4)) - _gradients(x - h * e, _exponents(4)))
            @ fit.coefficients / (2 * h) for e in np.eye(3)]  # fmt: skip
    hess = np.stack(cols, axis=2)  # (400, 3, 3): central differences of the exact gradient
    assert np.linalg.eigvalsh(0.5 * (hess + hess.transpose(0, 2, 1))).min() > -1e-6


def test_ellipsoid_recovered_exactly_and_usable_in_push_twist() -> None:
    w, v, c = _pushes("ellipsoid", 20, 4)
    fit = identify_limit_surface(w, v, model="ellipsoid")
    assert fit.success and fit.residual < 1e-6
    assert fit.f_max == pytest.approx(MU * FN, rel=1e-6)
    assert fit.c == pytest.approx(c, rel=1e-6)
    truth = limit_surface(box_support(SIDE, SIDE), MU, FN)
    ident = fit.as_limit_surface(normal_force=FN)
    assert ident.tau_max == pytest.approx(truth.tau_max, rel=1e-6)
    a = push_twist(truth, [-0.05, 0.02], [1.0, 0.0], 0.3, [0.05, 0.01])
    b = push_twist(ident, [-0.05, 0.02], [1.0, 0.0], 0.3, [0.05, 0.01])
    assert b.mode is a.mode and np.allclose(b.twist, a.twist, atol=1e-6)


def test_degenerate_and_bad_input() -> None:
    w, v, _ = _pushes("ellipsoid", 5, 5)
    few = identify_limit_surface(w, v, model="poly4")
    assert few.status is EstimateStatus.DEGENERATE and np.isnan(few.tau_max)
    with pytest.raises(InputError, match="model"):
        identify_limit_surface(w, v, model="cubic")
    with pytest.raises(InputError, match="twists"):
        identify_limit_surface(w, v[:3])
    with pytest.raises(InputError, match="limit surface"):
        few.as_limit_surface()
