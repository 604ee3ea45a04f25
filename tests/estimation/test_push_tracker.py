"""The pushing tracker on pushes of our pusher-slider model (Hogan & Rodriguez 2016) with
known truth: 3 % actuation noise, vision at 33 Hz with σ = 2 mm / 2° and a 1 s dropout, and
the pusher's force with 2 % noise. Checks from the estimation literature (Bar-Shalom, Li &
Kirubarajan §5.4: a consistent filter's normalised innovation is about 1 per component)."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import Gaussian
from contactmech.estimation.consistency import chi2_bounds, nees
from contactmech.estimation.push_tracker import _forces, pusher_force, track_push
from contactmech.pushing.limit_surface import limit_surface, limit_surface_wrench
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.pushing.support import box_support

BOX = box_support(0.09, 0.09)
MODEL = pusher_slider(limit_surface(BOX, 0.35, 10.33), BOX, "left", 0.3)
DT, STEPS = 0.01, 400
SIGMA = np.array([0.002, 0.002, np.radians(2.0)])


def _push(seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.arange(STEPS + 1) * DT
    u = np.column_stack([np.full(STEPS, 0.05), 0.02 * np.sin(1.5 * t[:-1])])
    x = np.zeros((STEPS + 1, 4))
    x[0, 3] = 0.01
    for k in range(STEPS):
        ua = u[k] * (1 + 0.03 * rng.normal(size=2))
        x[k + 1] = x[k] + DT * MODEL.dynamics(x[k], ua, MODEL.mode_of(x[k], ua))
    forces = np.array([pusher_force(MODEL, x[k], u[k]) for k in range(STEPS)])
    forces += 0.02 * MODEL.ls.f_max * rng.normal(size=forces.shape)
    vision = x[:, :3] + SIGMA * rng.normal(size=(STEPS + 1, 3))
    vision[np.arange(STEPS + 1) % 3 != 0] = np.nan
    dropout = (t >= 2.0) & (t < 3.0)
    vision[dropout] = np.nan
    return {"t": t, "u": u, "x": x, "forces": forces, "vision": vision, "dropout": dropout}


def _track(push: dict[str, np.ndarray], with_force: bool = True):
    init = Gaussian(np.r_[push["vision"][0], 0.0], np.diag(np.r_[SIGMA**2, 0.02**2]))
    return track_push(
        MODEL, push["u"], DT, push["vision"], push["forces"] if with_force else None,
        initial=init, vision_sigma=SIGMA, force_sigma=0.02 * MODEL.ls.f_max,
    )  # fmt: skip


def test_tracker_halves_the_raw_vision_error_and_survives_a_dropout() -> None:
    push = _push(0)
    track = _track(push)
    assert track.success and 0.5 < track.residual < 2.0  # consistent innovations
    x, seen = push["x"], np.all(np.isfinite(push["vision"]), axis=1)
    raw = np.sqrt(np.mean(np.sum((push["vision"][seen, :2] - x[seen, :2]) ** 2, axis=1)))
    err = np.linalg.norm(track.means[:, :2] - x[:, :2], axis=1)
    assert np.sqrt(np.mean(err**2)) <= 0.5 * raw
    back = int(np.flatnonzero(push["dropout"])[-1]) + 1  # the first frame after the dropout
    assert err[back - 1] < 0.005 and err[push["dropout"]].max() < 0.005
    # the force sensor is what keeps the contact offset p_y observable
    blind = _track(push, with_force=False)
    py_err = np.sqrt(np.mean((track.means[:, 3] - x[:, 3]) ** 2))
    assert py_err < 0.5 * np.sqrt(np.mean((blind.means[:, 3] - x[:, 3]) ** 2))


def test_pusher_force_is_the_limit_surface_wrench() -> None:
    """Batched force = the pushing package's ellipsoid W(V) rotated to the world."""
    state, u = np.array([0.1, -0.2, 0.7, 0.015]), np.array([0.05, 0.03])
    twist = MODEL.body_twist(state, u, MODEL.mode_of(state, u))
    w = limit_surface_wrench(MODEL.ls, twist)[:2]
    rot = np.array([[np.cos(0.7), -np.sin(0.7)], [np.sin(0.7), np.cos(0.7)]])
    assert np.allclose(pusher_force(MODEL, state, u), rot @ w, atol=1e-12)
    batch = _forces(MODEL, np.tile(state, (3, 1)), u, MODEL.mode_of(state, u))
    assert np.allclose(batch, rot @ w, atol=1e-12)


def test_bad_logs() -> None:
    init = Gaussian(np.zeros(4), np.eye(4))
    with pytest.raises(InputError, match="vision"):
        track_push(MODEL, np.zeros((3, 2)), DT, np.zeros((3, 3)), initial=init)
    with pytest.raises(InputError, match="forces"):
        track_push(MODEL, np.zeros((3, 2)), DT, np.zeros((4, 3)), np.full((3, 2), np.inf),
                   initial=init)  # fmt: skip


# Monte Carlo consistency: the truth follows the tracker's own process model (explicit Euler
# of the pusher-slider plus white noise Q = h diag(σ_q²)) and its sensor models (vision every
# other step, the pusher force at the state after each step), so a consistent filter's NEES
# averaged over R runs lies in chi2_{4R}(0.025, 0.975) / R (Bar-Shalom, Li & Kirubarajan
# §5.4.2; scipy.stats.chi2 through chi2_bounds). Short pushes keep 100 runs within seconds.
MC_DT, MC_STEPS = 0.05, 10
MC_PROCESS = np.array([0.004, 0.004, 0.04, 0.004])
MC_START = np.array([0.002, 0.002, 0.03, 0.005])
MC_FORCE = 0.1
MC_U = np.array([0.05, 0.01])


def _truths(runs: int, rng: np.random.Generator) -> np.ndarray:
    """``(runs, T, 4)`` true states, all runs stepped together (one batched model call per
    mode and step)."""
    x = np.zeros((runs, MC_STEPS + 1, 4))
    x[:, 0] = np.array([0.0, 0.0, 0.0, 0.01]) + MC_START * rng.normal(size=(runs, 4))
    u = np.tile(MC_U, (runs, 1))
    for k in range(MC_STEPS):
        modes = [MODEL.mode_of(state, MC_U) for state in x[:, k]]
        rate = np.zeros((runs, 4))
        for mode in set(modes):
            mine = np.array([m is mode for m in modes])
            rate[mine] = MODEL.dynamics(x[mine, k], u[mine], mode)
        noise = np.sqrt(MC_DT) * MC_PROCESS * rng.normal(size=(runs, 4))
        x[:, k + 1] = x[:, k] + MC_DT * rate + noise
    return x


def _mean_push_nees(runs: int, process_scale: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    u = np.tile(MC_U, (MC_STEPS, 1))
    mean = np.array([0.0, 0.0, 0.0, 0.01])
    total = np.zeros(MC_STEPS + 1)
    for x in _truths(runs, rng):
        forces = np.array([pusher_force(MODEL, x[k + 1], u[k]) for k in range(MC_STEPS)])
        forces += MC_FORCE * rng.normal(size=forces.shape)
        vision = x[:, :3] + SIGMA * rng.normal(size=(MC_STEPS + 1, 3))
        vision[1::2] = np.nan
        track = track_push(
            MODEL, u, MC_DT, vision, forces, initial=Gaussian(mean, np.diag(MC_START**2)),
            vision_sigma=SIGMA, force_sigma=MC_FORCE, process_sigma=process_scale * MC_PROCESS,
        )  # fmt: skip
        assert track.success
        error = track.means - x
        error[:, 2] = (error[:, 2] + np.pi) % (2 * np.pi) - np.pi
        total += nees(error, track.covariances)
    return total / runs


def test_push_tracker_nees_inside_its_95_percent_chi2_bounds_over_100_runs() -> None:
    lo, hi = chi2_bounds(4, runs=100)  # [3.46, 4.57]
    mean = _mean_push_nees(100, 1.0, seed=5)
    outside = int(np.count_nonzero((mean < lo) | (mean > hi)))
    # 95 % of the 11 samples expected inside: at most 2 out (binomial, p = 0.98 if consistent)
    assert outside <= 2, mean.round(2)
    # a filter that trusts its model far too much (σ_q / 5) leaves the bounds upward
    _, hi10 = chi2_bounds(4, runs=10)
    overconfident = _mean_push_nees(10, 0.2, seed=6)
    assert overconfident[MC_STEPS // 2 :].mean() > hi10, overconfident.round(2)
