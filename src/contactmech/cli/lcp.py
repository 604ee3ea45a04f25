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
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli._common import dump_json
from contactmech.errors import InputError
from contactmech.lcp import LCPMethod, LCPProblem, LCPResult, read_siconos, solve
from contactmech.schema import check_keys, get_array, read_document

__all__ = ["format_result", "load_problem", "register", "run"]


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
