"""Report section: a pile of a few hundred bodies at rest, solved by NSGS (notes §2.4.2;
:mod:`contactmech.dynamics.nsgs`), with the residual of every step and the steps per second
of the compiled step against the size of the island."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from contactmech.dynamics import Body, Scene, Shape, StaticGeometry, simulate
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["PILE_ROWS", "PILE_WIDTH", "hex_pile", "scale_section"]

#: The report's pile: ``PILE_ROWS`` rows of ``PILE_WIDTH`` circles (200 bodies).
PILE_ROWS, PILE_WIDTH = 10, 20
R, MASS, MU, H = 0.05, 0.1, 0.5, 0.001
#: Simulated seconds of the pile (kept short: the demo's time budget).
DURATION = 0.1


def hex_pile(rows: int, per_row: int) -> Scene:
    """``rows x per_row`` circles (r = 5 cm, 0.1 kg, mu = 0.5) hex-packed at rest in a box:
    even rows touch the left wall, odd rows the right one, each circle in a pocket."""
    width = (2 * per_row + 1) * R
    walls = (
        StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=MU),
        StaticGeometry.halfplane([0.0, 0.0], [1.0, 0.0], mu=MU),
        StaticGeometry.halfplane([width, 0.0], [-1.0, 0.0], mu=MU),
    )
    bodies = tuple(
        Body(
            f"c{row}_{k}",
            Shape.circle(R),
            MASS,
            position=[R * (1 + row % 2) + 2 * R * k, R + math.sqrt(3) * R * row],
            mu=MU,
        )
        for row in range(rows)
        for k in range(per_row)
    )
    return Scene(bodies, walls, timestep=H, duration=DURATION)


def _timed(scene: Scene, steps: int) -> tuple[float, Any]:
    t0 = time.perf_counter()
    traj = simulate(scene, duration=steps * H)
    return time.perf_counter() - t0, traj


def _rate(rows: int, per_row: int, steps: int) -> tuple[float, int, str]:
    """Steps per second of the compiled step on a pile, its first step excluded (a run of
    ``steps`` less a run of one: the first step starts without warm start), the pile's
    contacts and the method that answered its island."""
    scene = hex_pile(rows, per_row)
    once, _ = _timed(scene, 1)
    elapsed, traj = _timed(scene, steps)
    rate = (steps - 1) / max(elapsed - once, 1e-9)
    return rate, int(traj.contact_counts.max()), str(traj.lcp_methods[-1])


def scale_section(ctx: ReportContext) -> Section:
    """The settled pile (figure and GIF), its residual per step, steps/s against size."""
    from contactmech.viz.animate import animate_scene
    from contactmech.viz.residuals import plot_pile_residuals

    scene = hex_pile(PILE_ROWS, PILE_WIDTH)
    traj = simulate(scene)
    moved = float(np.abs(traj.poses[:, :, :2] - traj.poses[0, :, :2]).max())
    plot_pile_residuals(scene, traj, ctx.out / "scale_pile.png", "hex pile at rest")
    frames = animate_scene(scene, traj, ctx.out / "scale_pile.gif", fps=50.0, max_frames=10)
    sizes = ((2, 5), (5, 10), (10, 10))
    rates = [(r * w, *_rate(r, w, 40)) for r, w in sizes]
    counts = traj.lcp_summary()
    print(f"Scale: {len(scene.bodies)} circles at rest, largest displacement {moved:.2e} m")
    rows = tuple((f"{n}", f"{k}", method, f"{rate:,.0f}") for n, rate, k, method in rates)
    paragraphs = (
        f"A hex-packed pile of {len(scene.bodies)} circles (r = {R} m, {MASS} kg, μ = {MU}) "
        f"rests in a box for {DURATION} s: one island of {int(traj.contact_counts.max())} "
        "contacts, solved each step by nonsmooth Gauss–Seidel with the exact Coulomb law per "
        "contact, warm-started from the previous step's impulses. No circle moves more than "
        f"{moved:.1e} m. Every step records the natural-map residual of its answer "
        f"(largest {counts['max_residual']:.2e}, tolerance {counts['tolerance']:g}; "
        f"{counts['steps_over_tolerance']} steps over it); the methods that answered: "
        f"{', '.join(f'{k} {v} steps' for k, v in counts['methods'].items())}.",
        "Steps per second of the compiled step on piles of growing size (this run, 39 steps "
        "after the first; Lemke's method answers the small island, NSGS the large ones; the "
        "machine's load is not controlled here: see "
        "benchmarks/RESULTS.md for ratios against pymunk measured side by side).",
    )
    return Section(
        key="scale",
        title="Scale: large contact islands",
        notes="§2.4.2 Extended-Body Contact Mechanics (the Stewart–Trinkle LCP, solved per "
        "contact by NSGS for large islands)",
        paragraphs=paragraphs,
        figures=(
            Figure("scale_pile.png", "the pile and the residual of every step"),
            Figure("scale_pile.gif", f"the pile at rest ({frames} frames)"),
        ),
        tables=(Table(("circles", "contacts", "method", "steps/s"), rows, "Measured in this run"),),
        numbers={
            "bodies": len(scene.bodies),
            "largest_displacement": moved,
            "max_residual": counts["max_residual"],
            "tolerance": counts["tolerance"],
            "steps_over_tolerance": counts["steps_over_tolerance"],
            "methods": counts["methods"],
            "steps_per_second": {str(n): rate for n, rate, _, _ in rates},
        },
    )
