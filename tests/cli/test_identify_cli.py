"""``contactmech identify FILE [--json] [--plot FILE.png]``: the shipped examples recover
the truth they were made with (our own models: pusher μ = 0.3, the square's
τ_max/(μ f_n a) = 0.3826, the arm's base parameters, a vertical door hinge at (1, 2)), and
bad files exit 2 with one line naming the field."""

from __future__ import annotations

import importlib.resources
import json
from pathlib import Path

import numpy as np
import pytest

import contactmech.cli as cli

EXAMPLES = importlib.resources.files("contactmech") / "examples"


@pytest.fixture
def run_cli(monkeypatch, run_cli):
    """The shared ``run_cli`` (tests/conftest.py) with only ``identify`` registered."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("identify",))
    return run_cli


def _example(name: str) -> Path:
    with importlib.resources.as_file(EXAMPLES / name) as path:
        return Path(path)


def test_friction_example(run_cli) -> None:
    status, out, _ = run_cli("identify", _example("identify_friction.yaml"), "--json")
    data = json.loads(out)
    assert status == 0 and data["success"] and data["problem"] == "friction"
    assert abs(data["mu"] - 0.3) <= 3 * data["std_error"] + 1e-3


def test_limit_surface_example_and_plot(run_cli, tmp_path: Path) -> None:
    png = tmp_path / "ls.png"
    status, out, _ = run_cli("identify", _example("identify_limit_surface.yaml"), "--json",
                             "--plot", png)  # fmt: skip
    data = json.loads(out)
    assert status == 0 and data["success"] and data["model"] == "poly4"
    assert data["tau_max"] / (0.4 * 5.0 * 0.1) == pytest.approx(0.3826, rel=0.01)
    assert png.stat().st_size > 0 and data["figures"] == [str(png)]


def test_inertia_example(run_cli) -> None:
    status, out, _ = run_cli("identify", _example("identify_inertia.yaml"), "--json")
    data = json.loads(out)
    assert status == 0 and data["success"] and data["min_eigenvalue"] >= -1e-9
    # uniform links (l, m) = (0.5, 2), (0.4, 1), width 0.05: I about the joint m (l²/3 + w²/12)
    i0, i1 = 2.0 * (0.25 / 3 + 0.05**2 / 12), 1.0 * (0.16 / 3 + 0.05**2 / 12)
    truth = {"I_0": i0 + 0.25 * 1.0, "hx_0": 2.0 * 0.25 + 0.5 * 1.0, "I_1": i1, "hx_1": 0.2}
    got = dict(zip(data["base_names"], data["base_parameters"], strict=True))
    for name, value in truth.items():
        assert got[name] == pytest.approx(value, rel=0.02), name


def test_articulation_example_text(run_cli) -> None:
    status, out, _ = run_cli("identify", _example("identify_articulation.yaml"))
    assert status == 0 and "revolute" in out
    status, out, _ = run_cli("identify", _example("identify_articulation.yaml"), "--json")
    data = json.loads(out)
    assert data["kind"] == "revolute" and abs(data["axis"][2]) > np.cos(np.radians(1.0))
    assert np.hypot(data["point"][0] - 1.0, data["point"][1] - 2.0) < 0.01


@pytest.mark.parametrize(
    ("doc", "csv", "needle"),
    [
        ("problem: friction\ndata: log.csv\nmodel: poly4\n", "a\n1\n", "'model'"),
        ("problem: stiffness\ndata: log.csv\n", "a\n1\n", "'problem'"),
        ("problem: friction\ndata: log.csv\ncolour: red\n", "a\n1\n", "'colour'"),
        ("problem: friction\ndata: log.csv\n", "normal_force\n1\n", "tangential_force"),
        ("problem: limit_surface\ndata: log.csv\n", "fx,fy,tau,vx,vy,omega\n1,2,nan,1,2,3\n", "fx"),
        ("problem: articulation\ndata: log.csv\n", "x,y\n1,2,3\n", "line 2"),
        ("problem: inertia\ndata: log.csv\n", "q1,tau1\n1,2\n", "'robot'"),
    ],
)  # fmt: skip
def test_bad_files_exit_2_with_one_line(run_cli, tmp_path: Path, doc: str, csv: str,
                                        needle: str) -> None:  # fmt: skip
    (tmp_path / "log.csv").write_text(csv)
    (tmp_path / "id.yaml").write_text(doc)
    status, _, err = run_cli("identify", tmp_path / "id.yaml")
    assert status == 2 and len(err.splitlines()) == 1 and needle in err, err
