"""Projected Gauss-Seidel / successive over-relaxation (PSOR) for the LCP.

Cryer (1971); Cottle, Pang & Stone, *The Linear Complementarity Problem* (1992), §5.2.
One sweep updates each component in turn with the newest values of the others,

    z_i <- max(0, z_i - omega (q_i + sum_j M_ij z_j) / M_ii),    0 < omega < 2.

For symmetric positive semidefinite ``M`` with a positive diagonal this is the projected
coordinate descent on ``f(z) = z.Mz/2 + q.z`` over ``z >= 0`` and converges to a solution when
one exists (Cottle-Pang-Stone Thm. 5.2.4); strict diagonal dominance also suffices. The
non-symmetric Stewart-Trinkle matrices are outside this class: use Lemke's method there.

Convergence test: after every sweep the certificate of
:func:`contactmech.lcp.certificate.certificate_kernel` (relative residual ``<= tol``), the
same test the answer must pass afterwards, so convergence and acceptance never disagree.

:func:`pgs_kernel` is compiled (numba ``njit``): ``solve(method="pgs")``, the ``auto``
policy of :mod:`.policy` and the compiled simulator's island solve all call it.

>>> import numpy as np
>>> z, code, sweeps = pgs_kernel(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]),
...                              np.zeros(2), 1.0, 1e-12, 1000)
>>> np.round(z * 3, 9).tolist(), code
([4.0, 7.0], 0)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from contactmech.lcp.certificate import certificate_kernel
from contactmech.lcp.result import (
    CODE_DIVERGED,
    CODE_ITERATION_LIMIT,
    CODE_SOLVED,
    CODE_UNSUITABLE,
)

__all__ = ["PGS_DEFAULT_MAX_ITERATIONS", "PGS_DIVERGENCE_LIMIT", "pgs_kernel"]

PGS_DEFAULT_MAX_ITERATIONS = 10_000
"""Sweep limit used when none is given."""

PGS_DIVERGENCE_LIMIT = 1e50
"""An iterate entry beyond this magnitude means divergence (stops before any overflow)."""


@njit(cache=True)
def pgs_kernel(
    M: np.ndarray,
    q: np.ndarray,
    z0: np.ndarray,
    omega: float,
    tol: float,
    max_iterations: int,
) -> tuple[np.ndarray, int, int]:
    """Projected SOR from ``z0``; return ``(z, code, sweeps)``.

    Parameters
    ----------
    M:
        ``(n, n)`` float64 matrix with a positive diagonal (else ``CODE_UNSUITABLE``).
    q:
        ``(n,)`` float64 vector.
    z0:
        ``(n,)`` float64 starting point (projected onto ``z >= 0``).
    omega:
        Relaxation factor in ``(0, 2)`` (1 = Gauss-Seidel).
    tol:
        Relative certificate tolerance (see module docstring).
    max_iterations:
        Sweep limit.

    Returns
    -------
    z:
        ``(n,)`` last iterate (finite).
    code:
        ``CODE_SOLVED``, ``CODE_ITERATION_LIMIT``, ``CODE_DIVERGED`` or ``CODE_UNSUITABLE``.
    sweeps:
        Number of sweeps made.
    """
    n = q.shape[0]
    z = np.empty(n)
    w = np.empty(n)
    for i in range(n):
        z[i] = max(z0[i], 0.0)
    for i in range(n):
        if not M[i, i] > 0.0:
            return z, CODE_UNSUITABLE, 0
    if certificate_kernel(M, q, z, w)[1] <= tol:
        return z, CODE_SOLVED, 0
    for sweep in range(1, max_iterations + 1):
        for i in range(n):
            acc = 0.0
            for j in range(n):
                acc += M[i, j] * z[j]
            zi = z[i] - omega * (acc + q[i]) / M[i, i]
            if zi > PGS_DIVERGENCE_LIMIT:
                return z, CODE_DIVERGED, sweep
            z[i] = zi if zi > 0.0 else 0.0
        if certificate_kernel(M, q, z, w)[1] <= tol:
            return z, CODE_SOLVED, sweep
    return z, CODE_ITERATION_LIMIT, max_iterations
