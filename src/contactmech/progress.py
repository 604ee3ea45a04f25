"""The project's one progress bar: a line on stderr, shown only when stderr is a terminal.

A neutral module, so that the core (the grasp batch, long runs) and the command line use the
same bar without the core importing :mod:`contactmech.cli` (the core never does);
:mod:`contactmech.cli._common` re-exports :class:`Progress` for the subcommands.
"""

from __future__ import annotations

import sys
from typing import TextIO

__all__ = ["Progress"]


def _is_terminal(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (ValueError, AttributeError):  # closed or not a real stream
        return False


class Progress:
    """A one-line progress bar on stderr, shown only when stderr is a terminal.

    ``total``: the number of steps (at least 1 is used); ``label``: the word before the bar.
    ``stream`` defaults to the current ``sys.stderr`` (read when the bar is made, so that
    redirected or captured streams are honoured). The bar is redrawn when the whole
    percentage changes, ``label [#####-----]  40%``, and ends its line on exit.

    >>> with Progress(10, "simulate") as bar:
    ...     bar.update(10)
    >>> bar.count
    10
    """

    def __init__(self, total: int, label: str, stream: TextIO | None = None) -> None:
        self.total = max(int(total), 1)
        self.label = label
        self.count = 0
        self._shown = -1
        out = sys.stderr if stream is None else stream
        self.stream: TextIO | None = out if _is_terminal(out) else None

    def update(self, n: int = 1) -> None:
        """Count ``n`` more steps done and redraw the bar if its percentage changed."""
        self.count += n
        if self.stream is None:
            return
        percent = min(100, 100 * self.count // self.total)
        if percent != self._shown:
            self._shown = percent
            filled = percent // 4
            bar = "#" * filled + "-" * (25 - filled)
            self.stream.write(f"\r{self.label} [{bar}] {percent:3d}%")
            self.stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.stream is not None:
            self.stream.write("\n")
            self.stream.flush()
