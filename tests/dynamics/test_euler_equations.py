"""Free rotation in space (dynamics/euler_equations.py) against the torque-free invariants.

Closed forms: a torque-free rigid body keeps its kinetic energy E = omega^T I omega / 2 and the
magnitude of its angular momentum |L| = |I omega| (Landau & Lifshitz, Mechanics, §36-37);
rotation about the intermediate principal axis is unstable (the Dzhanibekov effect: the body
flips periodically), about the extreme axes it is stable. A constant torque about a principal
axis from rest gives omega = tau t / I exactly.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.euler_equations import midpoint_rotation, rotate
from contactmech.spatial import quaternion_to_matrix

INERTIA = np.diag([1.0, 2.0, 3.0])


def _spin(omega0: np.ndarray, seconds: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Body-frame angular velocities and orientations of a torque-free body, (T, 3), (T, 4)."""
    n = round(seconds / h)
    omegas = np.empty((n + 1, 3))
    quats = np.empty((n + 1, 4))
    omegas[0], quats[0] = omega0, [1.0, 0.0, 0.0, 0.0]
    for i in range(n):
        R = quaternion_to_matrix(quats[i])
        w_body = midpoint_rotation(INERTIA, omegas[i], np.zeros(3), h)
        quats[i + 1] = rotate(quats[i], R @ w_body, h)
        # the step turns about omega itself, so the body-frame vector is unchanged by it
        omegas[i + 1] = quaternion_to_matrix(quats[i + 1]).T @ (R @ w_body)
    return omegas, quats


def test_dzhanibekov_flip_keeps_energy_and_momentum_over_10_s() -> None:
    # spin about the intermediate axis (I_2) with a 1e-2 rad/s perturbation: it flips
    # (omega_2 changes sign) within 10 s, and E and |L| stay within 1e-4 relative (the issue's
    # bound; the midpoint rule keeps both quadratic invariants to rounding)
    omegas, quats = _spin(np.array([0.01, 5.0, 0.01]), seconds=10.0, h=1e-3)
    energy = 0.5 * np.einsum("ti,ij,tj->t", omegas, INERTIA, omegas)
    momentum = np.linalg.norm(omegas @ INERTIA, axis=1)
    assert np.abs(energy / energy[0] - 1).max() < 1e-4
    assert np.abs(momentum / momentum[0] - 1).max() < 1e-4
    assert np.abs(energy / energy[0] - 1).max() < 1e-10  # what the integrator actually keeps
    assert omegas[:, 1].min() < -4.0  # flipped: the spin reversed in the body frame
    assert np.abs(np.linalg.norm(quats, axis=1) - 1).max() < 1e-12


def test_spin_about_an_extreme_axis_is_stable() -> None:
    omegas, _ = _spin(np.array([0.01, 0.01, 5.0]), seconds=2.0, h=1e-3)
    assert omegas[:, 2].min() > 4.99


def test_constant_torque_from_rest_is_exact() -> None:
    omega = np.zeros(3)
    for _ in range(100):
        omega = midpoint_rotation(INERTIA, omega, np.array([0.0, 0.0, 0.3]), 0.01)
    np.testing.assert_allclose(omega, [0.0, 0.0, 0.3 * 1.0 / 3.0], atol=1e-14)


@settings(max_examples=40, deadline=None)
@given(
    moments=st.lists(st.floats(0.1, 10.0), min_size=3, max_size=3),
    omega=st.lists(st.floats(-20.0, 20.0), min_size=3, max_size=3),
    h=st.floats(1e-4, 1e-2),
)
def test_one_step_keeps_both_quadratic_invariants(
    moments: list[float], omega: list[float], h: float
) -> None:
    inertia = np.diag(moments)
    w0 = np.array(omega)
    w1 = midpoint_rotation(inertia, w0, np.zeros(3), h)
    e0, e1 = w0 @ inertia @ w0, w1 @ inertia @ w1
    l0, l1 = np.linalg.norm(inertia @ w0), np.linalg.norm(inertia @ w1)
    scale_e = max(e0, 1e-300)
    assert abs(e1 - e0) <= 1e-12 * scale_e
    assert abs(l1 - l0) <= 1e-12 * max(l0, 1e-300)
