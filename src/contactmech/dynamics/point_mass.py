"""A point mass on a horizontal surface with Coulomb friction, in closed form (notes §2.4.1).

The surface is the line ``y = 0`` with normal ``+y``; gravity ``-g y``. For an external force
``f_e = (f_x, f_y)`` and velocity ``v = (v_x, v_y)`` (with the errata's corrections):

* normal force while in contact ``f_n = m g - f_y``;
* **separating** if ``v_y > 0`` or ``f_n <= 0``: no reaction, ``a = (f_x / m, f_y / m - g)``;
* **sliding** if ``v_x != 0``: ``f_t = -mu f_n sign(v_x)``, ``a = ((f_x + f_t) / m, 0)``;
* at rest (``v_x = 0``): **sticking** if ``|f_x| <= mu f_n`` (``f_t = -f_x``, ``a = 0``), else
  sliding starts with ``f_t = -mu f_n sign(f_x)``.

>>> r = point_mass([3.0, 0.0], mass=1.0, mu=0.5, velocity=[0.0, 0.0], gravity=10.0)
>>> r.mode, r.acceleration.tolist(), r.friction_force, r.normal_force
(<ContactMode.STICKING: 'sticking'>, [0.0, 0.0], -3.0, 10.0)
>>> point_mass([6.0, 0.0], mass=1.0, mu=0.5, velocity=[0.0, 0.0], gravity=10.0).acceleration
array([1., 0.])
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.result import NOT_APPLICABLE, ClosedForm, SolverResult, Status

__all__ = ["REST_SPEED", "ContactMode", "PointMassResult", "PointMassStatus", "point_mass"]

#: A tangential speed at or below this (m/s) counts as "at rest" for the point mass.
REST_SPEED = 1e-12


class ContactMode(enum.Enum):
    """The contact modes of the notes: no contact, sticking, sliding."""

    SEPARATING = "separating"
    STICKING = "sticking"
    SLIDING = "sliding"


class PointMassStatus(Status):
    """How :func:`point_mass` ended: its case analysis always gives an answer."""

    SOLVED = "solved"


@dataclass(frozen=True, kw_only=True)
class PointMassResult(SolverResult):
    """Mode, acceleration ``(a_x, a_y)`` (m/s^2), friction ``f_t`` and normal ``f_n`` (N).

    The core of :mod:`contactmech.result` of a closed form: ``status`` is always
    ``SOLVED``, ``message`` names the mode, ``iterations`` is 0, ``residual`` and
    ``tolerance`` are NaN (nothing iterative to re-check), ``method`` is ``closed_form``.
    """

    mode: ContactMode
    acceleration: np.ndarray
    friction_force: float
    normal_force: float

    @property
    def status(self) -> PointMassStatus:
        """Always :attr:`PointMassStatus.SOLVED`."""
        return PointMassStatus.SOLVED

    @property
    def message(self) -> str:
        """The contact mode, in words."""
        return f"closed form: {self.mode.value}"

    @property
    def iterations(self) -> int:
        """0: a closed form."""
        return 0

    @property
    def residual(self) -> float:
        """NaN: a closed form has no re-check."""
        return NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """NaN: no threshold decides the answer (``REST_SPEED`` only tells rest from motion)."""
        return NOT_APPLICABLE

    @property
    def method(self) -> ClosedForm:
        """:attr:`ClosedForm.CLOSED_FORM`."""
        return ClosedForm.CLOSED_FORM


def point_mass(
    force: Any, mass: float, mu: float, velocity: Any, gravity: float = 9.81
) -> PointMassResult:
    """Contact mode and acceleration of a point mass on the ground (see module docstring).

    ``force``: external ``(f_x, f_y)``; ``velocity``: ``(v_x, v_y)`` or just ``v_x``.
    A downward ``v_y < 0`` is an impact, which has no acceleration-level answer: an error.
    """
    f = _finite_array(force, "force", (2,))
    v = _finite_array(velocity, "velocity", ((), (2,)))
    vx, vy = (float(v), 0.0) if v.shape == () else (float(v[0]), float(v[1]))
    m = _scalar(mass, "mass")
    if not m > 0:
        raise InputError("mass", mass, "must be > 0")
    mu_ = _scalar(mu, "mu")
    if mu_ < 0:
        raise InputError("mu", mu, "must be >= 0")
    g = _scalar(gravity, "gravity")
    if vy < 0:
        raise InputError("velocity", velocity, "v_y < 0 is an impact, not a contact mode")
    fx, fy = float(f[0]), float(f[1])
    fn = m * g - fy
    if vy > 0 or fn <= 0:
        return PointMassResult(
            mode=ContactMode.SEPARATING,
            acceleration=np.array([fx / m, fy / m - g]),
            friction_force=0.0,
            normal_force=0.0,
        )
    if abs(vx) > REST_SPEED:
        ft = -mu_ * fn * math.copysign(1.0, vx)
    elif abs(fx) <= mu_ * fn:
        return PointMassResult(
            mode=ContactMode.STICKING,
            acceleration=np.zeros(2),
            friction_force=-fx + 0.0,
            normal_force=fn,
        )
    else:
        ft = -mu_ * fn * math.copysign(1.0, fx)
    return PointMassResult(
        mode=ContactMode.SLIDING,
        acceleration=np.array([(fx + ft) / m, 0.0]),
        friction_force=ft,
        normal_force=fn,
    )


def _scalar(value: Any, name: str) -> float:
    arr = _finite_array(value, name, ((),))
    return float(arr)


def _finite_array(value: Any, name: str, shapes: Any) -> np.ndarray:
    allowed = shapes if isinstance(shapes[0], tuple) else (shapes,)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(name, value, "must be numeric") from None
    if arr.shape not in allowed:
        raise InputError(name, value, f"must have shape {' or '.join(map(str, allowed))}")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, value, "must be finite")
    return arr
