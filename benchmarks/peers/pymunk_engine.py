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

:class:`PymunkSim` builds an engine-neutral :class:`~benchmarks.peers.PlanarScene` (boxes on
a half-plane); :class:`PymunkSceneSim` builds a contactmech ``Scene`` of circles, boxes and
convex polygons with static half-planes and polygons (the bin of ``bench_bin``), each shape
with ``sqrt(mu)`` of its own ``mu`` (so a pair sees ``sqrt(mu_a mu_b)``, contactmech's rule)
and each half-plane a slab as above.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from benchmarks.peers import PlanarScene, require

__all__ = ["ITERATIONS", "PymunkRun", "PymunkSceneSim", "PymunkSim", "slab"]

ITERATIONS = 10


def slab(point: np.ndarray, normal: np.ndarray) -> list[tuple[float, float]]:
    """The half-plane ``(x - point) . normal <= 0`` as a static slab: 100 m along its line,
    1 m thick below it (counter-clockwise vertices)."""
    n = np.asarray(normal, dtype=float)
    t = np.array([n[1], -n[0]])
    p = np.asarray(point, dtype=float)
    corners = (p - 50 * t - n, p + 50 * t - n, p + 50 * t, p - 50 * t)
    return [(float(v[0]), float(v[1])) for v in corners]


def _space(gravity: Any) -> Any:
    pymunk = require("pymunk")
    space = pymunk.Space()
    space.gravity = (float(gravity[0]), float(gravity[1]))
    space.iterations = ITERATIONS
    return space


class PymunkRun:
    """What every pymunk peer shares: ``space`` stepped at ``timestep``, and ``bodies``
    whose poses ``(B, 3)`` are read back as ``(x, y, theta)``."""

    space: Any
    timestep: float
    bodies: list[Any]

    def run(self, steps: int) -> None:
        step, h = self.space.step, self.timestep
        for _ in range(steps):
            step(h)

    def poses(self) -> np.ndarray:
        return np.array([[b.position.x, b.position.y, b.angle] for b in self.bodies])


class PymunkSim(PymunkRun):
    """The scene built in a ``pymunk.Space``; ``run(steps)`` calls ``space.step(h)``."""

    def __init__(self, scene: PlanarScene) -> None:
        pymunk = require("pymunk")
        self.timestep = scene.timestep
        space = _space((0.0, -scene.gravity))
        friction = math.sqrt(scene.mu)
        ground = pymunk.Poly(space.static_body, slab(np.zeros(2), scene.normal))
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


class PymunkSceneSim(PymunkRun):
    """A contactmech planar ``Scene`` (free bodies of any shape, static half-planes and
    polygons; no kinematic bodies, robots or applied loads) in a ``pymunk.Space``; body
    ``i`` is ``bodies[i]``, centred on its centroid as in contactmech."""

    def __init__(self, scene: Any) -> None:
        pymunk = require("pymunk")
        self.timestep = scene.timestep
        space = _space(scene.gravity)
        for geometry in scene.static:
            if geometry.shape is None:  # a half-plane
                shape = pymunk.Poly(space.static_body, slab(geometry.point, geometry.normal))
            else:
                world = geometry.shape.vertices + geometry.point
                shape = pymunk.Poly(space.static_body, [tuple(map(float, v)) for v in world])
            shape.friction = math.sqrt(geometry.mu)
            space.add(shape)
        self.bodies: list[Any] = []
        for b in scene.bodies:
            body = pymunk.Body(b.mass, b.inertia)
            body.position = (float(b.position[0]), float(b.position[1]))
            body.angle = float(b.angle)
            body.velocity = (float(b.velocity[0]), float(b.velocity[1]))
            body.angular_velocity = float(b.angular_velocity)
            if len(b.shape.vertices):
                shape = pymunk.Poly(body, [tuple(map(float, v)) for v in b.shape.vertices])
            else:
                shape = pymunk.Circle(body, b.shape.radius)
            shape.friction = math.sqrt(b.mu)
            space.add(body, shape)
            self.bodies.append(body)
        self.space = space
