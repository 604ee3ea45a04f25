"""Other engines run on the same planar scenes as contactmech, for side-by-side benchmarks.

A :class:`PlanarScene` is engine-neutral: boxes (centroid pose, size, mass) resting on a
half-plane through the origin that rises at ``ground_angle`` (outward normal ``(-sin a,
cos a)``), one friction coefficient ``mu`` for every pair, gravity ``(0, -g)`` and a timestep.
Each engine module builds it into a :class:`PlanarSim` (``run(steps)``, ``poses()``) and
raises :class:`~benchmarks.workload.PeerMissing` when its package is not installed:

* :mod:`.pymunk_engine`: pymunk 7 (Chipmunk2D), 10 solver iterations;
* :mod:`.mujoco_engine`: MuJoCo, the boxes as planar mechanisms (slide x, slide z, hinge y).
"""

from __future__ import annotations

import importlib
import importlib.metadata
import math
from dataclasses import dataclass
from types import ModuleType
from typing import Protocol

import numpy as np

from benchmarks.workload import PeerMissing
from contactmech.constants import STANDARD_GRAVITY

__all__ = ["BoxSpec", "PlanarScene", "PlanarSim", "require", "version"]


@dataclass(frozen=True)
class BoxSpec:
    """A ``width x height`` box of ``mass`` with its centroid at ``(x, y)``, turned ``angle``."""

    width: float
    height: float
    mass: float
    x: float
    y: float
    angle: float = 0.0


@dataclass(frozen=True)
class PlanarScene:
    """Boxes on a half-plane; see the module docstring."""

    boxes: tuple[BoxSpec, ...]
    mu: float = 0.5
    ground_angle: float = 0.0
    timestep: float = 0.001
    gravity: float = STANDARD_GRAVITY

    @property
    def tangent(self) -> np.ndarray:
        """Unit vector up the ground line, ``(cos a, sin a)``."""
        return np.array([math.cos(self.ground_angle), math.sin(self.ground_angle)])

    @property
    def normal(self) -> np.ndarray:
        """Outward unit normal of the ground, ``(-sin a, cos a)``."""
        return np.array([-math.sin(self.ground_angle), math.cos(self.ground_angle)])

    def initial_poses(self) -> np.ndarray:
        """``(B, 3)`` poses ``(x, y, theta)`` of the boxes."""
        return np.array([[b.x, b.y, b.angle] for b in self.boxes])


class PlanarSim(Protocol):
    """A built scene: advance it ``steps`` timesteps; read the ``(B, 3)`` poses."""

    def run(self, steps: int) -> None: ...

    def poses(self) -> np.ndarray: ...


def require(module: str, peer: str | None = None) -> ModuleType:
    """Import ``module`` or raise :class:`PeerMissing` naming the peer."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise PeerMissing(f"{peer or module} not installed ({exc})") from None


def version(distribution: str) -> str | None:
    """Installed version of ``distribution``, or ``None``."""
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return None
