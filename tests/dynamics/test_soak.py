"""Short soak test: random piles of boxes, circles and convex polygons dropped
into a box (floor and two walls), 1,500 steps of h = 2 ms each, three piles of 8 bodies.

Checked on every step: no NaN; no LCP failure (none is left unreported either: failures are
counted per step); penetration below 5 mm; energy never above the bound of
test_penetration.py. The long version (10^6 steps) is benchmarks/soak_simulate.py.

Where penetration comes from (deepest here 0.9 mm, seed 1): a body struck from above in a
step is driven into a contact that was beyond its speculative margin (the margin covers the
body's own motion, ``h |v*|``, not the velocity an impulse gives it in the same step), by at
most ``h |dv|`` (2 ms x 1.3 m/s = 2.6 mm here); and the first-order rotation of a corner
spinning at ``omega`` adds ``r (omega h)^2 / 2`` (0.15 mm at 40 rad/s). The position
correction removes either within a few steps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import Scene, simulate

MAX_PENETRATION = 5e-3  # m


def pile(seed: int, n_bodies: int = 8, width: float = 0.8) -> Scene:
    """Random bodies on a 0.2 m grid (no initial overlap) above the floor of a box."""
    rng = np.random.default_rng(seed)
    per_row = int(width / 0.2)
    bodies = []
    for i in range(n_bodies):
        kind = int(rng.integers(3))
        if kind == 0:
            shape = Shape.box(*rng.uniform(0.05, 0.15, size=2))
        elif kind == 1:
            shape = Shape.circle(float(rng.uniform(0.03, 0.08)))
        else:
            k = int(rng.integers(3, 8))
            a = np.linspace(0, 2 * math.pi, k, endpoint=False) + rng.uniform(-0.2, 0.2, size=k)
            shape = Shape.polygon(np.column_stack([np.cos(a), np.sin(a)]) * rng.uniform(0.04, 0.08))
        row, col = divmod(i, per_row)
        bodies.append(
            Body(
                f"b{i}",
                shape,
                float(rng.uniform(0.2, 2.0)),
                position=[-width / 2 + 0.1 + 0.2 * col, 0.15 + 0.2 * row],
                angle=float(rng.uniform(-math.pi, math.pi)),
                velocity=[float(rng.uniform(-0.5, 0.5)), 0.0],
                angular_velocity=float(rng.uniform(-2, 2)),
                mu=float(rng.uniform(0.1, 0.9)),
                restitution=float(rng.choice([0.0, 0.3])),
            )
        )
    walls = (
        StaticGeometry.halfplane([0, 0], [0, 1]),
        StaticGeometry.halfplane([-width / 2, 0], [1, 0]),
        StaticGeometry.halfplane([width / 2, 0], [-1, 0]),
    )
    return Scene(tuple(bodies), walls, timestep=0.002, duration=3.0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_pile_soak(seed: int) -> None:
    scene = pile(seed)
    traj = simulate(scene)
    assert np.isfinite(traj.poses).all() and np.isfinite(traj.twists).all()
    assert traj.lcp_failures == 0 and traj.failed_steps == 0
    assert traj.max_penetration <= MAX_PENETRATION
    masses = np.array([b.mass for b in scene.bodies])
    dv = np.linalg.norm(np.diff(traj.twists[:, :, :2], axis=0), axis=2)
    allowance = scene.timestep * G * (dv * masses).sum(axis=1)
    assert np.all(np.diff(traj.energy) <= traj.correction_energy + allowance + 1e-9)
    assert np.all(traj.correction_energy <= G * masses.sum() * traj.penetration + 1e-12)
    # the pile settles: it ends far below its initial energy
    assert traj.energy[-1] < traj.energy[0]
