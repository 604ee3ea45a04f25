"""Report section: control through contact — impedance, hybrid position–force control, a mode
schedule and a DMP-driven wipe, each a shipped scene run in the simulator (course outline,
part 4; the notes' chapter 2 has no control section)."""

from __future__ import annotations

from importlib import resources
from typing import Any

import numpy as np

from contactmech.dynamics.bodies import ShapeType
from contactmech.dynamics.simulate import Scene, Trajectory, simulate
from contactmech.files.scene_file import load_planar_scene
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["CONTROL_SCENES", "control_section"]

#: The shipped scenes this section runs, in order.
CONTROL_SCENES = (
    "scene_impedance_wall.yaml",
    "scene_hybrid_wall.yaml",
    "scene_mode_schedule.yaml",
    "scene_dmp_wipe.yaml",
)


def _scene(name: str) -> Scene:
    with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
        return load_planar_scene(path)


def _walls(
    scene: Scene, near: np.ndarray, half: float = 0.35
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Segments of the scene's half-planes, centred on the point of each line nearest ``near``."""
    out = []
    for geom in scene.static:
        if geom.type is ShapeType.HALFPLANE:
            t = np.array([-geom.normal[1], geom.normal[0]])
            centre = geom.point + t * float(t @ (near - geom.point))
            out.append((centre - half * t, centre + half * t))
    return out


def _figure(
    ctx: ReportContext,
    name: str,
    scene: Scene,
    traj: Trajectory,
    direction: np.ndarray,
    target: float | None,
    reference: tuple[np.ndarray, np.ndarray] | None = None,
) -> str:
    import matplotlib.pyplot as plt

    from contactmech.viz.control import plot_control_run

    run = traj.robots["arm"]
    ctl: Any = scene.robots[0].controller
    fig = plot_control_run(
        traj.times,
        run.ee_pose[:, :2],
        traj.times[:-1],
        run.contact_force,
        direction,
        target_force=target,
        reference=reference,
        segments=_walls(scene, run.ee_pose[:, :2].mean(axis=0)),
        switch_times=list(getattr(ctl, "switch_times", [])),
        modes=list(getattr(ctl, "modes", [])),
        title=name,
    )
    file = name.replace(".yaml", ".png")
    fig.savefig(ctx.out / file, dpi=80)
    plt.close(fig)
    return file


def control_section(ctx: ReportContext) -> Section:
    """Run the four control scenes; check them against the closed forms of
    tests/control/test_control_scenes.py."""
    runs: dict[str, tuple[Scene, Trajectory]] = {}
    for name in CONTROL_SCENES:
        scene = _scene(name)
        runs[name] = (scene, simulate(scene))
    push_x = np.array([1.0, 0.0])
    push_down = np.array([0.0, -1.0])
    numbers: dict[str, Any] = {}
    figures = []
    ctl: Any

    # impedance: at rest against the rigid wall f = K (x_d - x_w) = 100 x 0.05 = 5 N
    scene, traj = runs["scene_impedance_wall.yaml"]
    run = traj.robots["arm"]
    ctl = scene.robots[0].controller
    x_d = ctl.reference.end[0]
    x_w = float(run.ee_pose[-1, 0])
    expected = float(ctl.stiffness[0, 0] * (x_d - x_w))
    imp_force = float(-run.contact_force[-1, 0])
    numbers["impedance"] = {
        "force": imp_force,
        "expected": expected,
        "relative_error": abs(imp_force - expected) / expected,
        "x_w": x_w,
    }
    figures.append(
        Figure(
            _figure(ctx, "scene_impedance_wall.yaml", scene, traj, push_x, expected),
            "impedance control pressing on the wall",
        )
    )

    # hybrid: normal force at steady state vs f_d, end effector at its target along the wall
    scene, traj = runs["scene_hybrid_wall.yaml"]
    run = traj.robots["arm"]
    ctl = scene.robots[0].controller
    f_d = float(ctl.target_force[0])
    last = slice(-int(0.3 / scene.timestep), None)
    normal = -run.contact_force[:, 0]
    speed = np.abs(np.diff(run.ee_pose[:, 1])) / scene.timestep
    sliding = (speed > 0.05) & (normal > 1.0)
    ratio = (
        float(np.median(run.contact_force[sliding, 1] / normal[sliding]))
        if sliding.any()
        else float("nan")
    )
    numbers["hybrid"] = {
        "target_force": f_d,
        "steady_force": float(np.mean(normal[last])),
        "steady_force_error": float(np.max(np.abs(normal[last] - f_d)) / f_d),
        "target_y": float(ctl.reference.end[1]),
        "final_y": float(run.ee_pose[-1, 1]),
        "sliding_friction_ratio": ratio,
    }
    ref = (ctl.reference.times, ctl.reference.positions)
    figures.append(
        Figure(
            _figure(ctx, "scene_hybrid_wall.yaml", scene, traj, push_x, f_d, ref),
            "hybrid control sliding along the wall against friction",
        )
    )

    # mode schedule: the switch to force control at the first measured contact
    scene, traj = runs["scene_mode_schedule.yaml"]
    run = traj.robots["arm"]
    ctl = scene.robots[0].controller
    first = int(np.argmax(run.in_contact))
    numbers["schedule"] = {
        "modes": list(ctl.modes),
        "switch_times": [float(t) for t in ctl.switch_times],
        "first_contact": float(traj.times[first]),
    }
    figures.append(
        Figure(
            _figure(ctx, "scene_mode_schedule.yaml", scene, traj, push_x, 5.0),
            "mode schedule: approach, press, release",
        )
    )

    # DMP wipe: hybrid control, the DMP along the floor, the normal force servoed to f_d
    scene, traj = runs["scene_dmp_wipe.yaml"]
    run = traj.robots["arm"]
    ctl = scene.robots[0].controller
    times = traj.times[:-1]
    # the rollout covers the first half of the reference (then it comes to rest)
    start = ctl.reference.times[0]
    end = start + 0.5 * (ctl.reference.times[-1] - start)
    wiping = (times >= start) & (times <= end)
    target_n = float(-ctl.target_force[1])
    wipe_n = run.contact_force[wiping, 1]
    x_ref = np.array([ctl.reference.at(t)[0][0] for t in times[wiping]])
    numbers["dmp_wipe"] = {
        "target_normal_force": target_n,
        "mean_normal_force": float(np.mean(wipe_n)),
        "min_normal_force": float(np.min(wipe_n)),
        "max_normal_force": float(np.max(wipe_n)),
        "max_normal_force_error": float(np.max(np.abs(wipe_n - target_n)) / target_n),
        "max_tracking_error": float(np.max(np.abs(run.ee_pose[:-1][wiping, 0] - x_ref))),
        "in_contact_fraction": float(np.mean(run.in_contact[wiping])),
        "stroke": [float(np.min(run.ee_pose[:, 0])), float(np.max(run.ee_pose[:, 0]))],
    }
    figures.append(
        Figure(
            _figure(
                ctx,
                "scene_dmp_wipe.yaml",
                scene,
                traj,
                push_down,
                target_n,
                (ctl.reference.times, ctl.reference.positions),
            ),
            "DMP-driven wipe along the floor",
        )
    )

    # tau = J^T f on the two-link arm at q = (0, pi/2) (tests/control/test_impedance.py)
    arm = runs["scene_impedance_wall.yaml"][0].robots[0].arm
    tau = arm.jacobian([0.0, np.pi / 2]).T @ np.array([10.0, 0.0])
    numbers["jacobian_transpose_tau"] = tau.tolist()

    hy, sc, wp, im = (
        numbers["hybrid"],
        numbers["schedule"],
        numbers["dmp_wipe"],
        numbers["impedance"],
    )
    paragraphs = (
        "Controllers see only the measured state of their arm (joint angles and rates, "
        "end-effector pose and velocity, the contact force on the end-effector link) and run "
        "in the Stewart–Trinkle simulator against rigid contact with exact Coulomb friction. "
        "Impedance control F = K (x_d − x) − D ẋ, τ = Jᵀ F + g(q) (Hogan 1985); explicit force "
        "control (PI on the measured force); hybrid position–force control (Raibert and Craig "
        "1981) with a selection matrix in a task frame; mode schedules that switch controllers "
        "on contact events; operational-space control τ = Jᵀ Λ (ẍ_d + K_p e + K_d ė − J̇ q̇) + "
        "C q̇ + g with Λ = (J M⁻¹ Jᵀ)⁻¹ (Khatib 1987) damped near singularities.",
        f"scene_impedance_wall.yaml: K = 100 N/m commanded 5 cm past the wall presses with "
        f"{im['force']:.4f} N (K (x_d − x_w) = {im['expected']:.4f} N; error "
        f"{im['relative_error']:.1e}). The two-link arm at q = (0, π/2) pressing "
        f"with f = (10, 0) needs τ = Jᵀ f = ({tau[0]:g}, {tau[1]:g}).",
        "scene_hybrid_wall.yaml: the wall normal is force controlled "
        f"(f_d = {hy['target_force']:g} N), the wall tangent position controlled; over the "
        "last 0.3 s the normal force is "
        f"{hy['steady_force']:.4f} N (worst deviation {100 * hy['steady_force_error']:.2f} %), "
        f"and the end effector ends at y = {hy['final_y']:.4f} (target {hy['target_y']:g}) "
        f"after sliding with friction/normal = {hy['sliding_friction_ratio']:.3f} (μ = 0.3).",
        f"scene_mode_schedule.yaml: modes {' → '.join(sc['modes'])}, switching at "
        f"{', '.join(f'{t:.3f}' for t in sc['switch_times'])} s; the first contact impulse is "
        f"in the step from {sc['first_contact']:.3f} s, which the controller measures at its "
        "next call.",
        "scene_dmp_wipe.yaml: a DMP imitates a wiping pass and its rollout is the "
        "position reference of hybrid control along the floor, while the normal is force "
        f"controlled to f_d = {wp['target_normal_force']:g} N (the force servo also makes the "
        "approach). With the law's decoupling (the arm's inertia couples tangential forces "
        "into the normal one; the law cancels that coupling and the measured friction) the "
        f"normal force over the stroke is {wp['mean_normal_force']:.3f} N on average "
        f"({wp['min_normal_force']:.3f} – {wp['max_normal_force']:.3f} N, worst deviation "
        f"{100 * wp['max_normal_force_error']:.1f} %) and the end effector follows the DMP "
        f"within {1000 * wp['max_tracking_error']:.1f} mm, sliding against friction μ = 0.3, "
        f"in contact {100 * wp['in_contact_fraction']:.0f} % of the time.",
    )
    rows = (
        ("impedance vs K (x_d − x_w)", f"{im['force']:.4f} N", f"{im['expected']:.4f} N"),
        ("hybrid: steady normal force", f"{hy['steady_force']:.4f} N", f"{hy['target_force']:g} N"),
        (
            "hybrid: final position along the wall",
            f"{hy['final_y']:.4f} m",
            f"{hy['target_y']:g} m",
        ),
        ("hybrid: friction / normal while sliding", f"{hy['sliding_friction_ratio']:.4f}", "0.3"),
        (
            "schedule: first switch",
            f"{sc['switch_times'][0]:.3f} s",
            f"first contact {sc['first_contact']:.3f} s",
        ),
        (
            "wipe: mean normal force",
            f"{wp['mean_normal_force']:.3f} N",
            f"{wp['target_normal_force']:.3f} N",
        ),
        (
            "wipe: worst normal-force deviation",
            f"{100 * wp['max_normal_force_error']:.2f} %",
            "< 5 %",
        ),
        (
            "wipe: worst error along the DMP path",
            f"{1000 * wp['max_tracking_error']:.2f} mm",
            "a few mm",
        ),
    )
    return Section(
        key="control",
        title="Control through contact",
        notes="course outline, part 4: Controls for Manipulation (chapter 2 has no control "
        "section)",
        paragraphs=paragraphs,
        figures=tuple(figures),
        tables=(Table(("check", "measured", "expected"), rows, "Numbers of this run"),),
        numbers=numbers,
    )
