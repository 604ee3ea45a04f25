"""YAML files accept exponent notation without a dot (``1e-3``), which YAML 1.1 reads as text."""

from __future__ import annotations

import pytest

from contactmech.schema import read_document


def test_exponents_without_a_dot_are_numbers(tmp_path):
    path = tmp_path / "numbers.yaml"
    path.write_text("a: 1e-3\nb: 1.0e308\nc: 2\nd: '1e-3'\ne: -2.5E+2\nname: x1e5\n")
    doc = read_document(path)
    assert doc["a"] == pytest.approx(1e-3, rel=0) and isinstance(doc["a"], float)
    assert doc["b"] == 1.0e308
    assert doc["c"] == 2 and isinstance(doc["c"], int)
    assert doc["d"] == "1e-3"  # quoted: still text
    assert doc["e"] == -250.0
    assert doc["name"] == "x1e5"
