"""Analysed grasps drawn into files: one PNG per grasp (``contactmech grasp --plot``, the report).

:func:`write_plots` draws each :class:`~contactmech.grasp.report.GraspReport` with
:func:`~contactmech.viz.grasp.plot_grasp`, on the object and with the fingers of its file
entry (:class:`~contactmech.files.grasp_file.GraspEntry`) if given, into a folder.
"""

from __future__ import annotations

from pathlib import Path

from contactmech.files.grasp_file import GraspEntry
from contactmech.grasp.report import GraspReport
from contactmech.output import use_agg_backend

__all__ = ["write_plots"]


def _safe_name(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name)


def write_plots(
    reports: list[GraspReport], folder: Path, entries: list[GraspEntry] | None = None
) -> list[Path]:
    """One PNG per grasp in ``folder`` (created if needed); ``entries`` give the objects and
    fingers to draw."""
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.grasp import plot_grasp

    folder.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    for k, r in enumerate(reports):
        entry = entries[k] if entries is not None else None
        fig = plot_grasp(
            r.grasp,
            r,
            obj=None if entry is None else entry.object,
            fingers=() if entry is None else entry.fingers,
        )
        stem = f"grasp_{_safe_name(r.grasp.name)}"
        path = folder / f"{stem}.png"
        suffix = 2
        while path in paths:  # two names that differ only in unsafe characters
            path = folder / f"{stem}-{suffix}.png"
            suffix += 1
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
