"""The PlanarGrasp expert: the analytic grasp planner, from the observed polygon.

The polygon is read back from the observation (its distinct vertices, about the centroid);
:func:`~contactmech.grasp.synthesis.plan_grasps` samples ``samples`` antipodal parallel-jaw
grasps within the jaw's opening, keeps those in force closure and ranks them by the L1
Ferrari-Canny quality; the best one becomes the action: its midpoint (over the largest radius)
and its direction folded into ``[-π/2, π/2]``. On a convex polygon the jaws closing along that
line stop at the planned contacts. No force-closure grasp found: the action closes along the
x axis through the centroid.

>>> from contactmech.envs.planar_grasp import PlanarGraspEnv
>>> env = PlanarGraspEnv()
>>> obs, _ = env.reset(seed=3)
>>> _, reward, _, _, info = env.step(PlanarGraspExpert(env)(obs))
>>> info["force_closure"], reward > 0
(True, True)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from contactmech.grasp.objects import polygon_object
from contactmech.grasp.synthesis import plan_grasps

__all__ = ["PlanarGraspExpert", "observed_polygon"]


def observed_polygon(observation: Any) -> np.ndarray:
    """The distinct vertices ``(V, 2)`` of a PlanarGrasp observation (padding removed).

    >>> observed_polygon([0, 0, 1, 0, 0, 1, 0, 1]).tolist()
    [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
    """
    v = np.asarray(observation, dtype=float).reshape(-1, 2)
    keep = np.ones(len(v), dtype=bool)
    keep[1:] = np.any(v[1:] != v[:-1], axis=1)
    return v[keep]


class PlanarGraspExpert:
    """``policy(observation) -> action (3,)`` of a :class:`~contactmech.envs.planar_grasp.
    PlanarGraspEnv` (module docstring); ``samples`` and ``seed`` of the planner."""

    def __init__(self, env: Any, samples: int = 300, seed: int = 0) -> None:
        base = env.unwrapped
        self.mu = base.mu
        self.max_width = base.max_width
        self.samples = samples
        self.seed = seed

    def __call__(self, observation: Any) -> np.ndarray:
        """The planner's best grasp as an action."""
        obj = polygon_object(observed_polygon(observation))
        plan = plan_grasps(
            obj, mu=self.mu, max_width=self.max_width, top=1, samples=self.samples, seed=self.seed
        )
        if not plan.grasps:
            return np.zeros(3)
        p = plan.grasps[0].points
        r_max = float(np.max(np.linalg.norm(obj.vertices - obj.centroid, axis=1)))
        mid = (0.5 * (p[0] + p[1]) - obj.centroid) / r_max
        d = p[1] - p[0]
        phi = math.atan2(d[1], d[0])
        if phi > math.pi / 2:
            phi -= math.pi
        elif phi < -math.pi / 2:
            phi += math.pi
        return np.clip(np.array([mid[0], mid[1], phi / (math.pi / 2)]), -1.0, 1.0)
