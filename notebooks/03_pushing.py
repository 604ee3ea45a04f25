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
# # 3. Limit surfaces, motion cones and stable pushing
#
# *Course notes, chapter 2, §2.3 (Planar pushing): 2.3.1 the quasi-static assumption, 2.3.2
# single-finger pushing (limit surface, its ellipsoid, force and position control), 2.3.3
# stable pushing.*
#
# A slider pushed slowly across a table moves so that the pusher's force balances the table's
# friction at every instant: no inertia, $\boldsymbol g(\boldsymbol q) = \boldsymbol f_e +
# \boldsymbol f_c$ (the notes add a $\dot{\boldsymbol q}$ term there that does not belong;
# errata). The friction of a whole support patch is summarised by its **limit surface**; the
# pusher's friction cone, mapped through the limit surface, gives the **motion cone** of
# possible slider motions.

# %%
import matplotlib.pyplot as plt
import numpy as np

import contactmech as cm
from contactmech.constants import STANDARD_GRAVITY
from contactmech.pushing import (
    box_support,
    c_disk,
    c_rectangle,
    disk_support,
    limit_surface_distance,
    limit_surface_wrench,
    stable_translation_range,
)
from contactmech.viz.pushing import plot_limit_surface, plot_push_report

np.set_printoptions(precision=5, suppress=True)

# %% [markdown]
# ## The limit surface
#
# A slider moving with twist $\boldsymbol v = (v_x, v_y, \omega)$ about its centre of friction
# slides over the table at every support point $\boldsymbol x$ with velocity
# $\boldsymbol v(\boldsymbol x) = (v_x - \omega y,\ v_y + \omega x)$. Coulomb friction opposes
# it with pressure $p$, so the wrench that keeps the slider moving is
#
# $$
# \boldsymbol W(\boldsymbol v) = \mu \int_S p \,\big(\hat{\boldsymbol v}(\boldsymbol x),\
#   \boldsymbol x \times \hat{\boldsymbol v}(\boldsymbol x)\big)\, dA .
# $$
#
# The set of all $\boldsymbol W(\boldsymbol v)$ is the limit surface: a convex surface whose
# normal at $\boldsymbol W(\boldsymbol v)$ is $\boldsymbol v$. Its extreme values are the
# largest force $f_{\max} = \mu f_n$ (pure translation) and the largest moment
# $\tau_{\max} = \mu f_n c$ (pure rotation), with $c = \frac1A\int_S|\boldsymbol x|\,dA$ for
# uniform pressure — the friction coefficient multiplies both (errata). Lynch et al. (1992)
# replace the surface by the ellipsoid
#
# $$
# \left(\frac{f_x}{f_{\max}}\right)^2 + \left(\frac{f_y}{f_{\max}}\right)^2 +
# \left(\frac{\tau}{\tau_{\max}}\right)^2 = 1 .
# $$

# %%
side, mass, mu_ground, mu_pusher = 0.09, 1.053, 0.35, 0.3
box = box_support(side, side)
ls = cm.limit_surface(box, mu=mu_ground, normal_force=mass * STANDARD_GRAVITY)
exact = cm.limit_surface(box, mu=mu_ground, normal_force=mass * STANDARD_GRAVITY, model="exact")
print(f"f_max = {ls.f_max:.5f} N, tau_max = {ls.tau_max:.6f} N m, c = {ls.c:.6f} m")
# closed form for a square of side a: c = a (sqrt 2 + ln(1 + sqrt 2)) / 6
c_square = side * (np.sqrt(2) + np.log(1 + np.sqrt(2))) / 6
print(f"closed-form c of the square: {c_square:.6f} m")
assert np.isclose(ls.c, c_square) and np.isclose(ls.c, c_rectangle(side, side))
dist = limit_surface_distance(exact, 200)
print(
    f"ellipsoid vs exact: largest radial error {dist.max_radial_error:.3%}, "
    f"largest normal angle {np.degrees(dist.max_normal_angle):.2f} deg"
)

# %% [markdown]
# The slice $f_y = 0$ (twists with $v_y = 0$) of both surfaces: they agree at pure
# translation and pure rotation, and differ in between.

# %%
phis = np.linspace(-np.pi, np.pi, 181)
twists = np.column_stack([np.cos(phis), np.zeros_like(phis), np.sin(phis) / ls.c])
W_ell = np.array([limit_surface_wrench(ls, v) for v in twists])
W_ex = np.array([limit_surface_wrench(exact, v) for v in twists])
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(W_ex[:, 0], W_ex[:, 2] / ls.c, label="exact")
ax.plot(W_ell[:, 0], W_ell[:, 2] / ls.c, "--", label="ellipsoid")
ax.set_xlabel("$f_x$ (N)")
ax.set_ylabel(r"$\tau / c$ (N)")
ax.set_aspect("equal")
ax.set_title("limit surface of the square, slice $f_y = 0$")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
fig = plot_limit_surface(exact, n=12)

# %% [markdown]
# ## Force control
#
# If the pusher applies a known force $\boldsymbol f$ at $\boldsymbol x_c$, its wrench is
# $\boldsymbol w = \mathbf J_c\boldsymbol f = (\boldsymbol f,\ \boldsymbol x_c \times
# \boldsymbol f)$ (notes §2.3.2, force control). The slider stays put while $\boldsymbol w$
# is inside the limit surface; once it reaches the surface, the slider moves along the
# surface normal there. For the ellipsoid, with $\Lambda = \operatorname{diag}(f_{\max}^2,
# f_{\max}^2, \tau_{\max}^2)$, the normal is $\hat{\boldsymbol v} \propto
# \Lambda^{-1}\boldsymbol w$ and the **load factor** (1 on the surface) is
# $\sqrt{\boldsymbol w^T\Lambda^{-1}\boldsymbol w}$.

# %%
point_f, force = np.array([-side / 2, 0.02]), np.array([4.0, 0.5])
rep_f = cm.analyze_push(
    cm.PushSetup(box, ls, (cm.Contact(point_f, [1.0, 0.0], mu=mu_pusher),), force=force)
)
w = np.array([force[0], force[1], point_f[0] * force[1] - point_f[1] * force[0]])
lam = np.array([ls.f_max**2, ls.f_max**2, ls.tau_max**2])
direction = w / lam
direction /= np.linalg.norm(direction * [1.0, 1.0, ls.c])  # unit in (v_x, v_y, c omega)
print(f"mode {rep_f.mode}, moves {rep_f.push.moves}, load factor {rep_f.push.load_factor:.5f}")
print("twist direction:", rep_f.twist, "  Lambda^-1 w, normalised:", direction)
assert np.isclose(rep_f.push.load_factor, np.sqrt(w @ (w / lam)))
assert np.allclose(rep_f.twist, direction)

# %% [markdown]
# ## One pusher: motion cone and contact modes
#
# A point pusher at $\boldsymbol x_c$ with inward normal $\boldsymbol n$ and friction $\mu_p$
# can apply any force in its friction cone. The wrenches $\mathbf J\boldsymbol f_l$,
# $\mathbf J\boldsymbol f_r$ of the cone's two edges $\boldsymbol f_{l,r} \propto
# \boldsymbol n \pm \mu_p \boldsymbol t$ point along two rays in wrench space; the
# limit-surface normals where these rays cross the surface are the slider twists
# $\boldsymbol v_l$, $\boldsymbol v_r$, and their contact-point velocities span the
# **motion cone**. If the
# pusher's velocity $\boldsymbol v_p$ lies inside it the contact **sticks**; for the ellipsoid
# the twist is then (Lynch et al. 1992, with the errata's reading)
#
# $$
# v_x = \frac{(c^2 + x_c^2)v_{p,x} + x_c y_c v_{p,y}}{c^2 + x_c^2 + y_c^2},\quad
# v_y = \frac{x_c y_c v_{p,x} + (c^2 + y_c^2) v_{p,y}}{c^2 + x_c^2 + y_c^2},\quad
# \omega = \frac{x_c v_y - y_c v_x}{c^2}.
# $$
#
# Outside the cone the pusher **slides** along the edge on the side it moves to, and the
# slider moves with that edge's twist scaled to the pusher's normal speed:
# $\boldsymbol v = \kappa\boldsymbol v_{\text{edge}}$, $\kappa = (\boldsymbol v_p\cdot
# \boldsymbol n)/(\boldsymbol v_{c,\text{edge}}\cdot\boldsymbol n)$.

# %%
point, normal = np.array([-side / 2, 0.02]), np.array([1.0, 0.0])
v_p = np.array([0.05, 0.0])
res = cm.push_twist(ls, point, normal, mu_pusher, v_p)
print("mode:", res.mode.value, " twist:", res.twist)
print("motion-cone edges (unit contact velocities, left/right):\n", res.cone.velocities)
x, y, c2 = point[0], point[1], ls.c**2
vx = ((c2 + x * x) * v_p[0] + x * y * v_p[1]) / (c2 + x * x + y * y)
vy = (x * y * v_p[0] + (c2 + y * y) * v_p[1]) / (c2 + x * x + y * y)
lynch = np.array([vx, vy, (x * vy - y * vx) / c2])
print("Lynch's closed form:", lynch)
assert np.allclose(res.twist, lynch)

# %% [markdown]
# `PushSetup` collects the slider, its limit surface, the pusher and its velocity;
# `analyze_push` answers every question of §2.3 at once and can simulate the push. Here are a
# sticking push and a sliding one, both for two seconds. A sliding pusher drifts along the
# edge and may slide off it: the trajectory then stops and says so.


# %%
def push(velocity, duration=2.0):
    setup = cm.PushSetup(
        box,
        ls,
        (cm.Contact(point, normal, mu=mu_pusher),),
        velocity=velocity,
        duration=duration,
        timestep=0.02,
    )
    return cm.analyze_push(setup)


sticking, sliding = push([0.05, 0.0]), push([0.03, 0.05])
for name, rep in (("sticking", sticking), ("sliding", sliding)):
    tr = rep.trajectory
    print(
        f"{name:8s}: mode {rep.mode}, twist {rep.twist}, final pose {tr.poses[-1]} "
        f"at t = {tr.times[-1]:.2f} s ({tr.status.value}: {tr.message})"
    )
fig = plot_push_report(sticking, "a sticking push")
fig = plot_push_report(sliding, "a sliding push")

# %%
# the sliding twist is kappa times the left edge's twist
edge = sliding.push.cone.twists[0]
v_edge = cm.Contact(point, normal, mu=mu_pusher).contact_velocity(edge, ls.center)  # (n, t)
kappa = (np.array([0.03, 0.05]) @ normal) / v_edge[0]
print("kappa =", kappa, "  kappa * v_l =", kappa * edge)
assert np.allclose(sliding.twist, kappa * edge)

# %% [markdown]
# ## Stable pushing with two contacts
#
# A flat pusher touching the slider at two points can apply any wrench of the **composite
# wrench cone**, spanned by both contacts' cone edges. A pusher translation $\boldsymbol v_p$
# pushes **stably** (the slider moves with the pusher, both contacts sticking) iff the wrench
# $\boldsymbol W(\boldsymbol v_p)$ lies in that cone (Lynch & Mason 1996). For a pure
# translation in direction $\beta$, the ellipsoid's wrench is a force through the centre of
# friction along $\beta$. For a flat pusher at distance $l$ from the centre with contacts
# at $\pm d$, that force must cross the contact segment ($|\tan\beta| \le d/l$) and stay
# inside the friction cone ($|\tan\beta| \le \mu_p$):
#
# $$ |\beta| \le \arctan\min\!\left(\mu_p, \frac dl\right). $$

# %%
d, ell = 0.02, side / 2
pts, nrm = [[-ell, -d], [-ell, d]], [[1.0, 0.0], [1.0, 0.0]]
two = cm.analyze_push(
    cm.PushSetup(
        box,
        ls,
        tuple(cm.Contact(p, n, mu=mu_pusher) for p, n in zip(pts, nrm)),
        velocity=[0.05, 0.01],
        duration=2.0,
        timestep=0.02,
    )
)
beta = two.stable_set.intervals[0]
print("stable:", two.push.stable, " stable directions (deg):", np.degrees(beta))
print("closed form (deg): +-", np.degrees(np.arctan(min(mu_pusher, d / ell))))
assert np.allclose(beta, np.array([-1, 1]) * np.arctan(min(mu_pusher, d / ell)), atol=1e-6)
fig = plot_push_report(two, "a stable two-point push")

# %% [markdown]
# ## Exercises
#
# 1. **Lengths of friction.** Show that $c = 2R/3$ for a uniform disk and check
#    `limit_surface(disk_support(R), ...)` for $R = 0.05$. Then check that both the ellipsoid
#    and the exact surface of the disk give $\boldsymbol W = (0, 0, \mu f_n c)$ for a pure
#    rotation and $(\mu f_n, 0, 0)$ for a pure translation.
# 2. **The motion cone of a centred pusher.** For the ellipsoid and a pusher at $(-l, 0)$ with
#    normal $+x$, show that the twist of the left edge is $\propto \Lambda^{-1}(1, \mu_p,
#    -l\mu_p)$ with $\Lambda = \operatorname{diag}(f_{\max}^2, f_{\max}^2, \tau_{\max}^2)$, so
#    the motion-cone edges have slope $\pm\mu_p(1 + l^2/c^2)$. Check it with `motion_cone`
#    on squares of sides 0.05, 0.09 and 0.2 m.
# 3. **Narrow pushers.** Check the stable-translation range $\arctan\min(\mu_p, d/l)$ of a
#    flat pusher for $d = 0.01$ m (the geometry limits it) and $d = 0.04$ m (friction does).

# %% tags=["solution", "hide-input"]
# Solution 1: c = (1/(pi R^2)) int_0^R r (2 pi r) dr = 2R/3
R, mu_d, fn = 0.05, 0.5, 2.0
for model in ("ellipsoid", "exact"):
    lsd = cm.limit_surface(disk_support(R), mu_d, fn, model=model)
    assert np.isclose(lsd.c, 2 * R / 3) and np.isclose(lsd.c, c_disk(R))
    assert np.allclose(limit_surface_wrench(lsd, [0, 0, 1.0]), [0, 0, mu_d * fn * 2 * R / 3])
    assert np.allclose(limit_surface_wrench(lsd, [1.0, 0, 0]), [mu_d * fn, 0, 0])

# Solution 2: Lambda^-1 (1, mu, -l mu) = (1, mu, -l mu / c^2) / f_max^2; at the contact
# (y = 0): v_x - omega y = 1, v_y + omega x = mu + (l mu / c^2) l = mu (1 + l^2 / c^2).
for a in (0.05, 0.09, 0.2):
    lsa = cm.limit_surface(box_support(a, a), mu_ground, mass * STANDARD_GRAVITY)
    cone = cm.motion_cone(lsa, [-a / 2, 0.0], [1.0, 0.0], mu_pusher)
    slope = mu_pusher * (1 + (a / 2) ** 2 / lsa.c**2)
    left, right = cone.velocities
    assert np.isclose(left[1] / left[0], slope) and np.isclose(right[1] / right[0], -slope)

# Solution 3
for dd in (0.01, 0.04):
    s = stable_translation_range(ls, [[-ell, -dd], [-ell, dd]], nrm, mu_pusher)
    bound = np.arctan(min(mu_pusher, dd / ell))
    assert np.allclose(s.intervals[0], [-bound, bound], atol=1e-6)
print("all exercise checks passed")
