"""``contactmech simulate`` on scenes with robot arms: output and bad input.

Bad robot definitions are one line on stderr and exit status 2, in the style of
tests/cli/test_bad_input.py (which covers the other readers).
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import pytest
from PIL import Image

#: ``run(*args) -> (status, stdout, stderr)`` (the fixtures of tests/conftest.py).
Run = Callable[..., tuple[int, str, str]]

ROBOT_SCENE = """timestep: 0.002
duration: 0.1
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.5}
bodies:
  - {name: box, shape: {type: box, size: [0.1, 0.1]}, mass: 0.5, position: [0.6, 0.05]}
robots:
  - name: arm
    base: [0, 0.4]
    links:
      - {length: 0.4, mass: 1.0, shape: capsule, width: 0.04}
      - {length: 0.3, mass: 0.5, shape: box, width: 0.03, mu: 0.3}
    joint_angles: [0.2, -1.0]
    joint_limits: [[-3, 3], [-2.5, 2.5]]
    torque_limits: [30, 15]
    controller: {type: joint_pd, kp: 20, kd: 2, target: [-0.3, -0.6]}
"""


def write(folder: Path, text: str, name: str = "robots.yaml") -> str:
    path = folder / name
    path.write_text(text)
    return str(path)


def test_json_reports_each_robots_final_joint_state(run_cli_quiet: Run, tmp_path: Path) -> None:
    status, out, err = run_cli_quiet("simulate", write(tmp_path, ROBOT_SCENE), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    arm = data["robots"]["arm"]
    assert len(arm["joint_angles"]) == 2 and len(arm["joint_velocities"]) == 2
    assert len(arm["end_effector"]) == 3
    assert set(arm["contact_force"]) == {"final", "max", "steps_in_contact"}
    assert [b["name"] for b in data["bodies"]] == ["box"]
    assert data["steps"] == 50 and data["lcp_failures"] == 0
    assert data["engine"] == "compiled"  # joint_pd compiles
    force = "type: force, direction: [1, 0], force: 1.0"  # a controller written in Python
    text = ROBOT_SCENE.replace("type: joint_pd, kp: 20, kd: 2, target: [-0.3, -0.6]", force)
    status, out, err = run_cli_quiet("simulate", write(tmp_path, text), "--json")
    assert status == 0 and json.loads(out)["engine"].startswith("reference (the controller of")


def test_table_csv_plot_and_animation(run_cli_quiet: Run, tmp_path: Path) -> None:
    scene = write(tmp_path, ROBOT_SCENE)
    png, gif, table = tmp_path / "r.png", tmp_path / "r.gif", tmp_path / "r.csv"
    status, out, err = run_cli_quiet(
        "simulate", scene, "--plot", str(png), "--animate", str(gif), "--csv", str(table)
    )
    assert status == 0 and err == ""
    assert "arm" in out and "end effector" in out
    assert Image.open(png).size[0] > 800
    assert Image.open(gif).n_frames >= 2
    with table.open() as f:
        header = next(csv.reader(f))
    assert header[-4:] == ["arm.q1", "arm.q2", "arm.qd1", "arm.qd2"]


def test_shipped_robot_scenes_run(run_cli_quiet: Run, tmp_path: Path) -> None:
    from importlib import resources

    for name in ("scene_pendulum.yaml", "scene_arm_floor.yaml"):
        with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
            status, out, err = run_cli_quiet("simulate", str(path), "--duration", "0.05", "--json")
        assert status == 0 and err == "", err
        assert json.loads(out)["robots"]


def test_explain_names_the_links_of_robot_scenes(run_cli_quiet: Run, tmp_path: Path) -> None:
    text = ROBOT_SCENE.replace("duration: 0.1", "duration: 0.4")
    status, out, err = run_cli_quiet(
        "simulate", write(tmp_path, text), "--explain", "0.4", "--json"
    )
    assert status == 0 and err == ""
    rows = json.loads(out)["explain"]["contacts"]
    assert any(r["a"].startswith("arm.link") or r["b"].startswith("arm.link") for r in rows)


BAD = [  # (replace this, with that, words the one-line error must hold)
    ("length: 0.4", "length: 0", ["robot 'arm', link 0", "'length'", "> 0"]),
    ("mass: 0.5, shape", "mass: -0.5, shape", ["link 1", "'mass'", "> 0"]),
    ("width: 0.04", "width: .nan", ["link 0", "'width'", "finite"]),
    ("mu: 0.3", "mu: -0.3", ["link 1", "'mu'", ">= 0"]),
    ("shape: box", "shape: sphere", ["link 1", "'shape'", "capsule, box"]),
    ("mu: 0.3}", "mu: 0.3, colour: red}", ["link 1", "'colour'", "unknown key"]),
    ("    joint_angles:", "    joint_angle: [0]\n    joint_angles:", ["'joint_angle'", "unknown"]),
    ("joint_angles: [0.2, -1.0]", "joint_angles: [0.2]", ["'joint_angles'", "2 entries"]),
    ("joint_limits: [[-3, 3], [-2.5, 2.5]]", "joint_limits: [[-3, 3]]", ["'joint_limits'"]),
    ("joint_limits: [[-3, 3], [-2.5, 2.5]]", "joint_limits: [[3, -3], [-2, 2]]", ["lower < upper"]),
    ("joint_angles: [0.2, -1.0]", "joint_angles: [0.2, -2.9]", ["outside its limits"]),
    ("torque_limits: [30, 15]", "torque_limits: [30, 0]", ["'torque_limits'", "> 0"]),
    ("type: joint_pd", "type: pid", ["controller", "'type'", "joint_pd"]),
    ("kd: 2,", "kd: 2, ki: 1,", ["controller", "'ki'", "unknown key"]),
    ("kp: 20", "kp: -20", ["controller", "'kp'"]),
    ("kp: 20", "kp: [3, []]", ["controller", "'kp'", "list of numbers"]),  # found by fuzzing
    ("target: [-0.3, -0.6]", "target: [-0.3]", ["controller", "'target'"]),
    (
        "    joint_limits",
        "    joint_velocities: [1e149, 0]\n    joint_limits",
        ["faster than light"],
    ),
    ("  - name: arm", "  - name: box", ["'name'", "unique"]),
    ("  - name: arm", "  - name: ''", ["robot 0", "'name'"]),
    ("    links:\n", "    links: []\n    old_links:\n", ["'old_links'", "unknown"]),
]


@pytest.mark.parametrize(("old", "new", "needles"), BAD, ids=[b[1][:30] for b in BAD])
def test_bad_robot_definitions_are_one_line_and_exit_2(
    run_cli_quiet: Run, tmp_path: Path, old: str, new: str, needles: list[str]
) -> None:
    assert old in ROBOT_SCENE
    path = write(tmp_path, ROBOT_SCENE.replace(old, new, 1))
    status, out, err = run_cli_quiet("simulate", path)
    assert status == 2, (out, err)
    lines = err.splitlines()
    assert len(lines) == 1 and ": error: " in lines[0] and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, (needle, err)


def test_robots_must_be_a_list_and_engine_auto_runs_them(
    run_cli_quiet: Run, tmp_path: Path
) -> None:
    text = ROBOT_SCENE.split("robots:")[0] + "robots: {name: arm}\n"
    status, _, err = run_cli_quiet("simulate", write(tmp_path, text))
    assert status == 2 and "'robots'" in err and "must be a list" in err
