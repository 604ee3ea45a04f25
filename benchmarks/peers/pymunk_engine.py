"""A :class:`~benchmarks.peers.PlanarScene` in pymunk 7 (Chipmunk2D's iterative impulse solver).

Settings, chosen to match contactmech's scene rather than pymunk's pixel-scale defaults:

* ``space.iterations = 10`` (pymunk's default);
* friction: Chipmunk multiplies the two shapes' coefficients, so every shape gets
  ``sqrt(mu)`` and every pair sees exactly ``mu``; elasticity 0;
* everything else pymunk's default. The default ``collision_slop`` (0.1, meant for pixels)
  does not change these scenes: their overlaps stay below 1e-4 m, and 1e-4 or 1e-3 give the
  same trajectories;
* the half-plane is a static slab 100 m long and 1 m thick, below the ground line;
* no sleeping (pymunk's default), so every step does the full work.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from benchmarks.peers import PlanarScene, require

__all__ = ["ITERATIONS", "PymunkSim"]

ITERATIONS = 10


class PymunkSim:
    """The scene built in a ``pymunk.Space``; ``run(steps)`` calls ``space.step(h)``."""

    def __init__(self, scene: PlanarScene) -> None:
        pymunk = require("pymunk")
        self.timestep = scene.timestep
        space = pymunk.Space()
        space.gravity = (0.0, -scene.gravity)
        space.iterations = ITERATIONS
        friction = math.sqrt(scene.mu)
        t, n = scene.tangent, scene.normal
        slab = [50 * t - n, 50 * t, -50 * t, -50 * t - n]
        ground = pymunk.Poly(space.static_body, [tuple(map(float, p)) for p in slab])
        ground.friction = friction
        space.add(ground)
        self.bodies: list[Any] = []
        for box in scene.boxes:
            size = (box.width, box.height)
            body = pymunk.Body(box.mass, pymunk.moment_for_box(box.mass, size))
            body.position = (box.x, box.y)
            body.angle = box.angle
            shape = pymunk.Poly.create_box(body, size, radius=0.0)
            shape.friction = friction
            space.add(body, shape)
            self.bodies.append(body)
        self.space = space

    def run(self, steps: int) -> None:
        step, h = self.space.step, self.timestep
        for _ in range(steps):
            step(h)

    def poses(self) -> np.ndarray:
        return np.array([[b.position.x, b.position.y, b.angle] for b in self.bodies])
