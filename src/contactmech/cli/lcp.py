"""``contactmech lcp FILE [--method M] [--tol T] [--json]``: solve one LCP from a file.

FILE is a dense Siconos ``.dat`` file (``M`` column-major, see
:func:`contactmech.lcp.read_siconos`) or a ``.yaml``/``.yml``/``.json`` document::

    name: deudeu          # optional
    M: [[2, 1], [1, 2]]   # row by row
    q: [-5, -6]

A problem the solver cannot answer (no solution, ray termination, ...) prints
``"success": false`` with its status and exits with 0: the solver ran. Bad input (missing or
malformed file, unknown method) exits with 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli._common import dump_json, use_agg_backend
from contactmech.errors import InputError
from contactmech.files._schema import check_keys, get_array, read_document
from contactmech.lcp import LCPMethod, LCPProblem, LCPResult, murty_problem, read_siconos, solve

__all__ = ["format_result", "load_problem", "register", "run", "run_demo"]

DEMO_FILES = ("lcp_stewart_trinkle.dat", "lcp_murty.dat")
"""Shipped problems solved by ``contactmech demo``."""


def register(subparsers: Any) -> None:
    methods = ", ".join(m.value for m in LCPMethod)
    parser = subparsers.add_parser(
        "lcp",
        help="solve a linear complementarity problem given in a file",
        description="Find z >= 0 with w = M z + q >= 0 and z.w = 0 for M, q read from FILE.",
    )
    parser.add_argument("file", help="Siconos .dat file, or .yaml/.yml/.json with keys M and q")
    parser.add_argument("--method", default="auto", help=f"solver: {methods} (default: auto)")
    parser.add_argument(
        "--tol", type=float, default=None, help="relative certificate tolerance (default 1e-9)"
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    problem = load_problem(args.file)
    options = {} if args.tol is None else {"tol": args.tol}
    result = solve(problem.M, problem.q, method=args.method, **options)
    if args.json:
        dump_json({"name": problem.name, "file": str(args.file), **result.as_dict()})
    else:
        print(format_result(problem, result))
    return 0


def load_problem(path: str | Path) -> LCPProblem:
    """Read an LCP from a Siconos ``.dat`` file or a YAML/JSON document (by extension)."""
    p = Path(path)
    if p.suffix.lower() == ".dat":
        return read_siconos(p)
    data = read_document(p)  # raises FileFormatError for other extensions
    where = str(p)
    check_keys(data, ("name", "M", "q", "comment"), where, required=("M", "q"))
    M = get_array(data["M"], "M", where, ndim=2)
    q = get_array(data["q"], "q", where, ndim=1)
    if M.shape[0] != M.shape[1] or M.shape[0] == 0:
        raise InputError(
            "M", data["M"], f"must be a non-empty square matrix (got {M.shape})", where
        )
    if q.shape[0] != M.shape[0]:
        raise InputError("q", data["q"], f"must have {M.shape[0]} entries to match M", where)
    name = data.get("name", p.stem)
    comment = data.get("comment", "")
    return LCPProblem(str(name), M, q, str(comment))


def format_result(problem: LCPProblem, result: LCPResult) -> str:
    """A readable summary of one solve."""

    def show(v: np.ndarray) -> str:
        return np.array2string(v, precision=6, threshold=24, edgeitems=6, max_line_width=96)

    lines = [
        f"LCP '{problem.name}' (n = {problem.n})",
        f"  status      {result.status.value} ({'success' if result.success else 'no answer'})",
        f"  method      {result.method}, {result.iterations} iterations",
        f"  residual    {result.residual:.3g} (relative {result.relative_residual:.3g}, "
        f"tolerance {result.tolerance:.3g}); projection error {result.projection_error:.3g}",
        f"  z           {show(result.z)}",
        f"  w = Mz + q  {show(result.w)}",
        f"  {result.message}",
    ]
    return "\n".join(lines)


def run_demo(out_dir: Path) -> dict[str, Any]:
    """Solve the shipped problems, plot Lemke's pivots on Murty's family; return a summary."""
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
    summary["figure"] = _plot_murty(sizes, pivots, out_dir / "lcp_murty_pivots.png").name
    return summary


def _plot_murty(sizes: list[int], pivots: list[int], path: Path) -> Path:
    use_agg_backend()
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
