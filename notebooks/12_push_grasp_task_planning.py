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
# # 12. Push–grasp task plans
#
# *Course outline, the learning block (task and motion planning with push–grasp synergies);
# Dogar & Srinivasa, "Push-grasping with dexterous hands", IROS 2010; Lynch & Mason 1996
# (motion cones); Goldberg 1993 (parallel jaws square a part up); Lynch, Salisbury & Mason
# 1992 (the ellipsoidal limit surface).*
#
# A parallel-jaw gripper cannot always grasp an object where it lies: it may be wider than
# the opening in every direction the hand can reach, or its pose may be known only within
# bounds. A task plan then chains what notebooks 5 and 7 built: pushes (motion cones) that
# bring the object where a grasp fits, or a *push-grasp* that sweeps the uncertain object
# into the open hand before the jaws close. Every plan is replayed: the pushes with the exact
# limit surface, the jaws closing in the Stewart–Trinkle simulator, whose last contacts must
# hold the object in force closure.

# %%
import importlib.resources
import math

import matplotlib.pyplot as plt
import numpy as np

from contactmech.files.push_grasp_file import load_push_grasp
from contactmech.planning.push_grasp.gripper import (
    ParallelJawGripper,
    direct_capture_fraction,
    grasp_depth,
)
from contactmech.planning.push_grasp.plan import plan_push_grasp
from contactmech.planning.push_grasp.study import capture_study
from contactmech.viz.push_grasp import plot_push_grasp

EXAMPLES = importlib.resources.files("contactmech") / "examples"


def load(name):
    with importlib.resources.as_file(EXAMPLES / name) as path:
        return load_push_grasp(path)


# %% [markdown]
# ## Too wide as it lies: push, then grasp
#
# The 14 × 6 cm box lies along $x$; the 8 cm gripper closes only within ±20° of $x$. The
# grasp planner finds force-closure grasps across both face pairs, but across the only
# reachable one the box is 14 cm wide. The planner pushes it with sticking pushes inside
# their motion cones until its 6 cm sides face the jaws.

# %%
wide = load("plan_task_wide_box.yaml")
plan = plan_push_grasp(wide)
print(plan.strategy.value, plan.status.value, "|", plan.message)
for step in plan.steps:
    print(" ", step)
plot_push_grasp(wide, plan)
plt.show()

# %% [markdown]
# ## Pose uncertainty: the direct grasp's capture in closed form
#
# Put the hand frame on the grasp ($x$ the closing axis, $y$ the approach, the palm on
# $y = 0$) and let the $2b \times 2a$ box be off by $(e_x, e_y, \theta)$. The fingers do not
# land on it while $|e_x| + h_x(\theta) \le s/2$, $h_x = b|\cos\theta| + a|\sin\theta|$;
# the palm does not while $y^* + e_y - h_y(\theta) \ge 0$, $h_y = a|\cos\theta| +
# b|\sin\theta|$; and the closing jaws, which square the box up, reach its faces while
# $y^* + e_y - a \le \ell$. For errors uniform in $\pm D_x, \pm D_y, \pm\Theta$,
#
# $$P = \frac{1}{\Theta}\int_0^\Theta F_x(\theta)\,F_y(\theta)\,d\theta,$$
#
# with $F_x$, $F_y$ the clipped fractions of the two intervals. Between the angles where a
# clip switches, the integrand is a product of two terms $k_0 + k_c\cos\theta +
# k_s\sin\theta$, so $P$ is elementary. For the 5 × 3 cm box under ±2 cm, ±15°:

# %%
uncertain = load("plan_task_push_grasp.yaml")
g = uncertain.gripper
bounds = tuple(uncertain.uncertainty)
p_direct = direct_capture_fraction(g, (0.025, 0.015), bounds)
print(f"direct grasp captures {p_direct:.4f} of the region (closed form)")
openings = np.linspace(0.06, 0.12, 61)
fractions = [direct_capture_fraction(g, (0.025, 0.015), bounds, opening=s) for s in openings]
plt.plot(openings * 100, fractions)
plt.xlabel("opening (cm)")
plt.ylabel("captured fraction")
plt.title("direct grasp of the 5 x 3 cm box, ±2 cm, ±15°")
plt.show()

# %% [markdown]
# Past about 9.6 cm the fingers never land on the box; what remains is the palm and the
# finger length along the approach: a direct grasp cannot do better than about two thirds.
#
# ## The push-grasp
#
# Dogar & Srinivasa's answer: lower the open hand behind the whole region and sweep forward.
# The palm pushes the box quasi-statically (a point push on the ellipsoidal limit surface,
# sticking or sliding, until a face lies flat on the palm), the fingers wall it in, and the
# jaws close on it wherever it started. The planner checks the sweep on seeded poses; here
# both grasps meet the same 1,000 poses.

# %%
plan = plan_push_grasp(uncertain)
study = capture_study(uncertain, plan, samples=1000, seed=2)
print(plan.strategy.value, plan.status.value)
print(f"direct: {study.direct_rate:.3f} Monte Carlo vs {study.predicted_direct:.3f} closed form")
print(f"push-grasp: {study.push_grasp_rate:.3f}")
plot_push_grasp(uncertain, plan)
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. With no angle uncertainty and a region the fingers never reach, the capture is the
#    palm window over the approach range, $\ell / (2 D_y)$ when it fits inside. Check it for
#    a 3 cm finger and $D_y = 2$ cm.
# 2. The Monte Carlo rate of the direct grasp is a binomial estimate: show that it lies within
#    3.5 standard errors $\sqrt{P(1-P)/n}$ of the closed form.
# 3. The push-grasp must capture at least 99 % of the region. Does it?

# %% tags=["solution", "hide-input"]
# Solution 1: l / (2 D_y) = 0.03 / 0.04.
finger = ParallelJawGripper(max_opening=0.1, finger_width=0.01, finger_length=0.03)
assert math.isclose(direct_capture_fraction(finger, (0.02, 0.03), (0.02, 0.02, 0.0)), 0.75)
assert grasp_depth(finger, 0.03) == 0.045

# Solution 2: the binomial bound.
assert abs(study.direct_rate - study.predicted_direct) <= 3.5 * study.standard_error

# Solution 3: Dogar & Srinivasa's claim on this region.
assert study.push_grasp_rate >= 0.99
print("all exercise checks passed")
