"""Short soak test: random piles of boxes, circles and convex polygons dropped
into a box (floor and two walls), 1,500 steps of h = 2 ms each, three piles of 8 bodies.

Checked on every step: no NaN; no LCP failure (none is left unreported either: failures are
counted per step); penetration below 5 mm; energy never above the bound of
test_penetration.py. The long version (10^6 steps) is benchmarks/soak_simulate.py.

And the first two rows (24 bodies) of the shipped bin, examples/scene_bin_200.yaml (boxes and
polygons of mixed sizes, benchmarks/bench_bin.py runs all 200 against pymunk), for 0.25 s: the
second row lands on the first; nothing leaves the bin, penetration stays below 1 mm and every
step's LCP answer is certified within the tolerance.

Where penetration comes from (deepest here 0.9 mm, seed 1): a body struck from above in a
step is driven into a contact that was beyond its speculative margin (the margin covers the
body's own motion, ``h |v*|``, not the velocity an impulse gives it in the same step), by at
most ``h |dv|`` (2 ms x 1.3 m/s = 2.6 mm here); and the first-order rotation of a corner
spinning at ``omega`` adds ``r (omega h)^2 / 2`` (0.15 mm at 40 rad/s). The position
correction removes either within a few steps.
"""

from __future__ import annotations

import math
from importlib import resources

import numpy as np
import pytest

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.files.scene_file import load_scene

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


def test_bin_example_drop_stays_in_the_bin_certified() -> None:
    with resources.as_file(resources.files("contactmech") / "examples" / "scene_bin_200.yaml") as f:
        full = load_scene(f)
    assert len(full.bodies) == 200
    scene = Scene(full.bodies[:24], full.static, duration=0.25, settings=full.settings)
    traj = simulate(scene)
    # free fall until the first touch (the lowest gap is 11 mm: 47 ms): semi-implicit Euler
    # drops a body g h^2 k (k + 1) / 2 after k steps
    k = 30
    drop = G * scene.timestep**2 * k * (k + 1) / 2
    np.testing.assert_allclose(traj.poses[k, :, 1], traj.poses[0, :, 1] - drop, atol=1e-12)
    wall = float(scene.static[2].point[0])
    x, y = traj.poses[..., 0], traj.poses[..., 1]
    assert x.min() > 0.0 and x.max() < wall and y.min() > 0.0  # nothing leaves the bin
    assert traj.max_penetration <= 1e-3
    assert traj.lcp_failures == 0 and traj.steps_over_tolerance == 0
    assert traj.residual <= traj.lcp_tolerance
    assert set(traj.lcp_methods.tolist()) >= {"lemke"}
    # the second row has landed on the first: more contacts than bodies on the floor
    assert traj.contact_counts.max() > 24
