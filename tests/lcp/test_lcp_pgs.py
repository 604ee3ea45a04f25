"""Projected Gauss-Seidel / SOR: convergence, limits and the matrices it does not suit."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from contactmech import lcp
from contactmech.lcp import LCPStatus

DATA = Path(__file__).resolve().parent.parent / "data" / "lcp"


def test_contact_like_spd_problem_converges_with_sor() -> None:
    # Siconos lcp_mmc: symmetric positive definite (checked), PSOR converges (CPS §5.2).
    p = lcp.read_siconos(DATA / "lcp_mmc.dat")
    exact = lcp.solve(p.M, p.q, "lemke").z
    gs = lcp.solve(p.M, p.q, "pgs", tol=1e-12)
    sor = lcp.solve(p.M, p.q, "pgs", tol=1e-12, omega=1.5)
    for r in (gs, sor):
        assert r.success and r.iterations > 1
        np.testing.assert_allclose(r.z, exact, atol=1e-10)
    assert sor.iterations != gs.iterations


def test_iteration_limit_is_reported_not_faked() -> None:
    p = lcp.read_siconos(DATA / "lcp_mmc.dat")
    r = lcp.solve(p.M, p.q, "pgs", max_iterations=3)
    assert r.status is LCPStatus.ITERATION_LIMIT and not r.success and r.iterations == 3
    assert np.isfinite(r.z).all() and r.relative_residual > r.tolerance


def test_warm_start_at_the_solution_takes_no_sweep() -> None:
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-5.0, -6.0])
    r = lcp.solve(M, q, "pgs", z0=np.array([4 / 3, 7 / 3]))
    assert r.success and r.iterations == 0


def test_zero_diagonal_is_unsuitable() -> None:
    # Stewart-Trinkle matrix of tests/lcp/test_lcp_methods.py: M[3, 3] = 0 (errata §2.4).
    M = np.array([[1.0, 0, 0, 0], [0, 1, -1, 1], [0, -1, 1, 1], [0.5, -1, -1, 0]])
    r = lcp.solve(M, [-0.0981, 1.0, -1.0, 0.0], "pgs")
    assert r.status is LCPStatus.UNSUITABLE and not r.success and r.iterations == 0


def test_divergence_is_detected_before_overflow() -> None:
    # M = [[1, -3], [-3, 1]] (indefinite): each sweep multiplies the iterate by about 9.
    r = lcp.solve([[1.0, -3.0], [-3.0, 1.0]], [-1.0, -1.0], "pgs")
    assert r.status is LCPStatus.DIVERGED and not r.success
    assert np.isfinite(r.z).all() and np.isfinite(r.w).all()
