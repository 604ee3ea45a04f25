"""Contact formation from the rank of the wrenches a contact transmits.

Sampled over many loads, the wrenches ``w = (f, τ)`` a contact transmits span a subspace whose
dimension, together with that of their force parts, names the formation (Mason, *Mechanics of
Robotic Manipulation*, §5; the contact-formation classes of Xiao & Ji 2001). With ``n`` the
normal, contact points ``p₀ + s d`` along a line or ``p₀ + u`` over a face:

==========================  ===========  ===========
formation                   force rank   wrench rank
==========================  ===========  ===========
point, frictionless          1            1   ``(n, p₀ × n)``
line, frictionless           1            2   ``+ (0, d × n)``
face, frictionless           1            3   ``+ (0, u × n)`` over the face's 2 directions
point with friction          3            3   ``(f, p₀ × f)``
soft point with friction     3            4   ``+ (0, n)`` (torsion)
line with friction           3            5   ``+ (0, d × f)``
face with friction           3            6
==========================  ===========  ===========

Ranks come from the singular values of the stacked samples ``(N, 6)``, torques divided by a
length ``ℓ`` (given, or ``√(Σ|τ|² / Σ|f|²)``) so the test does not depend on the unit of
length: a singular value counts when ``σ > tolerance · σ_max``. ``margin`` is how far the
closest singular value is from that threshold (as a factor, ``≥ 1``; large is clear-cut).

>>> rng = np.random.default_rng(0)
>>> f = rng.normal(size=(20, 3))
>>> p = np.column_stack([rng.uniform(-1, 1, 20), np.zeros(20), np.zeros(20)])  # along x
>>> res = contact_formation(np.hstack([f, np.cross(p, f)]))
>>> res.kind.value, res.rank, res.force_rank
('line', 5, 3)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, finite_float

__all__ = ["ContactFormation", "FormationMethod", "FormationResult", "contact_formation"]


class ContactFormation(enum.Enum):
    """A contact formation (module table)."""

    POINT_FRICTIONLESS = "point_frictionless"
    LINE_FRICTIONLESS = "line_frictionless"
    FACE_FRICTIONLESS = "face_frictionless"
    POINT = "point"
    SOFT_POINT = "soft_point"
    LINE = "line"
    FACE = "face"
    UNKNOWN = "unknown"


class FormationMethod(TextEnum):
    """How the formation was decided: singular values of the sampled wrenches."""

    SVD_RANK = "svd_rank"


_TABLE = {
    (1, 1): ContactFormation.POINT_FRICTIONLESS,
    (1, 2): ContactFormation.LINE_FRICTIONLESS,
    (1, 3): ContactFormation.FACE_FRICTIONLESS,
    (3, 3): ContactFormation.POINT,
    (3, 4): ContactFormation.SOFT_POINT,
    (3, 5): ContactFormation.LINE,
    (3, 6): ContactFormation.FACE,
}


@dataclass(frozen=True, kw_only=True)
class FormationResult(SolverResult):
    """The formation, its ranks, the singular values ``(6,)`` (of the scaled samples,
    divided by the largest) and the factor ``margin`` by which the decision cleared the
    threshold; ``residual`` is ``1 / margin``; ``tolerance`` the relative threshold."""

    kind: ContactFormation
    rank: int
    force_rank: int
    singular_values: np.ndarray
    force_singular_values: np.ndarray
    margin: float
    length: float
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: FormationMethod


def _rank(values: np.ndarray, tolerance: float) -> tuple[int, float]:
    """Rank of relative singular values and the factor by which the nearest clears ``tol``."""
    rank = int(np.sum(values > tolerance))
    ratios = [values[rank - 1] / tolerance] if rank else []
    if rank < values.size:
        ratios.append(tolerance / max(float(values[rank]), 1e-300))
    return rank, float(min(ratios))


def contact_formation(
    wrenches: Any, *, tolerance: float = 0.01, length: float | None = None
) -> FormationResult:
    """Point / line / face contact, with or without friction, from sampled wrenches.

    ``wrenches`` ``(N, 6)``: ``(f, τ)`` per row, all about one reference point in one frame
    (at least 6 samples); ``tolerance`` the relative singular-value threshold (above the
    noise of the samples, below the smallest true singular value); ``length`` the moment
    arm (m) dividing the torques (default: the samples' RMS ``|τ| / |f|``). A rank pair
    outside the table is ``UNKNOWN`` with status ``INCONSISTENT``.
    """
    w = finite_array(wrenches, "wrenches", shape=(None, 6))
    tolerance = finite_float(tolerance, "tolerance", low=0.0, high=1.0, strict=True)
    if w.shape[0] < 6:
        return _degenerate(w, tolerance, f"{w.shape[0]} samples: need at least 6")
    f_sq, t_sq = float(np.sum(w[:, :3] ** 2)), float(np.sum(w[:, 3:] ** 2))
    if not f_sq > 0:
        return _degenerate(w, tolerance, "no force in the samples")
    ell = float(length) if length is not None else (np.sqrt(t_sq / f_sq) or 1.0)
    scaled = np.hstack([w[:, :3], w[:, 3:] / ell])
    s = np.linalg.svd(scaled, compute_uv=False)
    s = s / s[0]
    sf = np.linalg.svd(w[:, :3], compute_uv=False)
    sf = sf / sf[0]
    rank, m1 = _rank(s, tolerance)
    force_rank, m2 = _rank(sf, tolerance)
    margin = min(m1, m2)
    kind = _TABLE.get((force_rank, rank), ContactFormation.UNKNOWN)
    if kind is ContactFormation.UNKNOWN:
        status = EstimateStatus.INCONSISTENT
        message = f"no formation has force rank {force_rank} and wrench rank {rank}"
    else:
        status = EstimateStatus.SOLVED
        message = f"{kind.value}: ranks ({force_rank}, {rank}), margin x{margin:.3g}"
    return FormationResult(
        kind=kind,
        rank=rank,
        force_rank=force_rank,
        singular_values=s,
        force_singular_values=sf,
        margin=margin,
        length=ell,
        status=status,
        message=message,
        iterations=0,
        residual=1.0 / margin,
        tolerance=tolerance,
        method=FormationMethod.SVD_RANK,
    )


def _degenerate(w: np.ndarray, tolerance: float, message: str) -> FormationResult:
    return FormationResult(
        kind=ContactFormation.UNKNOWN,
        rank=0,
        force_rank=0,
        singular_values=np.zeros(6),
        force_singular_values=np.zeros(3),
        margin=0.0,
        length=float("nan"),
        status=EstimateStatus.DEGENERATE,
        message=message,
        iterations=0,
        residual=float("nan"),
        tolerance=tolerance,
        method=FormationMethod.SVD_RANK,
    )
