"""Report section: linear complementarity problems (notes §2.4.2)."""

from __future__ import annotations

import numpy as np

from contactmech.report.page import Figure, ReportContext, Section, Table
from contactmech.lcp import solve

__all__ = ["NO_SOLUTION", "lcp_section"]

#: An LCP without a solution: ``w_1 + w_2 = -2`` for every ``z``, so ``w >= 0`` is impossible.
NO_SOLUTION = (np.array([[1.0, -1.0], [-1.0, 1.0]]), np.array([-1.0, -1.0]))


def _vec(values: list[float]) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


def lcp_section(ctx: ReportContext) -> Section:
    """The shipped problems (solved by the demo), one without a solution, Murty's 2^n."""
    data = ctx.summary["lcp"]
    solved = {p["name"]: p for p in data["problems"]}
    st = solved["lcp_stewart_trinkle"]
    M, q = NO_SOLUTION
    none = solve(M, q)
    pivots = {int(n): int(k) for n, k in data["murty_pivots"].items()}
    exact = all(k == 2**n for n, k in pivots.items())
    rows = [
        (
            p["name"],
            str(p["n"]),
            p["status"],
            p["method"],
            str(p["iterations"]),
            f"{p['residual']:.2e}",
        )
        for p in data["problems"]
    ]
    rows.append(
        (
            "no solution (2 x 2)",
            "2",
            none.status.value,
            none.method,
            str(none.iterations),
            "-" if none.success else "no answer",
        )
    )
    paragraphs = (
        "Find z ≥ 0 with w = M z + q ≥ 0 and zᵀw = 0. The contact-dynamics step of the "
        "notes is such a problem; the shipped Stewart–Trinkle step (n = "
        f"{st['n']}) is solved by {st['method']} in {st['iterations']} pivots: z = "
        f"{_vec(st['z'])}, w = {_vec(st['w'])}, residual {st['residual']:.2e} (re-checked "
        "after solving).",
        "M = [[1, -1], [-1, 1]], q = (-1, -1) has no solution (w₁ + w₂ = -2 for every z). "
        f"The solver says so instead of returning a wrong z: status {none.status.value}, "
        f"success {none.success} ({none.message.split(';')[-1].strip()}).",
        "Murty's example makes Lemke's method visit 2^n bases: the figure shows the pivot "
        f"count for n = 1..{max(pivots)}, {list(pivots.values())}, "
        f"{'exactly' if exact else 'not exactly'} 2^n.",
    )
    return Section(
        key="lcp",
        title="Linear complementarity problems",
        notes="§2.4.2 Extended-Body Contact Mechanics: Linear Complementarity Formulation for "
        "Contact",
        paragraphs=paragraphs,
        figures=(Figure(data["figure"], "Murty's example: Lemke pivots against n"),),
        tables=(
            Table(
                ("problem", "n", "status", "method", "iterations", "residual"),
                tuple(rows),
                "Solved in this run",
            ),
        ),
        numbers={
            "no_solution": {"status": none.status.value, "success": none.success},
            "murty_exact_2n": exact,
        },
    )
