"""A pusher-slider tracking task and its closed-loop run: the domain object a push-MPC file
describes (:mod:`contactmech.files.push_mpc_file` reads it), the reference it names (a line, a
figure-eight or a push plan) and :func:`run_push_mpc`, which builds the reference and runs
:func:`~contactmech.control.push.loop.track_push` (Hogan & Rodriguez 2016; docs/file-formats.md,
"Push-MPC files"; tests/cli/test_push_mpc_cli.py).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.control.push.loop import PushTracking, check_reference, track_push
from contactmech.control.push.mpc import MPCSettings
from contactmech.control.push.reference import (
    Figure8Reference,
    LineReference,
    PushReference,
    SampledReference,
)
from contactmech.dynamics.sensors import ForceTorqueSensor
from contactmech.errors import InputError
from contactmech.pushing.limit_surface import LimitSurface
from contactmech.pushing.pusher_sensing import pusher_readings
from contactmech.pushing.pusher_slider import FACE_NORMALS, PusherSlider
from contactmech.pushing.support import SupportRegion

__all__ = ["PushMPCProblem", "control_steps", "plan_reference", "run_push_mpc"]


@dataclass(frozen=True, eq=False, kw_only=True)
class PushMPCProblem:
    """A pusher-slider tracking task, as a push-MPC file describes it
    (:mod:`contactmech.files.push_mpc_file` reads one).

    ``model``: the controller's :class:`~contactmech.pushing.pusher_slider.PusherSlider`
    (ellipsoid); ``plant``: the plant's limit surface; ``reference_spec``: the file's
    ``reference`` mapping (validated); ``initial_offset`` ``(4,)``; ``noise`` ``(3,)``;
    ``sensors``: force/torque sensors on the pusher, read on the plant
    (:mod:`~contactmech.pushing.pusher_sensing`).
    """

    source: str
    shape: SupportRegion
    model: PusherSlider
    plant: LimitSurface
    reference_spec: dict[str, Any]
    initial_offset: np.ndarray
    settings: MPCSettings
    duration: float
    noise: np.ndarray
    seed: int
    sensors: tuple[ForceTorqueSensor, ...] = ()

    def reference(self) -> PushReference:
        """The :class:`~contactmech.control.push.reference.PushReference` of the file."""
        spec = self.reference_spec
        if spec["type"] == "line":
            return LineReference(self.model, spec["speed"], spec["heading"])
        if spec["type"] == "figure8":
            return Figure8Reference(self.model, spec["radius"], spec["speed"], spec["heading"])
        return plan_reference(self, spec["goal"])


def plan_reference(problem: PushMPCProblem, goal: list[float]) -> SampledReference:
    """``plan_push`` from the origin pose to ``goal`` on the file's face (sticking only)."""
    from contactmech.contact import Contact
    from contactmech.planning import plan_push
    from contactmech.pushing.report import PushSetup

    face = problem.model.face
    if face.name not in FACE_NORMALS:
        raise InputError("face", face.name, "a plan reference needs a named face", problem.source)
    setup = PushSetup(
        problem.shape,
        problem.plant,
        (Contact(point=face.point(0.0), normal=face.normal, mu=problem.model.mu),),
        velocity=np.array([0.05, 0.0]),
        name=problem.source,
    )
    plan = plan_push(setup, [0.0, 0.0, 0.0], goal, faces=[face.name], dt=problem.settings.dt)
    if not plan.success:
        raise InputError(
            "goal",
            goal,
            f"the planner found no plan on face {face.name}: {plan.message}",
            problem.source,
        )
    return SampledReference(plan.times, plan.states, plan.inputs, goal=tuple(goal))


def run_push_mpc(
    problem: PushMPCProblem, on_step: Callable[[int], None] | None = None
) -> tuple[PushReference, PushTracking]:
    """Build the reference and run the closed loop of a file: ``(reference, run)``.

    A reference the pusher bounds make impossible (:func:`~contactmech.control.push.loop.
    check_reference`) is an :class:`InputError` naming the file and ``reference``.
    """
    reference = problem.reference()
    try:
        check_reference(problem.model, reference, problem.settings, problem.duration)
    except InputError as exc:
        raise InputError(exc.field, exc.value, exc.reason, problem.source) from None
    run = track_push(
        problem.model,
        problem.plant,
        problem.shape,
        reference,
        duration=problem.duration,
        settings=problem.settings,
        initial_offset=problem.initial_offset,
        noise=problem.noise,
        seed=problem.seed,
        on_step=on_step,
    )
    if problem.sensors:  # the pusher moves in face coordinates: its axes are the slider's
        pushers = run.pusher[:, None, :]
        steps = len(run.twists)
        readings = pusher_readings(problem.sensors, problem.plant, run.states[:, :3],
                                   run.twists, pushers, run.states[:steps, 2])  # fmt: skip
        run = dataclasses.replace(run, sensors=readings)
    return reference, run


def control_steps(problem: PushMPCProblem) -> int:
    """Number of control steps of the file's run (for a progress bar)."""
    return math.ceil(problem.duration / problem.settings.dt - 1e-9)
