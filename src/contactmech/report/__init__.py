"""The HTML report ``contactmech demo`` writes: ``index.html`` beside its figures.

:data:`SECTIONS` lists the section builders in page order; each is a function
``(ReportContext) -> Section`` (:mod:`contactmech.report.page`) that computes what it
shows, writes its figures into ``ctx.out`` and returns its text, tables and numbers. A part
that adds a capability adds its section by writing one such function (in its own module of
this package) and appending it to :data:`SECTIONS`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from contactmech.cli._common import write_text
from contactmech.report.batch import batch_section
from contactmech.report.contacts import contact_section
from contactmech.report.control import control_section
from contactmech.report.dmp import dmp_section
from contactmech.report.dynamics import dynamics_section
from contactmech.report.grasping import grasp_section
from contactmech.report.lcps import lcp_section
from contactmech.report.page import Figure, ReportContext, Section, Table, render_page
from contactmech.report.pivot import pivot_section
from contactmech.report.planning import planning_section
from contactmech.report.push_mpc import push_mpc_section
from contactmech.report.push_planning import push_planning_section
from contactmech.report.pushing import push_section
from contactmech.report.quality import quality_section
from contactmech.report.robots import robot_section
from contactmech.report.synthesis import synthesis_section
from contactmech.report.trajopt import trajopt_point_mass_section, trajopt_push_section

__all__ = [
    "SECTIONS",
    "Figure",
    "ReportContext",
    "Section",
    "SectionBuilder",
    "Table",
    "write_report",
]

SectionBuilder = Callable[[ReportContext], Section]

#: The report's sections, in page order (the order of the notes).
SECTIONS: list[SectionBuilder] = [
    contact_section,
    grasp_section,
    push_section,
    lcp_section,
    dynamics_section,
    robot_section,
    batch_section,
    quality_section,
    synthesis_section,
    planning_section,
    pivot_section,
    trajopt_point_mass_section,
    trajopt_push_section,
    push_planning_section,
    push_mpc_section,
    dmp_section,
    control_section,
]


def write_report(
    ctx: ReportContext, sections: Sequence[SectionBuilder] | None = None
) -> tuple[Path, dict[str, Any]]:
    """Build every section, write ``ctx.out / "index.html"``; return its path and the
    sections' numbers (keyed by section key, with each section's build time in seconds)."""
    import matplotlib.pyplot as plt

    from contactmech import __version__

    built: list[Section] = []
    numbers: dict[str, Any] = {}
    for build in SECTIONS if sections is None else sections:
        start = time.perf_counter()
        section = build(ctx)
        plt.close("all")
        built.append(section)
        numbers[section.key] = {**section.numbers, "seconds": time.perf_counter() - start}
    total = time.perf_counter() - ctx.started
    footer = (
        f"contactmech {__version__}; written in {total:.1f} s. Figures are the PNG and GIF "
        "files beside this page; summary.json holds the numbers."
    )
    page = render_page(built, "contactmech demo report", footer)
    return write_text(ctx.out / "index.html", page), numbers
