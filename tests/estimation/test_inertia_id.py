"""Inertia identification on torques from our arm's Lagrangian dynamics (dynamics.arm:
M q̈ + C q̇ + g, Lynch & Park §8.1), with 1 % torque noise.

The regressor (Newton–Euler, Atkeson, An & Hollerbach 1986) must reproduce those torques to
rounding; the base parameters of a planar 2R arm are I₁ + l₁² m₂, h₁ₓ + l₁ m₂, h₁ᵧ, I₂, h₂ₓ,
h₂ᵧ (Gautier & Khalil 1990); the consistent estimate keeps every pseudo-inertia ⪰ 0
(Wensing, Kim & Slotine 2017) where plain least squares does not.
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.errors import InputError
from contactmech.estimation import EstimateStatus, identify_inertia
from contactmech.estimation.inertia_id import arm_parameters, inertia_regressor

GRAVITY = (0.0, -9.81)
ARM = PlanarArm("two", links=(Link(0.5, 2.0), Link(0.4, 1.0)))


def _log(arm: PlanarArm, seed: int, samples: int = 300) -> dict[str, np.ndarray]:
    """A sum-of-sines excitation (3 frequencies per joint) and 1 % torque noise."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 4.0, samples)[:, None]
    w = np.array([1.1, 1.9, 3.1])
    amp, phase = rng.normal(size=(2, 3)), rng.uniform(0, 2 * np.pi, (2, 3))
    q = np.stack([np.sum(amp[j] * np.sin(w * t + phase[j]), 1) for j in range(2)], 1)
    qd = np.stack([np.sum(amp[j] * w * np.cos(w * t + phase[j]), 1) for j in range(2)], 1)
    qdd = np.stack([np.sum(-amp[j] * w**2 * np.sin(w * t + phase[j]), 1) for j in range(2)], 1)
    tau = np.array([
        arm.mass_matrix(a) @ c + arm.coriolis(a, b) + arm.gravity_torques(a, GRAVITY)
        for a, b, c in zip(q, qd, qdd, strict=True)
    ])  # fmt: skip
    noisy = tau + 0.01 * np.sqrt(np.mean(tau**2, axis=0)) * rng.normal(size=tau.shape)
    return {"t": t[:, 0], "q": q, "qd": qd, "qdd": qdd, "tau": noisy, "clean": tau}


def test_regressor_reproduces_the_lagrangian_torques() -> None:
    log = _log(ARM, 0, 50)
    y = inertia_regressor(ARM, log["q"], log["qd"], log["qdd"], GRAVITY)
    assert np.abs(y @ arm_parameters(ARM).ravel() - log["clean"]).max() < 1e-12


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_two_link_arm_base_parameters_within_2_percent_and_consistent(seed: int) -> None:
    log = _log(ARM, seed)
    est = identify_inertia(ARM, log, gravity=GRAVITY, prior=1.3 * arm_parameters(ARM))
    assert est.success and est.min_eigenvalue >= -1e-9
    assert est.base_names == ("I_0", "hx_0", "hy_0", "I_1", "hx_1", "hy_1")
    l1, (m, hx, _, inertia) = ARM.links[0].length, arm_parameters(ARM).T
    truth = np.array([inertia[0] + l1**2 * m[1], hx[0] + l1 * m[1], 0.0, inertia[1], hx[1], 0.0])
    assert np.allclose(est.base_map @ arm_parameters(ARM).ravel(), truth)
    scale = np.array([truth[0], truth[1], truth[1], truth[3], truth[4], truth[4]])
    assert np.all(np.abs(est.base_parameters - truth) <= 0.02 * scale)
    assert np.all(np.abs(est.least_squares - truth) <= 4 * est.std_error)
    assert np.all(est.masses > 0) and np.all(est.inertias >= -1e-9)


def test_consistent_where_plain_least_squares_is_not() -> None:
    """A light first link and a point-like second: the truth sits on the consistency boundary
    (I₂ ≈ h₂²/m₂), so noise carries least squares outside it (seeds 0, 1, 3 of 4)."""
    arm = PlanarArm(
        "light", links=(Link(0.5, 0.05, width=0.01, inertia=1e-6), Link(0.4, 1.0, width=0.01,
        inertia=1e-6))
    )  # fmt: skip
    outside = 0
    for seed in range(4):
        est = identify_inertia(arm, _log(arm, seed, 100), gravity=GRAVITY)
        assert est.success and est.min_eigenvalue >= -1e-9
        assert np.all(est.inertias >= -1e-9)
        outside += not est.least_squares_consistent
    assert outside >= 2


def test_differentiated_log_and_bad_input() -> None:
    log = _log(ARM, 4)
    est = identify_inertia(ARM, {"t": log["t"], "q": log["q"], "tau": log["tau"]})
    assert est.success  # q̇, q̈ by differences: biased at the ends, still within tolerance
    few = identify_inertia(ARM, {k: v[:2] for k, v in log.items()})
    assert few.status is EstimateStatus.DEGENERATE
    with pytest.raises(InputError, match="tau"):
        identify_inertia(ARM, {"q": log["q"]})
    with pytest.raises(InputError, match="qd"):
        identify_inertia(ARM, {"q": log["q"], "tau": log["tau"]})
