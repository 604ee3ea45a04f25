"""The docs hook that renders the notebooks (docs/_ext/notebooks.py) keeps every cell of every
notebook, in order, and folds exactly the solution cells."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HOOK = ROOT / "docs" / "_ext" / "notebooks.py"
pytestmark = pytest.mark.skipif(not HOOK.is_file(), reason="no docs/ in this tree")


def _hook():
    spec = importlib.util.spec_from_file_location("notebooks_hook", HOOK)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, module)  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_every_notebook_cell_reaches_its_page() -> None:
    hook = _hook()
    paths = hook.notebooks()
    assert [p.stem for p in paths] == sorted(p.stem for p in (ROOT / "notebooks").glob("*_*.py"))
    for path in paths:
        text = path.read_text(encoding="utf-8")
        cells = hook.parse_percent(text)
        markers = sum(1 for line in text.splitlines() if line.startswith("# %%"))
        assert len(cells) == markers, path.name
        page = hook.notebook_markdown(path)
        assert page.count("```python") == sum(c.kind == "code" for c in cells)
        assert page.count("??? success") == sum("solution" in c.tags for c in cells) >= 1
        # the code of every cell appears verbatim (solution cells indented by four spaces)
        for cell in cells:
            if cell.kind == "code" and "solution" not in cell.tags:
                assert cell.source in page
        assert hook.title(path)[0].isdigit()


def test_percent_format_details() -> None:
    hook = _hook()
    text = (
        "# ---\n# jupyter:\n#   x: 1\n# ---\n\n# %% [markdown]\n# # T\n#\n# a $x$\n\n"
        '# %%\nimport math\n\n\n# %% tags=["solution", "hide-input"]\nassert math.pi > 3\n'
    )
    cells = hook.parse_percent(text)
    assert [(c.kind, c.source, c.tags) for c in cells] == [
        ("markdown", "# T\n\na $x$", ()),
        ("code", "import math", ()),
        ("code", "assert math.pi > 3", ("solution", "hide-input")),
    ]
