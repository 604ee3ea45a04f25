"""``contactmech plan FILE --json/--plot/--animate`` on trajopt plan files."""

from __future__ import annotations

import functools
import importlib.resources
import json
from collections.abc import Callable
from pathlib import Path

import pytest
from PIL import Image

import contactmech.cli as cli

EXAMPLES = importlib.resources.files("contactmech") / "examples"


@pytest.fixture(autouse=True)
def only_plan_subcommand(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("plan",))


#: ``run(*args) -> (status, stdout, stderr)``.
Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def run(run_cli: Run) -> Run:
    """``contactmech plan ARGS``: the shared ``run_cli`` of tests/conftest.py."""
    return functools.partial(run_cli, "plan")


def test_push_json_plot_and_animation(run: Run, tmp_path: Path) -> None:
    png, gif = tmp_path / "push.png", tmp_path / "out" / "push.gif"
    with importlib.resources.as_file(EXAMPLES / "plan_trajopt_push.yaml") as path:
        status, out, err = run(str(path), "--json", "--plot", str(png), "--animate", str(gif))
    assert status == 0 and err == ""
    data = json.loads(out)
    for key in ("problem", "status", "success", "message", "objective", "solve_time"):
        assert key in data
    for key in ("poses", "forces", "wrenches", "inputs"):
        assert isinstance(data[key], list)
    assert data["problem"] == "trajopt" and data["status"] == "solved"
    assert data["dynamics_residual"] < 1e-6 and data["complementarity"] < 1e-6
    assert data["poses"][-1][0][0] == pytest.approx(0.3, abs=1e-8)  # box at its goal
    assert png.stat().st_size > 20_000
    with Image.open(gif) as im:
        assert im.n_frames == 51  # one frame per knot


def test_point_mass_text(run: Run) -> None:
    with importlib.resources.as_file(EXAMPLES / "plan_trajopt_point_mass.yaml") as path:
        status, out, err = run(str(path))
    assert status == 0 and err == ""
    assert "status      solved" in out and "objective   16.4867" in out
    assert "re-check    dynamics" in out


def _write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    ("text", "extra", "needle"),
    [
        ("problem: trajopt\nmodel: point_mass\nmu: -1\n", (), "field 'mu'"),
        ("problem: trajopt\nmodel: push_box\nfriction: 1\n", (), "field 'friction'"),
        ("problem: trajopt\nmodel: point_mass\nknots: 4\n", ("--animate", "x.png"), ".gif"),
        (
            "problem: balance\ncontacts: [{point: [0, 0], normal: [0, 1], mu: 0.3}]\nmass: 1\n",
            ("--animate", "x.gif"),
            "does not move",
        ),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    run: Run, tmp_path: Path, text: str, extra: tuple, needle: str
) -> None:
    status, _, err = run(_write(tmp_path, text), *extra)
    assert status == 2 and err.count("\n") == 1 and needle in err


def test_unsolvable_plan_reports_its_status(run: Run, tmp_path: Path) -> None:
    """A force limit below mu m g cannot move the mass: a status, exit 0, no plot."""
    text = "problem: trajopt\nmodel: point_mass\nforce_limit: 2\nknots: 10\n"
    status, out, err = run(_write(tmp_path, text), "--json")
    assert status == 0 and json.loads(out)["success"] is False
    status, _, err = run(_write(tmp_path, text), "--plot", str(tmp_path / "x.png"))
    assert status == 2 and "no solution to draw" in err
