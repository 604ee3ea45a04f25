"""``contactmech plan FILE`` for ``problem: balance``, a handler of :mod:`contactmech.cli.plan`.

The solver, text, JSON and figures live in :mod:`contactmech.planning.outputs.balance` (the
library layer the demo report also uses); this module re-exports them under their old names.
"""

from __future__ import annotations

from contactmech.planning.outputs.balance import (
    ANIMATES,
    format_result,
    solve,
    to_json,
    write_animation,
    write_plot,
)

__all__ = [
    "ANIMATES",
    "format_result",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]
