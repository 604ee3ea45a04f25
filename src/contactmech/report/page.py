"""The pieces of the HTML report and how they are rendered: one self-contained page.

A report is a list of :class:`Section` objects, each built by a function
``(ReportContext) -> Section`` (see :mod:`contactmech.report`). A section has a title,
the section of the course notes it implements, a few short paragraphs, optional tables and
figures (PNG or GIF files written into the report folder, linked by relative path, so the
folder opens without network access) and the numbers it computed, which also go into
``summary.json`` under ``"report"``. All text is escaped; the page has no scripts.
"""

from __future__ import annotations

import html
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Figure", "ReportContext", "Section", "Table", "render_page"]

#: Where the notes live, as named on the page.
NOTES = "ROB498 course notes, Introduction to Robotic Manipulation, chapter 2"


@dataclass(frozen=True)
class Figure:
    """A figure file in the report folder (``file`` is its name there) with a caption."""

    file: str
    caption: str


@dataclass(frozen=True)
class Table:
    """A small table: ``header`` and ``rows`` of already formatted cells."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""


@dataclass(frozen=True)
class Section:
    """One capability on the page.

    ``key``: anchor and key under ``summary.json``'s ``"report"``; ``notes``: the section of
    the notes it implements (e.g. ``"§2.2.3 Grasp Analysis - Force Closure"``);
    ``paragraphs``: what the figures show, in plain text with the numbers of this run;
    ``numbers``: those numbers as JSON values; ``summary``: entries the section adds at the top
    level of ``summary.json`` (e.g. ``{"grasp": ...}``, the numbers of the table it printed).
    """

    key: str
    title: str
    notes: str
    paragraphs: tuple[str, ...]
    figures: tuple[Figure, ...] = ()
    tables: tuple[Table, ...] = ()
    numbers: dict[str, Any] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)


@dataclass
class ReportContext:
    """What section builders share: the output folder, a summary and the clock.

    ``summary``: the top-level ``summary.json`` entries of the sections built so far
    (:attr:`Section.summary`), filled in by :func:`contactmech.report.write_report`; a
    section computes what it shows itself rather than reading another's entries.
    """

    out: Path
    summary: dict[str, Any] = field(default_factory=dict)
    started: float = field(default_factory=time.perf_counter)


_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 72rem; margin: 1.5rem auto;
       padding: 0 1rem; color: #222; line-height: 1.45; }
h1 { margin-bottom: 0.2rem; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2rem;
       margin-top: 2.2rem; }
.notes { color: #555; font-style: italic; margin-top: -0.6rem; }
nav a { margin-right: 1rem; }
.figures { display: flex; flex-wrap: wrap; gap: 1rem; }
figure { margin: 0; flex: 1 1 30rem; max-width: 100%; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9rem; color: #444; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.9rem; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.5rem; text-align: left; }
th { background: #f3f3f3; } caption { caption-side: bottom; font-size: 0.85rem;
       color: #555; text-align: left; }
footer { margin-top: 2rem; color: #666; font-size: 0.85rem; }
"""


def _e(text: str) -> str:
    return html.escape(text, quote=True)


def _table(t: Table) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in t.header)
    body = "".join("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in row) + "</tr>" for row in t.rows)
    caption = f"<caption>{_e(t.caption)}</caption>" if t.caption else ""
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _figure(f: Figure) -> str:
    return (
        f'<figure><a href="{_e(f.file)}"><img src="{_e(f.file)}" alt="{_e(f.caption)}"></a>'
        f"<figcaption>{_e(f.caption)}</figcaption></figure>"
    )


def _section(s: Section) -> str:
    parts = [
        f'<section id="{_e(s.key)}"><h2>{_e(s.title)}</h2>',
        f'<p class="notes">Notes: {_e(s.notes)}</p>',
        *(f"<p>{_e(p)}</p>" for p in s.paragraphs),
        *(_table(t) for t in s.tables),
    ]
    if s.figures:
        parts.append('<div class="figures">' + "".join(_figure(f) for f in s.figures) + "</div>")
    parts.append("</section>")
    return "\n".join(parts)


def render_page(sections: list[Section], title: str, footer: str) -> str:
    """The whole HTML document (UTF-8, inline style, no scripts, no remote resources).

    >>> page = render_page([Section("a", "A <b>", "§1", ("x < y",))], "T", "f")
    >>> "A &lt;b&gt;" in page and "x &lt; y" in page and "<script" not in page
    True
    """
    nav = " ".join(f'<a href="#{_e(s.key)}">{_e(s.title)}</a>' for s in sections)
    body = "\n".join(_section(s) for s in sections)
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{_e(title)}</title><style>{_STYLE}</style></head>\n"
        f"<body><header><h1>{_e(title)}</h1>"
        f"<p>Every number on this page was computed by the run that wrote it. Sections follow "
        f"the {_e(NOTES)}.</p><nav>{nav}</nav></header>\n{body}\n"
        f"<footer>{_e(footer)}</footer></body></html>\n"
    )
