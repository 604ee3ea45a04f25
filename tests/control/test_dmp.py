"""Discrete DMPs against closed forms (Ijspeert et al., Neural Computation 25(2), 2013).

- zero weights: the transformation system is a critically damped spring (β_z = α_z / 4),
  ``y(t) = g + (y0 − g)(1 + ω t) e^{−ω t}``, ``ω = √(α_z β_z) / τ`` (the textbook solution of
  ``ÿ + 2 ω ẏ + ω² (y − g) = 0`` from rest);
- ``τ`` rescales time exactly (the equations depend on ``t / τ`` only);
- a new start and goal map the path by the affine map ``y0' + (y − y0)(g' − y0')/(g − y0)``
  (the system is linear in ``(y, z, g, y0)`` with ``f ∝ g − y0``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.control import DMP
from contactmech.errors import InputError

T = np.linspace(0.0, 1.0, 501)


def _demo() -> np.ndarray:
    """A 2-D demonstration from (0, 1) to (1, -0.5), at rest at both ends, ``(501, 2)``:
    a minimum-jerk profile plus a bump (a DMP starts from rest, so a demonstration that
    does not cannot be reproduced from its first sample)."""
    m, bump = _min_jerk(T), np.sin(np.pi * T) ** 2
    return np.column_stack([m + 0.3 * bump, 1.0 - 1.5 * m + 0.4 * bump * np.cos(np.pi * T)])


def _min_jerk(s: np.ndarray) -> np.ndarray:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


@pytest.fixture(scope="module")
def fitted() -> DMP:
    return DMP(2).imitate(T, _demo())


def test_defaults_and_basis() -> None:
    d = DMP(3)
    assert (d.n_dims, d.n_basis, d.alpha_z, d.beta_z) == (3, 30, 25.0, 6.25)
    assert d.alpha_x == pytest.approx(25.0 / 3.0)
    assert d.centres[0] == 1.0
    assert d.centres[-1] == pytest.approx(math.exp(-25.0 / 3.0))
    gaps = np.diff(d.centres)
    assert np.allclose(d.widths[:-1], 1.0 / gaps**2)
    assert not np.any(d.weights)


@pytest.mark.parametrize("tau", [1.0, 2.5])
def test_zero_weights_critically_damped(tau: float) -> None:
    """Closed form to 1e-8 of the amplitude (RK4, dt = 1e-3 τ: global error ~1e-10)."""
    y0, g = np.array([0.0, 2.0]), np.array([1.0, -1.0])
    times, y, v = DMP(2).rollout(y0, g, tau=tau, dt=tau * 1e-3)
    w = math.sqrt(25.0 * 6.25) / tau
    exact = g + (y0 - g) * ((1 + w * times) * np.exp(-w * times))[:, None]
    exact_v = (y0 - g) * (-(w**2) * times * np.exp(-w * times))[:, None]
    assert np.max(np.abs(y - exact)) < 1e-8
    assert np.max(np.abs(v - exact_v)) < 1e-6 * w
    assert times[-1] == pytest.approx(tau)


def test_tau_slows_motion_down(fitted: DMP) -> None:
    """τ is a duration: with τ = 2 the motion takes twice as long (pydmps: twice as fast)."""
    y0, g = _demo()[0], _demo()[-1]
    t1, y1, v1 = fitted.rollout(y0, g, tau=1.0, dt=1e-3)
    t2, y2, v2 = fitted.rollout(y0, g, tau=2.0, dt=2e-3)
    assert np.allclose(t2, 2 * t1)
    assert np.max(np.abs(y2 - y1)) < 1e-12
    assert np.max(np.abs(2 * v2 - v1)) < 1e-10


def test_new_start_and_goal_map_affinely(fitted: DMP) -> None:
    y0, g = _demo()[0], _demo()[-1]
    _, y, _ = fitted.rollout(y0, g)
    y0n, gn = np.array([-2.0, 0.5]), np.array([3.0, 4.0])
    _, yn, _ = fitted.rollout(y0n, gn)
    expected = y0n + (y - y0) * (gn - y0n) / (g - y0)
    assert np.max(np.abs(yn - expected)) < 1e-9


def test_goal_factor_present(fitted: DMP) -> None:
    """f carries (g − y0): doubling the distance to the goal doubles the forcing term
    (movement_primitives' DMP has no such factor)."""
    x = np.linspace(0.01, 1.0, 7)
    f1 = fitted.forcing(x, [0.0, 0.0], [1.0, 1.0])
    f2 = fitted.forcing(x, [0.0, 0.0], [2.0, -1.0])
    assert np.allclose(f2, f1 * np.array([2.0, -1.0]))


def test_reproduces_demonstration(fitted: DMP) -> None:
    times, y, _ = fitted.rollout(_demo()[0], _demo()[-1])
    err = max(np.max(np.abs(np.interp(T, times, y[:, d]) - _demo()[:, d])) for d in range(2))
    assert err < 1e-2


def test_cos_start_equals_end() -> None:
    """cos(2π t), t ∈ [0, 1], starts and ends at 1: the amplitude fallback, 30 basis
    functions reproduce it to 1e-2 (a reconstruction check)."""
    path = np.cos(2 * np.pi * T)
    dmp = DMP(1, n_basis=30).imitate(T, path)
    assert dmp.fallback.tolist() == [True]
    assert np.all(np.isfinite(dmp.weights))
    times, y, _ = dmp.rollout([1.0], [1.0])
    assert np.max(np.abs(np.interp(T, times, y[:, 0]) - path)) < 1e-2
    # a new start translates the shape (the scale is the demonstration's amplitude)
    _, y3, _ = dmp.rollout([3.0], [3.0])
    assert np.max(np.abs(y3 - (y + 2.0))) < 1e-9


def test_mixed_dimensions_fallback_only_where_needed() -> None:
    path = np.column_stack([np.sin(2 * np.pi * T), T**2])
    dmp = DMP(2).imitate(T, path)
    assert dmp.fallback.tolist() == [True, False]


def test_imitate_uses_demonstration_duration() -> None:
    """A 3 s demonstration is reproduced by a rollout with τ = 3."""
    t = 3.0 * T
    path = _min_jerk(T)[:, None]
    dmp = DMP(1).imitate(t, path)
    times, y, _ = dmp.rollout([0.0], [1.0], tau=3.0, dt=3e-3)
    assert np.max(np.abs(np.interp(t, times, y[:, 0]) - path[:, 0])) < 1e-2


def test_rollout_does_not_change_weights(fitted: DMP) -> None:
    w = fitted.weights
    fitted.rollout([0.0, 0.0], [1.0, 1.0])
    assert np.array_equal(w, fitted.weights)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: DMP(0), "n_dims"),
        (lambda: DMP(1, n_basis=1), "n_basis"),
        (lambda: DMP(1, alpha_z=-1.0), "alpha_z"),
        (lambda: DMP(1).imitate(T, np.zeros((500, 1))), "path"),
        (lambda: DMP(1).imitate(T[::-1], np.zeros((501, 1))), "times"),
        (lambda: DMP(1).imitate(T, np.full((501, 1), np.nan)), "path"),
        (lambda: DMP(1).rollout([0.0], [1.0], tau=0.0), "tau"),
        (lambda: DMP(1).rollout([0.0], [1.0], dt=-1.0), "dt"),
        (lambda: DMP(1).rollout([0.0], [1.0], dt=1e-9), "dt"),
        (lambda: DMP(1).rollout([0.0], [1.0], dt=0.1), "dt"),  # > 2 τ / α_z: RK4 unstable
        (lambda: DMP(1).rollout([0.0], [1.0], tau=1e-140), "dt"),
        (lambda: DMP(1).imitate([0.0, 1e-100, 1.0], [[0.0], [1e140], [0.0]]), "path"),
        (lambda: DMP(1).rollout([0.0, 1.0], [1.0]), "y0"),
        (lambda: DMP(1).rollout([0.0], [math.inf]), "goal"),
    ],
)
def test_bad_input(call, field: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError) as info:
        call()
    assert info.value.field == field


coords = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=30, deadline=None)
@given(coords, coords, coords, coords)
def test_property_affine_invariance(a: float, b: float, c: float, d: float) -> None:
    dmp = _FITTED
    y0, g = _demo()[0], _demo()[-1]
    _, y, _ = dmp.rollout(y0, g, dt=5e-3)
    y0n, gn = np.array([a, b]), np.array([c, d])
    _, yn, _ = dmp.rollout(y0n, gn, dt=5e-3)
    expected = y0n + (y - y0) * (gn - y0n) / (g - y0)
    assert np.max(np.abs(yn - expected)) < 1e-9 * (1.0 + np.max(np.abs(gn - y0n)))


@settings(max_examples=20, deadline=None)
@given(st.floats(0.1, 20.0))
def test_property_time_scaling(k: float) -> None:
    y0, g = _demo()[0], _demo()[-1]
    t1, y1, v1 = _FITTED.rollout(y0, g, tau=1.0, dt=5e-3)
    tk, yk, vk = _FITTED.rollout(y0, g, tau=k, dt=k * 5e-3)
    assert len(tk) == len(t1)
    assert np.max(np.abs(yk - y1)) < 1e-9
    assert np.max(np.abs(k * vk - v1)) < 1e-7


_FITTED = DMP(2).imitate(T, _demo())
