"""The certificate of an LCP answer: how far ``z`` is from solving ``LCP(M, q)``.

The linear complementarity problem ``LCP(M, q)`` asks for ``z`` with

    z >= 0,    w = M z + q >= 0,    z . w = 0.

Every solver's answer is re-checked with :func:`lcp_residual` after solving, whatever the
solver says about itself. The residual (zero exactly at a solution) is

    r(z) = max(-min_i z_i, -min_i w_i, |z . w|),

and the answer is accepted when the relative residual

    rho(z) = max(-min z / s_z, -min w / s_w, |z . w| / (s_z s_w)) <= tol,
    s_z = max(1, |z|_inf),    s_w = max(1, |q|_inf, |M|_inf |z|_inf),

i.e. each part is measured against its own size: the rounding errors of ``w`` are about
``eps * (|M||z| + |q|)`` and those of ``z . w`` about ``|z|`` times that, so the test does not
depend on the units of ``z`` or ``w``. Siconos measures the error of an LCP answer by the
natural map instead (:func:`projection_error`).

These are pure functions on float arrays (``M`` of shape ``(n, n)``, ``q``, ``z`` and ``w``
of shape ``(n,)``). :func:`certificate_kernel` is their numba twin, called by the compiled
solvers so that the re-check costs no Python calls; it computes the same numbers (``w`` summed
row by row in index order, as numpy's product is for small ``n``; equal to ``1e-15`` relative
in general).

>>> import numpy as np
>>> M = np.array([[2.0, 1.0], [1.0, 2.0]]); q = np.array([-5.0, -6.0])
>>> r, rho = lcp_residual(M, q, np.array([4.0, 7.0]) / 3.0)
>>> bool(rho <= 1e-9)
True
>>> r, rho = lcp_residual(M, q, np.array([-1.0, 0.0]))  # w = (-7, -7), s_z = 1, s_w = 6
>>> r, round(rho, 6)
(7.0, 1.166667)
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["certificate_kernel", "lcp_residual", "projection_error", "residuals"]


def residuals(M: np.ndarray, q: np.ndarray, z: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """``(r, rho)`` for given finite ``z`` and ``w = M z + q`` (see the module docstring)."""
    if q.shape[0] == 0:
        return 0.0, 0.0
    neg_z = max(0.0, -float(z.min()))
    neg_w = max(0.0, -float(w.min()))
    gap = abs(float(z @ w))
    z_norm = float(np.abs(z).max())
    s_z = max(1.0, z_norm)
    s_w = max(1.0, float(np.abs(q).max()), float(np.abs(M).sum(axis=1).max()) * z_norm)
    r = max(neg_z, neg_w, gap)
    rho = max(neg_z / s_z, neg_w / s_w, gap / (s_z * s_w))
    return r, rho


def lcp_residual(M: np.ndarray, q: np.ndarray, z: np.ndarray) -> tuple[float, float]:
    """Return ``(r, rho)``: the residual ``max(-min z, -min w, |z . w|)`` and its relative form.

    ``w = M z + q`` is recomputed here. A non-finite ``z`` gives ``(inf, inf)``.
    """
    if not np.isfinite(z).all():
        return np.inf, np.inf
    return residuals(M, q, z, M @ z + q)


def projection_error(q: np.ndarray, z: np.ndarray, w: np.ndarray) -> float:
    """Siconos' error ``||z - max(0, z - w)||_2 / max(1, ||q||_2)`` (natural map).

    Zero exactly at a solution: ``z - max(0, z - w) = min(z, w)`` componentwise.
    """
    if q.shape[0] == 0:
        return 0.0
    m = np.minimum(z, w)
    return float(np.sqrt(m @ m) / max(1.0, float(np.sqrt(q @ q))))


@numba.njit(cache=True)
def certificate_kernel(
    M: np.ndarray, q: np.ndarray, z: np.ndarray, w: np.ndarray
) -> tuple[float, float, float]:
    """``(r, rho, projection_error)`` of a finite ``z``; writes ``w = M z + q`` into ``w``.

    Compiled, one pass over ``M``; ``z`` and ``w`` ``(n,)``. The same quantities as
    :func:`residuals` and :func:`projection_error`.
    """
    n = q.shape[0]
    if n == 0:
        return 0.0, 0.0, 0.0
    # w = M z + q and the row sums of |M|, four rows at a time (independent sums keep the
    # processor busy; each row is still summed in index order)
    m_norm = 0.0
    i = 0
    while i + 4 <= n:
        s0 = s1 = s2 = s3 = 0.0
        a0 = a1 = a2 = a3 = 0.0
        for j in range(n):
            zj = z[j]
            m0, m1, m2, m3 = M[i, j], M[i + 1, j], M[i + 2, j], M[i + 3, j]
            s0 += m0 * zj
            s1 += m1 * zj
            s2 += m2 * zj
            s3 += m3 * zj
            a0 += abs(m0)
            a1 += abs(m1)
            a2 += abs(m2)
            a3 += abs(m3)
        w[i], w[i + 1], w[i + 2], w[i + 3] = s0 + q[i], s1 + q[i + 1], s2 + q[i + 2], s3 + q[i + 3]
        m_norm = max(m_norm, max(max(a0, a1), max(a2, a3)))
        i += 4
    while i < n:
        s = 0.0
        row = 0.0
        for j in range(n):
            s += M[i, j] * z[j]
            row += abs(M[i, j])
        w[i] = s + q[i]
        m_norm = max(m_norm, row)
        i += 1
    z_min = np.inf
    w_min = np.inf
    gap = 0.0
    z_norm = 0.0
    q_norm = 0.0
    mm = 0.0
    qq = 0.0
    for i in range(n):
        zi = z[i]
        wi = w[i]
        z_min = min(z_min, zi)
        w_min = min(w_min, wi)
        gap += zi * wi
        z_norm = max(z_norm, abs(zi))
        q_norm = max(q_norm, abs(q[i]))
        m = min(zi, wi)
        mm += m * m
        qq += q[i] * q[i]
    neg_z = max(0.0, -z_min)
    neg_w = max(0.0, -w_min)
    gap = abs(gap)
    s_z = max(1.0, z_norm)
    s_w = max(1.0, max(q_norm, m_norm * z_norm))
    r = max(neg_z, max(neg_w, gap))
    rho = max(neg_z / s_z, max(neg_w / s_w, gap / (s_z * s_w)))
    return r, rho, math.sqrt(mm) / max(1.0, math.sqrt(qq))


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
certificate_compiled = certificate_kernel
