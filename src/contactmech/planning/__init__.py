"""Planning through contact: balance, pivoting, trajectory optimisation and push planning.

Push planning has its own place, :mod:`contactmech.planning.push` (the planner, its motion
primitives, search and connections); its modules lived here in contactmech 0.1 as
``planning.push_plan``, ... and still import under those names (``MOVED``).

:func:`static_balance` finds the least wrench a robot applies, together with contact forces
inside their friction cones, that holds an object in static equilibrium. :func:`plan_pivot`
plans the forces and wrenches that pivot a block about a sticking corner along an arc
(quasi-dynamic), and :func:`replay_pivot` replays a plan's inputs in that model.
:func:`plan_push` plans sticking pushes that take a slider to a goal pose among obstacles.
:func:`contact_implicit_trajopt` (with :func:`trajopt_point_mass`, :func:`trajopt_push_box`)
optimises states, inputs and contact forces together through contact (Posa et al. 2014);
:func:`replay_push` replays a planned push in the time-stepping simulator.

Every problem of a plan file has a planner named ``plan_<problem>``: :func:`plan_balance`
(:func:`static_balance`), :func:`plan_pivot`, :func:`plan_trajopt`
(:func:`contact_implicit_trajopt`), :func:`plan_push` and
:func:`~contactmech.grasp.synthesis.plan_grasp` (:func:`~contactmech.grasp.synthesis.plan_grasps`).
"""

from __future__ import annotations

import importlib
import sys

from contactmech.planning.balance import (
    BalanceMethod,
    BalanceResult,
    BalanceStatus,
    plan_balance,
    static_balance,
)
from contactmech.planning.obstacles import CircleObstacle, PolygonObstacle
from contactmech.planning.pivot import (
    PivotMethod,
    PivotResult,
    PivotStatus,
    plan_pivot,
    solve_pivot,
)
from contactmech.planning.pivot_model import (
    PivotReplay,
    PivotSetup,
    PivotVariant,
    pivot_setup,
    replay_pivot,
)
from contactmech.planning.push.plan import PlanMethod, PushPlan, PushPlanStatus, plan_push
from contactmech.planning.trajopt import (
    PointMassProblem,
    PushBoxProblem,
    TrajoptResult,
    TrajoptStatus,
    contact_implicit_trajopt,
    plan_trajopt,
    trajopt_point_mass,
    trajopt_push_box,
)
from contactmech.planning.trajopt_models import PushProblem as PushProblem  # old name, kept
from contactmech.planning.trajopt_replay import push_replay_scene, replay_push

__all__ = [
    "BalanceMethod",
    "BalanceResult",
    "BalanceStatus",
    "CircleObstacle",
    "PivotMethod",
    "PivotReplay",
    "PivotResult",
    "PivotSetup",
    "PivotStatus",
    "PivotVariant",
    "PlanMethod",
    "PointMassProblem",
    "PolygonObstacle",
    "PushBoxProblem",
    "PushPlan",
    "PushPlanStatus",
    "TrajoptResult",
    "TrajoptStatus",
    "contact_implicit_trajopt",
    "pivot_setup",
    "plan_balance",
    "plan_pivot",
    "plan_push",
    "plan_trajopt",
    "push_replay_scene",
    "replay_pivot",
    "replay_push",
    "solve_pivot",
    "static_balance",
    "trajopt_point_mass",
    "trajopt_push_box",
]

#: The 0.1 module names and the push-planning module each now is (the same module object).
MOVED = {f"push_{name}": f"push.{name}" for name in ("plan", "primitives", "search", "connect")}
for _old, _new in MOVED.items():
    sys.modules[f"{__name__}.{_old}"] = importlib.import_module(f"{__name__}.{_new}")
