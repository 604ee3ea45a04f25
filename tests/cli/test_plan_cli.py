"""``contactmech plan FILE [--json] [--plot FILE.png]`` through ``contactmech.cli.main``."""

from __future__ import annotations

import functools
import importlib.resources
import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import contactmech.cli as cli

EXAMPLE = importlib.resources.files("contactmech") / "examples" / "plan_balance.yaml"


@pytest.fixture(autouse=True)
def only_plan_subcommand(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("plan",))


#: ``run(*args) -> (status, stdout, stderr)``.
Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def run(run_cli: Run) -> Run:
    """``contactmech plan ARGS``: the shared ``run_cli`` of tests/conftest.py."""
    return functools.partial(run_cli, "plan")


def test_json_has_the_contract_keys(run: Run) -> None:
    with importlib.resources.as_file(EXAMPLE) as path:
        status, out, err = run(str(path), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    for key in ("forces", "wrench", "objective", "status", "solve_time", "success"):
        assert key in data
    assert data["status"] == "solved" and data["problem"] == "balance"
    assert data["objective"] == pytest.approx(26.32842333, abs=1e-7)  # test_balance.py
    assert data["wrench"] == pytest.approx([5.11982202, 1.66357747, -0.10200474], abs=1e-7)
    assert data["solve_time"] > 0


def test_text_and_plot(run: Run, tmp_path: Path) -> None:
    png = tmp_path / "fig" / "balance.png"
    with importlib.resources.as_file(EXAMPLE) as path:
        status, out, err = run(str(path), "--plot", str(png))
    assert status == 0 and err == ""
    assert "objective  26.328423" in out and png.stat().st_size > 10_000


def _write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("problem: trajopt\n", "model"),
        (
            "problem: balance\ncontacts: [{point: [0, 0], normal: [0, 1], mu: 0.3}]\nmass: -1\n",
            "mass",
        ),
        (
            "problem: balance\ncontacts: [{point: [0, 0], normal: [0, 1], mu: 0.3}]\n"
            "mass: 1\nspeed: 2\n",
            "speed",
        ),
    ],
)
def test_bad_files_are_one_line_and_exit_2(
    run: Run, tmp_path: Path, text: str, needle: str
) -> None:
    status, out, err = run(_write(tmp_path, text))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and needle in err


def test_spatial_problem_solves_but_does_not_plot(run: Run, tmp_path: Path) -> None:
    text = (
        "problem: balance\ncontacts: [{point: [0, 0, -1], normal: [0, 0, 1], mu: 0.5}]\n"
        "external_wrench: [0, 0, -10, 0, 0, 0]\n"
    )
    status, out, _ = run(_write(tmp_path, text), "--json")
    assert status == 0 and json.loads(out)["method"] == "clarabel_socp"
    status, _, err = run(_write(tmp_path, text), "--plot", str(tmp_path / "x.png"))
    assert status == 2 and "planar" in err


PIVOTS = ("plan_pivot.yaml", "plan_pivot_finger.yaml")
UNIFORM = (
    "problem",
    "name",
    "status",
    "success",
    "message",
    "objective",
    "solve_time",
    "poses",
    "forces",
    "wrenches",
    "inputs",
)


@pytest.mark.parametrize("name", ("plan_balance.yaml", *PIVOTS))
def test_json_fields_are_uniform_across_problems(run: Run, name: str) -> None:
    with importlib.resources.as_file(EXAMPLE.parent / name) as path:
        status, out, err = run(str(path), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert list(data)[: len(UNIFORM)] == list(UNIFORM)
    assert data["status"] == "solved" and data["success"] is True
    if data["problem"] == "balance":
        assert data["poses"] is None and data["inputs"] is None
        assert data["wrenches"] == [data["wrench"]]
    else:
        assert data["problem"] == "pivot" and len(data["poses"]) == 21
        assert data["poses"][-1][2] == pytest.approx(math.pi / 4, abs=1e-15)
        assert data["corner_drift"] <= 1e-6 and len(data["wrenches"]) == 20
        width = 3 if data["variant"] == "wrench" else 2
        assert np.array(data["inputs"]).shape == (20, width)
        assert np.array(data["forces"]).shape == (20, len(data["contacts"]), 2)


@pytest.mark.parametrize("name", PIVOTS)
def test_pivot_text_plot_and_animation(run: Run, tmp_path: Path, name: str) -> None:
    png, gif = tmp_path / "out" / "pivot.png", tmp_path / "out" / "pivot.gif"
    with importlib.resources.as_file(EXAMPLE.parent / name) as path:
        status, out, err = run(str(path), "--plot", str(png), "--animate", str(gif))
    assert status == 0 and err == ""
    assert "status        solved" in out and "corner drift" in out
    assert png.stat().st_size > 10_000
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames == 21  # one per pose (20 steps of 50 ms at 20 fps)


def test_balance_refuses_to_animate_before_solving(run: Run, tmp_path: Path) -> None:
    with importlib.resources.as_file(EXAMPLE) as path:
        status, out, err = run(str(path), "--animate", str(tmp_path / "b.gif"))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "does not move" in err
    assert not (tmp_path / "b.gif").exists()


def test_infeasible_pivot_is_a_status_not_an_error(run: Run, tmp_path: Path) -> None:
    text = (
        "problem: pivot\nvariant: finger\nsize: [0.1, 0.1]\nmass: 0.5\ngoal_angle: 0.7\n"
        "mu: 0.05\nfinger: {point: [0.05, 0.03], mu: 0}\n"
    )
    status, out, err = run(_write(tmp_path, text), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert data["status"] == "infeasible" and data["success"] is False
    assert data["objective"] is None
    status, out, err = run(_write(tmp_path, text), "--plot", str(tmp_path / "p.png"))
    assert status == 2 and "infeasible" in err


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("problem: pivot\nsize: [1, 1]\nmass: 1\n", "goal_angle"),
        ("problem: pivot\nsize: [1, 1]\nmass: 1\ngoal_angle: 1\nspeed: 2\n", "speed"),
        ("problem: pivot\nsize: [1, 1]\nmass: 1\ngoal_angle: 2\n", "goal_angle"),
    ],
)
def test_bad_pivot_files_are_one_line_and_exit_2(
    run: Run, tmp_path: Path, text: str, needle: str
) -> None:
    status, out, err = run(_write(tmp_path, text))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and needle in err
