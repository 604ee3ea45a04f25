"""``contactmech simulate`` on 3-D scene files (``dimension: 3``): the file keys, the JSON and
CSV fields, the figures, and one-line errors with exit status 2 for bad or unsupported input.

The rolling-ball example's numbers are the closed form of tests/dynamics/test_spatial_step.py
(t* = 2 v0 / (7 mu g), v = 5 v0 / 7).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

import contactmech.cli as cli
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.files.scene_file import load_scene

EXAMPLES = Path(cli.__file__).resolve().parents[1] / "examples"
SCENE = """\
dimension: 3
timestep: 0.001
duration: 0.05
gravity: [0, 0, -9.81]
friction: {model: pyramid, edges: 6}
static:
  - {type: plane, point: [0, 0, 0], normal: [0, 0, 1], mu: 0.4}
bodies:
  - {name: cube, shape: {type: box, size: [0.1, 0.1, 0.1]}, mass: 1.0, position: [0, 0, 0.05]}
  - name: ball
    shape: {type: sphere, radius: 0.05}
    mass: 0.5
    position: [0.3, 0, 0.05]
    orientation: [1, 0, 0, 0]
    velocity: [0.5, 0, 0]
    angular_velocity: [0, 0, 0]
"""


@pytest.fixture
def main(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("simulate",))
    return cli.main


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene3d.yaml"
    path.write_text(text)
    return path


def test_a_3d_file_reads_into_a_spatial_scene(tmp_path: Path) -> None:
    scene = load_scene(write(tmp_path, SCENE))
    assert isinstance(scene, SpatialScene)
    assert scene.friction_edges == 6 and scene.gravity == (0.0, 0.0, -9.81)
    assert [b.name for b in scene.bodies] == ["cube", "ball"]


def test_static_boxes_and_meshes_read_and_hold_what_rests_on_them(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = SCENE.replace(
        "  - {type: plane, point: [0, 0, 0], normal: [0, 0, 1], mu: 0.4}\n",
        "  - {type: box, size: [0.4, 0.4, 0.1], position: [0, 0, -0.05], mu: 0.4}\n"
        "  - {type: mesh, vertices: [[0, 0, -0.1], [1, 0, -0.1], [0, 1, -0.1], [0, 0, 0]],"
        " position: [0.25, 0, 0], orientation: [1, 0, 0, 0]}\n",
    ).replace("{type: sphere, radius: 0.05}", "{type: capsule, radius: 0.05, length: 0.1}")
    scene = load_scene(write(tmp_path, text))
    assert [s.type.value for s in scene.static] == ["box", "mesh"]
    assert main(["simulate", str(write(tmp_path, text)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["lcp_failures"] == 0
    assert data["bodies"][0]["position"][2] == pytest.approx(0.05, abs=1e-9)  # on the box


def test_json_gives_3d_states(main, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(write(tmp_path, SCENE)), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["dimension"] == 3 and data["steps"] == 50 and data["lcp_failures"] == 0
    cube, ball = data["bodies"]
    assert [len(cube[k]) for k in ("position", "orientation", "velocity", "angular_velocity")] == [
        3,
        4,
        3,
        3,
    ]
    assert cube["position"][2] == pytest.approx(0.05, abs=1e-9)
    assert ball["velocity"][0] < 0.5  # friction slows the sliding ball


def test_csv_plot_and_animation(main, tmp_path: Path) -> None:
    out_csv, png, gif = tmp_path / "o.csv", tmp_path / "o.png", tmp_path / "o.gif"
    argv = ["simulate", str(write(tmp_path, SCENE)), "--csv", str(out_csv), "--plot", str(png)]
    assert main([*argv, "--animate", str(gif)]) == 0
    rows = list(csv.reader(out_csv.open()))
    fields = ("x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz")
    assert rows[0] == ["t"] + [f"{n}.{f}" for n in ("cube", "ball") for f in fields]
    assert len(rows) == 1 + 51
    assert png.stat().st_size > 1000 and gif.read_bytes()[:3] == b"GIF"


def test_the_shipped_rolling_ball_rolls_at_five_sevenths(
    main, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["simulate", str(EXAMPLES / "scene3d_rolling_sphere.yaml"), "--json"]) == 0
    ball = json.loads(capsys.readouterr().out)["bodies"][0]
    assert ball["velocity"][0] == pytest.approx(5 / 7, rel=1e-9)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("dimension: 3", "dimension: 4", "field 'dimension': must be 2 or 3"),
        ("{model: pyramid, edges: 6}", "{model: cone, edges: 6}", "field 'edges'"),
        ("{model: pyramid, edges: 6}", "{model: disc}", "must be one of pyramid, cone"),
        ("{model: pyramid, edges: 6}", "{model: pyramid, edges: 2}", "field 'edges'"),
        ("gravity: [0, 0, -9.81]", "gravity: [0, -9.81]", "field 'gravity': must have 3"),
        ("duration: 0.05", "wobble: 1", "field 'wobble'"),
        ("{type: sphere, radius: 0.05}", "{type: mesh, file: no-such.stl}", "field 'file'"),
        ("mass: 0.5", "mass: -1", "field 'mass'"),
        ("orientation: [1, 0, 0, 0]", "orientation: [0, 0, 0, 0]", "nonzero quaternion"),
        ("velocity: [0.5, 0, 0]", "velocity: [.nan, 0, 0]", "field 'velocity'"),
        (
            "angular_velocity: [0, 0, 0]",
            "kinematic: true\n    path: [[0, 0.3, 0, 0.05, 1, 0, 0, 0], "
            "[1, 0.4, 0, 0.05, 1, 0, 0, 0]]",
            "is set by the path",
        ),
        ("angular_velocity: [0, 0, 0]", "path: [[0, 0, 0, 0, 1, 0, 0, 0]]", "needs kinematic"),
        ("{type: plane, point", "{type: box, point", "field 'point'"),
        ("{type: plane, point", "{type: cone, point", "must be one of plane, box, mesh"),
    ],
)
def test_bad_input_is_one_line_naming_the_field_and_exit_2(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, message: str
) -> None:
    assert old in SCENE
    assert main(["simulate", str(write(tmp_path, SCENE.replace(old, new, 1)))]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and "scene3d.yaml" in err, err


def test_explain_shows_a_3d_step_with_the_exact_cone(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Coulomb: the sliding ball's friction impulse is mu c_n against its slip (-x, which is
    # +t2 of the normal z), c_n = m g h; the resting cube's corners carry m g h together
    scene = SCENE.replace("{model: pyramid, edges: 6}", "{model: cone}")
    assert main(["simulate", str(write(tmp_path, scene)), "--explain", "0.01", "--json"]) == 0
    explain = json.loads(capsys.readouterr().out)["explain"]
    assert explain["time"] == pytest.approx(0.01)
    rows = explain["contacts"]
    ball = [r for r in rows if r["a"] == "ball"]
    cube = [r for r in rows if r["a"] == "cube"]
    assert len(ball) == 1 and ball[0]["mode"] == "sliding"
    cn = ball[0]["normal_impulse"]
    assert cn == pytest.approx(0.5 * 9.81 * 0.001, rel=1e-9)
    mu = (0.5 * 0.4) ** 0.5  # geometric mean of the ball's and the plane's
    assert ball[0]["friction_impulse"] == pytest.approx([0.0, mu * cn], abs=1e-12)
    assert sum(r["normal_impulse"] for r in cube) == pytest.approx(9.81 * 0.001, rel=1e-9)
    assert main(["simulate", str(write(tmp_path, scene)), "--explain", "0.01"]) == 0
    assert "sliding" in capsys.readouterr().out


def test_a_3d_sweep_writes_3d_rows(
    main, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    short = SCENE.replace("duration: 0.05", "duration: 0.01")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("vary:\n  ball.angular_velocity: [[0, 0, 0], [0, 0, 3]]\n  cube.mu: [0.2]\n")
    out = tmp_path / "runs.parquet"
    args = ["simulate", str(write(tmp_path, short)), "--sweep", str(sweep), "--out", str(out)]
    assert main([*args, "--scheduler", "synchronous", "--json", "--strict"]) == 0
    assert json.loads(capsys.readouterr().out)["ok"] == 2
    rows = pq.read_table(out).to_pylist()
    assert [r["ball.angular_velocity"] for r in rows] == [[0, 0, 0], [0, 0, 3]]
    for r in rows:  # (B, 7) poses, (B, 6) twists; a spin about the normal keeps (no torsion)
        assert [len(p) for p in r["final_poses"]] == [7, 7]
        assert [len(t) for t in r["final_twists"]] == [6, 6]
        assert r["final_twists"][1][5] == pytest.approx(r["ball.angular_velocity"][2], abs=1e-12)
    bad = tmp_path / "bad.yaml"
    bad.write_text("vary:\n  ball.angle: [0.1]\n")
    assert (
        main(["simulate", str(write(tmp_path, short)), "--sweep", str(bad), "--out", str(out)]) == 2
    )
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a field of a 3-D scene" in err
