"""Planar rigid-body contact dynamics with Coulomb friction (notes §2.4).

- :mod:`.point_mass`: the point mass on a surface in closed form (contact modes).
- :mod:`.bodies`: shapes, mass properties, bodies, static geometry, material combination.
- :mod:`.collision`, :mod:`.broadphase`, :mod:`.detection`: contact detection.
- :mod:`.stewart_trinkle`: the velocity-level LCP and the time step (Algorithm 1).
- :mod:`.stabilization`: position post-stabilisation of penetrations (no energy added).
- :mod:`.simulate`: :class:`Scene`, :class:`Trajectory`, :func:`simulate`, energy.
- :mod:`.settings`: :class:`StepSettings` and the choice of LCP solver.
- :mod:`.explain`: one step as data (contacts, modes, impulses).
"""

from __future__ import annotations

from contactmech.dynamics.bodies import Body, Shape, ShapeType, StaticGeometry
from contactmech.dynamics.point_mass import ContactMode, PointMassResult, point_mass
from contactmech.dynamics.settings import LCPSolver
from contactmech.dynamics.simulate import (
    MAX_STEPS,
    OverlapWarning,
    Scene,
    Trajectory,
    energy,
    simulate,
)
from contactmech.dynamics.stewart_trinkle import StepResult, StepSettings, step

__all__ = [
    "MAX_STEPS",
    "Body",
    "ContactMode",
    "LCPSolver",
    "OverlapWarning",
    "PointMassResult",
    "Scene",
    "Shape",
    "ShapeType",
    "StaticGeometry",
    "StepResult",
    "StepSettings",
    "Trajectory",
    "energy",
    "point_mass",
    "simulate",
    "step",
]
