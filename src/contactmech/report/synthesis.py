"""Report section: grasp synthesis on the shipped box and L-shape (notes §2.2.4)."""

from __future__ import annotations

import math
import time
from importlib import resources

from contactmech.files.object_file import load_object
from contactmech.grasp.robust import planned_grasp, robust_quality
from contactmech.grasp.synthesis import plan_grasps
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["SAMPLES", "synthesis_section"]

#: Parallel-jaw grasps sampled per object.
SAMPLES = 2000


def synthesis_section(ctx: ReportContext) -> Section:
    """Plan parallel-jaw grasps of the shipped box and L-shape; draw the best ones."""
    from contactmech.viz.synthesis import plot_grasp_plan

    mu = 0.3
    cases = (("object_box.yaml", None), ("object_l_shape.yaml", 0.02))
    plans, seconds = [], []
    for name, width in cases:
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            obj = load_object(path)
        start = time.perf_counter()
        plans.append(plan_grasps(obj, mu=mu, max_width=width, samples=SAMPLES, seed=0))
        seconds.append(time.perf_counter() - start)
    figures = []
    for plan in plans:
        file = f"synthesis_{plan.object.name}.png"
        plot_grasp_plan(plan, show=3).savefig(ctx.out / file, dpi=100)
        figures.append(
            Figure(file, f"the three best parallel-jaw grasps of the {plan.object.name}")
        )
    box = plans[0]
    best = box.grasps[0].quality["ferrari_canny"]
    closed_form = mu / math.sqrt(mu * mu + 2)
    rate = sum(p.sampled for p in plans) / sum(seconds)
    # robust epsilon of each best grasp: 200 perturbed copies (default sigmas), seed 0
    robust = [
        robust_quality(planned_grasp(p, p.grasps[0]), samples=200) if p.grasps else None
        for p in plans
    ]
    rows = tuple(
        (
            p.object.name,
            str(p.candidates),
            str(p.closed),
            f"{p.grasps[0].quality['ferrari_canny']:.4f}" if p.grasps else "-",
            "-" if r is None else f"{r.mean:.4f} / {r.quantile:.4f}",
            f"{p.grasps[0].width:.4f}" if p.grasps else "-",
        )
        for p, r in zip(plans, robust)
    )
    paragraphs = (
        f"plan_grasps casts {SAMPLES:,} rays per object from points uniform on the boundary, "
        f"in directions inside the finger's friction cone (μ = {mu}), takes each ray's first "
        "exit as the second jaw, keeps the pairs in force closure (force_closure_batch) and "
        "ranks them by the L1 Ferrari–Canny ε (ferrari_canny_batch), about the centroid. "
        f"Both objects: {rate:,.0f} sampled grasps per second on this machine.",
        f"On the box the best pinch crosses the centroid perpendicular to two faces; its ε = "
        f"{best:.4f} approaches the closed form μ / √(μ² + 2) = {closed_form:.4f} of the "
        "exactly centred pinch. On the L-shape the width limit of 2 cm leaves only the 1 cm "
        "walls: every jaw closes on the near wall, never across the L.",
        "Robust ε (grasp.robust.robust_quality, as Dex-Net's robust metrics): the best grasp "
        "scored on 200 perturbed copies, points moved by 2 % of the grasp's size, normals "
        "rotated by 0.05 rad and μ perturbed by 0.05 (standard deviations); the table gives "
        "their mean and lower 5 % quantile. `plan-grasp --robust` ranks by that quantile.",
    )
    return Section(
        key="synthesis",
        title="Grasp synthesis",
        notes="§2.2.4 antipodal grasps; sampling, filtering and ranking as in Dex-Net",
        paragraphs=paragraphs,
        figures=tuple(figures),
        tables=(
            Table(
                (
                    "object",
                    "candidates",
                    "in force closure",
                    "best ε",
                    "robust ε: mean / 5 % quantile",
                    "its width (m)",
                ),
                rows,
                f"{SAMPLES:,} rays per object, seed 0",
            ),
        ),
        numbers={
            "samples": SAMPLES,
            "grasps_per_second": rate,
            "box_best_epsilon": best,
            "box_closed_form_epsilon": closed_form,
            "plans": [p.to_dict() for p in plans],
            "robust": [None if r is None else r.to_dict() for r in robust],
        },
    )
