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
# # 1. Contact frames, contact Jacobians and friction cones
#
# *Course notes, chapter 2, §2.1 (Preliminaries).*
#
# Every model in this course starts from the same three objects: the **contact frame** at a
# point where two bodies touch, the **contact Jacobian** that maps a force in that frame to a
# wrench on the body (and, transposed, a body twist to a contact velocity), and the **friction
# cone** of the forces that Coulomb friction allows. This notebook builds each of them with
# `contactmech` and checks them against formulas derived by hand.

# %%
import matplotlib.pyplot as plt
import numpy as np

import contactmech as cm

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Contact frames
#
# A contact at point $\boldsymbol p$ has a unit normal $\boldsymbol n$ that points **into the
# body it acts on** (the direction in which the contact can push it). In the plane the tangent
# is $\boldsymbol t = \hat{\boldsymbol z} \times \boldsymbol n = (-n_y,\, n_x)$, so $(\boldsymbol
# n, \boldsymbol t)$ is right-handed. (The notes use $\boldsymbol t = (n_y, -n_x)$, which makes
# $(\boldsymbol t, \boldsymbol n)$ right-handed instead; see the errata. We keep the normal
# first everywhere.) In space the frame is $(\boldsymbol n, \boldsymbol t_1, \boldsymbol t_2)$,
# right-handed, with $\boldsymbol t_1$ chosen deterministically from $\boldsymbol n$.

# %%
c = cm.Contact(point=[0.3, 0.1], normal=[-1.0, 1.0], mu=0.5)
print("unit normal n =", c.normal)
print("frame (columns n, t):\n", c.frame())
print("det =", np.linalg.det(c.frame()))

c3 = cm.Contact(point=[0.0, 0.0, 0.2], normal=[0.0, 0.0, -1.0], mu=0.5)
F3 = c3.frame()
print("spatial frame (columns n, t1, t2):\n", F3)
print("t2 == n x t1:", np.allclose(np.cross(F3[:, 0], F3[:, 1]), F3[:, 2]))

# %% [markdown]
# ## The contact Jacobian
#
# A contact-frame force $\boldsymbol f_c = (f_n, f_t)$ is the world force
# $f_n \boldsymbol n + f_t \boldsymbol t$ applied at $\boldsymbol p$. With the lever arm
# $\boldsymbol r = \boldsymbol p - \boldsymbol c$ about the reference point $\boldsymbol c$,
# its wrench $(f_x, f_y, \tau)$ is
#
# $$
# \boldsymbol w = \mathbf J_c \boldsymbol f_c, \qquad
# \mathbf J_c = \begin{bmatrix} \boldsymbol n & \boldsymbol t \\
#   \boldsymbol r \times \boldsymbol n & \boldsymbol r \times \boldsymbol t \end{bmatrix}
# = \begin{bmatrix} n_x & -n_y \\ n_y & n_x \\
#   r_x n_y - r_y n_x & r_x n_x + r_y n_y \end{bmatrix},
# $$
#
# where $\boldsymbol a \times \boldsymbol b = a_x b_y - a_y b_x$ is the planar cross product.
# The same matrix, transposed, maps the body twist $\boldsymbol v = (v_x, v_y, \omega)$ to the
# velocity of the body's material point at the contact, in the contact frame:
# $\boldsymbol v_c = \mathbf J_c^T \boldsymbol v$. This duality is power balance:
# $\boldsymbol w^T \boldsymbol v = \boldsymbol f_c^T \mathbf J_c^T \boldsymbol v =
# \boldsymbol f_c^T \boldsymbol v_c$.

# %%
J = c.jacobian(center=[0.0, 0.0])
print("J_c =\n", J)

n, r = c.normal, c.point
J_hand = np.array(
    [
        [n[0], -n[1]],
        [n[1], n[0]],
        [r[0] * n[1] - r[1] * n[0], r[0] * n[0] + r[1] * n[1]],
    ]
)
assert np.allclose(J, J_hand)

rng = np.random.default_rng(1)
f_c, v = rng.normal(size=2), rng.normal(size=3)
power_body = (J @ f_c) @ v
power_contact = f_c @ c.contact_velocity(v)
print(f"power w.v = {power_body:.12f},  f_c.v_c = {power_contact:.12f}")
assert np.isclose(power_body, power_contact)

# %% [markdown]
# ## Friction cones
#
# Coulomb friction allows any contact force with $|f_t| \le \mu f_n$: a cone about the normal
# of half-angle $\arctan\mu$. In the plane it is exactly the non-negative span of its two edges
# $(1, \pm\mu)$, and exactly the set where $\mathbf F \boldsymbol f_c \ge 0$ with the facet
# matrix
#
# $$
# \mathbf F = \frac{1}{\sqrt{1+\mu^2}} \begin{bmatrix} \mu & 1 \\ \mu & -1 \end{bmatrix}.
# $$
#
# In space the cone $\|(f_{t1}, f_{t2})\| \le \mu f_n$ is round. `contactmech` approximates
# it by an **inscribed** pyramid of $n_g$ generators $(1, \mu\cos\frac{2\pi k}{n_g},
# \mu\sin\frac{2\pi k}{n_g})$, so the pyramid never claims a force that friction cannot
# give; `in_cone` tests membership in the exact cone.

# %%
mu = c.mu
S = cm.cone_generators(cm.ContactModel.HARD, mu, dim=2)
F = cm.cone_facets(cm.ContactModel.HARD, mu, dim=2)
print("generators (columns):\n", S)
print("facets:\n", F)
assert np.allclose(F, np.array([[mu, 1.0], [mu, -1.0]]) / np.sqrt(1 + mu**2))
for f in ([1.0, 0.4], [1.0, 0.6], [1.0, -0.5]):
    print(f, "in cone:", cm.in_cone(np.array(f), cm.ContactModel.HARD, mu), " F f =", F @ f)

# %% [markdown]
# Mapping each generator through the Jacobian gives the contact's **wrench cone**
# $\mathbf J_c \mathbf S$: every wrench this contact can apply to the body.

# %%
W = cm.wrench_cone(c, center=[0.0, 0.0])
print("wrench-cone generators (columns):\n", W)
assert np.allclose(W, J @ S)

# %% [markdown]
# The figure shows the planar contact on a body (its cone of half-angle $\arctan\mu$ points
# into the body) and a spatial cone with its inscribed 8-edge pyramid.

# %%
fig = plt.figure(figsize=(10, 4.5))
ax = fig.add_subplot(1, 2, 1)
square = np.array([[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3], [-0.3, -0.3]])
ax.fill(square[:, 0], square[:, 1], color="0.9", label="body")
# a contact on the body's right face, normal pointing into the body
corner = cm.Contact(point=[0.3, 0.1], normal=[-1.0, 0.0], mu=mu)
p, nn, t = corner.point, corner.normal, corner.frame()[:, 1]
for s in (+1, -1):
    e = (nn + s * mu * t) / np.hypot(1, mu)
    ax.plot([p[0], p[0] + 0.35 * e[0]], [p[1], p[1] + 0.35 * e[1]], color="tab:orange")
ax.annotate("", xy=p + 0.3 * nn, xytext=p, arrowprops={"arrowstyle": "->", "color": "tab:blue"})
ax.annotate("", xy=p + 0.3 * t, xytext=p, arrowprops={"arrowstyle": "->", "color": "tab:green"})
ax.text(*(p + 0.32 * nn), "n", color="tab:blue")
ax.text(*(p + 0.32 * t), "t", color="tab:green")
ax.plot(*p, "ko")
ax.plot(0, 0, "k+", ms=12, label="reference point")
ax.set_aspect("equal")
ax.set_title(f"planar contact, cone half-angle atan({mu}) = {np.degrees(np.arctan(mu)):.1f}°")
ax.legend(loc="lower left", fontsize=8)

ax3 = fig.add_subplot(1, 2, 2, projection="3d")
gens = cm.cone_generators(cm.ContactModel.HARD, mu, dim=3, edges=8)  # (f_n, f_t1, f_t2)
phi = np.linspace(0, 2 * np.pi, 100)
ax3.plot(
    mu * np.cos(phi), mu * np.sin(phi), np.ones_like(phi), color="tab:orange", label="Coulomb cone"
)
ring = np.vstack([gens[1:].T, gens[1:, :1].T])
ax3.plot(ring[:, 0], ring[:, 1], np.ones(len(ring)), color="tab:purple", label="8-edge pyramid")
for g in gens.T:
    ax3.plot([0, g[1]], [0, g[2]], [0, g[0]], color="tab:purple", lw=0.8)
ax3.set_xlabel("$f_{t1}$")
ax3.set_ylabel("$f_{t2}$")
ax3.set_zlabel("$f_n$")
ax3.set_title("spatial cone and inscribed pyramid")
ax3.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## Finger Jacobians
#
# A planar finger with links $l_i$ and relative joint angles $\theta_i$ puts its tip at
# $\boldsymbol p = \sum_i l_i(\cos\phi_i, \sin\phi_i)$, $\phi_i = \theta_1 + \dots + \theta_i$.
# Power balance $\boldsymbol\tau^T\dot{\boldsymbol\theta} = \boldsymbol f^T \dot{\boldsymbol
# p}$ gives the joint torques that produce a tip force $\boldsymbol f$:
# $\boldsymbol\tau = (\partial\boldsymbol p/\partial\boldsymbol\theta)^T \boldsymbol f$ (the
# notes call this matrix $\mathbf J_f$, so $\boldsymbol\tau = \mathbf J_f \boldsymbol f$;
# the errata fix one entry of the notes' two-finger hand).

# %%
finger = cm.PlanarFinger(lengths=[1.0, 0.8], base=[0.0, 0.0])
theta = np.array([0.4, 0.9])
print("tip:", finger.tip(theta))
print("dp/dtheta:\n", finger.jacobian(theta))
# check the Jacobian against finite differences of the forward kinematics
eps = 1e-6
fd = np.column_stack(
    [(finger.tip(theta + eps * e) - finger.tip(theta - eps * e)) / (2 * eps) for e in np.eye(2)]
)
assert np.allclose(fd, finger.jacobian(theta), atol=1e-8)
print("torques for tip force (0, -1):", cm.joint_torques([finger], [theta], [[0.0, -1.0]]))

# %% [markdown]
# ## Exercises
#
# 1. **Lever arms.** Show that the torque row of $\mathbf J_c$ is $(\boldsymbol r \times
#    \boldsymbol n,\ \boldsymbol r \cdot \boldsymbol n)$. Check it with `Contact.jacobian`
#    for a contact at $(2, -1)$ with normal $(0, 1)$ about the reference point $(0.5, 0.5)$.
# 2. **How much does the pyramid lose?** The inscribed $n_g$-edge pyramid reaches the
#    Coulomb cone along its edges, but half-way between two edges its facet is only
#    $\mu\cos(\pi/n_g)$ from the axis. Build the force at that point for $\mu = 0.5$,
#    $n_g = 8$ and check with `cone_facets` that it lies on a facet, while `in_cone` (the
#    exact cone) says it is strictly inside.
# 3. **Torques by hand.** For the finger $l = (1, 1)$ at $\theta = (0, \pi/2)$ pressing
#    with tip force $\boldsymbol f = (0, -1)$, each joint torque is the moment of
#    $\boldsymbol f$ about that joint: $\tau_j = (\boldsymbol p - \boldsymbol o_j) \times
#    \boldsymbol f$. Compute it by hand and compare with `joint_torques`.

# %% tags=["solution", "hide-input"]
# Solution 1: r = p - c = (1.5, -1.5), n = (0, 1): r x n = 1.5, r . n = -1.5.
ex = cm.Contact(point=[2.0, -1.0], normal=[0.0, 1.0], mu=0.3)
Jex = ex.jacobian(center=[0.5, 0.5])
assert np.allclose(Jex[2], [1.5, -1.5])

# Solution 2: the facet between generators k = 0 and k = 1 has its midpoint at angle pi/8.
mu2, ng = 0.5, 8
rho = mu2 * np.cos(np.pi / ng)
f_mid = np.array([1.0, rho * np.cos(np.pi / ng), rho * np.sin(np.pi / ng)])
slack = cm.cone_facets(cm.ContactModel.HARD, mu2, dim=3, edges=ng) @ f_mid
assert abs(slack.min()) < 1e-12  # on a facet of the pyramid
assert cm.in_cone(f_mid, cm.ContactModel.HARD, mu2, tol=0.0)
assert np.hypot(f_mid[1], f_mid[2]) < mu2 * (1 - 0.07)  # 1 - cos(pi/8) = 7.6% short

# Solution 3: tip at (1, 1); joint 1 at (0, 0), joint 2 at (1, 0).
# tau_1 = (1, 1) x (0, -1) = -1, tau_2 = (0, 1) x (0, -1) = 0.
tau = cm.joint_torques([cm.PlanarFinger([1.0, 1.0])], [[0.0, np.pi / 2]], [[0.0, -1.0]])
assert np.allclose(tau, [-1.0, 0.0])
print("all exercise checks passed")
