"""The pusher's force/torque sensor in quasi-static pushing (``push``, ``push-mpc``).

Quasi-statically the pusher's wrench on the slider is the limit surface's wrench for the
slider's twist, ``W(V)`` about the centre of friction in the slider frame (Goyal, Ruina &
Papadopoulos 1991; :func:`~contactmech.pushing.limit_surface_wrench`). The pusher receives the
opposite (Newton's third law): the world force ``f_p = -R(θ) W_f`` and, about the pusher's
origin ``p`` (the centroid of its contact points), the moment
``τ_p = -W_τ + (p - c) × (R(θ) W_f)`` with ``c`` the centre of friction in the world. Each step
``i`` uses the twist of that step and the poses at its start, as the simulator's sensors do
(:mod:`contactmech.dynamics.sensors`, whose :class:`~contactmech.dynamics.sensors.SensorLog`
adds the noise and the frame: ``body`` is the pusher's axes, the slider's when the pusher
moves in the slider frame, else the world's).

>>> from contactmech.pushing.limit_surface import limit_surface
>>> from contactmech.pushing.support import box_support
>>> ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.0)
>>> f, tau = pusher_wrenches(ls, np.zeros((2, 3)), np.array([[0.05, 0.0, 0.0]]),
...                          np.array([[[-0.045, 0.0]], [[-0.04, 0.0]]]))
>>> f.round(9) + 0.0, tau.round(9) + 0.0  # a straight push: -mu f_n, no moment
(array([[-3.5,  0. ]]), array([0.]))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from contactmech.dynamics.sensors import ForceTorqueSensor, SensorLog, bind_sensors
from contactmech.pushing.limit_surface import LimitSurface, limit_surface_wrench

__all__ = ["PUSHER", "push_log", "pusher_readings", "pusher_wrenches"]

#: The name of the pusher as a sensor target in push and push-MPC files.
PUSHER = "pusher"


def pusher_wrenches(
    ls: LimitSurface, poses: np.ndarray, twists: np.ndarray, pushers: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The wrench the pusher receives in each step (module docstring): world forces
    ``(S, 2)`` and moments ``(S,)`` about the pusher's origin, from slider poses ``(S + 1,
    3)`` (or more rows), twists at the centre of friction ``(S, 3)`` (slider frame) and the
    pusher's contact points ``(S + 1, k, 2)`` (world)."""
    steps = len(twists)
    forces, torques = np.zeros((steps, 2)), np.zeros(steps)
    for i in range(steps):
        w = limit_surface_wrench(ls, twists[i])
        c, s = np.cos(poses[i, 2]), np.sin(poses[i, 2])
        rot = np.array([[c, -s], [s, c]])
        on_slider = rot @ w[:2]
        centre = poses[i, :2] + rot @ ls.center
        arm = np.mean(pushers[i], axis=0) - centre
        forces[i] = -on_slider
        torques[i] = -w[2] + arm[0] * on_slider[1] - arm[1] * on_slider[0]
    return forces, torques


def pusher_readings(
    sensors: Sequence[ForceTorqueSensor],
    ls: LimitSurface,
    poses: np.ndarray,
    twists: np.ndarray,
    pushers: np.ndarray,
    angles: np.ndarray,
) -> dict[str, np.ndarray]:
    """Readings ``(S, 3)`` by sensor name of the pusher's force/torque ``sensors`` (target
    :data:`PUSHER`) over a push (arguments of :func:`pusher_wrenches`; ``angles`` ``(S,)``
    the pusher's axes at the start of each step, for ``frame: body``), noise included."""
    forces, torques = pusher_wrenches(ls, poses, twists, pushers)
    log: SensorLog = bind_sensors(sensors, [PUSHER], steps=len(twists), where="push")
    for i in range(len(twists)):
        for s, sensor in enumerate(log.sensors):
            assert isinstance(sensor, ForceTorqueSensor)
            log.store(i, s, sensor.express(forces[i], float(torques[i]), float(angles[i])))
    return log.readings()


def push_log(
    ls: LimitSurface,
    times: np.ndarray,
    poses: np.ndarray,
    twists: np.ndarray,
    pushers: np.ndarray,
    normal: np.ndarray,
    readings: Mapping[str, np.ndarray],
) -> tuple[list[str], np.ndarray]:
    """The ``push --csv`` table: one row per step, ``(header, rows (S, n))``.

    Columns: ``t`` (the step's start), ``x, y, theta`` (the slider's pose then), ``force_x,
    force_y`` (N, world: the pusher's force on the slider as the first sensor of
    ``readings`` measures it, minus its reading; the model's force without a sensor),
    ``normal_x, normal_y`` (the first contact's face normal into the slider, world, from its
    slider-frame ``normal`` ``(2,)``), ``slip_speed`` (m/s: how fast the pusher slides along
    the face, 0 while it sticks) and each sensor's ``<name>.fx, <name>.fy, <name>.tau``: the
    columns ``identify`` reads for pusher friction.
    """
    steps = len(twists)
    forces, _ = pusher_wrenches(ls, poses, twists, pushers)
    first = next(iter(readings.values()), None)
    on_slider = -(forces if first is None else first[:, :2])
    c, s = np.cos(poses[: steps + 1, 2]), np.sin(poses[: steps + 1, 2])
    normals = np.column_stack([c * normal[0] - s * normal[1], s * normal[0] + c * normal[1]])
    rel = pushers[: steps + 1, 0] - poses[: steps + 1, :2]
    local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    slip = np.hypot(*np.diff(local, axis=0).T) / np.diff(times[: steps + 1])
    columns = [f"{name}.{k}" for name in readings for k in ("fx", "fy", "tau")]
    header = ["t", "x", "y", "theta", "force_x", "force_y", "normal_x", "normal_y", "slip_speed"]
    table = np.column_stack(
        [times[:steps], poses[:steps], on_slider, normals[:steps], slip, *readings.values()]
    )
    return header + columns, table
