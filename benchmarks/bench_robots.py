"""Robot arms in the simulator: speed and fidelity beside pymunk's pivot joints.

Speed (``workloads``): steps per second of ``simulate`` on a free one-link pendulum (a
1 kg, 1 m link released 0.5 rad from the bottom, h = 1 ms) against pymunk 7 with the same
link as a body on a ``PivotJoint`` (10 iterations); the answers agree when both angles are
within :data:`AGREE_TOL` rad after the run. And the two-link arms of
``examples/scene_arm_floor.yaml`` (joint PD, pushing a box along the floor) and
``examples/scene_arm_push.yaml`` (task-space control, tip behind a box): the compiled robot
step (``engine="auto"``) against the reference robot step (``engine="reference"``, the step
these scenes ran on before) in the same run; the answers agree when the final joint angles
are within :data:`ARM_AGREE` rad. Every rate follows a short warm-up run (numba compiles the
kernels on a fresh cache). Targets: the pendulum >= 0.25x pymunk, the arm scene
:data:`ARM_AIM` times the reference step (the issue's "20x today"; :data:`ARM_BEFORE` was
its rate unloaded).

Fidelity (``fidelity``): the pendulum's period against the small-angle closed form
``2 pi sqrt(I_pivot / (m g l_c))`` at 0.05 rad and its largest energy deviation over 5 s
relative to the swing's energy, for both engines (contactmech's bound is ``h omega``,
tests/dynamics/test_robots.py). ``--quick`` runs shorter.
"""

from __future__ import annotations

import math
import time
from importlib import resources

import numpy as np

from benchmarks.workload import FidelityCheck, Measurement, PeerMissing, Workload
from contactmech.dynamics import Link, PlanarArm, Robot, Scene, simulate
from contactmech.files.scene_file import load_scene

__all__ = ["AGREE_TOL", "ARM_AGREE", "ARM_AIM", "ARM_BEFORE", "fidelity", "workloads"]

#: Pendulum angles (rad) of the two engines agree within this after the run.
AGREE_TOL = 1e-2
#: The arm scene's steps/s before the arm dynamics were compiled (RESULTS.md, unloaded), and
#: the speed-up aimed at (a figure of another run: compare under the same load).
ARM_BEFORE = 752.0
ARM_AIM = 20.0
#: The arm scenes' final joint angles (rad) on the two steps agree within this.
ARM_AGREE = 1e-6
H = 0.001
M, L, W = 1.0, 1.0, 0.05
I_PIVOT = M * (L**2 + W**2) / 12.0 + M * (L / 2) ** 2
OMEGA = math.sqrt(M * 9.81 * (L / 2) / I_PIVOT)


def _ours(amplitude: float, duration: float) -> tuple[np.ndarray, np.ndarray, float]:
    arm = PlanarArm("p", links=(Link(L, M, width=W),), q0=[-math.pi / 2 + amplitude])
    start = time.perf_counter()
    traj = simulate(Scene((), robots=[Robot(arm)], timestep=H, duration=duration))
    elapsed = time.perf_counter() - start
    return traj.robots["p"].q[:, 0] + math.pi / 2, traj.energy, elapsed


def _pymunk(amplitude: float, duration: float) -> tuple[np.ndarray, np.ndarray, float]:
    try:
        import pymunk
    except ImportError as exc:  # pragma: no cover - pymunk is in the bench extra
        raise PeerMissing("pymunk") from exc
    space = pymunk.Space()
    space.gravity = (0.0, -9.81)
    space.iterations = 10
    body = pymunk.Body(M, M * (L**2 + W**2) / 12.0)
    phi = -math.pi / 2 + amplitude
    body.position = (0.5 * L * math.cos(phi), 0.5 * L * math.sin(phi))
    body.angle = phi
    joint = pymunk.PivotJoint(space.static_body, body, (0.0, 0.0))
    space.add(body, joint)
    steps = round(duration / H)
    theta, energy = np.zeros(steps + 1), np.zeros(steps + 1)

    def record(i: int) -> None:
        theta[i] = body.angle + math.pi / 2
        v = body.velocity
        energy[i] = (
            0.5 * M * (v.x**2 + v.y**2) + 0.5 * body.moment * body.angular_velocity**2
        ) + M * 9.81 * body.position.y

    record(0)
    start = time.perf_counter()
    for i in range(steps):
        space.step(H)
        record(i + 1)
    return theta, energy, time.perf_counter() - start


def _rate(run, duration: float):  # type: ignore[no-untyped-def]
    def measure() -> Measurement:
        run(0.5, 0.01)  # compiles on a fresh cache: not part of the rate
        theta, _, elapsed = run(0.5, duration)
        return Measurement(round(duration / H) / elapsed, float(theta[-1]))

    return measure


def _arm(name: str, duration: float, engine: str):  # type: ignore[no-untyped-def]
    def measure() -> Measurement:
        source = resources.files("contactmech") / "examples" / name
        with resources.as_file(source) as path:
            scene = load_scene(path)
        simulate(scene, 0.01, engine=engine)  # compiles on a fresh cache: not part of the rate
        start = time.perf_counter()
        traj = simulate(scene, duration, engine=engine)
        rate = traj.steps / (time.perf_counter() - start)
        return Measurement(rate, np.concatenate([r.q[-1] for r in traj.robots.values()]))

    return measure


def _same_angles(a: object, b: object) -> bool:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max()) <= ARM_AGREE


def workloads(quick: bool) -> list[Workload]:
    """Pendulum steps/s against pymunk, and the arm scenes' compiled step against the
    reference one."""
    duration = 0.5 if quick else 2.0
    arm_duration = 0.3 if quick else 1.0
    return [
        Workload(
            group="robots",
            name="simulate, one-link pendulum (robot arm)",
            unit="steps/s",
            ours=_rate(_ours, duration),
            peer_name="pymunk (PivotJoint, 10 iterations)",
            peer=_rate(_pymunk, duration),
            higher_is_better=True,
            agree=lambda a, b: abs(float(a) - float(b)) <= AGREE_TOL,  # type: ignore[arg-type]
            target=0.25,
            note=f"the angles agree within {AGREE_TOL:g} rad after {duration:g} s",
        ),
        *(
            Workload(
                group="robots",
                name=f"simulate, {label}",
                unit="steps/s",
                ours=_arm(scene, arm_duration, "auto"),
                peer_name="contactmech reference robot step (same run)",
                peer=_arm(scene, arm_duration, "reference"),
                higher_is_better=True,
                agree=_same_angles,
                target=ARM_AIM,
                note=f"examples/{scene}: the compiled robot step against the reference one "
                f"(the step before it); the final joint angles agree within {ARM_AGREE:g} rad",
            )
            for label, scene in (
                ("two-link arm pushing a box on the floor (joint PD)", "scene_arm_floor.yaml"),
                ("two-link arm behind a box (task space)", "scene_arm_push.yaml"),
            )
        ),
    ]


def _pendulum_metrics(run, duration: float):  # type: ignore[no-untyped-def]
    def measure() -> dict[str, float]:
        theta, _, _ = run(0.05, duration)
        cross = np.flatnonzero(np.sign(theta[:-1]) != np.sign(theta[1:]))
        crossings = cross * H - theta[cross] / (theta[cross + 1] - theta[cross]) * H
        period = 2.0 * float(np.diff(crossings).mean())  # zero crossings: half a period apart
        _, energy, _ = run(0.5, duration)
        swing = M * 9.81 * (L / 2) * (1 - math.cos(0.5))
        return {
            "period error (rel)": abs(period * OMEGA / (2 * math.pi) - 1),
            "energy deviation / swing energy": float(np.abs(energy - energy[0]).max() / swing),
        }

    return measure


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Pendulum period and energy, contactmech against pymunk."""
    duration = 2.0 if quick else 5.0
    scenario = f"pendulum, {duration:g} s at h = 1 ms (period at 0.05 rad, energy at 0.5 rad)"
    return [
        FidelityCheck(scenario, "contactmech", _pendulum_metrics(_ours, duration)),
        FidelityCheck(scenario, "pymunk", _pendulum_metrics(_pymunk, duration)),
    ]
