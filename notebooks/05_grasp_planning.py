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
# # 5. Grasp planning: sampling, ranking, robustness and a small dataset
#
# *Course outline, part 3 (Planning for Manipulation): grasp planning. Builds on the notes'
# §2.2.3 (force closure) and §2.2.4 (antipodal grasps and parallel-jaw grippers); the quality
# metric is Ferrari & Canny (ICRA 1992), the singular-value metric Li & Sastry (1988), the
# robust metric after Dex-Net (Mahler et al., RSS 2017).*
#
# Notebook 2 decided whether a *given* grasp holds. A planner has to *find* grasps: sample
# many candidates on the object's surface, keep those in force closure, and rank them by a
# quality metric. This notebook samples parallel-jaw grasps on polygons and on a mesh, ranks
# them by the Ferrari–Canny $\varepsilon$, by $\sigma_{\min}$ and by a robust version of
# $\varepsilon$, looks at where those metrics disagree, and builds a small table of scored
# grasps of several objects with Dask.

# %%
import math

import numpy as np

import contactmech as cm
from contactmech.grasp.dataset import grasp_dataset
from contactmech.grasp.mesh import mug_mesh
from contactmech.grasp.objects import box_object, disk_object, polygon_object
from contactmech.grasp.robust import planned_grasp, rank_robust, robust_quality
from contactmech.grasp.synthesis import plan_grasps, sample_antipodal_grasps, score_grasps
from contactmech.viz.dataset import plot_grasp_dataset
from contactmech.viz.grasp import plot_grasp
from contactmech.viz.metrics import plot_metric_comparison
from contactmech.viz.synthesis import plot_grasp_plan

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Sampling antipodal grasps
#
# A parallel jaw closes along a line. Two contacts $\boldsymbol p_1, \boldsymbol p_2$ with
# inward normals $\boldsymbol n_1, \boldsymbol n_2$ are **antipodal** when the segment
# between them lies inside both friction cones (notes §2.2.4), i.e. its angle to each
# normal is below $\arctan\mu$; in the plane two such contacts are in force closure. So
# the sampler (`sample_antipodal_grasps`) draws
#
# 1. a first contact uniform by arc length on the boundary;
# 2. a closing direction at an angle uniform in $(-\arctan\mu, \arctan\mu)$ about its
#    inward normal — inside its friction cone by construction;
# 3. the second contact where that ray first leaves the object (on a thin wall the jaw
#    closes on the near wall, not across the whole object).
#
# The second contact's cone is not guaranteed: `score_grasps` decides force closure for
# the whole batch (`force_closure_batch`, notebook 2) and scores every grasp.

# %%
mu = 0.3
ell = polygon_object(
    [[0, 0], [0.1, 0], [0.1, 0.02], [0.02, 0.02], [0.02, 0.08], [0, 0.08]], name="L-shape"
)
rng = np.random.default_rng(0)
points, normals, widths = sample_antipodal_grasps(ell, 400, mu, None, rng)
scores = score_grasps(points, normals, mu, ell.centroid)
closed = scores["force_closure"]
print(f"{len(points)} sampled pairs (points {points.shape}), {closed.sum()} in force closure")
print("centroid of the L:", ell.centroid)

# %% [markdown]
# `plan_grasps` does the three steps and keeps the `top` best grasps by a metric. Here are
# the three best by $\varepsilon$ on the L-shape and on a 10 × 6 cm box.

# %%
plan_l = plan_grasps(ell, mu=mu, samples=400, seed=0, top=25)
box = box_object(0.1, 0.06)
plan_box = plan_grasps(box, mu=mu, samples=2000, seed=0)
for plan in (plan_l, plan_box):
    best = plan.grasps[0]
    print(
        f"{plan.object.name}: {plan.sampled} rays, {plan.candidates} candidates, "
        f"{plan.closed} in force closure; best eps = {best.quality['ferrari_canny']:.4f}, "
        f"width {best.width:.3f} m"
    )
plot_grasp_plan(plan_l, show=3)

# %%
plot_grasp_plan(plan_box, show=3)

# %% [markdown]
# ## Ranking by the Ferrari–Canny $\varepsilon$
#
# Each contact force of unit normal component lies on its cone's edges
# $\boldsymbol f = \boldsymbol n \pm \mu \boldsymbol t$; mapped to wrenches (torques scaled
# by $\lambda = 1/L$, $L$ the largest distance from the centroid to a contact, so that forces
# and torques are comparable) they span the **grasp wrench space**
# $\mathcal W = \operatorname{conv}\{\boldsymbol w_{i,\pm}\}$ — the wrenches the fingers
# resist with a total normal force of at most 1 (the L1 norm). Its quality is the radius of
# the largest ball about the origin inside it,
#
# $$ \varepsilon = \min_{\text{facets } F \text{ of } \mathcal W} \operatorname{dist}(0, F), $$
#
# the smallest wrench, in the worst direction, that a unit squeeze can just resist.
#
# **A closed form.** For the pinch across the centre, contacts at $(\mp L, 0)$ with normals
# $(\pm 1, 0)$, the four edge wrenches are $(1, \pm\mu, \mp\mu)$ and $(-1, \pm\mu, \pm\mu)$
# (torque $r \times f / L$). Three of them, $(1, \mu, -\mu)$, $(1, -\mu, \mu)$ and
# $(-1, \mu, \mu)$, lie on the plane $x + (y + z)/\mu = 1$, whose distance from the origin is
#
# $$ \varepsilon = \frac{1}{\sqrt{1 + 2/\mu^2}} = \frac{\mu}{\sqrt{\mu^2 + 2}}, $$
#
# whatever $L$: the scaled metric does not see the size of the grasp. The box's best sampled
# grasp approaches it from below.

# %%
pinch = cm.Grasp(
    [cm.Contact([-0.05, 0.0], [1.0, 0.0], mu=mu), cm.Contact([0.05, 0.0], [-1.0, 0.0], mu=mu)]
)
eps_pinch = cm.ferrari_canny(pinch).epsilon
print(f"centred pinch: eps = {eps_pinch:.10f}, closed form {mu / math.sqrt(mu**2 + 2):.10f}")
print(f"best sampled on the box: {plan_box.grasps[0].quality['ferrari_canny']:.6f}")
assert np.isclose(eps_pinch, mu / math.sqrt(mu**2 + 2))
assert plan_box.grasps[0].quality["ferrari_canny"] <= eps_pinch + 1e-12
fig = plot_grasp(pinch, cm.analyze_grasp(pinch))

# %% [markdown]
# ## What the metrics disagree on
#
# $\sigma_{\min}(\mathbf D \mathbf G)$ (Li & Sastry 1988; $\mathbf D$ scales the torque row
# by $\lambda$) measures how well the grasp matrix transmits forces in its weakest
# direction; it ignores the friction cones, so it does not know that a contact can only push
# inside its cone. $\varepsilon$ does. On the L-shape's force-closure grasps the two are
# only loosely correlated, and their favourite grasps differ (the figure rings the ten best by
# $\sigma_{\min}$ and crosses the ten best by $\varepsilon$):

# %%
eps, sigma = scores["ferrari_canny"][closed], scores["min_singular"][closed]
ranks = [np.argsort(np.argsort(-v)) for v in (eps, sigma)]
spearman = np.corrcoef(ranks[0], ranks[1])[0, 1]
print(f"Spearman rank correlation of eps and sigma_min: {spearman:.3f}")
plan_sigma = plan_grasps(ell, mu=mu, samples=400, seed=0, metric="min_singular", top=5)
for name, plan in (("eps", plan_l), ("sigma_min", plan_sigma)):
    rows = [
        (round(g.quality["ferrari_canny"], 4), round(g.quality["min_singular"], 4))
        for g in plan.grasps[:3]
    ]
    print(f"best three by {name:9s} (eps, sigma_min):", rows)
plot_metric_comparison(
    sigma,
    eps,
    r"$\sigma_{\min}$",
    r"$\varepsilon$",
    top=10,
    title="the L-shape's force-closure grasps",
)

# %% [markdown]
# ## Robust quality
#
# A planned grasp is executed with errors: the fingers land a few millimetres off, the
# surface normal is not quite what the model says, and $\mu$ is only estimated. Dex-Net's
# answer is to score the *distribution* of outcomes: `robust_quality` perturbs the contact
# points (Gaussian, 2 % of the grasp's size), rotates the normals (0.05 rad) and perturbs
# $\mu$ (0.05), scores 100 copies through the batch path and reports their mean and lower
# 5 % quantile. `rank_robust` re-ranks a plan by that quantile: grasps near an edge of the
# face, or with a closing line near the edge of a friction cone, fall back.

# %%
robust = rank_robust(plan_l, top=5, samples=100)
nominal_rank = [
    next(k for k, g in enumerate(plan_l.grasps) if np.allclose(g.points, r.points)) + 1
    for r in robust.plan.grasps
]
for g, r, k in zip(robust.plan.grasps, robust.robust, nominal_rank):
    print(
        f"robust #{g.rank}: nominal eps {r.nominal:.4f} (nominal rank {k:2d}), "
        f"mean {r.mean:.4f}, 5 % quantile {r.quantile:.4f}"
    )
best = robust_quality(planned_grasp(plan_l, plan_l.grasps[0]), samples=100)
print("the nominal best:", best.status.value, f"quantile {best.quantile:.4f}")

# %% [markdown]
# ## Meshes
#
# The same sampler runs on triangle meshes: the ray is cast against the triangles, and a
# parallel jaw's fingers on a solid are soft contacts (a pad of radius 1 cm transmits a
# torsional moment). On a mug with 5 mm walls, the first exit of a ray through the wall is
# the inner face of the same wall: the best grasps pinch the wall, 5 mm wide.

# %%
mug = mug_mesh()
plan_mug = plan_grasps(mug, mu=0.5, samples=300, seed=0, max_width=0.09)
print(
    f"mug: {plan_mug.candidates} candidates, {plan_mug.closed} in force closure, "
    f"widths of the best five: {[round(g.width, 4) for g in plan_mug.grasps]}"
)
plot_grasp_plan(plan_mug, show=3)

# %% [markdown]
# ## A small grasp dataset with Dask
#
# Learning-based grasp planners (Dex-Net and its successors) train on millions of scored
# grasps. `grasp_dataset` produces such a table: it cuts the work into chunks (one Dask task
# each), seeds every chunk from the master seed and its `(object, chunk)` index — so the
# table is the same whatever the number of workers — and returns one `pyarrow.Table` with a
# row per grasp (points, normals, width, force closure, $\varepsilon$, $\sigma_{\min}$, ...).
# Here it is tiny and runs on Dask's synchronous scheduler in this process; `scheduler=None,
# workers=2` would start a two-process local cluster and give the same table.

# %%
objects = [box, ell, disk_object(0.04), mug]
table = grasp_dataset(
    objects,
    grasps_per_object=40,
    mu=0.5,
    seed=0,
    chunk_size=20,
    scheduler="synchronous",
    progress=False,
)
print(table.num_rows, "rows; columns:", table.column_names[:8], "...")
names = np.array(table.column("object").to_pylist())
fc = np.array(table.column("force_closure").to_pylist())
for name in dict.fromkeys(names):
    print(f"  {name:8s}: {fc[names == name].mean():.0%} in force closure")
plot_grasp_dataset(table)

# %% [markdown]
# ## Exercises
#
# 1. **The centred pinch.** Check $\varepsilon = \mu/\sqrt{\mu^2 + 2}$ for $\mu \in \{0.1,
#    0.3, 0.8\}$ and half-widths $L \in \{0.01, 1\}$ m, and that moving both fingers off the
#    centre line by $h$ (still antipodal) lowers $\varepsilon$.
# 2. **Disks are easy.** A chord of a circle makes equal angles with the normals at its
#    two ends. Show that every parallel-jaw grasp the sampler draws on a disk is antipodal,
#    hence in force closure, and check it with `plan_grasps(disk_object(0.04), ...)`.
# 3. **Random point grasps on a disk.** Two contacts uniform on a circle close it iff the
#    chord between them is within $\arctan\mu$ of both normals, which happens with
#    probability $2\arctan(\mu)/\pi$. Check it on a dataset of 2000 two-point grasps
#    (`gripper="points", contacts=2`) within four standard deviations of the sampling error.

# %% tags=["solution", "hide-input"]
# Solution 1: the plane through three of the four edge wrenches, as derived above.
for m in (0.1, 0.3, 0.8):
    for half in (0.01, 1.0):
        g = cm.Grasp(
            [cm.Contact([-half, 0.0], [1, 0], mu=m), cm.Contact([half, 0.0], [-1, 0], mu=m)]
        )
        assert np.isclose(cm.ferrari_canny(g).epsilon, m / math.sqrt(m * m + 2))
    off = cm.Grasp([cm.Contact([-1.0, 0.05], [1, 0], mu=m), cm.Contact([1.0, 0.05], [-1, 0], mu=m)])
    assert cm.is_antipodal(*off.contacts)
    assert cm.ferrari_canny(off).epsilon < m / math.sqrt(m * m + 2)

# Solution 2: the chord p2 - p1 of a circle is symmetric about the perpendicular bisector,
# so its angle to the inward normal at p2 equals the (sampled, < atan mu) angle at p1.
disk_plan = plan_grasps(disk_object(0.04), mu=mu, samples=500, seed=3)
assert disk_plan.closed == disk_plan.candidates > 400
assert all(g.antipodal for g in disk_plan.grasps)

# Solution 3
count = 2000
pairs = grasp_dataset(
    [disk_object(1.0)],
    grasps_per_object=count,
    gripper="points",
    contacts=2,
    mu=mu,
    seed=1,
    chunk_size=500,
    scheduler="synchronous",
    progress=False,
)
fraction = np.mean(pairs.column("force_closure").to_pylist())
expected = 2 * math.atan(mu) / math.pi
print(f"fraction {fraction:.4f}, closed form {expected:.4f}")
assert abs(fraction - expected) < 4 * math.sqrt(expected * (1 - expected) / count)
print("all exercise checks passed")
