"""Report section: contact dynamics in 3-D (the planar step's design with spatial bodies;
:mod:`contactmech.dynamics.spatial_step`), on the shipped ``scene3d_*.yaml`` examples: a
stack at rest, a ball that starts rolling at ``t* = 2 v0 / (7 mu g)`` with ``v = 5 v0 / 7``,
two fingers that lift a box they squeeze (held iff ``2 mu F >= m (g + a)``), the
shipped mug (a compound of convex pieces) dropped on a table, at rest upright; a block
on a slope between two pyramid edges, held by the exact cone where the pyramid slips; the
best planned grasps of the shipped can lifted (:mod:`contactmech.dynamics.grasp_lift`); and
the best planned grasp of the shipped mug lifted (a pinch of its wall)."""

from __future__ import annotations

import math
from importlib import resources

import numpy as np

from contactmech.dynamics.grasp_lift import LiftResult
from contactmech.dynamics.simulate import Trajectory, simulate
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.files.scene_file import load_scene
from contactmech.report.page import Figure, ReportContext, Section, Table
from contactmech.spatial import quaternion_to_matrix

__all__ = ["spatial_section"]

#: Simulated seconds of the stack (kept short: the demo's time budget).
STACK_SECONDS = 0.2
#: Simulated seconds of the isotropy check (a block on a slope of tan = 0.98 mu).
SLOPE_SECONDS = 0.1
#: Planned grasps of the can lifted, and the seconds of each lift.
LIFTS, LIFT_SECONDS = 2, 0.1


def _lifts() -> tuple[int, int, float]:
    """Plan parallel-jaw grasps of the shipped can (``plan-grasp``'s defaults, 200 samples)
    and lift the best :data:`LIFTS`: how many held, how many were lifted, the largest slip."""
    from contactmech.dynamics.grasp_lift import simulate_plan
    from contactmech.files.object_file import load_object
    from contactmech.grasp.synthesis import plan_grasps

    with resources.as_file(
        resources.files("contactmech") / "examples" / "object_cylinder.yaml"
    ) as path:
        can = load_object(path)
    lifts = simulate_plan(plan_grasps(can, samples=200), LIFTS, duration=LIFT_SECONDS)
    return sum(r.held for r in lifts), len(lifts), max(r.slip for r in lifts)


def _mug_lift() -> LiftResult:
    """Plan parallel-jaw grasps of the shipped mug (``plan-grasp``'s defaults, 200 samples)
    and lift the best for :data:`LIFT_SECONDS` as the compound of its convex pieces
    (:func:`~contactmech.dynamics.grasp_lift.lift_shape`)."""
    from contactmech.dynamics.grasp_lift import simulate_plan
    from contactmech.files.object_file import load_object
    from contactmech.grasp.synthesis import plan_grasps

    with resources.as_file(resources.files("contactmech") / "examples" / "object_mug.yaml") as path:
        mug = load_object(path)
    return simulate_plan(plan_grasps(mug, samples=200, top=1), 1, duration=LIFT_SECONDS)[0]


def _slope(model: str) -> float:
    """How far a block slides in :data:`SLOPE_SECONDS` on a slope of ``tan = 0.98 mu`` halfway
    between two edges of the 8-edge pyramid (above its ``mu cos(pi / 8) = 0.924 mu``) with
    the friction ``model``: 0 for the exact cone, which holds up to ``mu`` in every direction."""
    from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic

    mu, theta = 0.5, math.atan(0.98 * 0.5)
    azimuth = math.radians(90.0 + 22.5)  # t1, t2 of the normal z are +y, -x
    g = 9.81
    gravity = (
        g * math.sin(theta) * math.cos(azimuth),
        g * math.sin(theta) * math.sin(azimuth),
        -g * math.cos(theta),
    )
    block = SpatialBody("block", SpatialShape.box([0.1] * 3), 1.0, position=[0, 0, 0.05], mu=mu)
    scene = SpatialScene(
        (block,),
        (SpatialStatic.plane(mu=mu),),
        timestep=1e-3,
        duration=SLOPE_SECONDS,
        gravity=gravity,
        friction_model=model,
    )
    traj = simulate(scene)
    return float(np.linalg.norm(traj.poses[-1, 0, :3] - traj.poses[0, 0, :3]))


def _run(name: str, duration: float | None = None) -> tuple[SpatialScene, Trajectory]:
    with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
        scene = load_scene(path)
    assert isinstance(scene, SpatialScene), name  # the shipped 3-D examples
    return scene, simulate(scene, duration)


def spatial_section(ctx: ReportContext) -> Section:
    """The four 3-D examples against their closed forms, with figures and GIFs."""
    from contactmech.viz.spatial import animate_spatial, plot_spatial_panels

    stack, ts = _run("scene3d_stack.yaml", STACK_SECONDS)
    drift = float(np.abs(ts.poses[:, :, :2] - ts.poses[0, :, :2]).max())
    sink = float((ts.poses[0, :, 2] - ts.poses[:, :, 2]).max())
    plot_spatial_panels(stack, ts, ctx.out / "spatial_stack.png", title="3-D stack at rest")
    ball, tb = _run("scene3d_rolling_sphere.yaml")
    body = ball.bodies[0]
    r, v0, mu = body.shape.radius, float(body.velocity[0]), body.mu
    slip = tb.twists[:, 0, :3] + np.cross(tb.twists[:, 0, 3:], [0.0, 0.0, -r])
    rolling = np.flatnonzero(np.linalg.norm(slip, axis=1) < 1e-9)
    g = float(np.linalg.norm(ball.gravity))
    t_star = 2 * v0 / (7 * mu * g)
    t_roll = float(tb.times[rolling[0]]) if len(rolling) else math.nan
    plot_spatial_panels(ball, tb, ctx.out / "spatial_rolling.png", title="a ball starts rolling")
    lift, tl = _run("scene3d_two_finger_lift.yaml")
    slid = float(
        np.abs(
            (tl.poses[:, 0, 2] - tl.poses[:, 1, 2]) - (tl.poses[0, 0, 2] - tl.poses[0, 1, 2])
        ).max()
    )
    risen = float(tl.poses[-1, 0, 2] - tl.poses[0, 0, 2])
    frames = animate_spatial(lift, tl, ctx.out / "spatial_lift.gif", max_frames=40)
    mug, tm = _run("scene3d_mug_drop.yaml")
    mug_frames = animate_spatial(mug, tm, ctx.out / "spatial_mug.gif", max_frames=30)
    rest_height = float(mug.bodies[0].shape.offset[2])
    tilt = float(np.degrees(np.arccos(min(1.0, quaternion_to_matrix(tm.poses[-1, 0, 3:])[2, 2]))))
    failures = ts.lcp_failures + tb.lcp_failures + tl.lcp_failures + tm.lcp_failures
    cone_moved, pyramid_moved = _slope("cone"), _slope("pyramid")
    held, lifted, grasp_slip = _lifts()
    mug_lift = _mug_lift()
    steps = mug_lift.iterations
    mug_rise = 0.5 * 2.0 * 1e-6 * steps * (steps + 1)  # a h^2 n (n + 1) / 2, a = 2 m/s^2
    print(
        f"3-D: stack drift {drift:.1e} m, sink {sink:.1e} m; ball rolls at t = {t_roll:.3f} s "
        f"(2 v0 / (7 mu g) = {t_star:.3f} s); lifted box slid {slid:.1e} m"
    )
    rows = (
        ("stack of 3 cubes, drift / sink (m)", "0 / 0", f"{drift:.1e} / {sink:.1e}"),
        ("ball: time to roll (s)", f"{t_star:.4f}", f"{t_roll:.4f}"),
        ("ball: rolling speed / v0", f"{5 / 7:.6f}", f"{float(tb.twists[-1, 0, 0]) / v0:.6f}"),
        ("lift: box slip on the fingers (m)", "0 (2 mu F > m (g + a))", f"{slid:.1e}"),
        ("mug: centre of mass at rest (m)", f"{rest_height:.6f}", f"{tm.poses[-1, 0, 2]:.6f}"),
        ("mug: tilt at rest (deg)", "0", f"{tilt:.1e}"),
        (
            f"slope tan = 0.98 mu between pyramid edges: slid in {SLOPE_SECONDS:g} s (m)",
            "0 (cone) / > 0 (pyramid)",
            f"{cone_moved:.1e} / {pyramid_moved:.1e}",
        ),
        (
            f"can: best planned grasps held in a {LIFT_SECONDS:g} s lift (largest slip, m)",
            f"{lifted} of {lifted} (force closure, twice the least squeeze)",
            f"{held} of {lifted} ({grasp_slip:.1e})",
        ),
        (
            f"mug: best planned grasp (its wall) lifted {LIFT_SECONDS:g} s: rise (m), slip (m)",
            f"{mug_rise:.6f}, 0 (held)",
            f"{mug_lift.lift:.6f}, {mug_lift.slip:.1e} ({mug_lift.status.value})",
        ),
    )
    return Section(
        key="spatial",
        title="Contact dynamics in 3-D",
        notes="§2.4.2 Extended-Body Contact Mechanics (the Stewart–Trinkle LCP with a friction "
        "pyramid or the exact cone in space)",
        paragraphs=(
            "The planar step's stages with spatial bodies: Euler's equations by the implicit "
            "midpoint rule (a free body keeps its energy and |L|), face manifolds of up to four "
            "points, the friction pyramid of the scene's edges (exact along an edge, "
            "μ cos(π/d) halfway between two) or the exact circular cone (friction: {model: "
            "cone}: each contact solved exactly inside the NSGS, stick threshold μ in every "
            "direction, certified by the cone's natural map), the same island LCP, energy "
            "guard and position correction as in the plane.",
            f"The lifted box rose {risen:.3f} m with the fingers in {tl.times[-1]:.1f} s. "
            "The shipped mug is not convex: it is simulated as the compound of its floor "
            "prism and 48 convex wall sectors (their union is the mug, their mass properties "
            "its own); dropped tilted by 10° on a table it lands on its rim and comes to rest "
            f"upright. LCP failures over the four runs: {failures}. Lifted by two pads "
            "pinching its wall (force-controlled fingers, twice the least squeeze), the mug "
            "is the same compound; on its concave inner wall, where a rigid flat pad cannot "
            "sit, the finger is a point finger, and the pad passes the torsion about the "
            "chord alone. Held by the planner's best grasp, a pinch of its 5 mm wall, the mug "
            "rises with the fingers as one rigid group.",
        ),
        figures=(
            Figure("spatial_stack.png", "a stack of three cubes at rest"),
            Figure("spatial_rolling.png", "a ball launched sliding starts rolling"),
            Figure("spatial_lift.gif", f"two fingers squeeze and lift a box ({frames} frames)"),
            Figure("spatial_mug.gif", f"the mug dropped on a table ({mug_frames} frames)"),
        ),
        tables=(Table(("check", "closed form", "simulated"), rows, "h = 1 ms"),),
        numbers={
            "stack_drift": drift,
            "stack_sink": sink,
            "time_to_roll": t_roll,
            "time_to_roll_closed_form": t_star,
            "lift_slip": slid,
            "mug_rest_height": float(tm.poses[-1, 0, 2]),
            "mug_rest_tilt_deg": tilt,
            "slope_slid_cone": cone_moved,
            "slope_slid_pyramid": pyramid_moved,
            "lcp_failures": failures,
            "planned_lifts_held": held,
            "planned_lifts": lifted,
            "mug_lift": mug_lift.to_dict(),
            "mug_lift_rise_closed_form": mug_rise,
        },
    )
