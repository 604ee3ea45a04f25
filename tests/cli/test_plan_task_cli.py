"""``contactmech plan-task``: the uniform plan fields of ``contactmech plan`` then the task's
own, ``--strict``, the animation, and one-line errors for bad files."""

from __future__ import annotations

import importlib.resources
import json

import yaml

from contactmech.cli.plan import JSON_FIELDS

EXAMPLES = importlib.resources.files("contactmech") / "examples"


def test_plan_task_json_and_figures(run_cli, tmp_path) -> None:
    with importlib.resources.as_file(EXAMPLES / "plan_task_push_grasp.yaml") as path:
        status, out, err = run_cli(
            "plan-task", path, "--json", "--strict", "--animate", tmp_path / "t.gif"
        )
        assert status == 0, err
        data = json.loads(out)
    assert list(data)[: len(JSON_FIELDS)] == list(JSON_FIELDS)
    assert data["problem"] == "push_grasp" and data["success"] is True
    assert data["strategy"] == "push_grasp" and data["replay"]["force_closure"] is True
    assert 0 < data["predicted_direct"] < 0.99 <= data["capture_rate"]
    assert (tmp_path / "t.gif").stat().st_size > 0


def test_plan_task_strict_fails_without_a_plan(run_cli, tmp_path) -> None:
    doc = {
        "problem": "push_grasp",
        "slider": {"shape": {"type": "box", "size": [0.2, 0.15]}, "mass": 1.0, "mu_ground": 0.3},
        "pose": [0, 0, 0],
        "gripper": {"max_opening": 0.08, "finger": [0.01, 0.04], "mu": 0.5},
    }
    path = tmp_path / "wide.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    status, out, _ = run_cli("plan-task", path)
    assert status == 0 and "not_found" in out
    status, _, _ = run_cli("plan-task", path, "--strict")
    assert status == 1
    status, _, err = run_cli("plan-task", path, "--plot", tmp_path / "x.png")
    assert status == 2 and "--plot" in err and len(err.strip().splitlines()) == 1


def test_plan_task_refuses_bad_files_in_one_line(run_cli, tmp_path) -> None:
    base = yaml.safe_load((EXAMPLES / "plan_task_wide_box.yaml").read_text(encoding="utf-8"))
    cases = [
        ({**base, "colour": "red"}, "colour"),
        ({**base, "gripper": {**base["gripper"], "finger": [0.01, -0.04]}}, "finger"),
        ({**base, "gripper": {**base["gripper"], "yaw": [1.0, 0.0]}}, "yaw"),
        ({**base, "uncertainty": [0.01, 0.01, 2.0]}, "uncertainty"),
        ({**base, "capture": 1.5}, "capture"),
        (
            {**base, "slider": {**base["slider"], "shape": {"type": "circle", "radius": 0.03}}},
            "shape",
        ),
    ]
    for i, (doc, field) in enumerate(cases):
        path = tmp_path / f"bad{i}.yaml"
        path.write_text(yaml.safe_dump(doc), encoding="utf-8")
        status, out, err = run_cli("plan-task", path)
        assert status == 2 and out == "", (field, err)
        assert field in err and len(err.strip().splitlines()) == 1, err
