"""The particle filter: weighted samples, systematic resampling, effective sample size.

Gordon, Salmond & Smith (1993), the bootstrap filter; Thrun, Burgard & Fox, *Probabilistic
Robotics*, Table 4.3 (low-variance = systematic resampling, Table 4.4). Predict moves every
particle through a sampled process model; update multiplies the weights by the likelihood
``p(z | x)`` (in logs, normalised by the log-sum-exp); when the effective sample size

    ESS = 1 / Σ w_i²      (Kong, Liu & Wong 1994)

drops below ``resample_below · N`` the particles are resampled systematically: one uniform
``u ~ U[0, 1/N)`` and the points ``u + k/N`` on the weights' cumulative sum, so particle ``i``
is copied ``⌊N w_i⌋`` or ``⌈N w_i⌉`` times (lower variance than multinomial resampling).

The filter owns its random stream, seeded at construction: the same seed gives the same run.

>>> pf = ParticleFilter(lambda x, u, rng: x + rng.normal(0, 0.1, x.shape),
...                     lambda x, z: -0.5 * ((x[:, 0] - z[0]) / 0.1) ** 2, seed=0)
>>> belief = pf.initial(np.zeros((1000, 1)))
>>> belief = pf.update(pf.predict(belief), np.array([0.1]))
>>> round(float(pf.moments(belief)[0][0]), 2), belief.ess > 0
(0.05, True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.filtering import FilterMethod
from contactmech.validation import finite_array, finite_float

__all__ = [
    "ParticleBelief",
    "ParticleFilter",
    "effective_sample_size",
    "systematic_resample",
]


def effective_sample_size(weights: np.ndarray) -> float:
    """``1 / Σ w_i²`` of normalised ``weights`` ``(N,)`` (N for equal weights, 1 for one).

    >>> effective_sample_size(np.full(4, 0.25)), effective_sample_size(np.array([1.0, 0, 0]))
    (4.0, 1.0)
    """
    w = np.asarray(weights, dtype=float)
    return float(1.0 / np.sum(w * w))


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Indices ``(N,)`` of systematic resampling of normalised ``weights`` ``(N,)``.

    >>> systematic_resample(np.array([0.5, 0.25, 0.25]), np.random.default_rng(0)).tolist()
    [0, 1, 2]
    """
    w = np.asarray(weights, dtype=float)
    n = w.shape[0]
    positions = (rng.uniform() + np.arange(n)) / n
    cumulative = np.cumsum(w)
    cumulative[-1] = 1.0
    return np.asarray(np.searchsorted(cumulative, positions, side="right"))


@dataclass(frozen=True, eq=False)
class ParticleBelief:
    """Particles ``(N, n)`` with normalised ``weights`` ``(N,)``; ``resampled``: how many
    times the run so far resampled."""

    particles: np.ndarray
    weights: np.ndarray
    resampled: int = 0

    @property
    def ess(self) -> float:
        """The effective sample size."""
        return effective_sample_size(self.weights)


Transition = Callable[[np.ndarray, np.ndarray | None, np.random.Generator], np.ndarray]
LogLikelihood = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(eq=False)
class ParticleFilter:
    """A bootstrap particle filter.

    ``transition(particles (N, n), u, rng) -> (N, n)`` samples the process;
    ``log_likelihood(particles, z) -> (N,)`` is ``log p(z | x)`` up to a constant (``-inf``
    allowed); ``resample_below`` the ESS fraction that triggers resampling; ``seed`` the
    random stream's seed. A measurement no particle explains (every weight zero) keeps the
    previous weights (the update is skipped: ``starved`` counts such updates).
    """

    transition: Transition
    log_likelihood: LogLikelihood
    resample_below: float = 0.5
    seed: int | None = 0
    method: FilterMethod = field(default=FilterMethod.PARTICLE, init=False)
    starved: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        self.resample_below = finite_float(self.resample_below, "resample_below", low=0, high=1)
        self.rng = np.random.default_rng(self.seed)

    def initial(self, particles: np.ndarray) -> ParticleBelief:
        """Equally weighted particles ``(N, n)``."""
        p = finite_array(particles, "particles", shape=(None, None))
        if p.shape[0] < 1:
            raise InputError("particles", particles, "need at least one particle")
        return ParticleBelief(p, np.full(p.shape[0], 1.0 / p.shape[0]))

    def predict(self, belief: ParticleBelief, u: np.ndarray | None = None) -> ParticleBelief:
        """Every particle through the sampled process model."""
        moved = np.asarray(self.transition(belief.particles, u, self.rng), dtype=float)
        return ParticleBelief(moved, belief.weights, belief.resampled)

    def update(self, belief: ParticleBelief, z: np.ndarray) -> ParticleBelief:
        """Weights times the likelihood, then systematic resampling when the ESS is low."""
        logw = np.log(np.maximum(belief.weights, 1e-300)) + np.asarray(
            self.log_likelihood(belief.particles, np.asarray(z, dtype=float)), dtype=float
        )
        top = float(np.max(logw))
        if not np.isfinite(top):
            self.starved += 1
            return belief
        w = np.exp(logw - top)
        w /= w.sum()
        out = ParticleBelief(belief.particles, w, belief.resampled)
        return self.resample(out) if out.ess < self.resample_below * w.shape[0] else out

    def resample(self, belief: ParticleBelief) -> ParticleBelief:
        """Systematic resampling to equal weights."""
        idx = systematic_resample(belief.weights, self.rng)
        n = idx.shape[0]
        return ParticleBelief(belief.particles[idx], np.full(n, 1.0 / n), belief.resampled + 1)

    def moments(self, belief: ParticleBelief) -> tuple[np.ndarray, np.ndarray]:
        """Weighted mean ``(n,)`` and covariance ``(n, n)``."""
        w, p = belief.weights, belief.particles
        mean = w @ p
        d = p - mean
        return mean, (w[:, None] * d).T @ d
