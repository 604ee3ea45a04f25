"""Push–grasp task plans: how fast the capture replays run, and what the grasps capture.

Speed (``workloads``, group ``task``): seeded poses of the uncertainty region of
``examples/plan_task_push_grasp.yaml`` (±2 cm, ±15°) replayed per second by the batched
quasi-static push-grasp sweep and by the direct grasp's footprint test
(:mod:`contactmech.planning.push_grasp.capture`); no peer.

Fidelity (``fidelity``, group ``task``): on the same seeded poses, the direct grasp's capture
rate beside its closed form, each with its binomial standard error ``sqrt(p (1 − p) / n)``
(:func:`~contactmech.planning.push_grasp.gripper
.direct_capture_fraction`) and the push-grasp's rate (Dogar & Srinivasa 2010 ask for the
whole region). ``--quick`` uses 2,000 poses, the full run 20,000.
"""

from __future__ import annotations

import importlib.resources
import math
import time
from typing import Any

from benchmarks.workload import FidelityCheck, Measurement, Workload

__all__ = ["fidelity", "workloads"]

FILE = "plan_task_push_grasp.yaml"


def _plan() -> tuple[Any, Any]:
    from contactmech.files.push_grasp_file import load_push_grasp
    from contactmech.planning.push_grasp.plan import plan_push_grasp

    examples = importlib.resources.files("contactmech") / "examples"
    with importlib.resources.as_file(examples / FILE) as path:
        problem = load_push_grasp(path)
    return problem, plan_push_grasp(problem)


def _rate(samples: int) -> Measurement:
    from contactmech.planning.push_grasp.study import capture_study

    problem, plan = _plan()
    capture_study(problem, plan, 10, seed=0)  # warm
    start = time.perf_counter()
    study = capture_study(problem, plan, samples, seed=0)
    return Measurement(samples / (time.perf_counter() - start), study.push_grasp_rate)


def workloads(quick: bool) -> list[Workload]:
    """Capture replays per second (both grasps on each pose)."""
    samples = 2_000 if quick else 20_000
    return [
        Workload(
            group="task",
            name=f"push-grasp and direct-grasp capture replays, {samples} seeded poses",
            unit="poses/s",
            ours=lambda: _rate(samples),
            higher_is_better=True,
            note="batched quasi-static sweep and footprint test, one process",
        )
    ]


def fidelity(quick: bool) -> list[FidelityCheck]:
    """The capture rates on the seeded poses, and the closed form."""
    samples = 2_000 if quick else 20_000
    scenario = f"{FILE}, ±2 cm / ±15°, {samples} seeded poses"
    cache: dict[str, Any] = {}

    def study() -> Any:
        if "study" not in cache:
            from contactmech.planning.push_grasp.study import capture_study

            problem, plan = _plan()
            cache["study"] = capture_study(problem, plan, samples, seed=0)
        return cache["study"]

    def rates(p: float) -> dict[str, float]:
        return {"capture rate": p, "binomial standard error": math.sqrt(p * (1 - p) / samples)}

    def closed_form() -> dict[str, float]:
        return rates(study().predicted_direct)

    def direct() -> dict[str, float]:
        return rates(study().direct_rate)

    def sweep() -> dict[str, float]:
        return rates(study().push_grasp_rate)

    return [
        FidelityCheck(scenario, "direct grasp (closed form)", closed_form, group="task"),
        FidelityCheck(scenario, "direct grasp (Monte Carlo)", direct, group="task"),
        FidelityCheck(scenario, "push-grasp (quasi-static sweep)", sweep, group="task"),
    ]
