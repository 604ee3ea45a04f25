"""Learning on the environments: throughput, behaviour cloning and (optionally) PPO.

Speed (``workloads``, group ``rl``): single-process steps per second of
``contactmech/PushToPose-v0`` (the compiled pusher-slider step; the aim is 20,000 steps/s)
and of ``contactmech/ArmPush-v0`` (the Stewart–Trinkle step, 10 simulator steps per action),
each driven by random actions through ``env.step`` (Gymnasium's API, no wrappers).

Success (``fidelity``, group ``rl``), on the same seeded PushToPose episodes: the expert (the
family-of-modes MPC), behaviour cloning (a scikit-learn MLP regressing the expert's actions
on its observations from seeded expert rollouts, Pomerleau 1989's ALVINN idea; one thread),
a random policy, and PPO (Schulman et al. 2017) from stable-baselines3 with a fixed budget of
environment steps, whose learning curve (success rate of seeded evaluations against steps) is
written to ``benchmarks/rl_learning_curve.csv``. stable-baselines3 (and torch) is the
optional ``rl`` extra: without it the PPO column says "not installed" and the run goes on.
``--quick`` uses fewer episodes and a smaller budget.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.workload import FidelityCheck, Measurement, PeerMissing, Workload

__all__ = ["BehaviourCloning", "fidelity", "workloads"]

HERE = Path(__file__).resolve().parent
CURVE = HERE / "rl_learning_curve.csv"
PUSH = "contactmech/PushToPose-v0"
ARM = "contactmech/ArmPush-v0"


def _env(name: str, **kw: Any) -> Any:
    import gymnasium as gym

    import contactmech.envs  # noqa: F401 - registers the ids

    return gym.make(name, **kw).unwrapped  # no wrappers: the environment's own speed


def _throughput(name: str, steps: int):  # type: ignore[no-untyped-def]
    def measure() -> Measurement:
        env = _env(name)
        env.reset(seed=0)
        env.action_space.seed(0)
        actions = [env.action_space.sample() for _ in range(steps)]
        start = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return Measurement(steps / (time.perf_counter() - start))

    return measure


def workloads(quick: bool) -> list[Workload]:
    """Environment steps per second, single process."""
    return [
        Workload(
            group="rl",
            name="PushToPose-v0 env.step, random actions",
            unit="steps/s",
            ours=_throughput(PUSH, 5_000 if quick else 50_000),
            higher_is_better=True,
            note="single process; the aim is >= 20,000 steps/s",
        ),
        Workload(
            group="rl",
            name="ArmPush-v0 env.step (10 Stewart-Trinkle steps), random actions",
            unit="steps/s",
            ours=_throughput(ARM, 20 if quick else 200),
            higher_is_better=True,
            note="single process; each step is 10 simulator steps of 2 ms",
        ),
    ]


class BehaviourCloning:
    """An MLP policy fitted to expert ``(observation, action)`` pairs, actions clipped to
    ``space``."""

    def __init__(self, observations: np.ndarray, actions: np.ndarray, space: Any, seed: int):
        from sklearn.neural_network import MLPRegressor
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import StandardScaler
        from threadpoolctl import threadpool_limits

        self.low, self.high = space.low, space.high
        self.model = make_pipeline(
            StandardScaler(),
            MLPRegressor(
                hidden_layer_sizes=(64, 64), max_iter=400, random_state=seed, early_stopping=False
            ),
        )
        with threadpool_limits(1):
            self.model.fit(observations, actions)

    def __call__(self, observation: Any) -> np.ndarray:
        a = self.model.predict(np.asarray(observation, dtype=float)[None, :])[0]
        return np.clip(a, self.low, self.high)


def _rates(evaluation: Any) -> dict[str, float]:
    return {
        "success rate": evaluation.success_rate,
        "mean return": float(np.mean(evaluation.returns)),
    }


class _Study:
    """The shared runs of the fidelity checks (built once, on first use)."""

    def __init__(self, quick: bool) -> None:
        self.quick = quick
        self.demos = 10 if quick else 40
        self.episodes = 10 if quick else 100
        self.budget = 20_000 if quick else 200_000
        self._expert: Any = None

    def env(self) -> Any:
        import gymnasium as gym

        import contactmech.envs  # noqa: F401 - registers the ids

        return gym.make(PUSH)

    def expert(self) -> dict[str, float]:
        import contactmech.envs as envs

        env = self.env()
        return _rates(envs.evaluate(env, envs.PushToPoseExpert(env), self.episodes, seed=10_000))

    def cloning(self) -> dict[str, float]:
        import contactmech.envs as envs

        env = self.env()
        expert = envs.PushToPoseExpert(env)
        obs, acts = [], []
        for i in range(self.demos):
            o, a, _, _ = envs.rollout(env, expert, seed=i)
            obs += o
            acts += a
        policy = BehaviourCloning(np.array(obs), np.array(acts), env.action_space, seed=0)
        return _rates(envs.evaluate(env, policy, self.episodes, seed=10_000))

    def random(self) -> dict[str, float]:
        import contactmech.envs as envs

        env = self.env()
        return _rates(
            envs.evaluate(env, envs.RandomPolicy(env.action_space, 0), self.episodes, 10_000)
        )

    def ppo(self) -> dict[str, float]:
        try:
            from stable_baselines3 import PPO
        except ImportError as exc:
            raise PeerMissing(
                "stable-baselines3 is not installed (pip install 'contactmech[rl]')"
            ) from exc
        import contactmech.envs as envs

        env = self.env()
        model = PPO("MlpPolicy", env, seed=0, verbose=0)
        rows = ["steps,success_rate"]
        chunk = self.budget // 10

        def policy(o: Any) -> Any:
            return model.predict(o, deterministic=True)[0]

        for k in range(1, 11):
            model.learn(chunk, reset_num_timesteps=False)
            ev = envs.evaluate(env, policy, max(5, self.episodes // 5), seed=20_000)
            rows.append(f"{k * chunk},{ev.success_rate:g}")
        CURVE.write_text("\n".join(rows) + "\n", encoding="utf-8")
        return _rates(envs.evaluate(env, policy, self.episodes, seed=10_000))


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Success rates on the same seeded PushToPose episodes: expert, cloning, random, PPO."""
    study = _Study(quick)
    scenario = f"PushToPose-v0, {study.episodes} seeded episodes"
    return [
        FidelityCheck(scenario, "expert (family-of-modes MPC)", study.expert, group="rl"),
        FidelityCheck(
            scenario, f"behaviour cloning ({study.demos} demos)", study.cloning, group="rl"
        ),
        FidelityCheck(scenario, "random policy", study.random, group="rl"),
        FidelityCheck(scenario, f"PPO ({study.budget} steps)", study.ppo, group="rl"),
    ]
