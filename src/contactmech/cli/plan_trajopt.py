"""``contactmech plan FILE`` for ``problem: trajopt``, a handler of :mod:`contactmech.cli.plan`.

The solver, text, JSON and figures live in :mod:`contactmech.planning.outputs.trajopt` (the
library layer the demo report also uses); this module re-exports them under their old names.
"""

from __future__ import annotations

from contactmech.planning.outputs.trajopt import (
    ANIMATES,
    format_result,
    format_trajopt,
    solve,
    solve_trajopt,
    to_json,
    write_animation,
    write_plot,
    write_trajopt_animation,
    write_trajopt_plot,
)

__all__ = [
    "ANIMATES",
    "format_result",
    "format_trajopt",
    "solve",
    "solve_trajopt",
    "to_json",
    "write_animation",
    "write_plot",
    "write_trajopt_animation",
    "write_trajopt_plot",
]
