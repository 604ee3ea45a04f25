"""A closed-loop pushing run as a few lines of text (``contactmech push-mpc``, the report).

:func:`summary_lines` prints the reference, plant and MPC settings of a
:class:`~contactmech.control.push.task.PushMPCProblem`, the run's status, its tracking errors
(mm, degrees) and solve times (ms) and how often each mode was chosen.
"""

from __future__ import annotations

import math
from collections import Counter

from contactmech.control.push.loop import PushTracking
from contactmech.control.push.task import PushMPCProblem

__all__ = ["summary_lines"]


def summary_lines(problem: PushMPCProblem, run: PushTracking) -> list[str]:
    """The run as a few lines of text."""
    tr = run.tracking
    counts = Counter(run.modes)
    modes = ", ".join(f"{name} {counts[name]}" for name in sorted(counts))
    st = run.to_dict()["solve_time"]
    spec = problem.reference_spec
    return [
        f"{problem.source}: {spec['type']} reference, plant {problem.plant.model.value}, "
        f"MPC {problem.settings.method.value} (N = {problem.settings.horizon}, "
        f"h = {problem.settings.dt:g} s), face {problem.model.face.name}",
        f"  {run.status.value}: {run.message}",
        f"  tracking: RMS position {1e3 * tr.rms_position:.3f} mm, final "
        f"{1e3 * tr.final_position_error:.3f} mm and "
        f"{math.degrees(tr.final_angle_error):.3f} deg",
        f"  solve time per step: median {1e3 * st['median']:.2f} ms, max "
        f"{1e3 * st['max']:.2f} ms; modes: {modes}",
    ]
