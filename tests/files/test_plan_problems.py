"""The one registry of plan problems (files/plan_problems.py): every problem is in every place
it must be — a reader with ``read_problem``, a handler with the solver, the report and the
figures ``contactmech plan`` calls, a shipped example that reads as that problem, a section of
docs/file-formats.md — and ``contactmech plan`` takes push and grasp problems too."""

from __future__ import annotations

import importlib
import importlib.resources
import json
import re
from pathlib import Path

import pytest

from contactmech.cli import SUBCOMMANDS
from contactmech.cli.plan import HANDLERS, JSON_FIELDS
from contactmech.errors import InputError
from contactmech.files.plan_file import PROBLEMS, load_plan, plan_from_data
from contactmech.files.plan_problems import PLAN_PROBLEMS

EXAMPLES = importlib.resources.files("contactmech") / "examples"
FORMATS = Path(__file__).resolve().parents[2] / "docs" / "file-formats.md"
HANDLER_API = ("solve", "format_result", "to_json", "write_plot", "write_animation", "ANIMATES")


@pytest.mark.parametrize("name", sorted(PLAN_PROBLEMS))
def test_every_problem_is_in_every_place(name: str) -> None:
    kind = PLAN_PROBLEMS[name]
    assert kind.name == name
    assert callable(importlib.import_module(kind.reader).read_problem)
    module, _, function = kind.planner.rpartition(".")
    assert function == f"plan_{name}", f"planner {kind.planner} is not named plan_{name}"
    assert callable(getattr(importlib.import_module(module), function))
    handler = importlib.import_module(kind.handler)
    missing = [attr for attr in HANDLER_API if not hasattr(handler, attr)]
    assert not missing, f"{kind.handler} lacks {missing}"
    with importlib.resources.as_file(EXAMPLES / kind.example) as path:
        problem = load_plan(path)
    assert problem.problem == name and isinstance(problem.name, str) and problem.name
    assert kind.command is None or kind.command in SUBCOMMANDS
    if FORMATS.is_file():  # a source checkout
        text = FORMATS.read_text(encoding="utf-8")
        assert re.search(rf"`?problem: {name}`?", text), f"docs/file-formats.md lacks {name}"


def test_the_derived_tables_are_columns_of_the_registry() -> None:
    assert PROBLEMS == {n: k.reader for n, k in PLAN_PROBLEMS.items()}
    assert HANDLERS == {n: k.handler for n, k in PLAN_PROBLEMS.items()}


def test_a_push_or_grasp_file_must_agree_with_its_problem_key() -> None:
    with pytest.raises(InputError, match="problem"):
        plan_from_data({"problem": "pivot", "shape": "disk", "radius": 0.04})
    from contactmech.files.object_file import parse_object
    from contactmech.files.push_plan_file import parse_push_plan

    with pytest.raises(InputError, match=r"'problem'.*must be grasp"):
        parse_object({"problem": "push", "shape": "disk", "radius": 0.04})
    with pytest.raises(InputError, match=r"'problem'.*must be push"):
        parse_push_plan({"problem": "grasp"})


def test_plan_takes_a_grasp_problem_with_plan_grasps_defaults(run_cli, tmp_path) -> None:
    """``contactmech plan`` on object_box.yaml (``problem: grasp``) ranks the grasps that
    ``plan-grasp`` ranks with its defaults, and prints the uniform ``--json`` fields."""
    with importlib.resources.as_file(EXAMPLES / "object_box.yaml") as path:
        status, out, err = run_cli("plan", str(path), "--json")
        assert status == 0, err
        plan = json.loads(out)
        status, out, err = run_cli("plan-grasp", str(path), "--json")
        assert status == 0, err
        alias = json.loads(out)
        status, _, err = run_cli("plan", str(path), "--animate", str(tmp_path / "x.gif"))
    assert list(plan)[: len(JSON_FIELDS)] == list(JSON_FIELDS)
    assert plan["problem"] == "grasp" and plan["success"] is True
    assert plan["grasps"] == alias["grasps"]
    assert plan["objective"] == alias["grasps"][0]["quality"]["ferrari_canny"]
    assert status == 2 and "--animate" in err


def test_plan_takes_a_push_problem(run_cli) -> None:
    """``contactmech plan`` on push_plan.yaml (``problem: push``) prints the uniform fields
    first, then plan-push's own; the poses are the plan's slider poses (the first three state
    entries) and the objective its cost."""
    with importlib.resources.as_file(EXAMPLES / "push_plan.yaml") as path:
        status, out, err = run_cli("plan", str(path), "--json")
    assert status == 0, err
    plan = json.loads(out)
    assert list(plan)[: len(JSON_FIELDS)] == list(JSON_FIELDS)
    assert plan["problem"] == "push" and plan["success"] is True
    assert plan["poses"] == [state[:3] for state in plan["states"]]
    assert plan["objective"] == plan["cost"] > 0
