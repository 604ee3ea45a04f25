"""``contactmech track``: a short line push (push-MPC on the push simulator) sensed by vision
at 20 Hz (2 mm, 2°) with a 1 s dropout and the pusher's F/T, tracked by the pushing tracker.
The issue's checks: the estimate's RMSE is at most half the raw vision RMSE and, on force
sensing alone through the dropout, the error when vision returns is under 5 mm."""

from __future__ import annotations

import json

import pytest
import yaml

from contactmech.cli import main

TASK = {
    "slider": {"shape": {"type": "box", "size": [0.09, 0.09]}, "mass": 1.053, "mu_ground": 0.35},
    "pusher": {"mu": 0.3, "face": "left"},
    "reference": {"type": "line", "speed": 0.05, "heading": 0.0},
    "initial_offset": [0.0, 0.0, 0.1, 0.0],
    "mpc": {"horizon": 10, "dt": 0.05},
    "duration": 4.0,
}
TRACK = {
    "task": "task.yaml",
    "vision": {"sigma": [0.002, 0.002, 0.035], "rate": 20, "dropout": [1.5, 2.5]},
    "force_torque": {"noise": 0.05},
    "seed": 3,
}


def _files(tmp_path, **changes) -> str:
    (tmp_path / "task.yaml").write_text(yaml.safe_dump(TASK))
    doc = {**TRACK, **changes}
    (tmp_path / "track.yaml").write_text(yaml.safe_dump(doc))
    return str(tmp_path / "track.yaml")


def test_tracking_halves_the_vision_error_and_survives_the_dropout(tmp_path, capsys) -> None:
    png = tmp_path / "track.png"
    assert main(["track", _files(tmp_path), "--json", "--plot", str(png), "--strict"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "solved" and out["success"] and out["mpc_status"] == "completed"
    assert out["rmse"]["position"] <= 0.5 * out["raw_rmse"]["position"]
    assert out["error_after_dropout"] < 0.005
    assert out["force_updates"] == len(out["times"]) - 1 and out["vision_updates"] > 5
    lo, hi = out["nees"]["bounds"]
    assert lo < 4.0 < hi and out["nees"]["mean"] > 0  # chi2_4T / T brackets its mean, 4
    assert png.stat().st_size > 0


def test_a_tracker_worse_than_vision_is_inconsistent_and_strict_fails(tmp_path, capsys) -> None:
    """Sparse, nearly exact frames (1 Hz, 10 µm) and no force sensor: vision's own error is
    tiny while the estimate drifts between frames."""
    vision = {"sigma": [1e-5, 1e-5, 1e-4], "rate": 1}
    path = _files(tmp_path, vision=vision, force_torque=False)
    assert main(["track", path, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "inconsistent" and not out["success"]
    assert "no better than raw vision" in out["message"]
    assert main(["track", path, "--strict"]) == 1


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"colour": "red"}, "colour"),
        ({"task": "missing.yaml"}, "task"),
        ({"vision": {"sigma": [0.002, 0.002, -1.0], "rate": 10}}, "sigma"),
        ({"vision": {"sigma": [0.002, 0.002, 0.03], "rate": 10, "dropout": [2, 1]}}, "dropout"),
        ({"force_torque": {"noise": 0.0}}, "noise"),
    ],
)
def test_bad_track_files_are_one_line_and_exit_2(tmp_path, capsys, changes, field) -> None:
    assert main(["track", _files(tmp_path, **changes)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"'{field}'" in err


@pytest.mark.parametrize("name", ["track_line.yaml", "track_figure8.yaml"])
def test_the_shipped_track_files_load(name: str) -> None:
    from importlib import resources

    from contactmech.files.track_file import load_track

    with resources.as_file(resources.files("contactmech") / "examples" / name) as path:
        problem = load_track(path)
    assert problem.force_noise == 0.05 and problem.dropout is not None
