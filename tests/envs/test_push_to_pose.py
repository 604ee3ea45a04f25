"""contactmech/PushToPose-v0 (envs/push_to_pose.py) and its expert (envs/push_expert.py).

Gymnasium's own checker (gymnasium.utils.env_checker.check_env), seeded determinism bit for
bit, vectorised environments (gymnasium.make_vec), rgb_array frames; the reward's telescoping
sum (potential-based shaping, Ng, Harada & Russell 1999); the expert (a push plan tracked by
Hogan & Rodriguez's family-of-modes MPC) on a small seeded sample — the 200-episode figure is
in benchmarks/bench_envs.py.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import contactmech.envs as envs
from contactmech.envs.push_to_pose import PushToPoseEnv, default_push_problem, relative_pose
from contactmech.errors import InputError
from contactmech.files.push_mpc_file import parse_push_mpc

ID = "contactmech/PushToPose-v0"


def test_check_env_passes() -> None:
    check_env(gym.make(ID).unwrapped, skip_render_check=False)


def test_same_seed_same_episode_bit_for_bit() -> None:
    def run(seed: int) -> np.ndarray:
        env = gym.make(ID)
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        rows = [obs]
        for _ in range(40):
            obs, reward, *_ = env.step(env.action_space.sample())
            rows.append(np.append(obs, reward))
        return np.concatenate(rows)

    a, b, c = run(5), run(5), run(6)
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != c.tobytes()


def test_make_vec_steps_every_copy() -> None:
    vec = gym.make_vec(ID, num_envs=3, vectorization_mode="sync")
    obs, _ = vec.reset(seed=1)
    assert obs.shape == (3, 4)
    assert len({tuple(row) for row in obs.round(12)}) == 3  # three different goals
    obs, reward, term, _trunc, _ = vec.step(np.tile([0.05, 0.0], (3, 1)))
    assert obs.shape == (3, 4) and reward.shape == (3,) and not term.any()
    vec.close()


def test_rgb_array_frames_show_the_slider_moving() -> None:
    env = gym.make(ID, render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for _ in range(20):
        env.step(np.array([0.1, 0.0]))
    second = env.render()
    assert first.shape == second.shape and first.shape[2] == 3 and first.dtype == np.uint8
    assert first.std() > 10  # drawn, not blank
    assert np.any(first != second)


def test_rewards_telescope_to_the_potential_change() -> None:
    """Shaping rewards sum to (Φ_0 - Φ_T)/ρ plus the terminal bonus."""
    env = PushToPoseEnv(random_goals=True)
    obs, _ = env.reset(seed=2)
    rho = 0.5 * env.problem.shape.size

    def phi(o: np.ndarray) -> float:
        return math.hypot(o[0], o[1]) + rho * abs(o[2])

    phi0, total = phi(obs), 0.0
    for _ in range(30):
        obs, reward, term, trunc, _info = env.step(np.array([0.08, 0.01]))
        total += reward
        assert not (term or trunc)
    assert total == pytest.approx((phi0 - phi(obs)) / rho, abs=1e-12)


def test_straight_centred_push_reaches_a_goal_ahead() -> None:
    """A centred push at v for the time d/v ends exactly at a goal d ahead: success."""
    env = PushToPoseEnv()
    env.reset(options={"goal": [0.15, 0.0, 0.0]})
    steps = 0
    done = False
    while not done:
        _obs, _reward, term, trunc, info = env.step(np.array([0.1, 0.0]))
        done, steps = term or trunc, steps + 1
    assert info["is_success"] and term
    assert steps == math.ceil((0.15 - 0.01) / (0.1 * env.dt) - 1e-9)


def test_exact_plant_steps_with_the_push_simulator() -> None:
    data = _scene(plant="exact")
    env = PushToPoseEnv(parse_push_mpc(data))
    env.reset()
    obs, *_ = env.step(np.array([0.1, 0.0]))
    assert env.state == pytest.approx([0.003, 0.0, 0.0, 0.0], abs=1e-12)
    assert obs[0] == pytest.approx(0.25 - 0.003, abs=1e-12)


def test_expert_succeeds_on_a_seeded_sample() -> None:
    """Two short seeded goals (5 to 6 s of MPC on a loaded machine): turns both ways."""
    region = ((0.12, -0.03, -0.35), (0.16, 0.03, 0.35))
    env = gym.make(ID, goal_region=region)
    expert = envs.PushToPoseExpert(env)
    ev = envs.evaluate(env, expert, episodes=2, seed=100)
    assert ev.success and ev.success_rate == 1.0
    assert expert.plan_status == "solved"
    random = envs.evaluate(env, envs.RandomPolicy(env.action_space, 0), episodes=2, seed=100)
    assert random.success_rate == 0.0


def test_relative_pose_inverts_composition() -> None:
    pose, target = np.array([0.3, -0.2, 2.5]), np.array([-0.1, 0.4, -2.9])
    rel = relative_pose(pose, target)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    back = [pose[0] + c * rel[0] - s * rel[1], pose[1] + s * rel[0] + c * rel[1]]
    assert back == pytest.approx(target[:2], abs=1e-15)
    assert -math.pi <= rel[2] < math.pi
    assert math.cos(pose[2] + rel[2] - target[2]) == pytest.approx(1.0, abs=1e-15)


def _scene(**changes: object) -> dict:
    data = {
        "slider": {
            "shape": {"type": "box", "size": [0.09, 0.09]},
            "mass": 1.053,
            "mu_ground": 0.35,
            "pressure": "uniform",
        },
        "pusher": {"mu": 0.3, "face": "left"},
        "reference": {"type": "plan", "goal": [0.25, 0.0, 0.0]},
        "plant": "ellipsoid",
        "duration": 3.0,
    }
    data.update(changes)
    return data


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"goal_region": [[0, 0, 0]]}, "goal_region"),
        ({"goal_region": [[1, 0, 0], [0, 0, 0]]}, "goal_region"),
        ({"tolerance": (0.0, 0.1)}, "tolerance"),
        ({"substeps": 0}, "substeps"),
        ({"render_mode": "human"}, "render_mode"),
    ],
)
def test_bad_arguments_name_their_field(kwargs: dict, field: str) -> None:
    with pytest.raises(InputError) as err:
        PushToPoseEnv(**kwargs)
    assert err.value.field == field


def test_a_scene_without_a_goal_needs_random_goals() -> None:
    problem = parse_push_mpc(_scene(reference={"type": "line"}))
    with pytest.raises(InputError, match="random_goals"):
        PushToPoseEnv(problem)
    assert PushToPoseEnv(problem, random_goals=True).reset(seed=0)[0].shape == (4,)


def test_default_scene_is_the_shipped_file() -> None:
    assert default_push_problem().reference_spec == {"type": "plan", "goal": [0.25, 0.05, 0.4]}


def test_import_contactmech_stays_light() -> None:
    """The base install does not import Gymnasium or scikit-learn."""
    import subprocess
    import sys

    code = "import sys, contactmech; print('gymnasium' in sys.modules, 'sklearn' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]
