"""Every LCP method on degenerate problems: n = 0, the zero matrix, duplicated
rows. Each answer is either a solution whose certificate ``z >= 0, w = M z + q >= 0,
z . w = 0`` re-checks here, or a failing status that says why, never a wrong success.

Reference answers by hand: with ``M = 0`` the LCP is solvable iff ``q >= 0`` (then ``w = q``
and ``z`` is any vector with ``z . q = 0``; ``z = 0`` is the least one).
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech import lcp
from contactmech.lcp import LCPMethod, LCPStatus

METHODS = list(LCPMethod)


def certificate(M, q, r) -> None:
    M, q = np.asarray(M, dtype=float), np.asarray(q, dtype=float)
    np.testing.assert_allclose(r.w, M @ r.z + q, atol=1e-12)
    assert np.all(r.z >= 0) and np.all(r.w >= -1e-12) and abs(r.z @ r.w) <= 1e-12


@pytest.mark.parametrize("method", METHODS)
def test_empty_problem_is_solved_by_the_empty_vector(method: LCPMethod) -> None:
    r = lcp.solve(np.zeros((0, 0)), np.zeros(0), method=method)
    assert r.success and r.status is LCPStatus.SOLVED
    assert r.z.shape == r.w.shape == (0,) and r.residual == 0.0


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("q", [[1.0, 2.0], [0.0, 0.0]])
def test_zero_matrix_with_nonnegative_q(method: LCPMethod, q: list[float]) -> None:
    """z = 0 solves it; PGS divides by the diagonal, so it declines (UNSUITABLE) instead."""
    r = lcp.solve(np.zeros((2, 2)), q, method=method)
    if method is LCPMethod.PGS:
        assert r.status is LCPStatus.UNSUITABLE and not r.success
        assert "diagonal" in r.message
    else:
        assert r.success and r.status is LCPStatus.SOLVED, r.message
        assert r.z.tolist() == [0.0, 0.0] and r.w.tolist() == q


@pytest.mark.parametrize("method", METHODS)
def test_zero_matrix_with_a_negative_q_has_no_solution(method: LCPMethod) -> None:
    """w_1 = q_1 = -1 whatever z: no solution, and no method may claim one."""
    r = lcp.solve(np.zeros((2, 2)), [-1.0, 2.0], method=method)
    assert not r.success
    expected = {
        LCPMethod.AUTO: LCPStatus.NO_SOLUTION_FOUND,
        LCPMethod.LEMKE: LCPStatus.RAY_TERMINATION,
        LCPMethod.PGS: LCPStatus.UNSUITABLE,
        LCPMethod.ENUMERATE: LCPStatus.NO_SOLUTION_FOUND,
    }
    assert r.status is expected[method], r.message
    assert np.isfinite(r.z).all() and r.residual > 0


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    ("M", "q"),
    [
        ([[2.0, 1.0], [2.0, 1.0]], [-1.0, -1.0]),  # two equal rows: a line of solutions
        ([[1.0, 1.0], [1.0, 1.0]], [-1.0, -2.0]),  # equal rows, different q: z1 + z2 = 2
        ([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [-1.0, -1.0, 0.5]),
    ],
    ids=["equal_rows", "equal_rows_shifted_q", "duplicate_row_and_zero_column"],
)
def test_duplicated_rows_give_a_checked_solution(method: LCPMethod, M, q) -> None:
    r = lcp.solve(M, q, method=method)
    if method is LCPMethod.PGS and np.any(np.diag(M) <= 0):
        assert r.status is LCPStatus.UNSUITABLE and not r.success
        return
    if method is LCPMethod.LEMKE and len(q) == 3:
        # Not copositive-plus (z = e2 has z.Mz = 0 but (M + M^T) z = e1 != 0), so Lemke may
        # end on a secondary ray although z = (1, 0, 0) solves it (Cottle-Pang-Stone 1992,
        # Thm 4.4.13 covers copositive-plus M only): it does, and says so.
        assert r.status is LCPStatus.RAY_TERMINATION and not r.success
        return
    assert r.success and r.status is LCPStatus.SOLVED, r.message
    certificate(M, q, r)


def test_duplicate_row_and_zero_column_solutions_by_hand() -> None:
    """w3 = z3 + 0.5 > 0 forces z3 = 0; w1 = w2 = z1 - 1 >= 0 with z1 w1 = 0 forces z1 = 1;
    then w2 = 0 and z2 >= 0 is free: the solutions are z = (1, s, 0), s >= 0."""
    M, q = [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [-1.0, -1.0, 0.5]
    r = lcp.solve(M, q, "auto")
    assert r.success and r.z[0] == pytest.approx(1.0) and r.z[1] >= 0.0 and r.z[2] == 0.0
    certificate(M, q, r)


def test_duplicated_rows_solutions_by_hand() -> None:
    """equal_rows: every solution has 2 z1 + z2 = 1 (w = 0); Lemke ends at z = (0, 1),
    enumeration and PGS at z = (1/2, 0) -- both on that line."""
    M, q = [[2.0, 1.0], [2.0, 1.0]], [-1.0, -1.0]
    for method in METHODS:
        r = lcp.solve(M, q, method=method)
        assert 2 * r.z[0] + r.z[1] == pytest.approx(1.0) and np.allclose(r.w, 0.0)
