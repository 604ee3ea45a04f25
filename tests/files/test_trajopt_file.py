"""Plan files with ``problem: trajopt`` (docs/file-formats.md): schema, defaults, errors."""

from __future__ import annotations

import importlib.resources

import pytest

from contactmech.errors import InputError
from contactmech.files.plan_file import load_plan, plan_from_data
from contactmech.files.trajopt_file import TrajoptPlan
from contactmech.planning import PointMassProblem, PushProblem
from contactmech.planning.complementarity import EPSILONS

EXAMPLES = importlib.resources.files("contactmech") / "examples"


@pytest.mark.parametrize(
    ("name", "cls"),
    [("plan_trajopt_point_mass.yaml", PointMassProblem), ("plan_trajopt_push.yaml", PushProblem)],
)
def test_shipped_examples_are_the_issues_problems(name: str, cls: type) -> None:
    with importlib.resources.as_file(EXAMPLES / name) as path:
        plan = load_plan(path)
    assert isinstance(plan, TrajoptPlan) and isinstance(plan.setup, cls)
    assert plan.setup == cls(knots=plan.setup.knots)  # the examples' numbers are the defaults
    assert plan.epsilons == EPSILONS


def test_defaults_and_overrides() -> None:
    plan = plan_from_data({"problem": "trajopt", "model": "push_box", "goal": 0.2, "knots": 30})
    assert isinstance(plan, TrajoptPlan)
    assert plan.setup == PushProblem(goal=0.2, knots=30)
    assert plan.name == "push box"
    plan = plan_from_data(
        {"problem": "trajopt", "model": "point_mass", "epsilons": [1e-3, 1e-6], "name": "pm"}
    )
    assert isinstance(plan, TrajoptPlan) and plan.epsilons == (1e-3, 1e-6) and plan.name == "pm"


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"model": "juggle"}, "field 'model'"),
        ({"model": None}, "field 'model'"),
        ({"box_size": 0.2}, "field 'box_size': unknown key"),
        ({"mu": -0.3}, "field 'mu'"),
        ({"mass": float("nan")}, "field 'mass'"),
        ({"knots": 2.5}, "field 'knots': must be an integer"),
        ({"knots": 1}, "field 'knots'"),
        ({"knots": 100000}, "field 'knots'"),
        ({"duration": "long"}, "field 'duration'"),
        ({"epsilons": []}, "field 'epsilons'"),
        ({"epsilons": [1e-6, 1e-3]}, "decreasing"),
        ({"epsilons": [0.0]}, "field 'epsilons'"),
        ({"name": ""}, "field 'name'"),
    ],
)
def test_bad_values_name_the_file_and_field(change: dict, needle: str) -> None:
    data = {"problem": "trajopt", "model": "point_mass", **change}
    with pytest.raises(InputError) as exc:
        plan_from_data(data, source="plan.yaml")
    assert needle in str(exc.value) and "plan.yaml" in str(exc.value)
