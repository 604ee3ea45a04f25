"""Step settings and the choice of LCP solver, validated once when a scene is built.

:class:`StepSettings` holds what one Stewart–Trinkle step needs besides the bodies: the
timestep ``h`` (s), gravity (m/s^2), the contact distance (m), the restitution threshold
(m/s), the Baumgarte fraction and the LCP method. The method is either an
:class:`~contactmech.lcp.LCPMethod` (or its name) or a callable ``(M, q) -> LCPResult``, so
that tests and users can plug in their own solver.

Methods are checked against the LCPs the step builds: the Stewart–Trinkle matrix is not
symmetric (its friction rows hold ``diag(mu)`` and ``-E^T`` where the columns hold ``E``), so
``pgs``, which needs a symmetric positive semi-definite (or diagonally dominant) matrix, is
refused here instead of failing on every contact step. ``enumerate`` applies to islands of at
most four contacts (``n = 4 K <= 16``); larger islands fail and are counted.

>>> StepSettings(0.01).lcp_method
<LCPMethod.AUTO: 'auto'>
>>> try:
...     StepSettings(0.01, lcp_method="lemkee")
... except InputError as exc:
...     print(exc)
scene: field 'lcp_method': must be one of auto, lemke, pgs, enumerate (got 'lemkee')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.contact_law import contact_slop
from contactmech.errors import InputError
from contactmech.lcp import LCPMethod, LCPResult, LCPStatus, solve
from contactmech.lcp.enumeration import ENUMERATION_MAX_N
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import (
    finite_float,
    nonnegative_float,
    positive_float,
    positive_int,
    vector,
)

__all__ = [
    "BAUMGARTE",
    "LCP_MAX_ITERATIONS",
    "RESTITUTION_THRESHOLD",
    "LCPSolver",
    "RefusedLCP",
    "SceneSettings",
    "StepSettings",
    "solve_lcp",
]

#: Fraction of a penetration removed per step (dimensionless).
BAUMGARTE = 0.2
#: Approach speed (m/s) above which a contact counts as an impact and restitution applies.
RESTITUTION_THRESHOLD = 0.05

#: Default cap on the NSGS sweeps of one island in one step (``lcp_max_iterations``).
LCP_MAX_ITERATIONS = 2000

#: A user-supplied LCP solver: ``(M (n, n), q (n,)) -> LCPResult``.
LCPSolver = Callable[[np.ndarray, np.ndarray], LCPResult]

_WHERE = "scene"
_WARM_METHODS = (LCPMethod.AUTO, LCPMethod.LEMKE)


@dataclass(frozen=True)
class StepSettings:
    """Parameters of a step: ``timestep`` h (s), ``gravity`` (m/s^2, ``(2,)`` in the plane,
    ``(3,)`` in space), the contact
    distance (m), restitution threshold (m/s), Baumgarte fraction and LCP method;
    ``lcp_tolerance`` the natural-map residual (:func:`.nsgs.natural_residual`, recorded per
    step as ``Trajectory.lcp_residuals``) every island's answer is held to (NSGS sweeps until
    it is met; Lemke's answers also pass their own certificate at ``DEFAULT_TOLERANCES.lcp``)
    and ``lcp_max_iterations`` the NSGS sweep cap per island and step.

    Every field is validated here (an :class:`~contactmech.errors.InputError` names it);
    ``lcp_method`` becomes an :class:`~contactmech.lcp.LCPMethod` unless it is a callable.
    """

    timestep: float
    gravity: tuple[float, ...] = (0.0, -STANDARD_GRAVITY)
    contact_distance: float = DEFAULT_TOLERANCES.contact_distance
    restitution_threshold: float = RESTITUTION_THRESHOLD
    baumgarte: float = BAUMGARTE
    lcp_method: LCPMethod | str | LCPSolver = LCPMethod.AUTO
    lcp_tolerance: float = DEFAULT_TOLERANCES.island_residual
    lcp_max_iterations: int = LCP_MAX_ITERATIONS

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "timestep", positive_float(self.timestep, "timestep", _WHERE))
        dim = 3 if np.ndim(self.gravity) == 1 and np.shape(self.gravity)[0] == 3 else 2
        g = vector(self.gravity, "gravity", dim, _WHERE)
        set_(self, "gravity", tuple(float(x) for x in g))
        for key in ("contact_distance", "restitution_threshold"):
            set_(self, key, nonnegative_float(getattr(self, key), key, _WHERE))
        set_(self, "baumgarte", finite_float(self.baumgarte, "baumgarte", _WHERE, low=0, high=1))
        set_(self, "lcp_method", _lcp_method(self.lcp_method))
        tol = finite_float(self.lcp_tolerance, "lcp_tolerance", _WHERE, low=0, high=1)
        if not tol > 0.0:
            raise InputError("lcp_tolerance", self.lcp_tolerance, "must be > 0", _WHERE)
        set_(self, "lcp_tolerance", tol)
        set_(
            self,
            "lcp_max_iterations",
            positive_int(self.lcp_max_iterations, "lcp_max_iterations", _WHERE),
        )

    @property
    def contact_slop(self) -> float:
        """The gap (m) within which a contact counts as touching:
        :func:`.contact_law.contact_slop` of ``contact_distance`` (1 nm at the default)."""
        return contact_slop(self.contact_distance)


def _lcp_method(method: Any) -> LCPMethod | LCPSolver:
    if callable(method) and not isinstance(method, LCPMethod):
        return method
    try:
        kind = method if isinstance(method, LCPMethod) else LCPMethod(method)
    except ValueError:
        names = ", ".join(m.value for m in LCPMethod)
        raise InputError("lcp_method", method, f"must be one of {names}", _WHERE) from None
    if kind is LCPMethod.PGS:
        raise InputError(
            "lcp_method",
            method,
            "cannot solve the Stewart-Trinkle LCP (pgs needs a symmetric matrix; this one is "
            "not symmetric): use auto or lemke",
            _WHERE,
        )
    return kind


@dataclass(frozen=True)
class RefusedLCP:
    """An LCP the chosen method cannot take (enumeration beyond its size), as a failure
    with the fields of :class:`~contactmech.lcp.LCPResult` that the step reads."""

    message: str
    z: np.ndarray
    success: bool = False
    status: LCPStatus = LCPStatus.UNSUITABLE
    iterations: int = 0


def solve_lcp(
    settings: StepSettings, M: np.ndarray, q: np.ndarray, basis: np.ndarray | None = None
) -> LCPResult | RefusedLCP:
    """Solve ``LCP(M, q)`` with the settings' method (an enum or a callable).

    ``basis (n,)`` (bool) is a warm start for ``auto`` and ``lemke`` (the final basis of the
    same island's LCP in the previous step; a wrong guess costs one failed check and then
    Lemke pivots from scratch); other methods ignore it. ``enumerate`` on more than
    ``ENUMERATION_MAX_N`` unknowns is a counted failure (the step goes on), not an error
    that would end the run.
    """
    method = settings.lcp_method
    n = len(q)
    if method is LCPMethod.ENUMERATE and n > ENUMERATION_MAX_N:
        reason = f"enumerate takes at most {ENUMERATION_MAX_N} unknowns, this LCP has {n}"
        return RefusedLCP(reason, np.zeros(n))
    if isinstance(method, LCPMethod):
        warm = basis is not None and len(basis) == n and method in _WARM_METHODS
        return solve(M, q, method=method, basis=basis if warm else None)
    if callable(method):
        return method(M, q)
    raise AssertionError(f"unvalidated LCP method {method!r}")


class SceneSettings:
    """The step settings of a scene read as its attributes (``scene.timestep``, ...): the
    base of the planar :class:`~.simulate.Scene` and the spatial
    :class:`~.spatial_simulate.SpatialScene`, which hold ``settings`` and ``bodies``."""

    settings: StepSettings
    bodies: tuple[Any, ...]

    @property
    def timestep(self) -> float:
        """``h`` (s)."""
        return self.settings.timestep

    @property
    def gravity(self) -> tuple[float, ...]:
        """Gravity (m/s^2): ``(2,)`` in the plane, ``(3,)`` in space."""
        return self.settings.gravity

    @property
    def restitution_threshold(self) -> float:
        """Approach speed (m/s) above which restitution applies."""
        return self.settings.restitution_threshold

    @property
    def contact_distance(self) -> float:
        """Signed distance (m) below which two surfaces are in contact."""
        return self.settings.contact_distance

    @property
    def lcp_method(self) -> LCPMethod | str | LCPSolver:
        """The LCP method (an :class:`~contactmech.lcp.LCPMethod` or a callable)."""
        return self.settings.lcp_method

    @property
    def baumgarte(self) -> float:
        """Fraction of a penetration removed per step."""
        return self.settings.baumgarte

    @property
    def names(self) -> tuple[str, ...]:
        """The body names, in order."""
        return tuple(b.name for b in self.bodies)
