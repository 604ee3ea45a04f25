"""Free rotation of rigid bodies in space: Euler's equations by the implicit midpoint rule,
and the orientation update by the exponential map.

Euler's equations in the body frame (inertia ``I`` about the centre of mass, body-frame
angular velocity ``omega``, body-frame torque ``tau``): ``I omega' + omega x I omega = tau``.
One step of length ``h`` by the implicit midpoint rule (Hairer, Lubich & Wanner, *Geometric
Numerical Integration*, §IV.2 and §VII.5), with ``omega_m = (omega_0 + omega_1) / 2``::

    I (omega_1 - omega_0) + h omega_m x I omega_m = h tau

solved by Newton's method (Jacobian ``I + h/2 ([omega_m]x I - [I omega_m]x)``). What it
conserves exactly (up to the Newton tolerance, ~1e-15 relative): with ``tau = 0``, the kinetic
energy ``E = omega^T I omega / 2`` and the magnitude of the angular momentum ``|L| = |I omega|``,
because both are quadratic invariants of the torque-free equations and the midpoint rule keeps
every quadratic invariant (multiply the step by ``omega_m`` or by ``I omega_m``: the gyroscopic
term drops out). The explicit term ``h omega x I omega`` of a plain semi-implicit Euler step
adds energy every step, so a body spinning near its unstable intermediate axis gains speed.

The orientation follows the world-frame angular velocity ``w = R omega`` of the end of the
step by the exponential map, ``q_1 = exp(h w / 2) q_0`` (:func:`rotate`); the rotation of
the step is about ``w`` itself, so ``omega`` read back in the new frame, ``R_1^T w``, equals
``R_0^T w``, and the invariants carry over from step to step (the world direction of ``L``
is kept to ``O(h)`` only).

>>> inertia = np.diag([1.0, 2.0, 3.0])
>>> omega = midpoint_rotation(inertia, np.array([0.1, 5.0, 0.1]), np.zeros(3), 0.01)
>>> bool(abs(omega @ inertia @ omega - 50.04) < 1e-12)
True
"""

from __future__ import annotations

import numpy as np

from contactmech.spatial import quaternion_multiply, rotvec_to_quaternion, skew

__all__ = ["MAX_NEWTON_ITERATIONS", "midpoint_rotation", "rotate"]

#: Newton iterations of one midpoint step at most; it converges in 3–6 for ``h |omega| < 1``.
MAX_NEWTON_ITERATIONS = 50


def midpoint_rotation(
    inertia: np.ndarray, omega: np.ndarray, torque: np.ndarray, h: float
) -> np.ndarray:
    """The body-frame angular velocity ``(3,)`` after one implicit-midpoint step of Euler's
    equations (module docstring).

    ``inertia (3, 3)`` about the centre of mass in the body frame (symmetric positive
    definite); ``omega (3,)`` body-frame angular velocity at the start; ``torque (3,)``
    body-frame torque, constant over the step; ``h`` (s).
    """
    inertia = np.asarray(inertia, dtype=float)
    w0 = np.asarray(omega, dtype=float)
    rhs = inertia @ w0 + h * np.asarray(torque, dtype=float)
    w1 = w0.copy()
    scale = max(float(np.abs(w0).max()), 1e-300)
    for _ in range(MAX_NEWTON_ITERATIONS):
        wm = 0.5 * (w0 + w1)
        lm = inertia @ wm
        skew_m = skew(wm)
        residual = inertia @ w1 + h * (skew_m @ lm) - rhs
        jac = inertia + 0.5 * h * (skew_m @ inertia - skew(lm))
        delta = np.linalg.solve(jac, residual)
        w1 = w1 - delta
        if float(np.abs(delta).max()) <= 1e-15 * scale:
            break
    return w1


def rotate(quaternion: np.ndarray, omega_world: np.ndarray, h: float) -> np.ndarray:
    """``q_1 = exp(h w / 2) q_0`` for the world-frame angular velocity ``w (3,)``, renormalised
    (``(4,)``, ``(w, x, y, z)``).

    >>> rotate(np.array([1.0, 0, 0, 0]), np.array([0.0, 0.0, np.pi]), 1.0).round(12).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    q = quaternion_multiply(
        rotvec_to_quaternion(h * np.asarray(omega_world, dtype=float)), quaternion
    )
    return q / np.linalg.norm(q)
