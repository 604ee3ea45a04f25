"""Compiled island pieces of the compiled step: the island's Stewart–Trinkle matrix, the
warm-started solve, the impulses, and the position post-stabilisation.

:func:`assemble_kernel` builds the LCP of :func:`~.stewart_trinkle.lcp_matrices` from the
contacts' Jacobian rows without forming ``J`` (each contact row touches at most two bodies,
so ``J W Jᵀ`` is summed over the bodies two contacts share). :func:`solve_kernel` solves
``LCP(A, q)`` by the rows of the ``auto`` policy (:mod:`contactmech.lcp.policy`, which
``lcp.solve`` reads too): ``z = 0`` when ``q >= 0``; else
:func:`~contactmech.lcp.lemke_kernels.lemke_warm_kernel` with the complementary basis
guessed from the previous step as its warm start (one solve of ``A_BB z_B = -q_B``, kept
if ``z_B >= 0`` and ``w_N >= 0``) and the covering vector ``e``, then the policy's other
covering vectors, PGS and enumeration (the same compiled kernels ``lcp.solve`` runs). Every
answer passes the certificate of :mod:`contactmech.lcp.certificate` (relative residual
``<= tol``) or the solve reports failure. :func:`impulse_velocity` is
:func:`~.stewart_trinkle.apply_impulses`, :func:`post_stabilise` is
:func:`~.stabilization.stabilize_positions` for one island (both take the right-hand side
from :func:`~.stabilization.correction_rhs`, as NSGS's :func:`~.nsgs.correct_positions` does).

>>> A = np.array([[2.0, 1.0], [1.0, 2.0]]); q = np.array([-5.0, -6.0])
>>> z = np.zeros(2); basis = np.zeros(2, dtype=np.bool_)
>>> code, pivots, warm = solve_kernel(A, q, np.ones(2, dtype=np.bool_), z, basis, 1e-9)
>>> code, pivots, bool(warm), (z * 3).round(12).tolist(), basis.tolist()
(0, 0, True, [4.0, 7.0], [True, True])
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.dynamics.lcp_layout import stewart_trinkle_layout
from contactmech.dynamics.stabilization import correction_rhs
from contactmech.lcp.certificate import certificate_kernel
from contactmech.lcp.enumeration import enumerate_kernel
from contactmech.lcp.lemke import default_max_pivots
from contactmech.lcp.lemke_kernels import lemke_warm_kernel
from contactmech.lcp.pgs import PGS_DEFAULT_MAX_ITERATIONS, pgs_kernel
from contactmech.lcp.policy import (
    ALGO_LEMKE,
    ALGO_PGS,
    AUTO_PLAN,
    PLAN_ALGORITHM,
    PLAN_CONCLUSIVE,
    PLAN_CONDITION,
    PLAN_COVERING,
    PLAN_WARM,
    applies,
    covering_vector,
)
from contactmech.lcp.result import CODE_NO_SOLUTION, CODE_SOLVED

__all__ = [
    "CODE_FAILED_CHECK",
    "assemble_kernel",
    "contact_velocity",
    "impulse_velocity",
    "kinetic",
    "post_stabilise",
    "solve_kernel",
]

#: Code of an answer that Lemke's method called solved but that failed the certificate.
CODE_FAILED_CHECK = 6


@njit(cache=True)
def solve_kernel(
    A: np.ndarray,
    q: np.ndarray,
    guess: np.ndarray,
    z: np.ndarray,
    basis: np.ndarray,
    tol: float,
    symmetric: bool = False,
) -> tuple[int, int, bool]:
    """Solve ``LCP(A (n, n), q (n,))`` into ``z (n,)``; ``guess (n,)`` bool warm basis.

    ``basis (n,)`` receives the final complementary basis (``z_i`` basic). Returns ``(code,
    pivots, warm)``: ``code`` a ``CODE_*`` of :mod:`contactmech.lcp.result` (``CODE_SOLVED``
    only when the certificate passed, :data:`CODE_FAILED_CHECK` when it did not), ``warm``
    whether the guessed basis was the answer, ``pivots`` the Lemke pivots made. The attempts
    are the rows of :data:`contactmech.lcp.policy.AUTO_PLAN`, as ``lcp.solve``'s ``auto``
    makes them; ``symmetric`` is the caller's word that ``A`` is symmetric PSD (as the
    correction LCP is: the condition of the PGS row). When the walk ends without an answer
    (every row failed, or a conclusive row found none), the first attempt's code and iterate
    are returned (the simulator logs why its first solve failed; ``lcp.solve`` reports the
    conclusive row's status instead).
    """
    n = q.shape[0]
    low = np.inf
    for i in range(n):
        low = min(low, q[i])
    if low >= 0.0:
        z[:] = 0.0
        basis[:] = False
        return CODE_SOLVED, 0, False
    limit = default_max_pivots(n)
    w = np.empty(n)
    d = np.empty(n)
    pivots = 0
    first = -1
    warm = False
    no_guess = np.zeros(n, dtype=np.bool_)
    for row in range(AUTO_PLAN.shape[0]):
        if not applies(AUTO_PLAN[row, PLAN_CONDITION], n, symmetric):
            continue
        algorithm = AUTO_PLAN[row, PLAN_ALGORITHM]
        if algorithm == ALGO_LEMKE:
            covering_vector(AUTO_PLAN[row, PLAN_COVERING], d)
            start = guess if AUTO_PLAN[row, PLAN_WARM] == 1 else no_guess
            zz, code, its, bb = lemke_warm_kernel(A, q, d, limit, start)
            warm = AUTO_PLAN[row, PLAN_WARM] == 1 and its == 0
            pivots += its
        else:
            if algorithm == ALGO_PGS:
                zz, code, _ = pgs_kernel(A, q, np.zeros(n), 1.0, tol, PGS_DEFAULT_MAX_ITERATIONS)
            else:
                zz, code, _ = enumerate_kernel(A, q, tol)
            bb = zz > 0.0
        if code == CODE_SOLVED and certificate_kernel(A, q, zz, w)[1] > tol:
            code = CODE_FAILED_CHECK
        if first < 0 or code == CODE_SOLVED:
            z[:] = zz
            basis[:] = bb
        if first < 0:
            first = code
        if code == CODE_SOLVED:
            return code, pivots, warm
        if AUTO_PLAN[row, PLAN_CONCLUSIVE] == 1 and code == CODE_NO_SOLUTION:
            break
    return first, pivots, False


@njit(cache=True)
def contact_velocity(
    jac: np.ndarray, slot: np.ndarray, c: int, v: np.ndarray
) -> tuple[float, float]:
    """``(J_n v, J_t v)`` of contact ``c``: its rows ``jac[c]`` ``(4 dof,)`` (``2 dof e + d``:
    normal, ``2 dof e + dof + d``: tangent, for its bodies ``e = 0, 1`` at the island slots
    ``slot[c]``, ``-1`` for static geometry) against the island's velocities ``v`` ``(b,
    dof)``: ``dof = 3`` for bodies' twists; the robot step's slots are longer (an arm's
    scaled joint rates, :mod:`.robot_kernels`)."""
    dof = v.shape[1]
    vn = 0.0
    vt = 0.0
    for e in range(2):
        s = slot[c, e]
        if s < 0:
            continue
        for d in range(dof):
            vn += jac[c, 2 * dof * e + d] * v[s, d]
            vt += jac[c, 2 * dof * e + dof + d] * v[s, d]
    return vn, vt


@njit(cache=True)
def assemble_kernel(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_star: np.ndarray,
    bias: np.ndarray,
    mu: np.ndarray,
    A: np.ndarray,
    q: np.ndarray,
) -> None:
    """The Stewart–Trinkle LCP ``A (4K, 4K)``, ``q (4K,)`` of one island (the matrix of
    :func:`~.stewart_trinkle.lcp_matrices`, unknowns ``(c_n, beta interleaved, lambda)``).

    ``jac (K, 4 dof)``: per contact ``(J_n, J_t)`` rows of body ``a`` then body ``b`` (``dof``
    each, zeros if ``b`` is static; :func:`contact_velocity`); ``slot (K, 2)`` the bodies'
    positions in the island (``-1``: static); ``w (nb, dof)`` inverse masses; ``v_star (nb,
    dof)``; ``bias, mu (K,)``. The
    Delassus blocks are summed over the bodies two contacts share (never forming ``J``) and
    laid out by :func:`~.lcp_layout.stewart_trinkle_layout`, as the Python island solve does.
    """
    k = jac.shape[0]
    dof = w.shape[1]
    g_nn = np.empty((k, k))
    g_nd = np.empty((k, 2 * k))
    g_dn = np.empty((2 * k, k))
    g_dd = np.empty((2 * k, 2 * k))
    u_n = np.empty(k)
    u_d = np.empty(2 * k)
    for c1 in range(k):
        for c2 in range(k):
            nn = 0.0
            nt = 0.0
            tn = 0.0
            tt = 0.0
            for e1 in range(2):
                s1 = slot[c1, e1]
                if s1 < 0:
                    continue
                for e2 in range(2):
                    if slot[c2, e2] != s1:
                        continue
                    o1 = 2 * dof * e1
                    o2 = 2 * dof * e2
                    for d in range(dof):
                        wd = w[s1, d]
                        n1 = jac[c1, o1 + d] * wd
                        t1 = jac[c1, o1 + dof + d] * wd
                        nn += n1 * jac[c2, o2 + d]
                        nt += n1 * jac[c2, o2 + dof + d]
                        tn += t1 * jac[c2, o2 + d]
                        tt += t1 * jac[c2, o2 + dof + d]
            # the plane's two friction directions are +t and -t
            g_nn[c1, c2] = nn
            g_nd[c1, 2 * c2] = nt
            g_nd[c1, 2 * c2 + 1] = -nt
            g_dn[2 * c1, c2] = tn
            g_dn[2 * c1 + 1, c2] = -tn
            g_dd[2 * c1, 2 * c2] = tt
            g_dd[2 * c1, 2 * c2 + 1] = -tt
            g_dd[2 * c1 + 1, 2 * c2] = -tt
            g_dd[2 * c1 + 1, 2 * c2 + 1] = tt
    for c in range(k):
        vn, vt = contact_velocity(jac, slot, c, v_star)
        u_n[c] = vn + bias[c]
        u_d[2 * c] = vt
        u_d[2 * c + 1] = -vt
    stewart_trinkle_layout(g_nn, g_nd, g_dn, g_dd, mu, u_n, u_d, A, q)


@njit(cache=True)
def impulse_velocity(
    jac: np.ndarray, slot: np.ndarray, w: np.ndarray, vs: np.ndarray, z: np.ndarray, out: np.ndarray
) -> None:
    """``v+ = v* + W (J_nᵀ c_n + J_tᵀ (beta_+ - beta_-))`` for one island into ``out``."""
    k = jac.shape[0]
    nb, dof = vs.shape
    an = np.zeros((nb, dof))
    at = np.zeros((nb, dof))
    for c in range(k):
        cn = z[c]
        ft = z[k + 2 * c] - z[k + 2 * c + 1]
        for e in range(2):
            s = slot[c, e]
            if s < 0:
                continue
            for d in range(dof):
                an[s, d] += jac[c, 2 * dof * e + d] * cn
                at[s, d] += jac[c, 2 * dof * e + dof + d] * ft
    for s in range(nb):
        for d in range(dof):
            out[s, d] = vs[s, d] + w[s, d] * (an[s, d] + at[s, d])


@njit(cache=True)
def kinetic(w: np.ndarray, v: np.ndarray) -> float:
    """Kinetic energy ``v^T M v / 2`` of ``v (nb, dof)`` with ``M = 1 / w`` elementwise."""
    total = 0.0
    for s in range(v.shape[0]):
        for d in range(v.shape[1]):
            total += v[s, d] * v[s, d] / w[s, d]
    return 0.5 * total


@njit(cache=True)
def post_stabilise(
    jac: np.ndarray,
    slot: np.ndarray,
    w: np.ndarray,
    v_new: np.ndarray,
    phi: np.ndarray,
    A: np.ndarray,
    unit: float,
    h: float,
    beta: float,
    tol: float,
    dq: np.ndarray,
) -> tuple[int, int, int]:
    """Position correction ``dq (nb, dof)`` of one island (stage 6 of the module docstring;
    :func:`~.stabilization.stabilize_positions`). ``A`` is the island's LCP (its top-left
    block is ``unit J_n W J_nᵀ``, :func:`.contact_law.nondimensionalise`: the correction
    impulses are multiplied back by ``unit``). Returns ``(code, pivots, p)`` of the
    correction LCP of ``p`` unknowns (``code`` 0 also when nothing needed correcting; on
    failure ``dq`` is zero)."""
    dq[:, :] = 0.0
    pen = np.empty(phi.shape[0], dtype=np.int64)
    m = 0
    for c in range(phi.shape[0]):
        if phi[c] < 0.0:
            pen[m] = c
            m += 1
    if m == 0:
        return CODE_SOLVED, 0, 0
    q = np.empty(m)
    phi_pen = np.empty(m)
    vn = np.empty(m)
    for r in range(m):
        phi_pen[r] = phi[pen[r]]
        vn[r] = contact_velocity(jac, slot, pen[r], v_new)[0]
    if not correction_rhs(phi_pen, vn, h, beta, q):
        return CODE_SOLVED, 0, 0
    N = np.empty((m, m))
    for r in range(m):
        for u in range(m):
            N[r, u] = A[pen[r], pen[u]]
    p = np.zeros(m)
    basis = np.zeros(m, dtype=np.bool_)
    code, its, _ = solve_kernel(N, q, np.zeros(m, dtype=np.bool_), p, basis, tol, True)
    if code != CODE_SOLVED:
        return code, its, m
    nb, dof = w.shape
    an = np.zeros((nb, dof))
    for r in range(m):
        c = pen[r]
        for e in range(2):
            s = slot[c, e]
            if s < 0:
                continue
            for d in range(dof):
                an[s, d] += jac[c, 2 * dof * e + d] * p[r]
    for s in range(nb):
        for d in range(dof):
            dq[s, d] = w[s, d] * an[s, d] * unit
    return CODE_SOLVED, its, m
