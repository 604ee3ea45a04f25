"""Simulator speed and fidelity, side by side with pymunk 7 (and MuJoCo when installed).

Speed (``workloads``): ``simulate`` steps per second on resting stacks of 1, 5, 10, 20 boxes
(0.2 m squares of 1 kg, mu = 0.5, h = 1 ms, on a half-plane floor) against pymunk with 10
iterations on the same boxes; and a pile of 100 circles in a box (contactmech only until the
reference path is a separate entry point: hex-packed and at rest, it is one island of about
280 contacts, an LCP of about 1,100 unknowns per step). Each engine runs the same scene from
rest; the answers agree when, after the first 50 steps (200 in the full run), every box is
within :data:`AGREE_TOL` of where the other engine put it.

Fidelity (``fidelity``), what the peers do not offer: the creep up or down a mu = 0.5 incline
with tan(theta) = 0.4 (static friction must hold the box exactly) and the drift (sideways)
and sink (downwards) of a resting stack of 10 boxes. ``--quick`` runs the stack for 0.5 s
instead of 2 s, because the pure-Python simulator takes seconds for it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from benchmarks.peers import BoxSpec, PlanarScene, PlanarSim
from benchmarks.peers.mujoco_engine import MujocoSim
from benchmarks.peers.pymunk_engine import ITERATIONS, PymunkSim
from benchmarks.workload import FidelityCheck, Measurement, Workload
from contactmech.dynamics import Body, Scene, Shape, StaticGeometry, simulate

__all__ = [
    "AGREE_TOL",
    "ContactmechSim",
    "circle_pile",
    "fidelity",
    "incline_scene",
    "stack_scene",
    "steps_per_second",
    "workloads",
]

#: Two engines agree on a resting stack when every box is within this distance (m, 5 % of a
#: box) of where the other engine put it: both say the stack stands.
AGREE_TOL = 0.01
BOX = 0.2
MU = 0.5
H = 0.001
TAN_THETA = 0.4


def stack_scene(n: int) -> PlanarScene:
    """``n`` 0.2 m boxes of 1 kg stacked exactly on each other on the floor ``y <= 0``."""
    return PlanarScene(
        tuple(BoxSpec(BOX, BOX, 1.0, 0.0, BOX / 2 + BOX * i) for i in range(n)), MU, 0.0, H
    )


def incline_scene(tan_theta: float = TAN_THETA) -> PlanarScene:
    """A 0.2 x 0.1 m box of 1 kg resting on a mu = 0.5 incline rising at atan(tan_theta)."""
    theta = math.atan(tan_theta)
    centre = 0.05 * np.array([-math.sin(theta), math.cos(theta)])
    return PlanarScene((BoxSpec(0.2, 0.1, 1.0, centre[0], centre[1], theta),), MU, theta, H)


class ContactmechSim:
    """A scene through the public API; ``run(steps)`` is one ``simulate`` call from the
    current state (so a timed ``run`` includes building the scene and the trajectory)."""

    def __init__(self, scene: PlanarScene | Scene) -> None:
        if isinstance(scene, PlanarScene):
            scene = _planar_to_scene(scene)
        self.bodies, self.static = scene.bodies, scene.static
        self.timestep, self.gravity = scene.timestep, scene.gravity
        self.pose = np.array([b.pose for b in scene.bodies])
        self.twist = np.array([b.twist for b in scene.bodies])

    def run(self, steps: int) -> None:
        # Trajectories keep every state: chunks bound the memory of long fast runs (48 MB).
        chunk = max(1000, 1_000_000 // len(self.bodies))
        while steps > 0:
            self._simulate(min(steps, chunk))
            steps -= chunk

    def _simulate(self, steps: int) -> None:
        bodies = tuple(
            replace(b, position=p[:2], angle=p[2], velocity=v[:2], angular_velocity=v[2])
            for b, p, v in zip(self.bodies, self.pose, self.twist)
        )
        scene = Scene(bodies, self.static, timestep=self.timestep, gravity=self.gravity)
        traj = simulate(scene, duration=steps * self.timestep)
        if traj.lcp_failures:
            raise RuntimeError(f"{traj.lcp_failures} LCP failures: {traj.messages[:1]}")
        self.pose, self.twist = traj.poses[-1].copy(), traj.twists[-1].copy()

    def poses(self) -> np.ndarray:
        return self.pose


def _planar_to_scene(scene: PlanarScene) -> Scene:
    bodies = tuple(
        Body(f"b{i}", Shape.box(b.width, b.height), b.mass, [b.x, b.y], b.angle, mu=scene.mu)
        for i, b in enumerate(scene.boxes)
    )
    ground = StaticGeometry.halfplane([0.0, 0.0], scene.normal, mu=scene.mu)
    return Scene(bodies, (ground,), timestep=scene.timestep, gravity=(0.0, -scene.gravity))


def circle_pile(n_rows: int = 10, per_row: int = 10, r: float = 0.05) -> Scene:
    """``n_rows x per_row`` circles hex-packed in a box (floor and two walls), at rest.

    Even rows touch the left wall, odd rows are shifted by ``r`` and touch the right wall
    (inner width ``(2 per_row + 1) r``); each circle sits in the pocket of the row below.
    """
    width = (2 * per_row + 1) * r
    walls = (
        StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=MU),
        StaticGeometry.halfplane([0.0, 0.0], [1.0, 0.0], mu=MU),
        StaticGeometry.halfplane([width, 0.0], [-1.0, 0.0], mu=MU),
    )
    bodies = tuple(
        Body(
            f"c{row}_{k}",
            Shape.circle(r),
            0.1,
            position=[r * (1 + row % 2) + 2 * r * k, r + math.sqrt(3) * r * row],
            mu=MU,
        )
        for row in range(n_rows)
        for k in range(per_row)
    )
    return Scene(bodies, walls, timestep=H)


def steps_per_second(
    sim: PlanarSim, budget: float, answer_steps: int, first: int = 3
) -> Measurement:
    """Steps per second of ``sim.run``, and the ``(B, 3)`` poses after ``answer_steps``.

    The first ``answer_steps`` steps (from the scene's initial state) give the answer and
    warm up compilation and caches; then runs of ``first``, 10 ``first``, ... steps until one
    takes a tenth of ``budget``; unless that one took half the budget, a last run sized to
    ``budget`` seconds is timed.
    """
    sim.run(answer_steps)
    answer = sim.poses().copy()
    steps = first
    while True:
        t0 = time.perf_counter()
        sim.run(steps)
        elapsed = time.perf_counter() - t0
        if elapsed >= budget / 10 or steps >= 10**6:
            break
        steps *= 10
    if elapsed < budget / 2:
        steps = round(steps * budget / max(elapsed, 1e-9))
        t0 = time.perf_counter()
        sim.run(steps)
        elapsed = time.perf_counter() - t0
    return Measurement(steps / elapsed, answer)


def _agree(a: object, b: object) -> bool:
    return bool(np.abs(np.asarray(a)[:, :2] - np.asarray(b)[:, :2]).max() <= AGREE_TOL)


def _speed(
    engine: Callable[[PlanarScene], PlanarSim], scene: PlanarScene, budget: float, answer: int
) -> Callable[[], Measurement]:
    return lambda: steps_per_second(engine(scene), budget, answer)


def workloads(quick: bool) -> list[Workload]:
    """Steps per second of ``simulate`` against pymunk on resting stacks, and the circle pile."""
    budget = 0.5 if quick else 2.0
    answer = 50 if quick else 200
    rows = []
    for n in (1, 5, 10, 20):
        scene = stack_scene(n)
        rows.append(
            Workload(
                group="simulate",
                name=f"simulate, resting stack of {n} box{'es' if n > 1 else ''}",
                unit="steps/s",
                ours=_speed(ContactmechSim, scene, budget, answer),
                peer_name=f"pymunk ({ITERATIONS} iterations)",
                peer=_speed(PymunkSim, scene, budget, answer),
                higher_is_better=True,
                agree=_agree,
                target=0.25 if n <= 5 else 0.1,
                note=f"resting stacks: the answers agree when every box is within "
                f"{AGREE_TOL:g} m of the peer's after {answer} steps",
            )
        )

    def pile() -> Measurement:
        return steps_per_second(ContactmechSim(circle_pile()), budget, 1, first=1)

    rows.append(
        Workload(
            group="simulate",
            name="simulate, pile of 100 circles in a box",
            unit="steps/s",
            ours=pile,
            higher_is_better=True,
            note="pile of 100 circles: hex-packed at rest, one island of about 280 contacts "
            "(an LCP of about 1,100 unknowns) per step; the target is 10x the pure-Python step",
        )
    )
    return rows


def _creep(engine: Callable[[PlanarScene], PlanarSim], steps: int) -> Callable[[], dict]:
    def measure() -> dict[str, float]:
        scene = incline_scene()
        sim = engine(scene)
        sim.run(steps)
        moved = sim.poses()[0, :2] - scene.initial_poses()[0, :2]
        return {"creep along the incline [m]": abs(float(moved @ scene.tangent))}

    return measure


def _drift(engine: Callable[[PlanarScene], PlanarSim], steps: int) -> Callable[[], dict]:
    def measure() -> dict[str, float]:
        scene = stack_scene(10)
        sim = engine(scene)
        sim.run(steps)
        moved = sim.poses() - scene.initial_poses()
        return {
            "stack drift, max |dx| [m]": float(np.abs(moved[:, 0]).max()),
            "stack sink, max -dy [m]": max(0.0, float(-moved[:, 1].min())),
        }

    return measure


ENGINES: dict[str, Callable[[PlanarScene], PlanarSim]] = {
    "contactmech": ContactmechSim,
    "pymunk": PymunkSim,
    "mujoco": MujocoSim,
}


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Creep on the incline (2 s) and drift and sink of a 10-box stack (2 s; 0.5 s quick)."""
    incline_t, stack_t = 2.0, 0.5 if quick else 2.0
    checks = []
    for name, engine in ENGINES.items():
        checks.append(
            FidelityCheck(
                f"box on a mu = 0.5 incline, tan = {TAN_THETA}, {incline_t:g} s",
                name,
                _creep(engine, round(incline_t / H)),
            )
        )
        checks.append(
            FidelityCheck(
                f"resting stack of 10 boxes, {stack_t:g} s" + (" (quick)" if quick else ""),
                name,
                _drift(engine, round(stack_t / H)),
            )
        )
    return checks
