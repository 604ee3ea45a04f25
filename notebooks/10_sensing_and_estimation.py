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
# # 10. Sensing, filtering and identification
#
# *Course outline, the perception block; Bicchi, Salisbury & Brock 1993 (intrinsic contact
# sensing); Thrun, Burgard & Fox, Probabilistic Robotics (Bayes filters); Koval, Pollard &
# Srinivasa 2015 (manifold particle filters); Zhou et al. 2018 (convex polynomial limit
# surfaces); Wensing, Kim & Slotine 2017 (physically consistent inertial parameters).*
#
# Our simulators produce the data with known truth, so every estimate below can be checked.
# First a fingertip senses where it is touched from its force/torque reading; then a filter
# tracks a pushed slider from noisy vision and the pusher's force sensor; then touch alone
# localises an object; last, friction, a limit surface and an arm's inertia are identified.

# %%
import matplotlib.pyplot as plt
import numpy as np

from contactmech import estimation as est
from contactmech.pushing.limit_surface import limit_surface
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.pushing.support import box_support
from contactmech.viz.tracking import plot_tracked_push

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Sensors in the simulator
#
# A force/torque sensor reads the wrench a body receives through its contacts (impulse over
# the step, divided by $h$); a tactile row shares each contact's normal force between the two
# cells that bracket it. A box sliding to rest: the floor's force on it is $(-\mu m g, m g)$
# while it slides and $(0, m g)$ once it sticks, and friction at the sole tilts the pressure
# onto the front cells.

# %%
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.sensors import ForceTorqueSensor, TactileSensor
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.viz.sensors import plot_sensor_readings

slider = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.05], velocity=[1.0, 0.0],
              mu=0.4)  # fmt: skip
sensors = [ForceTorqueSensor("ft", "box", noise=[0.1, 0.002]),
           TactileSensor("sole", "box", taxels=8, spacing=0.025, origin=[0, -0.05])]  # fmt: skip
floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.4)
run = simulate(Scene([slider], [floor], timestep=0.001, duration=0.4, sensors=sensors))
plot_sensor_readings(run.times, sensors, run.sensors)
plt.show()

# %% [markdown]
# ## Where was I touched?
#
# A spherical fingertip of radius $r$ at the sensor origin receives a force $f$ at a point
# $p$ on its surface; the sensor reads $f$ and the moment $\tau = p \times f$. The point is
# the intersection of the line $\{p : p \times f = \tau\}$ with the sphere where $f$ pushes
# inwards.

# %%
tip = est.Sphere([0.0, 0.0, 0.0], 0.01)
p_true = 0.01 * np.array([0.6, 0.0, 0.8])
f = -3.0 * p_true / 0.01 + np.array([0.2, 0.1, 0.0])  # into the tip, with some friction
sensed = est.contact_from_wrench(f, np.cross(p_true, f), tip)
print(sensed.point, np.linalg.norm(sensed.point - p_true))

# %% [markdown]
# ## Tracking a push
#
# The process is the pusher–slider model on $(x, y, \theta, p_y)$; vision sees the pose at
# 33 Hz with $\sigma$ = 2 mm, 2° and drops out for a second; the force/torque sensor reads
# the pusher's force, the limit surface's wrench of the predicted twist.

# %%
box = box_support(0.09, 0.09)
model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
dt, steps = 0.01, 300
t = np.arange(steps) * dt
u = np.column_stack([np.full(steps, 0.05), 0.02 * np.sin(1.5 * t)])
push = est.sensed_push(model, u, dt, [0.0, 0.0, 0.0, 0.01], dropout=(1.5, 2.5))
sigma = np.array([0.002, 0.002, 0.035])
init = est.Gaussian(np.r_[push.vision[0], 0.0], np.diag(np.r_[sigma**2, 0.02**2]))
track = est.track_push(model, u, dt, push.vision, push.forces, initial=init,
                       vision_sigma=sigma, force_sigma=0.02 * model.ls.f_max)  # fmt: skip
print(track.message)
plot_tracked_push(push.times, push.states, push.vision, track.means, track.covariances,
                  push.dropout)  # fmt: skip
plt.show()

# %% [markdown]
# ## Touch alone
#
# With a precise sensor the poses consistent with a touch form a thin manifold, and a plain
# particle filter starves. Projecting the particles onto it and weighting them by the prior
# keeps the effective sample size up.

# %%
tri = np.array([[-0.04, -0.03], [0.06, -0.03], [-0.04, 0.05]])
truth = np.array([0.012, -0.008, np.radians(7.0)])
rng = np.random.default_rng(1)
touches = []
for angle in np.radians([0.0, 100.0, 200.0, 290.0, 45.0, 160.0]):
    d = -np.array([np.cos(angle), np.sin(angle)])
    start = -0.2 * d
    c = est.probe_contact(tri, truth, start, d)
    touches.append(est.Touch(start, d, c + 5e-4 * rng.normal(size=2)))
where = est.localize_by_touch(tri, touches, np.zeros(3), [0.02, 0.02, np.radians(15.0)])
print(where.message)
print("error (mm, deg):", 1000 * np.linalg.norm(where.pose[:2] - truth[:2]),
      np.degrees(where.pose[2] - truth[2]))  # fmt: skip

# %% [markdown]
# ## Identification
#
# Sliding puts the contact force on the friction cone's edge, $|f_t| = \mu f_n$: a line
# through the origin. An arm's torques are linear in its inertial parameters,
# $\tau = Y(q, \dot q, \ddot q)\,\pi$.

# %%
fn = np.linspace(1.0, 5.0, 40)
log = {"normal_force": fn, "tangential_force": 0.3 * fn * (1 + 0.01 * rng.normal(size=40))}
mu = est.identify_friction(log)
print(f"mu = {mu.mu:.4f} +- {mu.std_error:.1g}")

# %% [markdown]
# ## Exercises
#
# 1. Pull the tracker's vision away for the whole push after the first second: how far does
#    the estimate of the contact offset $p_y$ drift with the force sensor, and without it?
# 2. Fit the ellipsoid to pushes of the exact square surface and compare its
#    $\tau_{max}/(\mu f_n a)$ with the exact 0.3826 and with the quartic's.

# %% tags=["solution", "hide-input"]
# Solution 1: dead reckoning on the model, the force keeping theta and p_y.
blind = est.sensed_push(model, u, dt, [0.0, 0.0, 0.0, 0.01], dropout=(1.0, 10.0))
runs = {}
for name, forces in (("with force", blind.forces), ("without", None)):
    tr = est.track_push(model, u, dt, blind.vision, forces, initial=init, vision_sigma=sigma,
                        force_sigma=0.02 * model.ls.f_max)  # fmt: skip
    runs[name] = float(np.sqrt(np.mean((tr.means[:, 3] - blind.states[:, 3]) ** 2)))
print(runs)
assert runs["with force"] < runs["without"]

# Solution 2: the quartic matches the exact c / a = (sqrt 2 + ln(1 + sqrt 2)) / 6.
from contactmech.pushing.limit_surface import limit_surface_wrench  # noqa: E402

exact = limit_surface(box_support(0.1, 0.1), 0.4, 5.0, "exact")
v = rng.normal(size=(120, 3))
v = v / np.linalg.norm(v, axis=1, keepdims=True) * np.array([1.0, 1.0, 1.0 / exact.c])
w = np.array([limit_surface_wrench(exact, x) for x in v])
ratios = {m: est.identify_limit_surface(w, v, m).tau_max / (0.4 * 5.0 * 0.1)
          for m in ("ellipsoid", "poly4")}  # fmt: skip
print(ratios)
assert abs(ratios["poly4"] / 0.3826 - 1) < 0.01
assert abs(sensed.point - p_true).max() < 1e-10 and where.success
print("all exercise checks passed")
