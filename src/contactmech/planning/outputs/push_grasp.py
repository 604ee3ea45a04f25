"""What ``contactmech plan-task`` (and ``contactmech plan`` on a ``problem: push_grasp`` file)
prints and draws: the handler protocol of :mod:`contactmech.cli.plan` (``solve``,
``format_result``, ``to_json``, ``write_plot``, ``write_animation``, ``ANIMATES``) for
:func:`~contactmech.planning.push_grasp.plan.plan_push_grasp`, with the figures of
:mod:`contactmech.viz.push_grasp`."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.output import ensure_parent, use_agg_backend
from contactmech.planning.push_grasp.plan import PushGraspProblem, TaskPlan, plan_push_grasp

__all__ = [
    "ANIMATES",
    "format_result",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]

#: ``--animate`` writes a GIF of the pushes, the sweep and the closing of the jaws.
ANIMATES = True


def _pose(q: Any) -> str:
    q = np.asarray(q, dtype=float)
    if not np.all(np.isfinite(q)):
        return "-"
    return f"({q[0]:.4g} m, {q[1]:.4g} m, {math.degrees(q[2]):.4g} deg)"


def solve(problem: PushGraspProblem) -> TaskPlan:
    """The handler's solver: :func:`plan_push_grasp`."""
    return plan_push_grasp(problem)


def format_result(problem: PushGraspProblem, plan: TaskPlan) -> str:
    """The plan as a few lines of text."""
    g = problem.gripper
    lines = [
        f"{problem.source}: push-grasp task, object at {_pose(problem.pose)} "
        f"(uncertainty ±{problem.uncertainty[0]:g} m, ±{problem.uncertainty[1]:g} m, "
        f"±{math.degrees(problem.uncertainty[2]):.3g} deg), gripper opening {g.max_opening:g} m, "
        f"{len(problem.obstacles)} obstacle(s)",
        f"  status     {plan.status.value} ({plan.message}); {plan.iterations} candidates, "
        f"{plan.solve_time:.3g} s",
        f"  strategy   {plan.strategy.value}",
    ]
    lines += [f"  step {i:<5} {text}" for i, text in enumerate(plan.steps)]
    if plan.axis is not None:
        lines.append(
            f"  hand       lowered at {_pose(plan.hand_start)}, closes at {_pose(plan.hand)}"
        )
        if np.any(problem.uncertainty > 0):
            lines.append(
                f"  capture    direct grasp {plan.predicted_direct:.4g} (closed form); chosen "
                f"grasp {plan.capture_rate:.4g} on {problem.samples} seeded samples"
            )
    if plan.replay is not None:
        closure = plan.replay.closure
        verdict = "force closure" if plan.replay.force_closure else "not in force closure"
        lines.append(
            f"  replay     Stewart-Trinkle closing: object at {_pose(plan.replay.final_pose)}, "
            f"{len(plan.replay.points)} contact(s), {verdict}"
            + (f" (d* = {closure.d_star:.3g})" if closure is not None else "")
        )
    return "\n".join(lines)


def _poses(problem: PushGraspProblem, plan: TaskPlan) -> list[list[float]]:
    """The object's poses through the plan: the push replay's, then the closing's end."""
    poses = [problem.pose.tolist()]
    if plan.push is not None:
        poses = plan.push.replay_poses.tolist()
    if plan.replay is not None:
        poses.append(plan.replay.final_pose.tolist())
    return poses


def to_json(problem: PushGraspProblem, plan: TaskPlan) -> dict[str, Any]:
    """The ``--json`` fields: the uniform ones (``objective`` the hand's travel while
    pushing, m; ``poses`` the object's poses ``(T, 3)``) and the plan's own."""
    replay = plan.replay
    travel = plan.sweep + (plan.push.cost if plan.push is not None else 0.0)
    return {
        "file": problem.source,
        "status": plan.status.value,
        "success": plan.success,
        "message": plan.message,
        "objective": travel,
        "solve_time": plan.solve_time,
        "poses": _poses(problem, plan),
        "forces": None,
        "wrenches": None,
        "inputs": None,
        "strategy": plan.strategy.value,
        "steps": list(plan.steps),
        "method": plan.method.value,
        "iterations": plan.iterations,
        "residual": plan.residual,
        "tolerance": plan.tolerance,
        "hand_start": plan.hand_start,
        "hand": plan.hand,
        "opening": plan.opening,
        "sweep": plan.sweep,
        "predicted_direct": plan.predicted_direct,
        "capture_rate": plan.capture_rate,
        "grasp_pose": plan.grasp_pose,
        "push": None if plan.push is None else plan.push.to_dict(),
        "replay": None
        if replay is None
        else {
            "final_pose": replay.final_pose,
            "contacts": [{"point": p, "normal": n} for p, n in zip(replay.points, replay.normals)],
            "force_closure": replay.force_closure,
            "lcp_failures": replay.trajectory.lcp_failures,
        },
    }


def _check(plan: TaskPlan, flag: str, path: Path) -> None:
    if plan.replay is None:
        raise InputError(flag, str(path), f"no plan to draw ({plan.status.value})")


def write_plot(problem: PushGraspProblem, plan: TaskPlan, path: Path) -> Path:
    """Draw the plan (:func:`~contactmech.viz.push_grasp.plot_push_grasp`) into ``path``."""
    _check(plan, "--plot", path)
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.push_grasp import plot_push_grasp

    target = ensure_parent(path)
    fig = plot_push_grasp(problem, plan)
    fig.savefig(target, dpi=100)
    plt.close(fig)
    return target


def write_animation(problem: PushGraspProblem, plan: TaskPlan | None, path: Path) -> Path:
    """Write the GIF of the plan (:func:`~contactmech.viz.push_grasp.animate_push_grasp`)."""
    if plan is None:
        raise InputError("--animate", str(path), "needs a plan")
    _check(plan, "--animate", path)
    use_agg_backend()
    from contactmech.viz.push_grasp import animate_push_grasp

    target = ensure_parent(path)
    animate_push_grasp(problem, plan, target)
    return target
