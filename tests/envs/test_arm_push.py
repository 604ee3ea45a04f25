"""contactmech/ArmPush-v0 (envs/arm_push.py) and its expert (envs/arm_expert.py).

Gymnasium's checker for both action keywords, seeded determinism, make_vec, frames; the
velocity action's closed loop ``ẍ = K_v (v_d − ẋ)`` of operational-space control (Khatib 1987)
reaches the commanded tip velocity in free space; the torque action is ``a ⊙ τ_max`` through
the arm's equations of motion ``M q̈ = τ − C q̇ − g`` (one free simulator step); the expert
pushes the box to its goal and stops it there.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import contactmech.envs as envs
from contactmech.dynamics.simulate import Scene
from contactmech.envs.arm_push import ArmPushEnv, default_arm_scene
from contactmech.errors import InputError

ID = "contactmech/ArmPush-v0"


# the state is unbounded (the box slides anywhere, rates have no bound): infinite bounds
@pytest.mark.filterwarnings("ignore:.*Box observation space m.*:UserWarning")
@pytest.mark.parametrize("action", ["velocity", "torque"])
def test_check_env_passes(action: str) -> None:
    check_env(ArmPushEnv(action=action, duration=0.1, substeps=2), skip_render_check=True)


def test_same_seed_same_episode_bit_for_bit() -> None:
    def run(seed: int) -> bytes:
        env = gym.make(ID, substeps=5)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(4):
            obs, reward, *_ = env.step(np.array([0.2, 0.05 * k]))
            out += [obs, np.array([reward])]
        return np.concatenate(out).tobytes()

    assert run(3) == run(3) != run(4)


def test_make_vec_and_frames() -> None:
    vec = gym.make_vec(ID, num_envs=2, vectorization_mode="sync", substeps=2)
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, 10) and not np.array_equal(obs[0], obs[1])
    obs, reward, *_ = vec.step(np.zeros((2, 2)))
    assert obs.shape == (2, 10) and reward.shape == (2,)
    env = gym.make(ID, render_mode="rgb_array", substeps=5)
    env.reset(seed=0)
    before = env.render()
    for _ in range(3):
        env.step(np.array([0.0, 0.3]))
    after = env.render()
    assert before.shape == after.shape and before.dtype == np.uint8 and np.any(before != after)


def test_velocity_action_reaches_the_commanded_tip_velocity_in_free_space() -> None:
    # lift the tip away from the box and the floor: no contact, so the closed loop is
    # x_dd = K_v (v_d - x_d) (Khatib 1987) and after 20 time constants x_d = v_d
    env = ArmPushEnv(substeps=10)
    env.reset(seed=0)
    v_d = np.array([-0.05, 0.1])
    env.step(v_d)
    tip_velocity = env.arm.jacobian(env.q) @ env.qd
    np.testing.assert_allclose(tip_velocity, v_d, atol=2e-3 * 0.1)
    assert env.gain * env.scene.timestep < 2  # explicit Euler of the loop is stable


def test_torque_action_is_scaled_by_the_limits_through_the_equations_of_motion() -> None:
    env = ArmPushEnv(action="torque", substeps=1)
    env.reset(seed=0)
    q, qd = env.q.copy(), env.qd.copy()
    a = np.array([0.5, -0.25])
    env.step(a)
    tau = a * env.arm.torque_limits  # (15, -3.75) N m
    h, g = env.scene.timestep, env.scene.gravity
    expected = qd + h * env.arm.forward_dynamics(q, qd, tau, g)
    np.testing.assert_allclose(env.qd, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(env.q, q + h * expected, rtol=1e-12, atol=1e-12)


def test_expert_pushes_the_box_to_its_goal_and_stops_it_there() -> None:
    env = gym.make(ID)
    expert = envs.evaluate(env, envs.ArmPushExpert(env), episodes=1, seed=1)
    assert expert.success_rate == 1.0 and expert.lengths.max() < 80  # under 1.6 s
    base = env.unwrapped
    assert abs(base.goal - base.pose[0]) <= 0.01 and abs(base.pose[2]) < 0.05
    assert abs(base.twist[0]) <= 0.02 and base.lcp_failures == 0


def test_bad_arguments_name_the_field() -> None:
    with pytest.raises(InputError) as err:
        ArmPushEnv(action="joint")
    assert err.value.field == "action"
    scene = default_arm_scene()
    with pytest.raises(InputError) as err:
        ArmPushEnv(Scene(scene.bodies * 0, scene.static, robots=scene.robots))
    assert err.value.field == "bodies"
    with pytest.raises(InputError) as err:
        ArmPushEnv(gain=1e4)  # h K_v = 20: the velocity loop would diverge
    assert err.value.field == "gain"
    with pytest.raises(InputError, match="velocity"):
        envs.ArmPushExpert(ArmPushEnv(action="torque"))
