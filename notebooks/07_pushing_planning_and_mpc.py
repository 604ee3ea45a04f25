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
# # 7. Planar manipulation planning and model-predictive control of pushing
#
# *Course outline, part 3 (planar manipulation planning) and part 4 (model predictive control
# through contact). Builds on the notes' §2.3.2 (limit surface, motion cone) and §2.3.3
# (stable pushing); the planner follows Lynch & Mason, "Stable pushing: mechanics,
# controllability, and planning", IJRR 1996, the controller Hogan & Rodriguez, "Feedback
# control of the pusher-slider system: a story of hybrid and underactuated contact
# dynamics", WAFR 2016.*
#
# Notebook 3 predicted what one push does. Here we *choose* pushes: first offline, a
# sequence of sticking pushes that takes a slider around an obstacle to a goal pose, then
# online, a controller that re-plans every 30 ms to follow a path while the real slider
# behaves differently from its model.

# %%
import math

import numpy as np

import contactmech as cm
from contactmech.constants import STANDARD_GRAVITY
from contactmech.control.push_loop import track_push
from contactmech.control.push_reference import Figure8Reference, LineReference
from contactmech.planning import CircleObstacle, plan_push
from contactmech.planning.push_primitives import push_primitives, slider_faces
from contactmech.pushing import box_support, limit_surface, point_support
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.viz.push_mpc import plot_push_tracking, plot_tracking_errors
from contactmech.viz.push_plan import plot_push_plan, plot_push_primitives
from contactmech.viz.pushing import plot_push_report

np.set_printoptions(precision=5, suppress=True)

# %% [markdown]
# ## Motion cones as primitives
#
# The slider of Hogan & Rodriguez: a 9 cm square of 1.053 kg, $\mu_{ground} = 0.35$,
# pushed by a point finger with $\mu_p = 0.3$. A pusher velocity inside the motion cone
# **sticks** (notebook 3): the slider then moves rigidly with the pusher. If that velocity
# is constant in the slider frame, so is the slider's body twist, and the slider moves on an
# exact circular arc — under *any* limit surface. These sticking pushes are the planner's
# primitives: on each face, a straight push (the force along the face normal through the
# centre of friction: a pure translation) and two turns (the force along the normal at
# $p_y = \pm 0.8 \cdot$ half the face).
#
# **Turning radius, ellipsoid.** A force $f$ along $+x$ at $(-a/2, p_y)$ has the wrench
# $(f, 0, -p_y f)$. The ellipsoid's normal there is $\boldsymbol v \propto (f/f_{\max}^2, 0,
# -p_y f/\tau_{\max}^2)$, so the centre moves along $x$ while turning at
# $\omega/v_x = -p_y f_{\max}^2/\tau_{\max}^2 = -p_y/c^2$: a circle of radius $c^2/|p_y|$.

# %%
box = box_support(0.09, 0.09)
weight = 1.053 * STANDARD_GRAVITY
ellipsoid = limit_surface(box, 0.35, weight)
exact = limit_surface(box, 0.35, weight, model="exact")
faces = slider_faces(box)
for name, ls in (("ellipsoid", ellipsoid), ("exact", exact)):
    prims = push_primitives(ls, faces, 0.3, 0.05)
    turn = next(p for p in prims if p.face.name == "left" and p.kind == "ccw")
    radius = np.hypot(*turn.twist[:2]) / abs(turn.omega)
    print(
        f"{name:9s}: {len(prims)} primitives; left ccw turn at p_y = {turn.offset:+.4f} m, "
        f"radius {radius:.5f} m (c^2/|p_y| = {ls.c**2 / abs(turn.offset):.5f} m)"
    )

# %% [markdown]
# The left face's three primitives held for two seconds each (exact arcs about their centres
# of rotation), and the motion cone of the turning contact (the pusher's velocity, along the
# face normal, is inside it):

# %%
left = push_primitives(exact, {"left": faces["left"]}, 0.3, 0.05)
fig = plot_push_primitives(left, box, 2.0, "sticking pushes on the left face, 2 s at 5 cm/s")
turning = cm.PushSetup(
    box, exact, (cm.Contact([-0.045, -0.036], [1.0, 0.0], mu=0.3),), velocity=[0.05, 0.0]
)
fig = plot_push_report(cm.analyze_push(turning), "the ccw primitive: sticking, inside its cone")

# %% [markdown]
# ## A push plan around an obstacle
#
# `plan_push` searches over the primitives (a best-first search in the manner of Lynch &
# Mason, with the slider behaving like a car of bounded curvature) and, from every pose it
# expands, tries closed-form turn–straight–turn connections to the goal, as for Dubins
# cars; every candidate's swept footprint must keep clear of the obstacles. The plan is then
# **replayed** in the push simulator of notebook 3 with the exact limit surface, each push
# with its own pusher velocity. Here the slider must go 0.4 m ahead, turned by 46°, with a
# disc of radius 5 cm in the way.

# %%
setup = cm.PushSetup(
    box,
    exact,
    (cm.Contact([-0.045, 0.0], [1.0, 0.0], mu=0.3),),
    velocity=[0.05, 0.0],
    timestep=0.05,
)
obstacles = [CircleObstacle([0.2, 0.0], 0.05)]
plan = plan_push(setup, [0, 0, 0], [0.4, 0.05, 0.8], obstacles=obstacles)
print(
    f"{plan.status.value} ({plan.message}); {len(plan.segments)} pushes, faces "
    f"{list(dict.fromkeys(plan.faces))}, {plan.times[-1]:.2f} s of pushing"
)
for seg in plan.segments:
    print(f"  {seg.primitive.label:15s} for {seg.duration:.3f} s")
pos, ang = plan.final_error
print(
    f"replay: {pos * 1e3:.2g} mm and {math.degrees(ang):.2g} deg from the goal; reached "
    f"{plan.reached}"
)
fig = plot_push_plan(plan, box, obstacles, "a push plan around a disc")

# %% [markdown]
# ## Model-predictive control: the family of modes
#
# Open-loop plans break as soon as the world disagrees with the model. Hogan & Rodriguez
# close the loop. The state is $\boldsymbol x = (x, y, \theta, p_y)$ (the slider's pose and
# the contact's offset along the face), the input the pusher velocity $(v_n, v_t)$ in the
# contact frame. The dynamics are hybrid: sticking, sliding up or sliding down, each a
# different smooth map (the motion cone of notebook 3 on the ellipsoid). Around the
# reference, each mode is linearised, and at every step the controller solves **three**
# QPs over a horizon of 35 steps of 30 ms,
#
# $$
# \min \sum_k \bar{\boldsymbol x}_k^T\mathbf Q\bar{\boldsymbol x}_k
#   + \bar{\boldsymbol u}_k^T\mathbf R\bar{\boldsymbol u}_k
#   + \bar{\boldsymbol x}_N^T\mathbf Q_N\bar{\boldsymbol x}_N
# \quad\text{s.t.}\quad \bar{\boldsymbol x}_{k+1} = \mathbf A_k^{m_k}\bar{\boldsymbol x}_k +
#   \mathbf B_k^{m_k}\bar{\boldsymbol u}_k,\ \text{mode constraints},
# $$
#
# with the first step's mode $m_0$ fixed to one of the three and sticking after — the
# *family of modes* — and applies the first input of the cheapest. The plant below is the
# push simulator with the **exact** limit surface, so the controller's model (ellipsoid) is
# never quite right.
#
# **A line**, starting 15° off its heading:

# %%
model = pusher_slider(ellipsoid, box, "left", 0.3)
line = track_push(
    model,
    exact,
    box,
    LineReference(model, 0.05, 0.0),
    duration=3.0,
    initial_offset=[0.0, 0.0, math.radians(15.0), 0.0],
)
tr = line.tracking
print(
    f"{line.status.value}: final error {tr.final_position_error * 1e3:.2f} mm, "
    f"{math.degrees(tr.final_angle_error):.2f} deg; median QP step "
    f"{np.median(line.solve_times) * 1e3:.2f} ms"
)
print("modes applied:", {m: line.modes.count(m) for m in set(line.modes)})
plot_push_tracking(line, box, "MPC back onto a line")

# %% [markdown]
# Within two seconds the slider is back on the line, the heading error below a degree;
# most of the way back the controller slides the contact (the orange and purple rows of the
# mode panel) to turn the slider, then it sticks.
#
# **A figure-eight** (two circles of 15 cm at 5 cm/s; here its first 6 s, the start of the
# first circle — `contactmech push-mpc src/contactmech/examples/push_mpc_figure8.yaml` runs
# the whole loop, 37.7 s):

# %%
eight = Figure8Reference(model, 0.15, 0.05)
duration = 6.0
runs = {"exact plant": track_push(model, exact, box, eight, duration=duration)}
print(f"period of one loop: {eight.period:.1f} s")
plot_push_tracking(runs["exact plant"], box, "MPC on a figure-eight, exact-surface plant")

# %% [markdown]
# ## What model mismatch does
#
# With the model as the plant the tracking is exact to rounding (exercise 3 checks it): the
# reference is a sticking motion of the model, and the MPC reproduces it. The exact surface
# bends the twists by up to a few degrees (notebook 3: `limit_surface_distance`), which
# costs a few millimetres. A worse mismatch is a support the model does not know: if the pressure
# under the slider grows towards its top edge, the centre of friction moves off the pushing
# line and a push through the geometric centre turns the slider. The controller was never
# told; it compensates from the measured pose only.

# %%
grid = np.linspace(-0.0405, 0.0405, 10)
points = np.array([[x, y] for x in grid for y in grid])
for skew in (0.6,):
    support = point_support(points, 1.0 + skew * points[:, 1] / 0.045)
    plant = limit_surface(support, 0.35, weight, model="exact")
    label = f"pressure skewed, centre of friction {plant.center[1] * 1e3:.1f} mm up"
    runs[label] = track_push(model, plant, box, eight, duration=duration)
for label, run in runs.items():
    print(
        f"{label:45s}: RMS {run.tracking.rms_position * 1e3:6.2f} mm, final "
        f"{run.tracking.final_position_error * 1e3:6.2f} mm ({run.status.value})"
    )
    print(" " * 47 + "modes applied:", {m: run.modes.count(m) for m in sorted(set(run.modes))})
plot_tracking_errors(runs, "the same controller, two plants")

# %% [markdown]
# The exact surface costs a bounded error of a few millimetres: the controller's model is wrong
# only in how much a push at a given offset turns the slider, and feedback absorbs that. The
# unmodelled centre of friction is a *persistent* disturbance of a different kind: every push
# turns the slider by a torque the model does not predict, and the controller — which has no
# integral action and re-linearises about the model's sticking reference at every step — answers
# by sliding the contact most of the time, yet the error grows steadily around the circle; after
# 6 s it is 54 mm off, beyond the run's tolerance (a fifth of the face, 18 mm), and `track_push`
# reports the run *lost*. Two remedies follow from the picture: estimate the centre of friction
# (system identification from the pushes themselves) and rebuild the model, or add integral action
# on the error.

# %% [markdown]
# ## Exercises
#
# 1. **Straight pushes.** Show that the straight primitive of every face is a pure
#    translation along the face's inward normal, for the ellipsoid and the exact surface.
# 2. **Turning radius.** Check $R = c^2/|p_y|$ for the ellipsoid's turning primitives with
#    `turn_fraction` 0.3, 0.5 and 0.8; show that on both surfaces the turn tightens as the
#    contact moves off centre, and that the two disagree in opposite directions: near the
#    centre the exact surface turns *more* tightly than the ellipsoid, near the corner
#    *less* (the ellipsoid is fitted to the surface's pure-force and pure-moment points,
#    $f_{\max}$ and $\tau_{\max}$, not to its curvature in between).
# 3. **The model as the plant; friction does not matter (quasi-statically).** Show that
#    with the ellipsoid itself as the plant the figure-eight is tracked to rounding, and
#    that doubling $\mu_{ground}$ of the exact plant scales its limit surface but leaves
#    every twist — and hence the closed loop — unchanged: half a second of the figure-eight
#    each.

# %% tags=["solution", "hide-input"]
# Solution 1: the force along n through the centre of friction is the wrench of a
# translation along n for any limit surface symmetric about its centre.
for ls in (ellipsoid, exact):
    for prim in push_primitives(ls, faces, 0.3, 0.05):
        if prim.kind == "straight":
            assert abs(prim.omega) < 1e-12
            assert np.allclose(prim.twist[:2], 0.05 * prim.face.normal, atol=1e-12)


# Solution 2: omega / v_x = -p_y / c^2 (derived above).
def turn_radius(ls, fraction):
    left = {"left": faces["left"]}
    prim = next(p for p in push_primitives(ls, left, 0.3, 0.05, fraction) if p.kind == "ccw")
    return prim.offset, np.hypot(*prim.twist[:2]) / abs(prim.omega)


for fraction in (0.3, 0.5, 0.8):
    for prim in push_primitives(ellipsoid, faces, 0.3, 0.05, turn_fraction=fraction):
        if prim.kind != "straight":
            radius = np.hypot(*prim.twist[:2]) / abs(prim.omega)
            assert np.isclose(radius, ellipsoid.c**2 / abs(prim.offset))
fractions = (0.1, 0.3, 0.5, 0.8, 0.95)
for ls in (ellipsoid, exact):
    radii = [turn_radius(ls, f)[1] for f in fractions]
    assert np.all(np.diff(radii) < 0)
assert turn_radius(exact, 0.3)[1] < turn_radius(ellipsoid, 0.3)[1]
assert turn_radius(exact, 0.8)[1] > turn_radius(ellipsoid, 0.8)[1]

# Solution 3: the reference is a sticking motion of the model, so the model as the plant
# follows it exactly; W(v) is proportional to mu, so its normal (the twist) is not.
itself = track_push(model, ellipsoid, box, eight, duration=0.5)
assert itself.tracking.rms_position < 1e-9
short = [
    track_push(model, limit_surface(box, mu_g, weight, model="exact"), box, eight, duration=0.5)
    for mu_g in (0.35, 0.7)
]
assert np.allclose(short[0].states, short[1].states, atol=1e-9)
print("all exercise checks passed")
