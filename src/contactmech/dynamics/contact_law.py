"""The per-contact laws of the Stewart–Trinkle step, written once for both steps.

The reference step (:mod:`.stewart_trinkle`, :mod:`.detection`) and the compiled step
(:mod:`.step_kernels`, :mod:`.detection_kernels`) call these same functions: each is a
numba ``njit`` function, callable from Python as well as from compiled code, so a change to
the friction model, the restitution rule or the normal-row bias is one edit here.

* pair friction ``mu = sqrt(mu_a mu_b)``, exactly ``mu_a`` when both are equal (Box2D's
  geometric mean; a frictionless surface makes the pair frictionless);
* pair restitution ``e = max(e_a, e_b)`` (a bouncy ball bounces on any floor);
* normal-row bias (notes §2.4.2 and errata; the module docstring of :mod:`.stewart_trinkle`
  derives it): with the approach speed ``u = -v_n``, ``b = -e u`` at an impact (``e > 0``,
  ``u`` above the restitution threshold and ``phi <= u h``: the gap closes within the step),
  else ``b = phi / h`` for a gap wider than twice the contact slop (it may close, exactly),
  ``b = 0`` for a gap within the slop (touching) or a penetration, and between the two the
  ramp ``b = 2 (phi - slop) / h``, so that ``b`` is continuous in ``phi`` (a gap that drifts
  past the slop asks for no sudden closing speed; a landing body, whose last gap is wider,
  still closes it exactly); the slop is :data:`SLOP_FRACTION` of the scene's
  contact distance (:data:`CONTACT_SLOP`, 1 nm, at the default 0.1 mm), so that it scales
  with the scene's lengths;
* the rounding rule: an LCP whose ``q >= -ROUNDING_SLACK max(1, |q|_inf)`` is solved by
  ``z = 0`` without a solver call;
* the LCP's speed unit: :func:`speed_unit` divides an island's right-hand side ``q`` (m/s)
  by a power of two that follows the scene's lengths (1 at the default contact distance),
  so that the floors of 1 in the certificates and the rounding rule are 1 length unit per
  second at every scale (a 1e-12-scaled sliding box had stopped 9 % short: its ``q``,
  ~1e-13 m/s, sat far below those floors); the caller multiplies ``z`` back;
* the LCP's mass unit: :func:`nondimensionalise` scales the impulse block of an island's
  LCP to ``O(1)`` (so the solve is the same at every mass; the caller multiplies the
  impulses back);
* the energy guard's test: impulses that raise the kinetic energy above that of the free
  velocity by more than :data:`ENERGY_SLACK` (relative) make the island be solved again
  without restitution (Kane and Levinson's example; Stronge, *Impact Mechanics*, §5).

Tested in ``tests/dynamics/test_stewart_trinkle.py`` (the bias against its closed form) and
``tests/dynamics/test_bodies.py`` (the material rules).

>>> combine_friction(0.5, 0.5), combine_friction(0.25, 1.0), combine_restitution(0.2, 0.7)
(0.5, 0.5, 0.7)
>>> round(normal_bias(0.001, 0.0, 0.0, 0.01, 0.05, CONTACT_SLOP), 12)
0.1
>>> normal_bias(0.0, -2.0, 0.5, 0.01, 0.05, CONTACT_SLOP)
-1.0
>>> z_zero_solves(np.array([1.0, -1e-17])), z_zero_solves(np.array([1.0, -1e-3]))
(True, False)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "CONTACT_SLOP",
    "ENERGY_SLACK",
    "ROUNDING_SLACK",
    "SLOP_FRACTION",
    "combine_friction",
    "combine_restitution",
    "contact_slop",
    "energy_grew",
    "nondimensionalise",
    "normal_bias",
    "normal_biases",
    "speed_unit",
    "z_zero_solves",
]

#: A gap of at most ``SLOP_FRACTION`` times the contact distance counts as touching. It is a
#: fraction of a length the scene sets, not a fixed length: a scene scaled by ``L`` (its
#: shapes, positions, gravity and contact distance) then moves exactly ``L`` times as far; a
#: fixed 1 nm slop had made a 1e-9-scaled sliding box stop 5 % short while reporting success.
SLOP_FRACTION = 1e-5
#: The slop at the default contact distance (0.1 mm): a gap of at most this many metres
#: counts as touching (normal-row bias 0: it neither
#: closes nor opens by the velocity step; Box2D's "linear slop", Catto 2005, there 5 mm).
#: Why: a large island certified to its tolerance (:func:`.nsgs.natural_residual`) leaves
#: velocity errors up to ``tol V``, which the integration turns into gaps and overlaps of
#: ``~tol V h`` (``1e-10`` m in a pile at rest, h = 1 ms). Asked to close each such gap at
#: its own ``phi / h`` (``1e-7`` m/s), the redundant loops of contacts of a statically
#: indeterminate pile (281 contacts on 300 degrees of freedom) have no common answer near
#: the previous one: the sweeps stall at a residual ``~1e-5`` and Lemke's method from the
#: start fails too (measured on the pile of 100 circles of ``benchmarks/bench_simulate``);
#: with these gaps touching, the sweeps converge. Just beyond the slop the bias ramps up
#: (``2 (phi - slop) / h`` up to ``2 slop``, then ``phi / h``: continuous): with ``phi / h``
#: right at the slop (a jump from 0 to 1e-6 m/s) every gap that drifted past 1 nm asked its
#: contact to close at once, and the pile of 100 circles stalled on such a step about every
#: 1,000 steps (20,000 sweeps, then Lemke; measured over 8 s, ``benchmarks/bench_scale.py``);
#: with the ramp, none in 8 s, 0.8 sweeps per step. 1 nm is far below any length of the
#: fidelity figures (creep and drift <= 1e-9 m are displacements, not gaps) and above the
#: gaps the tolerance leaves. A falling body still lands exactly (its last gap is wider).
CONTACT_SLOP = 1e-9


def contact_slop(contact_distance: float) -> float:
    """The contact slop (m) of a scene whose contact distance is ``contact_distance`` (m):
    ``SLOP_FRACTION * contact_distance`` (:data:`CONTACT_SLOP` at the default).

    >>> contact_slop(1e-4) == CONTACT_SLOP
    True
    """
    return SLOP_FRACTION * contact_distance


#: Relative slack of the energy guard (kinetic energy may not grow by more than this).
ENERGY_SLACK = 1e-12
#: An island LCP with ``q >= -ROUNDING_SLACK max(1, |q|_inf)`` is solved by ``z = 0`` without
#: calling the solver: such ``q`` differ from ``q >= 0`` by rounding only (``-1e-17`` where
#: a contact neither approaches nor slides), and on these degenerate problems Lemke's method
#: can end on a secondary ray although ``z = 0`` solves them.
ROUNDING_SLACK = 64 * float(np.finfo(np.float64).eps)


@njit(cache=True)
def speed_unit(contact_distance: float) -> float:
    """The island LCP's speed unit (m/s): the power of two nearest to
    ``contact_distance / 1e-4`` (a length unit that scales with the scene, per second; times
    are not scaled), 1 at the default contact distance and for a zero one. A power of two,
    so that dividing ``q`` by it and multiplying ``z`` back is exact.

    >>> speed_unit(1e-4), speed_unit(1e-16) == 2.0**-40, speed_unit(0.0)
    (1.0, True, 1.0)
    """
    if not contact_distance > 0.0:
        return 1.0
    return 2.0 ** math.floor(math.log2(contact_distance / 1e-4) + 0.5)


@njit(cache=True)
def combine_friction(mu_a: float, mu_b: float) -> float:
    """Pair friction ``sqrt(mu_a mu_b)`` (exactly ``mu_a`` when both are equal)."""
    return mu_a if mu_a == mu_b else math.sqrt(mu_a * mu_b)


@njit(cache=True)
def combine_restitution(e_a: float, e_b: float) -> float:
    """Pair restitution ``max(e_a, e_b)``."""
    return max(e_a, e_b)


@njit(cache=True)
def normal_bias(phi: float, vn: float, e: float, h: float, threshold: float, slop: float) -> float:
    """Normal-row bias of one contact: ``-e u`` at an impact (``u = -vn``), else
    ``phi / h`` for a gap ``phi > 2 slop``, the ramp ``2 (phi - slop) / h`` for ``slop < phi
    <= 2 slop``, else 0 (module docstring). ``phi`` signed
    distance (m), ``vn`` pre-step normal velocity (m/s), ``e`` restitution, ``h`` timestep
    (s), ``threshold`` (m/s), ``slop`` (m, :func:`contact_slop`)."""
    approach = -vn
    if e > 0.0 and approach > threshold and phi <= approach * h:
        return -e * approach + 0.0
    if phi > 2.0 * slop:
        return phi / h + 0.0
    return 2.0 * (phi - slop) / h + 0.0 if phi > slop else 0.0


@njit(cache=True)
def normal_biases(
    phi: np.ndarray,
    vn: np.ndarray,
    e: np.ndarray,
    h: float,
    threshold: float,
    slop: float,
    out: np.ndarray,
) -> None:
    """:func:`normal_bias` of ``K`` contacts: ``phi, vn, e, out`` all ``(K,)``."""
    for c in range(phi.shape[0]):
        out[c] = normal_bias(phi[c], vn[c], e[c], h, threshold, slop)


@njit(cache=True)
def z_zero_solves(q: np.ndarray) -> bool:
    """True when ``q (n,) >= -ROUNDING_SLACK max(1, |q|_inf)`` (``z = 0`` solves the LCP up
    to the rounding of ``q``)."""
    scale = 1.0
    low = np.inf
    for i in range(q.shape[0]):
        scale = max(scale, abs(q[i]))
        low = min(low, q[i])
    return low >= -ROUNDING_SLACK * scale


@njit(cache=True)
def nondimensionalise(A: np.ndarray, f: int) -> float:
    """Scale the impulse block ``A[:f, :f]`` (the Delassus block ``J W Jᵀ``, units of an
    inverse mass) in place by the mass unit ``m* = 2^-e`` with ``max diag = m 2^e``, ``m``
    in ``[1/2, 1)``, and return ``m*`` (1 when the block is zero: only kinematic bodies).

    Why: the island LCP ``A z + q ⊥ z`` has the impulses ``z[:f]`` (N s) as unknowns and the
    rows of the friction polygon (``mu c_n - sum beta``) beside them; substituting
    ``z[:f] = m* z'`` and dividing those rows by ``m* > 0`` gives the same LCP with
    ``m* J W Jᵀ`` and the other blocks unchanged, whose entries are ``O(1)`` whatever the
    masses (the pivoting and the certificate's tolerances are relative to entries of 1, so
    a 1e-12 kg box had been refused). A power of two makes the scaling exact: masses scaled
    by ``2^j`` give bit-identical velocities. The caller multiplies ``z[:f]`` by ``m*``.

    >>> A = np.array([[4e12, 1e12, 1.0], [1e12, 4e12, 1.0], [0.5, -1.0, 0.0]])
    >>> unit = nondimensionalise(A, 2)
    >>> unit == 2.0**-42, bool(A[:2, :2].max() < 1.0), A[2].tolist()
    (True, True, [0.5, -1.0, 0.0])
    """
    peak = 0.0
    for i in range(f):
        peak = max(peak, A[i, i])
    if not (0.0 < peak < np.inf):
        return 1.0
    unit = math.ldexp(1.0, -math.frexp(peak)[1])
    for i in range(f):
        for j in range(f):
            A[i, j] *= unit
    return unit


@njit(cache=True)
def energy_grew(kinetic_after: float, kinetic_free: float, slack: float) -> bool:
    """The energy guard's test ``T+ > T* (1 + slack)`` (``slack`` is :data:`ENERGY_SLACK`
    unless a test changes it): relative only, so it means the same at every mass and speed
    (an absolute ``+ slack`` J let a 1e-12 kg circle lift its box, whose energies are 1e-14 J).

    >>> energy_grew(1.0 + 1e-13, 1.0, 1e-12), energy_grew(3e-26, 1e-26, 1e-12)
    (False, True)
    """
    return kinetic_after > kinetic_free * (1.0 + slack)
