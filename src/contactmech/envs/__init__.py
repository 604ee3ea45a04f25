"""Gymnasium environments on contactmech's models, with the library's planners as experts.

Importing this package registers (Gymnasium's registry, ``gymnasium.make``):

* ``contactmech/PushToPose-v0``: :class:`~contactmech.envs.push_to_pose.PushToPoseEnv` with
  random goals, expert :class:`~contactmech.envs.push_expert.PushToPoseExpert`;
* ``contactmech/ArmPush-v0``: :class:`~contactmech.envs.arm_push.ArmPushEnv` (action
  ``"velocity"`` or ``"torque"``), expert :class:`~contactmech.envs.arm_expert.ArmPushExpert`;
* ``contactmech/PlanarGrasp-v0``: :class:`~contactmech.envs.planar_grasp.PlanarGraspEnv`,
  expert :class:`~contactmech.envs.grasp_expert.PlanarGraspExpert`.

Needs the ``envs`` extra (Gymnasium): ``pip install 'contactmech[envs]'``; ``import
contactmech`` does not import this package.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as exc:  # pragma: no cover - the extra is installed in the tests
    from contactmech.errors import MissingExtraError

    raise MissingExtraError("gymnasium", "envs", "contactmech.envs") from exc

from contactmech.envs.arm_expert import ArmPushExpert
from contactmech.envs.arm_push import ArmPushEnv
from contactmech.envs.evaluate import Evaluation, RandomPolicy, evaluate, rollout
from contactmech.envs.grasp_expert import PlanarGraspExpert
from contactmech.envs.planar_grasp import PlanarGraspEnv
from contactmech.envs.push_expert import PushToPoseExpert
from contactmech.envs.push_to_pose import PushToPoseEnv

__all__ = [
    "ENV_IDS",
    "ArmPushEnv",
    "ArmPushExpert",
    "Evaluation",
    "PlanarGraspEnv",
    "PlanarGraspExpert",
    "PushToPoseEnv",
    "PushToPoseExpert",
    "RandomPolicy",
    "evaluate",
    "rollout",
]

#: Each registered id, its entry point and its keyword defaults.
ENV_IDS: dict[str, tuple[str, dict[str, object]]] = {
    "contactmech/PushToPose-v0": (
        "contactmech.envs.push_to_pose:PushToPoseEnv",
        {"random_goals": True},
    ),
    "contactmech/ArmPush-v0": ("contactmech.envs.arm_push:ArmPushEnv", {}),
    "contactmech/PlanarGrasp-v0": ("contactmech.envs.planar_grasp:PlanarGraspEnv", {}),
}

for _id, (_entry, _kwargs) in ENV_IDS.items():
    if _id not in gymnasium.registry:
        # the environments pass check_env in the tests: no passive checker on every step
        gymnasium.register(
            id=_id, entry_point=_entry, kwargs=dict(_kwargs), disable_env_checker=True
        )
