"""Every solver result speaks one vocabulary (the module docstring of :mod:`contactmech.result`).

Each result is a frozen, keyword-only dataclass with ``success`` (bool, from ``status``),
``status`` (a :class:`~contactmech.result.Status` whose members say whether they count as
success), ``message`` (str), ``iterations`` (int), ``residual`` and ``tolerance`` (float) and
``method`` (an enum). The result classes and status enums are found by walking the
subclasses of :class:`~contactmech.result.SolverResult` and :class:`~contactmech.result.Status`
after importing every module of the package, so a new one is checked without being listed.
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import math
import pkgutil
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import contactmech as cm
from contactmech import Contact, lcp
from contactmech.dynamics import (
    Body,
    PointMassResult,
    Shape,
    StaticGeometry,
    StepResult,
    StepSettings,
    StepStatus,
    Trajectory,
    point_mass,
    step,
)
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.files.push_file import PushProblem
from contactmech.grasp import (
    BATCH_STATUSES,
    BatchClosureResult,
    ClosureMethod,
    ClosureResult,
    ClosureStatus,
    Grasp,
    force_closure,
    force_closure_batch,
    form_closure,
)
from contactmech.grasp.objects import disk_object
from contactmech.grasp.quality import FerrariCannyResult, GraspQuality
from contactmech.grasp.quality_batch import BatchQualityResult
from contactmech.grasp.report import GraspReport
from contactmech.grasp.robust import RobustPlan, RobustQuality, rank_robust, robust_quality
from contactmech.grasp.synthesis import GraspPlan, GraspPlanStatus, plan_grasps
from contactmech.lcp import LCPAlgorithm, LCPResult, LCPStatus
from contactmech.planning import BalanceResult, static_balance
from contactmech.pushing import (
    ForcePushResult,
    PushReport,
    PushResult,
    PushTrajectory,
    SolveStatus,
    StablePushResult,
    TrajectoryStatus,
    TwistResult,
    box_support,
    force_push,
    limit_surface,
    push_twist,
    simulate_push,
    stable_pushing,
    twist_from_wrench,
)
from contactmech.pushing.trajectory import PushStep
from contactmech.result import (
    SHARED_STATUSES,
    BatchSolverResult,
    ResultStatus,
    SolverResult,
    Status,
    TextEnum,
)


def _import_everything() -> None:
    """Import every module of the package, so that every result class and status exists."""
    for info in pkgutil.walk_packages(cm.__path__, "contactmech."):
        if not info.name.endswith("__main__"):
            importlib.import_module(info.name)


def _subclasses(cls: type) -> list[type]:
    found: list[type] = []
    for sub in cls.__subclasses__():
        found += [sub, *_subclasses(sub)]
    return sorted(set(found), key=lambda c: (c.__module__, c.__qualname__))


_import_everything()
RESULT_CLASSES = [c for c in _subclasses(SolverResult) if c.__module__.startswith("contactmech")]
STATUS_ENUMS = [
    c
    for c in _subclasses(Status)
    if c.__module__.startswith("contactmech") and len(c)  # type: ignore[arg-type]
]

_SQUARE = Grasp(
    [
        Contact([1, 0.5], [-1, 0]),
        Contact([-1, -0.5], [1, 0]),
        Contact([-0.5, -1], [0, 1]),
        Contact([0.5, 1], [0, -1]),
    ]
)
_LS = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)
_LS_EXACT = limit_surface(box_support(0.09, 0.09), 0.35, 10.33, "exact")


def _step() -> StepResult:
    ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    puck = Body("p", Shape.circle(0.01), 1.0, position=[0, 0.01], velocity=[1, 0], mu=0.5)
    return step(
        [puck],
        [ground],
        StepSettings(0.01, (0.0, -9.81)),
        np.array([puck.pose]),
        np.array([puck.twist]),
    )


def _trajectory() -> Trajectory:
    ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05], velocity=[1, 0])
    return simulate(Scene((box,), (ground,), timestep=0.01, duration=0.03))


# One producer per solver result: (class, a call of its solver).
SOLVERS: dict[str, tuple[type, Callable[[], Any]]] = {
    "lcp": (LCPResult, lambda: lcp.solve([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])),
    "lcp_trivial": (LCPResult, lambda: lcp.solve([[2.0, 1.0], [1.0, 2.0]], [1.0, 1.0])),
    "lcp_pgs": (LCPResult, lambda: lcp.solve([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0], "pgs")),
    "form_closure": (ClosureResult, lambda: form_closure(_SQUARE)),
    "force_closure_exact": (ClosureResult, lambda: force_closure(_SQUARE, exact=True)),
    "twist": (TwistResult, lambda: twist_from_wrench(_LS_EXACT, [1.0, 0.5, 0.01])),
    "point_push": (
        PushResult,
        lambda: push_twist(_LS, [-0.045, 0.0], [1.0, 0.0], 0.3, [0.05, 0.01]),
    ),
    "force_push": (ForcePushResult, lambda: force_push(_LS, [-0.045, 0.0], [6.0, 0.0])),
    "stable_push": (
        StablePushResult,
        lambda: stable_pushing(
            _LS, [[-0.045, -0.02], [-0.045, 0.02]], [[1.0, 0.0], [1.0, 0.0]], 0.3, [0.05, 0, 0]
        ),
    ),
    "push_trajectory": (
        PushTrajectory,
        lambda: simulate_push(
            _LS, box_support(0.09, 0.09), [[-0.045, 0.0]], 0.3, [0.05, 0.0], 0.05, 0.01
        ),
    ),
    "point_mass": (PointMassResult, lambda: point_mass([1.0, 0.0], 1.0, 0.5, 0.0)),
    "step": (StepResult, _step),
    "simulation": (Trajectory, _trajectory),
    "ferrari_canny": (FerrariCannyResult, lambda: cm.ferrari_canny(_SQUARE)),
    "static_balance": (BalanceResult, lambda: static_balance(_SQUARE, [0.0, -10.0, 0.0])),
    "grasp_plan": (GraspPlan, lambda: plan_grasps(disk_object(0.03), samples=40, top=2)),
    "robust_plan": (
        RobustPlan,
        lambda: rank_robust(plan_grasps(disk_object(0.03), samples=40, top=2), 1, samples=8),
    ),
    "robust_quality": (RobustQuality, lambda: robust_quality(_SQUARE, samples=8)),
    "ferrari_canny_flat": (
        FerrariCannyResult,
        lambda: cm.ferrari_canny_from_wrenches([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
    ),
}

# Every frozen result (found by the walk) or report record: keyword-only.
KEYWORD_ONLY = sorted(
    {cls for cls in RESULT_CLASSES if dataclasses.is_dataclass(cls)}
    | {GraspReport, PushReport, PushProblem, PushStep, GraspQuality},
    key=lambda cls: cls.__name__,
)


def test_the_walk_finds_the_results_and_statuses() -> None:
    """The walk sees at least the classes that existed when it replaced the hand list."""
    listed = {cls for cls, _ in SOLVERS.values()} | {BatchClosureResult, BatchQualityResult}
    assert listed <= set(RESULT_CLASSES)
    assert {LCPStatus, ClosureStatus, SolveStatus, StepStatus, GraspPlanStatus} <= set(STATUS_ENUMS)


@pytest.mark.parametrize("cls", RESULT_CLASSES, ids=lambda cls: cls.__qualname__)
def test_every_result_class_has_the_core(cls: type) -> None:
    """A result class is a frozen dataclass with the seven core attributes; a class that is
    not a dataclass is a mixin base that concrete results derive from."""
    if not dataclasses.is_dataclass(cls):
        assert _subclasses(cls), f"{cls.__qualname__}: neither a dataclass nor a base"
        return
    for name in ("status", "message", "iterations", "residual", "tolerance", "method"):
        assert hasattr(cls, name) or name in {f.name for f in dataclasses.fields(cls)}, name
    assert isinstance(cls.__dict__.get("success", SolverResult.success), property)


@pytest.mark.parametrize("enum_cls", STATUS_ENUMS, ids=lambda e: e.__qualname__)
def test_shared_statuses_mean_one_thing(enum_cls: type[Status]) -> None:
    for member in enum_cls:
        shared = SHARED_STATUSES.get(member.name)
        if shared is not None:
            assert member.value == shared.value and member.success is shared.success
            assert member.meaning == shared.meaning
        else:
            assert member.success is (member.name in enum_cls.__answers__)


def test_every_status_enum_is_on_the_base() -> None:
    """No status enum of the package is outside the shared vocabulary."""
    stray = [
        f"{obj.__module__}.{obj.__qualname__}"
        for module in list(importlib.sys.modules.values())  # type: ignore[attr-defined]
        if getattr(module, "__name__", "").startswith("contactmech.")
        for obj in vars(module).values()
        if isinstance(obj, type)
        and issubclass(obj, enum.Enum)
        and obj.__name__.endswith("Status")
        and obj.__module__.startswith("contactmech")
        and not issubclass(obj, Status)
    ]
    assert stray == []


def test_a_shared_name_with_another_value_is_refused() -> None:
    with pytest.raises(TypeError, match="shared status SOLVED"):

        class Wrong(Status):
            SOLVED = "ok"

    with pytest.raises(TypeError, match="not own members"):

        class Claims(Status):
            FAILED = "failed"
            __answers__ = frozenset({"FAILED"})


def test_the_batch_core_is_per_problem() -> None:
    p = np.array([[[1, 0.5], [-1, -0.5], [-0.5, -1], [0.5, 1]]] * 2, dtype=float)
    n = np.array([[[-1, 0], [1, 0], [0, 1], [0, -1]]] * 2, dtype=float)
    for batch in (force_closure_batch(p, n, 0.0), cm.grasp.ferrari_canny_batch(p, n, 0.5)):
        assert isinstance(batch, BatchSolverResult) and isinstance(batch, SolverResult)
        assert batch.success.shape == batch.status.shape == (2,)
        assert batch.iterations.shape == batch.residual.shape == (2,)
        assert isinstance(batch.message, str) and "2 " in batch.message
        assert isinstance(batch.tolerance, float)


def test_a_plan_that_found_nothing_is_not_success() -> None:
    # frictionless two-finger grasps of a disk are never in force closure
    plan = plan_grasps(disk_object(0.03), mu=0.0, samples=20, top=2)
    assert plan.closed == 0 and plan.status is GraspPlanStatus.NOT_FOUND
    assert plan.success is False and "0 of 20" in plan.message


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_every_solver_result_has_the_core(name: str) -> None:
    cls, solve = SOLVERS[name]
    r = solve()
    assert type(r) is cls and isinstance(r, SolverResult)
    assert type(r.success) is bool and r.success is r.status.success
    assert isinstance(r.status, enum.Enum) and isinstance(r.status, ResultStatus)
    assert isinstance(r.method, enum.Enum)
    assert isinstance(r.message, str)
    assert type(r.iterations) is int and r.iterations >= 0
    assert isinstance(r.residual, float) and isinstance(r.tolerance, float)
    # the module's rule: a missing residual/tolerance is NaN, a present one is >= 0
    assert math.isnan(r.residual) or r.residual >= 0.0
    assert math.isnan(r.tolerance) or r.tolerance >= 0.0
    assert r.success  # each example is a solved case


@pytest.mark.parametrize("cls", KEYWORD_ONLY, ids=lambda cls: cls.__name__)
def test_results_are_frozen_keyword_only_dataclasses(cls: type) -> None:
    assert dataclasses.is_dataclass(cls)
    params = cls.__dataclass_params__  # type: ignore[attr-defined]
    assert params.frozen
    assert all(f.kw_only for f in dataclasses.fields(cls))
    n = len([f for f in dataclasses.fields(cls) if f.init])
    with pytest.raises(TypeError):
        cls(*([None] * n))


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_results_cannot_be_changed(name: str) -> None:
    r = SOLVERS[name][1]()
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.message = "changed"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        r.success = not r.success  # type: ignore[misc]


@pytest.mark.parametrize("enum_cls", STATUS_ENUMS, ids=lambda e: e.__qualname__)
def test_every_status_says_whether_it_is_success(enum_cls: type[enum.Enum]) -> None:
    flags = {member: member.success for member in enum_cls}  # type: ignore[attr-defined]
    assert all(type(flag) is bool for flag in flags.values())
    assert any(flags.values())  # some outcome is a success
    if len(flags) > 1:
        assert not all(flags.values())  # and some is not


def test_success_follows_the_status_vocabulary() -> None:
    """The flags chosen per family (module docstring of contactmech.result)."""
    assert [s for s in LCPStatus if s.success] == [LCPStatus.SOLVED]
    assert [s for s in SolveStatus if s.success] == [SolveStatus.SOLVED]
    assert [s for s in ClosureStatus if not s.success] == [ClosureStatus.SOLVER_FAILED]
    assert [s for s in TrajectoryStatus if not s.success] == [TrajectoryStatus.FAILED]
    assert [s for s in StepStatus if s.success] == [StepStatus.SOLVED]


def test_failures_report_success_false() -> None:
    # M = -I, q = (-1, -1): w = -z - 1 >= 0 needs z <= -1 < 0, so the LCP has no solution
    # and Lemke's method must end on a secondary ray
    r = lcp.solve([[-1.0, 0.0], [0.0, -1.0]], [-1.0, -1.0], "lemke")
    assert r.status is LCPStatus.RAY_TERMINATION and r.success is False
    # a zero wrench is degenerate: no twist, and no success
    t = twist_from_wrench(_LS, [0.0, 0.0, 0.0])
    assert t.status is SolveStatus.DEGENERATE and t.success is False


def test_a_not_closed_grasp_is_still_a_successful_answer() -> None:
    pinch = Grasp([Contact([-1, 0], [1, 0]), Contact([1, 0], [-1, 0])])  # frictionless
    r = force_closure(pinch)
    assert not r.closed and r.method == "rank" and r.success


def test_string_methods_stay_equal_to_their_old_names() -> None:
    r = lcp.solve([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
    assert r.method is LCPAlgorithm.LEMKE and r.method == "lemke"
    assert f"{r.method}" == "lemke" and f"{r.method:8s}" == "lemke   "
    assert r.as_dict()["method"] == "lemke" and type(r.as_dict()["method"]) is str
    c = form_closure(_SQUARE)
    assert c.method is ClosureMethod.LP and c.method == "lp" and str(c.method) == "lp"
    assert issubclass(ClosureMethod, TextEnum) and issubclass(LCPAlgorithm, str)


def test_batch_success_is_the_status_flag_per_grasp() -> None:
    p = np.array([[[1, 0.5], [-1, -0.5], [-0.5, -1], [0.5, 1]]] * 2, dtype=float)
    n = np.array([[[-1, 0], [1, 0], [0, 1], [0, -1]]] * 2, dtype=float)
    batch = force_closure_batch(p, n, 0.0)
    expected = [BATCH_STATUSES[int(code)].success for code in batch.status]
    assert batch.success.dtype == bool and batch.success.tolist() == expected
