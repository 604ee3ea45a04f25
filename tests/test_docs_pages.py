"""The API reference lists every module: a module added without a page fails here, before the
strict ``mkdocs build`` of CI would silently leave it out (docs/api/*.md)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "contactmech"
API = ROOT / "docs" / "api"


def _modules() -> set[str]:
    found = set()
    for path in SRC.rglob("*.py"):
        parts = ("contactmech", *path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__main__":
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found.add(".".join(parts))
    return found


@pytest.mark.skipif(not API.is_dir(), reason="no docs/api in this tree (an installed copy)")
def test_every_module_has_a_place_in_the_api_reference() -> None:
    listed = set()
    for page in API.glob("*.md"):
        listed |= set(re.findall(r"^:::\s+([\w.]+)", page.read_text(encoding="utf-8"), re.M))
    missing = sorted(_modules() - listed)
    assert not missing, f"add these modules to a page of docs/api/: {missing}"
    stale = sorted(listed - _modules())
    assert not stale, f"docs/api/ names modules that no longer exist: {stale}"
