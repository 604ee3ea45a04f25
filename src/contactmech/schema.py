"""The parsing layer: read a YAML/JSON document and check its fields.

It sits below the models: the file readers of :mod:`contactmech.files` use it, and so do the
models that build themselves from a file's mapping (the controllers' factories of
:mod:`contactmech.control`, :func:`contactmech.lcp.siconos.read_siconos`), which therefore never
import :mod:`contactmech.files`.

Every check raises :class:`~contactmech.errors.InputError` naming the location (``where``),
the key and the value, so that the CLI can print one readable line. A file that cannot be
read or parsed (missing, not UTF-8, malformed, nested absurdly deep) is a
:class:`~contactmech.errors.FileFormatError` naming the file.

Numbers are checked with :func:`contactmech.validation.finite_float`, so every numeric key
of every file refuses NaN, ±inf and magnitudes beyond
:data:`~contactmech.validation.MAX_MAGNITUDE` (1e150: no length, mass or time is that
large, and its square still fits in float64); non-zero magnitudes below
:data:`MIN_MAGNITUDE` (1e-150) are refused for the mirror reason (their squares underflow to
0, so a box 1e-200 m thick has edges of length 0).

>>> from contactmech.schema import get_vector
>>> get_vector({"size": [0.2, 0.1]}, "size", "box", dims=(2,)).tolist()
[0.2, 0.1]
>>> try:
...     get_vector({"size": [1e308, 0.1]}, "size", "box", dims=(2,))
... except InputError as exc:
...     print(exc)
box: field 'size': is beyond the accepted magnitude 1e+150 (got 1e+308)
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from contactmech.errors import FileFormatError, InputError
from contactmech.validation import MAX_MAGNITUDE, finite_array, finite_float

__all__ = [
    "MIN_MAGNITUDE",
    "check_keys",
    "check_tiny",
    "get_array",
    "get_choice",
    "get_float",
    "get_int",
    "get_mapping",
    "get_vector",
    "naming_file",
    "read_document",
    "read_text",
]


MIN_MAGNITUDE = 1.0 / MAX_MAGNITUDE
"""Smallest accepted non-zero absolute value of a number in a file (1e-150)."""


class _DuplicateKey(Exception):
    """A key written twice in one mapping: the key and the two (1-based) lines, if known."""

    def __init__(self, key: Any, first: int | None = None, second: int | None = None) -> None:
        super().__init__(key)
        self.key, self.first, self.second = key, first, second

    def describe(self, path: Path) -> str:
        lines = f" at lines {self.first} and {self.second}" if self.first else ""
        return (
            f"{path}: duplicate key '{self.key}'{lines} (a key may appear once in a mapping; "
            "the reader would silently keep the last)"
        )


class _NumberLoader(yaml.SafeLoader):
    """YAML 1.1 reads ``1e-3`` and ``1.0e308`` as strings; read them as numbers (YAML 1.2).

    A key written twice in one mapping is refused (:class:`_DuplicateKey`, both lines), not
    resolved to the last; keys brought in by a merge (``<<: *anchor``) may be overridden.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge" or not isinstance(
                key_node, yaml.ScalarNode
            ):
                continue
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise _DuplicateKey(key, seen[key], line)
            seen[key] = line
        return super().construct_mapping(node, deep)


def _unique_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``json.loads``'s ``object_pairs_hook``: a key twice in one object is refused."""
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


_NumberLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


@contextmanager
def naming_file(path: str | Path) -> Iterator[None]:
    """Errors about a file's values raised in the block name the file: an
    :class:`~contactmech.errors.InputError` whose message does not name the file gets its
    name in front of ``where`` (checks that run after reading, e.g. the simulator's scale
    guards, know the body, not the file). Errors about command-line options (``--...``) are
    left alone. The CLI's dispatcher runs every command inside it with the command's file.

    >>> try:
    ...     with naming_file("scenes/drop.yaml"):
    ...         raise InputError("mass", -1, "must be positive", "body 'box'")
    ... except InputError as exc:
    ...     print(exc)
    drop.yaml: body 'box': field 'mass': must be positive (got -1)
    """
    name = Path(path).name
    try:
        yield
    except InputError as exc:
        if exc.field.startswith("--") or name in str(exc):
            raise
        where = f"{name}: {exc.where}" if exc.where else name
        raise InputError(exc.field, exc.value, exc.reason, where) from exc


def read_document(path: str | Path) -> dict[str, Any]:
    """Read a ``.yaml``/``.yml``/``.json`` file into a mapping (chosen by extension).

    Raises :class:`~contactmech.errors.FileFormatError` naming the file when it cannot be
    read, is not UTF-8 text, does not parse, writes a key twice in one mapping (naming the
    key and, in YAML, both lines), or is not a mapping at the top level.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".yaml", ".yml", ".json"):
        raise FileFormatError(f"{p}: unknown file type '{suffix}' (use .yaml, .yml or .json)")
    text = read_text(p)
    try:
        if suffix == ".json":
            data = json.loads(text, object_pairs_hook=_unique_pairs)
        else:
            data = yaml.load(text, Loader=_NumberLoader)
    except _DuplicateKey as exc:
        raise FileFormatError(exc.describe(p)) from None
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{p}: malformed JSON at line {exc.lineno}: {exc.msg}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise FileFormatError(f"{p}: malformed YAML{at}: {problem}") from None
    except RecursionError:
        raise FileFormatError(f"{p}: lists or mappings are nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise FileFormatError(f"{p}: unreadable value ({exc})") from None
    if not isinstance(data, dict):
        raise FileFormatError(f"{p}: the top level must be a mapping of keys to values")
    _check_tree(data, p)
    return data


def read_text(path: str | Path) -> str:
    """The contents of a UTF-8 text file; :class:`FileFormatError` naming it otherwise."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise FileFormatError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise FileFormatError(f"{p}: is a directory, not a file") from None
    except OSError as exc:
        raise FileFormatError(f"{p}: cannot read file ({exc.strerror or exc})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise FileFormatError(
            f"{p}: not a UTF-8 text file (byte 0x{raw[exc.start]:02x} at line {line})"
        ) from None


MAX_VALUES = 10_000_000
"""Most values a document may hold once its YAML aliases are expanded (an alias bomb)."""


def _check_tree(data: Any, path: Path) -> None:
    """Refuse recursive YAML aliases, alias bombs and unprintable text (lone surrogates).

    An iterative depth-first walk that visits each list or mapping once (aliases share
    them) and counts the values as if the aliases were written out.
    """
    state: dict[int, bool] = {}  # id -> finished? (False: on the current path)
    size: dict[int, int] = {}
    stack: list[tuple[Any, bool]] = [(data, False)]
    while stack:
        node, finished = stack.pop()
        if isinstance(node, str):
            _check_string(node, path)
            continue
        if not isinstance(node, (dict, list)):
            continue
        children = [*node.keys(), *node.values()] if isinstance(node, dict) else node
        key = id(node)
        if finished:
            size[key] = 1 + sum(size.get(id(c), 1) for c in children)
            state[key] = True
            if size[key] > MAX_VALUES:
                raise FileFormatError(
                    f"{path}: holds more than {MAX_VALUES:,} values once its aliases are expanded"
                )
            continue
        if key in state:
            if not state[key]:
                raise FileFormatError(f"{path}: a YAML alias refers to its own anchor's contents")
            continue
        state[key] = False
        stack.append((node, True))
        stack.extend((c, False) for c in children)


def _check_string(text: str, path: Path) -> None:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise FileFormatError(
            f"{path}: text {text[:40]!r} holds an unpaired UTF-16 surrogate escape"
        ) from None


def check_keys(
    data: Any,
    allowed: Iterable[str],
    where: str,
    required: Iterable[str] = (),
) -> Mapping[str, Any]:
    """Check that ``data`` is a mapping with only ``allowed`` keys and all ``required`` ones."""
    if not isinstance(data, Mapping):
        raise InputError("(entry)", data, "must be a mapping of keys to values", where)
    allowed_set = set(allowed)
    for key in data:
        if key not in allowed_set:
            names = ", ".join(sorted(allowed_set))
            raise InputError(str(key), data[key], f"unknown key (allowed: {names})", where)
    for key in required:
        if key not in data:
            raise InputError(key, None, "is required", where)
    return data


def get_mapping(data: Mapping[str, Any], key: str, where: str) -> Mapping[str, Any]:
    """Return ``data[key]``, which must be a mapping."""
    value = data[key]
    if not isinstance(value, Mapping):
        raise InputError(key, value, "must be a mapping", where)
    return value


def _as_float(value: Any, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(key, value, "must be a number", where)
    if isinstance(value, int) and abs(value) > MAX_MAGNITUDE:  # float(10**400) overflows
        raise InputError(key, value, f"is beyond the accepted magnitude {MAX_MAGNITUDE:g}", where)
    if not math.isfinite(value):
        raise InputError(key, value, "must be finite", where)
    x = finite_float(value, key, where)
    if 0.0 < abs(x) < MIN_MAGNITUDE:
        raise InputError(
            key,
            value,
            f"is below the accepted magnitude {MIN_MAGNITUDE:g} (write 0 for zero)",
            where,
        )
    return x


def get_array(value: Any, key: str, where: str, ndim: int) -> np.ndarray:
    """``value`` (nested lists of numbers) as a float array with ``ndim`` dimensions.

    Entries obey the same magnitude rules as :func:`get_float`.
    """
    shape = "a list of lists of numbers (rows)" if ndim == 2 else "a list of numbers"
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(key, value, f"must be {shape}", where) from None
    if arr.ndim != ndim or arr.dtype.kind not in "iuf":
        raise InputError(key, value, f"must be {shape}", where)
    if not np.isfinite(arr).all():
        raise InputError(key, value, "must be finite (no NaN or Inf)", where)
    arr = finite_array(arr, key, where)  # refuses magnitudes beyond MAX_MAGNITUDE
    check_tiny(arr, key, where)
    return arr


def check_tiny(values: Any, key: str, where: str) -> None:
    """Refuse non-zero magnitudes below :data:`MIN_MAGNITUDE` (``values``: any array shape)."""
    mags = np.abs(np.asarray(values, dtype=float))
    tiny = (mags > 0.0) & (mags < MIN_MAGNITUDE)
    if np.any(tiny):
        shown = float(np.asarray(values, dtype=float).ravel()[np.argmax(tiny.ravel())])
        raise InputError(
            key,
            shown,
            f"is below the accepted magnitude {MIN_MAGNITUDE:g} (write 0 for zero)",
            where,
        )


def get_float(
    data: Mapping[str, Any],
    key: str,
    where: str,
    default: float | None = None,
    minimum: float | None = None,
    strictly_positive: bool = False,
) -> float:
    """Return a finite float ``data[key]`` (or ``default``), optionally bounded below."""
    if key not in data or data[key] is None:
        if default is None:
            raise InputError(key, None, "is required", where)
        return default
    x = _as_float(data[key], key, where)
    if strictly_positive and not x > 0:
        raise InputError(key, data[key], "must be > 0", where)
    if minimum is not None and x < minimum:
        raise InputError(key, data[key], f"must be >= {minimum:g}", where)
    return x


def get_int(
    data: Mapping[str, Any],
    key: str,
    where: str,
    default: int,
    minimum: int | None = None,
    maximum: int | None = None,
) -> int:
    """Return an integer ``data[key]`` (or ``default``), optionally bounded."""
    if key not in data or data[key] is None:
        return default
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(key, value, "must be an integer", where)
    if minimum is not None and value < minimum:
        raise InputError(key, value, f"must be >= {minimum}", where)
    if maximum is not None and value > maximum:
        raise InputError(key, value, f"must be <= {maximum}", where)
    return value


def get_choice(
    data: Mapping[str, Any], key: str, where: str, choices: Iterable[str], default: str
) -> str:
    """Return ``data[key]`` if it is one of ``choices`` (or ``default``)."""
    options = list(choices)
    value = data.get(key, default)
    if not isinstance(value, str) or value not in options:
        raise InputError(key, value, f"must be one of {', '.join(options)}", where)
    return value


def get_vector(
    data: Mapping[str, Any],
    key: str,
    where: str,
    dims: Iterable[int] = (2, 3),
    default: Any = None,
) -> np.ndarray:
    """Return ``data[key]`` as a finite float vector whose length is one of ``dims``."""
    if key not in data or data[key] is None:
        if default is None:
            raise InputError(key, None, "is required", where)
        return np.asarray(default, dtype=float)
    value = data[key]
    allowed = tuple(dims)
    if not isinstance(value, (list, tuple)):
        raise InputError(key, value, f"must be a list of {_or(allowed)} numbers", where)
    items = [_as_float(v, key, where) for v in value]
    if len(items) not in allowed:
        raise InputError(key, value, f"must have {_or(allowed)} entries", where)
    return np.asarray(items, dtype=float)


def _or(dims: tuple[int, ...]) -> str:
    return " or ".join(str(d) for d in dims)
