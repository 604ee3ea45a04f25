"""Kinematic bodies: scene bodies with prescribed motion (notes §2.4.2; docs/notes-map.md).

A body with ``kinematic=True`` follows its ``path``, rows ``[t, x, y, theta]`` (times
strictly increasing, at least two rows), interpolated **linearly** in each coordinate
between rows and held at the first pose before the first time and at the last pose after
the last (:func:`path_pose`). Linear interpolation is the choice because a planner's path
(:mod:`contactmech.planning.trajopt`) is a sequence of knots joined by constant velocities:
replaying it with the simulator's step equal to the knot spacing reproduces the plan's
velocities exactly. Without a path a kinematic body stays where it is.

In the Stewart–Trinkle step (:mod:`.stewart_trinkle`) a kinematic body has infinite mass:
its rows of ``W = M^-1`` are zero (:func:`inverse_masses`), so no impulse changes its
velocity, and gravity and applied loads do not act on it. Its velocity over the step
``[t, t + h]`` is the known term ``(path(t + h) - q) / h`` (:func:`kinematic_twists`) that
enters the contact velocities ``J v*`` of the LCP; integration then lands it exactly on
``path(t + h)``. Contacts between a kinematic body and static geometry or another kinematic
body are not detected (both motions are prescribed; nothing could resolve them).

>>> p = validate_path([[0, 0, 0, 0], [1, 1, 0, 0]], "body 'finger'")
>>> path_pose(p, 0.25).tolist(), path_pose(p, 5.0).tolist()
([0.25, 0.0, 0.0], [1.0, 0.0, 0.0])
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.constants import SPEED_OF_LIGHT
from contactmech.errors import InputError
from contactmech.validation import MAX_MAGNITUDE

if TYPE_CHECKING:
    from contactmech.dynamics.bodies import Body

__all__ = [
    "check_path_speed",
    "inverse_masses",
    "kinematic_twists",
    "path_pose",
    "path_twist",
    "validate_path",
]


def validate_path(value: Any, where: str = "") -> np.ndarray:
    """A read-only ``(P, 4)`` path ``[t, x, y, theta]``: finite, ``P >= 2``, times increasing.

    >>> try:
    ...     validate_path([[0, 0, 0, 0], [0, 1, 0, 0]], "b")
    ... except InputError as exc:
    ...     print(exc.reason)
    times (first column) must be strictly increasing
    """
    try:
        p = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError("path", value, "must be a list of rows [t, x, y, theta]", where) from None
    if p.ndim != 2 or p.shape[1] != 4:
        raise InputError("path", value, "must be a list of rows [t, x, y, theta]", where)
    if p.shape[0] < 2:
        raise InputError("path", value, "must have at least 2 rows [t, x, y, theta]", where)
    if not np.all(np.isfinite(p)):
        raise InputError("path", value, "must be finite", where)
    if float(np.abs(p).max()) > MAX_MAGNITUDE:
        raise InputError(
            "path", value, f"is beyond the accepted magnitude {MAX_MAGNITUDE:g}", where
        )
    if not np.all(np.diff(p[:, 0]) > 0):
        raise InputError("path", value, "times (first column) must be strictly increasing", where)
    check_path_speed(p[:, 0], p[:, 1:3], where)
    p.setflags(write=False)
    return p


def check_path_speed(times: np.ndarray, positions: np.ndarray, where: str = "") -> None:
    """Refuse a path ``times (P,)``, ``positions (P, d)`` whose straight segment into a row is
    faster than light, ``|x_i - x_{i-1}| / (t_i - t_{i-1}) > c`` (the guard of the simulator
    on body speeds), naming the row as the file writes it: ``path[i]``.

    >>> try:
    ...     check_path_speed(np.array([0.0, 1e-9]), np.array([[0.0, 0], [1.0, 0]]), "b")
    ... except InputError as exc:
    ...     print(exc)
    b: field 'path[1]': moves the body faster than light from the row before (got [1e-09, 1.0, 0.0])
    """
    with np.errstate(over="ignore"):
        speeds = np.linalg.norm(np.diff(positions, axis=0), axis=1) / np.diff(times)
    fast = np.flatnonzero(~(speeds <= SPEED_OF_LIGHT))
    if fast.size:
        i = int(fast[0]) + 1
        row = [float(times[i]), *map(float, positions[i])]
        raise InputError(
            f"path[{i}]", row, "moves the body faster than light from the row before", where
        )


def path_pose(path: np.ndarray, t: float) -> np.ndarray:
    """The pose ``(3,)`` of ``path (P, 4)`` at time ``t`` (linear, held beyond the ends)."""
    return np.array([np.interp(t, path[:, 0], path[:, j]) for j in (1, 2, 3)])


def path_twist(path: np.ndarray, t: float) -> np.ndarray:
    """The twist ``(3,)`` of the segment that starts at ``t`` (zero beyond the last row)."""
    times = path[:, 0]
    if t < times[0] or t >= times[-1]:
        return np.zeros(3)
    i = int(np.searchsorted(times, t, side="right")) - 1
    return (path[i + 1, 1:] - path[i, 1:]) / (times[i + 1] - times[i])


def inverse_masses(bodies: Sequence[Body]) -> np.ndarray:
    """``W`` per body ``(B, 3)``: ``(1/m, 1/m, 1/I)``, zero for kinematic bodies."""
    return np.array(
        [
            [0.0, 0.0, 0.0] if b.kinematic else [1 / b.mass, 1 / b.mass, 1 / b.inertia]
            for b in bodies
        ]
    ).reshape(-1, 3)


def kinematic_twists(
    bodies: Sequence[Body], poses: np.ndarray, time: float, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """Which bodies are kinematic ``(B,)`` and their twists ``(B, 3)`` over ``[t, t + h]``:
    ``(path(t + h) - q) / h`` (zero without a path; rows of other bodies zero)."""
    mask = np.array([b.kinematic for b in bodies], dtype=bool)
    twists = np.zeros((len(bodies), 3))
    for i in np.flatnonzero(mask).tolist():
        path = bodies[i].path
        if path is not None:
            twists[i] = (path_pose(path, time + h) - poses[i]) / h
    return mask, twists
