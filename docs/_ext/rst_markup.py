"""Griffe extension: read contactmech's reStructuredText-flavoured docstrings as Markdown.

The docstrings are written for ``help()`` and doctest: numpy-style sections, ``literal``
spans, Sphinx roles (``:func:`x```), simple ``====`` tables, ``::`` literal blocks and bare
``>>>`` examples. mkdocstrings renders Markdown, so before griffe parses a docstring this
extension rewrites those constructs (the source files are not touched):

* a Sphinx role becomes an autorefs cross-reference to the object it names, resolved the way
  Sphinx would (the object's own scope, its module, its package, then absolute). A role whose
  target does not exist (a renamed function, a typo) is logged as a warning, so
  ``mkdocs build --strict`` fails on a stale reference; a role naming a Python builtin
  (``OSError``), an object of another package (``numpy.linalg.lstsq``) or a private object
  that has no page becomes plain code;
* ``>>>`` examples become fenced ``pycon`` blocks (after a numpy item section such as
  ``Parameters``, an ``Examples`` heading is inserted so that the section ends there);
  prose that follows an item section gets a ``Notes`` heading for the same reason;
* ``.. code-block:: lang`` and ``text::`` literal blocks become fenced blocks; simple tables
  become Markdown tables; ````x```` becomes ```x```.
"""

from __future__ import annotations

import builtins
import importlib.util
import re
from typing import Any

import griffe

logger = griffe.get_logger("contactmech.docs")

# Modules whose names start with "_" but that have their own section in the reference.
RENDERED_PRIVATE_MODULES = {
    "contactmech.grasp._programs",
    "contactmech.files._schema",
    "contactmech.cli._common",
}

ROLE = re.compile(r":(?:py:)?(func|class|mod|data|meth|attr|exc|obj|const):`([^`]+)`")
LITERAL = re.compile(r"``(.+?)``")
TABLE_BORDER = re.compile(r"^\s*=+(\s+=+)+\s*$")
ITEM_SECTIONS = {
    "parameters",
    "other parameters",
    "attributes",
    "returns",
    "yields",
    "raises",
    "warns",
    "receives",
}
ITEM_HEADER = re.compile(r"^[\w*]+(\s*,\s*[\w*]+)*\s*:|^[\w.\[\], |]+$")


def _external(target: str) -> bool:
    """True for a dotted name in another installed package (``numpy.linalg.lstsq``)."""
    head = target.split(".", 1)[0]
    if head == "contactmech" or "." not in target:
        return False
    try:
        return importlib.util.find_spec(head) is not None
    except (ImportError, ValueError):
        return False


def _is_dash(line: str) -> bool:
    return bool(line.strip()) and set(line.strip()) == {"-"}


class RstMarkup(griffe.Extension):
    """Rewrite every docstring of the package once the whole tree is loaded."""

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        self.collection = loader.modules_collection
        self._walk(pkg)

    def _walk(self, obj: griffe.Object) -> None:
        if obj.docstring is not None:
            obj.docstring.value = self.convert(obj.docstring.value, obj)
        for member in obj.members.values():
            if not member.is_alias:
                self._walk(member)  # type: ignore[arg-type]

    # -- cross-references -------------------------------------------------------------------

    def _lookup(self, path: str) -> griffe.Object | None:
        try:
            found = self.collection.get_member(path)
        except (KeyError, ValueError, griffe.AliasResolutionError, griffe.CyclicAliasError):
            return None
        if found is None:
            return None
        try:
            return found.final_target if found.is_alias else found
        except (griffe.AliasResolutionError, griffe.CyclicAliasError):
            return None

    def _resolve(self, target: str, obj: griffe.Object) -> griffe.Object | None:
        if target.startswith("."):
            package = (
                obj.module.path if obj.module.is_init_module else obj.module.path.rsplit(".", 1)[0]
            )
            return self._lookup(package + target)
        scope: griffe.Object | None = obj
        while scope is not None:
            found = self._lookup(f"{scope.path}.{target}")
            if found is not None:
                return found
            scope = scope.parent
        return self._lookup(target)

    @staticmethod
    def _has_page(path: str) -> bool:
        parts = path.split(".")
        for i, part in enumerate(parts):
            if part.startswith("_") and not part.startswith("__"):
                if ".".join(parts[: i + 1]) not in RENDERED_PRIVATE_MODULES:
                    return False
        return True

    def _role(self, match: re.Match[str], obj: griffe.Object) -> str:
        text = match.group(2).strip()
        explicit = re.fullmatch(r"(.+?)\s*<(.+)>", text)
        if explicit:
            label, target = explicit.group(1), explicit.group(2)
        else:
            target = text.lstrip("~")
            label = target.rsplit(".", 1)[-1] if text.startswith("~") else target.lstrip(".")
        found = self._resolve(target, obj)
        if found is None:
            if hasattr(builtins, target) or _external(target):
                return f"`{label}`"
            logger.warning(
                "%s: stale reference %s (no object of that name)", obj.path, match.group(0)
            )
            return f"`{label}`"
        if not self._has_page(found.path):
            return f"`{label}`"
        return f"[`{label}`][{found.path}]"

    # -- block structure --------------------------------------------------------------------

    def convert(self, text: str, obj: griffe.Object) -> str:
        lines = text.split("\n")
        out: list[str] = []
        section = ""  # current numpy section (lower case), "" outside one
        i = 0
        while i < len(lines):
            line = lines[i]
            stripped = line.strip()
            nxt = lines[i + 1] if i + 1 < len(lines) else ""
            # existing fences pass through untouched
            if stripped.startswith("```"):
                j = i + 1
                while j < len(lines) and not lines[j].strip().startswith("```"):
                    j += 1
                out.extend(lines[i : j + 1])
                i = j + 1
                continue
            # numpy section headers
            if stripped and _is_dash(nxt) and not line.startswith(" "):
                section = stripped.lower()
                out.extend([line, nxt])
                i += 2
                continue
            top_level = not line.startswith(" ")
            # doctest blocks
            if stripped.startswith(">>>"):
                indent = line[: len(line) - len(line.lstrip())]
                j = i
                block = []
                while j < len(lines) and lines[j].strip() and lines[j].startswith(indent):
                    block.append(lines[j][len(indent) :])
                    j += 1
                if top_level and section == "examples":
                    out.extend(lines[i:j])
                else:
                    if top_level and section in ITEM_SECTIONS:
                        out.extend(["Examples", "--------", ""])
                        section = "examples"
                        out.extend(lines[i:j])
                    else:
                        out.extend(
                            [indent + "```pycon", *[indent + b for b in block], indent + "```"]
                        )
                i = j
                continue
            # prose after an item section ends it
            if (
                top_level
                and stripped
                and section in ITEM_SECTIONS
                and i > 0
                and not lines[i - 1].strip()
                and not ITEM_HEADER.match(stripped)
            ):
                out.extend(["Notes", "-----", ""])
                section = "notes"
            # simple tables
            if TABLE_BORDER.match(line):
                consumed = self._table(lines, i, obj, out)
                if consumed:
                    i = consumed
                    continue
            # code-block directive
            directive = re.match(r"^(\s*)\.\. code-block::\s*(\w*)\s*$", line)
            if directive:
                i = self._literal(lines, i + 1, directive.group(1), directive.group(2), out)
                continue
            # literal block introduced by "::"
            if stripped.endswith("::") and not stripped.startswith(".."):
                indent = line[: len(line) - len(line.lstrip())]
                if stripped != "::":
                    out.append(self._inline(line[:-1], obj))
                i = self._literal(lines, i + 1, indent, "", out)
                continue
            out.append(self._inline(line, obj))
            i += 1
        return "\n".join(out)

    def _literal(self, lines: list[str], i: int, indent: str, lang: str, out: list[str]) -> int:
        """Fence the block indented deeper than ``indent`` starting at line ``i``."""
        j = i
        while j < len(lines) and not lines[j].strip():
            j += 1
        if j >= len(lines):
            return j
        inner = lines[j][: len(lines[j]) - len(lines[j].lstrip())]
        if len(inner) <= len(indent):
            return i
        block: list[str] = []
        while j < len(lines) and (not lines[j].strip() or lines[j].startswith(inner)):
            block.append(lines[j][len(inner) :])
            j += 1
        while block and not block[-1].strip():
            block.pop()
            j -= 1
        out.extend(["", indent + "```" + lang, *[indent + b for b in block], indent + "```", ""])
        return j

    def _table(self, lines: list[str], i: int, obj: griffe.Object, out: list[str]) -> int:
        """Turn the simple table whose top border is line ``i`` into Markdown; 0 if none.

        Two forms: ``border, header, border, rows, border`` and the headerless
        ``border, rows, border`` (the second border followed by a blank line or the end). A
        row whose first cell is empty continues the row above.
        """
        border = lines[i]
        spans = [(m.start(), m.end()) for m in re.finditer(r"=+", border)]
        groups: list[list[list[str]]] = [[]]
        j = i + 1
        while j < len(lines):
            line = lines[j]
            if TABLE_BORDER.match(line):
                j += 1
                nxt = lines[j] if j < len(lines) else ""
                if len(groups) == 2 or not nxt.strip():
                    break
                groups.append([])
                continue
            if not line.strip():
                return 0
            cells = []
            for k, (start, _end) in enumerate(spans):
                stop = spans[k + 1][0] if k + 1 < len(spans) else len(line)
                cells.append(line[start:stop].strip())
            rows = groups[-1]
            if rows and not cells[0]:
                rows[-1] = [f"{a} {b}".strip() for a, b in zip(rows[-1], cells)]
            else:
                rows.append(cells)
            j += 1
        else:
            return 0
        if len(groups) == 2:
            header, body = groups
        else:
            header, body = [[""] * len(spans)], groups[0]
        if not body or len(header) != 1:
            return 0
        indent = border[: len(border) - len(border.lstrip())]

        def fmt(cells: list[str]) -> str:
            text = " | ".join(self._inline(c, obj).replace("|", "\\|") for c in cells)
            return f"{indent}| {text} |"

        out.append("")
        out.append(fmt(header[0]))
        out.append(indent + "|" + "|".join(" --- " for _ in spans) + "|")
        out.extend(fmt(r) for r in body)
        out.append("")
        return j

    def _inline(self, line: str, obj: griffe.Object) -> str:
        line = ROLE.sub(lambda m: self._role(m, obj), line)
        return LITERAL.sub(lambda m: "`" + m.group(1) + "`", line)
