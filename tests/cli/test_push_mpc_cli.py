"""``contactmech push-mpc FILE [--json] [--plot] [--animate]`` and push-mpc files.

The JSON contract of docs/file-formats.md, the shipped examples, figures, and bad input: exit status
2 with one line on stderr naming the field. Runs are kept short (the targets live in
tests/control/test_push_mpc.py).
"""

from __future__ import annotations

import copy
import importlib.resources
import json

import numpy as np
import pytest
import yaml

from contactmech.errors import InputError
from contactmech.files.push_mpc_file import load_push_mpc, parse_push_mpc, run_push_mpc

EXAMPLES = importlib.resources.files("contactmech") / "examples"
JSON_KEYS = {"times", "states", "reference", "inputs", "modes", "solve_time", "tracking"}
STATUS_KEYS = {"status", "success", "message"}


def _doc(name: str = "push_mpc_line.yaml") -> dict:
    return yaml.safe_load((EXAMPLES / name).read_text())


def _write(tmp_path, doc, name="m.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return path


def test_examples_load_with_the_issue_keys():
    for name in ("push_mpc_line.yaml", "push_mpc_figure8.yaml"):
        with importlib.resources.as_file(EXAMPLES / name) as path:
            problem = load_push_mpc(path)
        assert problem.model.face.name == "left"
        assert problem.plant.model.value == "exact"
        s = problem.settings
        assert (s.horizon, s.dt) == (35, 0.03)
        np.testing.assert_array_equal(s.Q, [30, 30, 1, 0])
        np.testing.assert_array_equal(s.Q_N, [6000, 6000, 200, 0])
        np.testing.assert_array_equal(s.R, [0.5, 0.5, 0.005])
    assert load_push_mpc(EXAMPLES / "push_mpc_line.yaml").initial_offset[2] == 0.2618


def test_json_fields_plot_and_animation(run_cli, tmp_path):
    doc = _doc()
    doc["duration"] = 0.6
    path = _write(tmp_path, doc)
    status, out, err = run_cli(
        "push-mpc", path, "--json", "--plot", tmp_path / "f.png", "--animate", tmp_path / "a.gif"
    )
    assert status == 0, err
    data = json.loads(out)
    assert set(data) == JSON_KEYS | STATUS_KEYS
    assert len(data["times"]) == 21 and data["times"][-1] == pytest.approx(0.6)
    assert np.shape(data["states"]) == np.shape(data["reference"]) == (21, 4)
    assert np.shape(data["inputs"]) == (20, 2) and len(data["modes"]) == 20
    assert set(data["modes"]) <= {"sticking", "sliding_up", "sliding_down"}
    assert set(data["solve_time"]) == {"median", "max"}
    assert set(data["tracking"]) == {
        "rms_position",
        "final_position_error",
        "final_angle_error",
        "position_tolerance",
        "angle_tolerance",
    }
    assert data["states"][0][2] == pytest.approx(0.2618)  # the initial offset
    assert (tmp_path / "f.png").stat().st_size > 10_000
    assert (tmp_path / "a.gif").read_bytes()[:6] == b"GIF89a"
    status, out, _ = run_cli("push-mpc", path)
    assert status == 0 and "RMS position" in out and "median" in out


def test_face_point_plant_noise_and_figure8(tmp_path):
    doc = _doc("push_mpc_figure8.yaml")
    doc.update(duration=0.3, plant="ellipsoid", noise=[0.0005, 0.0005, 0.005], seed=2)
    doc["pusher"]["face"] = [-0.045, 0.01]
    problem = parse_push_mpc(doc)
    assert problem.initial_offset[3] == pytest.approx(0.01)
    _, run = run_push_mpc(problem)
    assert run.states[0, 3] == pytest.approx(0.01)
    assert run.status.value == "completed"


def test_plan_reference_tracks_the_planner(tmp_path):
    doc = _doc()
    doc.update(reference={"type": "plan", "goal": [0.2, 0.0, 0.0]}, duration=1.5)
    doc["initial_offset"] = [0.0, 0.0, 0.0, 0.0]
    reference, run = run_push_mpc(parse_push_mpc(doc))
    assert reference.kind == "plan" and reference.describe()["goal"] == [0.2, 0.0, 0.0]
    assert run.status.value == "completed"
    assert run.tracking.rms_position < 2e-3


BAD = [
    (("pusher", "velocity"), [0.05, 0.0], "velocity"),
    (("pusher", "face"), "front", "face"),
    (("pusher", "face"), [0.0, 0.0], "face"),
    (("reference",), {"type": "spiral"}, "type"),
    (("reference",), {"type": "line", "speed": -1.0}, "speed"),
    (("reference",), {"type": "plan"}, "goal"),
    (("plant",), "rubber", "plant"),
    (("mpc", "horizon"), 0, "horizon"),
    (("mpc", "Q"), [1, 2, 3], "Q"),
    (("mpc", "R"), [0.0, 0.5, 0.1], "R"),
    (("mpc", "method"), "pid", "method"),
    (("mpc", "gain"), 1.0, "gain"),
    (("initial_offset",), [0, 0, 0, 0.09], "initial_offset"),
    (("duration",), float("nan"), "duration"),
    (("duration",), 1e6, "duration"),
    (("timestep",), 0.01, "timestep"),
    (("noise",), [-1.0, 0.0, 0.0], "noise"),
]


@pytest.mark.parametrize(("keys", "value", "field"), BAD)
def test_bad_input_is_one_line_naming_the_field(run_cli, tmp_path, keys, value, field):
    doc = copy.deepcopy(_doc())
    node = doc
    for key in keys[:-1]:
        node = node[key]
    node[keys[-1]] = value
    with pytest.raises(InputError, match=field):
        parse_push_mpc(doc)
    status, out, err = run_cli("push-mpc", _write(tmp_path, doc))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and field in err and "Traceback" not in err


def test_circle_slider_is_refused(run_cli, tmp_path):
    doc = _doc()
    doc["slider"]["shape"] = {"type": "circle", "radius": 0.05}
    status, _, err = run_cli("push-mpc", _write(tmp_path, doc))
    assert status == 2 and "face" in err and "polygonal" in err


def test_a_lost_run_says_so_and_fails_under_strict(run_cli, tmp_path):
    """The slider 1 m and 3 rad off the line: exit 0 with the status, exit 1 with --strict."""
    doc = _doc()
    doc.update(duration=0.3, initial_offset=[1.0, 1.0, 3.0, 0.0], plant="ellipsoid")
    path = _write(tmp_path, doc)
    status, out, _ = run_cli("push-mpc", path)
    assert status == 0 and "lost: ran for 0.3 s but lost the reference" in out
    status, out, _ = run_cli("push-mpc", path, "--json", "--strict")
    assert status == 1
    data = json.loads(out)
    assert (data["status"], data["success"]) == ("lost", False)
    doc.update(initial_offset=[0.0, 0.0, 0.0, 0.0])
    status, out, _ = run_cli("push-mpc", _write(tmp_path, doc), "--json", "--strict")
    assert status == 0 and json.loads(out)["status"] == "completed"


@pytest.mark.parametrize(
    "reference",
    [{"type": "line", "speed": 1.0}, {"type": "figure8", "radius": 0.001, "speed": 0.05}],
)
def test_an_impossible_reference_is_one_line_naming_the_file(run_cli, tmp_path, reference):
    doc = _doc()
    doc["reference"] = reference
    path = _write(tmp_path, doc)
    status, out, err = run_cli("push-mpc", path)
    assert status == 2 and out == "" and len(err.splitlines()) == 1
    assert str(path) in err and "field 'reference'" in err and "v_max" in err


def test_output_paths_are_checked_before_the_run(run_cli, tmp_path, monkeypatch):
    import contactmech.control.push_task as task

    def never(*args, **kwargs):
        raise AssertionError("the run started before the output path was checked")

    monkeypatch.setattr(task, "track_push", never)
    path = _write(tmp_path, _doc())
    (tmp_path / "plot.png").mkdir()
    status, _, err = run_cli("push-mpc", path, "--plot", tmp_path / "plot.png")
    assert status == 2 and "is a directory" in err
    (tmp_path / "file").write_text("")
    status, _, err = run_cli("push-mpc", path, "--animate", tmp_path / "file" / "a.gif")
    assert status == 2 and "cannot write into" in err
