"""Kalman, extended, unscented and particle filters against closed forms: the discrete
algebraic Riccati equation (scipy.linalg.solve_discrete_are), the χ² NEES bounds of
Bar-Shalom et al. (2001) §5.4.2 (scipy.stats), and the Kalman filter as the exact posterior
of a linear-Gaussian model."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import solve_discrete_are

from contactmech.errors import InputError
from contactmech.estimation import (
    ExtendedKalmanFilter,
    Gaussian,
    KalmanFilter,
    ParticleFilter,
    UnscentedKalmanFilter,
    chi2_bounds,
    effective_sample_size,
    nees,
    run_filter,
    systematic_resample,
)

DT = 0.1
F_CV = np.array([[1.0, DT], [0.0, 1.0]])  # constant velocity
Q_CV = 0.5 * np.array([[DT**3 / 3, DT**2 / 2], [DT**2 / 2, DT]])
H_CV = np.array([[1.0, 0.0]])
R_CV = np.array([[0.04]])


def test_steady_state_covariance_is_the_dare_solution() -> None:
    kf = KalmanFilter(F_CV, Q_CV, H_CV, R_CV)
    g = Gaussian([0.0, 0.0], 10.0 * np.eye(2))
    for _ in range(400):
        g = kf.predict(kf.update(g, [0.0]))
    dare = solve_discrete_are(F_CV.T, H_CV.T, Q_CV, R_CV)  # the predicted covariance's fixpoint
    assert np.abs(g.cov - dare).max() <= 1e-9 * np.abs(dare).max()


# the NEES model: fast, fully observed dynamics, so successive errors decorrelate quickly
F_FAST = np.array([[0.5, 0.2], [-0.1, 0.4]])
Q_FAST = np.array([[0.2, 0.05], [0.05, 0.1]])
H_FAST = np.array([[1.0, 0.0], [0.5, 1.0]])
R_FAST = np.diag([0.3, 0.2])


def _simulate(
    rng: np.random.Generator, steps: int, f: np.ndarray = F_CV, q: np.ndarray = Q_CV,
    h: np.ndarray = H_CV, r: np.ndarray = R_CV,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """True states ``(steps, 2)`` from the prior N((0, 1), I) and noisy measurements."""
    x = np.zeros((steps, 2))
    x[0] = rng.multivariate_normal([0.0, 1.0], np.eye(2))
    w = rng.multivariate_normal(np.zeros(2), q, size=steps)
    for k in range(1, steps):
        x[k] = f @ x[k - 1] + w[k]
    z = x @ h.T + rng.multivariate_normal(np.zeros(h.shape[0]), r, size=steps)
    return x, z


def _mean_nees(q_scale: float, runs: int, steps: int = 30) -> np.ndarray:
    rng = np.random.default_rng(11)
    kf = KalmanFilter(F_FAST, q_scale * Q_FAST, H_FAST, R_FAST)
    total = np.zeros(steps)
    for _ in range(runs):
        x, z = _simulate(rng, steps, F_FAST, Q_FAST, H_FAST, R_FAST)
        run = run_filter(kf, Gaussian([0.0, 1.0], np.eye(2)), z)
        assert run.success
        total += nees(run.means - x, run.covariances)
    return total / runs


def test_nees_inside_its_95_percent_chi2_bounds_over_100_runs() -> None:
    lo, hi = chi2_bounds(2, runs=100)
    mean_nees = _mean_nees(1.0, runs=100)
    inside = np.mean((mean_nees >= lo) & (mean_nees <= hi))
    assert inside >= 0.9, inside  # 95 % expected
    lo20, hi20 = chi2_bounds(2, runs=20)
    tuned_wrong = _mean_nees(0.2, runs=20)  # an overconfident filter leaves the bounds
    assert np.mean((tuned_wrong >= lo20) & (tuned_wrong <= hi20)) < 0.5


def test_extended_and_unscented_are_the_kalman_filter_on_a_linear_model() -> None:
    rng = np.random.default_rng(12)
    _, z = _simulate(rng, 30)
    prior = Gaussian([0.0, 1.0], np.eye(2))
    kf = run_filter(KalmanFilter(F_CV, Q_CV, H_CV, R_CV), prior, z)
    ekf = ExtendedKalmanFilter(lambda x, u: F_CV @ x, lambda x: H_CV @ x, Q_CV, R_CV)
    ukf = UnscentedKalmanFilter(lambda x, u: F_CV @ x, lambda x: H_CV @ x, Q_CV, R_CV)
    for other in (run_filter(ekf, prior, z), run_filter(ukf, prior, z)):
        assert np.abs(other.means - kf.means).max() < 1e-8
        assert np.abs(other.covariances - kf.covariances).max() < 1e-10


def test_unscented_transform_beats_linearisation_on_polar_to_cartesian() -> None:
    """Julier & Uhlmann (1997)'s example: range 1, bearing σ = 0.5 rad; the true mean of
    x = r cos θ is E[cos θ] = exp(-σ²/2) (closed form), linearisation says 1."""
    sigma = 0.5
    belief = Gaussian([1.0, 0.0], np.diag([1e-6, sigma**2]))
    ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x, np.zeros((2, 2)), np.eye(2))
    from contactmech.estimation import unscented_transform

    g = unscented_transform(lambda p: p[0] * np.array([np.cos(p[1]), np.sin(p[1])]), belief, ukf)
    truth = np.exp(-(sigma**2) / 2)
    assert abs(g.mean[0] - truth) < 0.2 * abs(1.0 - truth)


def test_particle_filter_matches_the_kalman_mean_within_005_sigma() -> None:
    """A scalar random walk (q = 0.1, r = 0.5): 20 000 particles, 25 steps."""
    q, r = 0.1, 0.5
    rng = np.random.default_rng(13)
    x = np.cumsum(rng.normal(0, np.sqrt(q), 25))
    z = (x + rng.normal(0, np.sqrt(r), 25))[:, None]
    kf = run_filter(KalmanFilter([[1.0]], [[q]], [[1.0]], [[r]]), Gaussian([0.0], [[1.0]]), z)
    pf = ParticleFilter(
        lambda p, u, g: p + g.normal(0, np.sqrt(q), p.shape),
        lambda p, zz: -0.5 * (p[:, 0] - zz[0]) ** 2 / r,
        seed=3,
    )
    start = pf.initial(np.random.default_rng(4).normal(0, 1, (20_000, 1)))
    run = run_filter(pf, start, z)
    sigma = np.sqrt(kf.covariances[:, 0, 0])
    assert np.max(np.abs(run.means[:, 0] - kf.means[:, 0]) / sigma) < 0.05
    assert run.belief.resampled > 0 and run.belief.ess > 0.1 * 20_000


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30), st.integers(0, 2**32 - 1))
def test_systematic_resampling_copies_floor_or_ceil(raw: list[float], seed: int) -> None:
    w = np.asarray(raw) + 1e-3
    w /= w.sum()
    counts = np.bincount(systematic_resample(w, np.random.default_rng(seed)), minlength=w.size)
    n = w.size
    assert counts.sum() == n
    assert np.all(counts >= np.floor(n * w) - 1e-9) and np.all(counts <= np.ceil(n * w) + 1e-9)
    assert 1.0 <= effective_sample_size(w) <= n + 1e-9


def test_dropouts_predict_only_and_bad_input() -> None:
    kf = KalmanFilter(F_CV, Q_CV, H_CV, R_CV)
    run = run_filter(kf, Gaussian([0.0, 1.0], np.eye(2)), [[0.0], [np.nan], [np.nan], [0.3]])
    assert run.updates == 2
    assert run.covariances[2, 0, 0] > run.covariances[1, 0, 0]  # grows while blind
    with pytest.raises(InputError, match="Q"):
        KalmanFilter(F_CV, -np.eye(2), H_CV, R_CV)
    with pytest.raises(InputError, match="measurements"):
        run_filter(kf, Gaussian([0.0, 1.0], np.eye(2)), [[np.inf]])
    with pytest.raises(InputError, match="cov"):
        Gaussian([0.0], [[np.nan]])
