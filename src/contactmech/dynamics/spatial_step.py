"""The Stewart–Trinkle step in space: the planar step's stages with spatial bodies.

The stages are those of :func:`contactmech.dynamics.stewart_trinkle.step` (Algorithm 1 of
the notes, §2.4.2, with the errata), and the island LCP, its solve, energy guard and
impulses are the same code (:mod:`.velocity_lcp`); only the coordinates differ:

1. :func:`free_velocity`: ``v* = v + h (g + f / m)``; the angular velocity by the implicit
   midpoint rule of Euler's equations (:mod:`.euler_equations`), which keeps a free body's
   energy and ``|L|``; the world inverse inertia ``W = diag(I / m, R I^-1 R^T)`` per body;
2. :func:`detect`: contacts with a speculative margin ``h (|v| + |omega| r)`` per body
   (bounding spheres pair the bodies, and a body with a static box or mesh;
   :mod:`.spatial_collision` gives the manifolds);
3. islands (:func:`~.stewart_trinkle.contact_islands`) and one LCP per island with the
   contact rows ``(n, r x n)`` and, per friction direction ``t_j`` of the pyramid of ``d``
   edges, ``(t_j, r x t_j)`` (:func:`contact_rows`);
4. :func:`integrate`: ``x+ = x + h v+`` and ``q+ = exp(h omega+ / 2) q`` (semi-implicit);
5. position post-stabilisation of contacts that started penetrating (the correction LCP of
   :mod:`.stabilization`), its rotation part applied by the exponential map.

Friction (:class:`FrictionModel`, the scene's choice) is the inscribed pyramid of
``friction_edges`` directions (default 8), solved with the island LCP: a slope along an edge
has the exact stick threshold ``mu``, one halfway between two edges ``mu cos(pi / d)`` (the
polygon's inradius); or the exact circular cone, solved per contact inside the NSGS
(:mod:`.spatial_cone`, :mod:`.coulomb_cone`), whose threshold is ``mu`` in every direction.
Either answer is certified and its residual recorded (``StepResult.lcp_residual``): the
cone's natural map for the cone, the LCP certificate's relative residual for the pyramid.

Impulses are reported per contact as ``(c_n, f_t1, f_t2)`` (N s) in the contact frame
``(n, t1, t2)`` of :func:`contactmech.spatial.spatial_tangents`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.dynamics.contact_law import combine_friction, combine_restitution
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.euler_equations import midpoint_rotation, rotate
from contactmech.dynamics.nsgs import IslandMethod
from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialStatic
from contactmech.dynamics.spatial_collision import Placed3, collide_pair, shape_plane
from contactmech.dynamics.spatial_cone import (
    previous_records,
    principal_frames,
    solve_island_cone,
)
from contactmech.dynamics.spatial_convex import Core
from contactmech.dynamics.spatial_kernels import (
    SpatialPack,
    contact_rows_kernel,
    detect_kernel,
    free_velocity_kernel,
    integrate_kernel,
    inverse_mass_kernel,
    pyramid_lcp_kernel,
    state_kernel,
)
from contactmech.dynamics.spatial_kinematic import spatial_path_pose, spatial_path_twist
from contactmech.dynamics.spatial_manifold import Rows
from contactmech.dynamics.stabilization import correct_island
from contactmech.dynamics.stewart_trinkle import (
    IslandKey,
    StepResult,
    contact_islands,
    contact_modes,
    island_key,
)
from contactmech.dynamics.velocity_lcp import (
    friction_directions,
    solve_island_lcp,
)
from contactmech.result import TextEnum
from contactmech.spatial import quaternion_to_matrix, skew, spatial_tangents

__all__ = [
    "DEFAULT_FRICTION_EDGES",
    "FrictionModel",
    "SpatialState",
    "contact_rows",
    "detect",
    "detect_packed",
    "free_velocity",
    "free_velocity_packed",
    "integrate",
    "spatial_step",
]

#: Edges of the friction pyramid unless the scene says otherwise.
DEFAULT_FRICTION_EDGES = 8


@dataclass(frozen=True, eq=False)
class SpatialState:
    """Per-body quantities of one step start: rotations ``R (B, 3, 3)``, world inverse
    inertias ``inv_inertia (B, 3, 3)`` and inverse masses ``inv_mass (B,)``."""

    R: np.ndarray
    inv_inertia: np.ndarray
    inv_mass: np.ndarray

    @classmethod
    def at(cls, bodies: Sequence[SpatialBody], poses: np.ndarray) -> SpatialState:
        rot = np.array([quaternion_to_matrix(p[3:]) for p in poses]).reshape(-1, 3, 3)
        inv_body = [np.zeros((3, 3)) if b.kinematic else b.inverse_inertia for b in bodies]
        inv_world = np.array([r @ i @ r.T for r, i in zip(rot, inv_body, strict=True)])
        inv_mass = np.array([0.0 if b.kinematic else 1.0 / b.mass for b in bodies])
        return cls(rot, inv_world.reshape(-1, 3, 3), inv_mass)

    @classmethod
    def packed(cls, pack: SpatialPack, poses: np.ndarray) -> SpatialState:
        """:meth:`at` by :func:`~.spatial_kernels.state_kernel`."""
        n = len(poses)
        rot, inv_world = np.empty((n, 3, 3)), np.empty((n, 3, 3))
        state_kernel(poses, pack.inv_inertia, rot, inv_world)
        return cls(rot, inv_world, np.where(pack.kinematic, 0.0, 1.0 / pack.mass))

    def block(self, bodies: np.ndarray) -> np.ndarray:
        """The inverse mass matrix ``W (6 b, 6 b)`` of the listed bodies."""
        w = np.zeros((6 * len(bodies), 6 * len(bodies)))
        for s, i in enumerate(bodies.tolist()):
            w[6 * s : 6 * s + 3, 6 * s : 6 * s + 3] = self.inv_mass[i] * np.eye(3)
            w[6 * s + 3 : 6 * s + 6, 6 * s + 3 : 6 * s + 6] = self.inv_inertia[i]
        return w


def free_velocity(
    bodies: Sequence[SpatialBody],
    gravity: np.ndarray,
    h: float,
    state: SpatialState,
    twists: np.ndarray,
    time: float = 0.0,
) -> np.ndarray:
    """``v* (B, 6)``: gravity and applied forces on ``v``, Euler's equations on ``omega``
    (implicit midpoint in the body frame, :func:`~.euler_equations.midpoint_rotation`); a
    kinematic body's prescribed twist over ``[time, time + h]``."""
    out = np.empty_like(twists)
    for i, b in enumerate(bodies):
        if b.kinematic:
            out[i] = 0.0 if b.path is None else spatial_path_twist(b.path, time, h)
            continue
        out[i, :3] = twists[i, :3] + h * (gravity + b.force / b.mass)
        R = state.R[i]
        omega_body = midpoint_rotation(b.inertia, R.T @ twists[i, 3:], R.T @ b.torque, h)
        out[i, 3:] = R @ omega_body
    return out


def free_velocity_packed(
    pack: SpatialPack,
    bodies: Sequence[SpatialBody],
    gravity: np.ndarray,
    h: float,
    state: SpatialState,
    twists: np.ndarray,
    time: float = 0.0,
) -> np.ndarray:
    """:func:`free_velocity` by :func:`~.spatial_kernels.free_velocity_kernel` (the
    kinematic bodies' paths read here)."""
    out = np.empty_like(twists)
    free_velocity_kernel(
        pack.mass, pack.inertia, pack.force, pack.torque, pack.kinematic, gravity, h, state.R,
        twists, out,
    )  # fmt: skip
    for i in np.flatnonzero(pack.kinematic).tolist():
        path = bodies[i].path
        out[i] = 0.0 if path is None else spatial_path_twist(path, time, h)
    return out


def detect(
    bodies: Sequence[SpatialBody],
    statics: Sequence[SpatialStatic],
    state: SpatialState,
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
) -> ContactSet:
    """Every contact at ``poses (B, 7)`` within ``contact_distance`` plus the margins."""
    placed = [Placed3(b.shape, p[:3], r) for b, p, r in zip(bodies, poses, state.R, strict=True)]
    solids = [_placed_static(geo) for geo in statics]
    rows: list[tuple[int, int, int, np.ndarray, np.ndarray, float, float, float]] = []
    for i, (body, pb) in enumerate(zip(bodies, placed, strict=True)):
        for s, geo in enumerate(statics if not body.kinematic else ()):
            reach = contact_distance + margins[i]
            solid = solids[s]
            mu = combine_friction(body.mu, geo.mu)
            e = combine_restitution(body.restitution, geo.restitution)
            for p, n, phi in _static_contacts(pb, geo, solid, reach):
                rows.append((i, -1, s, p, n, phi, mu, e))
    for i in range(len(bodies)):
        for j in range(i + 1, len(bodies)):
            if bodies[i].kinematic and bodies[j].kinematic:
                continue
            reach = contact_distance + margins[i] + margins[j]
            if _apart(placed[i], placed[j], reach):
                continue
            mu = combine_friction(bodies[i].mu, bodies[j].mu)
            e = combine_restitution(bodies[i].restitution, bodies[j].restitution)
            for p, n, phi in _pair_contacts(placed[i], placed[j], reach):
                rows.append((i, j, -1, p, n, phi, mu, e))
    if not rows:
        return ContactSet.empty(dim=3)
    cols = list(zip(*rows, strict=True))
    return ContactSet(
        np.array(cols[0], dtype=int),
        np.array(cols[1], dtype=int),
        np.array(cols[2], dtype=int),
        np.array(cols[3], dtype=float).reshape(-1, 3),
        np.array(cols[4], dtype=float).reshape(-1, 3),
        np.array(cols[5], dtype=float),
        np.array(cols[6], dtype=float),
        np.array(cols[7], dtype=float),
    )


def detect_packed(
    pack: SpatialPack,
    bodies: Sequence[SpatialBody],
    statics: Sequence[SpatialStatic],
    state: SpatialState,
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
) -> ContactSet:
    """:func:`detect` by :func:`~.spatial_kernels.detect_kernel`; the pairs it leaves to
    the Python narrow phase (compounds, static solids) are run here and put in the
    reference's order."""
    n, s_count = len(bodies), len(statics)
    tasks = n * s_count + n * (n - 1) // 2
    rows = np.empty((4 * tasks, 7))
    ints = np.empty((4 * tasks, 3), dtype=np.int64)
    deferred = np.empty((tasks, 2), dtype=np.int64)
    k, t = detect_kernel(
        pack.kind, pack.dims, pack.radius, pack.kinematic, pack.plane, pack.point, pack.normal,
        poses, state.R, margins, float(contact_distance), pack.vertices, pack.face_normals,
        pack.faces, pack.vertex_start, pack.face_start, rows, ints, deferred,
    )  # fmt: skip
    rows, ints = rows[:k], ints[:k]
    if t:
        extra_rows: list[np.ndarray] = []
        extra_ints: list[tuple[int, int, int]] = []
        for i, x in deferred[:t].tolist():
            placed = Placed3(bodies[i].shape, poses[i, :3], state.R[i])
            if x < s_count:
                reach = contact_distance + margins[i]
                found = _static_contacts(placed, statics[x], _placed_static(statics[x]), reach)
                task, other = i * s_count + x, -1
            else:
                j = x - n
                reach = contact_distance + margins[i] + margins[j]
                other_body = Placed3(bodies[j].shape, poses[j, :3], state.R[j])
                found = _pair_contacts(placed, other_body, reach)
                task, other = n * s_count + i * n + j, j
            for p, nrm, phi in found:
                extra_rows.append(np.concatenate([p, nrm, [phi]]))
                extra_ints.append((task, i, other))
        if extra_rows:
            rows = np.concatenate([rows, np.array(extra_rows)])
            ints = np.concatenate([ints, np.array(extra_ints, dtype=np.int64)])
            order = np.argsort(ints[:, 0], kind="stable")
            rows, ints = rows[order], ints[order]
    if not len(rows):
        return ContactSet.empty(dim=3)
    a, b = ints[:, 1], ints[:, 2]
    static = np.where(b < 0, ints[:, 0] - a * s_count, -1)
    col = np.where(b >= 0, b, n + static)
    return ContactSet(
        a.astype(int),
        b.astype(int),
        static.astype(int),
        np.ascontiguousarray(rows[:, :3]),
        np.ascontiguousarray(rows[:, 3:6]),
        np.ascontiguousarray(rows[:, 6]),
        pack.mu[a, col],
        pack.e[a, col],
    )


def _pair_contacts(body_a: Placed3, body_b: Placed3, reach: float) -> Rows:
    """Rows of two placed bodies (normals into ``a``), piece by piece for compounds."""
    return [
        r
        for a in body_a.pieces()
        for b in body_b.pieces()
        if not _apart(a, b, reach)
        for r in collide_pair(a, b, reach)
    ]


def _apart(a: Placed3, b: Placed3, reach: float) -> bool:
    """Whether the bounding spheres of two placed shapes are ``reach`` or more apart."""
    gap = float(np.linalg.norm(a.center - b.center))
    return gap - a.shape.bounding_radius - b.shape.bounding_radius >= reach


def _static_contacts(
    body: Placed3, geo: SpatialStatic, solid: Placed3 | None, reach: float
) -> Rows:
    """Rows of a placed body (each piece of a compound) with one static. A static solid's
    face planes bound the distance to it from below (``max_f n_f . x - d_f`` for a convex
    polytope), so a piece whose bounding sphere lies beyond one of them is skipped."""
    if solid is None:  # a piece whose bounding sphere clears the plane cannot touch it
        return [
            r
            for piece in body.pieces()
            if float(geo.normal @ (piece.center - geo.point)) - piece.shape.bounding_radius < reach
            for r in shape_plane(piece, geo.point, geo.normal, reach)
        ]
    core = Core(solid)
    normals = core.face_normals
    offsets = np.einsum("fk,fk->f", normals, core.vertices[core.faces[:, 0]])
    rows: Rows = []
    for piece in body.pieces():
        if float((normals @ piece.center - offsets).max()) - piece.shape.bounding_radius < reach:
            rows += collide_pair(piece, solid, reach)
    return rows


def _placed_static(geo: SpatialStatic) -> Placed3 | None:
    """A static solid placed for the narrow phase (``None`` for a plane)."""
    if geo.shape is None:
        return None
    return Placed3(geo.shape, geo.point, quaternion_to_matrix(geo.orientation))


def contact_rows(
    contacts: ContactSet, poses: np.ndarray, slots: np.ndarray, n_dof: int, coeffs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Normal rows ``J_n (K, n_dof)`` and direction rows ``J_d (K, d, n_dof)``.

    Body ``i`` occupies entries ``6 slot .. 6 slot + 5`` (``slots (B,)``); body ``a`` of a
    contact gets ``(u, r_a x u)`` for each axis ``u`` (the normal, then the directions ``t_j
    = coeffs[j, 0] t1 + coeffs[j, 1] t2``: the pyramid's :func:`~.velocity_lcp.
    friction_directions`, or ``(t1, t2)`` themselves for the cone), body ``b`` ``(-u, r_b x
    -u)``. ``coeffs (d, 2)`` is computed once per step by the caller.
    """
    k = len(contacts)
    n = contacts.normal
    t1, t2 = spatial_tangents(n) if k else (np.zeros((0, 3)), np.zeros((0, 3)))
    dirs = coeffs[None, :, 0, None] * t1[:, None, :] + coeffs[None, :, 1, None] * t2[:, None, :]
    axes = np.concatenate([n[:, None, :], dirs], axis=1)  # (K, 1 + d, 3)
    rows = np.zeros((k, 1 + len(coeffs), n_dof))
    for c in range(k):
        for body, sign in ((contacts.body_a[c], 1.0), (contacts.body_b[c], -1.0)):
            if body < 0 or slots[body] < 0:
                continue
            r = contacts.point[c] - poses[body, :3]
            col = 6 * slots[body]
            u = sign * axes[c]
            rows[c, :, col : col + 3] = u
            rows[c, :, col + 3 : col + 6] = u @ skew(r).T  # r x u, row by row
    return rows[:, 0] + 0.0, rows[:, 1:] + 0.0


def integrate(poses: np.ndarray, twists: np.ndarray, h: float) -> np.ndarray:
    """``x+ = x + h v+``, ``q+ = exp(h omega+ / 2) q`` (``(B, 7)``)."""
    out = poses.copy()
    out[:, :3] += h * twists[:, :3]
    for i in range(len(poses)):
        out[i, 3:] = rotate(poses[i, 3:], twists[i, 3:], h)
    return out


def _pyramid_lcp(
    jn: np.ndarray, jd: np.ndarray, ends: np.ndarray, w: np.ndarray, vs: np.ndarray, mu: np.ndarray
) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The island LCP ``(A, q)`` for a bias, by :func:`~.spatial_kernels.pyramid_lcp_kernel`
    (the ``assemble`` of :func:`~.velocity_lcp.solve_island_lcp`)."""

    def assemble(bias: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m = (jd.shape[1] + 2) * len(jn)
        a, q = np.empty((m, m)), np.empty(m)
        pyramid_lcp_kernel(jn, jd, ends, w, vs, bias, np.ascontiguousarray(mu, dtype=float), a, q)
        return a, q

    return assemble


class FrictionModel(TextEnum):
    """How a scene in space models Coulomb friction (``friction: {model: ...}``)."""

    PYRAMID = "pyramid"
    """The inscribed pyramid of ``friction_edges`` directions, in the island LCP (Lemke)."""
    CONE = "cone"
    """The exact circular cone, per contact in the NSGS (:mod:`.spatial_cone`)."""


#: The friction directions of each model in ``(t1, t2)`` coordinates ``(d, 2)``.
_DIRECTIONS = {
    FrictionModel.PYRAMID: lambda edges: friction_directions(3, edges),
    FrictionModel.CONE: lambda edges: np.eye(2),
}


def spatial_step(
    bodies: Sequence[SpatialBody],
    statics: Sequence[SpatialStatic],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    friction_edges: int = DEFAULT_FRICTION_EDGES,
    warm_start: Mapping[IslandKey, np.ndarray] | None = None,
    time: float = 0.0,
    friction: FrictionModel | str = FrictionModel.PYRAMID,
    packed: SpatialPack | None = None,
) -> StepResult:
    """Advance ``poses (B, 7)`` and ``twists (B, 6)`` by one step (module docstring).

    ``settings.gravity`` must be 3-D. Returns the planar step's
    :class:`~.stewart_trinkle.StepResult` with spatial arrays (``poses (B, 7)``, ``twists
    (B, 6)``, ``impulses (K, 3)``, ``correction (B, 6)``: translation and rotation vector).
    ``time``: the start of the step (s), where kinematic bodies read their paths.
    ``friction``: the :class:`FrictionModel` (``friction_edges`` counts for the pyramid
    only); ``warm_start`` the previous result's ``bases`` (LCP bases for the pyramid, the
    impulses for the cone). ``packed``: the scene's :func:`~.spatial_kernels.pack_spatial`
    runs the compiled stages of :mod:`.spatial_kernels` (the same step; ``None``, the
    readable stages of this module).
    """
    h = settings.timestep
    model = FrictionModel(friction)
    warm = {} if warm_start is None else warm_start
    gravity = np.asarray(settings.gravity, dtype=float)
    if packed is None:
        state = SpatialState.at(bodies, poses)
        v_star = free_velocity(bodies, gravity, h, state, twists, time)
    else:
        state = SpatialState.packed(packed, poses)
        v_star = free_velocity_packed(packed, bodies, gravity, h, state, twists, time)
    radii = np.array([b.shape.bounding_radius for b in bodies])
    speed = np.maximum(np.linalg.norm(twists[:, :3], axis=1), np.linalg.norm(v_star[:, :3], axis=1))
    spin = np.maximum(np.linalg.norm(twists[:, 3:], axis=1), np.linalg.norm(v_star[:, 3:], axis=1))
    margins = h * (speed + spin * radii)
    if packed is None:
        contacts = detect(bodies, statics, state, poses, margins, settings.contact_distance)
    else:
        contacts = detect_packed(
            packed, bodies, statics, state, poses, margins, settings.contact_distance
        )
    islands = contact_islands(len(bodies), contacts)
    coeffs = _DIRECTIONS[model](friction_edges)
    previous = previous_records(warm) if model is FrictionModel.CONE else None
    v_new = v_star.copy()
    correction = np.zeros((len(bodies), 6))
    impulses = np.zeros((len(contacts), 3))
    sliding = np.zeros(len(contacts), dtype=bool)
    failures: list[str] = []
    bases: dict[IslandKey, np.ndarray] = {}
    size = iterations = guards = 0
    residual = 0.0
    stopped = False
    method = IslandMethod.TRIVIAL
    for island in islands:
        key = island_key(contacts, island)
        slots = -np.ones(len(bodies), dtype=int)
        slots[island.bodies] = np.arange(len(island.bodies))
        sub = contacts.subset(island.contacts)
        ends = np.empty((len(sub), 2), dtype=np.int64)
        if packed is None:
            jn, jd = contact_rows(sub, poses, slots, 6 * len(island.bodies), coeffs)
            w = state.block(island.bodies)
        else:
            jn = np.empty((len(sub), 6 * len(island.bodies)))
            jd = np.empty((len(sub), len(coeffs), 6 * len(island.bodies)))
            contact_rows_kernel(
                sub.body_a, sub.body_b, sub.point, sub.normal, poses, slots, coeffs, jn, jd, ends
            )
            w = np.empty((6 * len(island.bodies),) * 2)
            inverse_mass_kernel(island.bodies, state.inv_mass, state.inv_inertia, w)
        if model is FrictionModel.CONE:
            slot = np.column_stack(
                [slots[sub.body_a], np.where(sub.body_b >= 0, slots[sub.body_b], -1)]
            )
            members = [bodies[i] for i in island.bodies.tolist()]
            frames, w_diag = principal_frames(members, state.R[island.bodies])
            answer, certified = solve_island_cone(
                np.concatenate([jn[:, None], jd], axis=1),
                slot.astype(np.int64),
                frames,
                w_diag,
                v_star[island.bodies],
                twists[island.bodies],
                sub.phi,
                sub.mu,
                sub.restitution,
                settings,
                sub.point,
                np.column_stack([sub.body_a, sub.body_b, sub.static]),
                previous,
            )
            residual = max(residual, certified.residual)
            method = max(method, IslandMethod.NSGS, key=_code)
            island_impulses = answer.impulses
        else:
            vs = v_star[island.bodies].ravel()
            vn = jn @ twists[island.bodies].ravel()
            answer = solve_island_lcp(
                w,
                vs,
                vn,
                jn,
                jd,
                sub.phi,
                sub.mu,
                sub.restitution,
                settings,
                warm.get(key),
                assemble=None if packed is None else _pyramid_lcp(jn, jd, ends, w, vs, sub.mu),
            )
            if answer.z is not None and answer.z.any():
                method = max(method, IslandMethod.LEMKE, key=_code)
            residual = max(residual, answer.residual)
            island_impulses = np.column_stack(
                [answer.impulses[:, 0], answer.impulses[:, 1:] @ coeffs]
            )
        size = max(size, answer.size)
        iterations += answer.iterations
        guards += answer.energy_guard
        if answer.failure:
            failures.append(answer.failure)
        if answer.z is None:
            stopped = True
            v_new[island.bodies] = 0.0
            continue
        if answer.basis is not None:
            bases[key] = answer.basis
        v_island = answer.twists
        v_new[island.bodies] = v_island.reshape(-1, 6)
        impulses[island.contacts] = island_impulses
        sliding[island.contacts] = answer.sliding
        failure = _stabilize(w, jn, sub.phi, v_island, settings, correction, island.bodies)
        if failure:
            failures.append(failure)
    if packed is None:
        new_poses = integrate(poses, v_new, h)
    else:
        new_poses = np.empty_like(poses)
        integrate_kernel(poses, v_new, h, correction, new_poses)
    for i, b in enumerate(bodies):  # kinematic bodies land exactly on their paths
        if b.kinematic and b.path is not None:
            new_poses[i] = spatial_path_pose(b.path, time + h)
    if packed is None:
        for i in np.flatnonzero(np.abs(correction).max(axis=1) > 0.0).tolist():
            new_poses[i, :3] += correction[i, :3]
            new_poses[i, 3:] = rotate(new_poses[i, 3:], correction[i, 3:], 1.0)
    return StepResult(
        poses=new_poses,
        twists=v_new,
        contacts=contacts,
        impulses=impulses,
        modes=contact_modes(impulses, sliding),
        lcp_failures=len(failures),
        messages=tuple(failures),
        islands=len(islands),
        lcp_size=size,
        lcp_iterations=iterations,
        energy_guards=guards,
        correction=correction,
        bases=bases,
        lcp_residual=np.inf if stopped else residual,
        lcp_method=method.value,
    )


def _code(method: IslandMethod) -> int:
    """The order of :class:`~.nsgs.IslandMethod` (a step reports its largest)."""
    return method.code


def _stabilize(
    w: np.ndarray,
    jn: np.ndarray,
    phi: np.ndarray,
    v_island: np.ndarray,
    settings: StepSettings,
    correction: np.ndarray,
    bodies: np.ndarray,
) -> str:
    """The position correction of :mod:`.stabilization` for one island (into ``correction``:
    translation and rotation vector per body); a failure message or ``""``."""
    dq, problem = correct_island(w, jn, phi, v_island, settings)
    if dq is not None:
        correction[bodies] = dq.reshape(-1, 6)
    return problem or ""
