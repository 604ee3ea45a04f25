"""``contactmech/ArmPush-v0``: a two-link arm pushes a box along the floor to a goal.

Physics: the Stewart–Trinkle step with generalized coordinates
(:func:`~contactmech.dynamics.robot_step.step_robots`): the arm's links collide with the box
and the floor, the box slides and tips with exact Coulomb friction; ``substeps`` simulator
steps of the scene's ``timestep`` per action (the control period ``dt``).

* Scene: a scene file (:mod:`~contactmech.files.scene_file`) or a
  :class:`~contactmech.dynamics.simulate.Scene` with one two-link arm and one body, the box
  (the shipped default is ``examples/scene_arm_push.yaml``); the file's controller is not
  used: the action drives the arm. Each reset moves the box by ``start_noise`` (m, uniform)
  along ``x`` and draws the goal ``x`` of its centre ``goal_range`` (m, uniform) ahead of it.
* Action, chosen by ``action``:

  - ``"velocity"`` (default): the end effector's velocity ``v_d`` (m/s) in
    ``[-v_max, v_max]²``, tracked at every simulator step by operational-space control
    (Khatib 1987) ``τ = Jᵀ Λ (K_v (v_d − ẋ) − J̇ q̇) + C q̇ + g``, so that without contact
    ``ẍ = K_v (v_d − ẋ)``: the tip's velocity reaches ``v_d`` with time constant ``1 / K_v``
    (``K_v = gain``, 1/s, explicit-Euler stable while ``h K_v < 2``);
  - ``"torque"``: joint torques ``τ = a ⊙ τ_max`` for ``a ∈ [-1, 1]²`` (``τ_max`` the arm's
    ``torque_limits``), without gravity compensation.

  Either way the torques are clipped to the arm's torque limits.
* Observation ``(10,)``: joint angles and rates ``q``, ``q̇`` (rad, rad/s), the end effector
  relative to the box's centre ``(d_x, d_y)`` (m), the goal error ``e_x = x_goal − x_box``
  (m), the box's angle ``θ`` (rad), its velocity ``v_x`` (m/s) and rate ``ω`` (rad/s).
* Reward: the decrease of ``Φ = |e_x| + |p − p_c| / 2`` (``p`` the end effector, ``p_c`` the
  push point at the middle of the box's back face, one tip radius behind it) over ``w`` (the
  box's width), plus 1 on success, minus 1 when the box tips.
* Termination: success when ``|e_x| <= tolerance`` (1 cm) and ``|v_x| <= 0.02`` m/s; failure
  when ``|θ| > 0.35`` rad (the box tipped). Truncation: ``duration`` (s).
* ``info``: ``box`` pose ``(3,)``, ``goal`` (m), ``end_effector`` ``(2,)``, ``lcp_failures``
  (of the episode so far), ``is_success``.
"""

from __future__ import annotations

import importlib.resources
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from contactmech.control.arm.task_frame import jacobian_dot_qd, robust_inverse
from contactmech.dynamics.arm import LinkShape, PlanarArm
from contactmech.dynamics.robot_contacts import link_geometry
from contactmech.dynamics.robot_step import step_robots
from contactmech.dynamics.simulate import Scene
from contactmech.errors import InputError
from contactmech.files.scene_file import load_planar_scene
from contactmech.validation import finite_float, positive_float, positive_int

__all__ = ["ACTIONS", "ArmPushEnv", "default_arm_scene", "task_velocity_torques"]

DEFAULT_FILE = "scene_arm_push.yaml"
#: The action keywords.
ACTIONS = ("velocity", "torque")
#: The box counts as tipped beyond this angle (rad).
TIPPED = 0.35
#: The box counts as at rest below this speed (m/s).
AT_REST = 0.02


def default_arm_scene() -> Scene:
    """The scene of the shipped ``examples/scene_arm_push.yaml``."""
    source = importlib.resources.files("contactmech") / "examples" / DEFAULT_FILE
    with importlib.resources.as_file(source) as path:
        return load_planar_scene(path)


def task_velocity_torques(
    arm: PlanarArm,
    q: np.ndarray,
    qd: np.ndarray,
    v_d: np.ndarray,
    gain: float,
    gravity: np.ndarray,
) -> np.ndarray:
    """Operational-space velocity control (Khatib 1987): ``τ (n,) = Jᵀ Λ (K_v (v_d − J q̇) −
    J̇ q̇) + C q̇ + g``, ``Λ = (J M⁻¹ Jᵀ)⁻¹`` (singularity-robust), for the end effector's
    velocity ``v_d`` ``(2,)``: the free closed loop is ``ẍ = K_v (v_d − ẋ)``.

    >>> from contactmech.dynamics.arm import Link
    >>> arm = PlanarArm("a", links=(Link(1.0, 1.0), Link(1.0, 1.0)))
    >>> q, qd, g = np.array([0.3, 1.2]), np.array([0.2, -0.1]), np.array([0.0, -9.81])
    >>> tau = task_velocity_torques(arm, q, qd, np.array([0.1, 0.0]), 50.0, g)
    >>> qdd = arm.forward_dynamics(q, qd, tau, g)
    >>> xdd = arm.jacobian(q) @ qdd + jacobian_dot_qd(arm, q, qd)
    >>> bool(np.allclose(xdd, 50.0 * (np.array([0.1, 0.0]) - arm.jacobian(q) @ qd)))
    True
    """
    m, coriolis, grav = arm.dynamics_terms(q, qd, gravity)
    jac = arm.jacobian(q)
    lam = robust_inverse(jac @ np.linalg.solve(m, jac.T))
    a = gain * (v_d - jac @ qd) - jacobian_dot_qd(arm, q, qd)
    return np.asarray(jac.T @ (lam @ a) + coriolis + grav)


class ArmPushEnv(gym.Env[np.ndarray, np.ndarray]):
    """The environment of the module docstring.

    ``scene``: a scene file or :class:`~contactmech.dynamics.simulate.Scene` (default: the
    shipped ``scene_arm_push.yaml``); ``action``: one of :data:`ACTIONS`; ``v_max`` (m/s);
    ``gain`` ``K_v`` (1/s); ``substeps`` per action; ``duration`` (s); ``goal_range``
    ``(low, high)`` (m) ahead of the box; ``start_noise`` (m); ``tolerance`` (m).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}  # noqa: RUF012

    def __init__(
        self,
        scene: str | Path | Scene | None = None,
        *,
        action: str = "velocity",
        v_max: float = 0.3,
        gain: float = 400.0,
        substeps: int = 10,
        duration: float = 3.0,
        goal_range: tuple[float, float] = (0.06, 0.14),
        start_noise: float = 0.02,
        tolerance: float = 0.01,
        render_mode: str | None = None,
    ) -> None:
        if scene is None:
            scene = default_arm_scene()
        elif not isinstance(scene, Scene):
            scene = load_planar_scene(scene)
        if len(scene.robots) != 1 or scene.robots[0].arm.n_joints != 2:
            raise InputError("robots", len(scene.robots), "ArmPush needs one two-link arm")
        if len(scene.bodies) != 1 or not scene.bodies[0].shape.is_polygon:
            raise InputError("bodies", len(scene.bodies), "ArmPush needs one polygon body")
        self.scene = scene
        self.arm: PlanarArm = scene.robots[0].arm
        self.box = scene.bodies[0]
        if action not in ACTIONS:
            raise InputError("action", action, f"must be one of {', '.join(ACTIONS)}")
        self.action_type = action
        self.v_max = positive_float(v_max, "v_max")
        h = scene.timestep
        self.gain = finite_float(gain, "gain", low=0.0, high=2.0 / h, strict=True)
        self.substeps = positive_int(substeps, "substeps")
        self.dt = self.substeps * h
        self.max_steps = max(1, math.ceil(positive_float(duration, "duration") / self.dt - 1e-9))
        lo = finite_float(goal_range[0], "goal_range", low=0.0)
        self.goal_range = (lo, finite_float(goal_range[1], "goal_range", low=lo))
        self.start_noise = finite_float(start_noise, "start_noise", low=0.0)
        self.tolerance = positive_float(tolerance, "tolerance")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError("render_mode", render_mode, "must be rgb_array or None")
        self.render_mode = render_mode
        limits = self.arm.torque_limits
        if action == "torque":
            if limits is None:
                raise InputError("torque_limits", None, "action 'torque' scales by them")
            self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
        else:
            self.action_space = spaces.Box(-self.v_max, self.v_max, shape=(2,), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(10,), dtype=np.float64)
        verts = self.box.shape.vertices
        self.half_width = 0.5 * float(verts[:, 0].max() - verts[:, 0].min())
        last = self.arm.links[-1]
        self.tip_radius = 0.5 * last.width if last.shape == LinkShape.CAPSULE else 0.0
        self._geometry = link_geometry([self.arm])
        self._gravity = np.asarray(scene.gravity, dtype=float)
        self.pose = self.box.pose.copy()
        self.twist = self.box.twist.copy()
        self.q = np.zeros(2)
        self.qd = np.zeros(2)
        self.goal = 0.0
        self.lcp_failures = 0
        self._steps = 0
        self._potential = 0.0
        self._bases: Any = {}
        self._canvas: Any = None

    # ------------------------------------------------------------------ API

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Arm at the file's start, the box shifted, the goal drawn (``options["goal"]``: the
        goal ``x`` (m) ahead of the box instead)."""
        super().reset(seed=seed)
        shift = self.np_random.uniform(-self.start_noise, self.start_noise)
        ahead = self.np_random.uniform(*self.goal_range)
        if options is not None and "goal" in options:
            ahead = finite_float(options["goal"], "goal")
        self.pose = self.box.pose.copy()
        self.pose[0] += shift
        self.twist = self.box.twist.copy()
        assert self.arm.q0 is not None and self.arm.qd0 is not None
        self.q, self.qd = self.arm.q0.copy(), self.arm.qd0.copy()
        self.goal = float(self.pose[0] + ahead)
        self.lcp_failures = 0
        self._steps = 0
        self._bases = {}
        self._canvas = None
        self._potential = self._phi()
        return self._observe(), self._info(False)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply ``action`` ``(2,)`` (clipped to the bounds) for one control period."""
        bound = 1.0 if self.action_type == "torque" else self.v_max
        a = np.clip(np.asarray(action, dtype=float).reshape(2), -bound, bound)
        h = self.scene.timestep
        limits = self.arm.torque_limits
        for k in range(self.substeps):
            if self.action_type == "torque":
                assert limits is not None
                tau = a * limits
            else:
                tau = task_velocity_torques(self.arm, self.q, self.qd, a, self.gain, self._gravity)
            if limits is not None:
                tau = np.clip(tau, -limits, limits)
            res = step_robots(
                (self.box,),
                self.scene.static,
                (self.arm,),
                self.scene.settings,
                self.pose[None, :],
                self.twist[None, :],
                [self.q],
                [self.qd],
                [tau],
                self._geometry,
                self._bases,
                time=(self._steps * self.substeps + k) * h,
            )
            self._bases = res.bases
            self.pose, self.twist = res.poses[0].copy(), res.twists[0].copy()
            self.q, self.qd = res.joint_angles[0].copy(), res.joint_velocities[0].copy()
            self.lcp_failures += int(res.lcp_failures)
        self._steps += 1
        potential = self._phi()
        reward = (self._potential - potential) / (2.0 * self.half_width)
        self._potential = potential
        e_x = self.goal - float(self.pose[0])
        tipped = abs(float(self.pose[2])) > TIPPED
        success = not tipped and abs(e_x) <= self.tolerance and abs(self.twist[0]) <= AT_REST
        reward += 1.0 if success else (-1.0 if tipped else 0.0)
        truncated = self._steps >= self.max_steps and not (success or tipped)
        return self._observe(), reward, success or tipped, truncated, self._info(success)

    def render(self) -> np.ndarray | None:
        """An ``rgb_array`` frame: the floor, the goal (dashed), the box and the arm."""
        if self.render_mode != "rgb_array":
            return None
        from contactmech.viz.arm_env import arm_frame

        frame, self._canvas = arm_frame(self, self._canvas)
        return frame

    # ------------------------------------------------------------------ internals

    def end_effector(self) -> np.ndarray:
        """The end effector's position ``(2,)`` (m)."""
        return self.arm.end_effector(self.q)[:2]

    def push_point(self) -> np.ndarray:
        """Where the end effector pushes from ``(2,)``: the middle of the box's back face,
        one tip radius behind it (on the box's centre line for an upright box)."""
        return np.array([self.pose[0] - self.half_width - self.tip_radius, float(self.pose[1])])

    def _phi(self) -> float:
        e_x = self.goal - float(self.pose[0])
        return abs(e_x) + 0.5 * float(np.linalg.norm(self.end_effector() - self.push_point()))

    def _observe(self) -> np.ndarray:
        d = self.end_effector() - self.pose[:2]
        return np.array(
            [
                *self.q,
                *self.qd,
                d[0],
                d[1],
                self.goal - self.pose[0],
                self.pose[2],
                self.twist[0],
                self.twist[2],
            ]
        )

    def _info(self, success: bool) -> dict[str, Any]:
        return {
            "box": self.pose.copy(),
            "goal": self.goal,
            "end_effector": self.end_effector(),
            "lcp_failures": self.lcp_failures,
            "is_success": success,
        }
