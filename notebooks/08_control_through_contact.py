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
# # 8. Control through contact
#
# *Course outline, part 4 (control through contact). The notes' chapter 2 has no control
# section; we use its §2.1 (joint torques from contact forces, $\boldsymbol\tau =
# \mathbf J^T\boldsymbol f$) and follow Lynch & Park, *Modern Robotics* (2017), §11.4–11.6;
# Khatib, "A unified approach for motion and force control of robot manipulators: the
# operational space formulation", IEEE J. Robotics and Automation 1987; Hogan, "Impedance
# control: an approach to manipulation", ASME JDSMC 1985; Raibert & Craig, "Hybrid
# position/force control of manipulators", ASME JDSMC 1981; and Ijspeert et al.,
# "Dynamical movement primitives", Neural Computation 2013.*
#
# Notebooks 4 and 6 simulated and planned *bodies*. Here a two-link arm moves in the same
# Stewart–Trinkle simulator, with rigid walls and exact Coulomb friction, and a controller
# decides its joint torques from what it measures. We go from moving in free space to
# pressing on a wall, sliding along it with a chosen force, switching controllers at
# contact, and finally wiping a floor along a motion learnt from one demonstration.
#
# Every run here is also a scene file the command line simulates, with the controller as
# one entry of its robot (`docs/file-formats.md`, *Controllers*): `contactmech simulate
# src/contactmech/examples/scene_impedance_wall.yaml --plot wall.png`, and likewise
# `scene_hybrid_wall.yaml`, `scene_mode_schedule.yaml` and `scene_dmp_wipe.yaml`.

# %%
import math

import numpy as np

from contactmech.control import (
    DMP,
    ForceControl,
    HybridControl,
    Impedance,
    JointPD,
    Mode,
    ModeSchedule,
    Reference,
    TaskSpace,
    Until,
    dmp_reference,
)
from contactmech.dynamics import Link, PlanarArm, Robot, Scene, StaticGeometry, simulate
from contactmech.viz.control import plot_control_run
from contactmech.viz.dmp import plot_dmp
from contactmech.viz.robots import plot_robot_panels

np.set_printoptions(precision=4, suppress=True)
GRAVITY = np.array([0.0, -9.81])
H = 0.01  # the simulator's step (s); every controller runs at 100 Hz

# %% [markdown]
# ## The arm
#
# Two uniform links of 1 m and 1 kg, capsules 5 cm wide, starting at
# $\boldsymbol q = (0, \pi/2)$: the elbow at $(1, 0)$, the end effector at $(1, 1)$. Its
# Jacobian there is $\mathbf J = \begin{pmatrix} -1 & -1 \\ 1 & 0 \end{pmatrix}$ and its
# gravity torques, each link's weight at its midpoint,
#
# $$
# g_1 = g\left(m_1\tfrac{l_1}{2}\cos q_1 + m_2\bigl(l_1\cos q_1 + \tfrac{l_2}{2}
# \cos(q_1+q_2)\bigr)\right) = 1.5\,g = 14.715\ \mathrm{N\,m},\qquad
# g_2 = g\,m_2\tfrac{l_2}{2}\cos(q_1+q_2) = 0 .
# $$

# %%
arm = PlanarArm(
    "arm", links=(Link(1.0, 1.0, mu=0.3), Link(1.0, 1.0, mu=0.3)), q0=[0.0, math.pi / 2]
)
print("end effector (x, y, phi):", arm.end_effector(arm.q0))
print("J(q0) =\n", arm.jacobian(arm.q0))
print("g(q0) =", arm.gravity_torques(arm.q0, GRAVITY))


def run(controller, static=(), duration=1.5, timestep=H):
    """Simulate the arm under ``controller``; the scene and the arm's time series."""
    scene = Scene((), static, robots=[Robot(arm, controller)], timestep=timestep, duration=duration)
    traj = simulate(scene)
    assert traj.status.name == "SOLVED", traj.message
    return scene, traj, traj.robots["arm"]


# %% [markdown]
# ## Joint PD with gravity compensation
#
# $\boldsymbol\tau = \mathbf K_p(\boldsymbol q_d - \boldsymbol q) - \mathbf K_d\dot{\boldsymbol
# q} + \boldsymbol g(\boldsymbol q)$ (*Modern Robotics* §11.4.1). With the gravity term the
# set point is globally asymptotically stable (Takegaki & Arimoto 1981). Without it the arm
# sags to where the spring balances its weight, $\mathbf K_p(\boldsymbol q_d - \boldsymbol
# q_{ss}) = \boldsymbol g(\boldsymbol q_{ss})$ — an implicit closed form we can check at
# the end of the run.

# %%
q_d = np.array([0.5, 1.0])
runs_pd = {}
for compensate in (True, False):
    pd = JointPD(arm, GRAVITY, kp=50.0, kd=10.0, target=q_d, gravity_compensation=compensate)
    runs_pd[compensate] = run(pd, duration=2.0)
q_end = runs_pd[True][2].q[-1]
print(f"with gravity compensation:    q(2 s) = {q_end}, q_d - q = {q_d - q_end}")
q_sag = runs_pd[False][2].q[-1]
balance = 50.0 * (q_d - q_sag) - arm.gravity_torques(q_sag, GRAVITY)
print(f"without gravity compensation: q(2 s) = {q_sag}, K_p (q_d - q) - g(q) = {balance} N m")
scene, traj, _ = runs_pd[False]
plot_robot_panels(scene, traj, title="joint PD without gravity compensation: it sags")

# %% [markdown]
# ## Task-space control
#
# Joint gains give the end effector a curved path and a response that depends on the
# configuration. The operational-space law (Khatib 1987)
#
# $$
# \boldsymbol a^* = \ddot{\boldsymbol x}_d + \mathbf K_p(\boldsymbol x_d - \boldsymbol x) +
# \mathbf K_d(\dot{\boldsymbol x}_d - \dot{\boldsymbol x}),\qquad
# \boldsymbol\tau = \mathbf J^T\boldsymbol\Lambda(\boldsymbol a^* - \dot{\mathbf J}\dot{\boldsymbol
# q}) + \mathbf C\dot{\boldsymbol q} + \boldsymbol g,\qquad
# \boldsymbol\Lambda = (\mathbf J\mathbf M^{-1}\mathbf J^T)^{-1},
# $$
#
# makes the closed loop exactly $\ddot{\boldsymbol x} = \boldsymbol a^*$. With $K_d =
# 2\sqrt{K_p}$ the error to a fixed target is critically damped, $\boldsymbol e(t) =
# \boldsymbol e_0(1 + \omega t)e^{-\omega t}$, $\omega = \sqrt{K_p}$, and the end effector
# moves on the *straight line* to the target. The simulator integrates semi-implicitly with
# $h = 10$ ms, so we expect agreement to about $\omega h = 5\,\%$ of the error per unit time.

# %%
target = np.array([1.2, 0.8])
_, traj, ts = run(TaskSpace(arm, GRAVITY, kp=25.0, kd=10.0, target=target), duration=1.5)
e0 = target - ts.ee_pose[0, :2]
closed = target - e0 * ((1 + 5.0 * traj.times) * np.exp(-5.0 * traj.times))[:, None]
deviation = np.max(np.linalg.norm(ts.ee_pose[:, :2] - closed, axis=1)) / np.linalg.norm(e0)
moved = ts.ee_pose[:, :2] - ts.ee_pose[0, :2]
off_line = np.max(np.abs(moved[:, 0] * e0[1] - moved[:, 1] * e0[0])) / (e0 @ e0)
print(f"largest deviation from the closed form: {deviation:.2%} of |e0|")
print(f"largest distance from the straight line: {off_line:.2%} of |e0|")
fig = plot_control_run(
    traj.times,
    ts.ee_pose[:, :2],
    traj.times[:-1],
    ts.contact_force,
    np.array([1.0, 0.0]),
    reference=(traj.times, closed),
    title="task-space PD: the closed form (dashed) and the simulated arm",
)

# %% [markdown]
# ## Impedance control against a wall
#
# Impedance control (Hogan 1985) does not servo a position; it makes the end effector
# behave like a spring and damper attached to $\boldsymbol x_d$:
# $\boldsymbol F = \mathbf K(\boldsymbol x_d - \boldsymbol x) - \mathbf D\dot{\boldsymbol x}$,
# $\boldsymbol\tau = \mathbf J^T\boldsymbol F + \boldsymbol g$. Commanded 5 cm *behind* a
# rigid wall at $x = 1.1$ m, the capsule's tip stops the end-effector point at
# $x_w = 1.1 - 0.025$ m, and at rest the wall pushes back with exactly the spring force,
#
# $$
# f = K(x_d - x_w) = 100 \times 0.05 = 5\ \mathrm N.
# $$
#
# (Against an elastic wall of stiffness $k_e$ the two springs in series settle at $x_{ss} =
# (K x_d + k_e x_w)/(K + k_e)$; our walls are rigid, $k_e \to \infty$.)

# %%
wall = StaticGeometry.halfplane([1.1, 0.0], [-1.0, 0.0], mu=0.3)
x_w = 1.1 - 0.025
impedance = Impedance(arm, GRAVITY, stiffness=100.0, damping=20.0, target=[x_w + 0.05, 1.0])
_, traj, imp = run(impedance, [wall])
print(f"end effector at rest: {imp.ee_pose[-1, :2]}; wall force {-imp.contact_force[-1]} N")
fig = plot_control_run(
    traj.times,
    imp.ee_pose[:, :2],
    traj.times[:-1],
    imp.contact_force,
    np.array([1.0, 0.0]),
    target_force=5.0,
    segments=[(np.array([1.1, 0.6]), np.array([1.1, 1.3]))],
    title="impedance control pressing on a rigid wall",
)

# %% [markdown]
# ## Explicit force control
#
# To apply a *chosen* force, servo the measured one (Whitney 1987; *Modern Robotics*
# §11.5): along the pushing direction $\boldsymbol n$,
# $\boldsymbol F = \boldsymbol n\,(f_d + k_p e + k_i\!\int e\,dt) - \mathbf D\dot{\boldsymbol x}$,
# $e = f_d - f_m$, with the feed-forward $f_d$ mapped to torques by $\mathbf J^T$. Against a
# *rigid* wall the measured force answers the command within one controller period, so
# the proportional part alone is the map $e_{k+1} = -k_p e_k$: it converges only for
# $k_p < 1$. Watch the error alternate in sign and shrink by $k_p$ per step, with the
# integral switched off; at $k_p = 1.5$ the force would have to go negative, and the end
# effector leaves the wall instead.

# %%
touching = StaticGeometry.halfplane([1.0 + 0.025 + 1e-4, 0.0], [-1.0, 0.0], mu=0.3)
for k_p in (0.5, 0.9, 1.5):
    push = ForceControl(arm, GRAVITY, direction=[1.0, 0.0], force=10.0, kp=k_p, ki=0.0)
    _, _, fc = run(push, [touching], duration=0.1)
    print(f"k_p = {k_p}: error f_d - f_m over the first steps", 10.0 + fc.contact_force[:8, 0])

# %% [markdown]
# ## Hybrid position–force control and the decoupling term
#
# Raibert & Craig split the task frame into *force-controlled* directions (the wall's
# normal) and *position-controlled* ones (along the wall) with a selection matrix
# $\mathbf S$: $\boldsymbol F = \mathbf R\,(\mathbf S\tilde{\boldsymbol F}_{pos} + (\mathbf I -
# \mathbf S)\tilde{\boldsymbol F}_{force})$. Here the arm presses on the wall with 10 N and
# slides down it 30 cm along a ramp. Kinetic friction, $\mu f_n = 3$ N, resists the slide
# and would leave a PD servo up to $\mu f_n/K$ short; a position integral removes that.
#
# The arm's dynamics couple the two axes: its task acceleration is $\ddot{\tilde{\boldsymbol
# x}} = \mathbf G(\tilde{\boldsymbol F} + \tilde{\boldsymbol f}_c) + \boldsymbol b$, with
# $\mathbf G = \mathbf R^T\mathbf J\mathbf M^{-1}\mathbf J^T\mathbf R$ the inverse
# operational-space inertia. Against a rigid wall $\ddot{\tilde x}_c = 0$ along the force
# axis $c$, so the contact force there is $\tilde f_{c,c} = -\tilde F_c -
# G_{cc}^{-1}(G_{cp}(\tilde F_p + \tilde f_{c,p}) + b_c)$: whatever the tangential axis
# $p$ does *leaks into the normal force* unless $G_{cp} = 0$. The **decoupling** term adds
# $-G_{cc}^{-1}(G_{cp}(\tilde F_p + \tilde f_{c,p}) + b_c)$ to the force command, cancelling
# the leak. We run the slide with and without it.


# %%
def coupling(a, q, c):
    """G_cp / G_cc of arm ``a`` at ``q``, force axis ``c`` of the world frame (0: x, 1: y)."""
    jac = a.jacobian(q)
    g_inv = jac @ np.linalg.solve(a.mass_matrix(q), jac.T)
    return g_inv[c, 1 - c] / g_inv[c, c]


ramp = Reference.path([0.3, 1.5], [[x_w, 1.0], [x_w, 0.7]])
slides = {}
for decouple in (False, True):
    hybrid = HybridControl(
        arm,
        GRAVITY,
        selection=[0, 1],  # task x (the wall normal): force; task y: position
        force=[10.0, 0.0],
        stiffness=400.0,
        damping=40.0,
        reference=ramp,
        position_ki=2000.0,
        position_integral_limit=5.0,
        decoupling=decouple,
    )
    slides[decouple] = run(hybrid, [wall], duration=2.4)
for decouple, (_, traj, hy) in slides.items():
    normal = -hy.contact_force[:, 0]
    moving = (traj.times[:-1] > 0.35) & (traj.times[:-1] < 1.5)
    sliding = moving & (np.abs(np.diff(hy.ee_pose[:, 1])) / H > 0.05)
    print(
        f"decoupling {decouple!s:5s}: f_n over the slide {normal[moving].min():.3f} .. "
        f"{normal[moving].max():.3f} N; final f_n {normal[-1]:.3f} N, y {hy.ee_pose[-1, 1]:.4f} m"
    )
    ratio = np.median(hy.contact_force[sliding, 1] / normal[sliding])
    print(f"  f_t / f_n while sliding: {ratio:.4f}")
_, traj, hy = slides[True]
print(f"G_cp / G_cc from {coupling(arm, hy.q[0], 0):+.3f} to {coupling(arm, hy.q[-1], 0):+.3f}")
fig = plot_control_run(
    traj.times,
    hy.ee_pose[:, :2],
    traj.times[:-1],
    hy.contact_force,
    np.array([1.0, 0.0]),
    target_force=10.0,
    reference=(ramp.times, ramp.positions),
    segments=[(np.array([1.1, 0.55]), np.array([1.1, 1.15]))],
    title="hybrid control: 10 N on the wall while sliding down it",
)

# %% [markdown]
# The friction ratio while sliding is $\mu = 0.3$ to four digits: the simulator's Coulomb
# friction is exact. On this wall the arm's $|G_{cp}/G_{cc}|$ stays near 0.1, so the leak is
# small and the decoupling term changes little; on the wipe below it matters.
#
# ## A mode schedule
#
# Real tasks string controllers together at contact events: approach in impedance control,
# switch to force control at the first measured contact, press for half a second, release.
# A `ModeSchedule` runs `Mode`s in order, each until its `Until` condition holds. The switch
# on contact comes one controller call after the first contact impulse (the controller
# measures step $i$'s contact before step $i+1$).

# %%
schedule = ModeSchedule(
    [
        Mode(
            "approach",
            Impedance(arm, GRAVITY, stiffness=100.0, damping=20.0, target=[1.2, 1.0]),
            Until(contact=True),
        ),
        Mode(
            "press",
            ForceControl(arm, GRAVITY, direction=[1.0, 0.0], force=5.0),
            Until(duration=0.5),
        ),
        Mode(
            "release",
            Impedance(arm, GRAVITY, stiffness=100.0, damping=20.0, target=[0.9, 1.0]),
        ),
    ]
)
_, traj, sch = run(schedule, [wall])
first_contact = traj.times[int(np.argmax(sch.in_contact))]
print(f"first contact impulse over the step from t = {first_contact:.2f} s")
print("modes:", schedule.modes, "switch times:", schedule.switch_times)
fig = plot_control_run(
    traj.times,
    sch.ee_pose[:, :2],
    traj.times[:-1],
    sch.contact_force,
    np.array([1.0, 0.0]),
    target_force=5.0,
    segments=[(np.array([1.1, 0.7]), np.array([1.1, 1.3]))],
    switch_times=schedule.switch_times,
    modes=schedule.modes,
    title="a mode schedule: approach, press, release",
)

# %% [markdown]
# ## A DMP learnt from a demonstration drives the wipe
#
# A dynamic movement primitive (Ijspeert et al. 2013) is a critically damped spring to the
# goal $g$ plus a learnt forcing term, per dimension,
#
# $$
# \tau\dot z = \alpha_z(\beta_z(g - y) - z) + f(x),\qquad \tau\dot y = z,\qquad
# \tau\dot x = -\alpha_x x,\qquad
# f(x) = \frac{\sum_i\psi_i(x)w_i}{\sum_i\psi_i(x)}\,x\,(g - y_0).
# $$
#
# The weights $w_i$ are fitted to one demonstration. Because $f$ carries the factor
# $(g - y_0)$ and $\tau$ is the duration, a rollout to a new start and goal is the
# demonstration mapped affinely, and a larger $\tau$ is the same path, slower. The
# demonstration here is a wiping pass: 0.4 m forward in 1 s with its speed scrubbing in two
# waves, $x(t) = 0.4\,s(t) + 0.025\sin(4\pi s(t))$ with $s$ the minimum-jerk profile.

# %%
t_demo = np.linspace(0.0, 1.0, 26)
s = t_demo**3 * (10 - 15 * t_demo + 6 * t_demo**2)
demo = np.column_stack([0.4 * s + 0.025 * np.sin(4 * np.pi * s), np.zeros_like(s)])
dmp = DMP(2).imitate(t_demo, demo)
rollouts = {
    "reproduced": dmp.rollout(demo[0], demo[-1], tau=1.0, dt=1e-3),
    "to (0.3 .. 0.8), tau = 2 s": dmp.rollout([0.3, 0.0], [0.8, 0.0], tau=2.0, dt=1e-3),
}
fig = plot_dmp(t_demo, demo, rollouts, "a wiping pass and its DMP")

# %% [markdown]
# The rollout from $(0.3, 0)$ to $(0.8, 0)$ over 2 s, starting at $t = 0.5$ s, is the
# position reference of a hybrid controller on a floor: task $x$ follows the DMP, task $y$
# (the floor's normal) pushes down with 5 N. The arm is a smaller one (0.5 m links, elbow
# up) whose end effector starts 1 cm above the floor; the force servo makes the approach.
# On this arm $|G_{cp}/G_{cc}|$ is close to 1, so the stroke's inertia and friction leak
# into the normal force — unless the decoupling term cancels them.

# %%
floor = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.3)
wiper = PlanarArm(
    "wiper",
    links=(Link(0.5, 1.0, width=0.04, mu=0.3), Link(0.5, 0.5, width=0.04, mu=0.3)),
    base=[0.0, 0.5],
    q0=[-0.0234, -1.9586],
)
rows = np.column_stack([t_demo, demo])
print(f"the wiper's G_cp / G_cc at the start: {coupling(wiper, wiper.q0, 1):+.3f}")
stroke_ref = dmp_reference(rows, [0.3, 0.0], [0.8, 0.0], tau=2.0, start_time=0.5)
wipes = {}
for decouple in (False, True):
    ctl = HybridControl(
        wiper,
        GRAVITY,
        selection=[1, 0],
        force=[0.0, -5.0],
        stiffness=400.0,
        damping=30.0,
        reference=stroke_ref,
        kp=0.0,
        ki=20.0,
        decoupling=decouple,
    )
    scene = Scene((), [floor], robots=[Robot(wiper, ctl)], timestep=H, duration=3.0)
    traj = simulate(scene)
    assert traj.status.name == "SOLVED", traj.message
    wipes[decouple] = (traj, traj.robots["wiper"])
during = (traj.times[:-1] >= 0.5) & (traj.times[:-1] <= 2.5)
for decouple, (_, wp) in wipes.items():
    f_n = wp.contact_force[during, 1]
    print(
        f"decoupling {decouple!s:5s}: normal force over the stroke {f_n.min():.3f} .. "
        f"{f_n.max():.3f} N, worst {np.max(np.abs(f_n - 5.0)) / 5.0:.1%} off 5 N"
    )
traj, wp = wipes[True]
fig = plot_control_run(
    traj.times,
    wp.ee_pose[:, :2],
    traj.times[:-1],
    wp.contact_force,
    np.array([0.0, -1.0]),
    target_force=5.0,
    reference=(stroke_ref.times, stroke_ref.positions),
    segments=[(np.array([0.2, 0.0]), np.array([0.9, 0.0]))],
    title="the DMP-driven wipe with decoupling",
)

# %% [markdown]
# ## Exercises
#
# 1. **Torques from forces (notes §2.1).** By hand, the torques that make the arm at
#    $\boldsymbol q_0$ press with $\boldsymbol f = (10, 0)$ N on top of gravity compensation
#    are $\mathbf J^T\boldsymbol f = (-10, -10)$ N m. Check it against the force controller's
#    torques in the run of the section *Explicit force control* with $k_p = 0.5$.
# 2. **Springs in the wall.** Show that the impedance controller's wall force at rest is
#    $K(x_d - x_w)$ for $K = 50$ and 200 N/m, and that $D = 2\sqrt{\lambda_{\max}K}$, with
#    $\lambda_{\max}$ the largest eigenvalue of $\boldsymbol\Lambda(\boldsymbol q_0)$, brings
#    the end effector to a free-space target without overshoot while $0.3\,D$ overshoots.
# 3. **The force loop's gain.** From the $k_p = 0.9$ run, show that successive errors of
#    the force servo (integral off) have the ratio $-k_p$.
# 4. **DMP invariances.** Show that the rollout to a new start and goal is the reproduced
#    demonstration mapped affinely in $x$, and that $\tau = 2$ s with `dt` doubled gives the
#    same positions sample by sample as $\tau = 1$ s.

# %% tags=["solution", "hide-input"]
# Solution 1: tau - g(q) = J(q)^T f, sampled where the arm is at rest on the wall.
push = ForceControl(arm, GRAVITY, direction=[1.0, 0.0], force=10.0, kp=0.5, ki=0.0)
_, _, fc = run(push, [touching], duration=0.5)
tau = fc.tau[-1] - arm.gravity_torques(fc.q[-2], GRAVITY)
assert np.allclose(-fc.contact_force[-1], [10.0, 0.0], atol=1e-2)
assert np.allclose(tau, arm.jacobian(fc.q[-2]).T @ [10.0, 0.0], atol=1e-6)
assert np.allclose(tau, [-10.0, -10.0], atol=0.05)

# Solution 2: f = K (x_d - x_w) against the rigid wall; critical damping on Lambda's largest
# eigenvalue damps every direction at least critically.
for stiffness in (50.0, 200.0):
    ctl = Impedance(arm, GRAVITY, stiffness=stiffness, damping=20.0, target=[x_w + 0.05, 1.0])
    _, _, r = run(ctl, [wall])
    assert np.isclose(-r.contact_force[-1, 0], stiffness * 0.05, rtol=1e-2)
J0 = arm.jacobian(arm.q0)
lam = np.linalg.inv(J0 @ np.linalg.inv(arm.mass_matrix(arm.q0)) @ J0.T)
D = 2.0 * math.sqrt(np.max(np.linalg.eigvalsh(lam)) * 100.0)
free = np.array([1.1, 1.0])
_, _, r = run(Impedance(arm, GRAVITY, stiffness=100.0, damping=D, target=free))
assert np.max(r.ee_pose[:, 0]) <= free[0] + 1e-6
assert np.allclose(r.ee_pose[-1, :2], free, atol=2e-3)
_, _, r = run(Impedance(arm, GRAVITY, stiffness=100.0, damping=0.3 * D, target=free))
assert np.max(r.ee_pose[:, 0]) > free[0] + 1e-3

# Solution 3: e_{k+1} = -k_p e_k against a rigid wall.
push = ForceControl(arm, GRAVITY, direction=[1.0, 0.0], force=10.0, kp=0.9, ki=0.0)
_, _, fc = run(push, [touching], duration=0.1)
err = 10.0 + fc.contact_force[:8, 0]
assert np.allclose(err[2:] / err[1:-1], -0.9, atol=0.02)

# Solution 4: the (g - y0) factor and tau as the duration.
_, y1, _ = dmp.rollout(demo[0], demo[-1], tau=1.0, dt=1e-3)
_, y2, _ = dmp.rollout([0.3, 0.0], [0.8, 0.0], tau=1.0, dt=1e-3)
scale = (0.8 - 0.3) / (demo[-1, 0] - demo[0, 0])
assert np.allclose(y2[:, 0], 0.3 + (y1[:, 0] - demo[0, 0]) * scale, atol=1e-12)
_, slow, _ = dmp.rollout(demo[0], demo[-1], tau=2.0, dt=2e-3)
assert np.allclose(slow, y1, atol=1e-12)
print("all exercise checks passed")
