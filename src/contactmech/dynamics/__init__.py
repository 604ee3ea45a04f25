"""Planar rigid-body contact dynamics with Coulomb friction (notes §2.4).

- :mod:`.point_mass`: the point mass on a surface in closed form (contact modes).
- :mod:`.bodies`: shapes, mass properties, bodies, static geometry, material combination.
- :mod:`.collision`, :mod:`.broadphase`, :mod:`.detection`: contact detection.
- :mod:`.stewart_trinkle`: the velocity-level LCP and the time step (Algorithm 1).
- :mod:`.stabilization`: position post-stabilisation of penetrations (no energy added).
- :mod:`.simulate`: :class:`Scene`, :class:`Trajectory`, :func:`simulate`, energy.
- :mod:`.settings`: :class:`StepSettings` and the choice of LCP solver.
- :mod:`.explain`: one step as data (contacts, modes, impulses).
- :mod:`.nsgs`: nonsmooth Gauss–Seidel for large islands and the per-step residual measure.
- :mod:`.sweep`, :mod:`.sweep_run`: sweeps over a scene and ``simulate_many`` on Dask.
- :mod:`.arm`, :mod:`.robot_contacts`, :mod:`.robot_step`, :mod:`.robot_simulate`: planar
  robot arms in the same step (generalized coordinates, link contacts, controllers).
"""

from __future__ import annotations

from contactmech.dynamics.arm import Link, LinkShape, PlanarArm
from contactmech.dynamics.bodies import Body, Shape, ShapeType, StaticGeometry
from contactmech.dynamics.point_mass import (
    ContactMode,
    PointMassResult,
    PointMassStatus,
    point_mass,
)
from contactmech.dynamics.robot_simulate import RobotTrajectory, simulate_robots
from contactmech.dynamics.robot_step import Robot, RobotStepResult, step_robots
from contactmech.dynamics.settings import LCPSolver
from contactmech.dynamics.simulate import (
    MAX_STEPS,
    OverlapWarning,
    Scene,
    Trajectory,
    energy,
    simulate,
)
from contactmech.dynamics.stewart_trinkle import (
    StepMethod,
    StepResult,
    StepSettings,
    StepStatus,
    step,
)

__all__ = [
    "MAX_STEPS",
    "Body",
    "ContactMode",
    "LCPSolver",
    "Link",
    "LinkShape",
    "OverlapWarning",
    "PlanarArm",
    "PointMassResult",
    "PointMassStatus",
    "Robot",
    "RobotStepResult",
    "RobotTrajectory",
    "Scene",
    "Shape",
    "ShapeType",
    "StaticGeometry",
    "StepMethod",
    "StepResult",
    "StepSettings",
    "StepStatus",
    "Trajectory",
    "energy",
    "point_mass",
    "simulate",
    "simulate_robots",
    "step",
    "step_robots",
]
