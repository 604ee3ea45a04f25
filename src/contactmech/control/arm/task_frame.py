"""Task-space pieces the end-effector controllers share: gains, task frames, references and
the singularity-robust inverse of the operational-space inertia.

**Task space.** The end-effector controllers of :mod:`contactmech.control` act on the
end-effector *position* ``x = (x, y)`` (world frame, m) with the ``(2, n)`` Jacobian
``J(q)`` of :meth:`~contactmech.dynamics.arm.PlanarArm.jacobian`; the orientation of the
last link is left free (a two-link arm has no joint to spare for it).

**Gains** (:func:`task_gains`) are a scalar ``k`` (``k I``), a ``(2,)`` diagonal or a
``(2, 2)`` symmetric positive semi-definite matrix, in the world frame unless a controller
says otherwise.

**Task frame** (:func:`rotation`): a frame at angle ``theta`` whose axes are the columns of
``R(theta) = [[cos, -sin], [sin, cos]]``; a world vector ``v`` has task coordinates
``R^T v``.

**Singularity-robust inverse** (:func:`robust_inverse`): the operational-space inertia
``Lambda = (J M^-1 J^T)^-1`` (Khatib 1987) blows up where ``J`` loses rank. Write the
symmetric positive semi-definite ``A = J M^-1 J^T = V diag(s) V^T``; we return
``V diag(s / (s^2 + eps^2)) V^T`` with the variable damping of Nakamura & Hanafusa (1986)

    eps^2 = 0                                   if s_min >= s_0,
    eps^2 = (1 - (s_min / s_0)^2) s_0^2         otherwise,     s_0 = threshold * s_max,

so the inverse is *exact* wherever the condition number of ``A`` is below ``1 / threshold``
and stays bounded (by ``1 / (2 eps)`` along the lost direction) at a singularity.

>>> robust_inverse(np.diag([2.0, 0.5]))          # well conditioned: the exact inverse
array([[0.5, 0. ],
       [0. , 2. ]])
>>> robust_inverse(np.diag([1.0, 0.0]), 0.01).round(3)  # singular: finite, lost direction 0
array([[1., 0.],
       [0., 0.]])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.dynamics.arm import PlanarArm
from contactmech.dynamics.robot_control_kernels import (
    jacobian_dot_qd_kernel,
    reference_at_kernel,
    robust_inverse_kernel,
)
from contactmech.errors import InputError
from contactmech.schema import get_array
from contactmech.validation import finite_array, finite_float, vector

__all__ = [
    "DEFAULT_THRESHOLD",
    "Reference",
    "flag",
    "jacobian_dot_qd",
    "reference_from",
    "robust_inverse",
    "rotation",
    "task_gains",
    "unit_direction",
]

#: Default relative eigenvalue below which :func:`robust_inverse` starts damping.
DEFAULT_THRESHOLD = 1e-3


def task_gains(value: Any, field: str, where: str = "") -> np.ndarray:
    """A scalar, ``(2,)`` diagonal or ``(2, 2)`` symmetric PSD gain as a ``(2, 2)`` matrix.

    >>> task_gains([100.0, 50.0], "stiffness")
    array([[100.,   0.],
           [  0.,  50.]])
    """
    try:
        scalar = np.ndim(value) == 0
    except ValueError:  # a ragged list such as [3, []]
        raise InputError(
            field, value, "must be a number, 2 numbers or a 2x2 matrix", where
        ) from None
    if scalar:
        return np.eye(2) * finite_float(value, field, where, low=0.0)
    a = finite_array(value, field, where)
    if a.shape == (2,):
        if np.any(a < 0):
            raise InputError(field, value, "must all be >= 0", where)
        return np.diag(a)
    if a.shape != (2, 2):
        raise InputError(
            field, value, f"must be a number, 2 numbers or a 2x2 matrix, has shape {a.shape}", where
        )
    if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
        raise InputError(field, value, "must be a symmetric matrix", where)
    if np.min(np.linalg.eigvalsh(a)) < -1e-12 * max(1.0, float(np.max(np.abs(a)))):
        raise InputError(field, value, "must be positive semi-definite", where)
    return a.copy()


def flag(data: Mapping[str, Any], key: str, default: bool, where: str) -> bool:
    """A scene file's boolean ``data[key]`` (or ``default``)."""
    value = data.get(key, default)
    if not isinstance(value, bool):
        raise InputError(key, value, "must be true or false", where)
    return value


def rotation(theta: float) -> np.ndarray:
    """``R(theta)`` ``(2, 2)``: its columns are the task frame's axes in the world frame."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def unit_direction(value: Any, field: str, where: str = "") -> np.ndarray:
    """``value`` ``(2,)`` normalised to unit length (a zero vector is refused)."""
    v = vector(value, field, 2, where)
    norm = float(np.hypot(v[0], v[1]))
    if not norm > 0.0:
        raise InputError(field, value, "must be a non-zero direction", where)
    return v / norm


def robust_inverse(a: np.ndarray, threshold: float = DEFAULT_THRESHOLD) -> np.ndarray:
    """The singularity-robust inverse of a symmetric PSD ``a`` ``(k, k)`` (module docstring;
    :func:`~contactmech.dynamics.robot_control_kernels.robust_inverse_kernel`)."""
    a = np.asarray(a, dtype=float)
    if a.size == 0:
        return a.copy()
    return robust_inverse_kernel(np.ascontiguousarray(a), float(threshold))


def jacobian_dot_qd(arm: PlanarArm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """``J_dot(q, q_d) q_d`` ``(2,)`` of the end effector: ``-sum_k l_k phi_dot_k^2 u_k``
    (:func:`~contactmech.dynamics.robot_control_kernels.jacobian_dot_qd_kernel`).

    The tip is ``p = base + sum_k l_k u_k`` with ``u_k = (cos phi_k, sin phi_k)`` and
    ``phi_dot_k = q_d_1 + .. + q_d_k``, so ``p_dd = J q_dd - sum_k l_k phi_dot_k^2 u_k``.
    """
    qd = vector(qd, "qd", arm.n_joints)
    return jacobian_dot_qd_kernel(arm.lengths, arm.link_angles(q), np.ascontiguousarray(qd))


class Reference:
    """A desired end-effector path: ``x_d(t)``, ``x_d_dot(t)``, ``x_d_ddot(t)`` ``(2,)``.

    Either a constant ``target`` ``(2,)`` or samples ``times`` ``(T,)`` (increasing) and
    ``positions`` ``(T, 2)`` (optionally ``velocities`` ``(T, 2)``, else finite differences),
    interpolated linearly; before the first sample it holds the first, after the last the
    last (with zero velocity and acceleration).

    >>> ref = Reference.path([0.0, 1.0], [[0.0, 0.0], [1.0, 2.0]])
    >>> ref.at(0.5)[0], ref.at(0.5)[1], ref.at(2.0)[1]
    (array([0.5, 1. ]), array([1., 2.]), array([0., 0.]))
    """

    def __init__(
        self, times: np.ndarray, positions: np.ndarray, velocities: np.ndarray | None = None
    ) -> None:
        self.times = times
        self.positions = positions
        if velocities is None:
            velocities = (
                np.gradient(positions, times, axis=0)
                if len(times) > 1
                else np.zeros_like(positions)
            )
        self.velocities = velocities
        self.accelerations = (
            np.gradient(velocities, times, axis=0) if len(times) > 1 else np.zeros_like(positions)
        )

    @classmethod
    def constant(cls, target: Any, field: str = "target", where: str = "") -> Reference:
        """Hold ``target`` ``(2,)``."""
        return cls(np.zeros(1), vector(target, field, 2, where)[None, :].copy())

    @classmethod
    def given_or_hold(cls, reference: Reference | None, target: Any, arm: PlanarArm) -> Reference:
        """``reference`` if given, else hold ``target`` (default: ``arm``'s initial
        end-effector position) -- the default of every end-effector controller."""
        if reference is not None:
            return reference
        assert arm.q0 is not None
        return cls.constant(arm.end_effector(arm.q0)[:2] if target is None else target)

    @classmethod
    def path(
        cls,
        times: Any,
        positions: Any,
        velocities: Any = None,
        field: str = "reference",
        where: str = "",
    ) -> Reference:
        """Follow sampled ``positions`` ``(T, 2)`` at ``times`` ``(T,)``."""
        t = finite_array(times, f"{field}.times", where, shape=(None,))
        p = finite_array(positions, f"{field}.positions", where, shape=(len(t), 2))
        if len(t) < 1 or np.any(np.diff(t) <= 0):
            raise InputError(
                f"{field}.times", times, "must be increasing (at least 1 sample)", where
            )
        v = None
        if velocities is not None:
            v = finite_array(velocities, f"{field}.velocities", where, shape=(len(t), 2)).copy()
        return cls(t.copy(), p.copy(), v)

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x_d, x_d_dot, x_d_ddot)`` at time ``t``
        (:func:`~contactmech.dynamics.robot_control_kernels.reference_at_kernel`)."""
        out = np.empty(6)
        reference_at_kernel(self.packed, float(t), out)
        return out[:2].copy(), out[2:4].copy(), out[4:].copy()

    @property
    def packed(self) -> np.ndarray:
        """The samples ``(T, 7)``: rows ``t, x, y, vx, vy, ax, ay`` (what the compiled
        controllers read)."""
        return np.column_stack(
            [self.times, self.positions, self.velocities, self.accelerations]
        ).astype(float)

    @property
    def end(self) -> np.ndarray:
        """The final desired position ``(2,)``."""
        return self.positions[-1].copy()


def reference_from(data: Mapping[str, Any], where: str) -> Reference:
    """A scene file's ``target: [x, y]`` or ``path: [[t, x, y], ...]`` (exactly one)."""
    if ("target" in data) == ("path" in data):
        raise InputError("target", data.get("target"), "give exactly one of target, path", where)
    if "target" in data:
        return Reference.constant(get_array(data["target"], "target", where, 1), "target", where)
    rows = get_array(data["path"], "path", where, 2)
    if rows.shape[1] != 3:
        raise InputError("path", data["path"], "must be rows [t, x, y]", where)
    return Reference.path(rows[:, 0], rows[:, 1:], field="path", where=where)
