"""Least squares under linear-matrix-inequality constraints, solved by Clarabel.

The identification problems that must stay physical (a convex limit surface, a positive
semidefinite pseudo-inertia) share one conic program:

    minimise ‖G x - h‖²   subject to   E x = e,   x_i ≥ 0 (i ∈ nonneg),   L_k x + l_k ∈ S₊,

where ``L_k x + l_k`` is the packed upper triangle of a symmetric matrix (Clarabel's
``PSDTriangleConeT``: columns of the upper triangle in turn, off-diagonals times √2; Goulart &
Chen, *Clarabel: an interior-point solver for conic programs with quadratic objectives*, 2024).

>>> import numpy as np
>>> lsq = conic_least_squares(np.eye(1), np.array([-2.0]), psd=[(svec_map([[[1.0]]]), None)])
>>> lsq.ok, round(float(lsq.x[0]), 6) + 0.0  # the 1 × 1 "matrix" x ⪰ 0: clipped to 0
(True, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

__all__ = ["ConicSolution", "conic_least_squares", "svec_map"]

_SQRT2 = float(np.sqrt(2.0))


@dataclass(frozen=True)
class ConicSolution:
    """``x`` ``(n,)``, Clarabel's status text, its iterations and ``ok`` (solved)."""

    x: np.ndarray
    status: str
    iterations: int
    ok: bool


def svec_map(blocks: Sequence[Sequence[Sequence[float]]] | np.ndarray) -> np.ndarray:
    """The packing of a linear matrix map: ``blocks`` ``(n, m, m)`` with ``S(x) = Σ x_j B_j``
    → ``(m (m + 1) / 2, n)`` rows ``svec(S(x))`` in Clarabel's order.

    >>> svec_map([[[1.0, 2.0], [2.0, 3.0]]]).ravel().round(4)
    array([1.    , 2.8284, 3.    ])
    """
    b = np.asarray(blocks, dtype=float)
    size = b.shape[1]
    rows = []
    for j in range(size):
        for i in range(j + 1):
            rows.append(b[:, i, j] * (1.0 if i == j else _SQRT2))
    return np.array(rows)


def conic_least_squares(
    g: np.ndarray,
    h: np.ndarray,
    *,
    eq: tuple[np.ndarray, np.ndarray] | None = None,
    nonneg: Sequence[int] = (),
    psd: Sequence[tuple[np.ndarray, np.ndarray | None]] = (),
) -> ConicSolution:
    """Solve the program of the module docstring; ``psd`` lists ``(L_k, l_k)`` (``l_k`` None:
    zero) with ``L_k`` from :func:`svec_map`. The objective is scaled by ``‖h‖²``."""
    n = g.shape[1]
    scale = max(float(h @ h), 1e-300)
    p = sp.csc_matrix(np.triu(2.0 * g.T @ g / scale))
    q = -2.0 * g.T @ h / scale
    rows: list[np.ndarray] = []
    rhs: list[np.ndarray] = []
    cones: list[object] = []
    if eq is not None and eq[0].shape[0]:
        rows.append(eq[0])
        rhs.append(eq[1])
        cones.append(clarabel.ZeroConeT(eq[0].shape[0]))
    if len(nonneg):
        rows.append(-np.eye(n)[list(nonneg)])
        rhs.append(np.zeros(len(nonneg)))
        cones.append(clarabel.NonnegativeConeT(len(nonneg)))
    for lk, offset in psd:
        m = round((math.sqrt(8 * lk.shape[0] + 1) - 1) / 2)
        rows.append(-lk)
        rhs.append(np.zeros(lk.shape[0]) if offset is None else offset)
        cones.append(clarabel.PSDTriangleConeT(m))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.max_iter = 200
    a = sp.csc_matrix(np.vstack(rows))
    sol = clarabel.DefaultSolver(p, q, a, np.concatenate(rhs), cones, settings).solve()
    x = np.asarray(sol.x, dtype=float)
    text = str(sol.status)
    ok = text in ("Solved", "AlmostSolved") and x.shape == (n,) and bool(np.all(np.isfinite(x)))
    return ConicSolution(x=x, status=text, iterations=int(sol.iterations), ok=ok)
