"""The layers of the package (docs/api/core.md: the parsing layer sits below the models): the
models never import the file readers, and the step never imports the controllers that drive it.

Every ``import`` in a module counts, lazy ones inside functions too (read from the syntax tree),
so a dependency cannot hide in a function body.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import contactmech

PACKAGE = Path(contactmech.__file__).resolve().parent

#: (package that must not import, the packages it must not import)
FORBIDDEN = [
    ("grasp", ("contactmech.files", "contactmech.cli")),
    ("lcp", ("contactmech.files", "contactmech.cli")),
    ("control", ("contactmech.files", "contactmech.cli")),
    ("dynamics", ("contactmech.files", "contactmech.cli", "contactmech.control")),
    ("schema.py", ("contactmech.files", "contactmech.cli")),
]


def imported_modules(path: Path) -> set[str]:
    """Every module named by an import statement of ``path`` (relative ones resolved)."""
    names: set[str] = set()
    package = ".".join(("contactmech", *path.relative_to(PACKAGE).parent.parts))
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            module = ".".join(p for p in (base, node.module or "") if p)
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


def sources(name: str) -> list[Path]:
    target = PACKAGE / name
    return [target] if target.is_file() else sorted(target.rglob("*.py"))


@pytest.mark.parametrize(("name", "forbidden"), FORBIDDEN)
def test_a_lower_layer_imports_no_upper_one(name: str, forbidden: tuple[str, ...]) -> None:
    found = [
        f"{path.relative_to(PACKAGE)} imports {module}"
        for path in sources(name)
        for module in sorted(imported_modules(path))
        if any(module == f or module.startswith(f + ".") for f in forbidden)
    ]
    assert sources(name) and not found, found


def test_the_scan_sees_a_lazy_import() -> None:
    """The checker is not blind: an import inside a function body is found."""
    probe = PACKAGE / "grasp" / "dataset.py"
    assert "contactmech.grasp.object_spec" in imported_modules(probe)
