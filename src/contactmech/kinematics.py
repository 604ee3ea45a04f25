"""Planar serial-chain fingers: forward kinematics, Jacobians, joint torques (notes §2.1).

A finger with link lengths ``l_1..l_n`` and joint angles ``theta_1..theta_n`` (each relative
to the previous link) based at ``r`` puts its tip at

    p = r + sum_i l_i (cos phi_i, sin phi_i),   phi_i = theta_1 + ... + theta_i.

Its Jacobian ``dp/dtheta`` (2 x n) has column ``j`` equal to
``sum_{i >= j} l_i (-sin phi_i, cos phi_i)``. The notes call ``dp/dtheta`` "``J_f^T``", so the
joint torques that produce a tip force ``f`` (world frame, the force the finger applies) are
``tau = J_f f = (dp/dtheta)^T f`` -- power balance ``tau . theta_dot = f . p_dot``. For the
notes' two-finger, two-link hand the stacked ``dp/dtheta`` is block diagonal; note the errata:
entry (row 4, column 3) is ``l3 c3 + l4 c34``.

>>> finger = PlanarFinger(lengths=[1.0, 1.0])
>>> finger.tip([0.0, np.pi / 2]).round(12) + 0.0
array([1., 1.])
>>> finger.jacobian([0.0, np.pi / 2]).round(12) + 0.0
array([[-1., -1.],
       [ 1.,  0.]])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.linalg import block_diag

from contactmech.errors import InputError
from contactmech.validation import finite_array, vector

__all__ = ["PlanarFinger", "hand_jacobian", "joint_torques"]


def _angles(theta: Any, n: int) -> np.ndarray:
    return vector(theta, "theta", n)


@dataclass(frozen=True, eq=False)
class PlanarFinger:
    """A planar serial chain of revolute joints (a finger), based at ``base``.

    ``lengths``: ``(n,)`` positive link lengths; ``base``: ``(2,)`` position of joint 1.
    """

    lengths: np.ndarray
    base: np.ndarray | None = None

    def __post_init__(self) -> None:
        lengths = finite_array(self.lengths, "lengths", shape=(None,)).copy()
        if lengths.size == 0:
            raise InputError("lengths", self.lengths, "must be a non-empty list of numbers")
        if np.any(lengths <= 0):
            raise InputError("lengths", self.lengths, "must all be > 0")
        base = np.zeros(2) if self.base is None else vector(self.base, "base", 2).copy()
        object.__setattr__(self, "lengths", lengths)
        object.__setattr__(self, "base", base)

    @property
    def num_joints(self) -> int:
        return int(self.lengths.shape[0])

    def tip(self, theta: Any) -> np.ndarray:
        """Forward kinematics: the tip (contact) position, shape ``(2,)``."""
        phi = np.cumsum(_angles(theta, self.num_joints))
        assert self.base is not None
        return self.base + np.array([self.lengths @ np.cos(phi), self.lengths @ np.sin(phi)])

    def jacobian(self, theta: Any) -> np.ndarray:
        """``dp/dtheta``, shape ``(2, n)``: tip velocity ``p_dot = J theta_dot``."""
        phi = np.cumsum(_angles(theta, self.num_joints))
        dx = -self.lengths * np.sin(phi)
        dy = self.lengths * np.cos(phi)
        # column j sums the terms of links j..n
        return np.vstack([np.cumsum(dx[::-1])[::-1], np.cumsum(dy[::-1])[::-1]]) + 0.0

    def torque_map(self, theta: Any) -> np.ndarray:
        """``J_f = (dp/dtheta)^T``, shape ``(n, 2)``: ``tau = J_f f`` (notes' notation)."""
        return self.jacobian(theta).T


def hand_jacobian(fingers: Sequence[PlanarFinger], thetas: Sequence[Any]) -> np.ndarray:
    """Stacked ``dp/dtheta`` of several fingers: block diagonal, ``(2 F, sum n_i)``.

    For the notes' two-finger, two-link hand this is the 4 x 4 matrix of §2.1 (errata fixed).
    """
    if len(fingers) != len(thetas):
        raise InputError(
            "thetas", len(thetas), f"needs one joint vector per finger ({len(fingers)})"
        )
    return block_diag(*[f.jacobian(t) for f, t in zip(fingers, thetas)])


def joint_torques(
    fingers: Sequence[PlanarFinger], thetas: Sequence[Any], forces: Any
) -> np.ndarray:
    """Joint torques ``tau = J_f f`` for world-frame tip forces ``forces`` ``(F, 2)``."""
    f = finite_array(forces, "forces", shape=(len(fingers), 2))
    return hand_jacobian(fingers, thetas).T @ f.reshape(-1)
