"""Quasi-static planar pushing (notes §2.3): limit surfaces, motion cones, stable pushing.

Modules, in the order the data flows:

* :mod:`~contactmech.pushing.support` — support regions and their pressure moments;
* :mod:`~contactmech.pushing.limit_surface` — exact and ellipsoidal limit surfaces, the map
  twist → wrench and its inverse (the surface normal);
* :mod:`~contactmech.pushing.motion_cone` — one point pusher: force control, motion cone,
  contact mode and slider twist;
* :mod:`~contactmech.pushing.stable` — two-point and line pushers: composite wrench cone and
  stable pushing (Lynch & Mason 1996);
* :mod:`~contactmech.pushing.trajectory` — a pusher moving a slider over time;
* :mod:`~contactmech.pushing.report` — the domain layer: a :class:`PushSetup` in, every
  answer out as a :class:`PushReport` (:func:`analyze_push`).

Below them, :mod:`~contactmech.pushing.moments` (polar moments of polygons and disks) and
:mod:`~contactmech.pushing.exact_surface` (the exact surface's kernels) each pair a Python
reference with a compiled twin; ``LimitSurface.with_compiled(False)`` runs the references.

>>> from contactmech.pushing import box_support, limit_surface, push_twist
>>> ls = limit_surface(box_support(0.09, 0.09), mu=0.35, normal_force=1.053 * STANDARD_GRAVITY)
>>> push_twist(ls, [-0.045, 0.02], [1.0, 0.0], 0.3, [0.05, 0.0]).mode.value
'sticking'
"""

from __future__ import annotations

from contactmech.constants import STANDARD_GRAVITY  # noqa: F401 (doctest)
from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceDistance,
    LimitSurfaceModel,
    SolveStatus,
    TwistResult,
    ellipsoid_limit_surface,
    limit_surface,
    limit_surface_distance,
    limit_surface_wrench,
    twist_from_wrench,
)
from contactmech.pushing.motion_cone import (
    ContactMode as ContactMode,  # old name of PushMode, kept (motion_cone)
)
from contactmech.pushing.motion_cone import (
    ForcePushResult,
    MotionCone,
    PushMode,
    PushResult,
    force_push,
    motion_cone,
    push_twist,
)
from contactmech.pushing.report import PushReport, PushSetup, analyze_push
from contactmech.pushing.stable import (
    StablePushResult,
    StableSet,
    composite_wrench_cone,
    stable_pushing,
    stable_translation_range,
)
from contactmech.pushing.support import (
    SupportRegion,
    box_support,
    c_disk,
    c_rectangle,
    c_regular_polygon,
    disk_support,
    point_support,
    polygon_support,
)
from contactmech.pushing.trajectory import (
    PusherFrame,
    PushStep,
    PushTrajectory,
    TrajectoryStatus,
    push_step,
    simulate_push,
)

__all__ = [
    "ForcePushResult",
    "LimitSurface",
    "LimitSurfaceDistance",
    "LimitSurfaceModel",
    "MotionCone",
    "PushMode",
    "PushReport",
    "PushResult",
    "PushSetup",
    "PushStep",
    "PushTrajectory",
    "PusherFrame",
    "SolveStatus",
    "StablePushResult",
    "StableSet",
    "SupportRegion",
    "TrajectoryStatus",
    "TwistResult",
    "analyze_push",
    "box_support",
    "c_disk",
    "c_rectangle",
    "c_regular_polygon",
    "composite_wrench_cone",
    "disk_support",
    "ellipsoid_limit_surface",
    "force_push",
    "limit_surface",
    "limit_surface_distance",
    "limit_surface_wrench",
    "motion_cone",
    "point_support",
    "polygon_support",
    "push_step",
    "push_twist",
    "simulate_push",
    "stable_pushing",
    "stable_translation_range",
    "twist_from_wrench",
]
