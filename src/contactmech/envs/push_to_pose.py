"""``contactmech/PushToPose-v0``: push a slider to a goal pose with a point pusher on one face.

Physics: the pusher-slider model (:mod:`~contactmech.pushing.pusher_slider`; Lynch, Salisbury
& Mason 1992, Hogan & Rodriguez, WAFR 2016): the slider moves quasi-statically on its limit
surface, the pusher's contact sticks or slides along the face as the motion cone decides. With
``plant: ellipsoid`` (the default scene) each step is the compiled step
:func:`~contactmech.pushing.pusher_slider_kernels.pusher_slider_step_kernel` (``substeps``
Euler substeps per control period); with ``plant: exact`` it is the push simulator
(:func:`contactmech.pushing.simulate_push`) on the exact limit surface
(:func:`~contactmech.pushing.push_step`, about a hundred times slower).

* Scene: a push-mpc file (:mod:`~contactmech.files.push_mpc_file`): the slider, the pusher's
  face and ``mu``, ``plant``, ``initial_offset`` (the start ``(x, y, θ, p_y)``), ``duration``
  (the episode's time limit), ``noise`` (of the observed pose), ``mpc`` (the step ``h`` is its
  ``dt``; the action bound its ``v_max``; the expert's settings). A ``plan`` reference's goal
  is the goal; with ``random_goals`` (the registered default) each reset draws the goal
  ``(x, y, θ)`` uniformly from ``goal_region`` rows ``(low, high)``, relative to the start.
* Action ``(v_n, v_t)`` (m/s): the pusher's velocity in the face's frame ``(n, t)``, in
  ``[0, v_max] × [-v_max, v_max]``.
* Observation ``(e_x, e_y, e_θ, p_y)``: the goal pose in the slider frame (m, m, rad wrapped
  to ``[-π, π)``) and the contact's offset along the face (m).
* Reward: the decrease of ``Φ = |e_xy| + ρ |e_θ|`` (``ρ`` half the slider's size) divided by
  ``ρ``, plus 1 on success, minus 1 when the contact leaves the face.
* Termination: success when ``|e_xy| <= tolerance[0]`` and ``|e_θ| <= tolerance[1]`` (1 cm,
  5° by default); failure when ``p_y`` leaves the face. Truncation: the time limit.
* ``info``: ``state`` ``(4,)`` (world pose and ``p_y``), ``goal`` ``(3,)``, ``is_success``.
"""

from __future__ import annotations

import importlib.resources
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from contactmech.control.push.mpc import MPCSettings
from contactmech.errors import InputError
from contactmech.files.push_mpc_file import PushMPCProblem, load_push_mpc
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.pusher_slider_kernels import kernel_params, pusher_slider_step_kernel
from contactmech.pushing.trajectory import push_step
from contactmech.validation import finite_array, finite_float, positive_int

__all__ = ["DEFAULT_GOAL_REGION", "PushToPoseEnv", "default_push_problem", "relative_pose"]

#: Goals ``(x, y, θ)`` relative to the start: rows ``(low, high)`` (m, m, rad).
DEFAULT_GOAL_REGION = ((0.15, -0.06, -0.6), (0.30, 0.06, 0.6))
DEFAULT_FILE = "push_mpc_to_pose.yaml"


def default_push_problem() -> PushMPCProblem:
    """The scene of the shipped ``examples/push_mpc_to_pose.yaml``."""
    source = importlib.resources.files("contactmech") / "examples" / DEFAULT_FILE
    with importlib.resources.as_file(source) as path:
        return load_push_mpc(path)


def relative_pose(pose: np.ndarray, target: np.ndarray) -> np.ndarray:
    """``target`` ``(3,)`` in the frame of ``pose`` ``(3,)`` (or longer: its first three):
    ``pose⁻¹ ∘ target``, the angle wrapped to ``[-π, π)``.

    >>> relative_pose(np.array([1.0, 0.0, math.pi / 2]), np.array([1.0, 1.0, 0.0])).round(12)
    array([ 1.        ,  0.        , -1.57079633])
    """
    th = float(pose[2])
    c, s = math.cos(th), math.sin(th)
    dx, dy = float(target[0] - pose[0]), float(target[1] - pose[1])
    dth = (float(target[2]) - th + math.pi) % (2.0 * math.pi) - math.pi
    return np.array([c * dx + s * dy, -s * dx + c * dy, dth])


class PushToPoseEnv(gym.Env[np.ndarray, np.ndarray]):
    """The environment of the module docstring.

    ``problem``: a push-mpc file path or a :class:`~contactmech.files.push_mpc_file.
    PushMPCProblem` (default: the shipped ``push_mpc_to_pose.yaml``); ``random_goals``;
    ``goal_region`` ``(2, 3)``; ``tolerance`` ``(m, rad)``; ``substeps`` of the compiled step.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}  # noqa: RUF012

    def __init__(
        self,
        problem: str | Path | PushMPCProblem | None = None,
        *,
        random_goals: bool = False,
        goal_region: Any = DEFAULT_GOAL_REGION,
        tolerance: tuple[float, float] = (0.01, math.radians(5.0)),
        substeps: int = 3,
        render_mode: str | None = None,
    ) -> None:
        if problem is None:
            problem = default_push_problem()
        elif not isinstance(problem, PushMPCProblem):
            problem = load_push_mpc(problem)
        self.problem = problem
        self.model = problem.model
        self.settings: MPCSettings = problem.settings
        self.dt = self.settings.dt
        region = finite_array(goal_region, "goal_region", shape=(2, 3))
        if np.any(region[0] > region[1]):
            raise InputError("goal_region", region.tolist(), "rows must be (low, high)")
        self.goal_region = region
        self.random_goals = bool(random_goals)
        spec = problem.reference_spec
        if not self.random_goals and spec["type"] != "plan":
            raise InputError(
                "reference", spec["type"], "needs a plan reference's goal (or random_goals)"
            )
        self.file_goal = np.array(spec.get("goal", region.mean(axis=0)), dtype=float)
        self.tolerance = (
            finite_float(tolerance[0], "tolerance", low=0.0, strict=True),
            finite_float(tolerance[1], "tolerance", low=0.0, strict=True),
        )
        self.substeps = positive_int(substeps, "substeps")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError("render_mode", render_mode, "must be rgb_array or None")
        self.render_mode = render_mode
        self.exact = problem.plant.model is LimitSurfaceModel.EXACT
        self._params = kernel_params(self.model)
        self._rho = 0.5 * problem.shape.size
        self._noisy = bool(np.any(problem.noise > 0))
        self.max_steps = max(1, math.ceil(problem.duration / self.dt - 1e-9))
        v = self.settings.v_max
        self.action_space = spaces.Box(np.array([0.0, -v]), np.array([v, v]), dtype=np.float64)
        face = self.model.face
        # no slider gets farther from its goal than the goal's distance plus its travel
        self._far = (
            max(
                float(np.max(np.hypot(region[:, 0], region[:, 1]))), math.hypot(*self.file_goal[:2])
            )
            + problem.shape.size
        )
        reach = self._far + 2.0 * v * problem.duration
        self.observation_space = spaces.Box(
            np.array([-reach, -reach, -math.pi, face.low]),
            np.array([reach, reach, math.pi, face.high]),
            dtype=np.float64,
        )
        self.state = np.zeros(4)
        self.goal = np.zeros(3)
        self._steps = 0
        self._potential = 0.0
        self._canvas: Any = None

    # ------------------------------------------------------------------ API

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start at the file's ``initial_offset``; the goal from the file, ``goal_region`` or
        ``options["goal"]`` ``(3,)`` (relative to the start)."""
        super().reset(seed=seed)
        self.state = self.problem.initial_offset.astype(float).copy()
        if options is not None and "goal" in options:
            rel = finite_array(options["goal"], "goal", shape=(3,))
            if math.hypot(rel[0], rel[1]) > self._far:
                raise InputError("goal", rel.tolist(), f"must lie within {self._far:g} m")
        elif self.random_goals:
            rel = self.np_random.uniform(self.goal_region[0], self.goal_region[1])
        else:
            rel = self.file_goal
        c, s = math.cos(self.state[2]), math.sin(self.state[2])
        self.goal = np.array(
            [
                self.state[0] + c * rel[0] - s * rel[1],
                self.state[1] + s * rel[0] + c * rel[1],
                self.state[2] + rel[2],
            ]
        )
        self._steps = 0
        err = relative_pose(self.state, self.goal)
        self._potential = math.hypot(err[0], err[1]) + self._rho * abs(err[2])
        self._canvas = None
        return self._observe(), self._info(False)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply ``action`` ``(2,)`` (clipped to the bounds) for one control period."""
        a = np.asarray(action, dtype=float).reshape(2)
        v = self.settings.v_max
        u = np.array([[min(max(float(a[0]), 0.0), v), min(max(float(a[1]), -v), v)]])
        face = self.model.face
        if self.exact:
            lost = not self._exact_step(u[0])
        else:
            self.state = pusher_slider_step_kernel(
                self._params, self.state[None, :], u, self.dt, self.substeps
            )[0]
            lost = not face.low < self.state[3] < face.high
        self._steps += 1
        err = relative_pose(self.state, self.goal)
        dist, turn = math.hypot(err[0], err[1]), abs(err[2])
        potential = dist + self._rho * turn
        reward = (self._potential - potential) / self._rho
        self._potential = potential
        success = not lost and dist <= self.tolerance[0] and turn <= self.tolerance[1]
        reward += 1.0 if success else (-1.0 if lost else 0.0)
        truncated = self._steps >= self.max_steps and not (success or lost)
        obs = self._observe(None if self._noisy else err)
        return obs, reward, success or lost, truncated, self._info(success)

    def render(self) -> np.ndarray | None:
        """An ``rgb_array`` frame: the goal (dashed), the slider, the pusher (red)."""
        if self.render_mode != "rgb_array":
            return None
        from contactmech.viz.push_env import push_frame

        frame, self._canvas = push_frame(self, self._canvas)
        return frame

    # ------------------------------------------------------------------ internals

    def _observe(self, err: np.ndarray | None = None) -> np.ndarray:
        """The observation; ``err``: the goal in the slider frame if already computed."""
        if err is None:
            pose = self.state[:3]
            if self._noisy:
                pose = pose + self.np_random.normal(0.0, self.problem.noise)
            err = relative_pose(pose, self.goal)
        face = self.model.face
        return np.array([err[0], err[1], err[2], min(max(self.state[3], face.low), face.high)])

    def _info(self, success: bool) -> dict[str, Any]:
        return {"state": self.state.copy(), "goal": self.goal.copy(), "is_success": success}

    def _exact_step(self, u: np.ndarray) -> bool:
        """The push simulator for one period; False when the contact was lost."""
        face = self.model.face
        vp = u[0] * face.normal + u[1] * face.tangent
        res = push_step(
            self.problem.plant,
            self.problem.shape,
            face.point(self.state[3])[None, :],
            self.model.mu,
            self.state[:3],
            vp,
            self.dt,
        )
        if not (res.touching and res.solved):
            return False
        p_y = face.offset(res.points[0])
        self.state = np.array([res.pose[0], res.pose[1], res.pose[2], p_y])
        return bool(face.low < p_y < face.high)
