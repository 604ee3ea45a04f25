"""Discrete stability of a PD loop at the controller's period: refuse gains that diverge.

A controller runs every ``p`` simulator steps of length ``h`` and its torque is held over the
period ``T = p h`` (:mod:`contactmech.dynamics.controller`). Along one mode of the closed loop the
arm is ``q_dd = u``, ``u = -k q - d q_d`` with ``k`` (1/s²) and ``d`` (1/s) the stiffness and
damping *rates* of the mode (the gains divided by the mode's inertia). The simulator's step is
semi-implicit Euler (:func:`~contactmech.dynamics.robot_step.arm_free_velocity`:
``v⁺ = v + h u``, then ``q⁺ = q + h v⁺``), so ``p`` steps under a held ``u`` give

    q⁺ = q + T v + c T² u,   v⁺ = v + T u,   c = (1 + 1/p) / 2

(``Σ_{i=1..p} i h² = c T²``). With ``a = k T²`` and ``b = d T`` the map from the sampled
state ``(q, T v)`` has the characteristic polynomial ``z² - (2 - c a - b) z + (1 - b + (1 - c)
a)``; Jury's conditions for both roots inside the unit circle are ``a > 0``,

    2 b + a / p < 4                                                       (1)

and ``(1 - c) a < b``. :func:`check_gains` refuses gains that break (1): the loop then
diverges within a few periods, whatever the contact does (``kp = kd = 10⁹`` at 10 ms on a
1 kg link is ``a + 2 b ≈ 10⁶``). At ``p = 1`` (1) is the whole bound besides ``b >= 0``
(``kd = 0`` is the undamped symplectic oscillator, neutrally stable). For ``p > 1`` the
second condition asks for damping (the hold lags); it is not refused: a slow growth is
caught by the run's own checks (:mod:`contactmech.dynamics.robot_simulate`).

The rates of a controller come from its ``gain_rates()``: ``(k, d)`` of its stiffest mode,
for :class:`~contactmech.control.arm.joint_pd.JointPD` the largest eigenvalues of ``M(q)⁻¹ K_p``
and ``M(q)⁻¹ K_d`` at the start and the target (``M`` varies with ``q``; the bound is checked
where the arm is), for :class:`~contactmech.control.arm.task_space.TaskSpace` those of its
acceleration gains (its closed loop is ``e_dd + K_d e_d + K_p e = 0`` in any configuration).

>>> round(stability_margin(k=100.0, d=20.0, timestep=0.001, period=1), 6)  # (0.04 + 1e-4) / 4
0.010025
>>> stability_margin(k=1e9, d=1e9, timestep=0.01, period=1) > 1
True
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.errors import InputError

__all__ = ["check_gains", "stability_margin"]


def stability_margin(k: float, d: float, timestep: float, period: int) -> float:
    """``(2 d T + k T² / p) / 4`` with ``T = p h``: condition (1) holds when it is below 1."""
    t = period * timestep
    return (2.0 * d * t + k * t * t / period) / 4.0


def check_gains(controller: Any, timestep: float, where: str = "") -> None:
    """Refuse a controller whose gains break condition (1) (module docstring) at its period.

    ``controller``: anything with ``period`` (steps) and ``gain_rates() -> (k, d)`` (1/s²,
    1/s); a controller without ``gain_rates`` is not checked. :class:`InputError` naming
    ``kp`` (or ``kd`` when the damping alone breaks it), the rates, the period and the bound.
    """
    rates = getattr(controller, "gain_rates", None)
    if rates is None:
        return
    k, d = rates()
    period = max(int(getattr(controller, "period", 1)), 1)
    margin = stability_margin(k, d, timestep, period)
    if margin < 1.0:
        return
    t = period * timestep
    field = "kd" if 2.0 * d * t >= 4.0 else "kp"
    value: Any = getattr(controller, field, None)
    shown = value.tolist() if isinstance(value, np.ndarray) else value
    raise InputError(
        field,
        shown,
        f"unstable at the controller period T = {t:.3g} s ({period} x timestep {timestep:g} s): "
        f"the stiffest mode has k = {k:.3g} 1/s^2, d = {d:.3g} 1/s, and a held-torque PD loop "
        f"needs 2 d T + k T^2 / {period} < 4 (here {4.0 * margin:.3g}); lower the gains or "
        "the period",
        where,
    )
