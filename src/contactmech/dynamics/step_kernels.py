"""The compiled Stewart–Trinkle step: the whole loop over steps in one numba call.

The same step as :func:`~contactmech.dynamics.stewart_trinkle.step`, stage by stage, over
the packed arrays of :mod:`.detection_kernels`:

1. **free velocity** ``v* = v + h W f_e`` (gravity, applied forces and torques);
2. **detect** contacts with each body's speculative margin
   (:func:`~.detection_kernels.detect_kernel`);
3. **islands** (union-find over body-body contacts; static geometry does not connect);
4. **solve** each island's velocity LCP (:func:`~.island_kernels.assemble_kernel`, laid out
   by :func:`~.lcp_layout.stewart_trinkle_layout` as the Python island's is;
   :func:`~.island_kernels.solve_kernel`),
   warm-started from the complementary basis the same island had in the previous step (same
   contacts in the same order, as the reference step's ``island_key``), with the energy
   guard (re-solve with ``e = 0`` if the kinetic energy would grow, a relative test:
   :func:`~.contact_law.energy_grew`) and the failure
   fallback (the island's bodies stop);
5. **integrate** ``q+ = q + h v+``;
6. **position post-stabilisation**: per island, for the contacts that penetrated at the
   start of the step (an NSGS island: deeper than the contact slop, :func:`~.nsgs.
   correct_positions`), ``phi' = phi + h J_n v+`` and the frictionless
   LCP ``J_n W J_nᵀ p + beta min(phi', 0) >= 0 ⊥ p >= 0`` moves the poses by
   ``W J_nᵀ p`` (velocities untouched).

numba's cache keys this file's compiled loop by this file's text only: the kernels it calls
from :mod:`.nsgs`, :mod:`.delassus`, :mod:`.contact_law` and :mod:`.island_kernels` are
compiled into it, so a change there must change this file too (a note here will do), or a
cached loop keeps the old code. (The island kernels read a slot's coordinates from their
arrays' shapes since the robot step's slots grew past a body's 3; the gap bias's ramp of
:func:`~.contact_law.normal_bias` is in the loop too.)

Nothing in the loop calls Python; buffers are allocated once and regrown when a step needs
more room. :func:`run_kernel` advances a preallocated trajectory from step ``start`` to
``stop`` and carries its warm-start state in arrays, so a caller may run it in chunks.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.dynamics.contact_law import (
    ENERGY_SLACK,
    ROUNDING_SLACK,
    SLOP_FRACTION,
    energy_grew,
    nondimensionalise,
    normal_bias,
    speed_unit,
    z_zero_solves,
)
from contactmech.dynamics.delassus import delassus_blocks
from contactmech.dynamics.detection_kernels import detect_kernel, place_kernel
from contactmech.dynamics.island_kernels import (
    assemble_kernel,
    contact_velocity,
    impulse_velocity,
    kinetic,
    post_stabilise,
    solve_kernel,
)
from contactmech.dynamics.nsgs import (
    correct_positions,
    index_previous,
    natural_residual,
    nsgs_kernel,
    warm_impulses,
)
from contactmech.lcp.result import CODE_SOLVED

__all__ = [
    "P_BETA",
    "P_CONTACT_DISTANCE",
    "P_DENSE_MAX",
    "P_GX",
    "P_GY",
    "P_H",
    "P_MAX_SWEEPS",
    "P_NSGS_MIN",
    "P_NSGS_TOL",
    "P_THRESHOLD",
    "ROUNDING_SLACK",
    "S_FAILED_STEPS",
    "S_FAILURES",
    "S_GUARDS",
    "S_LEMKE",
    "S_LOGGED",
    "S_MAX_SIZE",
    "S_NSGS_FINISHED",
    "S_PIVOTS",
    "S_WARM",
    "free_bodies_kernel",
    "partition_islands_kernel",
    "run_kernel",
]

# indices into the float parameter vector
(P_H, P_GX, P_GY, P_CONTACT_DISTANCE, P_THRESHOLD, P_BETA, P_TOL, P_MAX_SWEEPS, P_NSGS_MIN,
 P_NSGS_TOL, P_DENSE_MAX) = range(11)  # fmt: skip
# indices into the integer statistics vector
(S_FAILURES, S_MAX_SIZE, S_GUARDS, S_PIVOTS, S_LOGGED, S_WARM, S_LEMKE, S_FAILED_STEPS,
 S_NSGS_FINISHED) = range(9)  # fmt: skip


@njit(cache=True)
def _root(parent: np.ndarray, i: int) -> int:
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@njit(cache=True)
def partition_islands_kernel(
    node: np.ndarray,
    rows: int,
    n_nodes: int,
    parent: np.ndarray,
    island_of_root: np.ndarray,
    node_island: np.ndarray,
    order: np.ndarray,
    bstart: np.ndarray,
    border: np.ndarray,
) -> tuple[int, np.ndarray]:
    """Islands of the nodes joined by rows (union--find with path halving), as compressed rows.

    ``node (R, >= 2)`` int64 holds each row's two nodes (``-1``: static geometry or a joint
    limit, joining nothing); ``rows`` of them count. ``parent``, ``island_of_root`` and
    ``node_island`` are ``(n_nodes,)`` work arrays (``node_island`` is returned filled: each
    node's island, ``-1`` for a node without rows). Returns ``(n_isl, cstart (n_isl + 1,))``
    and fills ``order[:rows, 0]`` with each row's island, ``order[cstart[g]:cstart[g + 1], 1]``
    with island ``g``'s rows in row order, and ``border[bstart[g]:bstart[g + 1]]`` with its nodes
    in node order (``bstart (n_isl + 1,)`` at least). Islands are numbered by their first row.
    The body step and the robot step (:mod:`.robot_kernels`) both partition with it.

    >>> node = np.array([[0, 1], [2, -1], [1, -1]])
    >>> work = [np.empty(3, dtype=np.int64) for _ in range(3)]
    >>> order, bstart = np.zeros((3, 2), dtype=np.int64), np.zeros(4, dtype=np.int64)
    >>> border = np.zeros(3, dtype=np.int64)
    >>> n, cstart = partition_islands_kernel(node, 3, 3, *work, order, bstart, border)
    >>> n, cstart.tolist(), order[:, 1].tolist(), bstart[: n + 1].tolist(), border.tolist()
    (2, [0, 2, 3], [0, 2, 1], [0, 2, 3], [0, 1, 2])
    """
    for x in range(n_nodes):
        parent[x] = x
        island_of_root[x] = -1
        node_island[x] = -1
    for c in range(rows):
        if node[c, 1] >= 0:
            ra = _root(parent, node[c, 0])
            rb = _root(parent, node[c, 1])
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
    n_isl = 0
    for c in range(rows):
        rt = _root(parent, node[c, 0])
        if island_of_root[rt] < 0:
            island_of_root[rt] = n_isl
            n_isl += 1
        order[c, 0] = island_of_root[rt]
    cstart = np.zeros(n_isl + 1, dtype=np.int64)
    for c in range(rows):
        cstart[order[c, 0] + 1] += 1
    for g in range(n_isl):
        cstart[g + 1] += cstart[g]
    fill = np.empty(n_isl, dtype=np.int64)
    fill[:] = cstart[:n_isl]
    for c in range(rows):
        order[fill[order[c, 0]], 1] = c
        fill[order[c, 0]] += 1
        for e in range(2):
            if node[c, e] >= 0:
                node_island[node[c, e]] = order[c, 0]
    bstart[: n_isl + 1] = 0
    for x in range(n_nodes):
        if node_island[x] >= 0:
            bstart[node_island[x] + 1] += 1
    for g in range(n_isl):
        bstart[g + 1] += bstart[g]
    bfill = np.empty(n_isl, dtype=np.int64)
    bfill[:] = bstart[:n_isl]
    for x in range(n_nodes):
        g = node_island[x]
        if g >= 0:
            border[bfill[g]] = x
            bfill[g] += 1
    return n_isl, cstart


@njit(cache=True)
def _jacobians(ci: np.ndarray, cf: np.ndarray, k: int, poses: np.ndarray, jac: np.ndarray) -> None:
    """Rows ``(J_n, J_t)`` of body ``a`` and body ``b`` per contact (``planar_jacobian``:
    columns ``(n, t)``, ``t = perp(n)``; body ``b`` sees ``-n``)."""
    for c in range(k):
        px, py, nx, ny = cf[c, 0], cf[c, 1], cf[c, 2], cf[c, 3]
        for e in range(2):
            body = ci[c, e]
            o = 6 * e
            if body < 0:
                for u in range(6):
                    jac[c, o + u] = 0.0
                continue
            mx, my = (nx, ny) if e == 0 else (-nx, -ny)
            tx, ty = -my + 0.0, mx + 0.0
            rx = px - poses[body, 0]
            ry = py - poses[body, 1]
            jac[c, o + 0] = mx + 0.0
            jac[c, o + 1] = my + 0.0
            jac[c, o + 2] = (rx * my - ry * mx) + 0.0
            jac[c, o + 3] = tx
            jac[c, o + 4] = ty
            jac[c, o + 5] = (rx * ty - ry * tx) + 0.0


@njit(cache=True)
def _grow_int(a: np.ndarray, rows: int) -> np.ndarray:
    """``a (R, C)`` int64, or a copy with at least ``rows`` rows (contents kept)."""
    if rows <= a.shape[0]:
        return a
    b = np.zeros((max(rows, 2 * a.shape[0]), a.shape[1]), dtype=np.int64)
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def _grow_float(a: np.ndarray, rows: int) -> np.ndarray:
    """``a (R, C)`` float64, or a copy with at least ``rows`` rows (contents kept)."""
    if rows <= a.shape[0]:
        return a
    b = np.zeros((max(rows, 2 * a.shape[0]), a.shape[1]))
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def _find_island(
    prev_trip: np.ndarray,
    prev_isl: np.ndarray,
    n_prev: int,
    hint: int,
    ci: np.ndarray,
    order: np.ndarray,
    kk: int,
) -> int:
    """Row in ``prev_trip`` where the previous step's copy of this island starts, or -1.

    An island is the same as in the previous step when its contacts have the same
    ``(body_a, body_b, static)`` in the same order (the reference step's ``island_key``);
    its final basis, 4 bits per contact (``c_n, beta_+, beta_-, lambda`` basic) in column 3
    of ``prev_trip``, is then the warm start. ``prev_isl (I, 2)``: first row and contact count
    per previous island (count -1: its LCP failed, no basis). Island ``hint`` is tried first.
    """
    for u in range(-1, n_prev):
        g = hint if u < 0 else u
        if g >= n_prev or (u >= 0 and g == hint) or prev_isl[g, 1] != kk:
            continue
        start = prev_isl[g, 0]
        same = True
        for r in range(kk):
            c = order[r]
            row = start + r
            if (
                prev_trip[row, 0] != ci[c, 0]
                or prev_trip[row, 1] != ci[c, 1]
                or prev_trip[row, 2] != ci[c, 2]
            ):
                same = False
                break
        if same:
            return start
    return -1


@njit(cache=True)
def _island_solve(
    A: np.ndarray,
    q: np.ndarray,
    guess: np.ndarray,
    z: np.ndarray,
    basis: np.ndarray,
    tol: float,
    stats: np.ndarray,
    unit: float,
    speed: float,
) -> tuple[int, int]:
    """The island's LCP in the speed unit ``speed`` (:func:`.contact_law.speed_unit`: ``q``
    is divided by it for the solve and restored, ``z`` multiplied by it): ``z = 0`` when
    ``q`` is nonnegative up to rounding (:func:`.contact_law.z_zero_solves`, as the
    reference step), else :func:`~.island_kernels.solve_kernel` on ``A`` whose impulse block
    :func:`.contact_law.nondimensionalise` scaled by ``unit``; the impulses ``z[:3K]`` are
    multiplied back by ``unit``. Returns ``(code, pivots)``."""
    for i in range(q.shape[0]):
        q[i] /= speed
    if z_zero_solves(q):
        for i in range(q.shape[0]):
            q[i] *= speed
        z[:] = 0.0
        basis[:] = False
        return CODE_SOLVED, 0
    code, its, warm = solve_kernel(A, q, guess, z, basis, tol)
    f = 3 * (q.shape[0] // 4)
    for i in range(q.shape[0]):
        q[i] *= speed
        z[i] *= speed
    for i in range(f):
        z[i] *= unit
    stats[S_PIVOTS] += its
    stats[S_WARM] += 1 if warm else 0
    stats[S_LEMKE] += 1 if its > 0 else 0
    return code, its


@njit(cache=True)
def free_bodies_kernel(
    pose: np.ndarray,
    twist: np.ndarray,
    body_f: np.ndarray,
    inv: np.ndarray,
    gx: float,
    gy: float,
    h: float,
    v_star: np.ndarray,
    margins: np.ndarray,
) -> None:
    """Stage 1 for the bodies ``pose, twist (B, 3)``: ``v* = v + h W f_e`` (gravity
    ``(gx, gy)``, the packed force, its point and torque of ``body_f``; ``inv (B, 3)`` the
    inverse masses) into ``v_star``, and each body's speculative margin ``h (|v| + |omega|
    r)`` over both velocities into ``margins (B,)``."""
    for i in range(pose.shape[0]):
        c = math.cos(pose[i, 2])
        s = math.sin(pose[i, 2])
        fx, fy = body_f[i, 5], body_f[i, 6]
        ax = c * body_f[i, 7] + -s * body_f[i, 8]
        ay = s * body_f[i, 7] + c * body_f[i, 8]
        m = body_f[i, 1]
        wx = m * gx + fx
        wy = m * gy + fy
        wz = body_f[i, 9] + (ax * fy - ay * fx)
        v_star[i, 0] = twist[i, 0] + h * inv[i, 0] * wx
        v_star[i, 1] = twist[i, 1] + h * inv[i, 1] * wy
        v_star[i, 2] = twist[i, 2] + h * inv[i, 2] * wz
        speed = max(math.hypot(twist[i, 0], twist[i, 1]), math.hypot(v_star[i, 0], v_star[i, 1]))
        spin = max(abs(twist[i, 2]), abs(v_star[i, 2]))
        margins[i] = h * (speed + spin * body_f[i, 0])


@njit(cache=True)
def _log_failure(
    log: np.ndarray, stats: np.ndarray, step: int, n: int, code: int, its: int, kind: int
) -> None:
    """Count a failed LCP and keep ``(step, n, code, pivots, kind)`` of the first ones
    (``kind`` 0: velocity LCP, 1: position correction)."""
    stats[S_FAILURES] += 1
    m = stats[S_LOGGED]
    if m < log.shape[0]:
        log[m, 0] = step
        log[m, 1] = n
        log[m, 2] = code
        log[m, 3] = its
        log[m, 4] = kind
        stats[S_LOGGED] = m + 1


@njit(cache=True)
def run_kernel(
    body_i: np.ndarray,
    body_f: np.ndarray,
    verts: np.ndarray,
    static_i: np.ndarray,
    static_f: np.ndarray,
    static_verts: np.ndarray,
    params: np.ndarray,
    poses: np.ndarray,
    twists: np.ndarray,
    counts: np.ndarray,
    penetration: np.ndarray,
    lifted: np.ndarray,
    start: int,
    stop: int,
    ci: np.ndarray,
    cf: np.ndarray,
    prev_trip: np.ndarray,
    prev_isl: np.ndarray,
    prev_count: np.ndarray,
    stats: np.ndarray,
    log: np.ndarray,
    prev_key: np.ndarray,
    prev_imp: np.ndarray,
    residuals: np.ndarray,
    methods: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Steps ``start .. stop - 1`` of a trajectory ``poses, twists (T, B, 3)`` (row
    ``start`` given), with ``counts, penetration, lifted (T - 1,)`` (contacts, deepest
    penetration and potential energy added by the position correction per step).

    ``params``: ``P_*`` entries (timestep, gravity, contact distance, restitution threshold,
    the post-stabilisation fraction beta, the LCP tolerance, the NSGS sweep cap, the island
    size from which NSGS answers). ``ci, cf``:
    contact buffers; ``prev_trip (C, 4)``, ``prev_isl (I, 2)``, ``prev_count (2,)``: the
    previous step's warm-start state (:func:`_find_island`); ``stats``:
    ``S_*`` counters; ``log (L, 5)``: the first LCP failures ``(step, n, code, pivots,
    kind)`` (kind 2: NSGS missed the tolerance, its iterate applied); ``prev_key (C, 4)``
    ``(body_a, body_b, static, place in pair)`` and ``prev_imp (C, 2)`` the previous step's
    contacts and impulses (NSGS warm start, :mod:`.nsgs`); ``residuals, methods (T - 1,)``
    per step the largest :func:`~.nsgs.natural_residual` of its islands and the largest
    :class:`~.nsgs.IslandMethod` code.
    Returns the (possibly regrown) ``ci, cf, prev_trip, prev_isl, prev_key, prev_imp``.
    """
    n_bodies = poses.shape[1]
    h = params[P_H]
    gx, gy = params[P_GX], params[P_GY]
    cdist = params[P_CONTACT_DISTANCE]
    threshold = params[P_THRESHOLD]
    slop = SLOP_FRACTION * cdist
    v_unit = speed_unit(cdist)
    beta = params[P_BETA]
    tol = params[P_TOL]
    max_sweeps = int(params[P_MAX_SWEEPS])
    nsgs_min = int(params[P_NSGS_MIN])
    nsgs_tol = params[P_NSGS_TOL]
    dense_max = int(params[P_DENSE_MAX])
    cur_key = np.zeros_like(prev_key)
    cur_imp = np.zeros_like(prev_imp)
    pstart = np.zeros(n_bodies + 1, dtype=np.int64)
    prows = np.zeros(prev_key.shape[0], dtype=np.int64)
    kbuf = np.zeros((16, 4), dtype=np.int64)
    rbuf = np.zeros((16, 2))
    gbuf = np.zeros((16, 3))
    inv = np.empty((n_bodies, 3))
    for i in range(n_bodies):
        inv[i, 0] = 1.0 / body_f[i, 1]
        inv[i, 1] = 1.0 / body_f[i, 1]
        inv[i, 2] = 1.0 / body_f[i, 2]
    v_star = np.empty((n_bodies, 3))
    v_new = np.empty((n_bodies, 3))
    margins = np.empty(n_bodies)
    world = np.zeros((verts.shape[0], 4))
    parent = np.empty(n_bodies, dtype=np.int64)
    island_of_root = np.empty(n_bodies, dtype=np.int64)
    body_island = np.empty(n_bodies, dtype=np.int64)
    slot_of = -np.ones(n_bodies, dtype=np.int64)
    dq_all = np.zeros((n_bodies, 3))
    moved = np.zeros(n_bodies, dtype=np.bool_)
    jac = np.zeros((16, 12))
    order = np.zeros((16, 2), dtype=np.int64)  # per contact: island, place in island order
    cur_trip = np.zeros((prev_trip.shape[0], 4), dtype=np.int64)
    cur_isl = np.zeros((prev_isl.shape[0], 2), dtype=np.int64)
    bstart = np.zeros(n_bodies + 1, dtype=np.int64)
    border = np.zeros(n_bodies, dtype=np.int64)
    abuf = np.zeros((64, 1))
    # per-island work arrays, sized once (bodies) or regrown with the contact count; the
    # island uses views of their first rows, so the loop allocates almost nothing
    wb = np.empty((n_bodies, 3))
    vsb = np.empty((n_bodies, 3))
    v0b = np.empty((n_bodies, 3))
    vib = np.empty((n_bodies, 3))
    dqb = np.empty((n_bodies, 3))
    jbuf = np.zeros((16, 12))
    sbuf = np.zeros((16, 2), dtype=np.int64)
    cbuf = np.zeros((6, 16))
    lbuf = np.zeros((2, 64))
    bbuf = np.zeros((2, 64), dtype=np.bool_)
    for it in range(start, stop):
        pose = poses[it]
        twist = twists[it]
        # 1. free velocity
        free_bodies_kernel(pose, twist, body_f, inv, gx, gy, h, v_star, margins)
        # 2. detect
        place_kernel(pose, body_i, verts, world)
        k, ci, cf = detect_kernel(
            pose, margins, cdist, body_i, body_f, world, static_i, static_f, static_verts, ci, cf
        )
        counts[it] = k
        deepest = 0.0
        for c in range(k):
            deepest = max(deepest, -cf[c, 4])
        penetration[it] = deepest
        jac = _grow_float(jac, k)
        jbuf = _grow_float(jbuf, k)
        sbuf = _grow_int(sbuf, k)
        if cbuf.shape[1] < k:
            cbuf = np.zeros((6, 2 * k))
        if lbuf.shape[1] < 4 * k:
            lbuf = np.zeros((2, 8 * k))
            bbuf = np.zeros((2, 8 * k), dtype=np.bool_)
        order = _grow_int(order, k)
        cur_trip = _grow_int(cur_trip, k)
        cur_key = _grow_int(cur_key, k)
        cur_imp = _grow_float(cur_imp, k)
        kbuf = _grow_int(kbuf, k)
        rbuf = _grow_float(rbuf, k)
        gbuf = _grow_float(gbuf, k)
        for c in range(k):  # contact identity: its pair and its place within the pair
            same = c > 0 and ci[c - 1, 0] == ci[c, 0] and ci[c - 1, 1] == ci[c, 1]
            same = same and ci[c - 1, 2] == ci[c, 2]
            cur_key[c, 0] = ci[c, 0]
            cur_key[c, 1] = ci[c, 1]
            cur_key[c, 2] = ci[c, 2]
            cur_key[c, 3] = cur_key[c - 1, 3] + 1 if same else 0
            cur_imp[c, 0] = 0.0
            cur_imp[c, 1] = 0.0
        if prows.shape[0] < prev_count[0]:
            prows = np.zeros(2 * prev_count[0], dtype=np.int64)
        index_previous(prev_key, prev_count[0], n_bodies, pstart, prows)
        step_rho = 0.0
        step_method = 0
        _jacobians(ci, cf, k, pose, jac)
        # 3. islands
        failed_step = False
        n_isl, cstart = partition_islands_kernel(
            ci, k, n_bodies, parent, island_of_root, body_island, order, bstart, border
        )
        cur_isl = _grow_int(cur_isl, n_isl)
        for i in range(n_bodies):
            v_new[i, 0] = v_star[i, 0]
            v_new[i, 1] = v_star[i, 1]
            v_new[i, 2] = v_star[i, 2]
        # 4. solve each island
        for g in range(n_isl):
            nb = bstart[g + 1] - bstart[g]
            kk = cstart[g + 1] - cstart[g]
            n = 4 * kk
            for s in range(nb):
                slot_of[border[bstart[g] + s]] = s
            w = wb[:nb]
            vs = vsb[:nb]
            v0 = v0b[:nb]
            for s in range(nb):
                i = border[bstart[g] + s]
                for d in range(3):
                    w[s, d] = inv[i, d]
                    vs[s, d] = v_star[i, d]
                    v0[s, d] = twist[i, d]
            jac_i = jbuf[:kk]
            slot = sbuf[:kk]
            phi = cbuf[0, :kk]
            mu = cbuf[1, :kk]
            rest = cbuf[2, :kk]
            bias = cbuf[3, :kk]
            vn0 = cbuf[4, :kk]
            guess = bbuf[0, :n]
            any_e = False
            src = _find_island(prev_trip, prev_isl, prev_count[1], g, ci, order[cstart[g] :, 1], kk)
            for r in range(kk):
                c = order[cstart[g] + r, 1]
                for u2 in range(12):
                    jac_i[r, u2] = jac[c, u2]
                slot[r, 0] = slot_of[ci[c, 0]]
                slot[r, 1] = slot_of[ci[c, 1]] if ci[c, 1] >= 0 else -1
                phi[r] = cf[c, 4]
                mu[r] = cf[c, 5]
                rest[r] = cf[c, 6]
                any_e = any_e or rest[r] > 0.0
                bits = prev_trip[src + r, 3] if src >= 0 else 0
                cur_trip[cstart[g] + r, 0] = ci[c, 0]
                cur_trip[cstart[g] + r, 1] = ci[c, 1]
                cur_trip[cstart[g] + r, 2] = ci[c, 2]
                guess[r] = (bits & 1) != 0
                guess[kk + 2 * r] = (bits & 2) != 0
                guess[kk + 2 * r + 1] = (bits & 4) != 0
                guess[3 * kk + r] = (bits & 8) != 0
            for r in range(kk):
                acc = contact_velocity(jac_i, slot, r, v0)[0]
                vn0[r] = acc
                bias[r] = normal_bias(phi[r], acc, rest[r], h, threshold, slop)
            stats[S_MAX_SIZE] = max(stats[S_MAX_SIZE], n)
            v_isl = vib[:nb]
            rr = rbuf[:kk]
            gg = gbuf[:kk]
            nsgs_done = False
            if kk >= nsgs_min:
                keys = kbuf[:kk]
                for r in range(kk):
                    keys[r] = cur_key[order[cstart[g] + r, 1]]
                warm_impulses(keys, prev_key, prev_imp, pstart, prows, rr)
                ok, sweeps, rho = nsgs_kernel(
                    jac_i, slot, w, vs, bias, mu, rr, nsgs_tol, max_sweeps, v_isl, gg, False
                )
                grow = energy_grew(kinetic(w, v_isl), kinetic(w, vs), ENERGY_SLACK)
                if ok and any_e and grow:
                    stats[S_GUARDS] += 1
                    for r in range(kk):
                        bias[r] = normal_bias(phi[r], vn0[r], 0.0, h, threshold, slop)
                    ok, sweeps2, rho = nsgs_kernel(
                        jac_i, slot, w, vs, bias, mu, rr, nsgs_tol, max_sweeps, v_isl, gg, False
                    )
                    sweeps += sweeps2
                stats[S_PIVOTS] += sweeps
                if not ok and kk <= dense_max:
                    # finish with the dense LCP: Lemke warm-started from the island's basis
                    # of the previous step when Lemke answered it (``guess``; else empty)
                    stats[S_NSGS_FINISHED] += 1
                    nsgs_done = False
                else:
                    nsgs_done = True
            if nsgs_done:
                step_rho = max(step_rho, rho)
                step_method = 2
                if not ok:
                    failed_step = True
                    finite = rho < np.inf
                    _log_failure(log, stats, it, kk, 2 if finite else 5, sweeps, 2)
                    if not finite:
                        v_isl[:, :] = 0.0
                        rr[:, :] = 0.0
                cur_isl[g, 0] = cstart[g]
                cur_isl[g, 1] = -1  # no basis: the next step warm-starts from impulses
                for r in range(kk):
                    c = order[cstart[g] + r, 1]
                    cur_imp[c, 0] = rr[r, 0]
                    cur_imp[c, 1] = rr[r, 1]
                    cur_trip[cstart[g] + r, 3] = 0
                for s in range(nb):
                    i = border[bstart[g] + s]
                    for d in range(3):
                        v_new[i, d] = v_isl[s, d]
                dq = dqb[:nb]
                ok, sweeps, m = correct_positions(
                    jac_i, slot, w, vs, v_isl, phi, h, beta, nsgs_tol, max_sweeps, dq, slop
                )
                stats[S_PIVOTS] += sweeps
                if not ok:
                    _log_failure(log, stats, it, m, 2, sweeps, 1)
                    failed_step = True
                elif m > 0:
                    for s in range(nb):
                        i = border[bstart[g] + s]
                        moved[i] = True
                        for d in range(3):
                            dq_all[i, d] = dq[s, d]
                for s in range(nb):
                    slot_of[border[bstart[g] + s]] = -1
                continue
            abuf = _grow_float(abuf, n * n)
            A = abuf[: n * n].reshape((n, n))
            q = lbuf[0, :n]
            assemble_kernel(jac_i, slot, w, vs, bias, mu, A, q)
            unit = nondimensionalise(A, 3 * kk)
            z = lbuf[1, :n]
            basis = bbuf[1, :n]
            code, its = _island_solve(A, q, guess, z, basis, tol, stats, unit, v_unit)
            if code == CODE_SOLVED and any_e:
                # energy guard (Kane and Levinson): re-solve inelastically if energy grows
                impulse_velocity(jac_i, slot, w, vs, z, v_isl)
                if energy_grew(kinetic(w, v_isl), kinetic(w, vs), ENERGY_SLACK):
                    stats[S_GUARDS] += 1
                    for r in range(kk):
                        q[r] -= bias[r]
                        bias[r] = normal_bias(phi[r], vn0[r], 0.0, h, threshold, slop)
                        q[r] += bias[r]
                    code, its2 = _island_solve(A, q, guess, z, basis, tol, stats, unit, v_unit)
                    its += its2
            if code != CODE_SOLVED:
                _log_failure(log, stats, it, n, code, its, 0)
                failed_step = True
                v_isl[:, :] = 0.0
                cur_isl[g, 0] = cstart[g]
                cur_isl[g, 1] = -1  # no basis to reuse
                step_rho = np.inf
            else:
                impulse_velocity(jac_i, slot, w, vs, z, v_isl)
                solved = False
                for r in range(kk):
                    rr[r, 0] = z[r]
                    rr[r, 1] = z[kk + 2 * r] - z[kk + 2 * r + 1]
                    solved = solved or z[r] > 0.0
                    c = order[cstart[g] + r, 1]
                    cur_imp[c, 0] = rr[r, 0]
                    cur_imp[c, 1] = rr[r, 1]
                if solved:
                    delassus_blocks(jac_i, slot, w, gg)
                    vchk = v0b[:nb]  # the twists were read already: reuse as scratch
                    rho = natural_residual(jac_i, slot, w, vs, bias, mu, rr, gg, vchk)
                    step_rho = max(step_rho, rho)
                    step_method = max(step_method, 1)
                cur_isl[g, 0] = cstart[g]
                cur_isl[g, 1] = kk
                for r in range(kk):
                    cur_trip[cstart[g] + r, 3] = (
                        (1 if basis[r] else 0)
                        | (2 if basis[kk + 2 * r] else 0)
                        | (4 if basis[kk + 2 * r + 1] else 0)
                        | (8 if basis[3 * kk + r] else 0)
                    )
            for s in range(nb):
                i = border[bstart[g] + s]
                for d in range(3):
                    v_new[i, d] = v_isl[s, d]
            # 6. post-stabilisation of the penetrations (added after the integration)
            dq = dqb[:nb]
            code, its, m = post_stabilise(jac_i, slot, w, v_isl, phi, A, unit, h, beta, tol, dq)
            stats[S_PIVOTS] += its
            if code != CODE_SOLVED:
                _log_failure(log, stats, it, m, code, its, 1)
                failed_step = True
            elif m > 0:
                for s in range(nb):
                    i = border[bstart[g] + s]
                    moved[i] = True
                    for d in range(3):
                        dq_all[i, d] = dq[s, d]
            for s in range(nb):
                slot_of[border[bstart[g] + s]] = -1
        # 5. integrate (semi-implicit Euler), then the position corrections
        energy_added = 0.0
        for i in range(n_bodies):
            for d in range(3):
                twists[it + 1, i, d] = v_new[i, d]
                poses[it + 1, i, d] = pose[i, d] + h * v_new[i, d]
                if moved[i]:
                    poses[it + 1, i, d] += dq_all[i, d]
            if moved[i]:
                energy_added += body_f[i, 1] * (dq_all[i, 0] * gx + dq_all[i, 1] * gy)
            moved[i] = False
        lifted[it] = -energy_added + 0.0
        residuals[it] = step_rho
        methods[it] = step_method
        if failed_step:
            stats[S_FAILED_STEPS] += 1
        # remember this step's islands and bases for the next warm start
        prev_trip, cur_trip = cur_trip, prev_trip
        prev_isl, cur_isl = cur_isl, prev_isl
        prev_key, cur_key = cur_key, prev_key
        prev_imp, cur_imp = cur_imp, prev_imp
        prev_count[0] = k
        prev_count[1] = n_isl
    return ci, cf, prev_trip, prev_isl, prev_key, prev_imp
