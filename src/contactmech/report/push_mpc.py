"""Report section: model-predictive control of pushing (Hogan and Rodriguez, WAFR 2016), a tracked
figure-eight."""

from __future__ import annotations

import math
from collections import Counter
from importlib import resources
from pathlib import Path
from typing import Any

from contactmech.cli.push_mpc import summary_lines
from contactmech.control.push.task import run_push_mpc
from contactmech.files.push_mpc_file import parse_push_mpc
from contactmech.report.page import Figure, ReportContext, Section, Table
from contactmech.schema import read_document

__all__ = ["DEMO_DURATION", "DEMO_FILE", "push_mpc_run", "push_mpc_section"]

#: The section's example and its (shortened) duration: a quarter of the figure-eight's loop.
DEMO_FILE = "push_mpc_figure8.yaml"
DEMO_DURATION = 9.5


def push_mpc_run(out: Path) -> dict[str, Any]:
    """Track :data:`DEMO_FILE` for :data:`DEMO_DURATION` s (a quarter of its loop, to keep the
    demo short), draw ``push_mpc_figure8.png`` into ``out``; its numbers."""
    from contactmech.viz.push_mpc import plot_push_tracking

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    source = resources.files("contactmech") / "examples" / DEMO_FILE
    with resources.as_file(source) as path:
        data = dict(read_document(path))
    data["duration"] = DEMO_DURATION
    problem = parse_push_mpc(data, source=DEMO_FILE)
    _, result = run_push_mpc(problem)
    figure = out / "push_mpc_figure8.png"
    plot_push_tracking(result, problem.shape, f"{DEMO_FILE} (first {DEMO_DURATION:g} s)", figure)
    run = result.to_dict()
    return {
        "file": DEMO_FILE,
        "duration": DEMO_DURATION,
        "status": result.status.value,
        "tracking": run["tracking"],
        "solve_time": run["solve_time"],
        "modes": dict(Counter(result.modes)),
        "figure": figure.name,
        "summary": summary_lines(problem, result),
    }


def push_mpc_section(ctx: ReportContext) -> Section:
    """Run the shipped figure-eight for the first :data:`DEMO_DURATION` s and show it."""
    data = push_mpc_run(ctx.out)
    tr, st = data["tracking"], data["solve_time"]
    modes = ", ".join(f"{k} {v}" for k, v in sorted(data["modes"].items()))
    paragraphs = (
        "The pusher-slider (Hogan & Rodriguez, WAFR 2016): the 9 cm square of 1.053 kg, "
        "μ_ground = 0.35, pushed by a point finger with μ_p = 0.3 on its left face; state "
        "(x, y, θ, p_y), input the pusher velocity (v_n, v_t) in the slider frame. The "
        "controller's model is the ellipsoidal limit surface (notes §2.3.2) with its motion cone, "
        "linearised about the reference in each contact mode (sticking, sliding up, sliding "
        "down); the plant is the push simulator with the exact limit surface.",
        "Family-of-modes MPC: at every 0.03 s step three QPs over 35 steps, the first step "
        "fixed to one mode and sticking after, solved by OSQP with the matrices' sparsity fixed "
        "and warm starts; the first input of the cheapest is applied. "
        f"{DEMO_FILE} (radius 0.15 m at 0.05 m/s) is run here for its first {DEMO_DURATION:g} s "
        f"(a quarter of the 37.7 s loop, to keep the demo short): RMS position error "
        f"{1e3 * tr['rms_position']:.2f} mm, final {1e3 * tr['final_position_error']:.2f} mm "
        f"and {math.degrees(tr['final_angle_error']):.2f}°; median solve time per step "
        f"{1e3 * st['median']:.2f} ms (max {1e3 * st['max']:.1f} ms). Modes applied: {modes}. "
        "`contactmech push-mpc` on the shipped file runs the whole loop (RMS under 5 mm).",
    )
    return Section(
        key="push_mpc",
        title="Model-predictive control of pushing",
        notes="§2.3 Planar pushing (the pusher-slider system); course outline: model "
        "predictive control through contact",
        paragraphs=paragraphs,
        figures=(
            Figure(
                data["figure"],
                "Figure-eight reference (dashed) and the tracked slider with the pusher; "
                "position and heading errors; the mode applied at each step",
            ),
        ),
        tables=(
            Table(
                (
                    "RMS position (mm)",
                    "final position (mm)",
                    "final heading (°)",
                    "median step (ms)",
                ),
                (
                    (
                        f"{1e3 * tr['rms_position']:.3f}",
                        f"{1e3 * tr['final_position_error']:.3f}",
                        f"{math.degrees(tr['final_angle_error']):.3f}",
                        f"{1e3 * st['median']:.2f}",
                    ),
                ),
                f"{DEMO_FILE}, first {DEMO_DURATION:g} s, exact-surface plant",
            ),
        ),
        numbers={
            "tracking": tr,
            "solve_time": st,
            "modes": data["modes"],
            "duration": DEMO_DURATION,
        },
    )
