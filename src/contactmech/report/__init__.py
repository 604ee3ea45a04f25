"""The demo report: ``index.html``, ``summary.json`` and the figures ``contactmech demo``
writes, one section per capability, in the order of the notes.

**Adding a section.** Write one module in this package with one builder
``def my_section(ctx: ReportContext) -> Section`` that computes what it shows through the
public API (read a shipped example with its ``files/`` reader, solve, draw with ``viz/``),
writes its figures into ``ctx.out`` and returns a :class:`Section` (title, the notes section it
implements, paragraphs with this run's numbers, tables, figures, ``numbers``; ``summary`` only
for an entry at the top level of ``summary.json``); then add one row, the builder, to
:data:`SECTIONS` where it belongs in the notes' order, and list the module on
``docs/api/report.md``. Nothing else: :func:`write_report` times each section and files its
numbers under ``summary.json``'s ``"report"``; ``tests/cli/test_demo.py`` checks the page. A
section needing something the library lacks (a controller, a sampler, an analysis) adds it to
the library, with its own tests, rather than defining it here.

>>> from contactmech.report.page import Section
>>> def hello(ctx: ReportContext) -> Section:
...     return Section("hello", "Hello", "§2.1", ("one paragraph",), numbers={"n": 1})
>>> import tempfile
>>> with tempfile.TemporaryDirectory() as folder:
...     page, numbers = write_report(ReportContext(Path(folder)), [hello])
...     (page.name, numbers["hello"]["n"])
('index.html', 1)
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from contactmech.output import jsonable, write_text
from contactmech.report.batch import batch_section
from contactmech.report.contacts import contact_section
from contactmech.report.control import control_section
from contactmech.report.dmp import dmp_section
from contactmech.report.dynamics import dynamics_section
from contactmech.report.estimation import estimation_section
from contactmech.report.grasping import grasp_section
from contactmech.report.lcps import lcp_section
from contactmech.report.learning import learning_section
from contactmech.report.page import Figure, ReportContext, Section, Table, render_page
from contactmech.report.perception import perception_section
from contactmech.report.pivot import pivot_section
from contactmech.report.planning import planning_section
from contactmech.report.push_mpc import push_mpc_section
from contactmech.report.push_planning import push_planning_section
from contactmech.report.pushing import push_section
from contactmech.report.quality import quality_section
from contactmech.report.robots import robot_section
from contactmech.report.scale import scale_section
from contactmech.report.spatial import spatial_section
from contactmech.report.synthesis import synthesis_section
from contactmech.report.task_planning import task_planning_section
from contactmech.report.trajopt import trajopt_point_mass_section, trajopt_push_section

__all__ = [
    "SECTIONS",
    "Figure",
    "ReportContext",
    "Section",
    "SectionBuilder",
    "Table",
    "write_demo",
    "write_report",
]

SectionBuilder = Callable[[ReportContext], Section]

#: The report's sections, in page order (the order of the notes): the one registry.
SECTIONS: tuple[SectionBuilder, ...] = (
    contact_section,
    grasp_section,
    push_section,
    lcp_section,
    dynamics_section,
    scale_section,
    spatial_section,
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
    estimation_section,
    perception_section,
    learning_section,
    task_planning_section,
)


def write_report(
    ctx: ReportContext, sections: Sequence[SectionBuilder] | None = None
) -> tuple[Path, dict[str, Any]]:
    """Build every section (default :data:`SECTIONS`), write ``ctx.out / "index.html"``;
    return its path and the sections' numbers (keyed by section key, with each section's
    build time in seconds). Each section's :attr:`Section.summary` goes into
    ``ctx.summary``."""
    import matplotlib.pyplot as plt

    from contactmech import __version__

    built: list[Section] = []
    numbers: dict[str, Any] = {}
    for build in SECTIONS if sections is None else sections:
        start = time.perf_counter()
        section = build(ctx)
        plt.close("all")
        built.append(section)
        ctx.summary.update(section.summary)
        numbers[section.key] = {**section.numbers, "seconds": time.perf_counter() - start}
    total = time.perf_counter() - ctx.started
    footer = (
        f"contactmech {__version__}; written in {total:.1f} s. Figures are the PNG and GIF "
        "files beside this page; summary.json holds the numbers."
    )
    page = render_page(built, "contactmech demo report", footer)
    return write_text(ctx.out / "index.html", page), numbers


def write_demo(out: Path, started: float | None = None) -> tuple[Path, dict[str, Any]]:
    """The whole demo into the folder ``out``: every section of :data:`SECTIONS` (each prints
    its table on stdout), ``index.html`` and ``summary.json`` (the sections' top-level entries,
    ``grasp``, ``push``, ``simulate``, ``lcp``, ``plan``, ``plan_push``, and every number of
    the page under ``"report"``); the page's path and that summary. ``started`` is the
    clock (:func:`time.perf_counter`) the page's footer counts from."""
    ctx = ReportContext(out) if started is None else ReportContext(out, started=started)
    page, numbers = write_report(ctx)
    summary = {**ctx.summary, "report": numbers}
    write_text(out / "summary.json", json.dumps(jsonable(summary), indent=2) + "\n")
    return page, summary
