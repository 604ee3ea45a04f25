"""Report section: quasi-static planar pushing (notes §2.3)."""

from __future__ import annotations

import dataclasses
import math
import time
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.files.push_file import load_push
from contactmech.pushing.report import analyze_push
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["OTHER_PUSH_FORMATS", "SLIDING_VELOCITY", "push_section", "push_summary"]

#: Shipped ``push_*`` examples in other formats (push-plan and push-MPC files), which the
#: push section leaves to their own sections.
OTHER_PUSH_FORMATS = ("push_plan", "push_mpc")

#: Pusher velocity (slider frame, m/s) of the sliding variant of ``push_square.yaml``: steeper
#: than the motion cone, so the finger slides along the edge.
SLIDING_VELOCITY = (0.02, 0.05)


def _twist(values: Any) -> str:
    return "(" + ", ".join(f"{float(v):.4g}" for v in values) + ")"


def push_summary(out: Path) -> dict[str, Any]:
    """Run the shipped ``push_*.yaml`` examples, print a table, write ``push_<stem>.png``
    into ``out``; the demo's ``"push"`` entry, one item per file."""
    from contactmech.viz.pushing import write_push_figures

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    examples = resources.files("contactmech") / "examples"
    names = sorted(
        p.name
        for p in examples.iterdir()
        if p.name.startswith("push_") and not p.name.startswith(OTHER_PUSH_FORMATS)
    )
    summary: dict[str, Any] = {}
    print("Planar pushing (examples/push_*.yaml)")
    print(
        f"{'push file':<18} {'surface':<9} {'c (m)':>9} {'mode':<14} {'stable':<6} "
        f"{'twist (vx, vy, omega)':<32} {'s':>5}"
    )
    for name in (n for n in names if n.endswith(".yaml")):
        start = time.perf_counter()
        with resources.as_file(examples / name) as path:
            report = analyze_push(load_push(path).setup)
        data = report.to_dict()
        figures = write_push_figures(report, name, out / f"{Path(name).stem}.png")
        stable, lsd = str(data.get("stable", "-")), data["limit_surface"]
        print(
            f"{name:<18} {lsd['model']:<9} {lsd['c']:>9.6f} {data['mode']:<14} {stable:<6} "
            f"{_twist(data['twist']):<32} {time.perf_counter() - start:>5.2f}"
        )
        summary[name] = {
            "limit_surface": {k: lsd[k] for k in ("model", "f_max", "tau_max", "c")},
            "mode": data["mode"],
            "twist": [float(v) for v in data["twist"]],
            "stable": data.get("stable"),
            "final_pose": data["trajectory"][-1][1:] if data["trajectory"] else None,
            "figures": [Path(f).name for f in figures],
        }
    return summary


def push_section(ctx: ReportContext) -> Section:
    """Sticking, sliding and stable two-point pushes, the limit surface, an animation."""
    import matplotlib.pyplot as plt

    from contactmech.viz.pushing import animate_push, plot_push_report

    data = push_summary(ctx.out)
    square, line, disk = data["push_square.yaml"], data["push_line.yaml"], data["push_disk.yaml"]
    with resources.as_file(resources.files("contactmech") / "examples" / "push_square.yaml") as p:
        setup = load_push(p).setup
    variant = dataclasses.replace(setup, velocity=np.array(SLIDING_VELOCITY), duration=None)
    sliding = analyze_push(variant)
    fig = plot_push_report(sliding, f"push_square.yaml, pusher velocity {SLIDING_VELOCITY}")
    fig.savefig(ctx.out / "push_square_sliding.png", dpi=100)
    plt.close(fig)
    sticking = analyze_push(setup)
    assert sticking.trajectory is not None
    animate_push(setup.slider, sticking.trajectory, ctx.out / "push_square.gif")
    ls = square["limit_surface"]
    final = square["final_pose"]
    rows = [
        (
            name,
            d["limit_surface"]["model"],
            f"{d['limit_surface']['c']:.5f}",
            d["mode"],
            _twist(d["twist"]),
            "-" if d["stable"] is None else str(d["stable"]),
        )
        for name, d in data.items()
    ]
    rows.append(
        (
            "push_square.yaml, sliding variant",
            ls["model"],
            f"{ls['c']:.5f}",
            sliding.mode,
            _twist(sliding.twist),
            "-",
        )
    )
    paragraphs = (
        "The square block of examples/push_square.yaml pushed off-centre by a point finger "
        f"(μ = {setup.mu:g} at the finger). Its limit surface is approximated by an "
        f"ellipsoid with f_max = μ m g = {ls['f_max']:.4f} N, τ_max = {ls['tau_max']:.5f} N·m "
        f"and c = τ_max / f_max = {ls['c']:.5f} m. Pushing straight ahead the finger's "
        "velocity lies inside the motion cone, so the contact sticks (mode: "
        f"{square['mode']}); after {setup.duration:g} s the slider is at x = {final[0]:.4f} m, "
        f"y = {final[1]:.4f} m, θ = {math.degrees(final[2]):.2f}° (figure and animation).",
        f"Pushing at {SLIDING_VELOCITY} m/s, outside the motion cone, the finger slides "
        f"along the edge (mode: {sliding.mode}): the contact force is on an edge of the "
        "friction cone, so the slider's contact point moves along the matching edge of the "
        f"motion cone, with twist {_twist(sliding.twist)} (v_x, v_y in m/s, ω in rad/s) at the "
        "centre of friction.",
        f"A flat two-point pusher moving the square straight ahead is a stable push "
        f"(stable: {line['stable']}): every contact sticks for every wrench in the composite "
        "cone; the green wedge in its figure is the set of stable pusher translations. The "
        f"limit-surface figures show the exact surface (points) and the ellipsoid; for the "
        f"disk the exact surface is used (c = {disk['limit_surface']['c']:.5f} m).",
    )
    fig_names = [*square["figures"], "push_square_sliding.png", *line["figures"], *disk["figures"]]
    figures = tuple(Figure(f, f.removesuffix(".png").replace("_", " ")) for f in fig_names)
    figures += (Figure("push_square.gif", "animation of the sticking push (2 s)"),)
    return Section(
        key="pushing",
        title="Planar pushing",
        notes="§2.3.2 Single Finger Pushing (The Limit Surface and its Ellipsoidal "
        "Approximation; Equations of Motion), §2.3.3 Stable Pushing",
        paragraphs=paragraphs,
        figures=figures,
        tables=(
            Table(
                ("push", "limit surface", "c (m)", "mode", "twist (v_x, v_y, ω)", "stable"),
                tuple(rows),
                "The shipped push files and the sliding variant, analysed in this run",
            ),
        ),
        numbers={
            "sliding": {
                "velocity": list(SLIDING_VELOCITY),
                "mode": sliding.mode,
                "twist": [float(v) for v in sliding.twist],
            }
        },
        summary={"push": data},
    )
