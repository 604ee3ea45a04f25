"""Stewart-Trinkle LCPs assembled by our own dynamics code, solved by ``lcp.solve``.

``random_stewart_trinkle_lcp(seed)`` builds the velocity-level LCP of Stewart & Trinkle
(1996) for random contacts between three random planar bodies (and the ground) with
:func:`contactmech.dynamics.stewart_trinkle.contact_rows` and ``lcp_matrices``: 8 contacts,
``n = 32``. The gaps are ``>= 0`` and there is no restitution, so the bias ``b >= 0``; such
problems are the ones a time stepper hands to its solver, and Drake's MobyLcpSolver solves
them. quantecon's ``lcp_lemke`` ends on a secondary ray on seed 84 (it reports
``success = False``); ``benchmarks/bench_lcp.py`` checks that in the same run as its timings
(quantecon is a benchmark peer, not a test dependency). This module imports no test
framework, so that the benchmark can load its problem builder.
"""

from __future__ import annotations

import numpy as np

from contactmech import lcp
from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.stewart_trinkle import contact_bias, contact_rows, lcp_matrices

QUANTECON_FAILS_SEED = 84
"""The seed of a random 32-variable problem on which quantecon's lcp_lemke ray-terminates."""


def random_stewart_trinkle_lcp(
    seed: int, contacts: int = 8, bodies: int = 3, h: float = 1e-3
) -> tuple[np.ndarray, np.ndarray]:
    """``(M (4K, 4K), q (4K,))`` of random contacts on ``bodies`` random bodies (seeded)."""
    rng = np.random.default_rng(seed)
    a = rng.integers(0, bodies, contacts)
    b = rng.integers(-1, bodies, contacts)
    b = np.where(b == a, -1, b)  # -1: the contact is with static geometry
    angle = rng.uniform(0.0, 2.0 * np.pi, contacts)
    normal = np.column_stack([np.cos(angle), np.sin(angle)])
    point = rng.uniform(-0.5, 0.5, (contacts, 2))
    phi = rng.uniform(0.0, 1e-3, contacts)
    mu = rng.uniform(0.0, 1.0, contacts)
    found = ContactSet(a, b, np.where(b < 0, 0, -1), point, normal, phi, mu, np.zeros(contacts))
    poses = np.column_stack(
        [rng.uniform(-0.3, 0.3, (bodies, 2)), rng.uniform(-np.pi, np.pi, bodies)]
    )
    mass = rng.uniform(0.1, 10.0, bodies)
    inertia = mass * rng.uniform(0.001, 0.1, bodies)
    inv_mass = np.column_stack([1.0 / mass, 1.0 / mass, 1.0 / inertia]).ravel()
    v = rng.normal(size=3 * bodies)
    gravity = np.tile([0.0, -STANDARD_GRAVITY * float(mass.mean()), 0.0], bodies)
    v_star = v + h * inv_mass * gravity
    jn, jt = contact_rows(found, poses, np.arange(bodies), 3 * bodies)
    bias = contact_bias(phi, jn @ v, np.zeros(contacts), h)
    return lcp_matrices(inv_mass, v_star, jn, jt, bias, mu)


def _is_solution(M: np.ndarray, q: np.ndarray, z: np.ndarray) -> bool:
    """Independent check: z >= 0, w >= 0, z . w = 0 up to rounding of the problem's size."""
    w = M @ z + q
    scale = max(1.0, float(np.abs(q).max()), float(np.abs(M).sum(axis=1).max() * np.abs(z).max()))
    zs = max(1.0, float(np.abs(z).max()))
    tol = 1e-9
    return bool(z.min() >= -tol * zs and w.min() >= -tol * scale and abs(z @ w) <= tol * zs * scale)


def test_random_32_variable_problem_that_quantecon_fails_is_solved() -> None:
    M, q = random_stewart_trinkle_lcp(QUANTECON_FAILS_SEED)
    assert M.shape == (32, 32) and q.min() < 0.0
    for method in ("lemke", "auto"):
        r = lcp.solve(M, q, method)
        assert r.success, r.message
        assert _is_solution(M, q, np.asarray(r.z))
    # the reference kernel takes the same path
    z, code, pivots = lcp.lemke_kernel(M, q, np.ones(32), 10_000)
    r = lcp.solve(M, q, "lemke")
    assert code == 0 and pivots == r.iterations
    np.testing.assert_array_equal(z, r.z)


def test_random_stewart_trinkle_problems_are_all_solved() -> None:
    # 300 seeds solved in development; 100 here keep the test quick.
    for seed in range(100):
        M, q = random_stewart_trinkle_lcp(seed)
        r = lcp.solve(M, q, "lemke")
        assert r.success, (seed, r.message)
        assert _is_solution(M, q, np.asarray(r.z)), seed


def test_warm_start_from_previous_basis_on_a_nearby_problem() -> None:
    # The next time step's LCP differs little: the previous basis usually solves it at once,
    # and whatever happens the answer is a certified solution.
    M, q = random_stewart_trinkle_lcp(3)
    first = lcp.solve(M, q)
    again = lcp.solve(M, q, basis=first.basis)
    assert again.success and again.iterations == 0
    np.testing.assert_allclose(again.z, first.z, atol=1e-12 * max(1.0, np.abs(first.z).max()))
    near = lcp.solve(M, q * (1.0 + 1e-6), basis=first.basis)
    assert near.success and near.iterations == 0
    assert _is_solution(M, q * (1.0 + 1e-6), np.asarray(near.z))
