"""A task-space DMP as the reference of an impedance controller (a DMP drives an
arm, e.g. to wipe along a surface with constant normal force).

:func:`dmp_reference` imitates a demonstration ``(t, x, y)`` with a two-dimensional
:class:`~contactmech.control.dmp.DMP`, rolls it out from ``start`` to ``goal`` over ``tau``
seconds and returns the rollout, delayed by ``start_time``, as a
:class:`~contactmech.control.arm.task_frame.Reference` (positions and the DMP's own velocities).

**Coming to rest.** A rollout ends at ``t = tau`` a little short of the goal and still moving
(the spring has not quite converged); a reference that then jumped to rest would kick the
arm. The reference therefore continues for another ``tau`` with the DMP's own dynamics past
the movement: the forcing term has decayed with the phase (``x(tau) = e^{-alpha_x}``) and is
left out, leaving the critically damped spring
``y(s) = g + (e_0 + (v_0 + w e_0) s) e^{-w s}``, ``w = alpha_z / (2 tau)``, from the
rollout's last position error ``e_0`` and velocity ``v_0``: position and velocity stay
continuous and the reference ends at the goal to ``(1 + w tau) e^{-w tau} |e_0|``.
The ``dmp_impedance`` scene type feeds that reference to
:class:`~contactmech.control.arm.impedance.Impedance`.

**Constant normal force.** Against a rigid surface with inward normal ``n`` the impedance law
at rest along ``n`` gives the normal force ``n^T K (x_s - x_d)`` for the surface point
``x_s``: a reference that runs a depth ``d`` below the surface with stiffness ``k_n`` along
``n`` presses with ``k_n d`` whatever the tangential motion (friction acts along the
surface, the normal dynamics stay those of the static case up to the arm's inertia
coupling, which moves it by tens of per cent during a brisk stroke). The example
``scene_dmp_wipe.yaml`` therefore uses :mod:`~contactmech.control.arm.dmp_hybrid`, which servos
the measured normal force instead.

>>> t = np.linspace(0.0, 1.0, 51)                     # a minimum-jerk reach along x
>>> demo = np.column_stack([t, 0.5 * t**3 * (10 - 15 * t + 6 * t**2), 0 * t])
>>> ref = dmp_reference(demo, start=[0.5, 0.2], goal=[1.5, 0.2], tau=2.0, n_basis=10)
>>> ref.at(0.0)[0].round(6).tolist(), ref.end.round(3).tolist()
([0.5, 0.2], [1.5, 0.2])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import register_controller
from contactmech.control.arm.impedance import Impedance
from contactmech.control.arm.task_frame import Reference, flag, task_gains
from contactmech.control.dmp import DMP
from contactmech.dynamics.arm import PlanarArm
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_array, get_float, get_int
from contactmech.validation import finite_array, finite_float, positive_float, vector

__all__ = ["dmp_reference"]


def dmp_reference(
    demonstration: Any,
    start: Any,
    goal: Any,
    tau: float,
    n_basis: int = 30,
    dt: float = 1e-3,
    start_time: float = 0.0,
    where: str = "",
) -> Reference:
    """The rollout of a DMP imitating ``demonstration`` ``(T, 3)`` rows ``(t, x, y)``."""
    rows = finite_array(demonstration, "demonstration", where, shape=(None, 3))
    if len(rows) < 2:
        raise InputError("demonstration", demonstration, "needs at least 2 rows [t, x, y]", where)
    dmp = DMP(2, n_basis=n_basis).imitate(rows[:, 0], rows[:, 1:])
    g = vector(goal, "goal", 2, where)
    duration = positive_float(tau, "tau", where)
    times, positions, velocities = dmp.rollout(
        vector(start, "start", 2, where), g, tau=duration, dt=positive_float(dt, "dt", where)
    )
    t0 = finite_float(start_time, "start_time", where, low=0.0)
    w = dmp.alpha_z / (2.0 * duration)
    s = (times[1:] - times[0])[:, None]
    e0 = positions[-1] - g
    v0 = velocities[-1]
    decay = np.exp(-w * s)
    tail_pos = g + (e0 + (v0 + w * e0) * s) * decay
    tail_vel = (v0 - (v0 + w * e0) * w * s) * decay
    return Reference.path(
        np.concatenate([times, times[-1] + s[:, 0]]) + t0,
        np.vstack([positions, tail_pos]),
        np.vstack([velocities, tail_vel]),
        field="reference",
        where=where,
    )


#: The scene-file keys of a DMP reference (shared with ``dmp_hybrid``).
DMP_KEYS = ("demonstration", "start", "goal", "tau", "n_basis", "dt", "start_time")


def dmp_reference_from(data: Mapping[str, Any], where: str) -> Reference:
    """:func:`dmp_reference` from the :data:`DMP_KEYS` of a scene-file controller entry."""
    return dmp_reference(
        get_array(data["demonstration"], "demonstration", where, 2),
        get_array(data["start"], "start", where, 1),
        get_array(data["goal"], "goal", where, 1),
        tau=get_float(data, "tau", where, strictly_positive=True),
        n_basis=get_int(data, "n_basis", where, 30, minimum=1, maximum=1000),
        dt=get_float(data, "dt", where, 1e-3, strictly_positive=True),
        start_time=get_float(data, "start_time", where, 0.0, minimum=0.0),
        where=where,
    )


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> Impedance:
    keys = (
        "type",
        *DMP_KEYS,
        "stiffness",
        "damping",
        "force",
        "gravity_compensation",
        "period",
    )
    check_keys(data, keys, where, required=("demonstration", "start", "goal", "tau"))
    return Impedance(
        arm,
        gravity,
        stiffness=task_gains(data.get("stiffness", 100.0), "stiffness", where),
        damping=task_gains(data.get("damping", 20.0), "damping", where),
        reference=dmp_reference_from(data, where),
        force=None if data.get("force") is None else vector(data["force"], "force", 2, where),
        gravity_compensation=flag(data, "gravity_compensation", True, where),
        period=get_int(data, "period", where, 1, minimum=1),
    )


register_controller("dmp_impedance", _from_dict)
