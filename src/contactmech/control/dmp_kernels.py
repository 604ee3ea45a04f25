"""The compiled rollout of a DMP: RK4 in phase time with the forcing term evaluated in the loop.

:func:`dmp_rollout_kernel` integrates ``d/ds (y, z) = (z, α_z (β_z (g - y) - z) + f(x))``,
``x = exp(-α_x s)``, with ``n`` classical RK4 steps of ``h`` (phase time ``s = t / τ``;
:meth:`contactmech.control.dmp.DMP.rollout`). The forcing term is the normalised Gaussian
basis of :meth:`~contactmech.control.dmp.DMP.forcing`,

    f_d(x) = x · scale_d · Σ_i ψ_i(x) w_di / Σ_i ψ_i(x),   ψ_i = exp(-h_i (x - c_i)²),

normalised in log space (the largest ``ψ`` is 1), evaluated at each half step instead of
being tabulated first: a rollout of ``10⁶`` steps with ``1000`` basis functions would tabulate
``2·10⁹`` values (16 GB). A ``ψ`` whose logarithm lies more than 745 below the largest is 0 in
float64 and is skipped, which is exact and leaves only the few basis functions near ``x``.
``tests/control/test_dmp_kernels.py`` checks it against the tabulated numpy forcing.

>>> import numpy as np
>>> c = np.exp(-25 / 3 * np.linspace(0, 1, 5)); w = 1 / np.append(np.diff(c), np.diff(c)[-1]) ** 2
>>> ys, zs = dmp_rollout_kernel(np.zeros(1), np.ones(1), np.ones(1), np.zeros((1, 5)), c, w,
...                               25 / 3, 25.0, 6.25, 1e-3, 1000)
>>> round(float(ys[-1, 0]), 6)  # no forcing, critically damped: 1 - (1 + 12.5) e^-12.5 at s = 1
0.99995
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["dmp_rollout_kernel"]

#: ``exp`` of anything below this is exactly 0 in float64.
_UNDERFLOW = -745.2


@njit(cache=True)
def _forcing(
    x: float,
    scale: np.ndarray,
    weights: np.ndarray,
    centres: np.ndarray,
    widths: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    n_basis = centres.shape[0]
    top = -np.inf
    for i in range(n_basis):
        d = x - centres[i]
        top = max(top, -widths[i] * d * d)
    total = 0.0
    out[:] = 0.0
    for i in range(n_basis):
        d = x - centres[i]
        e = -widths[i] * d * d - top
        if e < _UNDERFLOW:
            continue
        psi = math.exp(e)
        total += psi
        for k in range(out.shape[0]):
            out[k] += psi * weights[k, i]
    for k in range(out.shape[0]):
        out[k] = out[k] / total * x * scale[k]


@njit(cache=True)
def dmp_rollout_kernel(
    start: np.ndarray,
    goal: np.ndarray,
    scale: np.ndarray,
    weights: np.ndarray,
    centres: np.ndarray,
    widths: np.ndarray,
    alpha_x: float,
    alpha_z: float,
    beta_z: float,
    h: float,
    n: int,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """``n`` RK4 steps of ``h`` from rest at ``start`` ``(D,)`` towards ``goal``; ``scale``
    ``(D,)``, ``weights`` ``(D, B)``, ``centres`` and ``widths`` ``(B,)``. Returns ``y`` and
    ``z`` ``(n + 1, D)`` (module docstring)."""
    dims = start.shape[0]
    ys = np.empty((n + 1, dims))
    zs = np.empty((n + 1, dims))
    y = start.copy()
    z = np.zeros(dims)
    ys[0], zs[0] = y, z
    f0, f1, f2 = np.empty(dims), np.empty(dims), np.empty(dims)
    _forcing(1.0, scale, weights, centres, widths, f0)
    for k in range(n):
        _forcing(
            math.exp(-alpha_x * ((2 * k + 1) * (0.5 * h))), scale, weights, centres, widths, f1
        )
        _forcing(
            math.exp(-alpha_x * ((2 * k + 2) * (0.5 * h))), scale, weights, centres, widths, f2
        )
        for d in range(dims):
            k1y = z[d]
            k1z = alpha_z * (beta_z * (goal[d] - y[d]) - z[d]) + f0[d]
            y2, z2 = y[d] + 0.5 * h * k1y, z[d] + 0.5 * h * k1z
            k2y = z2
            k2z = alpha_z * (beta_z * (goal[d] - y2) - z2) + f1[d]
            y3, z3 = y[d] + 0.5 * h * k2y, z[d] + 0.5 * h * k2z
            k3y = z3
            k3z = alpha_z * (beta_z * (goal[d] - y3) - z3) + f1[d]
            y4, z4 = y[d] + h * k3y, z[d] + h * k3z
            k4y = z4
            k4z = alpha_z * (beta_z * (goal[d] - y4) - z4) + f2[d]
            y[d] = y[d] + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y)
            z[d] = z[d] + h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z)
        ys[k + 1], zs[k + 1] = y, z
        f0[:] = f2
    return ys, zs


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
dmp_rollout_compiled = dmp_rollout_kernel
