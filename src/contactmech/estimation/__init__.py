"""Touch, state estimation and system identification.

* :mod:`~contactmech.estimation.surfaces` and :mod:`~contactmech.estimation.contact_sensing`
  — the contact point from a fingertip's force/torque reading (intrinsic contact sensing);
* :mod:`~contactmech.estimation.formation` — point, line or face contact from the rank of
  the wrenches a contact transmits;
* :mod:`~contactmech.estimation.status` — the one status enum of every estimation result.
"""

from __future__ import annotations

from contactmech.estimation.contact_sensing import (
    ContactEstimate,
    SensingMethod,
    contact_from_wrench,
)
from contactmech.estimation.formation import (
    ContactFormation,
    FormationMethod,
    FormationResult,
    contact_formation,
)
from contactmech.estimation.status import EstimateStatus
from contactmech.estimation.surfaces import Ellipsoid, Plane, Sphere, Surface

__all__ = [
    "ContactEstimate",
    "ContactFormation",
    "Ellipsoid",
    "EstimateStatus",
    "FormationMethod",
    "FormationResult",
    "Plane",
    "SensingMethod",
    "Sphere",
    "Surface",
    "contact_formation",
    "contact_from_wrench",
]
