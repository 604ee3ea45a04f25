"""The exact Coulomb cone for an island in space: the island's rows for the one NSGS.

With ``friction: {model: cone}`` a spatial island is solved by the NSGS of :mod:`.nsgs`
(whatever its size), each contact by the exact local solve of :mod:`.coulomb_cone` -- no
pyramid, so the stick threshold is ``mu`` in every direction and a slide opposes the slip
exactly (maximal dissipation). NSGS needs a diagonal inverse mass: each body's angular
coordinates are taken in its principal frame ``F = R Q`` (``I_body = Q diag(I_k) Qᵀ``), where
``W = diag(1/m, 1/m, 1/m, 1/I_1, 1/I_2, 1/I_3)``; a contact row ``(u, r x u)`` becomes ``(u,
Fᵀ (r x u))`` and an angular velocity ``omega = F omega'``.

The answer is certified by the residual of :func:`~.nsgs.natural_residual` in space: the
cone's natural map ``|r - P_K(r - û)|`` (De Saxcé's modified velocity ``û = (u_n + mu
|u_t|, u_t)``), impulses against the island's impulse scale, velocities against its velocity
scale, at most ``lcp_tolerance`` (the sweeps aim at :data:`SWEEP_TARGET` of it); an island
that does not reach it within
``lcp_max_iterations`` sweeps keeps the last iterate and counts as an LCP failure. The energy
guard is the pyramid's (:mod:`.velocity_lcp`): an answer whose kinetic energy exceeds that of
``v*`` is solved again without restitution. Warm start: the previous step's impulse of the
contact of the same pair nearest to each contact, whatever island it was in
(:func:`warm_impulses`: a contact that appears or vanishes in a resting stack changes its
island's key, and a cold restart there would cost thousands of sweeps); a cold island
starts from its frictionless answer (the normal impulses by the same NSGS without
friction), and so does a warm-started island whose sweeps miss the tolerance (a resting
5-cube stack's warm start at one step in 2000 of the benchmark): from zero, Gauss–Seidel
on a stack's redundant corner contacts builds self-equalising friction that takes thousands
of sweeps to unwind, from the frictionless answer a resting stack converges in one.

Coincident contacts (:func:`coincident_contacts`: one pair, points within the contact
distance, the same normal; a manifold can report one touching point twice, as a cylinder's
rim landing on a box face does in the 100-body pile of ``benchmarks/bench_spatial.py``) have
the same rows but gaps a little apart, ``phi_1 > phi_2``. Only the deeper one can carry
impulse at a solution (``u_n1 = u_n2 + (phi_1 - phi_2) / h > 0``), but Gauss–Seidel passes
the shared impulse from one to the other by only ``(phi_1 - phi_2) / (h G_nn)`` per sweep:
in that pile 1.3e-7 m apart, 15,000 sweeps. So each group is solved as its deepest contact
(the others without impulse; a warm start gives it the group's summed impulse, which lies
in the cone), and the answer is then certified on every contact of the island by the same
residual; where it misses, NSGS runs on all the contacts from it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from contactmech.dynamics import contact_law
from contactmech.dynamics.contact_law import energy_grew
from contactmech.dynamics.nsgs import NSGSResult, nsgs_kernel, solve_nsgs
from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.spatial_bodies import SpatialBody
from contactmech.dynamics.velocity_lcp import IslandLCPAnswer, contact_bias
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = [
    "SAME_NORMAL",
    "SWEEP_TARGET",
    "coincident_contacts",
    "cone_rows",
    "previous_records",
    "principal_frames",
    "solve_island_cone",
    "warm_impulses",
]

#: The sweeps aim at this fraction of ``lcp_tolerance`` (the answer is accepted at the
#: tolerance itself): a warm-started stick repeats the previous step's answer, so an answer
#: just inside the tolerance would slip by its error on every step (``1e-5 h g`` at rest,
#: ``1e-7`` m/s at ``h = 1`` ms); at ``1e-5`` of it a block on an incline holds to
#: ``1e-13`` m over 2 s, and a converged island costs no sweep.
SWEEP_TARGET = 1e-5
#: Normals of two contacts of one pair that differ by at most this (each component) are the
#: same normal (:func:`coincident_contacts`).
SAME_NORMAL = 1e-6


def principal_frames(
    bodies: Sequence[SpatialBody], rotations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each body's principal frame ``F = R Q`` ``(b, 3, 3)`` and diagonal inverse mass ``w
    (b, 6)`` in its coordinates (module docstring; zero for a kinematic body).

    ``rotations (b, 3, 3)`` the bodies' world rotations ``R``.

    >>> from contactmech.dynamics.spatial_bodies import SpatialShape
    >>> box = SpatialBody("b", SpatialShape.box([0.1, 0.2, 0.3]), mass=12.0)
    >>> frames, w = principal_frames([box], np.eye(3)[None])
    >>> w.round(6).tolist()
    [[0.083333, 0.083333, 0.083333, 7.692308, 10.0, 20.0]]
    """
    frames = np.empty((len(bodies), 3, 3))
    w = np.zeros((len(bodies), 6))
    for s, (body, rot) in enumerate(zip(bodies, rotations, strict=True)):
        inertia = body.inertia
        if np.count_nonzero(inertia - np.diag(np.diag(inertia))):
            moments, q = np.linalg.eigh(inertia)
        else:
            moments, q = np.diag(inertia).copy(), np.eye(3)
        frames[s] = rot @ q
        if not body.kinematic:
            w[s, :3] = 1.0 / body.mass
            w[s, 3:] = 1.0 / moments
    return frames, w


def cone_rows(rows: np.ndarray, slot: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """The rows of :func:`~.nsgs.nsgs_kernel` in space, ``jac (K, 36)``, from the world rows
    ``rows (K, 3, 6 b)`` ``(n, t1, t2)`` of the island's contacts (body ``s`` at columns
    ``6 s .. 6 s + 5``), their slots ``slot (K, 2)`` and the principal frames ``(b, 3, 3)``.

    Row ``i`` of body ``e`` sits at ``(3 e + i) 6 .. + 6``: its linear part as in the world,
    its angular part ``Fᵀ (r x u)`` (module docstring)."""
    k = rows.shape[0]
    jac = np.zeros((k, 2, 3, 6))
    for e in range(2):
        has = slot[:, e] >= 0
        s = slot[has, e]
        cols = 6 * s[:, None] + np.arange(6)[None, :]  # (k', 6)
        block = np.take_along_axis(rows[has], cols[:, None, :], axis=2)  # (k', 3, 6)
        jac[has, e, :, :3] = block[:, :, :3]
        jac[has, e, :, 3:] = np.einsum("kij,kjl->kil", block[:, :, 3:], frames[s])
    return jac.reshape(k, 36)


#: A contact's identity across steps: ``(body_a, body_b, static)``.
Pair = tuple[int, int, int]


def previous_records(bases: Mapping[Any, np.ndarray]) -> dict[Pair, np.ndarray]:
    """The previous step's contact records ``(n, 6)`` (impulses, points) by pair, from the
    ``bases`` of its islands (keyed by :func:`~.stewart_trinkle.island_key`: one pair per
    contact, in order)."""
    rows: dict[Pair, list[np.ndarray]] = {}
    for key, records in bases.items():
        if records.ndim == 2 and records.shape == (len(key), 6):
            for pair, row in zip(key, records, strict=True):
                rows.setdefault(tuple(pair), []).append(row)
    return {pair: np.array(r) for pair, r in rows.items()}


def warm_impulses(
    previous: Mapping[Pair, np.ndarray], points: np.ndarray, pairs: np.ndarray
) -> np.ndarray | None:
    """Each contact's impulse in the previous step ``(K, 3)``: that of the nearest previous
    contact of the same pair (:func:`previous_records`; a manifold's points may come in
    another order, an island may have merged or split), zero for a contact whose pair had
    none; None when no contact had one (a cold island).

    >>> prev = {(0, -1, 0): np.array([[1.0, 0, 0, 0, 0, 0], [2.0, 0, 0, 1, 0, 0]])}
    >>> pairs = np.array([[0, -1, 0], [0, -1, 0], [0, 1, -1]])
    >>> points = np.array([[1.0, 0, 0], [0.0, 0, 0], [0.0, 0, 1]])
    >>> warm_impulses(prev, points, pairs).tolist()
    [[2.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    out = np.zeros((len(points), 3))
    found = False
    for c in range(len(points)):
        records = previous.get(tuple(pairs[c].tolist()))
        if records is None:
            continue
        near = int(np.argmin(np.linalg.norm(records[:, 3:] - points[c], axis=1)))
        out[c] = records[near, :3]
        found = True
    return out if found else None


def _kinetic(w: np.ndarray, v: np.ndarray) -> float:
    """``sum v^2 / w / 2`` over the dynamic coordinates (``w > 0``)."""
    mass = np.divide(1.0, w, out=np.zeros_like(w), where=w > 0.0)
    return 0.5 * float((v * v * mass).sum())


def coincident_contacts(
    rows: np.ndarray,
    slot: np.ndarray,
    points: np.ndarray,
    pairs: np.ndarray,
    phi: np.ndarray,
    distance: float,
) -> np.ndarray:
    """Each contact's representative ``(K,)``: the deepest (least ``phi``) contact of its
    group of coincident ones -- the same pair, points within ``distance`` (m) of one another
    and the same normal to :data:`SAME_NORMAL` -- itself for a contact that has none.

    ``rows (K, 3, 6 b)``, ``slot (K, 2)`` as :func:`cone_rows`; ``points (K, 3)``, ``pairs
    (K, 3)`` and ``phi (K,)`` as :func:`solve_island_cone`. Coincident contacts have the same
    rows to within ``distance`` and their gaps differ: NSGS moves their shared impulse to the
    deepest one by only ``(phi_i - phi_j) / (h G_nn)`` per sweep (module docstring).

    >>> rows = np.zeros((3, 3, 6)); rows[:, 0, 2] = 1.0
    >>> slot = np.array([[0, -1]] * 3); pairs = np.array([[0, -1, 0]] * 3)
    >>> points = np.array([[0.0, 0, 0], [2e-7, 0, 0], [0.01, 0, 0]])
    >>> coincident_contacts(rows, slot, points, pairs, np.array([3e-5, 2e-5, 0.0]), 1e-4).tolist()
    [1, 1, 2]
    """
    k = len(points)
    body = np.where(slot[:, 0] >= 0, slot[:, 0], slot[:, 1])
    cols = 6 * body[:, None] + np.arange(3)[None, :]
    normals = np.take_along_axis(rows[:, 0], cols, axis=1)  # (K, 3), one sign per pair
    owner = np.arange(k)
    groups: dict[tuple[int, ...], list[int]] = {}
    for c in range(k):
        groups.setdefault(tuple(pairs[c].tolist()), []).append(c)
    for members in groups.values():
        for i, c in enumerate(members):
            for d in members[:i]:
                if (
                    np.linalg.norm(points[c] - points[d]) <= distance
                    and np.abs(normals[c] - normals[d]).max() <= SAME_NORMAL
                ):
                    owner[c] = owner[d]
                    break
    deepest: dict[int, int] = {}
    for c in range(k):
        best = deepest.get(owner[c])
        if best is None or phi[c] < phi[best]:
            deepest[owner[c]] = c
    return np.array([deepest[owner[c]] for c in range(k)], dtype=np.int64)


def solve_island_cone(
    rows: np.ndarray,
    slot: np.ndarray,
    frames: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    twists: np.ndarray,
    phi: np.ndarray,
    mu: np.ndarray,
    restitution: np.ndarray,
    settings: StepSettings,
    points: np.ndarray,
    pairs: np.ndarray,
    previous: Mapping[Pair, np.ndarray] | None = None,
) -> tuple[IslandLCPAnswer, NSGSResult]:
    """Solve one island with the exact cone (module docstring).

    ``rows (K, 3, 6 b)`` world rows ``(n, t1, t2)``; ``slot (K, 2)``; ``frames (b, 3, 3)``
    and ``w (b, 6)`` from :func:`principal_frames`; ``v_star, twists (b, 6)`` the free and
    pre-step world twists; ``phi, mu, restitution (K,)``; ``points (K, 3)`` and ``pairs (K,
    3)`` ``(body_a, body_b, static)`` of the contacts; ``previous`` the previous step's
    records by pair (:func:`previous_records`) or None. Returns the island's answer
    (``impulses (K, 3)`` ``(c_n, f_1, f_2)``, ``twists (6 b,)`` in the world, ``basis``
    ``(K, 6)``: the impulses and points that warm-start the next step,
    :func:`previous_records`) and the NSGS result that certifies it (``residual``,
    ``iterations``), on every contact of the island.
    """
    k = rows.shape[0]
    full_jac = cone_rows(rows, slot, frames)
    vs = _to_principal(v_star, frames)
    full_normal_velocity = rows[:, 0] @ twists.ravel()
    owner = coincident_contacts(rows, slot, points, pairs, phi, settings.contact_distance)
    keep = np.unique(owner)  # the representatives, solved for (module docstring)
    place = np.searchsorted(keep, owner)  # each contact's representative among them
    jac = np.ascontiguousarray(full_jac[keep])
    sub_slot = np.ascontiguousarray(slot[keep])
    sub_mu = np.ascontiguousarray(mu[keep], dtype=float)
    normal_velocity = full_normal_velocity[keep]
    full_start = None if previous is None else warm_impulses(previous, points, pairs)
    start = None
    if full_start is not None:  # a group carries its members' summed impulse
        start = np.zeros((len(keep), 3))
        np.add.at(start, place, full_start)

    def bias_of(e: np.ndarray, chosen: np.ndarray) -> np.ndarray:
        return contact_bias(
            phi[chosen],
            full_normal_velocity[chosen],
            e[chosen],
            settings.timestep,
            settings.restitution_threshold,
            settings.contact_slop,
        )

    def solve(e: np.ndarray, guess: np.ndarray | None) -> NSGSResult:
        inner = solve_nsgs(
            jac,
            sub_slot,
            w,
            vs,
            bias_of(e, keep),
            sub_mu,
            guess,
            settings.lcp_tolerance * SWEEP_TARGET,
            settings.lcp_max_iterations,
        )
        return NSGSResult(
            impulses=inner.impulses,
            twists=inner.twists,
            iterations=inner.iterations,
            residual=inner.residual,
            tolerance=settings.lcp_tolerance,
        )

    sub_restitution = restitution[keep]
    cold_args = (jac, sub_slot, w, vs, phi[keep], normal_velocity, sub_restitution, settings)
    warm = start is not None
    if start is None:  # cold: the frictionless answer first (module docstring)
        start = _frictionless(*cold_args)
    result = solve(restitution, start)
    if warm and not result.success:  # a misleading warm start: again from the cold one
        start = _frictionless(*cold_args)
        cold = solve(restitution, start)
        best = cold if cold.residual <= result.residual else result
        result = NSGSResult(
            impulses=best.impulses,
            twists=best.twists,
            iterations=result.iterations + cold.iterations,
            residual=best.residual,
            tolerance=best.tolerance,
        )
    guarded = False
    used = restitution
    if np.any(restitution > 0.0) and energy_grew(
        _kinetic(w, result.twists), _kinetic(w, vs), contact_law.ENERGY_SLACK
    ):
        guarded = True
        used = np.zeros_like(restitution)
        again = solve(used, start)
        result = NSGSResult(
            impulses=again.impulses,
            twists=again.twists,
            iterations=result.iterations + again.iterations,
            residual=again.residual,
            tolerance=again.tolerance,
        )
    if len(keep) < k:
        result = _certify_all(
            full_jac, slot, w, vs, bias_of(used, np.arange(k)), mu, settings, keep, result
        )
    v_world = _to_world(result.twists, frames)
    u = np.einsum("kij,j->ki", rows, v_world.ravel())
    slip = np.hypot(u[:, 1], u[:, 2])
    scale = max(1.0, float(np.abs(rows @ v_star.ravel()).max(initial=0.0)))  # as the LCP's
    sliding = (result.impulses[:, 0] > 0.0) & (slip > DEFAULT_TOLERANCES.lcp * scale)
    failure = "" if result.success else f"exact cone: {result.message}; kept the last iterate"
    answer = IslandLCPAnswer(
        result.impulses.ravel(),
        v_world.ravel(),
        result.impulses,
        sliding,
        failure,
        3 * k,
        result.iterations,
        guarded,
        np.hstack([result.impulses, points]),
    )
    return answer, result


def _certify_all(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    vs: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    settings: StepSettings,
    keep: np.ndarray,
    reduced: NSGSResult,
) -> NSGSResult:
    """The answer of the representatives ``keep`` (:func:`coincident_contacts`) on every
    contact of the island (the others without impulse), measured by the island's own
    residual; if that misses the sweeps' target, NSGS on all the contacts from it, and the
    better of the two."""
    impulses = np.zeros((jac.shape[0], 3))
    impulses[keep] = reduced.impulses
    target = settings.lcp_tolerance * SWEEP_TARGET
    args = (jac, slot, w, vs, bias, np.ascontiguousarray(mu, dtype=float), impulses, target)
    best = solve_nsgs(*args, 0)  # no sweep: the residual of the expanded answer
    sweeps = 0
    if best.residual > target:
        again = solve_nsgs(*args, settings.lcp_max_iterations)
        sweeps = again.iterations
        best = again if again.residual < best.residual else best
    return NSGSResult(
        impulses=best.impulses,
        twists=best.twists,
        iterations=reduced.iterations + sweeps,
        residual=best.residual,
        tolerance=settings.lcp_tolerance,
    )


def _frictionless(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    vs: np.ndarray,
    phi: np.ndarray,
    normal_velocity: np.ndarray,
    restitution: np.ndarray,
    settings: StepSettings,
) -> np.ndarray:
    """The normal impulses without friction ``(K, 3)`` (tangential zero), the cold start."""
    bias = contact_bias(
        phi,
        normal_velocity,
        restitution,
        settings.timestep,
        settings.restitution_threshold,
        settings.contact_slop,
    )
    k = jac.shape[0]
    r = np.zeros((k, 3))
    nsgs_kernel(
        jac,
        slot,
        w,
        vs,
        bias,
        np.zeros(k),
        r,
        settings.lcp_tolerance * SWEEP_TARGET,
        settings.lcp_max_iterations,
        np.empty_like(vs),
        np.empty((k, 6)),
        True,
    )
    return r


def _to_principal(v: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """World twists ``(b, 6)`` -> principal coordinates ``(v, Fᵀ omega)``."""
    out = v.copy()
    out[:, 3:] = np.einsum("bji,bj->bi", frames, v[:, 3:])
    return out


def _to_world(v: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """Principal coordinates ``(b, 6)`` -> world twists ``(v, F omega')``."""
    out = v.copy()
    out[:, 3:] = np.einsum("bij,bj->bi", frames, v[:, 3:])
    return out
