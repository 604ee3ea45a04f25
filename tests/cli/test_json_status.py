"""Every command says whether it worked, and refuses an output it cannot write before working.

Each subcommand of ``contactmech.cli.SUBCOMMANDS``
with ``--json`` prints ``status`` (a string) and ``success`` (a bool) at the top level of its
document, and the planners take ``--strict`` (exit 1 when the answer is not a success).

The rule is the library's (docs/file-formats.md; ``contactmech.result``): a solver, planner
or run that did not do what was asked says so in ``--json`` and through ``--strict``.
:data:`RUNS` holds one small valid run per subcommand; a command without ``--json`` is in
:data:`NO_JSON`. A subcommand added to the registry and to neither fails
:func:`test_every_subcommand_is_covered`, so the audit cannot fall behind the registry.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from importlib import resources
from pathlib import Path

import pytest
import yaml

from contactmech import cli

EXAMPLES = Path(str(resources.files("contactmech") / "examples"))

#: Commands without ``--json`` (the demo writes an HTML report and summary.json).
NO_JSON = {"demo"}


def _ex(name: str) -> str:
    return str(EXAMPLES / name)


def _small(name: str, folder: Path) -> str:
    """The shipped example ``name`` with its :data:`SMALL` changes (a shorter run, a smaller
    camera), written into ``folder``; the files it names stay those of the examples."""
    data = yaml.safe_load((EXAMPLES / name).read_text())
    data.update(SMALL[name])
    for item in data.get("objects", []):
        item["file"] = _ex(item["file"])
    if "task" in data:
        data["task"] = _ex(data["task"])
    path = folder / name
    path.write_text(yaml.safe_dump(data))
    return str(path)


#: One small, valid run per subcommand (``{tmp}`` is a temporary folder, ``{small:NAME}`` a
#: shrunken example of :data:`SMALL`).
RUNS: dict[str, list[str]] = {
    "grasp": ["grasp", _ex("grasps.yaml")],
    "plan-grasp": ["plan-grasp", _ex("object_box.yaml"), "--samples", "40"],
    "push": ["push", _ex("push_line.yaml")],
    "simulate": ["simulate", _ex("scene_slide_bounce.yaml"), "--duration", "0.01"],
    "lcp": ["lcp", _ex("lcp_murty.dat")],
    "plan": ["plan", _ex("plan_balance.yaml")],
    "dmp": ["dmp", _ex("dmp_reach.yaml")],
    "grasp-dataset": [
        "grasp-dataset",
        _ex("object_box.yaml"),
        _ex("object_l_shape.yaml"),
        "--out",
        "{tmp}/grasps.parquet",
        "--grasps-per-object",
        "40",
        "--scheduler",
        "synchronous",
    ],
    "learn-grasp": [
        "learn-grasp",
        "{tmp}/grasps.parquet",
        "--out",
        "{tmp}/model.pkl",
        "--samples",
        "3",
    ],
    "plan-push": ["plan-push", _ex("push_plan.yaml")],
    "plan-task": ["plan-task", _ex("plan_task_push_grasp.yaml")],
    "push-mpc": ["push-mpc", "{small:push_mpc_line.yaml}"],
    "identify": ["identify", _ex("identify_friction.yaml")],
    "perceive": ["perceive", "{small:perceive_table.yaml}"],
    "track": ["track", "{small:track_line.yaml}"],
}

#: The changes that make an example quick (a sixteenth of the camera's pixels, one object,
#: short runs).
SMALL = {
    "push_mpc_line.yaml": {"duration": 1.0},
    "track_line.yaml": {"duration": 1.0, "vision": {"sigma": [0.002, 0.002, 0.035], "rate": 11}},
    "perceive_table.yaml": {
        "camera": {
            "fx": 131.25,
            "width": 160,
            "height": 120,
            "position": [0.55, 0.05, 0.5],
            "look_at": [0.0, 0.0, 0.0],
            "up": [0, 0, 1],
        },
        "objects": [{"file": "object_box.yaml", "thickness": 0.04, "position": [0, 0, 0.02]}],
    },
}


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.main(argv)
    return status, out.getvalue(), err.getvalue()


def test_every_subcommand_is_covered() -> None:
    assert set(RUNS) | NO_JSON == set(cli.SUBCOMMANDS)
    assert not set(RUNS) & NO_JSON
    for name in NO_JSON:
        with pytest.raises(SystemExit):
            _run([name, "--json"])  # really has no --json


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One folder for the module, holding the table learn-grasp reads (grasp-dataset's run
    of :data:`RUNS`, made here so that the tests need no order)."""
    path = tmp_path_factory.mktemp("json-status")
    status, _, err = _run([a.replace("{tmp}", str(path)) for a in RUNS["grasp-dataset"]])
    assert status == 0, err
    return path


@pytest.mark.parametrize("name", list(RUNS))
def test_json_has_status_and_success(name: str, folder: Path) -> None:
    argv = [_argument(a, folder) for a in RUNS[name]] + ["--json"]
    status, out, err = _run(argv)
    assert status == 0, err
    doc = json.loads(out)
    assert isinstance(doc.get("status"), str), sorted(doc)
    assert isinstance(doc.get("success"), bool), sorted(doc)


def _argument(text: str, folder: Path) -> str:
    if text.startswith("{small:"):
        return _small(text[len("{small:") : -1], folder)
    return text.replace("{tmp}", str(folder))


def _write(path: Path, data: dict) -> str:
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_strict_fails_a_plan_that_did_not_work(tmp_path: Path) -> None:
    """Three planners whose answer here is not a success: plan-grasp with frictionless jaws
    (two frictionless contacts never close: Murray, Li & Sastry 1994, §5.4), plan with a
    point mass that a 10 N force cannot move (1e8 kg against mu m g = 3e8 N) and plan-push
    to a goal inside an obstacle. Without --strict each exits 0 and says so in --json."""
    obj = _ex("object_box.yaml")
    heavy = _write(
        tmp_path / "heavy.yaml",
        {"problem": "trajopt", "model": "point_mass", "mass": 1e8, "knots": 10},
    )
    push = yaml.safe_load(Path(_ex("push_plan.yaml")).read_text())
    push["obstacles"] = [{"type": "circle", "center": list(push["goal"][:2]), "radius": 0.2}]
    blocked = _write(tmp_path / "blocked.yaml", push)
    for argv in (
        ["plan-grasp", obj, "--mu", "0", "--samples", "30"],
        ["plan", heavy],
        ["plan-push", blocked],
    ):
        status, out, err = _run([*argv, "--json"])
        if status == 2:  # the file was refused: the case needs another construction
            pytest.fail(err)
        doc = json.loads(out)
        assert status == 0 and doc["success"] is False, (argv, doc["status"])
        status, _, err = _run([*argv, "--strict"])
        assert status == 1, (argv, err)
    ok, _, _ = _run(["plan-grasp", obj, "--samples", "30", "--strict"])
    assert ok == 0


#: Output flags of the registry's parsers, each with a file name of its kind.
OUTPUTS = {"--plot": "x.png", "--animate": "x.gif", "--csv": "x.csv", "--out": "x.out"}
#: Outputs that are another mode's (refused with their own one-line message).
OTHER_MODE = {("grasp", "--out"), ("simulate", "--out")}


def _output_flags(name: str) -> list[str]:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return [o for a in sub.choices[name]._actions for o in a.option_strings if o in OUTPUTS]


@pytest.mark.parametrize("name", list(RUNS))
def test_an_unwritable_output_is_refused_before_any_work(name: str, folder: Path) -> None:
    """Every output flag of every command (walking the registry), given a path under a
    regular file (so no folder can be made, even as root): exit 2, one line on stderr
    naming the path, nothing printed, nothing written."""
    blocker = folder / "a-file"
    blocker.write_text("")
    for flag in _output_flags(name):
        if (name, flag) in OTHER_MODE:
            continue
        argv = [_argument(a, folder) for a in RUNS[name]]
        if flag == "--out" and flag in argv:
            argv = argv[: argv.index(flag)] + argv[argv.index(flag) + 2 :]
        target = blocker / OUTPUTS[flag]
        status, out, err = _run([*argv, flag, str(target)])
        assert status == 2 and out == "", (name, flag, out)
        assert err.count("\n") == 1 and str(blocker) in err, (name, flag, err)
        assert not target.exists()
