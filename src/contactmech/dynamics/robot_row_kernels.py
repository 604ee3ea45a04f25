"""The rows of the compiled robot step: link elements, kept contacts, joint limits, Jacobians.

The kernels :func:`~.robot_kernels.run_robot_kernel` calls between detection and the island
solve, each the compiled form of a piece of the reference robot step (:mod:`.robot_step`,
:mod:`.robot_contacts`; the oracle tests are tests/dynamics/test_robot_kernels.py):
:func:`element_poses_kernel` places the link elements, :func:`filter_kernel` merges a
capsule's duplicate contacts and drops the contacts no joint motion can move,
:func:`limit_rows_kernel` lists the joint limits within reach, and :func:`rows_kernel` writes
every row in the island layout of :func:`~.island_kernels.assemble_kernel`, an arm's rows in
its Cholesky-scaled rates ``u = L^T q_d`` (``d^T J_p L^-T``; :mod:`.robot_step`).

>>> jac = np.zeros((1, 12)); node = np.zeros((1, 2), dtype=np.int64)
>>> lim = np.array([[0, 0, 1]]); l_inv = np.array([[[0.5, 0, 0], [0, 0, 0], [0, 0, 0]]])
>>> rows_kernel(np.zeros((0, 4), dtype=np.int64), np.zeros((0, 7)), 0, lim, 1, 0,
...             np.zeros((0, 3)), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64),
...             np.zeros((1, 2, 2)), l_inv, np.array([0, 1]), jac, node)
>>> jac[0, :3].tolist(), node[0].tolist()  # a lower limit's row e_0^T L^-T, on arm node 0
([0.5, 0.0, 0.0], [0, -1])
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.dynamics.robot_contacts import DUPLICATE_DISTANCE

__all__ = [
    "DEGENERATE_ROW",
    "element_poses_kernel",
    "filter_kernel",
    "limit_rows_kernel",
    "rows_kernel",
]

#: A contact whose normal row carries less than this fraction of its row's squared norm (in
#: the metric ``W``) is one no impulse can act on (:mod:`.robot_step`).
DEGENERATE_ROW = 1e-20


@njit(cache=True)
def element_poses_kernel(
    joints: np.ndarray, phi: np.ndarray, link: int, end: int, out: np.ndarray, e: int
) -> None:
    """Pose ``out[e] (3,)`` of a link element (:func:`~.robot_contacts.element_poses`): a core
    (``end`` -1) at the midpoint of its joints ``joints[link], joints[link + 1]``, a capsule
    circle at joint ``link + end``, at the link's angle ``phi[link]``."""
    if end < 0:
        out[e, 0] = 0.5 * (joints[link, 0] + joints[link + 1, 0])
        out[e, 1] = 0.5 * (joints[link, 1] + joints[link + 1, 1])
    else:
        out[e, 0] = joints[link + end, 0]
        out[e, 1] = joints[link + end, 1]
    out[e, 2] = phi[link]


@njit(cache=True)
def _link_row(
    joints: np.ndarray, link: int, px: float, py: float, dx: float, dy: float, l_inv: np.ndarray,
    out: np.ndarray, o: int, dof: int,
) -> None:  # fmt: skip
    """``out[o + k] = (d^T J_p L^-T)_k`` (``k < dof``, zero past the arm's ``n`` joints): the
    scaled row of the point ``p`` fixed to ``link`` along ``d``; ``J_p`` has column ``j <=
    link`` ``perp(p - p_j)`` (:mod:`.arm`)."""
    n = l_inv.shape[0]
    for k in range(dof):
        out[o + k] = 0.0
    for j in range(link + 1):
        col = -(py - joints[j, 1]) * dx + (px - joints[j, 0]) * dy
        for k in range(n):
            out[o + k] += col * l_inv[k, j]


@njit(cache=True)
def filter_kernel(
    ci: np.ndarray,
    cf: np.ndarray,
    k: int,
    n_bodies: int,
    e_robot: np.ndarray,
    e_link: np.ndarray,
    e_radius: np.ndarray,
    a_off: np.ndarray,
    joints: np.ndarray,
    l_inv: np.ndarray,
) -> int:
    """Compact the first ``k`` contacts ``ci, cf`` in place to those the reference robot step
    keeps, in order; returns their count.

    A capsule's end circle and core corner reporting one contact (same link and partner,
    points within :data:`~.robot_contacts.DUPLICATE_DISTANCE` of the element's radius,
    normals parallel to ``1e-9``) keep the deeper (``robot_contacts._not_duplicate``); an
    arm's contact with static geometry or another arm whose normal row carries at most
    :data:`DEGENERATE_ROW` of its rows' squared norm is dropped (``robot_step._resolvable``).
    ``joints (R, n_max + 1, 2)`` and ``l_inv (R, dof, dof)`` per arm."""
    keep = np.ones(k, dtype=np.bool_)
    lk = np.empty((k, 5), dtype=np.int64)
    for c in range(k):
        for s in range(2):
            x = ci[c, s]
            if x >= n_bodies:
                lk[c, 2 * s] = e_robot[x - n_bodies]
                lk[c, 2 * s + 1] = e_link[x - n_bodies]
            else:
                lk[c, 2 * s] = -1
                lk[c, 2 * s + 1] = x
        lk[c, 4] = ci[c, 2]
    for c in range(k):
        if ci[c, 0] < n_bodies and ci[c, 1] < n_bodies:
            continue  # body-body contacts are left as they are
        a = ci[c, 0]
        e = a - n_bodies if a >= n_bodies else ci[c, 1] - n_bodies
        tol = DUPLICATE_DISTANCE * max(e_radius[e], 1e-300)
        for j in range(c):
            if not keep[j] or (ci[j, 0] < n_bodies and ci[j, 1] < n_bodies):
                continue
            same = True
            for u in range(5):
                same = same and lk[j, u] == lk[c, u]
            if not same:
                continue
            close = math.hypot(cf[c, 0] - cf[j, 0], cf[c, 1] - cf[j, 1]) <= tol
            parallel = cf[c, 2] * cf[j, 2] + cf[c, 3] * cf[j, 3] > 1.0 - 1e-9
            if close and parallel:
                drop = c if cf[c, 4] >= cf[j, 4] else j
                keep[drop] = False
                if drop == c:
                    break
    dof = l_inv.shape[1]
    row = np.zeros(2 * dof)
    for c in range(k):
        a, b = ci[c, 0], ci[c, 1]
        if not keep[c] or a < n_bodies or 0 <= b < n_bodies:
            continue
        dn = dt = 0.0
        nx, ny = cf[c, 2], cf[c, 3]
        for x in (a, b):
            if x < n_bodies:
                continue
            r = e_robot[x - n_bodies]
            n = a_off[r + 1] - a_off[r]
            li = l_inv[r, :n, :n]
            link = e_link[x - n_bodies]
            _link_row(joints[r], link, cf[c, 0], cf[c, 1], nx, ny, li, row, 0, dof)
            _link_row(joints[r], link, cf[c, 0], cf[c, 1], -ny, nx, li, row, dof, dof)
            for u in range(dof):
                dn += row[u] * row[u]
                dt += row[dof + u] * row[dof + u]
        keep[c] = dn > DEGENERATE_ROW * (dn + dt)
    m = 0
    for c in range(k):
        if keep[c]:
            if m != c:
                ci[m, :] = ci[c, :]
                cf[m, :] = cf[c, :]
            m += 1
    return m


@njit(cache=True)
def limit_rows_kernel(
    a_off: np.ndarray,
    a_lim: np.ndarray,
    has_lim: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qd_star: np.ndarray,
    h: float,
    cdist: float,
    lim: np.ndarray,
    lim_phi: np.ndarray,
) -> int:
    """The joint limits within this step's reach ``h max(|q_d|, |q_d*|) + contact distance``
    (``robot_step._limits``): rows ``lim (L, 3)`` ``(arm, joint, sign)`` (sign +1 lower, -1
    upper) and gaps ``lim_phi (L,)``, arm by arm, joint by joint, lower first; returns ``L``
    (the buffers hold two rows per joint)."""
    m = 0
    for r in range(a_off.shape[0] - 1):
        if not has_lim[r]:
            continue
        for j in range(a_off[r], a_off[r + 1]):
            reach = h * max(abs(qd[j]), abs(qd_star[j])) + cdist
            for sign in (1, -1):
                gap = q[j] - a_lim[j, 0] if sign > 0 else a_lim[j, 1] - q[j]
                if gap < reach:
                    lim[m, 0] = r
                    lim[m, 1] = j - a_off[r]
                    lim[m, 2] = sign
                    lim_phi[m] = gap
                    m += 1
    return m


@njit(cache=True)
def rows_kernel(
    ci: np.ndarray,
    cf: np.ndarray,
    k: int,
    lim: np.ndarray,
    n_lim: int,
    n_bodies: int,
    poses: np.ndarray,
    e_robot: np.ndarray,
    e_link: np.ndarray,
    joints: np.ndarray,
    l_inv: np.ndarray,
    a_off: np.ndarray,
    jac: np.ndarray,
    node: np.ndarray,
) -> None:
    """Rows ``jac (k + L, 4 dof)`` in the layout of :func:`~.island_kernels.assemble_kernel`
    (side ``e``: normal at ``2 dof e + d``, tangent at ``2 dof e + dof + d``; ``dof`` of
    ``l_inv (R, dof, dof)``, at least 3, a body's rows padded with zeros) and each row's nodes
    ``node (k + L, 2)`` (bodies ``0 .. B-1``, arm ``r`` is ``B + r``, ``-1`` static):
    a body's ``(d, r x d)`` as the body step's, a link point's ``d^T J_p L^-T`` and a limit's
    ``sign e_j^T L^-T`` (frictionless); side ``b`` sees ``-n`` (:mod:`.robot_step`)."""
    dof = l_inv.shape[1]
    for c in range(k):
        px, py, nx, ny = cf[c, 0], cf[c, 1], cf[c, 2], cf[c, 3]
        for e in range(2):
            x = ci[c, e]
            o = 2 * dof * e
            for u in range(2 * dof):
                jac[c, o + u] = 0.0
            if x < 0:
                node[c, e] = -1
                continue
            mx, my = (nx, ny) if e == 0 else (-nx, -ny)
            tx, ty = -my + 0.0, mx + 0.0
            if x < n_bodies:
                node[c, e] = x
                rx = px - poses[x, 0]
                ry = py - poses[x, 1]
                jac[c, o + 0] = mx + 0.0
                jac[c, o + 1] = my + 0.0
                jac[c, o + 2] = (rx * my - ry * mx) + 0.0
                jac[c, o + dof] = tx
                jac[c, o + dof + 1] = ty
                jac[c, o + dof + 2] = (rx * ty - ry * tx) + 0.0
                continue
            r = e_robot[x - n_bodies]
            node[c, e] = n_bodies + r
            n = a_off[r + 1] - a_off[r]
            li = l_inv[r, :n, :n]
            link = e_link[x - n_bodies]
            _link_row(joints[r], link, px, py, mx, my, li, jac[c], o, dof)
            _link_row(joints[r], link, px, py, tx, ty, li, jac[c], o + dof, dof)
    for m in range(n_lim):
        c = k + m
        r, j, sign = lim[m, 0], lim[m, 1], lim[m, 2]
        node[c, 0] = n_bodies + r
        node[c, 1] = -1
        for u in range(4 * dof):
            jac[c, u] = 0.0
        n = a_off[r + 1] - a_off[r]
        for u in range(n):
            jac[c, u] = sign * l_inv[r, u, j] + 0.0
