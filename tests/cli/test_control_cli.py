"""``contactmech simulate`` on the shipped control scenes: the JSON reports a
mode schedule's modes and switching times; bad controllers are one line and exit 2."""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import pytest

#: ``run(*args) -> (status, stdout, stderr)`` (the fixtures of tests/conftest.py).
Run = Callable[..., tuple[int, str, str]]


def example(name: str) -> str:
    return str(resources.files("contactmech") / "examples" / name)


def test_json_reports_the_schedule_switches(run_cli: Run) -> None:
    status, out, err = run_cli("simulate", example("scene_mode_schedule.yaml"), "--json")
    assert status == 0, err
    arm = json.loads(out)["robots"]["arm"]
    assert arm["modes"] == ["approach", "press", "release"]
    first, second = arm["switch_times"]
    # 'duration: 0.5' of pressing, counted in controller calls (h = 10 ms)
    assert 0.0 < first and second - first == pytest.approx(0.5, abs=1e-9)


def test_bad_controller_is_one_line(run_cli: Run, tmp_path: Path) -> None:
    text = Path(example("scene_impedance_wall.yaml")).read_text()
    bad = text.replace("stiffness: 100", "stiffness: -100")
    path = tmp_path / "bad.yaml"
    path.write_text(bad)
    status, out, err = run_cli("simulate", str(path))
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "'stiffness'" in err
