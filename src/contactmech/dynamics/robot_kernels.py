"""The robot step compiled: scenes with planar arms in one numba call per run.

:func:`run_robot_kernel` advances free bodies and arms over many steps, stage by stage as
the reference :func:`~.robot_step.step_robots` (its module docstring has the model:
generalized coordinates, each arm's Cholesky-scaled rates ``u = L^T q_d`` with unit mass,
joint limits as unilateral rows):

1. **controllers**: every ``period`` steps the built-in controllers (joint PD, task space,
   impedance) compute their torques from the measured joint state
   (:func:`~.robot_control_kernels.controller_kernel`), held and clipped to
   ``torque_limits`` as in :mod:`.robot_simulate`;
2. **free velocity**: bodies by :func:`~.step_kernels.free_bodies_kernel` (the body
   step's), arms ``q_d* = q_d + h M^-1 (tau - C q_d - g)`` with ``M = L L^T``
   (:func:`~.arm.arm_free_kernel`);
3. **detection**: the link elements of :mod:`.robot_contacts` placed at their links and run
   through :func:`~.detection_kernels.detect_kernel` with the bodies, then the rows of
   :mod:`.robot_row_kernels` (a capsule's duplicate contacts merged, the contacts no joint
   motion can move dropped, the joint limits within reach appended);
4. **islands** over bodies and arms, each island's rows (a body's ``(n, t, r x n)``, a link
   point's ``d^T J_p L^-T``, a limit's ``+-e_j^T L^-T``) entering the *same* compiled island
   pieces as the body step: :func:`~.island_kernels.assemble_kernel`, the warm-started
   certified solve of :mod:`.step_kernels`, the energy guard,
   :func:`~.island_kernels.impulse_velocity` and :func:`~.island_kernels.post_stabilise`.
   Every island slot has ``dof = max(3, n_max)`` coordinates (``n_max`` the most joints of
   an arm): an arm's scaled rates, or a body's twist, padded with zeros at unit mass (rows
   and velocities zero there, so nothing changes). Robot islands are solved by the dense
   LCP, as on the reference robot step;
5. **integrate**: bodies ``p+ = p + h v+``, arms ``q+ = q + h L^-T u+``, plus the position
   corrections (``L^-T du`` for an arm).

numba's cache keys this file's compiled loop by this file's text only, as for
:mod:`.step_kernels`: the kernels it calls (:mod:`.island_kernels`, :mod:`.step_kernels`,
:mod:`.detection_kernels`, :mod:`.contact_law`, :mod:`.robot_row_kernels`,
:mod:`.robot_control_kernels`, :mod:`.arm`) are compiled into it, so a change there must
change this file too (a note here will do), or a cached loop keeps the old code (the gap
bias's ramp of :func:`~.contact_law.normal_bias` is compiled in here too).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.dynamics.arm import arm_free_kernel, arm_joints_kernel
from contactmech.dynamics.contact_law import (
    ENERGY_SLACK,
    SLOP_FRACTION,
    energy_grew,
    nondimensionalise,
    normal_bias,
    speed_unit,
)
from contactmech.dynamics.detection_kernels import detect_kernel, place_kernel
from contactmech.dynamics.island_kernels import (
    assemble_kernel,
    contact_velocity,
    impulse_velocity,
    kinetic,
    post_stabilise,
)
from contactmech.dynamics.robot_contacts import link_margins_kernel
from contactmech.dynamics.robot_control_kernels import CTRL_NONE, controller_kernel
from contactmech.dynamics.robot_row_kernels import (
    element_poses_kernel,
    filter_kernel,
    limit_rows_kernel,
    rows_kernel,
)
from contactmech.dynamics.step_kernels import (
    P_BETA,
    P_CONTACT_DISTANCE,
    P_GX,
    P_GY,
    P_H,
    P_THRESHOLD,
    P_TOL,
    S_FAILED_STEPS,
    S_GUARDS,
    S_MAX_SIZE,
    S_PIVOTS,
    _find_island,
    _grow_float,
    _grow_int,
    _island_solve,
    _log_failure,
    free_bodies_kernel,
    partition_islands_kernel,
)
from contactmech.lcp.result import CODE_SOLVED

__all__ = ["run_robot_kernel"]


@njit(cache=True)
def _arms_free(
    it: int, a_off: np.ndarray, a_len: np.ndarray, a_mass: np.ndarray, a_mom: np.ndarray,
    a_base: np.ndarray, a_base_angle: np.ndarray, q: np.ndarray, qd: np.ndarray,
    held: np.ndarray, grav: np.ndarray, h: float, qd_star: np.ndarray, l_inv: np.ndarray,
    u0: np.ndarray, us: np.ndarray, joints: np.ndarray, phi: np.ndarray,
) -> None:  # fmt: skip
    """Stage 2 for the arms at step ``it``: ``q_d*``, ``L^-1``, the scaled rates ``L^T q_d``
    and ``L^T q_d*`` and the joint positions and link angles of every arm."""
    for r in range(a_off.shape[0] - 1):
        a, b = a_off[r], a_off[r + 1]
        n = b - a
        lengths = a_len[a:b]
        _, lower, inv, qds = arm_free_kernel(
            lengths, a_mass[a:b], a_mom[a:b], a_base_angle[r], q[it, a:b], qd[it, a:b],
            held[a:b], grav, h,
        )  # fmt: skip
        acc = 0.0
        for j in range(n):
            qd_star[a + j] = qds[j]
            acc += q[it, a + j]
            phi[r, j] = a_base_angle[r] + acc
            for u in range(n):
                l_inv[r, j, u] = inv[j, u]
        for u in range(u0.shape[1]):
            u0[r, u] = 0.0
            us[r, u] = 0.0
        for u in range(n):
            for j in range(n):
                u0[r, u] += lower[j, u] * qd[it, a + j]
                us[r, u] += lower[j, u] * qds[j]
        joints[r, : n + 1] = arm_joints_kernel(a_base[r], lengths, phi[r, :n])


@njit(cache=True)
def _solve_island(
    g: int, it: int, cstart: np.ndarray, bstart: np.ndarray, border: np.ndarray,
    order: np.ndarray, slot_of: np.ndarray, n_bodies: int, inv: np.ndarray,
    v_star: np.ndarray, twist: np.ndarray, us: np.ndarray, u0: np.ndarray, jac: np.ndarray,
    node: np.ndarray, key: np.ndarray, cf: np.ndarray, k: int, lim_phi: np.ndarray,
    wb: np.ndarray, vsb: np.ndarray, v0b: np.ndarray, vib: np.ndarray, dqb: np.ndarray,
    jbuf: np.ndarray, sbuf: np.ndarray, cbuf: np.ndarray, lbuf: np.ndarray, bbuf: np.ndarray,
    abuf: np.ndarray, prev_trip: np.ndarray, prev_isl: np.ndarray, prev_count: np.ndarray,
    cur_trip: np.ndarray, cur_isl: np.ndarray, imp: np.ndarray, v_new: np.ndarray,
    dq_all: np.ndarray, moved: np.ndarray, h: float, threshold: float, slop: float,
    beta: float, tol: float, v_unit: float, stats: np.ndarray, log: np.ndarray,
) -> bool:  # fmt: skip
    """Stage 4 for island ``g``: its slots (bodies' twists, arms' scaled rates padded to 3),
    rows, warm start, the dense certified LCP with the energy guard, the impulses, the new
    velocities ``v_new`` and the position correction ``dq_all`` of its nodes (as the body
    step's dense branch, :func:`~.step_kernels.run_kernel`). After a failure the island's
    velocities are zero and nothing is corrected (:func:`~.robot_step.step_robots`).
    Returns whether an LCP failed."""
    nb = bstart[g + 1] - bstart[g]
    kk = cstart[g + 1] - cstart[g]
    n = 4 * kk
    w = wb[:nb]
    vs = vsb[:nb]
    v0 = v0b[:nb]
    dof = wb.shape[1]
    for s in range(nb):
        x = border[bstart[g] + s]
        slot_of[x] = s
        for d in range(dof):
            if x < n_bodies and d < 3:
                w[s, d] = inv[x, d]
                vs[s, d] = v_star[x, d]
                v0[s, d] = twist[x, d]
            elif x < n_bodies:  # a body's padding past its twist: unit mass, at rest
                w[s, d] = 1.0
                vs[s, d] = 0.0
                v0[s, d] = 0.0
            else:
                w[s, d] = 1.0
                vs[s, d] = us[x - n_bodies, d]
                v0[s, d] = u0[x - n_bodies, d]
    jac_i = jbuf[:kk]
    slot = sbuf[:kk]
    phi = cbuf[0, :kk]
    mu = cbuf[1, :kk]
    rest = cbuf[2, :kk]
    bias = cbuf[3, :kk]
    vn0 = cbuf[4, :kk]
    guess = bbuf[0, :n]
    any_e = False
    src = _find_island(prev_trip, prev_isl, prev_count[1], g, key, order[cstart[g] :, 1], kk)
    for r in range(kk):
        c = order[cstart[g] + r, 1]
        for u in range(4 * dof):
            jac_i[r, u] = jac[c, u]
        slot[r, 0] = slot_of[node[c, 0]]
        slot[r, 1] = slot_of[node[c, 1]] if node[c, 1] >= 0 else -1
        if c < k:
            phi[r], mu[r], rest[r] = cf[c, 4], cf[c, 5], cf[c, 6]
        else:  # a joint limit: frictionless, inelastic
            phi[r], mu[r], rest[r] = lim_phi[c - k], 0.0, 0.0
        any_e = any_e or rest[r] > 0.0
        bits = prev_trip[src + r, 3] if src >= 0 else 0
        for u in range(3):
            cur_trip[cstart[g] + r, u] = key[c, u]
        guess[r] = (bits & 1) != 0
        guess[kk + 2 * r] = (bits & 2) != 0
        guess[kk + 2 * r + 1] = (bits & 4) != 0
        guess[3 * kk + r] = (bits & 8) != 0
    for r in range(kk):
        vn0[r] = contact_velocity(jac_i, slot, r, v0)[0]
        bias[r] = normal_bias(phi[r], vn0[r], rest[r], h, threshold, slop)
    stats[S_MAX_SIZE] = max(stats[S_MAX_SIZE], n)
    v_isl = vib[:nb]
    A = abuf[: n * n].reshape((n, n))
    qv = lbuf[0, :n]
    assemble_kernel(jac_i, slot, w, vs, bias, mu, A, qv)
    unit = nondimensionalise(A, 3 * kk)
    z = lbuf[1, :n]
    basis = bbuf[1, :n]
    code, its = _island_solve(A, qv, guess, z, basis, tol, stats, unit, v_unit)
    if code == CODE_SOLVED and any_e:
        # energy guard (Kane and Levinson): re-solve inelastically if energy grows
        impulse_velocity(jac_i, slot, w, vs, z, v_isl)
        if energy_grew(kinetic(w, v_isl), kinetic(w, vs), ENERGY_SLACK):
            stats[S_GUARDS] += 1
            for r in range(kk):
                qv[r] -= bias[r]
                bias[r] = normal_bias(phi[r], vn0[r], 0.0, h, threshold, slop)
                qv[r] += bias[r]
            code, its2 = _island_solve(A, qv, guess, z, basis, tol, stats, unit, v_unit)
            its += its2
    failed = False
    cur_isl[g, 0] = cstart[g]
    if code != CODE_SOLVED:
        _log_failure(log, stats, it, n, code, its, 0)
        failed = True
        v_isl[:, :] = 0.0
        cur_isl[g, 1] = -1  # no basis to reuse
    else:
        impulse_velocity(jac_i, slot, w, vs, z, v_isl)
        for r in range(kk):
            c = order[cstart[g] + r, 1]
            imp[c, 0] = z[r]
            imp[c, 1] = z[kk + 2 * r] - z[kk + 2 * r + 1]
            cur_trip[cstart[g] + r, 3] = (
                (1 if basis[r] else 0)
                | (2 if basis[kk + 2 * r] else 0)
                | (4 if basis[kk + 2 * r + 1] else 0)
                | (8 if basis[3 * kk + r] else 0)
            )
        cur_isl[g, 1] = kk
    for s in range(nb):
        x = border[bstart[g] + s]
        for d in range(dof):
            v_new[x, d] = v_isl[s, d]
    if not failed:  # post-stabilisation of the rows that started penetrating
        dq = dqb[:nb]
        code, its, m = post_stabilise(jac_i, slot, w, v_isl, phi, A, unit, h, beta, tol, dq)
        stats[S_PIVOTS] += its
        if code != CODE_SOLVED:
            _log_failure(log, stats, it, m, code, its, 1)
            failed = True
        elif m > 0:
            for s in range(nb):
                x = border[bstart[g] + s]
                moved[x] = True
                for d in range(dof):
                    dq_all[x, d] = dq[s, d]
    for s in range(nb):
        slot_of[border[bstart[g] + s]] = -1
    return failed


@njit(cache=True)
def run_robot_kernel(
    body_i: np.ndarray, body_f: np.ndarray, verts: np.ndarray, static_i: np.ndarray,
    static_f: np.ndarray, static_verts: np.ndarray, params: np.ndarray, detect: bool,
    e_robot: np.ndarray, e_link: np.ndarray, e_end: np.ndarray, e_radius: np.ndarray,
    a_off: np.ndarray, a_len: np.ndarray, a_mass: np.ndarray, a_mom: np.ndarray,
    a_width: np.ndarray, a_base: np.ndarray, a_base_angle: np.ndarray, a_lim: np.ndarray,
    has_lim: np.ndarray, a_tlim: np.ndarray, c_kind: np.ndarray, c_period: np.ndarray,
    c_gains: np.ndarray, c_par: np.ndarray, c_ref: np.ndarray, c_ref_off: np.ndarray,
    c_grav: np.ndarray,
    poses: np.ndarray, twists: np.ndarray, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
    forces: np.ndarray, touching: np.ndarray, called: np.ndarray, held: np.ndarray,
    counts: np.ndarray, penetration: np.ndarray, lifted: np.ndarray, start: int, stop: int,
    ci: np.ndarray, cf: np.ndarray, prev_trip: np.ndarray, prev_isl: np.ndarray,
    prev_count: np.ndarray, stats: np.ndarray, log: np.ndarray, bad: np.ndarray,
    imp: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Steps ``start .. stop - 1`` of a scene with ``B`` bodies and ``R`` arms (module
    docstring), in place: bodies ``poses, twists (T, B, 3)``; joint angles and rates ``q, qd
    (T, J)`` (the arms' joints concatenated, arm ``r`` at ``a_off[r] .. a_off[r + 1]``);
    per step the held torques ``tau (T - 1, J)``, the link forces ``forces (T - 1, J, 2)``
    (impulse / h, world frame), ``touching, called (T - 1, R)`` (a link pushed; the
    controller ran) and ``counts, penetration, lifted (T - 1,)`` as
    :func:`~.step_kernels.run_kernel`; ``held (J,)`` the torques held between chunks.

    The packed geometry lists the bodies, then the link elements ``e_*`` (``(E,)``: arm,
    link, end, bounding radius); ``detect`` false when nothing can touch (one arm alone).
    Arms: ``a_len, a_mass, a_mom, a_width, a_tlim (J,)`` (torque bounds, ``inf`` for none),
    ``a_base (R, 2)``, ``a_base_angle (R,)``, ``a_lim (J, 2)`` with ``has_lim (R,)``;
    controllers ``c_kind, c_period (R,)``, ``c_gains (J, 4)``, ``c_par (R, 10)``, their
    paths ``c_ref (P, 7)`` (arm ``r``'s rows ``c_ref_off[r] .. c_ref_off[r + 1]``) and
    ``c_grav (R, 2)`` (:func:`~.robot_control_kernels.controller_kernel`). The warm-start
    state, ``stats`` and ``log`` as :func:`~.step_kernels.run_kernel` (velocity LCP
    failures kind 0, corrections kind 1). A controller's non-finite torque stops the run
    before its step: ``bad (3,)`` becomes ``(1, step, arm)`` and ``tau[step]`` holds the
    arm's unclipped torques. ``imp (C, 2)``: the impulses ``(c_n, f_t)`` of each row of the
    last step (its contacts first, ``ci, cf``'s first ``counts[step]`` rows: what the
    sensors read). Returns the (possibly regrown) ``ci, cf, prev_trip, prev_isl, imp``.
    """
    n_bodies = poses.shape[1]
    n_arms = a_off.shape[0] - 1
    n_nodes = n_bodies + n_arms
    h = params[P_H]
    gx, gy = params[P_GX], params[P_GY]
    grav = np.array([gx, gy])
    cdist = params[P_CONTACT_DISTANCE]
    threshold = params[P_THRESHOLD]
    slop = SLOP_FRACTION * cdist
    v_unit = speed_unit(cdist)
    beta = params[P_BETA]
    tol = params[P_TOL]
    n_max = 1
    for r in range(n_arms):
        n_max = max(n_max, a_off[r + 1] - a_off[r])
    inv = np.empty((n_bodies, 3))
    for i in range(n_bodies):
        inv[i, 0] = 1.0 / body_f[i, 1]
        inv[i, 1] = 1.0 / body_f[i, 1]
        inv[i, 2] = 1.0 / body_f[i, 2]
    n_el = body_i.shape[0]
    all_poses = np.zeros((n_el, 3))
    all_margins = np.zeros(n_el)
    world = np.zeros((verts.shape[0], 4))
    v_star = np.empty((n_bodies, 3))
    margins = np.empty(n_bodies)
    qd_star = np.empty(a_off[n_arms])
    dof = max(3, n_max)  # an island slot: a body's twist or an arm's scaled rates, padded
    l_inv = np.zeros((n_arms, dof, dof))
    u0 = np.zeros((n_arms, dof))
    us = np.zeros((n_arms, dof))
    joints = np.zeros((n_arms, n_max + 1, 2))
    phi_arm = np.zeros((n_arms, n_max))
    rates = np.zeros((2, n_max))
    lim = np.zeros((2 * a_off[n_arms] + 1, 3), dtype=np.int64)
    lim_phi = np.zeros(2 * a_off[n_arms] + 1)
    torque = np.zeros(n_max)
    # per node (bodies, then arms): the velocities of the step and the corrections
    v_new = np.zeros((n_nodes, dof))
    dq_all = np.zeros((n_nodes, dof))
    moved = np.zeros(n_nodes, dtype=np.bool_)
    parent = np.empty(n_nodes, dtype=np.int64)
    island_of_root = np.empty(n_nodes, dtype=np.int64)
    node_island = np.empty(n_nodes, dtype=np.int64)
    slot_of = -np.ones(n_nodes, dtype=np.int64)
    bstart = np.zeros(n_nodes + 1, dtype=np.int64)
    border = np.zeros(n_nodes, dtype=np.int64)
    wb = np.empty((n_nodes, dof))
    vsb = np.empty((n_nodes, dof))
    v0b = np.empty((n_nodes, dof))
    vib = np.empty((n_nodes, dof))
    dqb = np.empty((n_nodes, dof))
    jac = np.zeros((16, 4 * dof))
    node = np.zeros((16, 2), dtype=np.int64)
    key = np.zeros((16, 3), dtype=np.int64)
    order = np.zeros((16, 2), dtype=np.int64)
    jbuf = np.zeros((16, 4 * dof))
    sbuf = np.zeros((16, 2), dtype=np.int64)
    cbuf = np.zeros((6, 16))
    lbuf = np.zeros((2, 64))
    bbuf = np.zeros((2, 64), dtype=np.bool_)
    abuf = np.zeros((64, 1))
    cur_trip = np.zeros((prev_trip.shape[0], 4), dtype=np.int64)
    cur_isl = np.zeros((prev_isl.shape[0], 2), dtype=np.int64)
    for it in range(start, stop):
        pose = poses[it]
        twist = twists[it]
        # 1. controllers (zero-order hold, clipped to the torque limits)
        for r in range(n_arms):
            a, b = a_off[r], a_off[r + 1]
            if c_kind[r] == CTRL_NONE or it % c_period[r] != 0:
                continue
            out = torque[: b - a]
            controller_kernel(
                c_kind[r], a_len[a:b], a_mass[a:b], a_mom[a:b], a_base[r], a_base_angle[r],
                it * h, q[it, a:b], qd[it, a:b], c_gains[a:b], c_par[r],
                c_ref[c_ref_off[r] : c_ref_off[r + 1]], c_grav[r], out,
            )  # fmt: skip
            for j in range(b - a):
                if not np.isfinite(out[j]):  # refused by the caller, as the reference does
                    bad[0], bad[1], bad[2] = 1, it, r
                    for u in range(b - a):
                        tau[it, a + u] = out[u]
                    return ci, cf, prev_trip, prev_isl, imp
                held[a + j] = min(max(out[j], -a_tlim[a + j]), a_tlim[a + j])
            called[it, r] = True
        for j in range(a_off[n_arms]):
            tau[it, j] = held[j]
        # 2. free velocity
        free_bodies_kernel(pose, twist, body_f, inv, gx, gy, h, v_star, margins)
        _arms_free(
            it, a_off, a_len, a_mass, a_mom, a_base, a_base_angle, q, qd, held, grav, h,
            qd_star, l_inv, u0, us, joints, phi_arm,
        )  # fmt: skip
        # 3. detection, the kept contacts and the joint limits
        k = 0
        if detect:
            for i in range(n_bodies):
                for d in range(3):
                    all_poses[i, d] = pose[i, d]
                all_margins[i] = margins[i]
            for r in range(n_arms):
                a, b = a_off[r], a_off[r + 1]
                n = b - a
                for j in range(n):
                    rates[0, j] = qd[it, a + j]
                    rates[1, j] = qd_star[a + j]
                per_link = link_margins_kernel(joints[r, : n + 1], rates[:, :n], a_width[a:b], h)
                for e in range(n_el - n_bodies):
                    if e_robot[e] == r:
                        element_poses_kernel(
                            joints[r], phi_arm[r], e_link[e], e_end[e], all_poses, n_bodies + e
                        )
                        all_margins[n_bodies + e] = per_link[e_link[e]]
            place_kernel(all_poses, body_i, verts, world)
            k, ci, cf = detect_kernel(
                all_poses, all_margins, cdist, body_i, body_f, world, static_i, static_f,
                static_verts, ci, cf,
            )  # fmt: skip
            k = filter_kernel(ci, cf, k, n_bodies, e_robot, e_link, e_radius, a_off, joints, l_inv)
        counts[it] = k
        deepest = 0.0
        for c in range(k):
            deepest = max(deepest, -cf[c, 4])
        penetration[it] = deepest
        n_lim = limit_rows_kernel(
            a_off, a_lim, has_lim, q[it], qd[it], qd_star, h, cdist, lim, lim_phi
        )
        rows = k + n_lim
        jac = _grow_float(jac, rows)
        jbuf = _grow_float(jbuf, rows)
        imp = _grow_float(imp, rows)
        node = _grow_int(node, rows)
        key = _grow_int(key, rows)
        sbuf = _grow_int(sbuf, rows)
        order = _grow_int(order, rows)
        cur_trip = _grow_int(cur_trip, rows)
        if cbuf.shape[1] < rows:
            cbuf = np.zeros((6, 2 * rows))
        if lbuf.shape[1] < 4 * rows:
            lbuf = np.zeros((2, 8 * rows))
            bbuf = np.zeros((2, 8 * rows), dtype=np.bool_)
        rows_kernel(
            ci, cf, k, lim, n_lim, n_bodies, pose, e_robot, e_link, joints, l_inv, a_off, jac,
            node,
        )  # fmt: skip
        for c in range(rows):  # identity: the contact's elements, a limit's (-2 - arm, joint, sign)
            imp[c, 0] = 0.0
            imp[c, 1] = 0.0
            for u in range(3):
                key[c, u] = ci[c, u] if c < k else lim[c - k, u]
            if c >= k:
                key[c, 0] = -2 - lim[c - k, 0]
        # 4. islands over the nodes; static geometry and limits connect nothing
        n_isl, cstart = partition_islands_kernel(
            node, rows, n_nodes, parent, island_of_root, node_island, order, bstart, border
        )
        cur_isl = _grow_int(cur_isl, n_isl)
        for x in range(n_nodes):
            for d in range(dof):
                if x >= n_bodies:
                    v_new[x, d] = us[x - n_bodies, d]
                else:
                    v_new[x, d] = v_star[x, d] if d < 3 else 0.0
        failed_step = False
        k_max = 0
        for g in range(n_isl):
            k_max = max(k_max, cstart[g + 1] - cstart[g])
        abuf = _grow_float(abuf, 16 * k_max * k_max)
        for g in range(n_isl):
            failed_step = _solve_island(
                g, it, cstart, bstart, border, order, slot_of, n_bodies, inv, v_star, twist, us,
                u0, jac, node, key, cf, k, lim_phi, wb, vsb, v0b, vib, dqb, jbuf, sbuf, cbuf,
                lbuf, bbuf, abuf, prev_trip, prev_isl, prev_count, cur_trip, cur_isl, imp,
                v_new, dq_all, moved, h, threshold, slop, beta, tol, v_unit, stats, log,
            ) or failed_step  # fmt: skip
        # 5. integrate (semi-implicit Euler) and the position corrections
        energy_added = 0.0
        for i in range(n_bodies):
            for d in range(3):
                twists[it + 1, i, d] = v_new[i, d]
                poses[it + 1, i, d] = pose[i, d] + h * v_new[i, d]
                if moved[i]:
                    poses[it + 1, i, d] += dq_all[i, d]
            if moved[i]:
                energy_added += body_f[i, 1] * (dq_all[i, 0] * gx + dq_all[i, 1] * gy)
        lifted[it] = -energy_added + 0.0
        for r in range(n_arms):
            a, b = a_off[r], a_off[r + 1]
            x = n_bodies + r
            for j in range(b - a):
                rate = 0.0
                fix = 0.0
                for u in range(b - a):
                    rate += l_inv[r, u, j] * v_new[x, u]
                    fix += l_inv[r, u, j] * dq_all[x, u]
                qd[it + 1, a + j] = rate + 0.0
                q[it + 1, a + j] = q[it, a + j] + h * rate + (fix if moved[x] else 0.0)
        for x in range(n_nodes):
            moved[x] = False
        # the contact forces on the links (impulse / h) and which arms a link pushed
        for j in range(a_off[n_arms]):
            forces[it, j, 0] = 0.0
            forces[it, j, 1] = 0.0
        for c in range(k):
            nx, ny = cf[c, 2], cf[c, 3]
            fx = (imp[c, 0] * nx - imp[c, 1] * ny) / h
            fy = (imp[c, 0] * ny + imp[c, 1] * nx) / h
            for e in range(2):
                x = ci[c, e]
                if x < n_bodies:
                    continue
                r = e_robot[x - n_bodies]
                sign = 1.0 if e == 0 else -1.0
                forces[it, a_off[r] + e_link[x - n_bodies], 0] += sign * fx
                forces[it, a_off[r] + e_link[x - n_bodies], 1] += sign * fy
                if imp[c, 0] > 0.0:
                    touching[it, r] = True
        if failed_step:
            stats[S_FAILED_STEPS] += 1
        prev_trip, cur_trip = cur_trip, prev_trip
        prev_isl, cur_isl = cur_isl, prev_isl
        prev_count[0] = rows
        prev_count[1] = n_isl
    return ci, cf, prev_trip, prev_isl, imp
