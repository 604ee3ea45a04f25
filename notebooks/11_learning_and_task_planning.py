# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 11. Learning on the simulators
#
# *Course outline, the learning block (learning for manipulation planning, reinforcement
# learning); Gymnasium's environment API; Mahler et al., "Dex-Net 2.0", RSS 2017 (learning
# robust grasp success from data); Weisz & Allen, ICRA 2012 (robust grasp quality); Nguyen,
# "Constructing force-closure grasps", IJRR 1988; Khatib 1987 (operational-space control).*
#
# The field learns on Gymnasium environments. `contactmech.envs` makes our exact models
# such environments — the pusher–slider on its limit surface, an arm in the Stewart–Trinkle
# simulator, the grasp metrics of notebook 5 — with our planners and controllers as the
# experts a learner must beat. The second half learns a grasp quality: a classifier of
# *robust* force closure from a grasp's local geometry, checked on objects it never saw.

# %%
import math

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

import contactmech.envs as envs
from contactmech.envs.arm_push import task_velocity_torques
from contactmech.grasp.dataset import grasp_dataset
from contactmech.grasp.learned import FEATURES, grasp_features, table_arrays, train_grasp_model
from contactmech.grasp.objects import box_object, polygon_object

np.set_printoptions(precision=4, suppress=True)
print(sorted(envs.ENV_IDS))

# %% [markdown]
# ## A grasp as a one-step episode
#
# `PlanarGrasp-v0` draws a random convex polygon; the action is a closing line of the
# parallel jaws; the reward is the robust L1 Ferrari–Canny quality (its mean over perturbed
# copies of the grasp). The expert is the analytic planner of notebook 5 reading the polygon
# from the observation. Success is *robust* force closure: the grasp holds in at least 95 %
# of the perturbed copies.

# %%
grasp_env = gym.make("contactmech/PlanarGrasp-v0", render_mode="rgb_array")
expert = envs.evaluate(grasp_env, envs.PlanarGraspExpert(grasp_env), episodes=10, seed=0)
random = envs.evaluate(grasp_env, envs.RandomPolicy(grasp_env.action_space, 0), 10, seed=0)
print(f"expert {expert.success_rate:.0%}, random {random.success_rate:.0%} robust closure")
obs, _ = grasp_env.reset(seed=3)
grasp_env.step(envs.PlanarGraspExpert(grasp_env)(obs))
plt.imshow(grasp_env.render())
plt.axis("off")
plt.show()

# %% [markdown]
# ## Pushing to a pose, and an arm pushing a box
#
# `PushToPose-v0` steps the pusher–slider with the compiled kernel (tens of thousands of
# steps per second, `python -m benchmarks --only rl`); its expert is the family-of-modes MPC
# of notebook 7. `ArmPush-v0` is slower and heavier physics: a two-link arm whose capsule tip
# pushes a box along the floor, every action ten Stewart–Trinkle steps. Its default action
# is the tip's velocity $\mathbf v_d$, tracked by operational-space control
# $\boldsymbol\tau = \mathbf J^T\boldsymbol\Lambda(K_v(\mathbf v_d - \dot{\mathbf x}) -
# \dot{\mathbf J}\dot{\mathbf q}) + \mathbf C\dot{\mathbf q} + \mathbf g$, under which the free
# tip obeys $\ddot{\mathbf x} = K_v(\mathbf v_d - \dot{\mathbf x})$; `action="torque"` hands
# the joint torques to the learner instead.

# %%
push_env = gym.make("contactmech/PushToPose-v0", render_mode="rgb_array")
push = envs.evaluate(push_env, envs.PushToPoseExpert(push_env), episodes=2, seed=0)
arm_env = gym.make("contactmech/ArmPush-v0", render_mode="rgb_array")
arm = envs.evaluate(arm_env, envs.ArmPushExpert(arm_env), episodes=1, seed=0)
print(f"PushToPose expert {push.success_rate:.0%} in {push.lengths.tolist()} steps")
print(f"ArmPush expert {arm.success_rate:.0%} in {arm.lengths.tolist()} steps")
fig, axes = plt.subplots(1, 2, figsize=(8, 4))
for ax, env in zip(axes, (push_env, arm_env)):
    ax.imshow(env.render())
    ax.axis("off")
plt.show()

# %% [markdown]
# Behaviour cloning (an MLP fitted to the expert's observation–action pairs) and PPO from
# stable-baselines3 are compared with these experts in `python -m benchmarks --only rl`;
# the tests never need torch.
#
# ## A learned grasp quality
#
# A dataset of antipodal grasps of six polygons (notebook 5's `grasp_dataset`), labelled
# with robust force closure: every one of 20 perturbed copies in closure. The features are
# local: the angles between each normal and the closing line as fractions of the friction
# angle $\arctan\mu$, the normals' dot product, $\mu$, the width over the object's size and
# the worse cone margin. We train on four objects and test on the other two.

# %%
hexagon = [[0.03 * math.cos(k * math.pi / 3), 0.03 * math.sin(k * math.pi / 3)] for k in range(6)]
objects = [
    box_object(0.1, 0.06, name="box"),
    polygon_object(hexagon, name="hexagon"),
    polygon_object([[0, 0], [0.06, 0], [0.01, 0.05]], name="triangle"),
    polygon_object(
        [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]], name="l"
    ),
    box_object(0.07, 0.03, name="wide"),
    polygon_object(
        [[0.03, 0], [0.0093, 0.0285], [-0.0243, 0.0176], [-0.0243, -0.0176], [0.0093, -0.0285]],
        name="pentagon",
    ),
]
table = grasp_dataset(
    objects, grasps_per_object=50, seed=1, max_width=0.09, scheduler="synchronous", progress=False
)
arrays = table_arrays(table)
result = train_grasp_model(arrays, ["wide", "pentagon"])
print(result.message)
print(
    f"held-out ROC AUC {result.roc_auc:.3f} (nominal Ferrari-Canny {result.ferrari_canny_auc:.3f})"
)
print(f"accuracy {result.accuracy:.3f}, always guessing the common label {result.majority:.3f}")

# %% [markdown]
# The model ranks grasps as well as the analytic ε here, from six numbers per grasp; the
# command line does the same: `contactmech learn-grasp DATASET.parquet --out MODEL`, then
# `contactmech plan-grasp OBJECT --metric learned:MODEL`. (A model file is a pickle: load
# only models you trust.)
#
# ## Exercises
#
# 1. Two hard planar contacts are in force closure exactly when the line between them lies
#    inside both friction cones (Nguyen 1988). Show that the feature `cone_fraction_max` is
#    below 1 on exactly the dataset's force-closure rows.
# 2. Robust closure is stricter than closure. Which fraction of the force-closure rows is
#    robust, and is every robust row in force closure?
# 3. The velocity action's law makes the free tip obey $\ddot{\mathbf x} = K_v(\mathbf v_d -
#    \dot{\mathbf x})$. Check it at the arm's start with `arm.forward_dynamics` for a
#    velocity command of your choice.

# %% tags=["solution", "hide-input"]
# Solution 1: Nguyen's condition is the feature's threshold.
features = grasp_features(arrays["points"], arrays["normals"], arrays["mu"], arrays["length"])
closed = np.asarray(table.column("force_closure").to_pylist())
inside = features[:, FEATURES.index("cone_fraction_max")] < 1.0
assert np.array_equal(inside, closed)

# Solution 2: the labels of the training run, recomputed.
from contactmech.grasp.learned import robust_closure_labels  # noqa: E402

robust = robust_closure_labels(
    arrays["points"], arrays["normals"], arrays["mu"], arrays["length"], dim=arrays["dim"]
)
assert not np.any(robust & ~closed) and 0 < robust.sum() < closed.sum()
print(f"{robust.sum() / closed.sum():.0%} of the force-closure grasps are robust")

# Solution 3: x_dd = J q_dd + J_dot q_d = K_v (v_d - J q_d).
from contactmech.control.task_frame import jacobian_dot_qd  # noqa: E402

base = arm_env.unwrapped
q, qd, v_d = base.arm.q0, np.array([0.3, -0.2]), np.array([0.1, 0.05])
g = np.asarray(base.scene.gravity)
tau = task_velocity_torques(base.arm, q, qd, v_d, base.gain, g)
xdd = base.arm.jacobian(q) @ base.arm.forward_dynamics(q, qd, tau, g) + jacobian_dot_qd(
    base.arm, q, qd
)
assert np.allclose(xdd, base.gain * (v_d - base.arm.jacobian(q) @ qd))
print("all exercise checks passed")
