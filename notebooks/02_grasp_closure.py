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
# # 2. Grasp matrices, form and force closure, LP3 and antipodal grasps
#
# *Course notes, chapter 2, §2.2 (Grasping): 2.2.1 grasp matrix, 2.2.2 form closure, 2.2.3
# force closure, 2.2.4 antipodal grasps.*
#
# A grasp holds an object when its contacts can resist **every** external wrench. This
# notebook builds the grasp matrix, runs the rank tests and linear programs that decide form
# and force closure, asks LP3 whether the fingers can actually squeeze, and closes with a
# batch of many random grasps decided at once.

# %%
import matplotlib.pyplot as plt
import numpy as np

import contactmech as cm
from contactmech.grasp import antipodal_margin
from contactmech.viz.grasp import plot_grasp

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## The grasp matrix
#
# With contact Jacobians $\mathbf J_i$ (notebook 1) about the object's reference point, the
# net wrench of all contact forces is
#
# $$
# \boldsymbol w = \mathbf G \boldsymbol f_c, \qquad
# \mathbf G = \begin{bmatrix} \mathbf J_1 & \cdots & \mathbf J_N \end{bmatrix},
# \qquad \boldsymbol f_c = (\boldsymbol f_{c,1}, \dots, \boldsymbol f_{c,N}).
# $$
#
# Keeping only the normal columns gives $\mathbf G_n$, the grasp matrix of frictionless
# contacts. Forces in the null space of $\mathbf G$ are **internal forces**: they squeeze the
# object without moving it.

# %%
pinch = cm.Grasp(
    [cm.Contact([-1.0, 0.0], [1.0, 0.0], mu=0.3), cm.Contact([1.0, 0.0], [-1.0, 0.0], mu=0.3)],
    name="pinch",
)
G = cm.grasp_matrix(pinch)
print("G (columns f_n1, f_t1, f_n2, f_t2):\n", G)
print("G_n:\n", cm.normal_grasp_matrix(pinch))
print(
    "rank G =",
    np.linalg.matrix_rank(G),
    " rank G_n =",
    np.linalg.matrix_rank(cm.normal_grasp_matrix(pinch)),
)
squeeze = np.array([1.0, 0.0, 1.0, 0.0])  # equal and opposite normal forces
print("G @ squeeze =", G @ squeeze, "(an internal force)")

# %% [markdown]
# ## Form closure
#
# Frictionless contacts hold the object (first-order form closure) iff
#
# 1. $\operatorname{rank}\mathbf G_n = 3$ in the plane ($6$ in space) — the notes print "4"
#    and "7", which are the minimum *numbers of contacts*, not ranks (errata); and
# 2. LP1 finds strictly compressive normal forces in the null space of $\mathbf G_n$:
#
# $$
# \text{LP1:}\quad \max d \quad \text{s.t.}\quad \mathbf G_n \boldsymbol f_n = 0,\quad
# \boldsymbol f_n \ge d\,\mathbf 1,\quad \mathbf 1^T \boldsymbol f_n \le N, \qquad
# \text{form closure} \iff d^* > 0.
# $$
#
# Both tests are needed: LP1 alone can return $d^*>0$ for a rank-deficient grasp.

# %%
square = cm.Grasp(
    [
        cm.Contact([1.0, 0.5], [-1.0, 0.0], model="frictionless"),
        cm.Contact([-1.0, -0.5], [1.0, 0.0], model="frictionless"),
        cm.Contact([-0.5, -1.0], [0.0, 1.0], model="frictionless"),
        cm.Contact([0.5, 1.0], [0.0, -1.0], model="frictionless"),
    ],
    name="four frictionless fingers on a square",
)
for g in (pinch, square):
    r = cm.form_closure(g)
    print(f"{g.name:40s} form closure: {r.closed}, rank {r.rank}, d* = {r.d_star:.4g} ({r.method})")

# %%
fig = plot_grasp(square, cm.analyze_grasp(square))

# %% [markdown]
# ## Force closure
#
# With friction, the contact forces may lie anywhere in their friction cones. Writing each
# cone as the non-negative span of its generators, $\mathbf J_i \boldsymbol f_{c,i} =
# \mathbf J_i \mathbf S_i \boldsymbol p_i$ with $\boldsymbol p_i \ge 0$, force closure holds iff
#
# 1. $\operatorname{rank}\mathbf G = 3$ (planar) / $6$ (spatial), and
# 2. LP2 finds an internal force strictly inside every cone:
#
# $$
# \text{LP2:}\quad \max d \quad\text{s.t.}\quad \sum_i \mathbf J_i \mathbf S_i \boldsymbol p_i
# = 0,\quad \boldsymbol p \ge d\,\mathbf 1,\quad \sum \boldsymbol p \le N .
# $$
#
# Every generator has normal component 1, so $\sum\boldsymbol p$ is the total normal force.
# For the pinch the only internal force is the squeeze along the line between the fingers;
# with the normal forces adding up to $N = 2$ each contact presses with $f_n = 1$ and
# $f_t = 0$, split equally between its two generators: $d^* = 1/2$, whatever $\mu$.

# %%
r = cm.force_closure(pinch)
print(r.closed, r.d_star, r.method, r.status.value)
print("internal force found (f_n1, f_t1, f_n2, f_t2):", r.forces)
assert np.isclose(r.d_star, 0.5)

# %% [markdown]
# ### Near the threshold
#
# Move the right finger up by $h$. The internal force must still run along the line between
# the fingers, so at each contact $f_t / f_n = h/2$. It is inside the cone iff $h/2 < \mu$.
# With $f_n = 1$ and $f_t = h/2$, the generator weights $p_\pm$ of $(1, \pm\mu)$ satisfy
# $p_+ + p_- = 1$ and $\mu(p_+ - p_-) = h/2$, so
#
# $$
# d^*(h) = \min(p_+, p_-) = \tfrac12\left(1 - \frac{h}{2\mu}\right), \qquad 0 \le h < 2\mu,
# $$
#
# and $d^* = 0$ beyond. The grasp is **antipodal** (the segment between the contacts lies
# strictly inside both cones) on exactly the same range: `antipodal_margin` returns
# $\min_i(\mu\cos a_i - \sin a_i)$, with $a_i$ the angle between the segment and normal $i$.

# %%
mu = 0.3


def offset_pinch(h: float, mu: float = mu) -> cm.Grasp:
    return cm.Grasp(
        [cm.Contact([-1.0, 0.0], [1.0, 0.0], mu=mu), cm.Contact([1.0, h], [-1.0, 0.0], mu=mu)],
        name=f"offset pinch h={h:.3g}",
    )


hs = np.linspace(0.0, 1.0, 41)
d_lp = np.array([cm.force_closure(offset_pinch(h)).d_star for h in hs])
margin = np.array([antipodal_margin(*offset_pinch(h).contacts) for h in hs])
d_closed = np.clip(0.5 * (1 - hs / (2 * mu)), 0.0, None)
print("largest |d*_LP - d*_closed form| =", np.abs(d_lp - d_closed).max())

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(hs, d_lp, "o", ms=4, label="LP2 $d^*$ (force_closure)")
ax.plot(hs, d_closed, "-", label=r"$\frac{1}{2}(1 - h/2\mu)$")
ax.plot(hs, margin, "--", label="antipodal margin")
ax.axvline(2 * mu, color="0.5", lw=0.8)
ax.axhline(0, color="0.5", lw=0.8)
ax.set_xlabel("offset h of the right finger")
ax.set_title(f"pinch with mu = {mu}: closure is lost at h = 2 mu")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
for h in (2 * mu - 0.01, 2 * mu + 0.01):
    g = offset_pinch(h)
    rep = cm.analyze_grasp(g)
    print(f"h = {h:.2f}: force closure {rep.force_closure.closed}, antipodal {rep.antipodal}")
fig = plot_grasp(offset_pinch(2 * mu - 0.01), cm.analyze_grasp(offset_pinch(2 * mu - 0.01)))

# %% [markdown]
# ### Soft fingers, and polyhedral or exact cones in space
#
# Two hard fingers cannot resist a torque about the line through them: in space their grasp
# matrix has rank 5 < 6, although the contacts are antipodal (the notes' errata: always do the
# rank test). Soft fingers add a torsional moment about the normal, with the cone
# $|\boldsymbol f_t|/\mu + |\tau_n|/\text{torsion} \le f_n$, and restore the rank.
#
# In space the inscribed pyramid is smaller than the Coulomb cone: half-way between two of
# its $n_g$ edges it reaches only $\mu\cos(\pi/n_g)$. A pinch whose line leans towards that
# direction by $\tan a$ between $\mu\cos(\pi/n_g)$ and $\mu$ is force closure with real
# friction but not with the pyramid. `exact=True` solves the question over the true cones.

# %%
ng, mu3 = 8, 0.3
tilt = mu3 * (1 + np.cos(np.pi / ng)) / 2  # between mu cos(pi/8) and mu
p1, p2 = np.array([0.0, 0.0, -1.0]), np.array([0.0, 0.0, 1.0])
# tangent t1 = x: the pyramid's facet midpoints lie at angles pi/8 + k pi/4 about the normal
offset = 2 * tilt * np.array([np.cos(np.pi / ng), np.sin(np.pi / ng), 0.0])


def spatial_pinch(model: str) -> cm.Grasp:
    extra = {"torsion": 0.05} if model == "soft" else {}
    return cm.Grasp(
        [
            cm.Contact(p1, [0, 0, 1], mu=mu3, model=model, tangent=[1, 0, 0], **extra),
            cm.Contact(p2 + offset, [0, 0, -1], mu=mu3, model=model, tangent=[1, 0, 0], **extra),
        ],
        friction_edges=ng,
        name=f"tilted spatial pinch ({model})",
    )


for model in ("hard", "soft"):
    g3 = spatial_pinch(model)
    lp, socp = cm.force_closure(g3), cm.force_closure(g3, exact=True)
    print(
        f"{model}: rank G = {lp.rank}, pyramid (LP2) {lp.closed}, exact (SOCP) {socp.closed},"
        f" antipodal {cm.is_antipodal(*g3.contacts)}"
    )
assert not cm.force_closure(spatial_pinch("soft")).closed
assert cm.force_closure(spatial_pinch("soft"), exact=True).closed

# %% [markdown]
# ## LP3: can the fingers squeeze?
#
# A grasp may admit an internal force that the fingers hold *structurally*: it produces no
# joint torque, so no torque can change it either, and the fingers cannot control how hard
# they squeeze. With the finger maps $\boldsymbol\tau = \mathbf J_f \boldsymbol f$, LP3 looks
# for such a force:
#
# $$
# \text{LP3:}\quad \max d \quad\text{s.t.}\quad \mathbf G\boldsymbol f_c = 0,\quad
# \mathbf J_f \boldsymbol f_c = 0,\quad \boldsymbol f_n \ge d\,\mathbf 1,\quad
# \mathbf 1^T\boldsymbol f_n \le N .
# $$
#
# Force closure needs rank, LP2 $d^* > 0$ **and** LP3 $d^* = 0$ (the notes word the last
# condition the other way round; errata).


# %%
def one_link_pinch():
    left = cm.PlanarFinger([1.0], base=[-2.0, 0.0])
    right = cm.PlanarFinger([1.0], base=[2.0, 0.0])
    return [left, right], [[0.0], [np.pi]]


fingers, thetas = one_link_pinch()
tips = [f.tip(t) for f, t in zip(fingers, thetas)]
grasp = cm.Grasp(
    [cm.Contact(tips[0], [1.0, 0.0], mu=0.5), cm.Contact(tips[1], [-1.0, 0.0], mu=0.5)],
    name="one-link fingers",
)
maps = [f.torque_map(t) for f, t in zip(fingers, thetas)]
r3 = cm.force_closure(grasp, finger_jacobians=maps)
print(r3.closed, r3.status.value, "LP3 d* =", r3.lp3_d_star)
print(r3.message)

# %% [markdown]
# ## Many grasps at once
#
# `force_closure_batch` decides $B$ grasps given as arrays `(B, N, d)` through one compiled
# kernel. Take two fingers placed at independent uniformly random angles on a unit disk, normals
# through the centre. If the central angle between them is $\Delta \in [0, \pi]$, the chord
# meets each normal at the angle $a = (\pi - \Delta)/2$, so the grasp is force closure iff
# $a < \arctan\mu$, i.e. $\Delta > \pi - 2\arctan\mu$. Since $\Delta$ is uniform on
# $[0,\pi]$, the probability of force closure is
#
# $$ P = \frac{2\arctan\mu}{\pi}, $$
#
# and by the offset-pinch argument $d^* = \tfrac12(1 - \tan a/\mu)$ for the closed ones.

# %%
rng = np.random.default_rng(7)
B = 5000
angles = rng.uniform(0.0, 2 * np.pi, size=(B, 2))
points = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (B, 2, 2)
normals = -points
batch = cm.force_closure_batch(points, normals, mu=mu, progress=False)
frac = batch.closed.mean()
print(
    f"{B} grasps: force closure in {frac:.4f} of them; 2 atan(mu)/pi = "
    f"{2 * np.arctan(mu) / np.pi:.4f}"
)
print({s.value: n for s, n in batch.counts().items()})

delta = np.abs(np.angle(np.exp(1j * (angles[:, 1] - angles[:, 0]))))  # central angle
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(np.degrees(delta), batch.d_star, ".", ms=1, label="force_closure_batch $d^*$")
dd = np.linspace(0, np.pi, 200)
ax.plot(
    np.degrees(dd),
    np.clip(0.5 * (1 - np.tan((np.pi - dd) / 2) / mu), 0, None),
    "r-",
    lw=1,
    label=r"$\frac{1}{2}(1 - \tan a / \mu)$",
)
ax.set_xlabel("central angle between the fingers (deg)")
ax.set_ylabel("$d^*$")
ax.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## Exercises
#
# 1. **Offset pinch.** Verify the closed form $d^*(h) = \frac12(1 - h/2\mu)$ and the antipodal
#    margin $(2\mu - h)/\sqrt{4 + h^2}$ for $\mu = 0.4$ at a few offsets $h < 2\mu$, and that
#    both vanish (closure lost, not antipodal) for $h > 2\mu$.
# 2. **Monte Carlo.** With `force_closure_batch`, estimate the probability that two random
#    fingers on a disk give force closure for $\mu = 0.6$ and compare it with
#    $2\arctan\mu/\pi$ (within four standard errors). Then check every $d^*$ against
#    $\frac12(1 - \tan a/\mu)$.
# 3. **Give the fingers a second joint.** Replace the one-link fingers of the LP3 example by
#    two-link fingers (links of length 1, bases at $(\mp 1.5, -1)$) touching the same points.
#    Show that LP3 now finds no structural force, so the grasp is force closure.

# %% tags=["solution", "hide-input"]
# Solution 1
for h in (0.0, 0.3, 0.7):
    g = offset_pinch(h, mu=0.4)
    assert np.isclose(cm.force_closure(g).d_star, 0.5 * (1 - h / 0.8), atol=1e-9)
    assert np.isclose(antipodal_margin(*g.contacts), (0.8 - h) / np.hypot(2.0, h))
for h in (0.81, 1.2):
    g = offset_pinch(h, mu=0.4)
    assert not cm.force_closure(g).closed and not cm.is_antipodal(*g.contacts)

# Solution 2
mu6 = 0.6
b6 = cm.force_closure_batch(points, normals, mu=mu6, progress=False)
p = 2 * np.arctan(mu6) / np.pi
assert abs(b6.closed.mean() - p) < 4 * np.sqrt(p * (1 - p) / B)
a = (np.pi - delta) / 2
expected = np.clip(0.5 * (1 - np.tan(a) / mu6), 0.0, None)
assert np.allclose(b6.d_star, expected, atol=1e-6)


# Solution 3: inverse kinematics of a two-link finger (links 1, 1) reaching (dx, dy)
def two_link_angles(dx: float, dy: float) -> list[float]:
    t2 = np.arccos((dx * dx + dy * dy - 2.0) / 2.0)
    t1 = np.arctan2(dy, dx) - np.arctan2(np.sin(t2), 1.0 + np.cos(t2))
    return [t1, t2]


two = [
    cm.PlanarFinger([1.0, 1.0], base=[-1.5, -1.0]),
    cm.PlanarFinger([1.0, 1.0], base=[1.5, -1.0]),
]
th = [two_link_angles(0.5, 1.0), two_link_angles(-0.5, 1.0)]
assert np.allclose(two[0].tip(th[0]), tips[0]) and np.allclose(two[1].tip(th[1]), tips[1])
r_two = cm.force_closure(grasp, finger_jacobians=[f.torque_map(t) for f, t in zip(two, th)])
assert r_two.closed and r_two.lp3_d_star == 0.0
assert not r3.closed and r3.status is cm.ClosureStatus.STRUCTURAL_FORCE
print("all exercise checks passed")
