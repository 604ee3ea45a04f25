"""Touch, state estimation and system identification.

* :mod:`~contactmech.estimation.surfaces` and :mod:`~contactmech.estimation.contact_sensing`
  — the contact point from a fingertip's force/torque reading (intrinsic contact sensing);
* :mod:`~contactmech.estimation.formation` — point, line or face contact from the rank of
  the wrenches a contact transmits;
* :mod:`~contactmech.estimation.filtering` (the filter protocol, :func:`run_filter`),
  :mod:`~contactmech.estimation.kalman`, :mod:`~contactmech.estimation.unscented`,
  :mod:`~contactmech.estimation.particle` — Bayes filters as small composable objects;
  :mod:`~contactmech.estimation.consistency` — NEES and its χ² bounds;
  :mod:`~contactmech.estimation.push_tracker` — a pushed slider tracked from vision and the
  pusher's force/torque sensor on the pusher-slider model;
  :mod:`~contactmech.estimation.touch` — an object's pose from touches alone, a particle
  filter on the contact manifold;
* :mod:`~contactmech.estimation.friction_id` — Coulomb ``μ`` with its standard error from
  sliding and pusher logs; :mod:`~contactmech.estimation.limit_surface_id` — convex
  quadratic and quartic limit surfaces from pushes, through
  :mod:`~contactmech.estimation.conic` (least squares under LMIs, Clarabel);
  :mod:`~contactmech.estimation.inertia_id` — an arm's link parameters, least squares and
  physically consistent;
* :mod:`~contactmech.estimation.articulation` — rigid, prismatic, revolute or free joints
  from pose trajectories;
* :mod:`~contactmech.estimation.status` — the one status enum of every estimation result.
"""

from __future__ import annotations

from contactmech.estimation.articulation import (
    ArticulationMethod,
    ArticulationResult,
    JointKind,
    infer_articulation,
)
from contactmech.estimation.consistency import chi2_bounds, nees
from contactmech.estimation.contact_sensing import (
    ContactEstimate,
    SensingMethod,
    contact_from_wrench,
)
from contactmech.estimation.filtering import Filter, FilterMethod, FilterRun, Gaussian, run_filter
from contactmech.estimation.formation import (
    ContactFormation,
    FormationMethod,
    FormationResult,
    contact_formation,
)
from contactmech.estimation.friction_id import (
    FrictionEstimate,
    FrictionMethod,
    identify_friction,
)
from contactmech.estimation.inertia_id import (
    InertiaEstimate,
    InertiaMethod,
    identify_inertia,
)
from contactmech.estimation.kalman import ExtendedKalmanFilter, KalmanFilter, gaussian_update
from contactmech.estimation.limit_surface_id import (
    IdentifiedLimitSurface,
    LimitSurfaceFit,
    identify_limit_surface,
)
from contactmech.estimation.particle import (
    ParticleBelief,
    ParticleFilter,
    effective_sample_size,
    systematic_resample,
)
from contactmech.estimation.push_tracker import (
    PushTrack,
    SensedPush,
    TrackerMethod,
    pusher_force,
    sensed_push,
    track_push,
)
from contactmech.estimation.status import EstimateStatus
from contactmech.estimation.surfaces import Ellipsoid, Plane, Sphere, Surface
from contactmech.estimation.touch import (
    Touch,
    TouchLocalization,
    TouchMethod,
    localize_by_touch,
    polygon_sdf,
    probe_contact,
)
from contactmech.estimation.unscented import (
    UnscentedKalmanFilter,
    sigma_points,
    unscented_transform,
)

__all__ = [
    "ArticulationMethod",
    "ArticulationResult",
    "ContactEstimate",
    "ContactFormation",
    "Ellipsoid",
    "EstimateStatus",
    "ExtendedKalmanFilter",
    "Filter",
    "FilterMethod",
    "FilterRun",
    "FormationMethod",
    "FormationResult",
    "FrictionEstimate",
    "FrictionMethod",
    "Gaussian",
    "IdentifiedLimitSurface",
    "InertiaEstimate",
    "InertiaMethod",
    "JointKind",
    "KalmanFilter",
    "LimitSurfaceFit",
    "ParticleBelief",
    "ParticleFilter",
    "Plane",
    "PushTrack",
    "SensedPush",
    "SensingMethod",
    "Sphere",
    "Surface",
    "Touch",
    "TouchLocalization",
    "TouchMethod",
    "TrackerMethod",
    "UnscentedKalmanFilter",
    "chi2_bounds",
    "contact_formation",
    "contact_from_wrench",
    "effective_sample_size",
    "gaussian_update",
    "identify_friction",
    "identify_inertia",
    "identify_limit_surface",
    "infer_articulation",
    "localize_by_touch",
    "nees",
    "polygon_sdf",
    "probe_contact",
    "pusher_force",
    "run_filter",
    "sensed_push",
    "sigma_points",
    "systematic_resample",
    "track_push",
    "unscented_transform",
]
