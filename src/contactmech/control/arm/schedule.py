"""Mode schedules: a sequence of controllers switched by contact events (the outline's
"hybrid systems control through mode schedules"; e.g. approach in position or impedance
control, switch to force control on contact, release after a time).

A :class:`ModeSchedule` holds :class:`Mode` objects ``(name, controller, until)`` and runs
them in order, starting with the first. At each call it first checks the active mode's
:class:`Until` condition on the measured state and, if it holds, switches to the next mode
(at most one switch per call) and records the switch; the last mode runs until the end.
The condition is met when *any* of its set fields holds:

- ``contact``: ``state.in_contact == contact`` (``true``: first contact; ``false``: release);
- ``force_above``: ``|f_c| >= force_above`` (N) for the measured contact force ``f_c``;
- ``duration``: at least ``duration`` seconds spent in this mode;
- ``time``: ``state.time >= time`` (s, absolute).

``switch_times`` lists the times of the switches and ``modes`` the names of the modes entered
(``modes[0]`` is the first mode, ``modes[k + 1]`` was entered at ``switch_times[k]``), so a
switch on ``contact`` reports the first controller call that measures contact: within one
controller period of the first contact. Both are reset when time goes backwards (a new run)
or by :meth:`ModeSchedule.reset`. The modes' controllers run at the schedule's ``period``.

>>> from contactmech.control.arm.joint_pd import JointPD
>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("one", links=(Link(1.0, 1.0),))
>>> hold = JointPD(arm, np.zeros(2), kp=1.0, kd=0.0)
>>> sched = ModeSchedule([Mode("free", hold, Until(contact=True)), Mode("touch", hold)])
>>> for t, touching in [(0.0, False), (0.1, False), (0.2, True), (0.3, True)]:
...     _ = sched(RobotState.measure(arm, t, [0.0], [0.0], in_contact=touching))
>>> sched.switch_times, sched.modes
([0.2], ['free', 'touch'])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.control.arm.base import (
    Controller,
    RobotState,
    controller_from_dict,
    register_controller,
)
from contactmech.dynamics.arm import PlanarArm
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_float, get_int
from contactmech.validation import finite_float

__all__ = ["Mode", "ModeSchedule", "Until"]


@dataclass(frozen=True)
class Until:
    """When to leave a mode: any set field that holds (module docstring)."""

    contact: bool | None = None
    force_above: float | None = None
    duration: float | None = None
    time: float | None = None

    def __post_init__(self) -> None:
        for name in ("force_above", "duration", "time"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, finite_float(value, name, low=0.0))
        if self.contact is not None and not isinstance(self.contact, bool):
            raise InputError("contact", self.contact, "must be true or false")

    def holds(self, state: RobotState, entered: float) -> bool:
        """Whether the condition holds at ``state`` for a mode entered at time ``entered``."""
        if self.contact is not None and state.in_contact == self.contact:
            return True
        if self.force_above is not None:
            if float(np.hypot(*state.contact_force)) >= self.force_above:
                return True
        if self.duration is not None and state.time - entered >= self.duration:
            return True
        return self.time is not None and state.time >= self.time


@dataclass(frozen=True)
class Mode:
    """A named controller and the condition that ends it (``None``: never)."""

    name: str
    controller: Controller
    until: Until | None = None


class ModeSchedule:
    """Run ``modes`` in order, switching when the active mode's ``until`` holds."""

    def __init__(self, modes: Sequence[Mode], period: int = 1) -> None:
        if not modes:
            raise InputError("modes", modes, "must list at least one mode")
        self.mode_list = tuple(modes)
        self.period = int(period)
        self.reset()

    def reset(self) -> None:
        """Back to the first mode; forget the switches; reset the modes' controllers."""
        self.active = 0
        self.entered = 0.0
        self.last_time: float | None = None
        self.switch_times: list[float] = []
        self.modes: list[str] = [self.mode_list[0].name]
        for mode in self.mode_list:
            reset = getattr(mode.controller, "reset", None)
            if callable(reset):
                reset()

    @property
    def mode(self) -> str:
        """The name of the active mode."""
        return self.mode_list[self.active].name

    def __call__(self, state: RobotState) -> np.ndarray:
        if self.last_time is not None and state.time < self.last_time:
            self.reset()
        if self.last_time is None:
            self.entered = state.time
        self.last_time = state.time
        until = self.mode_list[self.active].until
        if self.active + 1 < len(self.mode_list) and until is not None:
            if until.holds(state, self.entered):
                self.active += 1
                self.entered = state.time
                self.switch_times.append(state.time)
                self.modes.append(self.mode)
        return np.asarray(self.mode_list[self.active].controller(state))


def _until(data: Any, where: str) -> Until | None:
    if data is None:
        return None
    check_keys(data, ("contact", "force_above", "duration", "time"), where)
    contact = data.get("contact")
    if contact is not None and not isinstance(contact, bool):
        raise InputError("contact", contact, "must be true or false", where)
    values = {
        k: get_float(data, k, where, minimum=0.0)
        for k in ("force_above", "duration", "time")
        if data.get(k) is not None
    }
    if contact is None and not values:
        raise InputError(
            "until", dict(data), "must set contact, force_above, duration or time", where
        )
    return Until(contact=contact, **values)


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> ModeSchedule:
    check_keys(data, ("type", "modes", "period"), where, required=("modes",))
    entries = data["modes"]
    if not isinstance(entries, list) or not entries:
        raise InputError("modes", entries, "must be a non-empty list of modes", where)
    modes = []
    names: set[str] = set()
    for k, entry in enumerate(entries):
        here = f"{where}, mode {k}"
        check_keys(entry, ("name", "controller", "until"), here, required=("controller",))
        name = entry.get("name", f"mode {k}")
        if not isinstance(name, str) or not name or name in names:
            raise InputError(
                "name", name, "must be a non-empty string, unique in the schedule", here
            )
        names.add(name)
        sub = entry["controller"]
        if isinstance(sub, Mapping) and "period" in sub:
            raise InputError("period", sub["period"], "modes run at the schedule's period", here)
        if isinstance(sub, Mapping) and sub.get("type") == "schedule":
            raise InputError("type", "schedule", "schedules do not nest", here)
        controller = controller_from_dict(sub, arm, gravity, f"{here}, controller")
        modes.append(Mode(name, controller, _until(entry.get("until"), f"{here}, until")))
    period = get_int(data, "period", where, 1, minimum=1)
    for mode in modes:
        mode.controller.period = period
    return ModeSchedule(modes, period=period)


register_controller("schedule", _from_dict)
