"""contactmech/PlanarGrasp-v0 (envs/planar_grasp.py) and its expert (envs/grasp_expert.py).

Gymnasium's checker, seeded determinism, make_vec, frames; the jaw contacts of a centred
closing on a box (closed form); the reward is robust_quality's mean (Weisz & Allen 2012) of
the contacts; the expert (the analytic planner of grasp/synthesis.py) reproduces its planned
contacts through the action and beats random actions on a seeded sample.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import contactmech.envs as envs
from contactmech.contact import Contact
from contactmech.envs.grasp_expert import observed_polygon
from contactmech.envs.planar_grasp import PlanarGraspEnv, jaw_contacts
from contactmech.errors import InputError
from contactmech.grasp.model import Grasp
from contactmech.grasp.objects import box_object, polygon_object
from contactmech.grasp.robust import robust_quality
from contactmech.grasp.synthesis import plan_grasps

ID = "contactmech/PlanarGrasp-v0"


def test_check_env_passes() -> None:
    check_env(gym.make(ID).unwrapped, skip_render_check=False)


def test_same_seed_same_episode() -> None:
    def run(seed: int) -> bytes:
        env = gym.make(ID)
        obs, _ = env.reset(seed=seed)
        _, reward, *_ = env.step(np.array([0.1, -0.05, 0.3]))
        return np.append(obs, reward).tobytes()

    assert run(4) == run(4) != run(5)


def test_make_vec_and_frames() -> None:
    vec = gym.make_vec(ID, num_envs=2, vectorization_mode="sync")
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, 16)
    _, reward, term, _, _ = vec.step(np.zeros((2, 3)))
    assert reward.shape == (2,) and term.all()
    env = gym.make(ID, render_mode="rgb_array")
    env.reset(seed=0)
    before = env.render()
    env.step(np.zeros(3))
    after = env.render()
    assert before.shape == after.shape and before.dtype == np.uint8 and np.any(before != after)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_observation_is_the_whole_polygon_inside_the_space(seed: int) -> None:
    # the observation space must hold every drawn polygon unclipped: the expert reads the
    # polygon back from it (vertices within radius[1] of the origin, 2 radius[1] of the centroid)
    env = PlanarGraspEnv()
    obs, _ = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    seen = observed_polygon(obs)
    mine = env.object.vertices - env.object.centroid
    shift = int(np.argmin(np.linalg.norm(mine - seen[0], axis=1)))
    np.testing.assert_array_equal(np.roll(mine, -shift, axis=0), seen)


def test_jaws_closing_across_a_box_and_along_its_diagonal() -> None:
    box = box_object(0.1, 0.06)
    p, n, ok = jaw_contacts(box, np.array([0.0, 0.01]), math.pi / 2)
    assert ok
    np.testing.assert_allclose(p, [[0.0, -0.03], [0.0, 0.03]], atol=1e-15)
    assert n.tolist() == [[0.0, 1.0], [0.0, -1.0]]
    _, _, corner = jaw_contacts(box, np.zeros(2), math.atan2(0.06, 0.1))
    assert not corner  # a corner has no normal
    _, _, miss = jaw_contacts(box, np.array([0.0, 0.2]), 0.0)
    assert not miss


def test_reward_is_the_robust_mean_and_success_its_quantile() -> None:
    env = PlanarGraspEnv(robust_samples=30)
    box = box_object(0.05, 0.03)
    env.reset(seed=1, options={"object": box})
    _, reward, term, trunc, info = env.step(np.array([0.0, 0.0, 0.0]))
    assert term and not trunc and info["force_closure"] and info["is_success"]
    grasp = Grasp([Contact(p, n, mu=0.5) for p, n in zip(info["points"], info["normals"])])
    rq = robust_quality(grasp, samples=30, seed=0)
    assert rq.nominal > 0 and 0 < reward < 1.5 * rq.nominal
    env.reset(seed=1, options={"object": box_object(0.1, 0.03)})
    _, reward, _, _, info = env.step(np.array([0.0, 0.0, 0.0]))
    assert info["width"] == pytest.approx(0.1) and reward == 0.0  # wider than the opening


def test_expert_action_reproduces_the_planned_grasp() -> None:
    env = PlanarGraspEnv()
    obs, _ = env.reset(seed=7)
    action = envs.PlanarGraspExpert(env)(obs)
    points, _, ok = env.grasp_of(action)
    obj = polygon_object(observed_polygon(obs))
    best = plan_grasps(obj, mu=0.5, max_width=0.08, top=1, samples=300, seed=0).grasps[0]
    planned = best.points + env.object.centroid
    assert ok
    flipped = np.allclose(points, planned[::-1], atol=1e-12)
    assert np.allclose(points, planned, atol=1e-12) or flipped


def test_expert_beats_random_on_a_seeded_sample() -> None:
    env = gym.make(ID)
    expert = envs.evaluate(env, envs.PlanarGraspExpert(env), episodes=20, seed=0)
    random = envs.evaluate(env, envs.RandomPolicy(env.action_space, 0), episodes=20, seed=0)
    assert expert.success_rate >= 0.85 and random.success_rate <= 0.25
    assert expert.returns.mean() > 5 * random.returns.mean()


def test_objects_from_files_and_bad_arguments(tmp_path) -> None:
    path = tmp_path / "tri.yaml"
    path.write_text("name: tri\nshape: polygon\nvertices: [[0, 0], [0.04, 0], [0, 0.03]]\n")
    env = PlanarGraspEnv([path])
    obs, _ = env.reset(seed=0)
    assert observed_polygon(obs).shape == (3, 2)
    disk = tmp_path / "disk.yaml"
    disk.write_text("name: d\nshape: disk\nradius: 0.02\n")
    with pytest.raises(InputError, match="polygons"):
        PlanarGraspEnv([disk])
    with pytest.raises(InputError) as err:
        PlanarGraspEnv(max_vertices=2)
    assert err.value.field == "max_vertices"
