"""One suite of LCP cases run against every method it suits (cf. scipy's LinprogCommonTests).

Closed forms: for a diagonal ``M`` with positive entries and ``q < 0`` the solution is
``z_i = -q_i / M_ii``; for a P-matrix the solution is unique (Cottle, Pang & Stone 1992,
Thm. 3.3.7), so every method must return the same ``z``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from contactmech import lcp
from contactmech.lcp import LCPStatus

# Stewart-Trinkle step of a point mass sliding at v = (1, 0) (Stewart & Trinkle 1996; matrix
# from errata §2.4 with m = 1, h = 0.01, g = 9.81, mu = 0.5, D = [+x, -x]: q_n = -h g,
# q_t = ±v_x; sliding, c_n = h g and the friction impulse mu c_n = 0.04905 takes v_x to 0.95095).
ST_M = np.array([[1.0, 0, 0, 0], [0, 1, -1, 1], [0, -1, 1, 1], [0.5, -1, -1, 0]])
ST_Q_SLIDE = np.array([-0.0981, 1.0, -1.0, 0.0])
ST_Z_SLIDE = np.array([0.0981, 0.0, 0.04905, 0.95095])
ST_Q_STICK = np.array([-0.0981, 0.01, -0.01, 0.0])

finite = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)


def certificate_ok(M: np.ndarray, q: np.ndarray, z: np.ndarray, tol: float = 1e-7) -> bool:
    """Independent check of z >= 0, w >= 0, z.w = 0 (scaled by the problem size)."""
    w = M @ z + q
    scale = max(1.0, np.abs(q).max(), np.abs(M).sum(axis=1).max() * np.abs(z).max())
    zs = max(1.0, np.abs(z).max())
    return bool(z.min() >= -tol * zs and w.min() >= -tol * scale and abs(z @ w) <= tol * zs * scale)


@st.composite
def spd_problems(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """M = A A^T + I (symmetric positive definite, a P-matrix) and any q."""
    n = draw(st.integers(1, 6))
    A = draw(hnp.arrays(np.float64, (n, n), elements=finite))
    q = draw(hnp.arrays(np.float64, (n,), elements=finite))
    return A @ A.T + np.eye(n), q


@st.composite
def p_problems(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """M = D + S with D positive diagonal, S skew: x.Mx = x.Dx > 0, so M is a P-matrix."""
    n = draw(st.integers(1, 6))
    d = draw(hnp.arrays(np.float64, (n,), elements=st.floats(0.1, 3.0)))
    B = draw(hnp.arrays(np.float64, (n, n), elements=finite))
    q = draw(hnp.arrays(np.float64, (n,), elements=finite))
    return np.diag(d) + (B - B.T), q


class LCPMethodSuite:
    """Cases every method must pass; ``general`` methods also get non-symmetric matrices."""

    method: str = ""
    general: bool = True

    def solve(self, M, q, **options):  # type: ignore[no-untyped-def]
        return lcp.solve(M, q, self.method, **options)

    def test_2x2_closed_form(self) -> None:
        # Siconos lcp_deudeu: both w rows active, z = M^{-1}(-q) = (4/3, 7/3).
        r = self.solve([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
        assert r.success and r.status is LCPStatus.SOLVED
        np.testing.assert_allclose(r.z, [4 / 3, 7 / 3], rtol=1e-8)
        np.testing.assert_allclose(r.w, [0.0, 0.0], atol=1e-8)

    def test_diagonal_closed_form(self) -> None:
        d = np.arange(1.0, 8.0)
        q = np.array([-1.0, 2.0, -3.0, 0.5, -2.0, 1.0, -7.0])
        r = self.solve(np.diag(d), q)
        assert r.success
        np.testing.assert_allclose(r.z, np.maximum(-q / d, 0.0), atol=1e-9)

    def test_q_nonnegative_gives_zero(self) -> None:
        r = self.solve(np.array([[1.0, -5.0], [3.0, 1.0]]), np.array([0.0, 2.0]))
        assert r.success and r.z.tolist() == [0.0, 0.0] and r.w.tolist() == [0.0, 2.0]

    def test_empty_problem_is_solved(self) -> None:
        r = self.solve(np.zeros((0, 0)), np.zeros(0))
        assert r.success and r.z.shape == (0,) and r.residual == 0.0

    def test_result_is_frozen_and_consistent(self) -> None:
        M = np.array([[2.0, 1.0], [1.0, 2.0]])
        q = np.array([-5.0, -6.0])
        r = self.solve(M, q)
        with pytest.raises(AttributeError):
            r.success = False  # type: ignore[misc]
        with pytest.raises(ValueError):
            r.z[0] = 1.0
        np.testing.assert_allclose(r.w, M @ r.z + q, atol=1e-15)
        w = M @ r.z + q
        assert r.residual == max(0.0, -r.z.min(), -w.min(), abs(r.z @ w))
        assert r.projection_error == pytest.approx(
            np.linalg.norm(r.z - np.maximum(0.0, r.z - w)) / max(1.0, np.linalg.norm(q))
        )
        d = r.as_dict()
        assert {"success", "status", "z", "w", "residual", "iterations", "method"} <= set(d)

    def test_murty_unique_solution(self) -> None:
        # Murty (1988) §6.1: the solution is 2^n e_n.
        p = lcp.murty_problem(5)
        r = self.solve(p.M, p.q)
        assert r.success
        np.testing.assert_allclose(r.z, [0, 0, 0, 0, 32.0], atol=1e-8)

    def test_stewart_trinkle_sliding_step(self) -> None:
        if not self.general:
            pytest.skip("non-symmetric Stewart-Trinkle matrix does not suit this method")
        r = self.solve(ST_M, ST_Q_SLIDE)
        assert r.success
        np.testing.assert_allclose(r.z, ST_Z_SLIDE, atol=1e-12)
        # v+ = v* + (beta_1 - beta_2) = 1 - mu g h: deceleration of exactly mu g.
        assert 1.0 + r.z[1] - r.z[2] == pytest.approx(1.0 - 0.5 * 9.81 * 0.01, abs=1e-12)

    def test_stewart_trinkle_sticking_step(self) -> None:
        # v = (0.01, 0): the step sticks, v+ = 0; beta is not unique, its net is 0.01.
        if not self.general:
            pytest.skip("non-symmetric Stewart-Trinkle matrix does not suit this method")
        r = self.solve(ST_M, ST_Q_STICK)
        assert r.success
        assert r.z[0] == pytest.approx(0.0981, abs=1e-12)
        assert 0.01 + r.z[1] - r.z[2] == pytest.approx(0.0, abs=1e-12)


class TestLemke(LCPMethodSuite):
    method = "lemke"


class TestEnumerate(LCPMethodSuite):
    method = "enumerate"


class TestAuto(LCPMethodSuite):
    method = "auto"


class TestPGS(LCPMethodSuite):
    method = "pgs"
    general = False

    def solve(self, M, q, **options):  # type: ignore[no-untyped-def]
        return lcp.solve(M, q, "pgs", tol=1e-12, **options)


# Property tests live outside the class hierarchy (hypothesis forbids one @given test being
# run from several subclasses); they are parametrized over the same methods instead.
SUITES = {"lemke": TestLemke(), "enumerate": TestEnumerate(), "auto": TestAuto(), "pgs": TestPGS()}


@pytest.mark.parametrize("name", list(SUITES))
@settings(max_examples=50, deadline=None)
@given(problem=spd_problems())
def test_spd_matches_enumeration(name: str, problem: tuple[np.ndarray, np.ndarray]) -> None:
    M, q = problem
    r = SUITES[name].solve(M, q)
    assert r.success, r.message
    assert certificate_ok(M, q, r.z)
    oracle = lcp.solve(M, q, "enumerate")
    assert oracle.success
    np.testing.assert_allclose(r.z, oracle.z, atol=1e-6 * max(1.0, np.abs(oracle.z).max()))


@pytest.mark.parametrize("name", list(SUITES))
@settings(max_examples=50, deadline=None)
@given(problem=p_problems())
def test_p_matrix_claims_are_true(name: str, problem: tuple[np.ndarray, np.ndarray]) -> None:
    M, q = problem
    suite = SUITES[name]
    r = suite.solve(M, q)
    assert np.isfinite(r.z).all() and np.isfinite(r.w).all()
    assert r.success == (r.status is LCPStatus.SOLVED)
    if r.success:
        assert certificate_ok(M, q, r.z)
        assert r.relative_residual <= r.tolerance
        oracle = lcp.solve(M, q, "enumerate")
        scale = max(1.0, np.abs(oracle.z).max())
        np.testing.assert_allclose(r.z, oracle.z, atol=1e-6 * scale)
    elif suite.general:
        pytest.fail(f"{name} failed on a P-matrix: {r.message}")
    else:
        # PGS need not converge on a non-symmetric P-matrix, but its failure must be honest
        # (a failing status whose certificate really fails), and where PSOR provably
        # converges (row diagonal dominance with off-diagonal sums <= diag / 2, a contraction
        # by at least 2 per sweep; Cottle-Pang-Stone 1992 §5.2) it must not fail at all.
        assert r.status in (LCPStatus.ITERATION_LIMIT, LCPStatus.DIVERGED), r.message
        assert r.relative_residual > r.tolerance
        off = np.abs(M).sum(axis=1) - np.abs(np.diag(M))
        assert not np.all(off <= 0.5 * np.diag(M)), f"PGS failed on a dominant M: {r.message}"


def test_pgs_solves_diagonally_dominant_p_matrices() -> None:
    # The dominant case of the property above, drawn often enough to exercise it.
    rng = np.random.default_rng(5)
    for _ in range(50):
        n = int(rng.integers(1, 7))
        d = rng.uniform(0.5, 3.0, n)
        B = rng.uniform(-1.0, 1.0, (n, n))
        S = B - B.T  # skew: M = D + S is a P-matrix; scaled below to be dominant as well
        M = np.diag(d) + S * 0.5 * float(np.min(d / np.maximum(np.abs(S).sum(axis=1), 1e-9)))
        q = rng.uniform(-3.0, 3.0, n)
        r = SUITES["pgs"].solve(M, q)
        assert r.success, r.message
        oracle = lcp.solve(M, q, "enumerate")
        np.testing.assert_allclose(r.z, oracle.z, atol=1e-8 * max(1.0, np.abs(oracle.z).max()))
