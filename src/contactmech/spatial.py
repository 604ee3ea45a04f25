"""Small geometric helpers: planar rotations, cross products and the deterministic tangent rule.

Conventions: planar twist ``(v_x, v_y, omega)``, wrench ``(f_x, f_y, tau)``; spatial wrench
``(f, tau)`` force first.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "cross2",
    "matrix_to_quaternion",
    "perp",
    "quaternion_multiply",
    "quaternion_to_matrix",
    "rot2",
    "rotation_angle",
    "rotvec_to_matrix",
    "rotvec_to_quaternion",
    "skew",
    "spatial_tangents",
]


def rot2(theta: float) -> np.ndarray:
    """Planar rotation matrix ``R(theta)``, shape ``(2, 2)``.

    >>> rot2(np.pi / 2).round(12) + 0.0
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Planar cross product ``a_x b_y - a_y b_x`` over the last axis (shapes ``(..., 2)``).

    >>> float(cross2(np.array([1.0, 0.0]), np.array([0.0, 1.0])))
    1.0
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def perp(n: np.ndarray) -> np.ndarray:
    """Rotate planar vectors by +90 degrees: ``z x n = (-n_y, n_x)``; shape ``(..., 2)``.

    This is the planar contact tangent: ``(n, perp(n))`` is right-handed.

    >>> perp(np.array([1.0, 0.0]))
    array([0., 1.])
    """
    n = np.asarray(n, dtype=float)
    return np.stack([-n[..., 1], n[..., 0]], axis=-1) + 0.0  # + 0.0 drops negative zeros


def spatial_tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Deterministic unit tangents ``t1, t2`` of unit normals ``n`` (shape ``(..., 3)``).

    ``t1`` is the normalised cross product of ``n`` with the coordinate axis least aligned
    with ``n`` (the first such axis on ties); ``t2 = n x t1``, so ``(n, t1, t2)`` is right-handed.

    >>> t1, t2 = spatial_tangents(np.array([0.0, 0.0, 1.0]))
    >>> t1, t2
    (array([0., 1., 0.]), array([-1.,  0.,  0.]))
    """
    n = np.asarray(n, dtype=float)
    axis_index = np.argmin(np.abs(n), axis=-1)
    axes = np.eye(3)[axis_index]
    t1 = np.cross(n, axes)
    t1 = t1 / np.linalg.norm(t1, axis=-1, keepdims=True)
    t2 = np.cross(n, t1)
    return t1, t2


def skew(v: np.ndarray) -> np.ndarray:
    """The cross-product matrix ``[v]x (3, 3)`` of ``v (3,)``: ``[v]x u = v x u``.

    >>> skew(np.array([1.0, 2.0, 3.0])) @ np.array([4.0, 5.0, 6.0])
    array([-3.,  6., -3.])
    """
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def quaternion_to_matrix(q: np.ndarray) -> np.ndarray:
    """The rotation matrix ``(3, 3)`` of a quaternion ``(w, x, y, z)`` (normalised first).

    ``R = I + 2 w [v]x + 2 [v]x^2`` for the unit quaternion ``(w, v)`` (Shoemake 1985).

    >>> quaternion_to_matrix(np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])).round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quaternion(R: np.ndarray) -> np.ndarray:
    """The unit quaternion ``(w, x, y, z)`` with ``w >= 0`` of a rotation matrix ``(3, 3)``
    (Shepperd 1978: from the largest of ``w^2, x^2, y^2, z^2`` for accuracy).

    >>> matrix_to_quaternion(np.diag([1.0, -1.0, -1.0])).round(12) + 0.0
    array([0., 1., 0., 0.])
    """
    m = np.asarray(R, dtype=float)
    t = np.trace(m)
    cands = np.array([t, m[0, 0], m[1, 1], m[2, 2]])
    k = int(np.argmax(cands))
    if k == 0:
        w = np.sqrt(1 + t) / 2
        q = np.array(
            [
                w,
                (m[2, 1] - m[1, 2]) / (4 * w),
                (m[0, 2] - m[2, 0]) / (4 * w),
                (m[1, 0] - m[0, 1]) / (4 * w),
            ]
        )
    else:
        i, j, h = k - 1, k % 3, (k + 1) % 3
        r = np.sqrt(max(1 + 2 * m[i, i] - t, 0.0)) / 2
        q = np.zeros(4)
        q[0] = (m[h, j] - m[j, h]) / (4 * r)
        q[1 + i] = r
        q[1 + j] = (m[j, i] + m[i, j]) / (4 * r)
        q[1 + h] = (m[h, i] + m[i, h]) / (4 * r)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def rotvec_to_matrix(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: ``R = I + sin(a) [k]x + (1 - cos a) [k]x^2`` for the rotation
    vector ``w = a k`` ``(3,)`` (Murray, Li & Sastry 1994, eq. 2.14).

    >>> rotvec_to_matrix(np.array([0, 0, np.pi / 2])).round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    w = np.asarray(w, dtype=float)
    a = float(np.linalg.norm(w))
    K = skew(w)
    if a < 1e-8:  # second-order series: exact to rounding for such angles
        return np.eye(3) + K + 0.5 * K @ K
    K /= a
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * (K @ K)


def rotation_angle(R: np.ndarray) -> float:
    """The angle (rad) of a rotation matrix, ``atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2)``
    (accurate near 0 and near pi, unlike ``arccos``).

    >>> round(rotation_angle(rotvec_to_matrix(np.array([0.3, 0.0, 0.0]))), 12)
    0.3
    """
    m = np.asarray(R, dtype=float)
    s = 0.5 * np.linalg.norm([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    c = 0.5 * (np.trace(m) - 1.0)
    return float(np.arctan2(s, c))


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Hamilton product ``a b`` of quaternions ``(w, x, y, z)`` (``(4,)`` each): the
    rotation ``b`` followed by ``a``, ``R(a b) = R(a) R(b)``.

    >>> quaternion_multiply(np.array([0.0, 1, 0, 0]), np.array([0.0, 0, 1, 0])).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    w1, x1, y1, z1 = np.asarray(a, dtype=float)
    w2, x2, y2, z2 = np.asarray(b, dtype=float)
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def rotvec_to_quaternion(w: np.ndarray) -> np.ndarray:
    """The unit quaternion ``(cos(a / 2), sin(a / 2) k)`` of the rotation vector ``w = a k``
    ``(3,)`` (the exponential map; a series for tiny angles keeps it exact to rounding).

    >>> rotvec_to_quaternion(np.array([0.0, 0.0, np.pi])).round(12).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    w = np.asarray(w, dtype=float)
    a = float(np.linalg.norm(w))
    if a < 1e-8:
        return np.concatenate([[1.0 - a * a / 8.0], (0.5 - a * a / 48.0) * w])
    return np.concatenate([[np.cos(a / 2.0)], np.sin(a / 2.0) / a * w])
