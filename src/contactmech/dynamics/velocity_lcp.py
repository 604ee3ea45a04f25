"""The Stewart–Trinkle velocity LCP of one contact island, in the plane and in space.

Both time steps (the planar :mod:`.stewart_trinkle` and the spatial :mod:`.spatial_step`)
build their contact rows in their own coordinates and hand them to this module, which owns
the LCP, its solve, the energy guard and the impulses; a change to any of them is one edit
for both dimensions.

An island has ``n`` velocity coordinates and ``K`` contacts. Each contact has a normal row
``J_n`` and ``d`` friction-direction rows ``D_c`` (the generators of its friction polygon
in the tangent plane: ``+t, -t`` in the plane, where the 2-edge cone is exact, and the
``d`` unit directions ``cos(2 pi j / d) t1 + sin(2 pi j / d) t2`` in space, an inscribed
pyramid; :func:`friction_directions`). With ``W = M^-1`` (a diagonal ``(n,)`` or a
symmetric ``(n, n)`` matrix: bodies in space have full world inertia), ``v*`` the free
velocity, ``b`` the normal-row bias, ``E`` the ``dK x K`` block of ones and unknowns
``z = (c_n (K), beta (dK), lambda (K))`` (notes §2.4.2, errata)::

    | J_n W J_nᵀ   J_n W Dᵀ   0 |       | J_n v* + b |
    | D W J_nᵀ     D W Dᵀ     E | z  +  | D v*       |   >= 0  ⊥  z >= 0
    | diag(mu)     -Eᵀ        0 |       | 0          |

then ``v+ = v* + W (J_nᵀ c_n + Dᵀ beta)``; ``lambda`` is the sliding speed of each contact.
The friction impulse ``sum_j beta_j D_j`` lies in the convex hull of ``mu c_n`` times the
directions: the polygon inscribed in the Coulomb circle, whose inradius is
``mu cos(pi / d)`` (the stick threshold along a direction halfway between two edges).

Energy guard: Newton's restitution law with Coulomb friction can *add* kinetic energy (Kane
and Levinson; Stronge, *Impact Mechanics*, §5): when the impulses would raise the island's
kinetic energy above that of ``v*``, the LCP is solved again with ``e = 0``; with a bias
``b >= 0`` the impulses are dissipative (``c^T J v+ = -c_n b - mu lambda c_n <= 0``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from contactmech.cone_models import ContactModel
from contactmech.dynamics import contact_law
from contactmech.dynamics.contact_law import (
    energy_grew,
    nondimensionalise,
    speed_unit,
    z_zero_solves,
)
from contactmech.dynamics.lcp_layout import stewart_trinkle_layout
from contactmech.dynamics.settings import RESTITUTION_THRESHOLD, StepSettings, solve_lcp
from contactmech.friction import cone_generators
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = [
    "IslandLCPAnswer",
    "apply_friction_impulses",
    "contact_bias",
    "friction_directions",
    "friction_lcp",
    "kinetic_energy",
    "solve_island_lcp",
    "weighted",
]


def friction_directions(dim: int, edges: int) -> np.ndarray:
    """Unit friction directions ``(d, dim - 1)`` in tangent-plane coordinates: ``[[1], [-1]]``
    in the plane (``d = 2``, ``edges`` ignored: the 2-edge cone is exact), and in space
    ``(cos(2 pi j / d), sin(2 pi j / d))`` with ``d = edges >= 3``, the generators of the
    inscribed hard-contact cone (:func:`contactmech.friction.cone_generators`).

    >>> friction_directions(2, 2).tolist()
    [[1.0], [-1.0]]
    >>> friction_directions(3, 4).round(12).tolist()
    [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]
    """
    if dim == 2:
        return np.array([[1.0], [-1.0]])
    gens = cone_generators(ContactModel.HARD, 1.0, dim=dim, edges=edges)
    return np.ascontiguousarray(gens[1:].T) + 0.0


def contact_bias(
    phi: np.ndarray,
    normal_velocity: np.ndarray,
    restitution: np.ndarray,
    h: float,
    threshold: float = RESTITUTION_THRESHOLD,
    slop: float = contact_law.CONTACT_SLOP,
) -> np.ndarray:
    """Normal-row bias ``b (K,)`` from gaps, pre-step normal velocities and restitution.

    ``b = phi / h`` (0 within the contact slop ``slop``, m:
    :attr:`.StepSettings.contact_slop`, and the ramp ``2 (phi - slop) / h`` up to ``2 slop``),
    or ``-e u`` at an impact
    (:mod:`.stewart_trinkle`'s docstring; :func:`.contact_law.normal_bias` per contact, as
    in the compiled step). All arguments
    ``(K,)`` except the scalars. A penetration (``phi < 0``) gets ``b = 0``: the velocity
    rows never push bodies apart; :mod:`.stabilization` removes it at the position level.

    >>> contact_bias(np.array([0.001, -0.001, 0.0]), np.array([0.0, 0.0, -2.0]),
    ...              np.array([0.0, 0.0, 0.5]), h=0.01).round(12).tolist()
    [0.1, 0.0, -1.0]
    """
    out = np.empty(phi.shape[0])
    contact_law.normal_biases(
        np.ascontiguousarray(phi, dtype=float),
        np.ascontiguousarray(normal_velocity, dtype=float),
        np.ascontiguousarray(restitution, dtype=float),
        float(h),
        float(threshold),
        float(slop),
        out,
    )
    return out


def weighted(inv_mass: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``rows W`` for rows ``(m, n)`` and ``W`` diagonal ``(n,)`` or symmetric ``(n, n)``."""
    return rows * inv_mass if inv_mass.ndim == 1 else rows @ inv_mass


def friction_lcp(
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    jn: np.ndarray,
    jd: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The LCP ``(A, q)`` of the module docstring, size ``(d + 2) K``, laid out by
    :func:`~.lcp_layout.stewart_trinkle_layout` from dense Delassus products.

    ``inv_mass`` ``(n,)`` or ``(n, n)``; ``v_star (n,)``; ``jn (K, n)``; ``jd (K, d, n)`` the
    friction-direction rows of each contact; ``bias, mu (K,)``. Unknowns ``z = (c_n (K),
    beta (dK) contact by contact, lambda (K))``.

    A point mass resting on the ground in space (``m = 1``, ``h = 0.01``, 4 directions):

    >>> jd = np.array([[[1.0, 0, 0], [0, 1.0, 0], [-1.0, 0, 0], [0, -1.0, 0]]])
    >>> a, q = friction_lcp(np.ones(3), np.array([0.0, 0.0, -0.0981]),
    ...                     np.array([[0.0, 0.0, 1.0]]), jd, np.zeros(1), np.array([0.5]))
    >>> a.shape, q.tolist()[:2]
    ((6, 6), [-0.0981, 0.0])
    """
    k, d = jd.shape[0], jd.shape[1]
    dr = jd.reshape(k * d, -1)
    wn = weighted(inv_mass, jn)
    wd = weighted(inv_mass, dr)
    m = (d + 2) * k
    a = np.empty((m, m))
    q = np.empty(m)
    stewart_trinkle_layout(
        np.ascontiguousarray(wn @ jn.T),
        np.ascontiguousarray(wn @ dr.T),
        np.ascontiguousarray(wd @ jn.T),
        np.ascontiguousarray(wd @ dr.T),
        np.ascontiguousarray(mu, dtype=float),
        np.ascontiguousarray(jn @ v_star + bias, dtype=float),
        np.ascontiguousarray(dr @ v_star, dtype=float),
        a,
        q,
    )
    return a + 0.0, q + 0.0


def apply_friction_impulses(
    inv_mass: np.ndarray, v_star: np.ndarray, jn: np.ndarray, jd: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``v+ = v* + W (J_nᵀ c_n + Dᵀ beta)`` ``(n,)`` and each contact's impulse in its
    frame ``(K, d + 1)``: ``(c_n, beta_1 .. beta_d)``."""
    k, d = jd.shape[0], jd.shape[1]
    cn = z[:k]
    beta = z[k : k + d * k]
    impulse = jn.T @ cn + jd.reshape(k * d, -1).T @ beta
    v = v_star + (inv_mass * impulse if inv_mass.ndim == 1 else inv_mass @ impulse)
    return v, np.column_stack([cn, beta.reshape(k, d)])


def kinetic_energy(inv_mass: np.ndarray, v: np.ndarray) -> float:
    """``v^T M v / 2`` with ``M`` the (pseudo-)inverse of ``W`` over its dynamic entries
    (kinematic bodies, ``W = 0``, are an outside source of motion and carry none)."""
    if inv_mass.ndim == 1:
        mass = np.divide(1.0, inv_mass, out=np.zeros_like(inv_mass), where=inv_mass > 0)
        return 0.5 * float((v * v * mass).sum())
    return 0.5 * float(v @ np.linalg.pinv(inv_mass, hermitian=True) @ v)


@dataclass(frozen=True, eq=False)
class IslandLCPAnswer:
    """The solved LCP of one island: ``z`` (None after a failure) and ``v+ (n,)``, the
    ``impulses (K, d + 1)``, ``sliding (K,)``, the solver's ``failure`` message, ``size``,
    ``iterations``, whether the ``energy_guard`` re-solved it, the final ``basis`` and the
    ``residual`` of the answer (the LCP certificate's relative residual; 0 for ``z = 0``)."""

    z: np.ndarray | None
    twists: np.ndarray
    impulses: np.ndarray
    sliding: np.ndarray
    failure: str
    size: int
    iterations: int
    energy_guard: bool
    basis: np.ndarray | None
    residual: float = 0.0


def solve_island_lcp(
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    normal_velocity: np.ndarray,
    jn: np.ndarray,
    jd: np.ndarray,
    phi: np.ndarray,
    mu: np.ndarray,
    restitution: np.ndarray,
    settings: StepSettings,
    guess: np.ndarray | None = None,
    energy_slack: float | None = None,
    assemble: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
) -> IslandLCPAnswer:
    """Build and solve the island's LCP with the energy guard (module docstring).

    ``normal_velocity (K,)`` the pre-step ``J_n v`` (for the restitution bias); ``phi, mu,
    restitution (K,)`` per contact; ``guess`` a warm-start basis; ``energy_slack`` the
    guard's relative slack (default :data:`.contact_law.ENERGY_SLACK`); ``assemble(bias)``
    the LCP ``(A, q)`` of :func:`friction_lcp` built another way (the compiled 3-D step's
    :func:`~.spatial_kernels.pyramid_lcp_kernel`), default :func:`friction_lcp`. After a
    failure ``z`` is None and ``twists`` are zero: the caller's fallback stops the island's
    bodies.
    """
    slack = contact_law.ENERGY_SLACK if energy_slack is None else energy_slack
    k, d = jd.shape[0], jd.shape[1]
    size = (d + 2) * k
    z, failure, iterations, scale, basis, residual = _solve(
        inv_mass, v_star, normal_velocity, jn, jd, phi, mu, restitution, settings, guess, assemble
    )
    guarded = False
    if z is not None and np.any(restitution > 0.0):
        v_try, _ = apply_friction_impulses(inv_mass, v_star, jn, jd, z)
        before = kinetic_energy(inv_mass, v_star)
        if energy_grew(kinetic_energy(inv_mass, v_try), before, slack):
            guarded = True
            z, failure, its, scale, basis, residual = _solve(
                inv_mass,
                v_star,
                normal_velocity,
                jn,
                jd,
                phi,
                mu,
                np.zeros_like(restitution),
                settings,
                guess,
                assemble,
            )
            iterations += its
    if z is None:
        zero = np.zeros_like(v_star)
        return IslandLCPAnswer(
            None,
            zero,
            np.zeros((k, d + 1)),
            np.zeros(k, dtype=bool),
            f"LCP of {size} unknowns failed ({failure}); island stopped",
            size,
            iterations,
            guarded,
            None,
        )
    v, impulses = apply_friction_impulses(inv_mass, v_star, jn, jd, z)
    # sliding: lambda above the LCP tolerance relative to max(1, |q|_inf)
    sliding = z[k + d * k :] > DEFAULT_TOLERANCES.lcp * scale
    return IslandLCPAnswer(z, v, impulses, sliding, "", size, iterations, guarded, basis, residual)


def _solve(
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    normal_velocity: np.ndarray,
    jn: np.ndarray,
    jd: np.ndarray,
    phi: np.ndarray,
    mu: np.ndarray,
    restitution: np.ndarray,
    settings: StepSettings,
    guess: np.ndarray | None,
    assemble: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
) -> tuple[np.ndarray | None, str, int, float, np.ndarray | None, float]:
    """``(z or None, failure message, iterations, max(1, |q|_inf) in the speed unit (m/s),
    final basis or None, the certificate's relative residual)``."""
    bias = contact_bias(
        phi,
        normal_velocity,
        restitution,
        settings.timestep,
        settings.restitution_threshold,
        settings.contact_slop,
    )
    if assemble is None:
        a, q = friction_lcp(inv_mass, v_star, jn, jd, bias, mu)
    else:
        a, q = assemble(bias)
    speed = speed_unit(settings.contact_distance)  # the same LCP at every length
    q = q / speed
    scale = max(1.0, float(np.abs(q).max())) * speed
    if z_zero_solves(q):  # z = 0 solves it up to the rounding of q
        return np.zeros(len(q)), "", 0, scale, np.zeros(len(q), dtype=bool), 0.0
    f = len(q) - len(mu)  # the impulses c_n, beta
    unit = nondimensionalise(a, f)  # the same LCP at every mass (its docstring)
    result = solve_lcp(settings, a, q, guess)
    iterations = int(result.iterations)
    if not result.success:
        message = f"{result.status.value}: {result.message}"
        return None, message, iterations, scale, None, np.inf
    basis = getattr(result, "basis", None)
    residual = float(getattr(result, "relative_residual", 0.0))
    z = np.array(result.z, dtype=float) * speed
    z[:f] *= unit
    return z, "", iterations, scale, basis, residual
