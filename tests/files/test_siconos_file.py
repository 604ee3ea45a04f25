"""The Siconos LCP file reader ``read_siconos`` (parsing only).

Files: copies in ``tests/data/lcp`` of Siconos ``numerics/src/LCP/test/data/*.dat``
(Apache-2.0, INRIA); solving them is tested in tests/lcp/test_lcp_siconos.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from contactmech import lcp
from contactmech.errors import FileFormatError

DATA = Path(__file__).resolve().parents[1] / "data" / "lcp"


def test_reader_is_column_major() -> None:
    # lcp_ortiz: the first printed line (3, -1, 0, 0) is the first COLUMN of M.
    p = lcp.read_siconos(DATA / "lcp_ortiz.dat")
    assert p.name == "lcp_ortiz" and p.n == 4
    np.testing.assert_array_equal(p.M[:, 0], [3, -1, 0, 0])
    np.testing.assert_array_equal(p.M[0], [3, 1, 0, -1])
    np.testing.assert_array_equal(p.q, [-2, 1, -1, 1])


def test_reader_keeps_trailing_comment() -> None:
    p = lcp.read_siconos(DATA / "lcp_CPS_1.dat")
    assert "Remark 4.1.14" in p.comment and p.n == 2


GOOD = "2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6\n"


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("", "ends before the header entry 'n'"),
        ("2\n0\n2\n", "ends before the header entry 'cols'"),
        ("two\n0\n2\n2\n2 2\n", "line 1: header entry 'n' must be an integer"),
        ("2\n1\n2\n2\n2 2\n1 0 0 1 1 1\n", "only dense storage"),
        ("2\n0\n3\n3\n3 3\n", "do not match n = 2"),
        ("0\n0\n0\n0\n0 0\n", "n must be >= 1"),
        ("2\n0\n2\n2\n2 2\n2 1\n1 2\n-5\n", "found only 5 entries"),
        ("2\n0\n2\n2\n2 2\n2 x\n1 2\n-5 -6\n", "line 6: entry of M is not a number ('x')"),
        ("2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 nan\n", "line 8: entry of q is not finite"),
    ],
)
def test_reader_rejects_malformed_files(tmp_path: Path, text: str, needle: str) -> None:
    path = tmp_path / "bad.dat"
    path.write_text(text)
    with pytest.raises(FileFormatError) as info:
        lcp.read_siconos(path)
    assert str(path) in str(info.value) and needle in str(info.value)


def test_reader_good_and_missing(tmp_path: Path) -> None:
    path = tmp_path / "good.dat"
    path.write_text(GOOD)
    p = lcp.read_siconos(path)
    assert p.M.tolist() == [[2, 1], [1, 2]] and p.comment == ""
    with pytest.raises(FileFormatError, match="no such file"):
        lcp.read_siconos(tmp_path / "missing.dat")
