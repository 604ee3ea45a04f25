"""``contactmech plan-push FILE [--json] [--plot FILE.png]`` through ``contactmech.cli.main``."""

from __future__ import annotations

import functools
import importlib.resources
import json
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

import contactmech.cli as cli

EXAMPLE = importlib.resources.files("contactmech") / "examples" / "push_plan.yaml"
CONTRACT = (
    *("success", "status", "message", "times", "states", "inputs", "faces", "reached"),
    *("final_error", "replayed", "solve_time", "iterations"),
)


@pytest.fixture(autouse=True)
def only_plan_push_subcommand(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("plan-push",))


#: ``run(*args) -> (status, stdout, stderr)``.
Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def run(run_cli: Run) -> Run:
    """``contactmech plan-push ARGS``: the shared ``run_cli`` of tests/conftest.py."""
    return functools.partial(run_cli, "plan-push")


def test_json_has_the_contract_fields(run: Run) -> None:
    with importlib.resources.as_file(EXAMPLE) as path:
        status, out, err = run(str(path), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    for key in CONTRACT:
        assert key in data
    assert data["status"] == "solved" and data["success"] and data["reached"]
    t = len(data["times"])
    assert len(data["states"]) == t and all(len(row) == 4 for row in data["states"])
    assert len(data["inputs"]) == t - 1 == len(data["faces"])
    assert set(data["faces"]) <= {"left", "right", "top", "bottom"}
    assert data["final_error"][0] < 0.005 and data["final_error"][1] < 0.0524
    assert data["states"][-1][:3] == pytest.approx(data["goal"], abs=1e-9)


def test_text_and_plot(run: Run, tmp_path: Path) -> None:
    png = tmp_path / "fig" / "plan.png"
    with importlib.resources.as_file(EXAMPLE) as path:
        status, out, err = run(str(path), "--plot", str(png))
    assert status == 0 and err == ""
    assert "status   solved" in out and "(reached)" in out and png.stat().st_size > 20_000


def test_goal_in_an_obstacle_prints_the_status(run: Run, tmp_path: Path) -> None:
    doc = yaml.safe_load(EXAMPLE.read_text())
    doc["goal"] = [0.2, 0.0, 0.0]  # the disc's centre
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(doc))
    status, out, err = run(str(path), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert data["status"] == "goal_in_collision" and data["success"] is False
    assert data["inputs"] == [] and data["faces"] == []


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"goal": [0.1, 0.0]}, "'goal'"),
        ({"pusher": {"mu": 0.3, "face": "front"}}, "'face'"),
        ({"pusher": {"mu": 0.3, "velocity": [0.05, 0.0]}}, "'velocity'"),
        ({"obstacles": [{"type": "circle", "center": [0, 1], "radius": -1}]}, "'radius'"),
        (
            {"slider": {"shape": {"type": "circle", "radius": 0.05}, "mass": 1, "mu_ground": 0.3}},
            "'shape'",
        ),
    ],
)
def test_bad_files_exit_2_with_one_line(
    run: Run, tmp_path: Path, change: dict, needle: str
) -> None:
    doc = {**yaml.safe_load(EXAMPLE.read_text()), **change}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(doc))
    status, out, err = run(str(path))
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err
