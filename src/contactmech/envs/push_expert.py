"""The PushToPose expert: a push plan tracked by the family-of-modes MPC, from observations.

At reset the expert plans sticking pushes on the environment's face from the start to the
observed goal (:func:`~contactmech.planning.plan_push`, motion-cone primitives and Dubins-like
connections; Lynch & Mason 1996), in the start's slider frame, and tracks the plan with
:class:`~contactmech.control.push.mpc.FamilyOfModesMPC` (Hogan & Rodriguez, WAFR 2016) with
the scene's MPC settings. It needs only observations: with ``G`` the goal in the start frame
(the first observation) and ``e_k`` the observed goal in the slider frame, the slider's pose
in the start frame is ``G ∘ e_k⁻¹`` (the mechanics are invariant to rigid motions). If no plan
is found, it pushes straight at half the speed bound (its ``plan_status`` says so).

>>> from contactmech.envs.push_to_pose import PushToPoseEnv
>>> env = PushToPoseEnv()
>>> expert = PushToPoseExpert(env)
>>> obs, info = env.reset(seed=0)
>>> expert.reset(obs)
>>> expert.plan_status
'solved'
>>> action = expert(obs)
>>> bool(env.action_space.contains(action))
True
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from contactmech.contact import Contact
from contactmech.control.push.mpc import FamilyOfModesMPC
from contactmech.control.push.reference import SampledReference
from contactmech.planning.push.plan import plan_push
from contactmech.pushing.report import PushSetup

__all__ = ["PushToPoseExpert", "start_frame_pose"]


def start_frame_pose(goal0: np.ndarray, err: np.ndarray) -> np.ndarray:
    """The slider's pose ``G ∘ e⁻¹`` ``(3,)`` from the goal ``G`` ``(3,)`` in the start frame
    and the goal ``e`` ``(3,)`` in the slider frame.

    >>> start_frame_pose(np.array([0.2, 0.0, 0.0]), np.array([0.2, 0.0, 0.0])).round(12) + 0.0
    array([0., 0., 0.])
    """
    theta = goal0[2] - err[2]
    c, s = math.cos(theta), math.sin(theta)
    return np.array(
        [goal0[0] - (c * err[0] - s * err[1]), goal0[1] - (s * err[0] + c * err[1]), theta]
    )


class PushToPoseExpert:
    """The expert policy of a :class:`~contactmech.envs.push_to_pose.PushToPoseEnv`
    (module docstring): ``reset(observation)`` then ``policy(observation) -> action (2,)``."""

    def __init__(self, env: Any) -> None:
        base = env.unwrapped
        self.model = base.model
        self.settings = base.settings
        self.dt = base.dt
        self.v_max = self.settings.v_max
        face = self.model.face
        self.setup = PushSetup(
            base.problem.shape,
            base.problem.plant,
            (Contact(point=face.point(0.0), normal=face.normal, mu=self.model.mu),),
            velocity=np.array([0.5 * self.v_max, 0.0]),
            name="PushToPose expert",
        )
        self.plan_status = "none"
        self._mpc: FamilyOfModesMPC | None = None
        self._goal0 = np.zeros(3)
        self._t = 0

    def reset(self, observation: Any) -> None:
        """Plan from the first observation ``(e_x, e_y, e_θ, p_y)`` of an episode."""
        obs = np.asarray(observation, dtype=float)
        self._goal0 = obs[:3].copy()
        self._t = 0
        plan = plan_push(
            self.setup,
            [0.0, 0.0, 0.0],
            self._goal0,
            faces=[self.model.face.name],
            dt=self.dt,
            model="ellipsoid",
        )
        self.plan_status = str(plan.status)
        if not plan.success:
            self._mpc = None
            return
        ref = SampledReference(plan.times, plan.states, plan.inputs, goal=tuple(self._goal0))
        self._mpc = FamilyOfModesMPC(self.model, ref, self.settings)

    def __call__(self, observation: Any) -> np.ndarray:
        """The MPC's input ``(v_n, v_t)`` for ``observation`` ``(4,)``."""
        obs = np.asarray(observation, dtype=float)
        t = self._t * self.dt
        self._t += 1
        if self._mpc is None:
            return np.array([0.5 * self.v_max, 0.0])
        pose = start_frame_pose(self._goal0, obs[:3])
        return self._mpc.control(t, np.append(pose, obs[3])).u
