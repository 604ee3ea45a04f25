"""Reader of the dense LCP files of Siconos (``numerics/src/LCP/test/data/*.dat``).

Format (whitespace separated; Siconos, INRIA, Apache-2.0)::

    n              problem size
    storage        0 = dense (the only storage read here)
    rows
    cols
    rows cols
    <rows*cols numbers: M in COLUMN-MAJOR order, each printed line a column of M>
    <n numbers: q>
    [anything after the numbers is a free-text comment]

Reading the numbers row by row would give ``M^T``, which is wrong for non-symmetric files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from contactmech.errors import FileFormatError
from contactmech.lcp.problem import LCPProblem
from contactmech.validation import MAX_MAGNITUDE

__all__ = ["read_siconos"]

_HEADER = ("n", "storage", "rows", "cols", "rows (again)", "cols (again)")


def read_siconos(path: str | Path) -> LCPProblem:
    """Read a dense Siconos LCP ``.dat`` file into an :class:`LCPProblem` named by its stem.

    Raises :class:`~contactmech.errors.FileFormatError` naming the file, the line and what is
    wrong (missing or non-UTF-8 file, bad header, non-numeric, non-finite, huge or tiny entry
    (outside the magnitudes of :mod:`contactmech.schema`), too few numbers).
    """
    from contactmech.schema import MIN_MAGNITUDE, read_text  # the shared file reader

    p = Path(path)
    text = read_text(p)
    tokens = [(no, tok) for no, line in enumerate(text.splitlines(), 1) for tok in line.split()]
    pos = 0

    def take_int(what: str) -> int:
        nonlocal pos
        if pos >= len(tokens):
            raise FileFormatError(f"{p}: file ends before the header entry '{what}'")
        no, tok = tokens[pos]
        try:
            value = int(tok)
        except ValueError:
            raise FileFormatError(
                f"{p}: line {no}: header entry '{what}' must be an integer (got {tok!r})"
            ) from None
        pos += 1
        return value

    n, storage, rows, cols, rows2, cols2 = (take_int(what) for what in _HEADER)
    if n < 1:
        raise FileFormatError(f"{p}: problem size n must be >= 1 (got {n})")
    if storage != 0:
        raise FileFormatError(f"{p}: only dense storage (0) is supported (got {storage})")
    if not rows == cols == rows2 == cols2 == n:
        raise FileFormatError(
            f"{p}: matrix dimensions {rows}x{cols} / {rows2}x{cols2} do not match n = {n}"
        )
    needed = n * n + n
    if len(tokens) - pos < needed:
        raise FileFormatError(
            f"{p}: expected {n * n} numbers for M and {n} for q after the header, "
            f"found only {len(tokens) - pos} entries"
        )
    values = np.empty(needed)
    for k in range(needed):
        no, tok = tokens[pos + k]
        what = "M" if k < n * n else "q"
        try:
            values[k] = float(tok)
        except ValueError:
            raise FileFormatError(
                f"{p}: line {no}: entry of {what} is not a number ({tok!r})"
            ) from None
        if not np.isfinite(values[k]):
            raise FileFormatError(f"{p}: line {no}: entry of {what} is not finite ({tok!r})")
        if not MIN_MAGNITUDE <= abs(values[k]) <= MAX_MAGNITUDE and values[k] != 0.0:
            raise FileFormatError(
                f"{p}: line {no}: entry of {what} is outside the accepted magnitudes "
                f"{MIN_MAGNITUDE:g} to {MAX_MAGNITUDE:g} ({tok!r})"
            )
    pos += needed
    M = values[: n * n].reshape((n, n), order="F")
    q = values[n * n :].copy()
    comment_lines: dict[int, list[str]] = {}
    for no, tok in tokens[pos:]:
        comment_lines.setdefault(no, []).append(tok)
    comment = "\n".join(" ".join(words) for words in comment_lines.values())
    return LCPProblem(p.stem, M, q, comment)
