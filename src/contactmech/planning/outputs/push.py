"""What ``contactmech plan`` and ``plan-push`` print and draw for a push plan.

The text of a plan (:func:`format_plan`), the handler protocol of :mod:`contactmech.cli.plan`
(``solve``, ``format_result``, ``to_json``, ``write_plot``, ``write_animation``,
``ANIMATES``) for ``problem: push`` files (:func:`contactmech.planning.push.plan.plan_pushes`)
and the figure (:func:`~contactmech.viz.push_plan.plot_push_plan`). The library layer the demo
report also uses; :mod:`contactmech.cli.plan_push` re-exports it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from contactmech.errors import InputError
from contactmech.output import ensure_parent, use_agg_backend
from contactmech.planning import PushPlan
from contactmech.planning.push.plan import PushPlanProblem, plan_pushes

__all__ = [
    "ANIMATES",
    "format_plan",
    "format_result",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]


#: ``--animate`` is refused (a plan is drawn with ``--plot``).
ANIMATES = False


def format_plan(problem: PushPlanProblem, plan: PushPlan) -> str:
    """The plan as a few lines of text."""
    g = plan.goal
    wrapped = math.remainder(float(g[2]), math.tau)  # angles are planned modulo a turn
    turn = f" (the file's {g[2]:.4g} rad, wrapped)" if abs(wrapped - g[2]) > 1e-12 else ""
    lines = [
        f"{problem.source}: push plan to ({g[0]:.4g} m, {g[1]:.4g} m, "
        f"{math.degrees(wrapped):.4g} deg{turn}), faces {', '.join(problem.faces)}, "
        f"{len(problem.obstacles)} obstacle(s)",
        f"  status   {plan.status.value} ({plan.message}), {plan.method}, "
        f"{plan.iterations} expansions, {plan.solve_time:.3g} s",
    ]
    for i, seg in enumerate(plan.segments):
        prim = seg.primitive
        vn, vt = prim.face.contact_frame(prim.velocity)
        lines.append(
            f"  push {i:<3} {prim.face.name:<6} {prim.kind:<8} p_y = {prim.offset:+.4f} m  "
            f"(v_n, v_t) = ({vn:.4f}, {vt:+.4f}) m/s  for {seg.duration:.3f} s"
        )
    if plan.segments:
        pos, ang = plan.final_error
        lines.append(
            f"  replay   exact limit surface: {pos * 1e3:.3g} mm, {math.degrees(ang):.3g} deg "
            f"from the goal ({'reached' if plan.reached else 'missed'}); cost {plan.cost:.4g} m"
        )
    return "\n".join(lines)


def solve(problem: PushPlanProblem) -> PushPlan:
    """The ``contactmech plan`` handler's solver: :func:`plan_pushes`."""
    return plan_pushes(problem)


def format_result(problem: PushPlanProblem, plan: PushPlan) -> str:
    """The ``contactmech plan`` handler's text: :func:`format_plan`."""
    return format_plan(problem, plan)


def to_json(problem: PushPlanProblem, plan: PushPlan) -> dict[str, Any]:
    """The ``contactmech plan --json`` fields: ``plan-push --json``'s, with ``objective`` the
    plan's cost (m), ``poses`` its slider poses ``(T, 3)`` and no ``forces`` or ``wrenches``."""
    data = {"file": problem.source, **plan.to_dict()}
    poses = [state[:3] for state in data["states"]]
    return {**data, "objective": plan.cost, "poses": poses, "forces": None, "wrenches": None}


def write_animation(problem: PushPlanProblem, plan: PushPlan | None, path: Path) -> Path:
    """Refused: a push plan is drawn with ``--plot`` (one line on stderr, exit status 2)."""
    raise InputError("--animate", str(path), "a push plan is drawn with --plot")


def write_plot(problem: PushPlanProblem, plan: PushPlan, path: Path) -> Path:
    """Draw the plan into ``path`` (a PNG)."""
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.push_plan import plot_push_plan

    target = ensure_parent(path)
    fig = plot_push_plan(plan, problem.setup.slider, problem.obstacles, Path(problem.source).name)
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target
