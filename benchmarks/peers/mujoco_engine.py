"""A :class:`~benchmarks.peers.PlanarScene` in MuJoCo, kept planar.

The plane ``(x, y)`` of the scene is MuJoCo's ``(x, z)``. Each box is a body with three joints
(slide along x, slide along z, hinge about -y, so that the hinge angle is the planar angle),
a box geom ``width x depth x height`` (depth 0.2 m, which does not enter the planar
dynamics) with the body's mass, so its inertia about the hinge is ``m (w^2 + h^2) / 12`` as
in the plane. The half-plane is an infinite plane geom turned about y by the ground angle.
Every geom has sliding friction ``mu`` (MuJoCo takes the larger of the two: exactly ``mu``).
Everything else is MuJoCo's default: soft contacts (``solref = 0.02 1``), pyramidal cones,
the Newton solver, Euler integration, timestep as in the scene.
"""

from __future__ import annotations

import numpy as np

from benchmarks.peers import PlanarScene, require

__all__ = ["DEPTH", "MujocoSim", "mjcf"]

DEPTH = 0.2


def mjcf(scene: PlanarScene) -> str:
    """The MJCF model of ``scene``."""
    a = scene.ground_angle
    friction = f"{_f(scene.mu)} 0.005 0.0001"
    bodies = []
    for i, b in enumerate(scene.boxes):
        bodies.append(
            f'<body name="b{i}" pos="{_f(b.x)} 0 {_f(b.y)}" euler="0 {_f(-b.angle)} 0">'
            '<joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 0 1"/>'
            '<joint type="hinge" axis="0 -1 0"/>'
            f'<geom type="box" size="{_f(b.width / 2)} {_f(DEPTH / 2)} {_f(b.height / 2)}" '
            f'mass="{_f(b.mass)}" friction="{friction}"/></body>'
        )
    return (
        '<mujoco><compiler angle="radian"/>'
        f'<option timestep="{_f(scene.timestep)}" gravity="0 0 {_f(-scene.gravity)}"/>'
        f'<worldbody><geom type="plane" size="0 0 1" euler="0 {_f(-a)} 0" friction="{friction}"/>'
        + "".join(bodies)
        + "</worldbody></mujoco>"
    )


def _f(x: float) -> str:
    return f"{float(x):.17g}"


class MujocoSim:
    """The scene built as an ``MjModel``; ``run(steps)`` calls ``mj_step``."""

    def __init__(self, scene: PlanarScene) -> None:
        self._mj = require("mujoco")
        self.model = self._mj.MjModel.from_xml_string(mjcf(scene))
        self.data = self._mj.MjData(self.model)
        self.start = scene.initial_poses()

    def run(self, steps: int) -> None:
        self._mj.mj_step(self.model, self.data, nstep=steps)

    def poses(self) -> np.ndarray:
        return self.start + np.asarray(self.data.qpos).reshape(-1, 3)
