"""Nominal trajectories for pushing control: a straight line, a figure-eight, a plan.

Each reference gives, at any time, the nominal state ``x*(t) = (x, y, θ, p_y)`` and the
nominal sticking input ``u*(t) = (v_n, v_t)`` of a :class:`~contactmech.pushing.pusher_slider.
PusherSlider`, consistent with its sticking dynamics (``ẋ* = f_stick(x*, u*)``).

Line and figure-eight are paths of the slider's *flat point* (Lynch & Mason 1996; Zhou & Mason
2017): with the contact at ``p_y = 0`` the body point ``F = c_f + d n``, ``d = -c²/ξ``, ahead of
the centre of friction has no sideways velocity, so under sticking it moves like a unicycle
whose heading is the face normal: ``θ = ψ - ∠n`` with ``ψ`` the path's heading, and a path of
speed ``V`` and curvature ``κ`` needs ``v_n = V``, ``ω = V κ``, ``v_t = ω (c² + ξ²)/ξ``. A
straight line's flat point and centre follow the same line; the figure-eight is two circles of
``radius`` traced by the flat point (the centre's path is the same figure shifted by up to
``d``, 2.6 cm for the 9 cm square). Both start with the slider frame's origin at the world
origin, heading along ``heading``; the figure-eight first turns left.

>>> from contactmech.pushing import box_support, limit_surface
>>> from contactmech.pushing.pusher_slider import pusher_slider
>>> box = box_support(0.09, 0.09)
>>> model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
>>> ref = LineReference(model, speed=0.05, heading=0.0)
>>> x, u = ref.at([0.0, 2.0])
>>> x[1].round(12).tolist(), (u[1] + 0.0).tolist()
([0.1, 0.0, 0.0, 0.0], [0.05, 0.0])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.pushing.pusher_slider import PusherSlider
from contactmech.validation import finite_array, finite_float, positive_float

__all__ = ["Figure8Reference", "LineReference", "PushReference", "SampledReference"]


class PushReference:
    """A nominal state and input at any time: :meth:`at` ``(K,) -> ((K, 4), (K, 2))``."""

    #: The ``reference.type`` of a push-mpc file.
    kind = ""

    def at(self, times: Any) -> tuple[np.ndarray, np.ndarray]:
        """Nominal states ``(K, 4)`` and inputs ``(K, 2)`` at ``times`` ``(K,)`` (s)."""
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        """The reference's parameters (JSON)."""
        return {"type": self.kind}


class _FlatPathReference(PushReference):
    """A reference traced by the model's flat point along a path of speed ``speed``."""

    def __init__(self, model: PusherSlider, speed: float, heading: float) -> None:
        self.model = model
        self.speed = positive_float(speed, "speed")
        self.heading = finite_float(heading, "heading")
        xi, c = model.xi, model.ls.c
        if not xi < 0:
            raise InputError("face", model.face.name, "the face must lie behind the centre")
        self._d = -(c * c) / xi
        n = model.face.normal
        self._angle_n = math.atan2(float(n[1]), float(n[0]))
        self._flat = model.ls.center + self._d * n  # the flat point, slider frame
        self._vt_per_omega = (c * c + xi * xi) / xi
        self._start = np.zeros(2)
        f0, psi0, _ = self._path(np.zeros(1))
        self._start = self._origin(f0, psi0)[0]

    def _path(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Flat-point positions ``(K, 2)``, headings ``(K,)``, curvatures ``(K,)`` at arc ``s``."""
        raise NotImplementedError

    def _origin(self, flat: np.ndarray, psi: np.ndarray) -> np.ndarray:
        theta = psi - self._angle_n
        co, si = np.cos(theta), np.sin(theta)
        fx, fy = self._flat
        return flat - np.column_stack([co * fx - si * fy, si * fx + co * fy]) - self._start

    def at(self, times: Any) -> tuple[np.ndarray, np.ndarray]:
        """Nominal states ``(K, 4)`` and sticking inputs ``(K, 2)`` at ``times`` ``(K,)``."""
        t = np.atleast_1d(finite_array(times, "times"))
        flat, psi, kappa = self._path(self.speed * t)
        states = np.column_stack([self._origin(flat, psi), psi - self._angle_n, np.zeros(len(t))])
        omega = self.speed * kappa
        inputs = np.column_stack([np.full(len(t), self.speed), omega * self._vt_per_omega])
        return states, inputs


class LineReference(_FlatPathReference):
    """A straight push at ``speed`` (m/s) along ``heading`` (rad, world)."""

    kind = "line"

    def _path(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = np.array([math.cos(self.heading), math.sin(self.heading)])
        return s[:, None] * d, np.full(len(s), self.heading), np.zeros(len(s))

    def describe(self) -> dict[str, Any]:
        """``{type: line, speed, heading}``."""
        return {"type": self.kind, "speed": self.speed, "heading": self.heading}


class Figure8Reference(_FlatPathReference):
    """Two circles of ``radius`` (m) at ``speed`` (m/s): left turn, then right; periodic.

    One loop takes ``period = 4 π radius / speed`` (37.7 s for 0.15 m at 0.05 m/s).
    """

    kind = "figure8"

    def __init__(
        self, model: PusherSlider, radius: float, speed: float, heading: float = 0.0
    ) -> None:
        self.radius = positive_float(radius, "radius")
        super().__init__(model, speed, heading)

    @property
    def period(self) -> float:
        """Time of one loop (s)."""
        return 4.0 * math.pi * self.radius / self.speed

    def _path(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = self.radius
        s = np.mod(s, 4.0 * math.pi * r)
        first = s < 2.0 * math.pi * r
        sign = np.where(first, 1.0, -1.0)  # left circle, then right circle
        alpha = np.where(first, s, s - 2.0 * math.pi * r) / r
        local = np.column_stack([r * np.sin(alpha), sign * r * (1.0 - np.cos(alpha))])
        co, si = math.cos(self.heading), math.sin(self.heading)
        flat = local @ np.array([[co, si], [-si, co]])
        # heading continuous through the crossing: α up to 2π, then back down to 0
        psi = np.where(first, alpha, 2.0 * math.pi - alpha)
        return flat, self.heading + psi, sign / r

    def describe(self) -> dict[str, Any]:
        """``{type: figure8, radius, speed, heading}``."""
        return {
            "type": self.kind,
            "radius": self.radius,
            "speed": self.speed,
            "heading": self.heading,
        }


@dataclass(frozen=True, eq=False)
class SampledReference(PushReference):
    """A reference from samples (a plan): ``times (T,)``, ``states (T, 4)``, ``inputs (T-1, 2)``.

    States are interpolated linearly, inputs held over each interval; after the last time the
    final state is held with zero input.
    """

    times: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    goal: tuple[float, ...] = ()
    kind = "plan"

    def __post_init__(self) -> None:
        t = finite_array(self.times, "times")
        x = finite_array(self.states, "states")
        u = finite_array(self.inputs, "inputs")
        if t.ndim != 1 or len(t) < 2 or np.any(np.diff(t) <= 0):
            raise InputError("times", t.shape, "must be at least two increasing times")
        if x.shape != (len(t), 4) or u.shape != (len(t) - 1, 2):
            raise InputError("states", x.shape, "must be (T, 4) with inputs (T - 1, 2)")
        object.__setattr__(self, "times", t - t[0])
        object.__setattr__(self, "states", x)
        object.__setattr__(self, "inputs", u)

    def at(self, times: Any) -> tuple[np.ndarray, np.ndarray]:
        """Interpolated states ``(K, 4)`` and held inputs ``(K, 2)``."""
        t = np.atleast_1d(finite_array(times, "times"))
        states = np.column_stack([np.interp(t, self.times, col) for col in self.states.T])
        k = np.searchsorted(self.times, t, side="right") - 1
        inputs = np.zeros((len(t), 2))
        inside = (k >= 0) & (k < len(self.inputs))
        inputs[inside] = self.inputs[k[inside]]
        return states, inputs

    def describe(self) -> dict[str, Any]:
        """``{type: plan, goal}``."""
        return {"type": self.kind, "goal": list(self.goal)}
