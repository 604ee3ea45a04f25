"""``contactmech lcp FILE [--method M] [--json]`` through ``contactmech.cli.main``."""

from __future__ import annotations

import functools
import json
from collections.abc import Callable
from pathlib import Path

import pytest

import contactmech.cli as cli

DATA = Path(__file__).resolve().parent.parent / "data" / "lcp"


@pytest.fixture(autouse=True)
def only_lcp_subcommand(monkeypatch: pytest.MonkeyPatch) -> None:
    """Register only ``lcp`` so these tests do not depend on the other subcommands."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("lcp",))


#: ``run(*args) -> (status, stdout, stderr)``.
Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def run(run_cli: Run) -> Run:
    """``contactmech lcp ARGS``: the shared ``run_cli`` of tests/conftest.py."""
    return functools.partial(run_cli, "lcp")


def test_json_output_has_the_contract_keys(run: Run) -> None:
    status, out, err = run(str(DATA / "lcp_deudeu.dat"), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    for key in (
        "success",
        "status",
        "z",
        "w",
        "residual",
        "iterations",
        "method",
        "message",
        "projection_error",
        "n",
    ):
        assert key in data
    assert data["success"] is True and data["status"] == "solved" and data["n"] == 2
    assert data["z"] == pytest.approx([4 / 3, 7 / 3])


def test_no_solution_prints_failure_and_exits_zero(run: Run) -> None:
    path = DATA / "lcp_Pang_isolated_sol_perturbed.dat"
    status, out, _ = run(str(path), "--json")
    data = json.loads(out)
    assert status == 0 and data["success"] is False and data["status"] == "no_solution_found"
    status, out, _ = run(str(path), "--method", "lemke", "--json")
    assert status == 0 and json.loads(out)["status"] == "ray_termination"


def test_text_mode_is_a_readable_summary(run: Run) -> None:
    status, out, _ = run(str(DATA / "lcp_exp_murty2.dat"), "--method", "lemke")
    assert status == 0
    assert "lcp_exp_murty2" in out and "solved" in out and "64 iterations" in out


def test_yaml_and_json_problems(tmp_path: Path, run: Run) -> None:
    (tmp_path / "p.yaml").write_text("name: deudeu\nM: [[2, 1], [1, 2]]\nq: [-5, -6]\n")
    (tmp_path / "p.json").write_text('{"M": [[2, 1], [1, 2]], "q": [-5, -6]}')
    for name in ("p.yaml", "p.json"):
        status, out, _ = run(str(tmp_path / name), "--json")
        assert status == 0 and json.loads(out)["z"] == pytest.approx([4 / 3, 7 / 3])


@pytest.mark.parametrize(
    ("name", "text", "needle"),
    [
        ("bad.dat", "2\n0\n2\n2\n2 2\n1 2 3\n", "found only 3 entries"),
        ("bad.yaml", "M: [[1, 2], [3, 4]]\nq: [1, 2]\nextra: 1\n", "unknown key"),
        ("bad.yaml", "M: [[1, 2], [3, 4]]\n", "field 'q': is required"),
        ("bad.yaml", "M: [[1, 2], [3]]\nq: [1, 2]\n", "field 'M'"),
        ("bad.json", '{"M": [[1, 2], [3, 4]], "q": [1, 2, 3]}', "field 'q'"),
        ("bad.txt", "1", "unknown file type"),
    ],
)
def test_bad_file_exits_2_with_one_line(
    tmp_path: Path, run: Run, name: str, text: str, needle: str
) -> None:
    path = tmp_path / name
    path.write_text(text)
    status, out, err = run(str(path))
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err and "contactmech lcp" in err


def test_missing_file_and_bad_method_exit_2(run: Run) -> None:
    status, _, err = run("no/such/file.dat")
    assert status == 2 and "no such file" in err
    status, _, err = run(str(DATA / "lcp_deudeu.dat"), "--method", "simplex")
    assert status == 2 and "field 'method'" in err and len(err.strip().splitlines()) == 1


def test_run_demo_solves_the_shipped_problems(demo_run) -> None:
    """The LCP section (lcp_summary) in the session's demo run (tests/cli/conftest.py)."""
    summary = demo_run.summary["lcp"]
    assert [p["status"] for p in summary["problems"]] == ["solved", "solved"]
    assert summary["problems"][0]["z"] == pytest.approx([0.0981, 0.0, 0.04905, 0.95095])
    assert summary["murty_pivots"]["10"] == 1024
    assert (demo_run.folder / summary["figure"]).is_file()
    assert "Murty" in demo_run.stdout
