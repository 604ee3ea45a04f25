"""Fuzzing the newer commands' files: a target per command, the mutations of test_fuzz.py.

Each target starts from a shipped example (shrunk so that a valid run takes a fraction of a
second: a small camera, short durations, a coarse ``dt``), breaks it with the strategies of
tests/cli/test_fuzz.py (a key dropped or added, a wrong type, NaN, ±inf, a huge, tiny or
negative number, an empty list, a wrong shape; YAML or JSON, sometimes damaged) and runs the
command in-process. The contract (docs/file-formats.md: bad input is "one line on stderr and
exits with status 2"; a run that did not do what was asked exits 1 under ``--strict``):

- no traceback, and no "internal error" (exit 1 is allowed only for an honest failure);
- the status is 0, 1 or 2; on exit 2 stderr is exactly one line
  ``contactmech <command>: error: ...``.

Examples are few (derandomised, no deadline: the profile ``fuzz`` of test_fuzz.py) to keep the
suite's time; ``CONTACTMECH_FUZZ=long`` or ``CONTACTMECH_FUZZ_EXAMPLES=N`` run more by hand.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import os
import re
import shutil
import warnings
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import cli

_SPEC = importlib.util.spec_from_file_location(
    "fuzz_core", Path(__file__).resolve().with_name("test_fuzz.py")
)
assert _SPEC is not None and _SPEC.loader is not None
fuzz = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(fuzz)

EXAMPLES = resources.files("contactmech") / "examples"
EXAMPLES_PER_TARGET = 6
#: Fewer examples for the targets whose valid runs take longest (a render, a plan replay).
FEWER = {"perceive": 2, "plan-task": 3, "push-mpc": 4, "identify": 4}
ERROR_LINE = re.compile(r"^contactmech [a-z-]+: error: \S")


def _example(name: str, **changes: Any) -> dict[str, Any]:
    doc: dict[str, Any] = yaml.safe_load((EXAMPLES / name).read_text(encoding="utf-8"))
    doc.update(changes)
    return doc


def _perceive() -> dict[str, Any]:
    doc = _example("perceive_table.yaml")
    doc["camera"].update(width=24, height=18, fx=20)
    return doc


def _scene(name: str) -> dict[str, Any]:
    return _example(name, duration=0.004)


def _plan(name: str, **changes: Any) -> dict[str, Any]:
    return _example(name, **changes)


MPC = _example("push_mpc_line.yaml", duration=0.2)
TARGETS: dict[str, tuple[list[str], list[dict[str, Any]]]] = {
    "perceive": (["perceive"], [_perceive()]),
    "identify": (
        ["identify"],
        [
            _example(f"identify_{name}.yaml")
            for name in ("friction", "limit_surface", "inertia", "articulation")
        ],
    ),
    "track": (["track"], [_example("track_line.yaml", task="mpc_base.yaml", duration=0.2)]),
    "plan-task": (["plan-task"], [_example("plan_task_push_grasp.yaml")]),
    "dmp": (["dmp"], [_example("dmp_reach.yaml", dt=0.02)]),
    "push-mpc": (
        ["push-mpc"],
        [MPC, _example("push_mpc_to_pose.yaml", duration=0.2)],
    ),
    "plan": (
        ["plan"],
        [
            _plan("plan_balance.yaml"),
            _plan("plan_pivot.yaml"),
            _plan("plan_pivot_finger.yaml"),
            _plan("plan_trajopt_point_mass.yaml", knots=6),
            _plan("push_plan.yaml"),
            _plan("grasp_object.yaml", problem="grasp"),
        ],
    ),
    "simulate-3d": (
        ["simulate"],
        [_scene("scene3d_rolling_sphere.yaml"), _scene("scene3d_two_finger_lift.yaml")],
    ),
    "simulate-sensors": (["simulate"], [_scene("scene_sensors.yaml")]),
}
SWEEPS = [
    {"samples": 2, "seed": 0, "vary": {"box.mu": {"uniform": [0.2, 0.8]}}},
    {"vary": {"box.position[0]": {"normal": [0.0, 0.01]}, "timestep": [0.001, 0.002]}},
]


def targeted(name: str) -> settings:
    """The ``fuzz`` profile with :data:`EXAMPLES_PER_TARGET` examples, or :data:`FEWER` (by
    hand: test_fuzz.py's counts)."""
    if fuzz.LONG or os.environ.get("CONTACTMECH_FUZZ_EXAMPLES"):
        return fuzz.profile("grasp")
    count = FEWER.get(name, EXAMPLES_PER_TARGET)
    return settings(settings.get_profile("fuzz"), max_examples=count)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with every shipped example (the files name their CSVs and objects)."""
    path = tmp_path_factory.mktemp("fuzz_commands")
    for entry in EXAMPLES.iterdir():
        if entry.is_file():
            with resources.as_file(entry) as source:
                shutil.copy(source, path / entry.name)
    (path / "mpc_base.yaml").write_text(yaml.safe_dump(MPC), encoding="utf-8")
    (path / "scene_base.yaml").write_text(
        yaml.safe_dump(_scene("scene_sensors.yaml")), encoding="utf-8"
    )
    return path


def check(argv: list[str]) -> None:
    """The contract of the module docstring for one run."""
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = cli.main(argv)
    text = err.getvalue()
    assert status in (0, 1, 2), (argv, status, text)
    assert "Traceback" not in text and "internal error" not in text, (argv, text)
    if status == 2:
        lines = text.splitlines()
        assert len(lines) == 1 and ERROR_LINE.match(lines[0]), (argv, text)


def _target(name: str) -> Any:
    command, bases = TARGETS[name]

    @targeted(name)
    @given(case=fuzz.broken_file(bases))
    def run(folder: Path, case: tuple[str, bytes, Any]) -> None:
        suffix, raw, _ = case
        check([*command, fuzz._write(folder, "broken", suffix, raw)])

    run.__name__ = f"test_fuzz_{name.replace('-', '_')}"
    return run


test_fuzz_perceive = _target("perceive")
test_fuzz_identify = _target("identify")
test_fuzz_track = _target("track")
test_fuzz_plan_task = _target("plan-task")
test_fuzz_dmp = _target("dmp")
test_fuzz_push_mpc = _target("push-mpc")
test_fuzz_plan = _target("plan")
test_fuzz_simulate_3d = _target("simulate-3d")
test_fuzz_simulate_sensors = _target("simulate-sensors")


@targeted("sweep")
@given(case=fuzz.broken_file(SWEEPS))
def test_fuzz_sweep(folder: Path, case: tuple[str, bytes, Any]) -> None:
    suffix, raw, _ = case
    sweep = fuzz._write(folder, "sweep", suffix, raw)
    out = folder / "runs.parquet"
    scene = str(folder / "scene_base.yaml")
    check(["simulate", scene, "--sweep", sweep, "--out", str(out), "--scheduler", "synchronous"])


@targeted("learn-grasp")
@given(raw=st.binary(max_size=64), suffix=st.sampled_from([".parquet", ".yaml", ""]))
def test_fuzz_learn_grasp(folder: Path, raw: bytes, suffix: str) -> None:
    dataset = fuzz._write(folder, "dataset", suffix, raw)
    check(["learn-grasp", dataset, "--out", str(folder / "model.json")])
