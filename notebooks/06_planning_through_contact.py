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
# # 6. Planning through contact: balance, pivoting and contact-implicit optimisation
#
# *Course outline, part 3 (Planning for Manipulation): trajectory optimisation through
# contact. Follows the continuation of the notes, "Planning Through Contact: Balancing and
# Pivoting" (contact-force optimisation; its printed example has a sign error, see the
# errata), and Posa, Cantu & Tedrake, "A direct method for trajectory optimization of rigid
# bodies through contact", IJRR 2014. The point mass is the notes' §2.4.1, the replays use
# the Stewart–Trinkle step of §2.4.2 (notebook 4).*
#
# Planning through contact means choosing robot inputs *and* contact forces together, with
# the contact conditions as constraints. We start with a single instant (static balance, a
# QP or an SOCP), chain instants into a quasi-dynamic pivot (still a QP once the path is
# fixed), and end with full dynamics, where the optimiser also chooses when contacts make,
# break, stick and slide (a nonlinear program with complementarity constraints, solved with
# CasADi and IPOPT). Every plan is then replayed in a simulator that knows nothing of it.

# %%
import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np

import contactmech as cm
from contactmech.dynamics import Body, Scene, Shape, StaticGeometry, simulate
from contactmech.planning import (
    PointMassProblem,
    PushProblem,
    contact_implicit_trajopt,
    plan_pivot,
    replay_pivot,
    replay_push,
    static_balance,
)
from contactmech.viz.balance import plot_balance
from contactmech.viz.pivot import plot_pivot
from contactmech.viz.trajectory import plot_trajectory
from contactmech.viz.trajopt import plot_trajopt

np.set_printoptions(precision=6, suppress=True)

# %% [markdown]
# ## Static balance: the least effort that holds an object still
#
# An object touches its environment at contacts with forces $\boldsymbol f$ (contact
# frames) and is held by a robot wrench $\boldsymbol w$ at its centre. It is in equilibrium
# when the contact wrench, the robot's wrench and the external wrench (gravity) cancel, with
# every force inside its friction cone. Among all such pairs, pick the least effort:
#
# $$
# \min_{\boldsymbol f, \boldsymbol w}\ \tfrac12 \boldsymbol w^T \mathbf Q_w \boldsymbol w
#   + \tfrac12 \boldsymbol f^T \mathbf Q_f \boldsymbol f
# \quad\text{s.t.}\quad \mathbf G \boldsymbol f + \boldsymbol w + \boldsymbol w_{ext} = 0,
# \quad \boldsymbol f_i \in K_i .
# $$
#
# In the plane the cones are two half-planes ($|f_t| \le \mu f_n$): a **QP**. In space they
# are second-order cones ($\|(f_{t1}, f_{t2})\| \le \mu f_n$): an **SOCP**. Both go to
# Clarabel.
#
# **The notes' example.** A unit square ($m = 1$, $g = 10$) tilted by 30° rests on its corner
# $\boldsymbol r = -\frac12(1, 1)$ (object frame), $\mu = 0.3$, $\mathbf Q_w = \mathbf Q_f =
# \mathbf I$. In the object frame the contact normal is $(\sin 30°, \cos 30°)$ and gravity
# is $-mg(\cos 30°, \sin 30°, 0)$. (The notes print the torque row as $(r_y, -r_x)$, which
# flips the sign of $\boldsymbol r \times \boldsymbol f$, and report $\boldsymbol x^T
# \boldsymbol x$ rather than $\frac12 \boldsymbol x^T \boldsymbol x$: errata.)

# %%
theta = math.pi / 6
c, s = math.cos(theta), math.sin(theta)
corner = cm.Grasp([cm.Contact([-0.5, -0.5], [s, c], mu=0.3)], name="square on its corner")
w_ext = -10.0 * np.array([c, s, 0.0])
qp = static_balance(corner, w_ext)
print(f"{qp.status.value} by {qp.method}, objective {qp.objective:.8f}")
print("robot wrench w =", qp.wrench, " contact force (f_n, f_t) =", qp.forces[0])
print(f"|f_t| / f_n = {abs(qp.forces[0, 1]) / qp.forces[0, 0]:.6f}: on the cone's edge")

# %% [markdown]
# **By hand.** Eliminating $\boldsymbol w = -(\mathbf G\boldsymbol f + \boldsymbol w_{ext})$
# leaves $\min \frac12\|\mathbf G\boldsymbol f + \boldsymbol w_{ext}\|^2 + \frac12\|
# \boldsymbol f\|^2$ over the cone. Its unconstrained minimiser,
# $(\mathbf G^T\mathbf G + \mathbf I)\boldsymbol f = -\mathbf G^T\boldsymbol w_{ext}$, lies
# outside the cone, so one edge $\boldsymbol f = \alpha \boldsymbol d$ is active, and along
# it the objective is least at
#
# $$
# \alpha = -\frac{(\mathbf G\boldsymbol d)^T \boldsymbol w_{ext}}{\|\mathbf G\boldsymbol d\|^2
#   + \|\boldsymbol d\|^2}, \qquad
# J = \tfrac12\|\boldsymbol w_{ext}\|^2
#   - \tfrac12 \frac{((\mathbf G\boldsymbol d)^T \boldsymbol w_{ext})^2}
#     {\|\mathbf G\boldsymbol d\|^2 + \|\boldsymbol d\|^2}.
# $$

# %%
G = cm.grasp_matrix(corner)
free = np.linalg.solve(G.T @ G + np.eye(2), -G.T @ w_ext)
print("unconstrained f =", free, f" |f_t|/f_n = {abs(free[1]) / free[0]:.3f} > mu")
edge = np.array([1.0, 0.3 * np.sign(free[1])])  # the cone's edge on the side f_t points to
gd = G @ edge
alpha = -(gd @ w_ext) / (gd @ gd + edge @ edge)
objective = 0.5 * w_ext @ w_ext - 0.5 * (gd @ w_ext) ** 2 / (gd @ gd + edge @ edge)
print(f"edge: alpha = {alpha:.8f}, objective {objective:.8f}")
assert np.allclose(qp.forces[0], alpha * edge) and np.isclose(qp.objective, objective)
assert np.isclose(qp.objective, 26.32842333)
fig = plot_balance(corner, w_ext, qp)

# %% [markdown]
# The same square in the plane $z = 0$ of space is an SOCP with the same optimum: the
# circular cone's slice by that plane is the planar cone.

# %%
corner3 = cm.Grasp([cm.Contact([-0.5, -0.5, 0.0], [s, c, 0.0], mu=0.3)])
socp = static_balance(corner3, -10.0 * np.array([c, s, 0.0, 0.0, 0.0, 0.0]))
print(f"{socp.status.value} by {socp.method}, objective {socp.objective:.8f}")
print("w =", socp.wrench, " f =", socp.forces[0])
assert np.isclose(socp.objective, qp.objective, atol=1e-6)

# %% [markdown]
# ## Quasi-dynamic pivoting
#
# To *move* the object, chain balance problems in time. The quasi-dynamic model keeps the
# inertia of one step but not the velocity between steps (each step starts from rest):
#
# $$
# \boldsymbol q_{t+1} = \boldsymbol q_t + h^2 \mathbf M^{-1}\big(\boldsymbol w_t
#   + \textstyle\sum_i \mathbf J_i^T(\boldsymbol q_t)\boldsymbol f_{i,t} - \boldsymbol g\big),
# \qquad \text{corner}(\boldsymbol q_t) = \boldsymbol c .
# $$
#
# A 10 cm cube of 0.5 kg is to turn about its lower-left corner, which must **stick** on the
# table ($\mu = 0.5$), from flat to 45° in 20 steps of 50 ms. With the poses fixed to the
# arc about the corner, the dynamics are linear in $(\boldsymbol w, \boldsymbol f)$ and the
# whole plan is one QP. Each of its steps is the static balance above against the external
# wrench $-\boldsymbol b_t$, $\boldsymbol b_t = \mathbf M(\boldsymbol q_{t+1} -
# \boldsymbol q_t)/h^2 + \boldsymbol g$: gravity plus the step's inertia.

# %%
pivot = plan_pivot([0.1, 0.1], 0.5, math.pi / 4, steps=20, time_step=0.05, mu=0.5)
print(
    f"{pivot.status.value}: objective {pivot.objective:.6f}, corner drift "
    f"{pivot.corner_drift:.1e} m, cone margin {pivot.cone_margin:.3f} N"
)
setup = pivot.setup
b0 = setup.mass_matrix @ (pivot.poses[1] - pivot.poses[0]) / setup.time_step**2
b0 = b0 + setup.gravity_wrench
centre = pivot.poses[0, :2]
table = cm.Grasp([cm.Contact([0.0, 0.0], [0.0, 1.0], mu=0.5)], center=centre)
step0 = static_balance(table, -b0)
print("step 0 of the plan: w =", pivot.wrenches[0], " f =", pivot.forces[0, 0])
print("static balance    : w =", step0.wrench, " f =", step0.forces[0])
assert np.allclose(step0.wrench, pivot.wrenches[0], atol=1e-6)

# %% [markdown]
# Replayed in the quasi-dynamic model — the planned wrenches applied, the table reacting
# with whatever force keeps the corner in place — the block follows the plan:

# %%
replay = replay_pivot(setup, pivot.inputs)
print(
    f"replay: largest pose error {np.abs(replay.poses - pivot.poses).max():.1e}, "
    f"corner drift {replay.residual:.1e} m"
)
plot_pivot(pivot, "pivot a cube with a wrench at its centre")

# %% [markdown]
# Without a robot wrench, a single finger on the right face (3 cm above the centre,
# $\mu_f = 0.6$) must lift the block with friction: three equations in four cone-constrained
# unknowns per step. Its cone is active all the way (margin 0: it lifts with all the friction
# it has).

# %%
finger = plan_pivot(
    [0.1, 0.1],
    0.5,
    math.pi / 4,
    mu=0.5,
    variant="finger",
    finger_point=[0.05, 0.03],
    finger_mu=0.6,
)
print(
    f"{finger.status.value}: objective {finger.objective:.4f}, cone margin "
    f"{finger.cone_margin:.1e} N"
)
plot_pivot(finger, "pivot a cube with one finger")

# %% [markdown]
# ## Contact-implicit trajectory optimisation
#
# With full dynamics the velocity carries over and contacts come and go. Posa et al.
# transcribe the Stewart–Trinkle step (notebook 4) into the constraints of one nonlinear
# program over states, inputs **and** contact impulses: non-penetration
# $\phi(\boldsymbol q) \ge 0$, push-only $\lambda_n \ge 0$, $\phi\lambda_n = 0$, and
# Coulomb friction with its stick/slide complementarity. Complementarity constraints violate
# the regularity that NLP solvers need, so they are relaxed to $a\,b \le \epsilon$ and
# $\epsilon$ is driven from $10^{-2}$ to $10^{-8}$ over warm-started IPOPT solves. The
# optimiser therefore chooses the **contact schedule** itself.
#
# **(a) The point mass** of §2.4.1 on the ground ($m = 1$ kg, $\mu = 0.3$) is pushed by a
# horizontal force $u$ from rest at $x = 0$ to rest at $x = 1$ m in $T = 2$ s, minimising
# $\int u^2\,dt$. While it slides, $m a = u - \mu m g$; the least $\int a^2$ of a rest-to-rest
# move of length $\Delta x$ in time $\tau$ is the cubic, so
# $\int u^2 = (\mu m g)^2\tau + 12 m^2\Delta x^2/\tau^3$, least at
# $\tau^* = \sqrt{6\Delta x/(\mu g)} = 1.43$ s $< T$: the optimum **sticks, slides for
# $\tau^*$ and sticks again**, at cost $\frac43(\mu m g)^2\tau^*$.

# %%
mass_problem = PointMassProblem()
plan_a = contact_implicit_trajopt(mass_problem)
print(f"{plan_a.status.value}: {plan_a.iterations} IPOPT iterations over eps = {plan_a.epsilons}")
print(
    f"objective {plan_a.objective:.5f} N^2 s, closed form {mass_problem.optimal_cost:.5f}"
    f" (tau* = {mass_problem.sliding_time:.4f} s)"
)
print(
    f"re-checked: dynamics {plan_a.dynamics_residual:.1e}, complementarity "
    f"{plan_a.complementarity:.1e}"
)
moving = np.flatnonzero(np.abs(plan_a.states[1:, 2]) > 1e-6)
window = plan_a.times[moving[0]]
plot_trajopt(plan_a, lambda t: mass_problem.reference_input(t, window))

# %% [markdown]
# **Replayed in the simulator.** A 5 cm box of the same mass and friction sits on a floor;
# each interval's planned force is applied as the body's constant force for that interval,
# one Stewart–Trinkle step of the plan's length $h$ each. The simulator knows nothing of the
# plan; it solves its own LCP for the floor's forces.

# %%
h = mass_problem.h
body = Body("mass", Shape.box(0.05, 0.05), mass_problem.mass, position=[0.0, 0.025], mu=0.3)
floor = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.3)
gravity = (0.0, -mass_problem.gravity)
xs = [0.0]
for u in plan_a.inputs[:, 0]:
    body = dataclasses.replace(body, force=(float(u), 0.0))
    run = simulate(Scene((body,), (floor,), timestep=h, duration=h, gravity=gravity))
    pose, twist = run.poses[-1, 0], run.twists[-1, 0]
    body = dataclasses.replace(
        body,
        position=pose[:2],
        angle=float(pose[2]),
        velocity=twist[:2],
        angular_velocity=float(twist[2]),
    )
    xs.append(float(pose[0]))
print(
    f"simulated final x = {xs[-1]:.7f} m, speed {np.hypot(*body.velocity):.1e} m/s "
    f"(plan: {plan_a.states[-1, 0]:.7f} m)"
)
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(plan_a.times, plan_a.states[:, 0], "o", ms=3, label="plan")
ax.plot(plan_a.times, xs, "-", label="Stewart–Trinkle replay")
ax.set_xlabel("t (s)")
ax.set_ylabel("x (m)")
ax.legend()
fig.tight_layout()

# %% [markdown]
# **(b) A finger pushes a box and lets go.** A point finger (a 1 cm circle whose velocity is
# the input, $|u| \le 1$ m/s) starts 10 cm from a 20 cm, 1 kg box ($\mu = 0.4$) and must
# leave it at rest at $x = 0.3$ m, ending at least 2 cm away, with least $\int u^2 dt$ over
# 2 s. Nobody tells the optimiser when to touch the box: it finds approach, push, release.

# %%
push_problem = PushProblem()
plan_b = contact_implicit_trajopt(push_problem)
on = plan_b.schedule[:, 0]
print(
    f"{plan_b.status.value}: objective {plan_b.objective:.5f}, finger in contact on "
    f"{int(on.sum())} of {len(on)} intervals ({plan_b.contact_changes(0)} changes)"
)
print("final state:", dict(zip(plan_b.state_names, plan_b.states[-1].round(6).tolist())))
plot_trajopt(plan_b)

# %% [markdown]
# `replay_push` builds the scene — the box on a floor, the finger a kinematic circle moved
# along its planned path — and simulates it with the same step length:

# %%
scene, traj = replay_push(push_problem, plan_b)
error = np.abs(traj.poses[-1, 0] - plan_b.poses[-1, 0]).max()
print(
    f"replayed box pose {traj.poses[-1, 0]}, planned {plan_b.poses[-1, 0]}: "
    f"{error * 1e3:.2g} mm apart"
)
plot_trajectory(scene, traj, title="the planned push replayed in the simulator")

# %% [markdown]
# ## Exercises
#
# 1. **When friction is enough.** Raise the corner's $\mu$ in the balance example until the
#    unconstrained minimiser $(\mathbf G^T\mathbf G + \mathbf I)^{-1}(-\mathbf G^T
#    \boldsymbol w_{ext})$ lies inside the cone; show that `static_balance` then returns it,
#    and that the objective never increases with $\mu$.
# 2. **Too little friction for the finger.** Show that the finger pivot with $\mu_f = 0.3$
#    is infeasible and that the planner says so with a status (not an exception, not a wrong
#    plan). Then bisect for the smallest $\mu_f$ (to 0.01) that works.
# 3. **Hurry up.** With $T = 1.2$ s $< \tau^*$ the mass has to slide the whole time; show
#    that the optimum is then $(\mu m g)^2 T + 12 m^2\Delta x^2/T^3$ and check
#    `contact_implicit_trajopt(PointMassProblem(duration=1.2, knots=24))` against it (1 %).

# %% tags=["solution", "hide-input"]
# Solution 1
previous = math.inf
for mu in (0.3, 0.5, 0.7, 1.0):
    g_mu = cm.Grasp([cm.Contact([-0.5, -0.5], [s, c], mu=mu)])
    r = static_balance(g_mu, w_ext)
    assert r.success and r.objective <= previous + 1e-9
    previous = r.objective
f_free = np.linalg.solve(G.T @ G + np.eye(2), -G.T @ w_ext)  # G does not depend on mu
assert abs(f_free[1]) < 1.0 * f_free[0]  # inside the cone for mu = 1
assert np.allclose(r.forces[0], f_free, atol=1e-7)


# Solution 2
def finger_pivot(mu_f):
    return plan_pivot(
        [0.1, 0.1],
        0.5,
        math.pi / 4,
        mu=0.5,
        variant="finger",
        finger_point=[0.05, 0.03],
        finger_mu=mu_f,
    )


weak = finger_pivot(0.3)
assert not weak.success and weak.status.value == "infeasible"
low, high = 0.3, 0.6
while high - low > 0.01:
    mid = 0.5 * (low + high)
    low, high = (low, mid) if finger_pivot(mid).success else (mid, high)
print(f"smallest finger friction that pivots the cube: {high:.3f}")
assert finger_pivot(high).success and not finger_pivot(high - 0.01).success

# Solution 3: tau = T is forced (T < tau*), J(T) = (mu m g)^2 T + 12 m^2 dx^2 / T^3
fast = PointMassProblem(duration=1.2, knots=24)
assert fast.sliding_time == 1.2
plan_fast = contact_implicit_trajopt(fast)
closed = (0.3 * 1.0 * fast.gravity) ** 2 * 1.2 + 12 / 1.2**3
assert plan_fast.success and abs(plan_fast.objective - closed) < 0.01 * closed
print("all exercise checks passed")
