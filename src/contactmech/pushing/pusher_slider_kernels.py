"""A compiled time step of the pusher-slider model, for environments that step it millions of times.

:func:`pusher_slider_step_kernel` advances states ``(B, 4)`` ``(x, y, θ, p_y)`` under
constant inputs ``(B, 2)`` ``(v_n, v_t)`` for ``dt`` with ``substeps`` forward-Euler substeps of
:meth:`~contactmech.pushing.pusher_slider.PusherSlider.dynamics` (Hogan & Rodriguez, WAFR
2016, eqs. 4-7: the mode of each substep from the motion cone at its ``p_y``). It is the
compiled twin of :func:`pusher_slider_step`, which composes the model's own vectorised
dynamics; the tests compare the two on every mode.

The model enters as the tuple :func:`kernel_params` ``(c², ξ, μ, n_x, n_y, c_x, c_y)``.

>>> from contactmech.pushing import box_support, limit_surface
>>> from contactmech.pushing.pusher_slider import pusher_slider
>>> box = box_support(0.09, 0.09)
>>> model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
>>> x = pusher_slider_step_kernel(kernel_params(model), np.zeros((1, 4)),
...                                 np.array([[0.05, 0.0]]), 0.1, 4)
>>> x.round(12).tolist()  # a centred push translates the slider: 5 mm in 0.1 s
[[0.005, 0.0, 0.0, 0.0]]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from contactmech.pushing.pusher_slider import PusherSlider, PusherSliderMode

__all__ = ["kernel_params", "pusher_slider_step", "pusher_slider_step_kernel"]


Params = tuple[float, float, float, float, float, float, float]


def kernel_params(model: PusherSlider) -> Params:
    """``(c², ξ, μ, n_x, n_y, c_x, c_y)`` of ``model`` (``n`` the face normal, ``c`` the
    centre of friction, slider frame)."""
    n, cf = model.face.normal, model.ls.center
    return (
        float(model.ls.c**2),
        model.xi,
        float(model.mu),
        float(n[0]),
        float(n[1]),
        float(cf[0]),
        float(cf[1]),
    )


def pusher_slider_step(
    model: PusherSlider, states: np.ndarray, inputs: np.ndarray, dt: float, substeps: int
) -> np.ndarray:
    """Reference step: ``substeps`` Euler substeps of ``model.dynamics`` of each row's mode.

    ``states`` ``(B, 4)``, ``inputs`` ``(B, 2)``; returns ``(B, 4)``.
    """
    x = np.array(states, dtype=float)
    u = np.asarray(inputs, dtype=float)
    h = dt / substeps
    for _ in range(substeps):
        gu, gd = model.cone(x[:, 3])
        up = u[:, 1] > gu * u[:, 0]
        down = u[:, 1] < gd * u[:, 0]
        f = np.zeros_like(x)
        for mode, rows in (
            (PusherSliderMode.SLIDING_UP, up),
            (PusherSliderMode.SLIDING_DOWN, down),
            (PusherSliderMode.STICKING, ~(up | down)),
        ):
            if np.any(rows):
                f[rows] = model.dynamics(x[rows], u[rows], mode)
        x = x + h * f
    return x


@njit(cache=True)
def pusher_slider_step_kernel(  # pragma: no cover - compiled; compared with the reference
    params: Params,
    states: np.ndarray,
    inputs: np.ndarray,
    dt: float,
    substeps: int,
) -> np.ndarray:
    """Compiled :func:`pusher_slider_step` (module docstring); returns new states ``(B, 4)``."""
    c2, xi, mu, nx, ny, cx, cy = params
    tx, ty = -ny, nx  # t = z × n
    h = dt / substeps
    out = states.copy()
    for b in range(out.shape[0]):
        x, y, th, eta = out[b, 0], out[b, 1], out[b, 2], out[b, 3]
        vn, vt = inputs[b, 0], inputs[b, 1]
        for _ in range(substeps):
            g_up = (mu * c2 - xi * eta + mu * xi * xi) / (c2 + eta * eta - mu * xi * eta)
            g_dn = (-mu * c2 - xi * eta - mu * xi * xi) / (c2 + eta * eta + mu * xi * eta)
            wn, wt, slip = vn, vt, 0.0
            if vt > g_up * vn:
                wt, slip = g_up * vn, vt - g_up * vn
            elif vt < g_dn * vn:
                wt, slip = g_dn * vn, vt - g_dn * vn
            den = c2 + xi * xi + eta * eta
            fn = ((c2 + xi * xi) * wn + xi * eta * wt) / den
            ft = (xi * eta * wn + (c2 + eta * eta) * wt) / den
            om = (xi * ft - eta * fn) / c2
            ox = fn * nx + ft * tx + cy * om  # v_o = v_cf - ω z × c_f
            oy = fn * ny + ft * ty - cx * om
            co, si = math.cos(th), math.sin(th)
            x += h * (co * ox - si * oy)
            y += h * (si * ox + co * oy)
            th += h * om
            eta += h * slip
        out[b, 0], out[b, 1], out[b, 2], out[b, 3] = x, y, th, eta
    return out


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
pusher_slider_step_compiled = pusher_slider_step_kernel
