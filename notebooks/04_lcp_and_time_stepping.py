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
# # 4. LCPs and Stewart–Trinkle time stepping
#
# *Course notes, chapter 2, §2.4 (Dynamic rigid-body contact mechanics): 2.4.1 the point mass,
# 2.4.2 extended bodies, the linear complementarity formulation and Algorithm 1.*
#
# With inertia back in the picture the contact mode (separating, sticking, sliding) is not
# known in advance: the equations of motion have more unknowns than equations until the mode
# is fixed. The **linear complementarity problem** (LCP) lets a solver choose the mode and the
# contact impulses together. This notebook solves LCPs, looks at when they have solutions,
# and then steps rigid bodies through contact with Stewart and Trinkle's velocity-level LCP.

# %%
import itertools

import matplotlib.pyplot as plt
import numpy as np
from scipy import optimize

import contactmech as cm
from contactmech import lcp
from contactmech.constants import STANDARD_GRAVITY as g
from contactmech.dynamics import Body, Scene, Shape, StaticGeometry, StepSettings, step
from contactmech.viz.trajectory import plot_trajectory

np.set_printoptions(precision=5, suppress=True)

# %% [markdown]
# ## Linear complementarity problems
#
# Given $\mathbf M \in \mathbb R^{n\times n}$ and $\boldsymbol q \in \mathbb R^n$, find
#
# $$
# \boldsymbol z \ge 0, \qquad \boldsymbol w = \mathbf M\boldsymbol z + \boldsymbol q \ge 0,
# \qquad \boldsymbol z^T\boldsymbol w = 0 \qquad
# (\text{written } 0 \le \boldsymbol z \perp \mathbf M\boldsymbol z + \boldsymbol q \ge 0).
# $$
#
# Each index has $z_i = 0$ or $w_i = 0$: choosing which is choosing one of $2^n$
# **complementary bases**, and a basis gives a solution when the linear system it leaves has a
# non-negative answer. The KKT conditions of the bound-constrained QP
# $\min_{\boldsymbol x \ge 0} \frac12\boldsymbol x^T\mathbf Q\boldsymbol x +
# \boldsymbol c^T\boldsymbol x$ are exactly $\mathrm{LCP}(\mathbf Q, \boldsymbol c)$.

# %%
M = np.array([[2.0, 1.0], [1.0, 2.0]])
q = np.array([-1.0, -1.0])
res = lcp.solve(M, q)
print(
    res.status.value, "z =", res.z, "w =", res.w, "residual =", res.residual, "method =", res.method
)

# %% [markdown]
# Seen in $\boldsymbol q$-space, $\boldsymbol w - \mathbf M\boldsymbol z = \boldsymbol q$ says
# that $\boldsymbol q$ is a non-negative combination of the columns $\boldsymbol e_i$ (where
# $w_i$ is basic) and $-\mathbf M_{:,i}$ (where $z_i$ is basic). The $2^n$ **complementary
# cones** of these columns cover the plane exactly once when $\mathbf M$ is a P-matrix (all
# principal minors positive: a unique solution for every $\boldsymbol q$); otherwise some
# $\boldsymbol q$ lie in no cone (no solution) or in several.


# %%
def draw_cones(ax, M, title):
    for k, basis in enumerate(itertools.product((0, 1), repeat=2)):
        cols = [np.eye(2)[:, i] if b == 0 else -M[:, i] for i, b in enumerate(basis)]
        far = [20 * col / np.linalg.norm(col) for col in cols]  # the axes clip the cone
        tri = np.array([[0, 0], far[0], far[1]])
        name = ", ".join(("w" if b == 0 else "z") + str(i + 1) for i, b in enumerate(basis))
        ax.fill(tri[:, 0], tri[:, 1], alpha=0.3, color=f"C{k}", label=name)
    ax.set_xlim(-3, 3)
    ax.set_ylim(-3, 3)
    ax.set_aspect("equal")
    ax.set_xlabel("$q_1$")
    ax.set_ylabel("$q_2$")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper right", title="basic variables", title_fontsize=7)


M_bad = np.array([[-1.0, 0.0], [0.0, 1.0]])
fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
draw_cones(axes[0], M, "P-matrix: the cones tile the plane")
draw_cones(axes[1], M_bad, "M = diag(-1, 1): $q_1 > 0$ covered twice, $q_1 < 0$ missed")
axes[0].plot(*q, "k*", ms=10)
axes[1].plot(-1, 1, "k*", ms=10)
fig.tight_layout()

# %% [markdown]
# With $\mathbf M = \operatorname{diag}(-1, 1)$ and $q_1 = -1$, $w_1 = -z_1 - 1 < 0$ for every
# $z_1 \ge 0$: no solution. The solver says so rather than returning a wrong answer.

# %%
bad = lcp.solve(M_bad, [-1.0, 1.0])
print(bad.success, bad.status.value)
print(bad.message)

# %% [markdown]
# Lemke's complementary pivoting solves any LCP with a P-matrix (and many more), but not
# always quickly: on Murty's upper-triangular example it makes $2^n$ pivots (Murty 1988,
# §6.1).

# %%
sizes = np.arange(2, 11)
pivots = [
    lcp.solve(lcp.murty_problem(n).M, lcp.murty_problem(n).q, method="lemke").iterations
    for n in sizes
]
print(dict(zip(sizes.tolist(), pivots)))
assert pivots == [2**n for n in sizes]

# %% [markdown]
# ## The point mass: modes in closed form
#
# A point mass on the ground with external force $(f_x, f_y)$ has normal force
# $f_n = mg - f_y$ (errata: not $|f_y|$). At rest it **sticks** if $|f_x| \le \mu f_n$;
# otherwise it **slides** with friction $-\mu f_n\,\mathrm{sign}(f_x)$; it **separates** when
# $f_n \le 0$.

# %%
for fx, fy in ((3.0, 0.0), (6.0, 0.0), (3.0, 12.0)):
    pm = cm.dynamics.point_mass([fx, fy], mass=1.0, mu=0.5, velocity=[0.0, 0.0])
    print(
        f"f = ({fx}, {fy}): {pm.mode.value:10s} a = {pm.acceleration}, "
        f"f_t = {pm.friction_force:.3f}, f_n = {pm.normal_force:.3f}"
    )

# %% [markdown]
# ## Stewart–Trinkle: one LCP per time step
#
# Discretise with step $h$ and unknown **impulses**: normal $c_n$, friction $\boldsymbol\beta$
# along the directions $\mathbf D = [\boldsymbol t, -\boldsymbol t]$ (exact in the plane), and
# a slack $\lambda$ (the sliding speed). With the free velocity $\boldsymbol v^* =
# \boldsymbol v + h\mathbf M^{-1}\boldsymbol f_e$ and $\boldsymbol v^+ = \boldsymbol v^* +
# \mathbf M^{-1}(\mathbf J_n^T c_n + \mathbf D\boldsymbol\beta)$, the complementarity
# conditions
#
# $$
# 0 \le c_n \perp \mathbf J_n\boldsymbol v^+ \ge 0, \qquad
# 0 \le \boldsymbol\beta \perp \lambda\boldsymbol e + \mathbf D^T\boldsymbol v^+ \ge 0,
# \qquad 0 \le \lambda \perp \mu c_n - \boldsymbol e^T\boldsymbol\beta \ge 0
# $$
#
# form one LCP (the notes' printed matrix is garbled; the errata give it):
#
# $$
# \begin{bmatrix}
#  \mathbf J_n\mathbf M^{-1}\mathbf J_n^T & \mathbf J_n\mathbf M^{-1}\mathbf D & 0\\
#  \mathbf D^T\mathbf M^{-1}\mathbf J_n^T & \mathbf D^T\mathbf M^{-1}\mathbf D & \boldsymbol e\\
#  \mu & -\boldsymbol e^T & 0 \end{bmatrix}
# \begin{bmatrix} c_n\\ \boldsymbol\beta\\ \lambda\end{bmatrix} +
# \begin{bmatrix}\mathbf J_n\boldsymbol v^*\\ \mathbf D^T\boldsymbol v^*\\ 0\end{bmatrix}.
# $$
#
# It is not symmetric, so Lemke's method (not projected Gauss–Seidel) solves it. Then the
# position update uses the **new** velocity, $\boldsymbol q^+ = \boldsymbol q + h\boldsymbol
# v^+$ (errata: with $\boldsymbol v$ as printed, bodies sink). For a point mass $m$ sliding
# at $v_x > 0$ on the ground: $\mathbf J_n = (0, 1)$, $\boldsymbol t = (1, 0)$.

# %%
m, h, mu, vx = 1.0, 0.01, 0.5, 1.0
v_star = np.array([vx, -g * h])
Jn, t = np.array([0.0, 1.0]), np.array([1.0, 0.0])
D = np.column_stack([t, -t])
Minv = np.eye(2) / m
A = np.zeros((4, 4))
A[0, 0] = Jn @ Minv @ Jn
A[0, 1:3] = Jn @ Minv @ D
A[1:3, 0] = D.T @ Minv @ Jn
A[1:3, 1:3] = D.T @ Minv @ D
A[1:3, 3] = 1.0
A[3, :3] = [mu, -1.0, -1.0]
b = np.concatenate([[Jn @ v_star], D.T @ v_star, [0.0]])
sol = lcp.solve(A, b, method="lemke")
c_n, beta, lam = sol.z[0], sol.z[1:3], sol.z[3]
v_plus = v_star + Minv @ (Jn * c_n + D @ beta)
print("LCP matrix:\n", A)
print(f"c_n = {c_n:.6f} (m g h = {m * g * h:.6f}), beta = {beta}, lambda = {lam:.6f}")
print("v+ =", v_plus, "  closed form (sliding): v_x - mu g h =", vx - mu * g * h)
assert np.allclose(v_plus, [vx - mu * g * h, 0.0])

# %% [markdown]
# `contactmech.dynamics.step` builds exactly this LCP from the contacts it detects (a box on
# the ground touches at its two bottom corners) and gives the same velocity.

# %%
ground = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=mu)
box = Body("box", Shape.box(0.2, 0.1), m, position=(0.0, 0.05), velocity=(vx, 0.0), mu=mu)
out = step([box], [ground], StepSettings(timestep=h), np.array([box.pose]), np.array([box.twist]))
print("contacts:", len(out.contacts), " modes:", [md.value for md in out.modes])
print("twist after one step:", out.twists[0])
assert np.allclose(out.twists[0], [vx - mu * g * h, 0.0, 0.0])

# %% [markdown]
# ## Simulation (Algorithm 1)
#
# `simulate` repeats detect → build → solve → integrate. A box launched at $v_0$ slides with
# deceleration $\mu g$ and stops after $t_s = v_0/(\mu g)$, having travelled
# $v_0^2/(2\mu g)$; on an incline of angle $\alpha$ with $\tan\alpha > \mu$ it slides down with
# acceleration $g(\sin\alpha - \mu\cos\alpha)$, and with $\tan\alpha \le \mu$ it stays put.

# %%
v0 = 1.0
scene = Scene(
    (Body("box", Shape.box(0.2, 0.1), 1.0, position=(0.0, 0.05), velocity=(v0, 0.0), mu=mu),),
    (ground,),
    timestep=0.002,
    duration=0.4,
)
traj = cm.simulate(scene)
x = traj.poses[:, 0, 0]
ts = v0 / (mu * g)
x_closed = np.where(
    traj.times < ts, v0 * traj.times - 0.5 * mu * g * traj.times**2, v0**2 / (2 * mu * g)
)
print(
    f"stopped at x = {x[-1]:.5f} m; closed form {v0**2 / (2 * mu * g):.5f} m; "
    f"LCP failures {traj.lcp_failures}, deepest penetration {traj.max_penetration:.2e} m"
)
assert abs(x[-1] - v0**2 / (2 * mu * g)) < 0.02 * v0**2 / (2 * mu * g)

fig, axes = plt.subplots(1, 3, figsize=(12, 3.3))
axes[0].plot(traj.times, x, label="simulate")
axes[0].plot(traj.times, x_closed, "--", label="closed form")
axes[0].set_ylabel("x (m)")
axes[1].plot(traj.times, traj.twists[:, 0, 0])
axes[1].set_ylabel("$v_x$ (m/s)")
axes[2].plot(traj.times, traj.energy - traj.energy[-1])
axes[2].set_ylabel("energy above final (J)")
for ax in axes:
    ax.set_xlabel("t (s)")
axes[0].legend(fontsize=8)
fig.suptitle(f"a box sliding to rest, mu = {mu}")
fig.tight_layout()


# %%
def incline(alpha: float, mu: float, duration: float = 0.5):
    n = np.array([-np.sin(alpha), np.cos(alpha)])
    body = Body("box", Shape.box(0.2, 0.1), 1.0, position=tuple(0.05 * n), angle=alpha, mu=mu)
    sc = Scene(
        (body,),
        (StaticGeometry.halfplane((0.0, 0.0), tuple(n), mu=mu),),
        timestep=0.002,
        duration=duration,
    )
    tr = cm.simulate(sc)
    return sc, tr, float(np.hypot(*(tr.poses[-1, 0, :2] - tr.poses[0, 0, :2])))


alpha = np.radians(20)
for mu_i in (0.5, 0.2):
    sc, tr, dist = incline(alpha, mu_i)
    a = max(0.0, g * (np.sin(alpha) - mu_i * np.cos(alpha)))
    print(
        f"mu = {mu_i} (tan alpha = {np.tan(alpha):.3f}): moved {dist:.5f} m in 0.5 s, "
        f"closed form {0.5 * a * 0.25:.5f} m"
    )
    assert abs(dist - 0.5 * a * 0.25) < 0.01 * 0.5 * g * 0.25

fig = plot_trajectory(
    sc, tr, title=f"a box sliding down a {np.degrees(alpha):.0f}° incline, mu = {mu_i}"
)
fig  # noqa: B018 -- display it (the figure is made without pyplot)

# %% [markdown]
# ## Exercises
#
# 1. **Bases by hand.** Solve $\mathrm{LCP}(\mathbf M, \boldsymbol q)$ with
#    $\mathbf M = \begin{bmatrix}2 & 1\\1 & 2\end{bmatrix}$, $\boldsymbol q = (-1, 2)$ by
#    trying all four complementary bases; confirm that exactly one works (a P-matrix) and that
#    `lcp.solve` finds it. Then check that it minimises
#    $\frac12\boldsymbol x^T\mathbf M\boldsymbol x + \boldsymbol q^T\boldsymbol x$ over
#    $\boldsymbol x \ge 0$ (e.g. with `scipy.optimize.minimize` and bounds).
# 2. **A disk spins up.** A uniform disk ($I = mr^2/2$) launched at $v_0$ without spin slides
#    while friction $\mu m g$ slows it and spins it up. Show that it rolls from
#    $t = v_0/(3\mu g)$ on, at $v = 2v_0/3$, and check with `simulate`.
# 3. **Bounces.** A ball dropped from rest with its bottom at height $H$ onto ground with
#    restitution $e$ rises back to $e^2 H$ (Newton's law $v^+ = -e v^-$). Check it with
#    `simulate` for $H = 1$ m, $e = 0.8$ (to 1%).

# %% tags=["solution", "hide-input"]
# Solution 1: bases (z1, z2 basic / w basic); only "z1 basic, w2 basic" works:
# w1 = 0 -> z1 = 1/2, w2 = z1 + 2 = 5/2.
M1, q1 = np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-1.0, 2.0])
found = []
for basis in itertools.product((False, True), repeat=2):  # True: z_i basic (w_i = 0)
    idx = [i for i in range(2) if basis[i]]
    z = np.zeros(2)
    if idx:
        z[idx] = np.linalg.solve(M1[np.ix_(idx, idx)], -q1[idx])
    w = M1 @ z + q1
    if np.all(z >= -1e-12) and np.all(w >= -1e-12):
        found.append(z)
assert len(found) == 1 and np.allclose(found[0], [0.5, 0.0])
r1 = lcp.solve(M1, q1)
assert r1.success and np.allclose(r1.z, found[0])
qp = optimize.minimize(
    lambda x: 0.5 * x @ M1 @ x + q1 @ x,
    np.ones(2),
    jac=lambda x: M1 @ x + q1,
    bounds=[(0, None)] * 2,
)
assert np.allclose(qp.x, r1.z, atol=1e-6)

# Solution 2: dv/dt = -mu g, r domega/dt = mu g m r^2 / I = 2 mu g; rolling when
# v0 - mu g t = 2 mu g t.
r_disk = 0.05
disk = Body("disk", Shape.circle(r_disk), 1.0, position=(0.0, r_disk), velocity=(v0, 0.0), mu=mu)
tr2 = cm.simulate(Scene((disk,), (ground,), timestep=0.001, duration=0.1))
t_roll = v0 / (3 * mu * g)
late = tr2.times > t_roll + 0.01
assert np.allclose(tr2.twists[late, 0, 0], 2 * v0 / 3, rtol=1e-3)
assert np.allclose(-tr2.twists[late, 0, 2] * r_disk, 2 * v0 / 3, rtol=1e-3)  # v = -omega r

# Solution 3
H, e = 1.0, 0.8
ball = Body("ball", Shape.circle(0.05), 1.0, position=(0.0, H + 0.05), mu=mu, restitution=e)
floor = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=mu, restitution=e)
tr3 = cm.simulate(Scene((ball,), (floor,), timestep=0.001, duration=1.2))
t_impact = np.sqrt(2 * H / g)
after = tr3.times > t_impact + 0.01
apex = tr3.poses[after, 0, 1].max() - 0.05
print(f"rebound height {apex:.4f} m, e^2 H = {e * e * H:.4f} m")
assert abs(apex - e * e * H) < 0.01 * e * e * H
print("all exercise checks passed")
