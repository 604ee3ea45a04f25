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

Written once: :func:`correction_rhs` (which rows, the predicted gaps and ``beta min(phi', 0)``)
is compiled and called by :func:`correct_island` (the step of bodies, through
:func:`stabilize_positions`, and the robot step), by the compiled step's
:func:`~.island_kernels.post_stabilise` and by NSGS's :func:`~.nsgs.correct_positions`.
Nothing here is planar: ``J_n`` may have any number of columns (``3 b`` for planar bodies,
the generalized coordinates of an arm, ``6 b`` for a 3-D step).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

from contactmech.dynamics.contact_law import nondimensionalise
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.settings import StepSettings, solve_lcp
from contactmech.dynamics.velocity_lcp import weighted

__all__ = ["correct_island", "correction_rhs", "stabilize_positions"]


@njit(cache=True)
def correction_rhs(phi: np.ndarray, vn: np.ndarray, h: float, beta: float, q: np.ndarray) -> bool:
    """``q (p,)`` of the correction LCP, ``q_r = beta min(phi_r + h vn_r, 0)``; returns whether
    any predicted gap ``phi' = phi + h vn`` is negative (if none, nothing is corrected).

    ``phi (p,)`` the start-of-step gaps of the penetrating rows, ``vn (p,)`` their normal
    velocities after the step (``J_n v+``).

    >>> q = np.empty(2)
    >>> correction_rhs(np.array([-0.01, -0.02]), np.array([0.0, 1.0]), 0.01, 0.2, q)
    True
    >>> q.round(12).tolist()
    [-0.002, 0.0]
    """
    needed = False
    for r in range(phi.shape[0]):
        predicted = phi[r] + h * vn[r]
        needed = needed or predicted < 0.0
        q[r] = beta * min(predicted, 0.0) + 0.0
    return needed


def correct_island(
    inv_mass: np.ndarray,
    jn: np.ndarray,
    phi: np.ndarray,
    v: np.ndarray,
    settings: StepSettings,
) -> tuple[np.ndarray | None, str | None]:
    """The displacement ``dq = W J_nᵀ x (n,)`` of one island, or ``None`` (nothing to correct,
    or the correction LCP failed: then the message says why).

    ``inv_mass`` the diagonal ``(n,)`` of ``W`` or ``W (n, n)`` itself (bodies in space);
    ``jn (k, n)`` the island's normal rows; ``phi
    (k,)`` their start-of-step gaps; ``v (n,)`` the island's post-step velocities.
    """
    pen = phi < 0.0
    if not pen.any():
        return None, None
    rows = jn[pen]
    q = np.empty(rows.shape[0])
    vn = np.ascontiguousarray(rows @ v, dtype=float)
    phi_pen = np.ascontiguousarray(phi[pen], dtype=float)
    if not correction_rhs(phi_pen, vn, settings.timestep, settings.baumgarte, q):
        return None, None
    weighted_rows = weighted(inv_mass, rows)  # J_n W
    delassus = weighted_rows @ rows.T + 0.0
    unit = nondimensionalise(delassus, len(q))  # the same LCP at every mass
    result = solve_lcp(settings, delassus, q)
    if not result.success:
        return None, (
            f"position-correction LCP of {len(q)} unknowns failed "
            f"({result.status.value}: {result.message}); island not corrected"
        )
    return weighted_rows.T @ (unit * np.asarray(result.z, dtype=float)), None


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
    for bodies, idx, jn in islands:
        w = inv_mass[bodies].ravel()
        found, failure = correct_island(w, jn, contacts.phi[idx], twists[bodies].ravel(), settings)
        if failure is not None:
            failures.append(failure)
        if found is not None:
            dq[bodies] = found.reshape(-1, 3)
    return dq, tuple(failures)
