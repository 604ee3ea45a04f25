"""Analysed grasps as a text table (``contactmech grasp``, the demo report).

:func:`format_table` prints one row per :class:`~contactmech.grasp.report.GraspReport`
(ranks of ``G`` and ``G_n``, form and force closure with their ``d*``, the exact test,
antipodality). The figure files are :func:`contactmech.viz.grasp_files.write_plots`.
"""

from __future__ import annotations

from contactmech.grasp.report import GraspReport

__all__ = ["format_table", "yes_no"]


def yes_no(flag: bool | None) -> str:
    """``-`` for an undecided answer (``None``), else ``yes`` or ``no``."""
    return "-" if flag is None else ("yes" if flag else "no")


def format_table(reports: list[GraspReport]) -> str:
    """A readable table: one row per grasp."""
    header = (
        "grasp",
        "dim",
        "N",
        "rank G",
        "rank Gn",
        "form (d*)",
        "force (d*, by)",
        "exact",
        "antipodal",
    )
    rows = [header]
    for r in reports:
        fc, fo, ex = r.form_closure, r.force_closure, r.force_closure_exact
        rows.append(
            (
                r.grasp.name,
                f"{r.grasp.dim}D",
                str(r.grasp.num_contacts),
                str(r.rank_G),
                str(r.rank_Gn),
                f"{yes_no(fc.closed)} ({fc.d_star:.4g})",
                f"{yes_no(fo.closed)} ({fo.d_star:.4g}, {fo.method})",
                f"{yes_no(ex.closed)} ({ex.method})",
                yes_no(r.antipodal),
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
