"""``contactmech perceive FILE [--json] [--plot FILE.png] [--grasp [MODE]] [--strict]``.

Reads a scene file (:mod:`contactmech.files.perceive_file`), renders its depth image (or reads
the recorded one), removes the table, clusters the rest and estimates each object's pose
(:func:`contactmech.perception.pipeline.perceive`). It prints per object the pose (``position``,
``orientation`` [w, x, y, z], model to world), ``rmse``, ``fitness``, ``violation`` (the
free-space violation), ``status`` and ``success`` and, where the file gives the truth,
``errors``: ``translation`` (m), ``rotation`` (rad), ``add`` and ``adds`` (m). ``--grasp`` adds
per object the best parallel-jaw ``grasps`` of the grasp planner on the estimated object, in
the world frame, each with ``true_force_closure`` (re-checked on the true object, ``null``
without the truth); ``--grasp model-free`` samples them from the object's cluster of the
cloud and its normals instead, no model needed (:mod:`contactmech.perception.cloud_grasps`;
``--grasp`` alone is ``--grasp model``). Grasps whose fingers would go through the table
plane are dropped. ``--json`` also gives ``status`` (``solved``; ``not_found`` when a model
was not found, ``failed`` when a pose estimate failed) and ``success`` for the whole scene,
``file``, ``points`` (the cloud's size), ``table``
(the RANSAC plane) and ``clusters`` (their sizes). ``--plot`` draws the depth image, the
segmentation and the fitted models over the cloud. ``--strict``: exit status 1 unless every
pose estimate succeeded and every model was found.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from contactmech.cli._common import (
    add_strict,
    check_outputs,
    dump_json,
    ensure_parent,
    exit_status,
    use_agg_backend,
)
from contactmech.files.perceive_file import load_scene
from contactmech.perception.pipeline import GRASP_MODES, Perception, perceive

__all__ = ["register", "run", "to_json"]


def register(subparsers: Any) -> None:
    """Add the ``perceive`` subcommand."""
    p = subparsers.add_parser(
        "perceive",
        help="depth image to object poses (and grasps) of a table-top scene",
        description="Render (or read) a scene's depth image, remove the table, cluster the "
        "objects and estimate each one's pose; --grasp plans grasps on the estimates.",
    )
    p.add_argument("file", help="scene file (.yaml/.yml/.json)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="figure of the depth image and the fits")
    p.add_argument(
        "--grasp",
        nargs="?",
        const="model",
        choices=GRASP_MODES,
        help="plan grasps on each estimated object (model, the default) or from its cloud "
        "(model-free)",
    )
    add_strict(p, "a pose estimate failed or a model was not found")
    p.set_defaults(run=run)


def to_json(source: str, out: Perception) -> dict[str, Any]:
    """The ``--json`` document (module docstring)."""
    return {
        "file": source,
        "points": len(out.cloud),
        "table": None if out.table is None else out.table.to_dict(),
        "clusters": [len(c) for c in out.clusters],
        "objects": [o.to_dict() for o in out.objects],
    }


def _text(source: str, out: Perception, models: int) -> list[str]:
    lines = [
        f"{source}: {len(out.cloud)} points, {len(out.clusters)} clusters, "
        f"{len(out.objects)} of {models} models found"
    ]
    for o in out.objects:
        r = o.result
        pos = np.round(r.position, 4).tolist()
        quat = np.round(r.orientation, 4).tolist()
        lines.append(f"  {o.name}: {r.status.value} (fitness {r.fitness:.3f}, rmse {r.rmse:.2g} m)")
        lines.append(f"    position {pos}, orientation {quat}")
        if o.errors is not None:
            e = o.errors
            lines.append(
                f"    error {e['translation'] * 1000:.2f} mm, {np.degrees(e['rotation']):.2f} deg "
                f"(ADD {e['add'] * 1000:.2f} mm, ADD-S {e['adds'] * 1000:.2f} mm)"
            )
        for g in o.grasps:
            closed = {None: "unknown", True: "yes", False: "no"}[g.true_force_closure]
            lines.append(
                f"    grasp {g.rank}: {np.round(g.points, 4).tolist()}, ferrari_canny "
                f"{g.quality:.3g}, force closure on the true object: {closed}"
            )
    return lines


def run(args: argparse.Namespace) -> int:
    """Run ``contactmech perceive``."""
    check_outputs(args.plot)
    scene = load_scene(args.file)
    out = perceive(scene, grasp=args.grasp or False)
    ok = len(out.objects) == len(scene.objects) and all(o.result.success for o in out.objects)
    missing = len(out.objects) < len(scene.objects)
    status = "solved" if ok else "not_found" if missing else "failed"
    doc = {"status": status, "success": ok, **to_json(args.file, out)}
    if args.plot:
        use_agg_backend()
        import matplotlib.pyplot as plt

        from contactmech.viz.perception import plot_perception

        path = ensure_parent(args.plot)
        fig = plot_perception(scene, out)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        doc["figures"] = [str(path)]
    if args.json:
        dump_json(doc)
    else:
        print("\n".join(_text(args.file, out, len(scene.objects))))
    return exit_status(args, ok)
