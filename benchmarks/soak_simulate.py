"""Soak test of the simulator, by hand: ``python -m benchmarks.soak_simulate``.

Random piles of boxes, circles and convex polygons are dropped into a box (floor and two
walls) and stepped for a long time (default 10^6 steps of h = 2 ms, about 33 simulated
minutes), in chunks of ``--chunk`` steps so that memory stays bounded (each chunk starts
from the last state of the previous one). Checked on every step:

* no NaN or infinity in any pose or twist;
* every LCP failure counted and reported (the script prints each chunk's count and first
  message; the run ends with status 1 if any step failed);
* penetration (deepest contact at the start of a step) below ``--max-penetration``
  (default 5 mm);
* energy never above its bound: ``E_(k+1) - E_k <= C_k + h |g| sum_i m_i |dv_i| + 1e-9``
  (``C_k`` the potential energy of the step's position correction, the second term the
  integrator's allowance for restitution impulses; tests/dynamics/test_penetration.py).

``--steps 3000`` is the short version that tests/dynamics/test_soak.py runs in the suite.
Figures of a run go in the project notes; this file only measures.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
import warnings

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate

WIDTH = 1.0  # inner width of the container (m)


def random_shape(rng: np.random.Generator) -> Shape:
    """A box (5-15 cm), a circle (r 3-8 cm) or a convex polygon of 3-7 jittered vertices."""
    kind = int(rng.integers(3))
    if kind == 0:
        return Shape.box(*rng.uniform(0.05, 0.15, size=2))
    if kind == 1:
        return Shape.circle(float(rng.uniform(0.03, 0.08)))
    k = int(rng.integers(3, 8))
    angles = np.linspace(0, 2 * math.pi, k, endpoint=False) + rng.uniform(-0.2, 0.2, size=k)
    radius = rng.uniform(0.04, 0.08)
    return Shape.polygon(np.column_stack([np.cos(angles), np.sin(angles)]) * radius)


def container(mu: float = 0.5) -> tuple[StaticGeometry, ...]:
    """Floor at y = 0 and walls at x = +-WIDTH / 2."""
    return (
        StaticGeometry.halfplane([0, 0], [0, 1], mu=mu),
        StaticGeometry.halfplane([-WIDTH / 2, 0], [1, 0], mu=mu),
        StaticGeometry.halfplane([WIDTH / 2, 0], [-1, 0], mu=mu),
    )


def random_pile(seed: int, n_bodies: int, timestep: float) -> Scene:
    """``n_bodies`` random bodies on a grid of 0.2 m cells (no initial overlap), random
    angles, spins, sideways speeds, mu in [0.1, 0.9] and restitution 0 or 0.3."""
    rng = np.random.default_rng(seed)
    per_row = int(WIDTH / 0.2)
    bodies = []
    for i in range(n_bodies):
        row, col = divmod(i, per_row)
        x = -WIDTH / 2 + 0.1 + 0.2 * col + rng.uniform(-0.01, 0.01)
        bodies.append(
            Body(
                f"b{i}",
                random_shape(rng),
                float(rng.uniform(0.2, 2.0)),
                position=[x, 0.15 + 0.2 * row],
                angle=float(rng.uniform(-math.pi, math.pi)),
                velocity=[float(rng.uniform(-0.5, 0.5)), 0.0],
                angular_velocity=float(rng.uniform(-2, 2)),
                mu=float(rng.uniform(0.1, 0.9)),
                restitution=float(rng.choice([0.0, 0.3])),
            )
        )
    return Scene(tuple(bodies), container(), timestep=timestep, duration=0.0)


@dataclasses.dataclass
class SoakReport:
    """What a soak run found (all figures over every step)."""

    steps: int = 0
    lcp_failures: int = 0
    failed_steps: int = 0
    first_failure: str = ""
    max_penetration: float = 0.0
    max_energy_excess: float = -math.inf  # max over steps of dE - bound (must be <= 0)
    finite: bool = True
    seconds: float = 0.0

    def ok(self, max_penetration: float) -> bool:
        return (
            self.finite
            and self.lcp_failures == 0
            and self.max_penetration <= max_penetration
            and self.max_energy_excess <= 0.0
        )


def energy_excess(scene: Scene, traj: Trajectory) -> np.ndarray:
    """Per step ``dE - (C_k + h |g| sum_i m_i |dv_i| + 1e-9)`` (<= 0 when within bound)."""
    masses = np.array([b.mass for b in scene.bodies])
    dv = np.linalg.norm(np.diff(traj.twists[:, :, :2], axis=0), axis=2)
    allowance = scene.timestep * STANDARD_GRAVITY * (dv * masses).sum(axis=1)
    return np.diff(traj.energy) - (traj.correction_energy + allowance + 1e-9)


def soak(scene: Scene, steps: int, chunk: int = 10_000, verbose: bool = False) -> SoakReport:
    """Run ``steps`` steps of ``scene`` in chunks and collect a :class:`SoakReport`."""
    report = SoakReport()
    start = time.perf_counter()
    current = scene
    done = 0
    while done < steps:
        n = min(chunk, steps - done)
        with warnings.catch_warnings():
            if done:  # a later chunk may start inside a tiny penetration
                warnings.simplefilter("ignore", OverlapWarning)
            traj = simulate(current, n * current.timestep, max_steps=n)
        report.steps += traj.steps
        report.lcp_failures += traj.lcp_failures
        report.failed_steps += traj.failed_steps
        if traj.lcp_failures and not report.first_failure:
            report.first_failure = traj.failure_messages[0] if traj.failure_messages else ""
        report.max_penetration = max(report.max_penetration, float(traj.penetration.max()))
        excess = energy_excess(current, traj)
        report.max_energy_excess = max(report.max_energy_excess, float(excess.max(initial=-1)))
        report.finite &= bool(np.isfinite(traj.poses).all() and np.isfinite(traj.twists).all())
        done += traj.steps
        if verbose:
            print(
                f"{done:>9} steps  failures {report.lcp_failures}  "
                f"penetration {report.max_penetration:.2e} m  "
                f"energy excess {report.max_energy_excess:.2e} J  "
                f"{time.perf_counter() - start:.0f} s",
                flush=True,
            )
        if not report.finite:
            break
        current = _continue(current, traj)
    report.seconds = time.perf_counter() - start
    return report


def _continue(scene: Scene, traj: Trajectory) -> Scene:
    """The scene started from the last state of ``traj``."""
    bodies = tuple(
        dataclasses.replace(
            body,
            position=traj.poses[-1, i, :2],
            angle=float(traj.poses[-1, i, 2]),
            velocity=traj.twists[-1, i, :2],
            angular_velocity=float(traj.twists[-1, i, 2]),
        )
        for i, body in enumerate(scene.bodies)
    )
    return Scene(bodies, scene.static, duration=0.0, settings=scene.settings)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--bodies", type=int, default=12)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--timestep", type=float, default=0.002)
    parser.add_argument("--chunk", type=int, default=10_000)
    parser.add_argument("--max-penetration", type=float, default=5e-3)
    args = parser.parse_args()
    failed = False
    for seed in args.seeds:
        print(f"seed {seed}: {args.bodies} bodies, {args.steps:,} steps of {args.timestep} s")
        scene = random_pile(seed, args.bodies, args.timestep)
        report = soak(scene, args.steps, args.chunk, verbose=True)
        print(
            f"seed {seed}: {report.steps:,} steps in {report.seconds:.0f} s "
            f"({report.steps / report.seconds:.0f} steps/s), finite: {report.finite}, "
            f"LCP failures: {report.lcp_failures} on {report.failed_steps} steps "
            f"{report.first_failure}, max penetration {report.max_penetration:.3g} m, "
            f"max energy excess over the bound {report.max_energy_excess:.3g} J"
        )
        failed |= not report.ok(args.max_penetration)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
