"""Benchmark of the LCP solvers of ``contactmech.lcp`` against baselines run in the same process.

Not part of the test suite. Run with ``python benchmarks/bench_lcp.py [--quick]``.

1. Lemke vs enumeration (the oracle) on random P-matrices, n = 4..10.
2. Lemke vs PGS vs a scipy bound-constrained least-squares solution (``lsq_linear``, BVLS) on
   symmetric positive definite contact-like problems ``M = J J^T / m + 1e-3 I``, n = 10..100:
   for SPD ``M = L L^T`` the LCP is the QP ``min z.Mz/2 + q.z, z >= 0`` =
   ``min ||L^T z + L^{-1} q||^2, z >= 0``.
3. Per-call cost on the 4x4 Stewart-Trinkle step (``solve`` vs the bare kernel).

Every answer is checked against the others before it is timed. Ratios > 1 mean the baseline is
slower than the method in the row's first column.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.linalg import solve_triangular
from scipy.optimize import lsq_linear

from benchmarks.timing import best_time
from contactmech import lcp


def p_matrix_problem(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Positive diagonal plus skew part: a non-symmetric P-matrix (unique solution)."""
    B = rng.normal(size=(n, n))
    return np.diag(rng.uniform(0.5, 2.0, n)) + 0.5 * (B - B.T), rng.normal(size=n)


def contact_problem(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Delassus-like SPD matrix ``J J^T / m + 1e-3 I`` (m = 3n/2 body coordinates)."""
    m = 3 * n // 2
    J = rng.normal(size=(n, m))
    return J @ J.T / m + 1e-3 * np.eye(n), rng.normal(size=n) - 0.5


def qp_baseline(M: np.ndarray, q: np.ndarray) -> np.ndarray:
    L = np.linalg.cholesky(M)
    b = -solve_triangular(L, q, lower=True)
    return lsq_linear(L.T, b, bounds=(0.0, np.inf), method="bvls", tol=1e-12).x


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, shorter timing")
    args = parser.parse_args()
    budget = 0.1 if args.quick else 0.3
    rng = np.random.default_rng(0)

    print("1. Lemke vs enumeration, random non-symmetric P-matrices")
    print(f"{'n':>4} {'lemke [ms]':>11} {'pivots':>7} {'enum [ms]':>10} {'enum/lemke':>11}")
    for n in (4, 6, 8) if args.quick else (4, 6, 8, 10):
        M, q = p_matrix_problem(n, rng)
        a, b = lcp.solve(M, q, "lemke"), lcp.solve(M, q, "enumerate")
        assert a.success and b.success and np.allclose(a.z, b.z, atol=1e-8)
        t_l = best_time(lambda M=M, q=q: lcp.solve(M, q, "lemke"), budget)
        t_e = best_time(lambda M=M, q=q: lcp.solve(M, q, "enumerate"), budget)
        print(f"{n:4d} {t_l * 1e3:11.3f} {a.iterations:7d} {t_e * 1e3:10.3f} {t_e / t_l:11.1f}")

    print("\n2. Lemke vs PGS vs scipy lsq_linear (BVLS), SPD contact-like problems")
    print(
        f"{'n':>4} {'lemke [ms]':>11} {'pivots':>7} {'pgs [ms]':>9} {'sweeps':>7} "
        f"{'bvls [ms]':>10} {'pgs/lemke':>10} {'bvls/lemke':>11}"
    )
    for n in (10, 30) if args.quick else (10, 20, 50, 100):
        M, q = contact_problem(n, rng)
        a = lcp.solve(M, q, "lemke")
        b = lcp.solve(M, q, "pgs")
        c = qp_baseline(M, q)
        assert a.success and b.success
        scale = max(1.0, float(np.abs(a.z).max()))
        assert np.allclose(a.z, c, atol=1e-6 * scale), "BVLS disagrees with Lemke"
        assert np.allclose(a.z, b.z, atol=1e-5 * scale), "PGS disagrees with Lemke"
        t_l = best_time(lambda M=M, q=q: lcp.solve(M, q, "lemke"), budget)
        t_p = best_time(lambda M=M, q=q: lcp.solve(M, q, "pgs"), budget)
        t_q = best_time(lambda M=M, q=q: qp_baseline(M, q), budget)
        print(
            f"{n:4d} {t_l * 1e3:11.3f} {a.iterations:7d} {t_p * 1e3:9.3f} {b.iterations:7d} "
            f"{t_q * 1e3:10.3f} {t_p / t_l:10.2f} {t_q / t_l:11.2f}"
        )

    print("\n3. Per-call cost, 4x4 Stewart-Trinkle step")
    M = np.array([[1.0, 0, 0, 0], [0, 1, -1, 1], [0, -1, 1, 1], [0.5, -1, -1, 0]])
    q = np.array([-0.0981, 1.0, -1.0, 0.0])
    d = np.ones(4)
    t_s = best_time(lambda: lcp.solve(M, q, "lemke"), budget)
    t_a = best_time(lambda: lcp.solve(M, q, "auto"), budget)
    t_k = best_time(lambda: lcp.lemke_kernel(M, q, d, 100), budget)
    print(f"   solve(lemke) {t_s * 1e6:8.1f} us   solve(auto) {t_a * 1e6:8.1f} us")
    share = 100 * (1 - t_k / t_s)
    print(f"   lemke_kernel {t_k * 1e6:8.1f} us   validation + certificate {share:.0f}%")


if __name__ == "__main__":
    main()
