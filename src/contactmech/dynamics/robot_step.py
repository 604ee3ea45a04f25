"""The Stewart–Trinkle step with generalized coordinates: free bodies and planar arms (notes §2.4.2
in generalized coordinates; docs/errata.md §2.4.2).

The system velocity is the free bodies' twists ``(v_x, v_y, omega)`` followed by each arm's
joint rates ``q_d (n_r,)``; the mass matrix is block diagonal, ``diag(m, m, I)`` per body and
the arm's ``M(q)`` (:meth:`~contactmech.dynamics.arm.PlanarArm.mass_matrix`) per arm. One step
of length ``h`` (the stages of :func:`~contactmech.dynamics.stewart_trinkle.step`):

1. free velocity: bodies ``v* = v + h W f_e``; arms ``q_d* = q_d + h M^-1 (tau - C q_d - g)``
   with ``tau`` held over the step (the caller clips it to the torque limits);
2. detection at the start of the step (:mod:`.robot_contacts`): links against bodies, static
   geometry and other arms' links, plus the joint limits within reach of this step;
3. islands (bodies and arms joined by contacts) and one LCP per island, *the same LCP* as
   for free bodies (:func:`~contactmech.dynamics.stewart_trinkle.lcp_matrices`, bias,
   restitution, energy guard, warm starts, failure fallback). A contact row of a point ``p``
   on link ``i`` along a direction ``d`` (``n`` or ``t``, signed as for bodies) is
   ``d^T J_p(q)`` with ``J_p`` from :meth:`~contactmech.dynamics.arm.PlanarArm.point_jacobian`;
4. ``q+ = q + h q_d+`` and the bodies' ``p+ = p + h v+`` (semi-implicit Euler);
5. position post-stabilisation of the rows that started penetrating (Cline and Pai; the
   correction LCP of :mod:`.stabilization`), moving joint angles and body poses only.

Dense mass blocks: the LCP code takes a diagonal ``W``. With the Cholesky factor ``M = L L^T``
of an arm, the scaled rates ``u = L^T q_d`` have unit mass: a row ``j`` in ``q_d`` becomes
``j L^-T`` in ``u``, so ``J M^-1 J^T = (J L^-T)(J L^-T)^T`` and ``u^T u / 2`` is the arm's
kinetic energy. The arm's block thus enters the unchanged LCP and correction code with
``W = 1``; ``q_d+ = L^-T u+`` and the correction ``dq = L^-T du = M^-1 J^T x``.

Joint limits (``lower <= q_j <= upper``) are unilateral rows of the same LCP: ``phi = q_j -
lower`` with row ``e_j^T`` (upper: ``upper - q_j``, ``-e_j^T``), frictionless and without
restitution (an inelastic stop), active when the limit is within this step's reach
``h max(|q_d_j|, |q_d*_j|)`` plus the contact distance; a limit crossed is corrected at the
position level like a penetration.

Contacts that no joint motion can move along their normal are dropped (no impulse can act on
them): the circle of a capsule at the fixed base touching the floor is one (its normal passes
through the base joint), :data:`~.robot_row_kernels.DEGENERATE_ROW`.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> from contactmech.dynamics.settings import StepSettings
>>> arm = PlanarArm("p", links=(Link(1.0, 1.0),))
>>> out = step_robots((), (), [arm], StepSettings(0.01), np.zeros((0, 3)), np.zeros((0, 3)),
...                   [np.zeros(1)], [np.zeros(1)], [np.zeros(1)])
>>> round(float(out.joint_velocities[0][0]), 6)  # -h m g (l/2) / (I_c + m l^2 / 4)
-0.147058
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.constants import SPEED_OF_LIGHT
from contactmech.dynamics.arm import PlanarArm, arm_free_kernel
from contactmech.dynamics.bodies import Body, StaticGeometry
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.detection_kernels import PackedGeometry
from contactmech.dynamics.robot_contacts import (
    LinkGeometry,
    detect_with_robots,
    element_margins,
    element_poses,
    link_geometry,
)
from contactmech.dynamics.robot_row_kernels import DEGENERATE_ROW
from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.stabilization import correct_island
from contactmech.dynamics.stewart_trinkle import (
    ENERGY_SLACK,
    IslandKey,
    StepResult,
    contact_modes,
    free_velocity,
    net_planar,
    planar_directions,
)
from contactmech.dynamics.velocity_lcp import solve_island_lcp
from contactmech.errors import InputError
from contactmech.spatial import cross2

if TYPE_CHECKING:
    from contactmech.dynamics.controller import Controller

__all__ = ["Robot", "RobotStepResult", "arm_free_velocity", "check_robot_scales", "step_robots"]


@dataclass(frozen=True, eq=False)
class Robot:
    """An arm in a scene and the controller that drives it (``None``: zero torques).

    The simulator calls ``controller(state)`` every ``controller.period`` steps with the
    measured :class:`~contactmech.dynamics.controller.RobotState` and holds the torques, clipped to
    ``arm.torque_limits``, until the next call; a controller with a ``reset()`` method gets it
    called when a simulation starts.
    """

    arm: PlanarArm
    controller: Controller | None = None

    @property
    def name(self) -> str:
        """The arm's name."""
        return self.arm.name


def check_robot_scales(robots: Sequence[Robot]) -> None:
    """Refuse arms whose joint rates move a point faster than light (the same guard as for
    bodies: float64 mechanics means nothing there, and the products overflow), naming the
    robot and the field."""
    for robot in robots:
        arm = robot.arm
        assert arm.qd0 is not None
        reach = float(np.cumsum(arm.lengths[::-1])[::-1] @ np.abs(arm.qd0))
        if not reach <= SPEED_OF_LIGHT:
            raise InputError(
                "joint_velocities",
                arm.qd0.tolist(),
                "makes a point of the arm faster than light",
                f"robot '{arm.name}'",
            )


@dataclass(frozen=True, eq=False, kw_only=True)
class RobotStepResult(StepResult):
    """A :class:`~contactmech.dynamics.stewart_trinkle.StepResult` with arms.

    ``contacts``/``impulses``/``modes`` cover every contact (element numbering of
    :mod:`.robot_contacts`: index ``>= B`` is link element ``index - B``);
    ``joint_angles``/``joint_velocities``: per arm ``(n_r,)`` after the step;
    ``link_forces``: per arm ``(n_r, 2)`` the world-frame force of the contacts on each link,
    impulse / ``h``; ``limit_impulses``: per arm ``(n_r,)`` the joint-limit impulses (N m s,
    positive pushing ``q_j`` up); ``geometry``: the link elements.
    """

    joint_angles: tuple[np.ndarray, ...]
    joint_velocities: tuple[np.ndarray, ...]
    link_forces: tuple[np.ndarray, ...]
    limit_impulses: tuple[np.ndarray, ...]
    geometry: LinkGeometry


def arm_free_velocity(
    arm: PlanarArm, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, settings: StepSettings
) -> tuple[np.ndarray, np.ndarray]:
    """``M(q)`` ``(n, n)`` and ``q_d* = q_d + h M^-1 (tau - C(q, q_d) q_d - g(q))`` ``(n,)``
    (:func:`~.arm.arm_free_kernel`)."""
    m, _, _, qd_star = _free(arm, q, qd, tau, settings)
    return m, qd_star


def _free(
    arm: PlanarArm, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, settings: StepSettings
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    g = np.asarray(settings.gravity, dtype=float)
    return arm_free_kernel(
        arm.lengths, arm.masses, arm.moments, arm.base_angle, q, qd, tau, g, settings.timestep
    )


@dataclass
class _System:
    """The per-step bookkeeping: node sizes and offsets, scaled velocities, factors."""

    n_bodies: int
    arms: Sequence[PlanarArm]
    q: Sequence[np.ndarray]
    l_inv: list[np.ndarray]  # per arm, L^-1 of M = L L^T
    w: np.ndarray  # (N,) diagonal of W over all nodes' dofs (1 for arm dofs)
    v: np.ndarray  # (N,) pre-step velocity (scaled for arms)
    vs: np.ndarray  # (N,) free velocity (scaled for arms)
    offset: np.ndarray  # (nodes + 1,) dof offsets
    geometry: LinkGeometry
    body_poses: np.ndarray
    joints: list[np.ndarray]  # per arm, (n_r + 1, 2) joint positions

    def node(self, element: int) -> int:
        """The node (body or arm) of an element index (``< 0``: none)."""
        if element < self.n_bodies:
            return element
        return self.n_bodies + int(self.geometry.robot[element - self.n_bodies])


def _system(
    bodies: Sequence[Body],
    arms: Sequence[PlanarArm],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    q: Sequence[np.ndarray],
    qd: Sequence[np.ndarray],
    tau: Sequence[np.ndarray],
    geometry: LinkGeometry,
    time: float,
) -> tuple[_System, list[np.ndarray], np.ndarray]:
    inv_mass, v_star = free_velocity(bodies, settings, poses, twists, time)
    w, v, vs = [inv_mass.ravel()], [twists.ravel()], [v_star.ravel()]
    sizes = [3] * len(bodies)
    l_inv: list[np.ndarray] = []
    qd_star: list[np.ndarray] = []
    for r, arm in enumerate(arms):
        _, lower, inv, qds = _free(arm, q[r], qd[r], np.asarray(tau[r], dtype=float), settings)
        l_inv.append(inv)
        w.append(np.ones(arm.n_joints))
        v.append(lower.T @ qd[r])
        vs.append(lower.T @ qds)
        sizes.append(arm.n_joints)
        qd_star.append(qds)
    offset = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
    system = _System(
        len(bodies),
        arms,
        q,
        l_inv,
        np.concatenate(w),
        np.concatenate(v),
        np.concatenate(vs),
        offset,
        geometry,
        poses,
        [arm.joint_positions_checked(qr) for arm, qr in zip(arms, q, strict=True)],
    )
    return system, qd_star, v_star


@dataclass(frozen=True)
class _Limits:
    """Active joint-limit rows: arm, joint, sign (+1 lower, -1 upper) and gap (rad)."""

    robot: np.ndarray
    joint: np.ndarray
    sign: np.ndarray
    phi: np.ndarray

    def __len__(self) -> int:
        return len(self.phi)


def _limits(
    arms: Sequence[PlanarArm],
    q: Sequence[np.ndarray],
    qd: Sequence[np.ndarray],
    qd_star: Sequence[np.ndarray],
    settings: StepSettings,
) -> _Limits:
    rows: list[tuple[int, int, float, float]] = []
    for r, arm in enumerate(arms):
        if arm.joint_limits is None:
            continue
        reach = settings.timestep * np.maximum(np.abs(qd[r]), np.abs(qd_star[r]))
        reach = reach + settings.contact_distance
        for j in range(arm.n_joints):
            lo, hi = arm.joint_limits[j]
            for sign, gap in ((1.0, q[r][j] - lo), (-1.0, hi - q[r][j])):
                if gap < reach[j]:
                    rows.append((r, j, sign, float(gap)))
    cols = list(zip(*rows, strict=True)) if rows else [(), (), (), ()]
    return _Limits(
        np.array(cols[0], dtype=int),
        np.array(cols[1], dtype=int),
        np.array(cols[2], dtype=float),
        np.array(cols[3], dtype=float),
    )


def _islands(
    system: _System, contacts: ContactSet, limits: _Limits
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """``(nodes, contact indices, limit indices)`` per connected component."""
    n_nodes = len(system.offset) - 1
    parent = list(range(n_nodes))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    a_nodes = [system.node(int(a)) for a in contacts.body_a]
    b_nodes = [system.node(int(b)) if b >= 0 else -1 for b in contacts.body_b]
    for a, b in zip(a_nodes, b_nodes, strict=True):
        if b >= 0:
            ra, rb = root(a), root(b)
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
    groups: dict[int, tuple[list[int], list[int], set[int]]] = {}
    for c, (a, b) in enumerate(zip(a_nodes, b_nodes, strict=True)):
        g = groups.setdefault(root(a), ([], [], set()))
        g[0].append(c)
        g[2].update((a, b) if b >= 0 else (a,))
    for k in range(len(limits)):
        node = system.n_bodies + int(limits.robot[k])
        g = groups.setdefault(root(node), ([], [], set()))
        g[1].append(k)
        g[2].add(node)
    return [
        (np.array(sorted(nodes), dtype=int), np.array(cs, dtype=int), np.array(ls, dtype=int))
        for cs, ls, nodes in groups.values()
    ]


def _rows(
    system: _System,
    contacts: ContactSet,
    limits: _Limits,
    nodes: np.ndarray,
    idx: np.ndarray,
    lim: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows ``J_n, J_t`` ``(k + l, d)`` over the island's dofs, and its dof indices ``(d,)``."""
    starts = system.offset[nodes]
    sizes = system.offset[nodes + 1] - starts
    local = {int(node): int(o) for node, o in zip(nodes, np.cumsum(sizes) - sizes, strict=True)}
    dofs = np.concatenate([np.arange(s, s + z) for s, z in zip(starts, sizes, strict=True)])
    k, n_dof = len(idx), len(dofs)
    jn = np.zeros((k + len(lim), n_dof))
    jt = np.zeros((k + len(lim), n_dof))
    nb = system.n_bodies
    for row, c in enumerate(idx.tolist()):
        n = contacts.normal[c]
        t = np.array([-n[1], n[0]])
        p = contacts.point[c]
        for element, sign in ((int(contacts.body_a[c]), 1.0), (int(contacts.body_b[c]), -1.0)):
            if element < 0:
                continue
            col = local[system.node(element)]
            if element < nb:
                r = p - system.body_poses[element, :2]
                for out, axis in ((jn, sign * n), (jt, sign * t)):
                    out[row, col : col + 3] = (axis[0], axis[1], float(cross2(r, axis)))
            else:
                e = element - nb
                robot = int(system.geometry.robot[e])
                arm = system.arms[robot]
                jac = arm._point_jacobian(system.joints[robot], int(system.geometry.link[e]), p)
                scaled = jac @ system.l_inv[robot].T  # (2, n): J_p L^-T
                out_cols = slice(col, col + arm.n_joints)
                jn[row, out_cols] += sign * (n @ scaled)
                jt[row, out_cols] += sign * (t @ scaled)
    for row, m in enumerate(lim.tolist(), start=k):
        robot, j = int(limits.robot[m]), int(limits.joint[m])
        col = local[nb + robot]
        n_j = system.arms[robot].n_joints
        jn[row, col : col + n_j] = limits.sign[m] * system.l_inv[robot][:, j]
    return jn + 0.0, jt + 0.0, dofs


def _resolvable(system: _System, contacts: ContactSet) -> ContactSet:
    """Drop contacts of arms (with static geometry or other arms) that no joint motion can
    move along their normal: ``J_n W J_n^T <= DEGENERATE_ROW (J_n W J_n^T + J_t W J_t^T)``,
    e.g. the circle at an arm's fixed base touching the floor (its normal passes through the
    base joint). Contacts with a free body always have the body's own row."""
    if not len(contacts):
        return contacts
    nb = system.n_bodies
    keep = np.ones(len(contacts), dtype=bool)
    for c in range(len(contacts)):
        a, b = int(contacts.body_a[c]), int(contacts.body_b[c])
        if a < nb or 0 <= b < nb:
            continue
        n = contacts.normal[c]
        dn = dt = 0.0
        for element in (a, b):
            if element < nb:
                continue
            e = element - nb
            robot = int(system.geometry.robot[e])
            jac = system.arms[robot]._point_jacobian(
                system.joints[robot], int(system.geometry.link[e]), contacts.point[c]
            )
            scaled = jac @ system.l_inv[robot].T
            dn += float(np.sum((n @ scaled) ** 2))
            dt += float(np.sum((np.array([-n[1], n[0]]) @ scaled) ** 2))
        keep[c] = dn > DEGENERATE_ROW * (dn + dt)
    if keep.all():
        return contacts
    idx = np.flatnonzero(keep)
    return ContactSet(
        *(
            getattr(contacts, f)[idx]
            for f in ("body_a", "body_b", "static", "point", "normal", "phi", "mu", "restitution")
        )
    )


def _lcp_set(contacts: ContactSet, limits: _Limits, idx: np.ndarray, lim: np.ndarray) -> ContactSet:
    """The island's rows as a contact set for the LCP code (limits: frictionless, inelastic)."""
    zeros_i = np.zeros(len(lim), dtype=int)
    zeros_f = np.zeros(len(lim))
    cat = np.concatenate
    return ContactSet(
        cat([contacts.body_a[idx], zeros_i]),
        cat([contacts.body_b[idx], zeros_i]),
        cat([contacts.static[idx], zeros_i]),
        np.vstack([contacts.point[idx], np.zeros((len(lim), 2))]),
        np.vstack([contacts.normal[idx], np.zeros((len(lim), 2))]),
        cat([contacts.phi[idx], limits.phi[lim]]),
        cat([contacts.mu[idx], zeros_f]),
        cat([contacts.restitution[idx], zeros_f]),
    )


def step_robots(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    arms: Sequence[PlanarArm],
    settings: StepSettings,
    poses: np.ndarray,
    twists: np.ndarray,
    q: Sequence[np.ndarray],
    qd: Sequence[np.ndarray],
    tau: Sequence[np.ndarray],
    geometry: LinkGeometry | None = None,
    warm_start: Mapping[IslandKey, np.ndarray] | None = None,
    time: float = 0.0,
    packed: PackedGeometry | None = None,
) -> RobotStepResult:
    """Advance bodies ``poses, twists (B, 3)`` and arms ``q[r], qd[r] (n_r,)`` under joint
    torques ``tau[r] (n_r,)`` by one step (module docstring).

    ``geometry``: the arms' :func:`~.robot_contacts.link_geometry` (built here if None);
    ``warm_start``: the previous result's ``bases``; ``time``: the start of the step (s),
    where kinematic bodies read their paths; ``packed``: the scene of
    :func:`~.robot_contacts.pack_with_robots` (packed here when ``None``). The joint states
    are taken as float arrays and not validated again (the arms' ``*_checked``
    kinematics): the loop's boundary, :func:`~.robot_simulate.simulate_robots`, starts
    from the arms' checked ``q0, qd0``.
    """
    h = settings.timestep
    warm = {} if warm_start is None else warm_start
    q = [np.asarray(a, dtype=float) for a in q]
    qd = [np.asarray(a, dtype=float) for a in qd]
    geo = link_geometry(arms) if geometry is None else geometry
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    twists = np.asarray(twists, dtype=float).reshape(-1, 3)
    system, qd_star, v_star = _system(bodies, arms, settings, poses, twists, q, qd, tau, geo, time)
    # -- detection
    speed = np.maximum(np.hypot(twists[:, 0], twists[:, 1]), np.hypot(v_star[:, 0], v_star[:, 1]))
    spin = np.maximum(np.abs(twists[:, 2]), np.abs(v_star[:, 2]))
    radii = np.array([b.shape.radius for b in bodies])
    margins = h * (speed + spin * radii)
    if bodies or statics or len(arms) > 1:
        link_poses = element_poses(geo, arms, q)
        link_margins = element_margins(geo, arms, q, [qd, qd_star], h)
        contacts = detect_with_robots(
            bodies,
            statics,
            geo,
            poses,
            link_poses,
            margins,
            link_margins,
            settings.contact_distance,
            packed,
        )
    else:  # one arm alone: nothing it can touch
        contacts = ContactSet.empty()
    contacts = _resolvable(system, contacts)
    limits = _limits(arms, q, qd, qd_star, settings)
    # -- islands and their LCPs
    v_new = system.vs.copy()
    dq = np.zeros_like(v_new)
    k_all = len(contacts)
    impulses = np.zeros((k_all, 2))
    sliding = np.zeros(k_all, dtype=bool)
    limit_z = np.zeros(len(limits))
    failures: list[str] = []
    bases: dict[IslandKey, np.ndarray] = {}
    size = iterations = guards = 0
    islands = _islands(system, contacts, limits)
    for nodes, idx, lim in islands:
        jn, jt, dofs = _rows(system, contacts, limits, nodes, idx, lim)
        sub = _lcp_set(contacts, limits, idx, lim)
        key = _key(contacts, limits, idx, lim)
        w, vs, vn = system.w[dofs], system.vs[dofs], jn @ system.v[dofs]
        k = len(sub)
        size = max(size, 4 * k)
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
            warm.get(key),
            energy_slack=ENERGY_SLACK,
        )
        iterations += answer.iterations
        guards += answer.energy_guard
        if answer.z is None:
            failures.append(answer.failure)
            v_new[dofs] = 0.0
            continue
        if answer.basis is not None:
            bases[key] = answer.basis
        v_island = answer.twists
        imp = net_planar(answer.impulses)
        v_new[dofs] = v_island
        n_c = len(idx)
        impulses[idx] = imp[:n_c]
        sliding[idx] = answer.sliding[:n_c]
        limit_z[lim] = imp[n_c:, 0]
        # -- position post-stabilisation of rows that started penetrating
        found, problem = correct_island(w, jn, sub.phi, v_island, settings)
        if problem is not None:
            failures.append(problem)
        if found is not None:
            dq[dofs] = found
    return _finish(
        system,
        contacts,
        limits,
        v_new,
        dq,
        impulses,
        sliding,
        limit_z,
        settings,
        poses,
        q,
        failures,
        islands=len(islands),
        lcp_size=size,
        lcp_iterations=iterations,
        energy_guards=guards,
        bases=bases,
    )


def _key(contacts: ContactSet, limits: _Limits, idx: np.ndarray, lim: np.ndarray) -> IslandKey:
    pairs = zip(
        contacts.body_a[idx].tolist(),
        contacts.body_b[idx].tolist(),
        contacts.static[idx].tolist(),
        strict=True,
    )
    joints = zip(
        (-2 - limits.robot[lim]).tolist(),
        limits.joint[lim].tolist(),
        limits.sign[lim].astype(int).tolist(),
        strict=True,
    )
    return (*pairs, *joints)


def _finish(
    system: _System,
    contacts: ContactSet,
    limits: _Limits,
    v_new: np.ndarray,
    dq: np.ndarray,
    impulses: np.ndarray,
    sliding: np.ndarray,
    limit_z: np.ndarray,
    settings: StepSettings,
    poses: np.ndarray,
    q: Sequence[np.ndarray],
    failures: list[str],
    **counters: Any,
) -> RobotStepResult:
    """Unscale the arms' rates, integrate, and collect the per-link contact forces."""
    h = settings.timestep
    nb = system.n_bodies
    b_end = 3 * nb
    twists_new = v_new[:b_end].reshape(-1, 3)
    correction = dq[:b_end].reshape(-1, 3)
    new_poses = poses + h * twists_new + correction
    angles, rates, forces, limit_imp = [], [], [], []
    for r, arm in enumerate(system.arms):
        s = slice(system.offset[nb + r], system.offset[nb + r + 1])
        rate = system.l_inv[r].T @ v_new[s]
        angles.append(q[r] + h * rate + system.l_inv[r].T @ dq[s])
        rates.append(rate + 0.0)
        forces.append(np.zeros((arm.n_joints, 2)))
        per_joint = np.zeros(arm.n_joints)
        if len(limits):
            mine = limits.robot == r
            np.add.at(per_joint, limits.joint[mine], limits.sign[mine] * limit_z[mine])
        limit_imp.append(per_joint)
    n = contacts.normal
    t = np.column_stack([-n[:, 1], n[:, 0]])
    world = (impulses[:, :1] * n + impulses[:, 1:] * t) / h  # force on body_a
    for c in range(len(contacts)):
        for element, sign in ((int(contacts.body_a[c]), 1.0), (int(contacts.body_b[c]), -1.0)):
            if element >= nb:
                e = element - nb
                robot, link = int(system.geometry.robot[e]), int(system.geometry.link[e])
                forces[robot][link] += sign * world[c]
    return RobotStepResult(
        poses=new_poses,
        twists=twists_new + 0.0,
        contacts=contacts,
        impulses=impulses,
        modes=contact_modes(impulses, sliding),
        lcp_failures=len(failures),
        messages=tuple(failures),
        correction=correction,
        joint_angles=tuple(angles),
        joint_velocities=tuple(rates),
        link_forces=tuple(forces),
        limit_impulses=tuple(limit_imp),
        geometry=system.geometry,
        **counters,
    )
