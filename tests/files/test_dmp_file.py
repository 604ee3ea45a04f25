"""DMP files (files/dmp_file.py): the schema, the shipped example, the demonstration CSV and
bad input (an InputError naming the field, or a FileFormatError naming the file)."""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import numpy as np
import pytest

from contactmech.errors import FileFormatError, InputError
from contactmech.files.dmp_file import load_dmp, read_demonstration

EXAMPLES = importlib.resources.files("contactmech") / "examples"
CSV = "t, y1, y2\n0, 0, 1\n0.5, 0.5, 1.5\n1, 1, 1\n"


def write(folder: Path, yaml_text: str, csv_text: str = CSV) -> Path:
    (folder / "demo.csv").write_text(csv_text)
    path = folder / "d.yaml"
    path.write_text(yaml_text)
    return path


def test_shipped_example() -> None:
    with importlib.resources.as_file(EXAMPLES / "dmp_reach.yaml") as path:
        p = load_dmp(path)
    assert p.n_dims == 2 and p.n_basis == 30
    assert p.tau == 3.0 and p.dt == 0.001
    assert p.start.tolist() == [0.2, 0.1] and p.goal.tolist() == [1.5, 0.1]
    assert p.times[0] == 0.0 and p.times[-1] == 2.0 and p.path.shape == (201, 2)
    assert p.path[0].tolist() == [0.0, 0.0]


def test_defaults_from_demonstration(tmp_path: Path) -> None:
    """start, goal and tau default to the demonstration's first row, last row, duration;
    the CSV is found relative to the YAML file, with its header and comments skipped."""
    sub = tmp_path / "sub"
    sub.mkdir()
    p = load_dmp(write(sub, "demonstration: demo.csv\n", "# c\n" + CSV + "\n"))
    assert p.start.tolist() == [0.0, 1.0] and p.goal.tolist() == [1.0, 1.0]
    assert p.tau == 1.0 and p.dt == 0.001 and p.n_basis == 30
    assert np.array_equal(p.times, [0.0, 0.5, 1.0])


def test_csv_without_header(tmp_path: Path) -> None:
    (tmp_path / "x.csv").write_text("0,1\n1,2\n2,3\n")
    times, path = read_demonstration(tmp_path / "x.csv")
    assert times.tolist() == [0.0, 1.0, 2.0] and path.tolist() == [[1.0], [2.0], [3.0]]


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("demonstration: demo.csv\ncolour: red\n", "colour"),
        ("start: [0, 0]\n", "demonstration"),
        ("demonstration: 3\n", "demonstration"),
        ("demonstration: demo.csv\nstart: [0, 0, 0]\n", "start"),
        ("demonstration: demo.csv\ngoal: [0, .nan]\n", "goal"),
        ("demonstration: demo.csv\ntau: 0\n", "tau"),
        ("demonstration: demo.csv\ntau: -1\n", "tau"),
        ("demonstration: demo.csv\ndt: 0\n", "dt"),
        ("demonstration: demo.csv\ndt: 1.0e-9\n", "dt"),
        ("demonstration: demo.csv\nn_basis: 1\n", "n_basis"),
        ("demonstration: demo.csv\nn_basis: 2.5\n", "n_basis"),
        ("demonstration: demo.csv\nn_basis: 100000\n", "n_basis"),
    ],
)
def test_bad_values(tmp_path: Path, text: str, field: str) -> None:
    with pytest.raises(InputError) as info:
        load_dmp(write(tmp_path, text))
    assert info.value.field == field


@pytest.mark.parametrize(
    ("csv", "field"),
    [
        ("t,y\n0,0\n1,x\n2,1\n", "line 3"),
        ("0,0\n1,1,1\n2,1\n", "line 2"),
        ("0,0\n1,nan\n2,1\n", "demonstration"),
        ("0,0\n1,1\n1,2\n", "t"),
        ("0,0\n2,1\n1,2\n", "t"),
    ],
)
def test_bad_csv(tmp_path: Path, csv: str, field: str) -> None:
    with pytest.raises(InputError) as info:
        load_dmp(write(tmp_path, "demonstration: demo.csv\n", csv))
    assert info.value.field == field


@pytest.mark.parametrize("csv", ["0,0\n1,1\n", "0\n1\n2\n", ""])
def test_unusable_csv(tmp_path: Path, csv: str) -> None:
    with pytest.raises(FileFormatError):
        load_dmp(write(tmp_path, "demonstration: demo.csv\n", csv))


def test_missing_csv(tmp_path: Path) -> None:
    path = tmp_path / "d.yaml"
    path.write_text("demonstration: nowhere.csv\n")
    with pytest.raises(FileFormatError, match=r"nowhere\.csv: no such file"):
        load_dmp(path)
