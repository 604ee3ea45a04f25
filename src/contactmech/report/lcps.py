"""Report section: linear complementarity problems (notes §2.4.2)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.lcp import murty_problem, read_siconos, solve
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_FILES", "NO_SOLUTION", "lcp_section", "lcp_summary"]

#: The shipped problems the demo solves.
DEMO_FILES = ("lcp_stewart_trinkle.dat", "lcp_murty.dat")

#: An LCP without a solution: ``w_1 + w_2 = -2`` for every ``z``, so ``w >= 0`` is impossible.
NO_SOLUTION = (np.array([[1.0, -1.0], [-1.0, 1.0]]), np.array([-1.0, -1.0]))


def _vec(values: list[float]) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


def lcp_summary(out: Path) -> dict[str, Any]:
    """Solve :data:`DEMO_FILES`, count Lemke's pivots on Murty's family for n = 1..10 and
    plot them into ``out``; the demo's ``"lcp"`` entry."""
    summary: dict[str, Any] = {"problems": []}
    print("LCP solvers (contactmech lcp)")
    print(f"  {'problem':22s} {'n':>3s} {'status':10s} {'method':8s} {'iter':>5s} residual")
    for name in DEMO_FILES:
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            problem = read_siconos(path)
        result = solve(problem.M, problem.q)
        print(
            f"  {problem.name:22s} {problem.n:3d} {result.status.value:10s} "
            f"{result.method:8s} {result.iterations:5d} {result.residual:.2e}"
        )
        summary["problems"].append({"name": problem.name, **result.as_dict()})
    sizes = list(range(1, 11))
    pivots = [solve(p.M, p.q, "lemke").iterations for p in map(murty_problem, sizes)]
    summary["murty_pivots"] = dict(zip(sizes, pivots))
    print(f"  Murty's example: Lemke pivots for n = 1..10: {pivots} (2^n)")
    summary["figure"] = _plot_murty(sizes, pivots, out / "lcp_murty_pivots.png").name
    return summary


def _plot_murty(sizes: list[int], pivots: list[int], path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.0, 3.5))
    ax.semilogy(sizes, pivots, "o", label="Lemke's method (covering vector e)")
    ax.semilogy(sizes, [2.0**n for n in sizes], "-", lw=1, label="$2^n$")
    ax.set_xlabel("problem size n")
    ax.set_ylabel("pivots")
    ax.set_title("Murty's example: exponential pivot count")
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def lcp_section(ctx: ReportContext) -> Section:
    """The shipped problems (:func:`lcp_summary`), one without a solution, Murty's 2^n."""
    data = lcp_summary(ctx.out)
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
        summary={"lcp": data},
    )
