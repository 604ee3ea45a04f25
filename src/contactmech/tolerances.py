"""The one tolerance object of contactmech.

All numerical thresholds live here, with their meaning and the scale they are relative to.
Every result that depends on a threshold says which :class:`Tolerances` decided it.

>>> DEFAULT_TOLERANCES.closure
1e-09
>>> Tolerances(closure=1e-6).closure
1e-06
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_TOLERANCES", "Tolerances"]


@dataclass(frozen=True)
class Tolerances:
    """Numerical thresholds, each documented with its scale.

    Attributes
    ----------
    rank:
        Relative rank tolerance: a singular value ``s`` of a grasp matrix counts as zero when
        ``s <= rank * s_max``. Torque rows are divided by the grasp's characteristic length
        first, so the test does not depend on the unit of length.
    closure:
        An LP/SOCP optimum ``d*`` counts as positive when ``d* > closure``. ``d*`` is
        dimensionless (generator weights with the total normal force bounded by the number of
        contacts), so an absolute threshold is scale-free. The errata warn that 1e-3 is far
        too coarse: textbook grasps 1e-3 above their friction threshold have ``d*`` near 1e-3.
    conic:
        Threshold on ``d*`` from the second-order-cone program of the exact force-closure
        test. Interior-point answers are accurate to about 1e-9, so the threshold sits
        above that noise and far below the ``d*`` of near-threshold grasps (about 1e-3).
    friction:
        Friction coefficients at or below this (and torsion lengths at or below this times
        the grasp's size) count as zero: no solver can tell such a cone from a ray.
    zero_length:
        Directions shorter than this (absolute) are "zero", e.g. a zero contact normal.
        Between points it is relative to their coordinates: contacts closer than
        ``zero_length * max|p|`` coincide to rounding (any unit of length).
    cone:
        Slack of the exact friction-cone membership test, relative to the normal force.
    lcp:
        Residual below which an LCP answer is accepted, relative to ``max(1, |q|_inf)``.
    contact_distance:
        Signed distance (m) below which two bodies are taken to be in contact.
    """

    rank: float = 1e-9
    closure: float = 1e-9
    conic: float = 1e-7
    friction: float = 1e-9
    zero_length: float = 1e-12
    cone: float = 1e-12
    lcp: float = 1e-9
    contact_distance: float = 1e-4


DEFAULT_TOLERANCES = Tolerances()
