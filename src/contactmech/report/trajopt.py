"""Report sections: contact-implicit trajectory optimisation (the point mass and
the pushed box of the two ``plan_trajopt_*.yaml`` examples).

Both need CasADi, which comes with the ``planning`` extra: without it (a plain
``pip install .``) each section says how to install it instead of failing the demo.
"""

from __future__ import annotations

import importlib.util
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.files.plan_file import load_plan
from contactmech.files.trajopt_file import TrajoptPlan
from contactmech.planning import PointMassProblem, PushBoxProblem, TrajoptResult, replay_push
from contactmech.planning.outputs.trajopt import (
    format_trajopt,
    solve_trajopt,
    write_trajopt_animation,
    write_trajopt_plot,
)
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["DEMO_FILES", "trajopt_plans", "trajopt_point_mass_section", "trajopt_push_section"]

#: The shipped trajopt plans the sections solve (problems (a) and (b)).
DEMO_FILES = ("plan_trajopt_point_mass.yaml", "plan_trajopt_push.yaml")

NOTES = "Planning Through Contact: contact-implicit trajectory optimisation (Posa et al. 2014)"


def casadi_available() -> bool:
    """Whether CasADi (the ``planning`` extra) can be imported."""
    return importlib.util.find_spec("casadi") is not None


def _needs_planning_extra(key: str, title: str, notes: str) -> Section:
    """The section shown in place of ``key`` when CasADi is not installed."""
    text = (
        "This section solves a nonlinear program with CasADi and IPOPT, which come with the "
        "planning extra: pip install 'contactmech[planning]' (or '.[planning]' from a clone), "
        "then run contactmech demo again."
    )
    return Section(key, title, notes, (text,), numbers={"skipped": "needs contactmech[planning]"})


def _check(d: dict) -> str:
    return (
        f"status {d['status']}, {d['iterations']} IPOPT iterations, {d['solve_time']:.2f} s; "
        f"re-checked: dynamics residual {d['dynamics_residual']:.1e}, complementarity "
        f"{d['complementarity']:.1e}"
    )


def trajopt_plans(out: Path, files: tuple[str, ...] = DEMO_FILES) -> dict[str, Any]:
    """Solve the shipped trajopt plans ``files``, draw and animate them into ``out``, replay
    the push; a summary per plan keyed by model (``point_mass``, ``push_box``)."""
    summary: dict[str, Any] = {}
    for name in files:
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            plan = load_plan(path)
        assert isinstance(plan, TrajoptPlan)
        result = solve_trajopt(plan)
        print(format_trajopt(plan, result))
        stem = Path(name).stem
        entry: dict[str, Any] = {"name": plan.name, **_brief(result)}
        if result.success:
            entry["figure"] = write_trajopt_plot(plan, result, out / f"{stem}.png").name
            entry["animation"] = write_trajopt_animation(plan, result, out / f"{stem}.gif").name
        if isinstance(plan.setup, PushBoxProblem) and result.success:
            _, traj = replay_push(plan.setup, result)
            entry["replay_error"] = float(np.abs(traj.poses[-1, 0] - result.poses[-1, 0]).max())
            entry["replay_final"] = traj.poses[-1, 0].tolist()
        summary[result.problem] = entry
    return summary


def _brief(result: TrajoptResult) -> dict[str, Any]:
    d = result.to_dict()
    keep = ("status", "success", "message", "objective", "solve_time", "iterations")
    out = {k: d[k] for k in keep}
    out |= {"dynamics_residual": d["dynamics_residual"], "complementarity": d["complementarity"]}
    out["final_state"] = dict(zip(result.state_names, result.states[-1].tolist(), strict=True))
    out["contact_changes"] = [result.contact_changes(c) for c in range(len(result.contact_names))]
    out["contact_intervals"] = result.schedule.sum(axis=0).tolist()
    out["inputs"] = result.inputs[:, 0].tolist()
    out["h"] = float(result.times[1] - result.times[0])
    out["moving_intervals"] = int((np.abs(result.states[1:, 2]) > 1e-6).sum())
    return out


def trajopt_point_mass_section(ctx: ReportContext) -> Section:
    """Problem (a): the point mass of notes §2.4.1 moved rest to rest, against its closed form."""
    title = "Trajectory optimisation through contact: the point mass"
    if not casadi_available():
        return _needs_planning_extra("trajopt_point_mass", title, NOTES)
    d = trajopt_plans(ctx.out, DEMO_FILES[:1])["point_mass"]
    p = PointMassProblem()
    always = (p.mu * p.mass * p.gravity) ** 2 * p.duration + 12 * p.mass**2 / p.duration**3
    paragraphs = (
        "A 1 kg point mass on the ground (μ = 0.3) is pushed by a horizontal force u from rest "
        "at x = 0 to rest at x = 1 m in T = 2 s, minimising ∫u² dt with |u| ≤ 10 N. States, "
        "force and the ground's normal and friction forces are optimised together; the "
        "stick/slide complementarity is relaxed to φλ ≤ ε with ε = 1e-2 … 1e-8 "
        f"(warm-started IPOPT solves): {_check(d)}.",
        "Closed form: while sliding, u = μ m g + m a, and the least ∫a² for a rest-to-rest "
        "move in τ is the cubic, so ∫u² = (μ m g)² τ + 12 m² Δx²/τ³, least at "
        f"τ* = √(6 Δx/(μ g)) = {p.sliding_time:.4f} s. Sliding the whole 2 s would cost "
        f"{always:.4f} N²s; the optimum sticks, slides for τ* and sticks again at "
        f"(4/3)(μ m g)² τ* = {p.optimal_cost:.4f} N²s. The optimiser found the schedule itself: "
        f"objective {d['objective']:.4f} N²s on 40 intervals (the dashed line is the closed "
        "form u(t) = μ m g + 6 m Δx (τ* − 2t)/τ*³, which reaches 0 exactly at the end of the "
        "slide).",
    )
    return Section(
        key="trajopt_point_mass",
        title=title,
        notes=NOTES + "; the point mass of §2.4.1",
        paragraphs=paragraphs,
        figures=(
            Figure(d["figure"], "Planned states, force, contact forces and contact schedule"),
            Figure(d["animation"], "The planned motion (the red bar is u, 1 cm per newton)"),
        ),
        tables=(
            Table(
                ("", "∫u² (N²s)", "sliding time (s)"),
                (
                    ("optimiser", f"{d['objective']:.6f}", _sliding(d)),
                    ("closed form", f"{p.optimal_cost:.6f}", f"{p.sliding_time:.4f}"),
                    ("sliding all 2 s", f"{always:.6f}", "2"),
                ),
                "Problem (a), solved in this run",
            ),
        ),
        numbers={
            "objective": d["objective"],
            "closed_form": p.optimal_cost,
            "solve_time": d["solve_time"],
            "dynamics_residual": d["dynamics_residual"],
            "complementarity": d["complementarity"],
        },
    )


def _sliding(d: dict) -> str:
    """The sliding window: the intervals ending in motion and the one that stops it."""
    n = d["moving_intervals"]
    return f"{(n + 1) * d['h']:.2f}" if n else "0"


def trajopt_push_section(ctx: ReportContext) -> Section:
    """Problem (b): a point finger pushes a box to 0.3 m and lets go; replayed in the
    simulator."""
    title = "Trajectory optimisation through contact: push and release"
    if not casadi_available():
        return _needs_planning_extra("trajopt_push", title, NOTES)
    d = trajopt_plans(ctx.out, DEMO_FILES[1:])["push_box"]
    final = d["final_state"]
    paragraphs = (
        "A point finger (a 1 cm circle at the box's mid-height whose horizontal velocity is "
        "the input, |u| ≤ 1 m/s) starts 0.1 m from a 0.2 m, 1 kg box (μ = 0.4 on the table) "
        "and must leave it at rest at x = 0.3 m, ending at least 2 cm away from it, with least "
        f"∫u² dt over 2 s (50 intervals). {_check(d)}.",
        f"The optimiser chose the contact schedule: the finger touches the box on "
        f"{d['contact_intervals'][0]} of 50 intervals ({d['contact_changes'][0]} changes: "
        "approach, contact, push, release), pushes at constant speed while the box slides "
        "against μ m g, then flicks it and stops; the box slides to rest on its own, at "
        f"x = {final['box x']:.6f} m.",
        "Replayed in the Stewart–Trinkle simulator (the finger a kinematic circle on its "
        "planned path, the box on a static floor, the same step), the box ends "
        f"{d['replay_error'] * 1e3:.2g} mm from the planned pose.",
    )
    return Section(
        key="trajopt_push",
        title=title,
        notes=NOTES,
        paragraphs=paragraphs,
        figures=(
            Figure(d["figure"], "Planned states, finger velocity, contact forces and schedule"),
            Figure(d["animation"], "The planned push (red bar: the finger pushing)"),
        ),
        numbers={
            "objective": d["objective"],
            "solve_time": d["solve_time"],
            "final_box_x": final["box x"],
            "replay_error": d["replay_error"],
            "contact_changes": d["contact_changes"][0],
            "dynamics_residual": d["dynamics_residual"],
            "complementarity": d["complementarity"],
        },
    )
