"""Kinematic bodies in space: prescribed motion along a path of poses (notes §2.4.2).

As in the plane (:mod:`.kinematic`), a kinematic body has infinite mass in the step (zero
rows of ``W``), gravity and loads do not act on it, it is not tested against static geometry
or other kinematic bodies, and its velocity over ``[t, t + h]`` is the known term that takes
it from ``path(t)`` to ``path(t + h)``. A path has rows ``[t, x, y, z, qw, qx, qy, qz]``
(times strictly increasing, at least two rows): positions are interpolated linearly,
orientations by spherical linear interpolation (Shoemake 1985) along the shorter arc, and
the pose is held before the first and after the last row.

>>> p = validate_spatial_path([[0, 0, 0, 0, 1, 0, 0, 0], [1, 1, 0, 0, 0, 0, 0, 1]])
>>> spatial_path_pose(p, 0.5).round(6).tolist()
[0.5, 0.0, 0.0, 0.707107, 0.0, 0.0, 0.707107]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.dynamics.kinematic import check_path_speed
from contactmech.errors import InputError
from contactmech.spatial import quaternion_multiply
from contactmech.validation import MAX_MAGNITUDE

__all__ = ["spatial_path_pose", "spatial_path_twist", "validate_spatial_path"]


def validate_spatial_path(value: Any, where: str = "") -> np.ndarray:
    """A path ``(n, 8)`` of rows ``[t, x, y, z, qw, qx, qy, qz]`` (quaternions normalised,
    each on the same side as the previous one), or an InputError naming ``path``."""
    try:
        path = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(
            "path", value, "must be rows [t, x, y, z, qw, qx, qy, qz]", where
        ) from None
    if path.ndim != 2 or path.shape[1] != 8 or path.shape[0] < 2:
        raise InputError(
            "path", value, "must be at least 2 rows [t, x, y, z, qw, qx, qy, qz]", where
        )
    if not np.isfinite(path).all() or np.abs(path).max() > MAX_MAGNITUDE:
        raise InputError("path", value, "must hold finite numbers", where)
    if not (np.diff(path[:, 0]) > 0).all():
        raise InputError("path", value, "times must increase strictly", where)
    check_path_speed(path[:, 0], path[:, 1:4], where)
    norms = np.linalg.norm(path[:, 4:], axis=1)
    if (norms <= 1e-12).any():
        raise InputError("path", value, "every quaternion must be nonzero", where)
    path[:, 4:] /= norms[:, None]
    for i in range(1, len(path)):  # the shorter arc between consecutive rows
        if path[i, 4:] @ path[i - 1, 4:] < 0:
            path[i, 4:] *= -1.0
    path.setflags(write=False)
    return path


def _slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    dot = float(np.clip(a @ b, -1.0, 1.0))
    angle = np.arccos(dot)
    if angle < 1e-9:
        q = a + s * (b - a)
    else:
        q = (np.sin((1 - s) * angle) * a + np.sin(s * angle) * b) / np.sin(angle)
    return q / np.linalg.norm(q)


def spatial_path_pose(path: np.ndarray, t: float) -> np.ndarray:
    """The pose ``(7,)`` of ``path`` at time ``t`` (module docstring)."""
    times = path[:, 0]
    if t <= times[0]:
        return path[0, 1:].copy()
    if t >= times[-1]:
        return path[-1, 1:].copy()
    i = int(np.searchsorted(times, t, side="right")) - 1
    s = (t - times[i]) / (times[i + 1] - times[i])
    position = path[i, 1:4] + s * (path[i + 1, 1:4] - path[i, 1:4])
    return np.concatenate([position, _slerp(path[i, 4:], path[i + 1, 4:], s)])


def spatial_path_twist(path: np.ndarray, t: float, h: float) -> np.ndarray:
    """The twist ``(6,)`` (world frame) that moves from the path's pose at ``t`` to that at
    ``t + h`` in one step: ``(x(t + h) - x(t)) / h`` and the rotation vector of
    ``q(t + h) q(t)^-1`` over ``h``."""
    a, b = spatial_path_pose(path, t), spatial_path_pose(path, t + h)
    conj = a[3:] * np.array([1.0, -1.0, -1.0, -1.0])
    turn = quaternion_multiply(b[3:], conj)
    if turn[0] < 0:
        turn = -turn
    s = float(np.linalg.norm(turn[1:]))
    angle = 2.0 * np.arctan2(s, turn[0])
    axis = turn[1:] / s if s > 0 else np.zeros(3)
    return np.concatenate([(b[:3] - a[:3]) / h, axis * angle / h])
