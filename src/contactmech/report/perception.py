"""Report section: from a depth image to object poses and certified grasps (the course's
perception block: cameras, segmentation, localisation)."""

from __future__ import annotations

import dataclasses
from importlib import resources

import numpy as np

from contactmech.files.perceive_file import load_scene
from contactmech.perception import Camera
from contactmech.perception.pipeline import perceive
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["perception_section"]


def perception_section(ctx: ReportContext) -> Section:
    """The shipped table scene at half resolution: poses, errors and grasps."""
    import matplotlib.pyplot as plt

    from contactmech.viz.perception import plot_perception

    path = resources.files("contactmech") / "examples" / "perceive_table.yaml"
    with resources.as_file(path) as p:
        scene = load_scene(p)
    c = scene.camera
    half = Camera(c.fx / 2, c.fy / 2, (c.width / 2 - 1) / 2, (c.height / 2 - 1) / 2,
                  c.width // 2, c.height // 2, pose=c.pose)  # fmt: skip
    scene = dataclasses.replace(scene, camera=half)
    out = perceive(scene, grasp=True)
    fig = plot_perception(scene, out)
    fig.savefig(ctx.out / "perception_scene.png", dpi=100)
    plt.close(fig)
    rows = []
    numbers: dict[str, float | int | bool] = {"points": len(out.cloud), "found": len(out.objects)}
    for o in out.objects:
        e = o.errors or {}
        closed = bool(o.grasps and o.grasps[0].true_force_closure)
        rows.append((
            o.name, o.result.status.value, f"{o.result.fitness:.3f}",
            f"{e.get('translation', np.nan) * 1000:.2f} mm",
            f"{np.degrees(e.get('rotation', np.nan)):.2f}°",
            f"{e.get('adds', np.nan) * 1000:.2f} mm", "yes" if closed else "no",
        ))  # fmt: skip
        numbers[f"{o.name}_adds_mm"] = float(e.get("adds", np.nan) * 1000)
        numbers[f"{o.name}_grasp_closed"] = closed
    table = Table(
        ("object", "status", "fitness", "translation error", "rotation error", "ADD-S",
         "best grasp closed on the true object"),
        tuple(rows),
        "rotation errors of the symmetric can and box are those of an equivalent pose: "
        "ADD-S judges them",
    )  # fmt: skip
    return Section(
        "perception",
        "Perception: from a depth image to certified grasps",
        "course outline, perception: cameras and depth sensors, object detection, "
        "segmentation and localisation",
        (
            f"A simulated depth camera (pinhole, {half.width} × {half.height}, σ(z) = "
            f"0.0015 z² noise) sees the shipped L-shape, can and box on a table: "
            f"{len(out.cloud)} points. RANSAC removes the table, Euclidean clustering splits "
            f"the rest into {len(out.clusters)} clusters, and each is fitted by a global "
            "search over rotations refined by point-to-plane ICP, ranked by render-and-compare "
            "(where the sensor saw through a candidate pose, it is wrong).",
            "Grasps are planned on each estimated object by the grasp planner, carried into "
            "the world by the estimate, and re-checked for force closure on the true object.",
        ),
        figures=(Figure("perception_scene.png", "depth image, segmentation, fitted models"),),
        tables=(table,),
        numbers=numbers,
    )
