"""Report section: grasp analysis, form and force closure, soft fingers, LP3 (notes §2.2)."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.contact import Contact
from contactmech.files.grasp_file import load_grasps
from contactmech.grasp.closure import ClosureResult, force_closure
from contactmech.grasp.model import Grasp
from contactmech.grasp.report import analyze_grasp
from contactmech.grasp.summary import format_table
from contactmech.kinematics import PlanarFinger
from contactmech.report.page import Figure, ReportContext, Section, Table
from contactmech.viz.grasp_files import write_plots

__all__ = ["grasp_section", "grasp_summary", "lp3_cases"]


def grasp_summary(out: Path) -> dict[str, Any]:
    """Analyse the shipped example grasps (``examples/grasps.yaml``), print the table of
    ``contactmech grasp``, write one PNG per grasp into ``out``; the demo's ``"grasp"`` entry
    (``grasps``: each report's JSON, ``figures``: the file names)."""
    source = resources.files("contactmech") / "examples" / "grasps.yaml"
    with resources.as_file(source) as path:
        reports = [analyze_grasp(g) for g in load_grasps(path)]
    print("Grasp analysis (examples/grasps.yaml)")
    print(format_table(reports))
    paths = write_plots(reports, out)
    return {"grasps": [r.to_dict() for r in reports], "figures": [p.name for p in paths]}


def _yes(flag: Any) -> str:
    return "-" if flag is None else ("yes" if flag else "no")


def lp3_cases() -> list[tuple[str, Grasp, list[PlanarFinger], list[list[float]]]]:
    """The pinch held by two-link fingers (controllable) and by one-joint fingers whose
    joints lie on the squeeze line (a structural internal force)."""
    a = np.array
    pinch = Grasp(
        (
            Contact(a([-1.0, 0.0]), a([1.0, 0.0]), mu=0.5),
            Contact(a([1.0, 0.0]), a([-1.0, 0.0]), mu=0.5),
        ),
        name="pinch",
    )
    two_link = [
        PlanarFinger(a([1.0, 1.0]), base=a([-2.0, -1.0])),
        PlanarFinger(a([1.0, 1.0]), base=a([2.0, -1.0])),
    ]
    one_joint = [
        PlanarFinger(a([1.0]), base=a([-2.0, 0.0])),
        PlanarFinger(a([1.0]), base=a([2.0, 0.0])),
    ]
    return [
        ("two two-link fingers", pinch, two_link, [[math.pi / 2, -math.pi / 2], [math.pi / 2] * 2]),
        ("two one-joint fingers on the squeeze line", pinch, one_joint, [[0.0], [math.pi]]),
    ]


def _lp3(ctx: ReportContext) -> tuple[list[ClosureResult], list[str]]:
    from contactmech.viz.grasp import plot_finger_grasps

    cases = lp3_cases()
    results = [
        force_closure(g, finger_jacobians=[f.torque_map(t) for f, t in zip(fingers, thetas)])
        for _, g, fingers, thetas in cases
    ]
    titled = [
        (f"{title}\nLP3 d* = {r.lp3_d_star:.3g}: {'closed' if r.closed else r.status.value}", *rest)
        for (title, *rest), r in zip(cases, results)
    ]
    fig = plot_finger_grasps(titled)  # type: ignore[arg-type]
    fig.savefig(ctx.out / "grasp_lp3_fingers.png", dpi=100)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return results, [c[0] for c in cases]


def _hull_margins() -> dict[str, float | None]:
    """Margin of the origin inside the hull of each example grasp's generators."""
    from contactmech.files.grasp_file import load_grasps
    from contactmech.viz.grasp import origin_margin, scaled_generators

    source = resources.files("contactmech") / "examples" / "grasps.yaml"
    with resources.as_file(source) as path:
        grasps = load_grasps(path)
    out: dict[str, float | None] = {}
    for g in grasps:
        m = origin_margin(scaled_generators(g))
        out[g.name] = m.margin if m.rank == m.dim else None
    return out


def grasp_section(ctx: ReportContext) -> Section:
    """The shipped example grasps (:func:`grasp_summary`) and an LP3 pair."""
    data = grasp_summary(ctx.out)
    grasps = {g["name"]: g for g in data["grasps"]}
    margins = _hull_margins()
    rows = tuple(
        (
            g["name"],
            f"{g['dimension']}-D",
            str(g["num_contacts"]),
            str(g["rank_G"]),
            f"{_yes(g['form_closure']['closed'])} (d* {g['form_closure']['d_star']:.4g})",
            f"{_yes(g['force_closure']['closed'])} (d* {g['force_closure']['d_star']:.4g}, "
            f"{g['force_closure']['method']})",
            _yes(g["force_closure_exact"]["closed"]),
            _yes(g.get("antipodal")),
            "flat hull" if margins.get(g["name"]) is None else f"{margins[g['name']]:+.3g}",
        )
        for g in grasps.values()
    )
    lp3, names = _lp3(ctx)
    threshold = math.tan(math.radians(15.0))
    above, below = grasps["disk-chord-above"], grasps["disk-chord-below"]
    mr, pinch = grasps["modern-robotics-12.7"], grasps["pinch"]
    hard, soft = grasps["sphere-hard-antipodal"], grasps["sphere-soft-antipodal"]
    fc = "force_closure"
    paragraphs = (
        "Each figure shows a grasp's contacts with their normals (into the object) and "
        "friction cones, and the wrench-cone generators at unit normal force with torques "
        "divided by the grasp's length L. The shaded shape is the hull of the generators "
        "alone: the grasp is force closure when the origin is strictly inside it, and the "
        "title says by what margin.",
        f"Form closure (§2.2.2): Modern Robotics' Example 12.7 is first-order form closure "
        f"with frictionless contacts (rank G_n = {mr['rank_Gn']}, LP1 d* = "
        f"{mr['form_closure']['d_star']:.4g} > 0). Force closure (§2.2.3): the pinch is not "
        f"form closure (rank G_n = {pinch['rank_Gn']}) but friction closes it (LP2 d* = "
        f"{pinch[fc]['d_star']:.4g}).",
        f"Near the threshold: two contacts on a unit disk at 0° and 150° need μ > tan 15° = "
        f"{threshold:.6f}. With μ = 0.269 the LP gives d* = {above[fc]['d_star']:.4g} "
        f"(closed: {_yes(above[fc]['closed'])}); with μ = 0.267, d* = "
        f"{below[fc]['d_star']:.4g} (closed: {_yes(below[fc]['closed'])}).",
        f"Soft fingers: two hard fingers at antipodal points of a sphere leave the spin about "
        f"their axis free (rank G = {hard['rank_G']} < 6, closed: {_yes(hard[fc]['closed'])}); "
        f"soft fingers with torsion 0.05 m resist it (rank G = {soft['rank_G']}, d* = "
        f"{soft[fc]['d_star']:.4g}, closed: {_yes(soft[fc]['closed'])}).",
        f"LP3 with finger Jacobians (§2.2.3 with §2.1's finger Jacobians): held by "
        f"{names[0]}, the pinch's squeeze loads the joints (LP3 d* = {lp3[0].lp3_d_star:.3g}, "
        f"closed: {_yes(lp3[0].closed)}); held by {names[1]}, the squeeze needs no joint "
        f"torque, a structural internal force (LP3 d* = {lp3[1].lp3_d_star:.3g}, closed: "
        f"{_yes(lp3[1].closed)}), so the fingers cannot control it.",
    )
    figures = tuple(Figure(f, f.removesuffix(".png").replace("_", " ")) for f in data["figures"])
    figures += (Figure("grasp_lp3_fingers.png", "LP3: the pinch held by two hands"),)
    return Section(
        key="grasp",
        title="Grasp analysis",
        notes="§2.2.1 Grasp Matrix, §2.2.2 Form Closure, §2.2.3 Force Closure, "
        "§2.2.4 Antipodal Grasps",
        paragraphs=paragraphs,
        figures=figures,
        tables=(
            Table(
                (
                    "grasp",
                    "dim",
                    "N",
                    "rank G",
                    "form closure",
                    "force closure",
                    "exact",
                    "antipodal",
                    "origin in hull (margin)",
                ),
                rows,
                "The shipped example grasps (examples/grasps.yaml), analysed in this run",
            ),
        ),
        numbers={
            "mu_threshold_disk_chord": threshold,
            "lp3": [
                {
                    "fingers": n,
                    "closed": r.closed,
                    "lp3_d_star": r.lp3_d_star,
                    "status": r.status.value,
                }
                for n, r in zip(names, lp3)
            ],
            "hull_margins": margins,
        },
        summary={"grasp": data},
    )
