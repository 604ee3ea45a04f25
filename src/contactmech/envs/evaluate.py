"""Policies on environments: run seeded episodes and count successes.

A policy is a callable ``policy(observation) -> action`` with an optional
``reset(observation)`` called with each episode's first observation (the experts of
:mod:`contactmech.envs` plan there). :func:`evaluate` runs ``episodes`` episodes, episode
``i`` reset with seed ``seed + i``, and returns an :class:`Evaluation`; success is the
environment's ``info["is_success"]`` at the episode's end (Gymnasium's and
stable-baselines3's convention).

>>> import gymnasium as gym
>>> import contactmech.envs
>>> env = gym.make("contactmech/PushToPose-v0")
>>> ev = evaluate(env, RandomPolicy(env.action_space, seed=0), episodes=2, seed=0)
>>> ev.status.value, ev.episodes, ev.success_rate
('completed', 2, 0.0)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum
from contactmech.validation import positive_int

__all__ = ["Evaluation", "EvaluationStatus", "RandomPolicy", "evaluate", "rollout"]


class EvaluationStatus(Status):
    """How an evaluation ended (every episode ran: the policy's failures are in the rates).

    ``COMPLETED`` (shared, success): every episode ran to its end.
    """

    COMPLETED = "completed"


class EvaluationMethod(TextEnum):
    """Seeded episodes."""

    SEEDED_EPISODES = "seeded_episodes"


@dataclass(frozen=True, kw_only=True)
class Evaluation(SolverResult):
    """``successes`` ``(E,)`` bool, ``returns`` ``(E,)``, ``lengths`` ``(E,)`` steps;
    ``success_rate``; ``iterations`` is the steps summed."""

    successes: np.ndarray
    returns: np.ndarray
    lengths: np.ndarray
    status: EvaluationStatus
    message: str
    iterations: int
    method: EvaluationMethod = EvaluationMethod.SEEDED_EPISODES
    residual: float = NOT_APPLICABLE  # nothing to re-check
    tolerance: float = NOT_APPLICABLE  # the environment's own tolerance decides success

    @property
    def episodes(self) -> int:
        """Number of episodes."""
        return len(self.successes)

    @property
    def success_rate(self) -> float:
        """Fraction of successful episodes."""
        return float(np.mean(self.successes)) if len(self.successes) else 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON summary."""
        return {
            "episodes": self.episodes,
            "success_rate": self.success_rate,
            "mean_return": float(np.mean(self.returns)) if self.episodes else 0.0,
            "mean_length": float(np.mean(self.lengths)) if self.episodes else 0.0,
        }


class RandomPolicy:
    """Uniform random actions from ``space`` (seeded): the baseline of the benchmarks."""

    def __init__(self, space: Any, seed: int = 0) -> None:
        self.space = space
        self.space.seed(seed)

    def __call__(self, observation: Any) -> Any:
        """A sample of the action space."""
        return self.space.sample()


def rollout(
    env: Any, policy: Callable[[Any], Any], seed: int
) -> tuple[list[Any], list[Any], float, bool]:
    """One episode: ``(observations, actions, return, success)`` (observations before each
    action)."""
    obs, info = env.reset(seed=seed)
    reset = getattr(policy, "reset", None)
    if reset is not None:
        reset(obs)
    observations, actions, total = [], [], 0.0
    success = bool(info.get("is_success", False))
    done = False
    while not done:
        action = policy(obs)
        observations.append(obs)
        actions.append(action)
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        done = terminated or truncated
        success = bool(info.get("is_success", False))
    return observations, actions, total, success


def evaluate(
    env: Any,
    policy: Callable[[Any], Any],
    episodes: int,
    seed: int = 0,
    on_episode: Callable[[int], None] | None = None,
) -> Evaluation:
    """Run ``episodes`` seeded episodes of ``policy`` on ``env`` (module docstring)."""
    episodes = positive_int(episodes, "episodes")
    successes, returns, lengths = [], [], []
    for i in range(episodes):
        observations, _, total, success = rollout(env, policy, seed + i)
        successes.append(success)
        returns.append(total)
        lengths.append(len(observations))
        if on_episode is not None:
            on_episode(i)
    s = np.array(successes, dtype=bool)
    return Evaluation(
        successes=s,
        returns=np.array(returns),
        lengths=np.array(lengths, dtype=int),
        status=EvaluationStatus.COMPLETED,
        message=f"{int(s.sum())} of {episodes} episodes succeeded",
        iterations=int(sum(lengths)),
    )
