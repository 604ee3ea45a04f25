"""The one registry of plan problems: what a plan file's ``problem`` may name.

Each row, a :class:`PlanKind`, says where everything about one problem lives:

- ``reader``: the :mod:`contactmech.files` module whose ``read_problem(data, source)`` builds
  the problem object (with attributes ``problem``, the row's name, and ``name``) from a parsed
  plan document; :func:`contactmech.files.plan_file.plan_from_data` dispatches on it;
- ``planner``: the library function that plans it, always named ``plan_<problem>``
  (:func:`~contactmech.planning.balance.plan_balance`, ...), by its dotted path;
- ``handler``: the :mod:`contactmech.cli` module that solves, reports and draws it, as
  ``solve(problem)`` (the planner), ``format_result`` and ``to_json`` (the report: text and
  the ``--json`` fields), ``write_plot`` and ``write_animation`` (the figures) and
  ``ANIMATES``; ``contactmech plan`` dispatches on it;
- ``example``: the shipped example file (``problem:`` set) the tests solve;
- ``command``: the older subcommand of the same problem, kept as an alias of
  ``contactmech plan`` for it (``None`` if there is none).

Adding a problem is one planner, one reader, one handler and one row;
``tests/files/test_plan_problems.py`` checks that every row's modules have every piece and that
its example reads as that problem.
The modules are named by path (imported when used), so this table imports nothing and the
readers below the CLI can use it.

>>> sorted(PLAN_PROBLEMS)
['balance', 'grasp', 'pivot', 'push', 'push_grasp', 'trajopt']
>>> PLAN_PROBLEMS["push"].command
'plan-push'
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PLAN_PROBLEMS", "PlanKind"]


@dataclass(frozen=True)
class PlanKind:
    """One plan problem: its name, reader module, planner, handler module, example and alias."""

    name: str
    reader: str
    planner: str
    handler: str
    example: str
    command: str | None = None


#: Every problem a plan file may name, in the order ``contactmech plan --help`` lists them.
PLAN_PROBLEMS: dict[str, PlanKind] = {
    kind.name: kind
    for kind in (
        PlanKind(
            "balance",
            "contactmech.files.plan_balance",
            "contactmech.planning.balance.plan_balance",
            "contactmech.cli.plan_balance",
            "plan_balance.yaml",
        ),
        PlanKind(
            "pivot",
            "contactmech.files.plan_pivot",
            "contactmech.planning.pivot.plan_pivot",
            "contactmech.cli.plan_pivot",
            "plan_pivot.yaml",
        ),
        PlanKind(
            "trajopt",
            "contactmech.files.trajopt_file",
            "contactmech.planning.trajopt.plan_trajopt",
            "contactmech.cli.plan_trajopt",
            "plan_trajopt_point_mass.yaml",
        ),
        PlanKind(
            "push",
            "contactmech.files.push_plan_file",
            "contactmech.planning.push.plan.plan_push",
            "contactmech.cli.plan_push",
            "push_plan.yaml",
            "plan-push",
        ),
        PlanKind(
            "grasp",
            "contactmech.files.object_file",
            "contactmech.grasp.synthesis.plan_grasp",
            "contactmech.cli.plan_grasp",
            "object_box.yaml",
            "plan-grasp",
        ),
        PlanKind(
            "push_grasp",
            "contactmech.files.push_grasp_file",
            "contactmech.planning.push_grasp.plan.plan_push_grasp",
            "contactmech.cli.plan_task",
            "plan_task_wide_box.yaml",
            "plan-task",
        ),
    )
}
