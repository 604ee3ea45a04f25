"""Report section: Dynamic Movement Primitives (course outline part 4; the notes' chapter 2
has no DMP section, see the errata)."""

from __future__ import annotations

import math
from importlib import resources

import numpy as np

from contactmech.control import DMP
from contactmech.control.dmp import run_dmp
from contactmech.files.dmp_file import load_dmp
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["dmp_section"]


def dmp_section(ctx: ReportContext) -> Section:
    """Imitate the shipped demonstration, roll it out to a new goal, check closed forms."""
    import matplotlib.pyplot as plt

    from contactmech.viz.dmp import plot_dmp

    with resources.as_file(resources.files("contactmech") / "examples" / "dmp_reach.yaml") as p:
        problem = load_dmp(p)
        result = run_dmp(problem)
    rollouts = {"reproduction": result.reproduction, "new start, goal, τ": result.rollout}
    fig = plot_dmp(problem.times, problem.path, rollouts, "dmp_reach.yaml")
    fig.savefig(ctx.out / "dmp_reach.png", dpi=100)
    plt.close(fig)

    # zero weights: critically damped spring y = g + (y0 − g)(1 + ω t) e^{−ω t}
    times, y, _ = DMP(1).rollout([0.0], [1.0], tau=1.0, dt=1e-3)
    w = math.sqrt(25.0 * 6.25)
    spring_error = float(np.max(np.abs(y[:, 0] - (1 - (1 + w * times) * np.exp(-w * times)))))
    # a new start and goal map the reproduction affinely; τ rescales time
    dmp = result.dmp
    y0, g = problem.path[0], problem.path[-1]
    _, y_ref, _ = dmp.rollout(y0, g, tau=1.0, dt=1e-3)
    y0n, gn = np.array([0.5, -1.0]), np.array([-1.0, -1.0])
    _, y_new, _ = dmp.rollout(y0n, gn, tau=1.0, dt=1e-3)
    scale = np.where(dmp.fallback, 1.0, (gn - y0n) / np.where(dmp.fallback, 1.0, g - y0))
    affine_error = float(np.max(np.abs(y_new - (y0n + (y_ref - y0) * scale))))
    _, y_slow, _ = dmp.rollout(y0, g, tau=2.0, dt=2e-3)
    tau_error = float(np.max(np.abs(y_slow - y_ref)))
    numbers = {
        "imitation_error": result.imitation_error,
        "fallback": [bool(f) for f in dmp.fallback],
        "zero_weight_spring_error": spring_error,
        "affine_error": affine_error,
        "time_scaling_error": tau_error,
    }
    paragraphs = (
        "A Dynamic Movement Primitive (Ijspeert et al., Neural Computation 2013) is a "
        "critically damped spring τ ż = α_z (β_z (g − y) − z) + f(x), τ ẏ = z, pulled to the "
        "goal g and shaped by a learned forcing term f(x) = Σψ_i w_i / Σψ_i · x (g − y₀) "
        "that fades with the phase x of the canonical system τ ẋ = −α_x x (α_z = 25, "
        "β_z = α_z/4, α_x = α_z/3, 30 basis functions per dimension).",
        f"examples/dmp_reach.yaml imitates a {problem.times[-1] - problem.times[0]:g} s "
        "demonstration (examples/dmp_demonstration.csv: a reach in y1 and a wave in y2) by "
        "least squares; reproducing it from its own start and goal misses it by at most "
        f"{result.imitation_error:.2g}. The wave starts and ends at the same value, where "
        "g − y₀ = 0 would erase it: that dimension is scaled by the demonstration's amplitude "
        f"instead. Rolled out from {problem.start.tolist()} to {problem.goal.tolist()} with "
        f"τ = {problem.tau:g} s, the reach stretches and the wave keeps its size.",
        "Checks of this run against closed forms: with zero weights the rollout matches "
        f"g + (y₀ − g)(1 + ωt)e^(−ωt), ω = √(α_z β_z)/τ, to {spring_error:.1e} (RK4, dt = 1 ms); "
        "a new start and goal move the reach dimension by the affine map "
        f"y₀' + (y − y₀)(g' − y₀')/(g − y₀) to {affine_error:.1e}; doubling τ (and dt) gives "
        f"the same positions at twice the times to {tau_error:.1e}. Here a larger τ is a "
        "slower movement.",
    )
    return Section(
        key="dmp",
        title="Dynamic Movement Primitives",
        notes="course outline, part 4: Task-space controls and Dynamic Motion Primitives "
        "(chapter 2 has no DMP section)",
        paragraphs=paragraphs,
        figures=(Figure("dmp_reach.png", "demonstration, reproduction and new rollout"),),
        tables=(
            Table(
                ("check", "error"),
                (
                    ("imitation (max |y − y_demo|)", f"{result.imitation_error:.2e}"),
                    ("zero weights vs critically damped closed form", f"{spring_error:.2e}"),
                    ("new start and goal vs affine map", f"{affine_error:.2e}"),
                    ("τ = 2 vs τ = 1 at twice the times", f"{tau_error:.2e}"),
                ),
                "Numbers of this run",
            ),
        ),
        numbers=numbers,
    )
