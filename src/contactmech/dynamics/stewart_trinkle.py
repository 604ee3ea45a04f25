"""Stewart–Trinkle time stepping: the velocity-level LCP with impulses (notes §2.4.2, errata).

One step of length ``h`` (Algorithm 1 of the notes), each stage one function of this module,
called in order by :func:`step`:

1. :func:`free_velocity`: ``v* = v + h W f_e``;
2. :func:`detect`: contacts at ``q`` with a speculative margin;
3. :func:`contact_islands`, then ``_solve_island`` per island: build its LCP, solve it
   (energy guard, failure fallback) -> :class:`IslandSolution`; :func:`gather` scatters the
   answers into ``v+``;
4. :func:`integrate`: ``q+ = q + h v+`` (semi-implicit Euler, as the errata require; the
   printed ``q + h v`` lets bodies sink);
5. :func:`~contactmech.dynamics.stabilization.stabilize_positions`: contacts that started the
   step penetrating are pushed out at the position level (Cline and Pai 2003), adding no
   kinetic energy.

LCP of one island with ``K`` contacts (errata §2.4; impulses as unknowns). With ``W = M^-1``
(``M = diag(m, m, I)`` per body), free velocity ``v* = v + h W f_e``, normal rows ``J_n
(K, n)``, friction directions ``D = [t_k, -t_k]`` (``2K`` rows, exact in the plane), ``E``
the ``2K x K`` block of ones, unknowns ``z = (c_n, beta, lambda)``::

    | J_n W J_nᵀ   J_n W Dᵀ   0 |       | J_n v* + b |
    | D W J_nᵀ     D W Dᵀ     E | z  +  | D v*       |   >= 0  ⊥  z >= 0
    | diag(mu)     -Eᵀ        0 |       | 0          |

then ``v+ = v* + W (J_nᵀ c_n + Dᵀ beta)``. ``lambda`` is the sliding speed of each contact.
When every entry of the right-hand side is ``>= -ROUNDING_SLACK max(1, |q|_inf)``
(:func:`.contact_law.z_zero_solves`) the
answer is ``z = 0`` (no solver call; the island's bodies fly free this step).
The contact rows come from :func:`contactmech.contact.planar_jacobian` (columns ``(n, t)``):
body ``a`` of a contact gets ``J(p, n, c_a)``, body ``b`` gets ``J(p, -n, c_b)``, so
``J_n v`` is the relative normal velocity (``> 0`` separating).
Dimension seam: only the friction rows are planar. ``D`` holds the two tangential directions
``+-t`` of each contact, the generators of the hard cone at ``dim = 2``
(:mod:`contactmech.cone_models`); a 3-D step replaces them by the ``m`` tangential columns of
the ``dim = 3`` cone (``E`` becomes ``m K x K``) and keeps everything else: the normal rows and
their bias (:mod:`.contact_law`), the complementarity structure, the ``auto`` policy of
:mod:`contactmech.lcp.policy` (which never looks at the dimension) and the position
correction of :mod:`.stabilization`.

Normal-row bias ``b`` (per contact, signed distance ``phi``, pre-step normal velocity
``v_n = J_n v``, approach speed ``u = -v_n``):

* resting or slow contacts: ``b = phi / h`` for ``phi >= 0`` (the gap may close in this step
  but not be crossed: no penetration, and a body resting at ``phi = 0`` gets exactly ``v+_n =
  0``, so it cannot creep), and ``b = 0`` for ``phi < 0``: the velocity rows only stop the
  approach and never push bodies out of a penetration (a Baumgarte term ``beta phi / h``
  here would turn penetration into kinetic energy: a box started 1 cm inside the floor
  jumped 0.2 m); the position stage removes penetrations instead; a gap within
  :func:`~.contact_law.contact_slop` (1e-5 of the contact distance: 1 nm at the default)
  counts as touching, ``b = 0`` (why: there), and a gap between one and two slops gets the
  ramp ``b = 2 (phi - slop) / h`` (the bias is continuous in ``phi``);
* impacts (restitution ``e > 0``, ``u`` above the restitution threshold and ``phi <= u h``, so
  the gap closes within the step): ``b = -e u`` (Newton's law ``v+_n >= e u``; the errata's
  ``eps J_n v`` term), also when ``phi < 0``. Restitution is applied only at impacts, never
  to resting contacts (which would jitter).

Energy guard: Newton's restitution law combined with Coulomb friction can *add* kinetic
energy (Kane and Levinson's example; Stronge, *Impact Mechanics*, §5). When an island's
impulses would raise its kinetic energy above that of the free velocity ``v*``, the island is
solved again with ``e = 0``; with a bias ``b >= 0`` the impulses are provably dissipative
(``c^T J v+ = -c_n b - mu lambda c_n <= 0``). Such re-solves are counted.

Islands: bodies connected through body-body contacts share one LCP; static geometry does not
connect. A failed LCP (``success`` false) is counted and its message kept in the step result
(:func:`~contactmech.dynamics.simulate.simulate` totals them; the CLI warns and ``--strict``
exits 1); the fallback stops the island's bodies for that step (``v+ = 0``, positions still
post-stabilised), which adds neither energy nor penetration; the next step starts afresh.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from contactmech.dynamics import contact_law
from contactmech.dynamics.bodies import Body, StaticGeometry
from contactmech.dynamics.detection import ContactSet, detect_contacts
from contactmech.dynamics.kinematic import inverse_masses, kinematic_twists
from contactmech.dynamics.nsgs import (
    IslandMethod,
    delassus_blocks,
    natural_residual,
    sparse_rows,
)
from contactmech.dynamics.point_mass import ContactMode
from contactmech.dynamics.settings import (
    BAUMGARTE,
    RESTITUTION_THRESHOLD,
    StepSettings,
)
from contactmech.dynamics.stabilization import stabilize_positions
from contactmech.dynamics.velocity_lcp import (
    apply_friction_impulses,
    contact_bias,
    friction_lcp,
    solve_island_lcp,
)
from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum
from contactmech.spatial import cross2, rot2

__all__ = [
    "BAUMGARTE",
    "RESTITUTION_THRESHOLD",
    "Island",
    "IslandSolution",
    "StepMethod",
    "StepResult",
    "StepSettings",
    "StepStatus",
    "SteppingResult",
    "apply_impulses",
    "contact_bias",
    "contact_islands",
    "contact_rows",
    "external_wrenches",
    "free_velocity",
    "integrate",
    "island_key",
    "island_residual",
    "lcp_matrices",
    "step",
]

#: Relative slack of the energy guard (:data:`.contact_law.ENERGY_SLACK`; read at each step,
#: so a test may change it here).
ENERGY_SLACK = contact_law.ENERGY_SLACK


@dataclass(frozen=True, eq=False)
class Island:
    """Bodies ``(b,)`` and contact indices ``(k,)`` of one connected component."""

    bodies: np.ndarray
    contacts: np.ndarray


@dataclass(frozen=True, eq=False)
class IslandSolution:
    """The velocity-level answer of one island (stage 3 of :func:`step`).

    ``island``; ``twists (b, 3)`` after the contact impulses (zero after a failure);
    ``impulses (k, 2)`` net ``(c_n, f_t)``; ``sliding (k,)``; ``normal_rows (k, 3 b)`` the
    rows ``J_n`` of the island's contacts; ``failure`` the solver's message ("" if solved);
    ``lcp_size`` and ``iterations`` of the LCPs solved; ``energy_guard`` whether the island
    was solved again without restitution; ``basis`` the final complementary basis of its
    LCP (the warm start of the next step), or None; ``residual`` the answer's
    :func:`~.nsgs.natural_residual` (the measure the compiled step records; ``inf`` after a
    failure) and ``method`` the :class:`~.nsgs.IslandMethod` that answered.
    """

    island: Island
    twists: np.ndarray
    impulses: np.ndarray
    sliding: np.ndarray
    normal_rows: np.ndarray
    failure: str = ""
    lcp_size: int = 0
    iterations: int = 0
    energy_guard: bool = False
    basis: np.ndarray | None = None
    residual: float = 0.0
    method: IslandMethod = IslandMethod.TRIVIAL


class StepStatus(Status):
    """How a time step (or a simulation, :class:`~contactmech.dynamics.Trajectory`) ended."""

    SOLVED = "solved"
    """Every island's LCP was solved and re-checked."""
    LCP_FAILED = "lcp_failed"
    """Some LCP failed; its island took the safe fallback (``messages`` say which)."""
    DIVERGED = "diverged"
    """A run's state ran away (:mod:`.run_checks`)."""
    PENETRATED = "penetrated"
    """A run's arm went deeper than half a link radius into a contact (:mod:`.run_checks`)."""
    OFF_PATH = "off_path"
    """A run's kinematic body could not follow its path (:mod:`.run_checks`)."""


class StepMethod(TextEnum):
    """The ``method`` of a step or a simulation."""

    STEWART_TRINKLE = "stewart_trinkle"
    """The velocity-level LCP time step of Stewart & Trinkle (1996)."""


class SteppingResult(SolverResult):
    """The result core shared by one step (:class:`StepResult`) and a whole run
    (:class:`~contactmech.dynamics.simulate.Trajectory`), derived from their ``lcp_failures``
    and ``messages``; each adds its own ``iterations``."""

    __slots__ = ()
    lcp_failures: int
    messages: tuple[str, ...]

    @property
    def status(self) -> StepStatus:
        """``SOLVED`` without LCP failures, else ``LCP_FAILED``."""
        return StepStatus.SOLVED if self.lcp_failures == 0 else StepStatus.LCP_FAILED

    @property
    def message(self) -> str:
        """``messages`` (overlap warning, LCP failures) joined by ``; `` (``""`` if none)."""
        return "; ".join(self.messages)

    @property
    def residual(self) -> float:
        """NaN: every LCP re-checks its own certificate (failures are counted instead)."""
        return NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """NaN: no threshold of the stepper's own."""
        return NOT_APPLICABLE

    @property
    def method(self) -> StepMethod:
        """:attr:`StepMethod.STEWART_TRINKLE`."""
        return StepMethod.STEWART_TRINKLE


@dataclass(frozen=True, eq=False, kw_only=True)
class StepResult(SteppingResult):
    """Outcome of one step.

    ``poses``/``twists`` ``(B, 3)`` after the step; ``contacts`` detected at the start;
    ``impulses (K, 2)`` net contact impulses ``(c_n, beta_+ - beta_-)`` in N s along
    ``(n, t)``; ``modes`` per contact; ``lcp_failures`` and their ``messages``; ``islands``;
    ``lcp_size`` the largest LCP solved; ``lcp_iterations`` summed over islands;
    ``energy_guards`` islands re-solved without restitution by the energy guard;
    ``correction (B, 3)`` the pose change of the position post-stabilisation (included in
    ``poses``; :mod:`.stabilization`); ``bases`` the final LCP basis of each island keyed
    by :func:`island_key`, to pass as ``warm_start`` to the next step; ``lcp_residual`` the
    largest certified residual of its islands' answers (``inf`` after a failure) and
    ``lcp_method`` the :class:`~.nsgs.IslandMethod` name of its largest, where the step
    reports them (None from a step that does not). The core of
    :mod:`contactmech.result` (``status``, ``message``, ``iterations`` = ``lcp_iterations``,
    ``residual``/``tolerance`` NaN, ``method``) is derived from these fields.
    """

    poses: np.ndarray
    twists: np.ndarray
    contacts: ContactSet
    impulses: np.ndarray
    modes: tuple[ContactMode, ...]
    lcp_failures: int
    messages: tuple[str, ...] = field(default=())
    islands: int = 0
    lcp_size: int = 0
    lcp_iterations: int = 0
    energy_guards: int = 0
    correction: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    bases: Mapping[IslandKey, np.ndarray] = field(default_factory=dict)
    lcp_residual: float | None = None
    lcp_method: str | None = None

    @property
    def iterations(self) -> int:
        """The LCP iterations summed over islands (``lcp_iterations``)."""
        return self.lcp_iterations


def external_wrenches(bodies: Sequence[Body], poses: np.ndarray, gravity: np.ndarray) -> np.ndarray:
    """Wrenches ``(B, 3)`` of gravity, applied forces and torques about the centroids.

    A force ``f`` at body point ``p`` gives the torque ``(R(theta) p) x f``.
    """
    out = np.zeros((len(bodies), 3))
    for i, body in enumerate(bodies):
        arm = rot2(float(poses[i, 2])) @ body.force_point
        out[i, :2] = body.mass * gravity + body.force
        out[i, 2] = body.torque + float(cross2(arm, body.force))
    return out


def contact_rows(
    contacts: ContactSet, poses: np.ndarray, slots: np.ndarray, n_dof: int
) -> tuple[np.ndarray, np.ndarray]:
    """Normal and tangent rows ``J_n, J_t`` ``(K, n_dof)`` of the contacts.

    ``slots (B,)`` gives each body's position in the island's velocity vector (``-1`` if
    absent); body ``i`` occupies entries ``3 slot .. 3 slot + 2``. Body ``a`` of a contact
    gets the columns of :func:`~contactmech.contact.planar_jacobian` ``(p, n, c_a)``:
    ``(n, r_a x n)`` and ``(t, r_a x t)`` with ``t = (-n_y, n_x)``, ``r_a = p - c_a``; body
    ``b`` gets those of ``(p, -n, c_b)``, i.e. ``(-n, r_b x -n)`` and ``(-t, r_b x -t)``.
    """
    k = len(contacts)
    jn = np.zeros((k, n_dof))
    jt = np.zeros((k, n_dof))
    n = contacts.normal
    t = np.column_stack([-n[:, 1], n[:, 0]])
    rows = np.arange(k)
    for bodies, sign in ((contacts.body_a, 1.0), (contacts.body_b, -1.0)):
        has = bodies >= 0
        r = contacts.point[has] - poses[bodies[has], :2]
        col = 3 * slots[bodies[has]]
        for out, axis in ((jn, sign * n[has]), (jt, sign * t[has])):
            out[rows[has], col] = axis[:, 0]
            out[rows[has], col + 1] = axis[:, 1]
            out[rows[has], col + 2] = cross2(r, axis)
    return jn + 0.0, jt + 0.0


def lcp_matrices(
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    jn: np.ndarray,
    jt: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The Stewart–Trinkle LCP ``(A (4K, 4K), q (4K,))`` of the module docstring.

    ``inv_mass (n,)`` diagonal of ``W``; ``v_star (n,)``; ``jn, jt (K, n)``; ``bias, mu (K,)``.
    Unknowns ``z = (c_n (K), beta (2K) interleaved +t/-t per contact, lambda (K))``.

    Point mass on the ground (m = 1, h = 0.01, mu = 0.5, v = (1, 0); the answer is derived in
    ``tests/lcp/test_lcp_methods.py``):

    >>> a, q = lcp_matrices(np.ones(2), np.array([1.0, -0.0981]), np.array([[0.0, 1.0]]),
    ...                     np.array([[1.0, 0.0]]), np.zeros(1), np.array([0.5]))
    >>> a
    array([[ 1. ,  0. ,  0. ,  0. ],
           [ 0. ,  1. , -1. ,  1. ],
           [ 0. , -1. ,  1. ,  1. ],
           [ 0.5, -1. , -1. ,  0. ]])
    >>> q.tolist()
    [-0.0981, 1.0, -1.0, 0.0]
    """
    return friction_lcp(inv_mass, v_star, jn, planar_directions(jt), bias, mu)


def apply_impulses(
    inv_mass: np.ndarray, v_star: np.ndarray, jn: np.ndarray, jt: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``v+ = v* + W (J_nᵀ c_n + Dᵀ beta)`` and the net impulses ``(K, 2)`` ``(c_n, f_t)``."""
    v, impulses = apply_friction_impulses(inv_mass, v_star, jn, planar_directions(jt), z)
    return v, net_planar(impulses)


def planar_directions(jt: np.ndarray) -> np.ndarray:
    """The friction-direction rows ``(K, 2, n)`` ``(+J_t, -J_t)`` of planar contacts (the
    exact 2-edge cone) for :mod:`.velocity_lcp`."""
    return np.stack([jt, -jt], axis=1)


def net_planar(impulses: np.ndarray) -> np.ndarray:
    """Net planar impulses ``(K, 2)`` ``(c_n, beta_+ - beta_-)`` from ``(c_n, beta_+, beta_-)``."""
    return np.column_stack([impulses[:, 0], impulses[:, 1] - impulses[:, 2]])


def contact_islands(n_bodies: int, contacts: ContactSet) -> list[Island]:
    """Connected components of the contact graph (union-find), one per set of touching bodies.

    Only bodies with at least one contact appear; static geometry does not join islands.
    """
    parent = list(range(n_bodies))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in zip(contacts.body_a.tolist(), contacts.body_b.tolist(), strict=True):
        if b >= 0:
            ra, rb = root(a), root(b)
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
    groups: dict[int, list[int]] = {}
    for c, a in enumerate(contacts.body_a.tolist()):
        groups.setdefault(root(a), []).append(c)
    islands = []
    for members in groups.values():
        idx = np.array(members)
        bodies = np.union1d(contacts.body_a[idx], contacts.body_b[idx])
        islands.append(Island(bodies[bodies >= 0], idx))
    return islands


def free_velocity(
    bodies: Sequence[Body],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    time: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Inverse masses ``W (B, 3)`` and the free velocity ``v* = v + h W f_e`` ``(B, 3)``.

    A kinematic body (:mod:`.kinematic`) has ``W = 0`` and ``v*`` its prescribed twist over
    ``[time, time + h]``."""
    inv_mass = inverse_masses(bodies)
    gravity = np.asarray(settings.gravity, dtype=float)
    f_e = external_wrenches(bodies, poses, gravity)
    v_star = twists + settings.timestep * inv_mass * f_e
    kinematic, prescribed = kinematic_twists(bodies, poses, time, settings.timestep)
    if kinematic.any():
        v_star[kinematic] = prescribed[kinematic]
    return inv_mass, v_star


def detect(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    v_star: np.ndarray,
) -> ContactSet:
    """Contacts at ``poses`` with a speculative margin per body: how far it can move in
    this step, ``h (max(|v|, |v*|) + max(|omega|, |omega*|) r)`` (``r`` its bounding radius)."""
    radii = np.array([b.shape.radius for b in bodies])
    speed = np.maximum(np.hypot(twists[:, 0], twists[:, 1]), np.hypot(v_star[:, 0], v_star[:, 1]))
    spin = np.maximum(np.abs(twists[:, 2]), np.abs(v_star[:, 2]))
    margins = settings.timestep * (speed + spin * radii)
    return detect_contacts(bodies, statics, poses, margins, settings.contact_distance)


#: Identifies an island's LCP across steps: ``(body_a, body_b, static)`` of each contact.
IslandKey = tuple[tuple[int, int, int], ...]


def island_key(contacts: ContactSet, island: Island) -> IslandKey:
    """The warm-start key of an island: its contacts' body pairs (and static index), in order.

    Two steps with the same key have LCPs of the same size and meaning, so the basis of one
    is a good first guess for the other (a resting or sliding contact keeps its mode).
    """
    idx = island.contacts
    return tuple(
        zip(
            contacts.body_a[idx].tolist(),
            contacts.body_b[idx].tolist(),
            contacts.static[idx].tolist(),
            strict=True,
        )
    )


def _solve_island(
    island: Island,
    contacts: ContactSet,
    poses: np.ndarray,
    twists: np.ndarray,
    v_star: np.ndarray,
    inv_mass: np.ndarray,
    settings: StepSettings,
    guess: np.ndarray | None = None,
) -> IslandSolution:
    """Build and solve one island's LCP (with the energy guard); on failure stop its bodies.

    ``guess`` is a warm-start basis ``(4 k,)`` for the LCP (or None)."""
    n_bodies = len(poses)
    slots = -np.ones(n_bodies, dtype=int)
    slots[island.bodies] = np.arange(len(island.bodies))
    sub = contacts.subset(island.contacts)
    jn, jt = contact_rows(sub, poses, slots, 3 * len(island.bodies))
    w = inv_mass[island.bodies].ravel()
    vn = jn @ twists[island.bodies].ravel()
    vs = v_star[island.bodies].ravel()
    answer = solve_island_lcp(
        w,
        vs,
        vn,
        jn,
        planar_directions(jt),
        sub.phi,
        sub.mu,
        sub.restitution,
        settings,
        guess,
        energy_slack=ENERGY_SLACK,
    )
    impulses = net_planar(answer.impulses)
    twists_new = answer.twists.reshape(-1, 3)
    residual, method = np.inf, IslandMethod.LEMKE
    if answer.z is not None:
        e = np.zeros_like(sub.restitution) if answer.energy_guard else sub.restitution
        bias = contact_bias(
            sub.phi,
            vn,
            e,
            settings.timestep,
            settings.restitution_threshold,
            settings.contact_slop,
        )
        residual, method = island_residual(
            sub, poses, slots, w.reshape(-1, 3), vs.reshape(-1, 3), bias, impulses
        )
    return IslandSolution(
        island,
        twists_new,
        impulses,
        answer.sliding,
        jn,
        answer.failure,
        answer.size,
        answer.iterations,
        answer.energy_guard,
        answer.basis,
        residual,
        method,
    )


def island_residual(
    contacts: ContactSet,
    poses: np.ndarray,
    slots: np.ndarray,
    inv_mass: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    impulses: np.ndarray,
) -> tuple[float, IslandMethod]:
    """The :func:`~.nsgs.natural_residual` of an island's answer ``impulses (k, 2)`` (net
    ``(c_n, f_t)``) and the method it counts as, as the compiled step records them: no
    normal impulse is the trivial answer (residual 0), else Lemke's. ``contacts`` the
    island's, ``poses (B, 3)``, ``slots (B,)`` each body's place in the island (-1: not in
    it), ``inv_mass, v_star (b, 3)`` and ``bias (k,)`` of the LCP that was solved."""
    if not np.any(impulses[:, 0] > 0.0):
        return 0.0, IslandMethod.TRIVIAL
    jac, slot = sparse_rows(contacts, poses, slots)
    w = np.ascontiguousarray(inv_mass, dtype=float)
    vs = np.ascontiguousarray(v_star, dtype=float)
    g = np.empty((len(contacts), 3))
    delassus_blocks(jac, slot, w, g)
    rho = natural_residual(
        jac,
        slot,
        w,
        vs,
        np.ascontiguousarray(bias, dtype=float),
        np.ascontiguousarray(contacts.mu, dtype=float),
        np.ascontiguousarray(impulses, dtype=float),
        g,
        np.empty_like(vs),
    )
    return float(rho), IslandMethod.LEMKE


def gather(
    v_star: np.ndarray, n_contacts: int, solutions: Sequence[IslandSolution]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Scatter the islands' answers: twists ``(B, 3)`` (``v*`` for bodies without contacts),
    impulses ``(K, 2)`` and sliding flags ``(K,)``."""
    twists = v_star.copy()
    impulses = np.zeros((n_contacts, 2))
    sliding = np.zeros(n_contacts, dtype=bool)
    for s in solutions:
        twists[s.island.bodies] = s.twists
        impulses[s.island.contacts] = s.impulses
        sliding[s.island.contacts] = s.sliding
    return twists, impulses, sliding


def integrate(poses: np.ndarray, twists: np.ndarray, h: float) -> np.ndarray:
    """Semi-implicit Euler: ``q+ = q + h v+`` ``(B, 3)`` (errata §2.4)."""
    return poses + h * twists


def contact_modes(impulses: np.ndarray, sliding: np.ndarray) -> tuple[ContactMode, ...]:
    """Separating (no normal impulse), sliding (``lambda > 0``) or sticking, per contact."""
    return tuple(
        ContactMode.SEPARATING if cn <= 0.0 else ContactMode.SLIDING if s else ContactMode.STICKING
        for cn, s in zip(impulses[:, 0].tolist(), sliding.tolist(), strict=True)
    )


def step(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    warm_start: Mapping[IslandKey, np.ndarray] | None = None,
    time: float = 0.0,
) -> StepResult:
    """Advance ``poses, twists (B, 3)`` by one Stewart–Trinkle step (module docstring).

    ``warm_start``: the ``bases`` of the previous step's result (optional; it changes the
    pivots, not the answer). ``time``: the start of the step (s), where kinematic bodies
    read their paths.
    """
    warm = {} if warm_start is None else warm_start
    inv_mass, v_star = free_velocity(bodies, settings, poses, twists, time)
    contacts = detect(bodies, statics, settings, poses, twists, v_star)
    islands = contact_islands(len(bodies), contacts)
    keys = [island_key(contacts, island) for island in islands]
    solutions = [
        _solve_island(island, contacts, poses, twists, v_star, inv_mass, settings, warm.get(key))
        for island, key in zip(islands, keys, strict=True)
    ]
    v_new, impulses, sliding = gather(v_star, len(contacts), solutions)
    rows = [(s.island.bodies, s.island.contacts, s.normal_rows) for s in solutions]
    correction, failed = stabilize_positions(v_new, inv_mass, contacts, rows, settings)
    new_poses = integrate(poses, v_new, settings.timestep) + correction
    failures = tuple(s.failure for s in solutions if s.failure) + failed
    return StepResult(
        poses=new_poses,
        twists=v_new,
        contacts=contacts,
        impulses=impulses,
        modes=contact_modes(impulses, sliding),
        lcp_failures=len(failures),
        messages=failures,
        islands=len(islands),
        lcp_size=max((s.lcp_size for s in solutions), default=0),
        lcp_iterations=sum(s.iterations for s in solutions),
        energy_guards=sum(s.energy_guard for s in solutions),
        correction=correction,
        bases={key: s.basis for key, s in zip(keys, solutions, strict=True) if s.basis is not None},
        lcp_residual=max((s.residual for s in solutions), default=0.0),
        lcp_method=max(
            (s.method for s in solutions), key=lambda m: m.code, default=IslandMethod.TRIVIAL
        ).value,
    )
