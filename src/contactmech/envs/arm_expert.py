"""The ArmPush expert: a task-space push controller on the end effector's velocity.

From the observation's end effector relative to the box ``d`` and goal error ``e_x``
(:mod:`~contactmech.envs.arm_push`), with the push point ``c = (−(w/2 + r), 0)`` relative to
the box (``w`` its width, ``r`` the tip's radius):

* ``v = K (c − d)`` brings the tip to the middle of the box's back face (a proportional
  task-space law, its speed capped at ``v_max``);
* once the tip is there (within ``align`` of ``c``), the push speed ``u = min(v_max,
  k_e e_x)`` along ``+x`` is added: the box, pushed through its centre line, slides without
  turning and slows as it nears the goal; at ``e_x <= 0`` the tip holds still and floor
  friction stops the box within a millimetre (``v² / (2 μ g)``).

Needs ``action="velocity"``.

>>> from contactmech.envs.arm_push import ArmPushEnv
>>> env = ArmPushEnv(duration=0.2)
>>> obs, _ = env.reset(seed=0)
>>> ArmPushExpert(env)(obs).shape
(2,)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import positive_float

__all__ = ["ArmPushExpert"]


class ArmPushExpert:
    """``policy(observation) -> action (2,)`` of an :class:`~contactmech.envs.arm_push.
    ArmPushEnv` (module docstring): ``gain`` ``K`` (1/s), ``push_gain`` ``k_e`` (1/s),
    ``align`` (m)."""

    def __init__(
        self, env: Any, gain: float = 8.0, push_gain: float = 4.0, align: float = 0.01
    ) -> None:
        base = env.unwrapped
        if base.action_type != "velocity":
            raise InputError("action", base.action_type, "the expert commands 'velocity'")
        self.v_max = float(base.v_max)
        self.target = np.array([-(base.half_width + base.tip_radius), 0.0])
        self.gain = positive_float(gain, "gain")
        self.push_gain = positive_float(push_gain, "push_gain")
        self.align = positive_float(align, "align")

    def __call__(self, observation: Any) -> np.ndarray:
        """The commanded end-effector velocity."""
        obs = np.asarray(observation, dtype=float)
        d, e_x = obs[4:6], float(obs[6])
        gap = self.target - d
        v = self.gain * gap
        if float(np.linalg.norm(gap)) <= self.align:
            v[0] += min(self.v_max, max(0.0, self.push_gain * e_x))
        speed = float(np.linalg.norm(v))
        if speed > self.v_max:
            v *= self.v_max / speed
        return v
