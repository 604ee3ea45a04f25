"""mkdocs hook: a rendered page for every notebook in ``notebooks/`` (no execution).

The notebooks are jupytext percent-format ``.py`` files (``# %%`` starts a code cell,
``# %% [markdown]`` a Markdown cell whose lines carry a ``# `` prefix; the ``# ---`` header
is jupytext's metadata). At build time this hook turns each one into a Markdown page,
``notebooks/<name>.md``: Markdown cells as they are, code cells as fenced ``python`` blocks,
and the cells tagged ``solution`` folded into a collapsed block (hidden in the handout,
one click away on the site). ``notebooks/index.md`` lists them.

The ``Notebooks`` entry of the ``nav`` in ``mkdocs.yml`` is filled with one page per
notebook, in file order, titled by each notebook's first heading, so a new notebook joins
the site by being added to ``notebooks/``.

>>> cells = parse_percent("# %% [markdown]\\n# # Title\\n#\\n# Text\\n\\n# %%\\nx = 1\\n")
>>> [(c.kind, c.source) for c in cells]
[('markdown', '# Title\\n\\nText'), ('code', 'x = 1')]
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
#: Notebook files: two digits, an underscore, a name (``05_grasp_planning.py``).
PATTERN = "[0-9][0-9]_*.py"
#: The nav entry this hook fills.
NAV_KEY = "Notebooks"
_MARKER = re.compile(r"^# %%(?P<rest>.*)$")


@dataclass(frozen=True)
class Cell:
    """One notebook cell: ``kind`` ``markdown`` or ``code``, its text and its tags."""

    kind: str
    source: str
    tags: tuple[str, ...] = ()


def _tags(rest: str) -> tuple[str, ...]:
    found = re.search(r"tags=\[([^\]]*)\]", rest)
    if not found:
        return ()
    return tuple(t.strip().strip("\"'") for t in found.group(1).split(",") if t.strip())


def _unprefix(line: str) -> str:
    if line.startswith("# "):
        return line[2:]
    return "" if line.strip() == "#" else line


def parse_percent(text: str) -> list[Cell]:
    """The cells of a jupytext percent-format script (its ``# ---`` header dropped)."""
    lines = text.splitlines()
    if lines and lines[0].strip() == "# ---":
        end = next((i for i in range(1, len(lines)) if lines[i].strip() == "# ---"), 0)
        lines = lines[end + 1 :]
    cells: list[Cell] = []
    kind: str = "code"
    tags: tuple[str, ...] = ()
    body: list[str] = []

    def flush() -> None:
        source = "\n".join(_unprefix(x) for x in body) if kind == "markdown" else "\n".join(body)
        source = source.strip("\n")
        if source.strip():
            cells.append(Cell(kind, source, tags))

    for line in lines:
        marker = _MARKER.match(line)
        if marker:
            flush()
            rest = marker.group("rest")
            kind = "markdown" if "[markdown]" in rest else "code"
            tags, body = _tags(rest), []
        else:
            body.append(line)
    flush()
    return cells


def _indent(text: str) -> str:
    return "\n".join(("    " + line) if line else "" for line in text.splitlines())


def notebook_markdown(path: Path) -> str:
    """The Markdown page of the notebook at ``path``."""
    cells = parse_percent(path.read_text(encoding="utf-8"))
    out: list[str] = []
    for i, cell in enumerate(cells):
        if cell.kind == "markdown":
            out.append(cell.source)
        else:
            block = f"```python\n{cell.source}\n```"
            if "solution" in cell.tags:
                block = '??? success "Solutions (checked by asserts)"\n\n' + _indent(block)
            out.append(block)
        if i == 0:
            out.append(
                f"*Source: `notebooks/{path.name}` (a jupytext notebook, run by the test "
                "suite). Open it in Jupyter with `jupytext --to ipynb "
                f"notebooks/{path.name}`.*"
            )
    return "\n\n".join(out) + "\n"


def title(path: Path) -> str:
    """The notebook's first Markdown heading, without its ``#``."""
    for cell in parse_percent(path.read_text(encoding="utf-8")):
        if cell.kind == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return path.stem


def notebooks() -> list[Path]:
    """The notebook files, in order."""
    return sorted(NOTEBOOKS.glob(PATTERN))


def index_markdown() -> str:
    """``notebooks/index.md``: one line per notebook."""
    lines = [
        "# Notebooks",
        "",
        "One notebook per topic of the course, in order: chapter 2 of the notes (contacts, "
        "grasping, pushing, dynamics), then planning and control through contact. Each is a "
        "jupytext `.py` file in `notebooks/`, executed by `pytest tests/test_notebooks.py`; "
        "these pages show its text and code (outputs are made when you run it).",
        "",
    ]
    lines += [f"- [{title(p)}]({p.stem}.md)" for p in notebooks()]
    return "\n".join(lines) + "\n"


def on_config(config: Any) -> Any:
    """Fill the ``Notebooks`` nav entry with the index and one page per notebook."""
    pages = [{"Overview": "notebooks/index.md"}]
    pages += [{title(p): f"notebooks/{p.stem}.md"} for p in notebooks()]
    for entry in config["nav"] or []:
        if isinstance(entry, dict) and NAV_KEY in entry:
            entry[NAV_KEY] = pages
    return config


def on_files(files: Any, config: Any) -> Any:
    """Add the generated pages."""
    from mkdocs.structure.files import File

    files.append(File.generated(config, "notebooks/index.md", content=index_markdown()))
    for path in notebooks():
        files.append(
            File.generated(config, f"notebooks/{path.stem}.md", content=notebook_markdown(path))
        )
    return files
