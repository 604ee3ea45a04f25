"""Position post-stabilisation: remove penetration by moving poses, never velocities.

After the velocity step and the integration ``q+ = q + h v+``, the contacts of the step that
started penetrating (``phi < 0`` at the start of the step) are corrected at the *position*
level, in the manner of Cline and Pai, "Post-stabilization for rigid body simulation with
contact and constraints" (ICRA 2003): a pseudo-displacement ``dq`` of the poses, computed from
an impulse-like LCP, is added to ``q+`` and the velocities ``v+`` are left untouched, so the
correction adds no kinetic energy (a velocity-level Baumgarte term would: it launches a body
that starts 1 cm inside the floor).

Per island, with ``J_n (p, n)`` the normal rows of its ``p`` penetrating contacts (at the poses
of the start of the step, like the velocity LCP), ``W = M^-1`` and the predicted gaps
``phi' = phi + h J_n v+``::

    w = J_n W J_nᵀ x + beta min(phi', 0) >= 0  ⊥  x >= 0,      dq = W J_nᵀ x

(``beta`` = the scene's ``baumgarte``, default 0.2): the linearised gaps after the correction,
``phi' + J_n dq``, recover at least the fraction ``beta`` of the predicted penetration, and
pseudo-impulses ``x`` only push. ``dq`` (``theta`` included) is unique even when ``x`` is not
(``J_n W J_nᵀ`` is symmetric positive semi-definite, so ``|W^(1/2) J_nᵀ (x_1 - x_2)|^2 = 0``).

Energy: the correction changes only the potential energy, by ``-sum_i m_i g . dp_i``
(reported per step as ``correction_energy``); lifting a body out of an initial penetration of
depth ``d`` adds at most about ``m |g| d``. Contacts at ``phi >= 0`` are never touched, so a
resting stack (``phi = 0``) and a sticking block get no correction at all.

A failed correction LCP leaves the island's poses uncorrected and is counted as an LCP failure
with its message.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.settings import StepSettings, solve_lcp
from contactmech.dynamics.velocity_lcp import weighted

__all__ = ["correction_lcp", "stabilize_positions"]


def correction_lcp(
    inv_mass: np.ndarray, jn: np.ndarray, phi_predicted: np.ndarray, beta: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(A (p, p), q (p,))`` of the correction LCP: ``A = J_n W J_nᵀ``, ``q = beta min(phi', 0)``.

    ``inv_mass`` the diagonal ``(n,)`` of ``W`` or ``W (n, n)`` itself; ``jn (p, n)``;
    ``phi_predicted (p,)``.

    >>> a, q = correction_lcp(np.ones(2), np.array([[0.0, 1.0]]), np.array([-0.01]), 0.2)
    >>> a.tolist(), q.round(12).tolist()
    ([[1.0]], [-0.002])
    """
    a = weighted(inv_mass, jn) @ jn.T
    return a + 0.0, beta * np.minimum(phi_predicted, 0.0) + 0.0


def stabilize_positions(
    twists: np.ndarray,
    inv_mass: np.ndarray,
    contacts: ContactSet,
    islands: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]],
    settings: StepSettings,
) -> tuple[np.ndarray, tuple[str, ...]]:
    """The displacement ``dq (B, 3)`` of the module docstring and the failure messages.

    ``twists (B, 3)`` the post-step ``v+``; ``inv_mass (B, 3)``; ``contacts`` those of the
    step (their ``phi`` at the start); ``islands`` ``(bodies (b,), contact indices (k,),
    J_n (k, 3 b))`` per island, the rows being those of the velocity LCP.
    """
    dq = np.zeros_like(twists)
    failures: list[str] = []
    h = settings.timestep
    for bodies, idx, jn in islands:
        pen = contacts.phi[idx] < 0.0
        if not pen.any():
            continue
        rows = jn[pen]
        w = inv_mass[bodies].ravel()
        phi_predicted = contacts.phi[idx][pen] + h * (rows @ twists[bodies].ravel())
        if not (phi_predicted < 0.0).any():
            continue
        a, q = correction_lcp(w, rows, phi_predicted, settings.baumgarte)
        result = solve_lcp(settings, a, q)
        if not result.success:
            failures.append(
                f"position-correction LCP of {len(q)} unknowns failed "
                f"({result.status.value}: {result.message}); island not corrected"
            )
            continue
        dq[bodies] = (w * (rows.T @ np.asarray(result.z, dtype=float))).reshape(-1, 3)
    return dq, tuple(failures)
