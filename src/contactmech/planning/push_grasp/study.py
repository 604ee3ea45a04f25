"""Monte Carlo capture rates of a push–grasp plan: the direct grasp and the push-grasp on the
same seeded poses of the uncertainty region, beside the direct grasp's closed form.

:func:`capture_study` draws ``samples`` poses uniform in the problem's uncertainty box about
the pose the plan grasps from (the start, or the push's goal), replays the direct grasp along
the plan's grasp axis (:func:`~.capture.direct_captures`) and, when the plan sweeps, the
push-grasp (:func:`~.capture.sweep_captures`) on each, and reports the rates. A rate ``p̂`` of
``n`` independent samples has the binomial standard error ``sqrt(p (1 − p) / n)``: the
direct rate should lie within a few of them of the closed form
(:func:`~.gripper.direct_capture_fraction`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contactmech.errors import InputError
from contactmech.planning.push_grasp.capture import direct_captures, sweep_captures
from contactmech.planning.push_grasp.gripper import grasp_depth, to_world
from contactmech.planning.push_grasp.plan import (
    PushGraspProblem,
    TaskPlan,
    TaskStrategy,
    region_samples,
)
from contactmech.validation import positive_int

__all__ = ["CaptureStudy", "capture_study"]


@dataclass(frozen=True)
class CaptureStudy:
    """Capture of ``samples`` seeded poses: ``poses`` ``(N, 3)`` (world, centre of
    friction), ``direct`` and ``push_grasp`` ``(N,)`` (None when the plan does not sweep), the
    closed form ``predicted_direct`` (NaN where it does not apply) and the rates."""

    samples: int
    seed: int
    poses: np.ndarray
    direct: np.ndarray
    push_grasp: np.ndarray | None
    predicted_direct: float

    @property
    def direct_rate(self) -> float:
        """The fraction of samples the direct grasp captures."""
        return float(np.mean(self.direct))

    @property
    def push_grasp_rate(self) -> float:
        """The fraction the push-grasp captures (NaN without one)."""
        return math.nan if self.push_grasp is None else float(np.mean(self.push_grasp))

    @property
    def standard_error(self) -> float:
        """``sqrt(p (1 − p) / n)`` of the direct rate about the closed form."""
        p = self.predicted_direct
        return math.sqrt(p * (1.0 - p) / self.samples) if math.isfinite(p) else math.nan

    def to_dict(self) -> dict[str, float | int | None]:
        return {
            "samples": self.samples,
            "seed": self.seed,
            "direct_rate": self.direct_rate,
            "predicted_direct": self.predicted_direct,
            "push_grasp_rate": None if self.push_grasp is None else self.push_grasp_rate,
        }


def capture_study(
    problem: PushGraspProblem, plan: TaskPlan, samples: int = 1000, seed: int = 0
) -> CaptureStudy:
    """The capture rates of ``plan`` on ``samples`` seeded poses (module docstring)."""
    samples = positive_int(samples, "samples")
    if plan.axis is None:
        raise InputError("plan", plan.status.value, "has no grasp to study")
    g = problem.gripper
    ls = problem.setup.limit_surface
    expected = plan.push.goal if plan.push is not None else problem.pose
    center = np.array([*to_world(expected, ls.center), expected[2]])
    phi = float(plan.hand[2])
    depth = grasp_depth(g, plan.axis.half_size[1])
    hand = np.array([*to_world([center[0], center[1], phi], np.array([0.0, -depth])), phi])
    bounds = problem.uncertainty
    in_direct = region_samples(hand, center, bounds, samples, seed)
    verts = problem.vertices
    direct = direct_captures(g, verts, in_direct, square=float(center[2] - phi))
    swept = None
    if plan.strategy in (TaskStrategy.PUSH_GRASP, TaskStrategy.PUSH_THEN_PUSH_GRASP):
        in_sweep = region_samples(plan.hand_start, center, bounds, samples, seed)
        swept = sweep_captures(g, verts, ls.c, g.mu, in_sweep, plan.sweep).captured
    world = np.column_stack([to_world(hand, in_direct[:, :2]), in_direct[:, 2] + phi])
    return CaptureStudy(samples, seed, world, direct, swept, plan.predicted_direct)
