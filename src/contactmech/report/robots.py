"""Report section: planar robot arms in the Stewart–Trinkle step
(:mod:`contactmech.dynamics.robot_step`)."""

from __future__ import annotations

import math
from importlib import resources

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.control.arm.joint_pd import JointPD
from contactmech.dynamics import Link, PlanarArm, Robot, Scene, StaticGeometry, simulate
from contactmech.files.scene_file import load_planar_scene
from contactmech.kinematics import PlanarFinger, joint_torques
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["robot_section"]

#: Planar gravity, m/s².
GRAVITY = np.array([0.0, -STANDARD_GRAVITY])


def _pendulum() -> dict[str, float]:
    """Period at 0.05 rad and energy deviation of the free one-link pendulum."""
    h, m, length, width = 1e-3, 1.0, 1.0, 0.05
    i_pivot = m * (length**2 + width**2) / 12.0 + m * (length / 2) ** 2
    omega = math.sqrt(m * STANDARD_GRAVITY * (length / 2) / i_pivot)
    arm = PlanarArm("p", links=(Link(length, m, width=width),), q0=np.array([-math.pi / 2 + 0.05]))
    traj = simulate(Scene((), robots=[Robot(arm)], timestep=h, duration=1.7))
    theta = traj.robots["p"].q[:, 0] + math.pi / 2
    cross = np.flatnonzero(np.sign(theta[:-1]) != np.sign(theta[1:]))
    times = traj.times[cross] - theta[cross] / (theta[cross + 1] - theta[cross]) * h
    period = 2.0 * float(np.diff(times).mean())
    swing = traj.energy[0] - arm.energy([-math.pi / 2], [0.0], [0.0, -STANDARD_GRAVITY])
    deviation = float(np.abs(traj.energy - traj.energy[0]).max() / swing)
    return {
        "period": period,
        "period_closed_form": 2 * math.pi / omega,
        "energy_deviation": deviation,
        "energy_bound": h * omega,
    }


def _press() -> dict[str, list[float]]:
    """The arm of tests/dynamics/test_robots.py pressing with f = (2, -10) N on the floor."""
    r, l1, l2 = 0.025, 0.8, 0.6
    arm = PlanarArm(
        "arm",
        links=(Link(l1, 1.0, width=2 * r), Link(l2, 0.5, width=2 * r)),
        base=np.array([0.0, l2 + r]),
        q0=np.array([0.0, -math.pi / 2]),
    )
    force = np.array([[2.0, -10.0]])
    finger = PlanarFinger(lengths=np.array([l1, l2 + r]), base=np.array([0.0, l2 + r]))
    tau0 = joint_torques([finger], [arm.q0], force)
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    scene = Scene(
        (),
        (floor,),
        robots=[Robot(arm, JointPD(arm, GRAVITY, kp=0.0, kd=0.0, feedforward=tau0))],
        duration=0.02,
    )
    traj = simulate(scene)
    return {"tau": tau0.tolist(), "floor_force": traj.robots["arm"].contact_force[-1].tolist()}


def robot_section(ctx: ReportContext) -> Section:
    """Pendulum against its closed forms, the pressing arm against joint_torques, the arm scene."""
    from contactmech.viz.robots import plot_robot_panels

    pend = _pendulum()
    press = _press()
    name = "scene_arm_floor.yaml"
    with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
        scene = load_planar_scene(path)
    traj = simulate(scene)
    plot_robot_panels(scene, traj, ctx.out / "robots.png", title=f"examples/{name}")
    arm = traj.robots["arm"]
    numbers = {
        **pend,
        "press_tau": press["tau"],
        "press_floor_force": press["floor_force"],
        "arm_floor_lcp_failures": traj.lcp_failures,
        "arm_floor_box_x": float(traj.poses[-1, 0, 0]),
        "arm_floor_final_force": arm.contact_force[-1].tolist(),
    }
    fx, fy = press["floor_force"]
    paragraphs = (
        "Planar serial arms are generalized-coordinate bodies of the same Stewart–Trinkle step "
        "as the free bodies: M(q) q̈ + C(q, q̇) q̇ + g(q) = τ + J_cᵀ λ, the system velocity "
        "stacking body twists and joint rates, one LCP per island with the rows of a link "
        "point from (∂p/∂q)ᵀ. Links are capsules or boxes; they collide with bodies, static "
        "geometry and other arms, not with their own arm. Controllers see only the measured "
        "state and run at their own rate.",
        f"A free one-link pendulum (1 kg, 1 m) released 0.05 rad from the bottom swings with "
        f"period {pend['period']:.5f} s against 2π√(I_pivot/(m g l_c)) = "
        f"{pend['period_closed_form']:.5f} s; its energy stays within "
        f"{pend['energy_deviation']:.2e} of the swing energy, inside the semi-implicit Euler "
        f"bound h ω = {pend['energy_bound']:.2e}.",
        f"An arm pressing its capsule end on the floor with the torques joint_torques "
        f"gives for f = (2, −10) N, τ = ({press['tau'][0]:g}, {press['tau'][1]:g}) N m, gets "
        f"the floor force λ/h = ({fx:.6g}, {fy:.6g}) N = −f.",
        f"The figure: examples/{name}, a two-link arm under joint PD control with gravity "
        "compensation drives its tip down to the floor and sweeps a box away; at the end "
        f"the tip rests on the floor with force ({arm.contact_force[-1][0]:.3g}, "
        f"{arm.contact_force[-1][1]:.3g}) N ({traj.lcp_failures} LCP failures).",
    )
    return Section(
        key="robots",
        title="Robot arms in the simulator",
        notes="§2.4.2 Stewart–Trinkle time stepping, with the manipulator's M(q), C, g",
        paragraphs=paragraphs,
        figures=(Figure("robots.png", "arm snapshots, joint angles, contact force, energy"),),
        tables=(
            Table(
                ("check", "simulated", "closed form"),
                (
                    (
                        "pendulum period (s)",
                        f"{pend['period']:.5f}",
                        f"{pend['period_closed_form']:.5f}",
                    ),
                    (
                        "pendulum energy deviation / swing energy",
                        f"{pend['energy_deviation']:.2e}",
                        f"≤ h ω = {pend['energy_bound']:.2e}",
                    ),
                    ("floor force on the pressing arm (N)", f"({fx:.6g}, {fy:.6g})", "(-2, 10)"),
                ),
                "Numbers of this run",
            ),
        ),
        numbers=numbers,
    )
