"""``contactmech dmp FILE [--json] [--plot FILE.png]`` and its report section.

The JSON contract, the figure, and bad input: exit status 2 with one line on stderr.
"""

from __future__ import annotations

import importlib.resources
import json
import math
from pathlib import Path

import numpy as np
import pytest

import contactmech.cli as cli

EXAMPLES = importlib.resources.files("contactmech") / "examples"


@pytest.fixture
def run_cli(monkeypatch, run_cli):
    """The shared ``run_cli`` (tests/conftest.py) with only ``dmp`` registered."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("dmp",))
    return run_cli


@pytest.fixture
def example() -> Path:
    with importlib.resources.as_file(EXAMPLES / "dmp_reach.yaml") as path:
        yield path


def test_json(run_cli, example: Path, tmp_path: Path) -> None:
    status, out, err = run_cli("dmp", example, "--json", "--plot", tmp_path / "f" / "d.png")
    assert status == 0, err
    data = json.loads(out)
    for key in ("times", "positions", "velocities", "imitation_error", "stride", "fallback"):
        assert key in data
    assert data["tau"] == 3.0 and data["fallback"] == [False, True]
    assert data["imitation_error"] < 1e-3
    times, pos = np.array(data["times"]), np.array(data["positions"])
    # 3000 steps subsampled with stride 3: every row of the rollout kept up to 1001 rows
    assert data["stride"] == 3 and len(times) == 1001
    assert times[0] == 0.0 and times[-1] == pytest.approx(3.0)
    assert pos[0].tolist() == data["start"]
    assert np.allclose(pos[-1], data["goal"], atol=1e-3)  # settled at the goal
    assert (tmp_path / "f" / "d.png").stat().st_size > 10_000
    assert data["figures"] == [str(tmp_path / "f" / "d.png")]


def test_text(run_cli, example: Path) -> None:
    status, out, _ = run_cli("dmp", example)
    assert status == 0
    assert "imitation error" in out and "rollout tau = 3 s" in out


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("demonstration: demo.csv\nwobble: 1\n", "'wobble'"),
        ("demonstration: demo.csv\ntau: -2\n", "'tau'"),
        ("demonstration: demo.csv\ngoal: [1]\n", "'goal'"),
        ("demonstration: missing.csv\n", "missing.csv"),
    ],
)
def test_bad_file_one_line(run_cli, tmp_path: Path, text: str, needle: str) -> None:
    (tmp_path / "demo.csv").write_text("t,a,b\n0,0,0\n1,1,1\n2,2,0\n")
    (tmp_path / "d.yaml").write_text(text)
    status, out, err = run_cli("dmp", tmp_path / "d.yaml")
    assert status == 2 and out == ""
    assert len(err.splitlines()) == 1 and needle in err, err


def test_report_section(demo_run) -> None:
    """The section's numbers against the closed forms it names (the session's demo run,
    tests/cli/conftest.py)."""
    n = demo_run.summary["report"]["dmp"]
    assert (demo_run.folder / "dmp_reach.png").exists()
    assert n["zero_weight_spring_error"] < 1e-8
    assert n["affine_error"] < 1e-9 and n["time_scaling_error"] < 1e-12
    assert n["imitation_error"] < 1e-3
    assert not math.isnan(n["imitation_error"])
