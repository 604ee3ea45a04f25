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

import numpy as np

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
    friction_cap:
        Friction coefficients above this (and torsion lengths above this times the grasp's
        size) count as this in closure tests and quality metrics
        (:meth:`effective_mu`, :meth:`effective_torsion`). A cone of half-angle
        ``atan(1e4)`` is within 1e-4 rad of the half-space, so only grasps that need a
        wider cone change verdict; wider cones put generator entries of size ``mu`` beside
        normal ones of size 1, and past about 1e5 the LPs' re-check of ``W p = 0``
        (relative to the largest entry) can no longer see the normal forces: verdicts at
        ``mu = 1e20`` came out as "no internal force". Capped, every accepted ``mu`` (up
        to ``validation.MAX_MAGNITUDE``) and every size gives the verdict of ``mu = 1e4``.
    zero_length:
        Directions shorter than this (absolute) are "zero", e.g. a zero contact normal.
        Between points it is relative to their coordinates: contacts closer than
        ``zero_length * max|p|`` coincide to rounding (any unit of length).
    cone:
        Slack of the exact friction-cone membership test, relative to the normal force.
    lcp:
        Residual below which an LCP answer is accepted, relative to ``max(1, |q|_inf)``.
    island_residual:
        Largest natural-map residual of a simulation step's contact answer (relative to the
        impulse and velocity scales of its island, :func:`contactmech.dynamics.nsgs.
        natural_residual`), the default ``StepSettings.lcp_tolerance``: NSGS sweeps until
        its residual is below it, Lemke's exact answers sit at rounding. At rest (the
        velocity scale ``h g``) it bounds velocity errors by ``1e-5 h g``: ``1e-7`` m/s at
        ``h = 1`` ms, far below the fidelity figures' drifts.
    contact_distance:
        Signed distance (m) below which two bodies are taken to be in contact.
    push_normality:
        Planar pushing: largest angle (rad, scaled wrench coordinates) between ``W(v)`` and
        an applied wrench for ``v`` to count as its limit-surface normal.
    push_edge:
        Pushing: angle (rad) by which a pusher velocity may lie outside a motion-cone edge
        and still stick.
    push_stick_check:
        Pushing: angle (rad) by which a re-checked contact force may leave the friction cone
        (sticking) or its edge (sliding). Angles rather than ratios ``f_t / f_n``, which
        lose their relative accuracy as ``μ`` grows.
    push_mode_ratio:
        Pushing: relative friction-ratio slack of the mode decision without a motion cone (as
        tight as ``push_edge``, so that both routes put the stick/slide boundary at the same
        place).
    push_residual:
        Pushing: largest re-checked contact-velocity mismatch, relative to the pusher speed
        (and moment mismatch, relative to ``tau_max``), of an answer reported as solved.
    push_kink:
        Pushing: speed, relative to the twist, below which a support point counts as the
        rotation centre (a kink of the dissipation).
    push_separation:
        Pushing: normal approach speed, relative to the pusher speed, at or below which the
        pusher does not move into the slider (it separates).
    push_cone:
        Pushing: relative NNLS residual below which a wrench is inside a composite wrench
        cone (stable pushing).
    push_contact:
        Pushing trajectories: distance from the slider boundary, relative to the slider's
        size, that still counts as touching.
    push_far_pole:
        Exact limit surface: pole distance from the centroid, in region sizes, beyond which
        the far-field quadrature replaces the closed-form polar moments.
    push_disk_rim:
        Exact limit surface of a disk: relative distance to the rim below which a pole is
        put on the rim.
    """

    rank: float = 1e-9
    closure: float = 1e-9
    conic: float = 1e-7
    friction: float = 1e-9
    friction_cap: float = 1e4
    zero_length: float = 1e-12
    cone: float = 1e-12
    lcp: float = 1e-9
    island_residual: float = 1e-5
    contact_distance: float = 1e-4
    push_normality: float = 1e-7
    push_edge: float = 1e-9
    push_stick_check: float = 1e-6
    push_mode_ratio: float = 1e-9
    push_residual: float = 1e-6
    push_kink: float = 1e-9
    push_separation: float = 1e-12
    push_cone: float = 1e-9
    push_contact: float = 1e-3
    push_far_pole: float = 3.0
    push_disk_rim: float = 1e-9

    def effective_mu(self, mu: float | np.ndarray) -> np.ndarray:
        """Friction coefficients as closure tests and quality metrics use them (elementwise):
        0 at or below :attr:`friction`, at most :attr:`friction_cap`. Returns an array of
        ``mu``'s shape (0-d for a scalar).

        >>> DEFAULT_TOLERANCES.effective_mu([1e-12, 0.5, 1e20]).tolist()
        [0.0, 0.5, 10000.0]
        """
        m = np.asarray(mu, dtype=float)
        return np.where(m > self.friction, np.minimum(m, self.friction_cap), 0.0)

    def effective_torsion(
        self, torsion: float | np.ndarray, length: float | np.ndarray
    ) -> np.ndarray:
        """Torsion lengths as closure tests and quality metrics use them (elementwise): 0 at
        or below ``friction * length``, at most ``friction_cap * length`` (``length``: the
        grasp's characteristic length, broadcast against ``torsion``).

        >>> DEFAULT_TOLERANCES.effective_torsion([1e-12, 0.01, 1.0], 1e-3).tolist()
        [0.0, 0.01, 1.0]
        >>> DEFAULT_TOLERANCES.effective_torsion(1.0, 1e-140).tolist()
        1e-136
        """
        t = np.asarray(torsion, dtype=float)
        size = np.asarray(length, dtype=float)
        return np.where(t > self.friction * size, np.minimum(t, self.friction_cap * size), 0.0)


DEFAULT_TOLERANCES = Tolerances()
