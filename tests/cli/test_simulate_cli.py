"""``contactmech simulate`` on scene files.

The reader itself is tested in tests/files/test_scene_file.py.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

import contactmech.cli as cli

DATA = Path(__file__).resolve().parents[1] / "data" / "scenes"
GOOD = (DATA / "good.yaml").read_text()


@pytest.fixture
def main(monkeypatch: pytest.MonkeyPatch):
    """The real dispatcher with only this subcommand registered (others are optional)."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("simulate",))
    return cli.main


def write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_json_output(main, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(write(tmp_path, GOOD)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("time", "steps", "lcp_failures", "max_penetration", "bodies"):
        assert key in data
    assert data["time"] == pytest.approx(0.2) and data["steps"] == 20
    assert data["lcp_failures"] == 0
    body = data["bodies"][0]
    assert body["name"] == "box"
    assert set(body) >= {"position", "angle", "velocity", "angular_velocity"}
    assert body["velocity"][0] == pytest.approx(1.0 - 20 * 0.5 * 9.81 * 0.01)  # mu g decel


def test_csv_plot_and_animation(main, tmp_path: Path) -> None:
    scene = write(tmp_path, GOOD)
    out_csv, png, gif = tmp_path / "o.csv", tmp_path / "o.png", tmp_path / "o.gif"
    status = main(
        ["simulate", str(scene), "--csv", str(out_csv), "--plot", str(png), "--animate", str(gif)]
    )
    assert status == 0
    rows = list(csv.reader(out_csv.open()))
    header = ["t"] + [
        f"{n}.{f}" for n in ("box", "tri") for f in ("x", "y", "theta", "vx", "vy", "omega")
    ]
    assert rows[0] == header
    assert len(rows) == 1 + 21  # t = 0 and one row per step
    assert float(rows[1][0]) == 0.0 and float(rows[-1][0]) == pytest.approx(0.2)
    assert png.stat().st_size > 1000 and gif.read_bytes()[:3] == b"GIF"


BAD = [
    ("mass: 1.0", "mass: -1.0", "body 'box': field 'mass': must be > 0"),
    ("mass: 1.0", "mass: .nan", "body 'box': field 'mass': must be finite"),
    ("velocity: [1.0, 0.0]", "velocity: [.nan, 0.0]", "body 'box': field 'velocity'"),
    (
        "{type: box, size: [0.2, 0.1]}",
        "{type: blob, size: [0.2, 0.1]}",
        "body 'box', shape: field 'type': must be one of circle, box, polygon",
    ),
    (
        "[[0, 0], [0.2, 0], [0, 0.2]]",
        "[[0, 0], [1, 0], [0.5, 0.1], [1, 1], [0, 1]]",
        "body 'tri', shape: field 'vertices': polygon is not convex",
    ),
    (
        "    restitution: 0.0",
        "    restitution: 0.0\n    colour: red",
        "body 'box': field 'colour': unknown key",
    ),
    ("timestep: 0.01", "timestep: 0.01\nfriction: 3", "field 'friction': unknown key"),
    ("timestep: 0.01", "timestep: -0.01", "field 'timestep': must be > 0"),
    ("normal: [0, 1]", "normal: [0, 0]", "static 0 (halfplane): field 'normal': must be nonzero"),
    (
        "    mu: 0.5\n    restitution",
        "    mu: -0.5\n    restitution",
        "body 'box': field 'mu': must be >= 0",
    ),
]


@pytest.mark.parametrize("old, new, message", BAD)
def test_bad_scenes_give_one_line_and_exit_2(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, message: str
) -> None:
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new, 1))
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "scene.yaml" in err


def test_overlapping_bodies_at_start_are_allowed(main, tmp_path: Path) -> None:
    text = GOOD.replace("position: [1, 0.5]", "position: [0, 0.08]")
    assert main(["simulate", str(write(tmp_path, text)), "--json"]) == 0


def test_missing_file_and_wrong_suffix(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["simulate", str(tmp_path / "none.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["simulate", str(write(tmp_path, GOOD)), "--plot", "x.jpg"]) == 2


def test_run_demo(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from contactmech.report.dynamics import simulate_summary

    summary = simulate_summary(tmp_path)
    assert (tmp_path / "simulation.png").exists()
    assert summary["lcp_failures"] == 0 and summary["figures"] == ["simulation.png"]
    json.dumps(summary)
    assert "box" in capsys.readouterr().out


def test_explain_a_step(main, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The sliding box's two corner contacts each carry half its weight impulse m g h / 2."""
    assert main(["simulate", str(write(tmp_path, GOOD)), "--json", "--explain", "0.05"]) == 0
    rows = json.loads(capsys.readouterr().out)["explain"]["contacts"]
    box_rows = [r for r in rows if r["a"] == "box"]
    assert [r["mode"] for r in box_rows] == ["sliding", "sliding"]
    assert sum(r["normal_impulse"] for r in box_rows) == pytest.approx(9.81 * 0.01)
    assert main(["simulate", str(write(tmp_path, GOOD)), "--explain", "5"]) == 2


def test_overlap_at_start_is_one_warning_line(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A regression: overlapping bodies at t = 0 give one stderr line naming them and the
    depth, and the JSON lists them."""
    text = GOOD.replace("position: [1, 0.5]", "position: [0, 0.08]")
    assert main(["simulate", str(write(tmp_path, text)), "--json"]) == 0
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and "warning: bodies overlap at t = 0: 'box' and 'tri' by" in err
    report = json.loads(out)
    assert report["initial_overlaps"][0]["a"] == "box"
    assert report["lcp_failure_messages"] == []


def test_pgs_is_refused_when_the_scene_is_read(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A regression: pgs failed on every contact step (2,549 silent failures, exit 0)."""
    path = write(tmp_path, "lcp_method: pgs\n" + GOOD)
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "lcp_method" in err and "symmetric" in err


STACK = """
timestep: 0.01
duration: 0.05
lcp_method: enumerate
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1]}
bodies:
  - {name: a, shape: {type: box, size: [0.2, 0.1]}, mass: 1, position: [0, 0.05]}
  - {name: b, shape: {type: box, size: [0.2, 0.1]}, mass: 1, position: [0, 0.15]}
  - {name: c, shape: {type: box, size: [0.2, 0.1]}, mass: 1, position: [0, 0.25]}
"""


def test_lcp_failures_warn_once_and_strict_exits_1(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Enumeration takes at most 16 unknowns; the 3-box stack's island has 6 contacts (24):
    every step fails, loudly: one warning line with the count; --strict exits 1."""
    path = write(tmp_path, STACK)
    assert main(["simulate", str(path)]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "warning: the LCP failed 5 times on 5 of 5 steps" in err and "16 unknowns" in err
    assert main(["simulate", str(path), "--strict"]) == 1
    capsys.readouterr()
    assert main(["simulate", str(path), "--strict", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["lcp_failed_steps"] == 5
    assert main(["simulate", str(write(tmp_path, GOOD)), "--strict"]) == 0


@pytest.mark.parametrize(
    "args, message",
    [
        (["--max-steps", "10"], "needs 20 steps of 0.01 s, above max_steps = 10"),
        (["--max-steps", "0"], "'--max-steps': must be >= 1"),
        (["--duration", "1e9"], "needs 1e+11 steps"),
    ],
)
def test_step_limit_is_one_line_up_front(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    """A regression: timestep 1e-6 and duration 100 ran silently for minutes."""
    assert main(["simulate", str(write(tmp_path, GOOD)), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_huge_duration_in_the_file_is_one_line(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, GOOD.replace("duration: 0.2", "duration: 1e308"))
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "duration" in err


def test_progress_bar_only_after_a_while_and_only_on_a_terminal(monkeypatch) -> None:
    """The bar appears once a run has taken PROGRESS_AFTER seconds, on a terminal only."""
    import io

    import contactmech.cli.simulate as sim_cli

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    clock = iter(float(t) for t in range(10**6))
    monkeypatch.setattr(sim_cli.time, "monotonic", lambda: next(clock))
    for stream, shown in ((Tty(), True), (io.StringIO(), False)):
        monkeypatch.setattr(sim_cli.sys, "stderr", stream)
        progress = sim_cli._LateProgress(1000)
        for i in range(1000):
            progress.update(i)
        progress.close()
        text = stream.getvalue()
        assert ("simulate 1,000 steps" in text and "100%" in text) is shown
        assert shown or text == ""


def test_json_summarises_residuals_and_methods(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``lcp``: the tolerance of the scene file, the largest residual recorded per step
    (within it) and the steps each method answered (all of them)."""
    text = GOOD + "lcp_tolerance: 1.0e-7\nlcp_max_iterations: 50\n"
    assert main(["simulate", str(write(tmp_path, text)), "--json", "--strict"]) == 0
    data = json.loads(capsys.readouterr().out)
    lcp = data["lcp"]
    assert lcp["tolerance"] == 1e-7 and lcp["steps_over_tolerance"] == 0
    assert lcp["max_residual"] is not None and lcp["max_residual"] <= 1e-7
    assert sum(lcp["methods"].values()) == data["steps"]
    assert set(lcp["methods"]) <= {"trivial", "lemke", "nsgs"}


@pytest.mark.parametrize(
    "extra, field",
    [
        ("lcp_tolerance: 0\n", "lcp_tolerance"),
        ("lcp_tolerance: 2\n", "lcp_tolerance"),
        ("lcp_max_iterations: 0\n", "lcp_max_iterations"),
        ("lcp_max_iterations: 2.5\n", "lcp_max_iterations"),
    ],
)
def test_bad_lcp_settings_are_one_line(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: str, field: str
) -> None:
    assert main(["simulate", str(write(tmp_path, GOOD + extra))]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err and "scene.yaml" in err


SWEEP = """
samples: 2
seed: 1
vary:
  box.mu: [0.3, 0.6]
"""


def test_sweep_writes_one_row_per_run(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    scene, sweep = write(tmp_path, GOOD), write(tmp_path, SWEEP, "sweep.yaml")
    out = tmp_path / "runs.parquet"
    args = ["simulate", str(scene), "--sweep", str(sweep), "--out", str(out)]
    assert main([*args, "--scheduler", "synchronous", "--json", "--strict"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report == {"runs": 4, "ok": 4, "lcp_failed": 0, "errors": 0, "out": str(out)}
    table = pq.read_table(out)
    assert table.column("box.mu").to_pylist() == [0.3, 0.3, 0.6, 0.6]


@pytest.mark.parametrize(
    "extra, message",
    [
        ([], "--sweep needs --out RESULTS.parquet"),
        (["--out", "x.parquet", "--csv", "x.csv"], "'--csv': cannot go with --sweep"),
        (["--out", "x.parquet", "--workers", "2", "--scheduler", "synchronous"], "--scheduler"),
    ],
)
def test_sweep_flags_are_checked(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    scene, sweep = write(tmp_path, GOOD), write(tmp_path, SWEEP, "sweep.yaml")
    assert main(["simulate", str(scene), "--sweep", str(sweep), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_out_without_sweep_is_refused(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["simulate", str(write(tmp_path, GOOD)), "--out", "x.parquet"]) == 2
    assert "'--out': needs --sweep" in capsys.readouterr().err
