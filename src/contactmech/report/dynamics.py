"""Report section: contact dynamics with Stewart–Trinkle time stepping (notes §2.4)."""

from __future__ import annotations

import dataclasses
import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli.simulate import format_final_states, summary
from contactmech.dynamics.bodies import combine_friction
from contactmech.dynamics.explain import apex_heights
from contactmech.dynamics.simulate import Scene, Trajectory, simulate
from contactmech.files.scene_file import load_planar_scene
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_SCENE", "INCLINE_TIME", "SLIDING_MU", "dynamics_section", "simulate_summary"]

#: The shipped scene whose run the demo prints and keeps under ``"simulate"``.
DEMO_SCENE = "scene_slide_bounce.yaml"

#: The block's friction in the sliding variant of ``scene_incline.yaml``.
SLIDING_MU = 0.2
#: Seconds of the incline runs (enough to tell sticking from sliding).
INCLINE_TIME = 0.6


def _scene(name: str) -> Scene:
    with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
        return load_planar_scene(path)


def _panels(scene: Scene, traj: Trajectory, path: Path, title: str) -> None:
    from contactmech.viz.trajectory_panels import plot_trajectory_panels

    plot_trajectory_panels(scene, traj, path, title=title)


def simulate_summary(out: Path) -> dict[str, Any]:
    """Simulate :data:`DEMO_SCENE`, print the table of ``contactmech simulate``, write
    ``simulation.png`` into ``out``; the demo's ``"simulate"`` entry (the ``--json`` summary
    of the run, the scene's name and the figure)."""
    scene = _scene(DEMO_SCENE)
    traj = simulate(scene)
    print(f"Simulation (examples/{DEMO_SCENE}): a box slides to rest, a ball bounces")
    print(format_final_states(traj))
    figure = out / "simulation.png"
    _panels(scene, traj, figure, f"examples/{DEMO_SCENE}")
    return {"scene": DEMO_SCENE, **summary(scene, traj), "figures": [figure.name]}


def dynamics_section(ctx: ReportContext) -> Section:
    """A bounce, an incline that sticks and one that slides, a stack at rest, a GIF."""
    from contactmech.viz.animate import animate_scene

    out = ctx.out
    simulated = simulate_summary(out)
    bounce = _scene(DEMO_SCENE)
    tb = simulate(bounce)
    frames = animate_scene(bounce, tb, out / "simulation.gif")
    box, ball = bounce.names.index("box"), bounce.names.index("ball")
    g = float(np.linalg.norm(bounce.gravity))
    v0 = float(tb.twists[0, box, 0])
    mu_box = combine_friction(bounce.bodies[box].mu, bounce.static[0].mu)
    stop = v0**2 / (2 * mu_box * g)
    slid = float(tb.poses[-1, box, 0] - tb.poses[0, box, 0])
    r = bounce.bodies[ball].shape.radius
    drop = float(tb.poses[0, ball, 1]) - r
    e = bounce.bodies[ball].restitution
    apexes = apex_heights(tb.poses[:, ball, 1] - r)[:3]
    predicted = [e ** (2 * k) * drop for k in range(1, len(apexes) + 1)]

    incline = _scene("scene_incline.yaml")
    ti = simulate(incline, INCLINE_TIME)
    ground = incline.static[0]
    slope = math.atan2(-ground.normal[0], ground.normal[1])
    block = incline.names.index("block")
    stuck = float(np.hypot(*(ti.poses[-1, block, :2] - ti.poses[0, block, :2])))
    _panels(incline, ti, out / "incline_stick.png", "examples/scene_incline.yaml")
    slider = dataclasses.replace(incline.bodies[block], mu=SLIDING_MU)
    sliding = dataclasses.replace(incline, bodies=(slider,))
    ts = simulate(sliding, INCLINE_TIME)
    mu_pair = combine_friction(SLIDING_MU, ground.mu)
    a_pred = g * (math.sin(slope) - mu_pair * math.cos(slope))
    s = float(np.hypot(*(ts.poses[-1, 0, :2] - ts.poses[0, 0, :2])))
    a_meas = 2 * s / float(ts.times[-1]) ** 2
    _panels(sliding, ts, out / "incline_slide.png", f"the incline's block with μ = {SLIDING_MU}")

    stack = _scene("scene_stack.yaml")
    tk = simulate(stack)
    boxes = [stack.names.index(n) for n in ("bottom", "middle", "top")]
    drift = float(np.abs(tk.poses[:, boxes, :2] - tk.poses[0, boxes, :2]).max())
    speed = float(np.abs(tk.twists[:, boxes, :2]).max())
    _panels(stack, tk, out / "stack.png", "examples/scene_stack.yaml")

    rows = (
        ("box slide distance (m)", f"{slid:.4f}", f"v0²/(2 μ g) = {stop:.4f}"),
        *(
            (f"ball apex after bounce {k + 1} (m)", f"{a:.4f}", f"e^{2 * (k + 1)} h0 = {p:.4f}")
            for k, (a, p) in enumerate(zip(apexes, predicted))
        ),
        (
            f"incline block, μ = {incline.bodies[block].mu:g}: moved (m)",
            f"{stuck:.2e}",
            f"0 (tan {math.degrees(slope):.0f}° < μ: sticks)",
        ),
        (
            f"incline block, μ = {SLIDING_MU}: acceleration (m/s²)",
            f"{a_meas:.4f}",
            f"g (sin θ - μ cos θ) = {a_pred:.4f}",
        ),
        ("stack: largest drift of a box (m)", f"{drift:.2e}", "0 (at rest)"),
    )
    paragraphs = (
        "Each step solves one LCP for the contact impulses (Stewart–Trinkle, Algorithm 1 of "
        "the notes) and the figures plot the trajectories: snapshots on the left, height, "
        "speed, energy and the number of contacts against time on the right.",
        f"Bounce: a box slides from {v0:.3g} m/s and stops after {slid:.4f} m (Coulomb "
        f"friction predicts {stop:.4f} m); a ball dropped from {drop:.3g} m with restitution "
        f"{e:g} rebounds to {', '.join(f'{a:.4f}' for a in apexes)} m against "
        f"e^(2k) h0 = {', '.join(f'{p:.4f}' for p in predicted)} m. The animation shows "
        f"{frames} frames of it.",
        f"Incline of {math.degrees(slope):.1f}°: the block (pair μ = "
        f"{combine_friction(incline.bodies[block].mu, ground.mu):.3g} > tan θ = "
        f"{math.tan(slope):.3f}) sticks and moves {stuck:.1e} m; with μ = {SLIDING_MU} "
        f"(pair μ {mu_pair:.3f} < tan θ) it slides with {a_meas:.4f} m/s² against "
        f"g (sin θ - μ cos θ) = {a_pred:.4f} m/s². A stack of three boxes stays at rest "
        f"(largest drift {drift:.1e} m, largest speed {speed:.1e} m/s) while a hexagon falls "
        "beside it.",
    )
    return Section(
        key="dynamics",
        title="Contact dynamics",
        notes="§2.4.1 Point Mass Rigid-Body Contact Mechanics, §2.4.2 Extended-Body Contact "
        "Mechanics: Time-stepping and the simulation algorithm",
        paragraphs=paragraphs,
        figures=(
            Figure(simulated["figures"][0], "a box slides, a ball bounces"),
            Figure("simulation.gif", "animation of the bounce"),
            Figure("incline_stick.png", "incline: the block sticks, the disk rolls"),
            Figure("incline_slide.png", f"incline: the block slides (μ = {SLIDING_MU})"),
            Figure("stack.png", "a stack at rest"),
        ),
        tables=(Table(("quantity", "simulated", "closed form"), rows, "Measured in this run"),),
        numbers={
            "box_slide": {"simulated": slid, "predicted": stop},
            "ball_apexes": {"simulated": apexes.tolist(), "predicted": predicted},
            "incline_stick_displacement": stuck,
            "incline_slide_acceleration": {"simulated": a_meas, "predicted": a_pred},
            "stack_drift": drift,
            "animation_frames": frames,
        },
        summary={"simulate": simulated},
    )
