"""The simulation loop for scenes with robot arms and their controllers (:mod:`.robot_step` each
step).

:func:`simulate_robots` runs :func:`~contactmech.dynamics.robot_step.step_robots` like
:func:`~contactmech.dynamics.simulate.simulate` runs the body step, and adds, per arm, the
controller loop and a :class:`RobotTrajectory`:

* before step ``i`` (time ``t_i = i h``), each arm whose controller is due (``i`` a multiple
  of its ``period``) is measured (:class:`~.controller.RobotState`: joint angles
  and rates, end-effector pose and velocity, and the contact force on the end-effector link of
  the previous step, impulse / ``h``, and the sensor readings of the previous step,
  :mod:`.sensors`) and its controller called; the torques are clipped to
  ``torque_limits`` and held (zero-order hold) until the next call. Arms without a controller
  get zero torques;
* the torques enter the step explicitly (``q_d* = q_d + h M^-1 (tau - C q_d - g)``), so a
  controller's damping ``tau = -K_d q_d`` is stable only while ``h K_d / lambda_min(M) < 2``
  (explicit Euler on ``M q_dd = -K_d q_d``; with ``period`` p the hold makes it ``p h``):
  a light distal link (``lambda_min(M)`` of 0.01 kg m^2) at h = 1 ms takes ``K_d`` below
  20 N m s/rad. Stiffness needs ``h sqrt(K_p / lambda_min(M))`` well below 2 likewise;
* ``Trajectory.energy`` adds each arm's ``q_d^T M q_d / 2 + `` potential energy to the bodies'
  (the controllers' work changes it; without torques and contacts it is conserved to the
  integrator's bound).

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> from contactmech.dynamics.robot_step import Robot
>>> from contactmech.dynamics.simulate import Scene, simulate
>>> arm = PlanarArm("pendulum", links=(Link(1.0, 1.0),), q0=[-1.0])
>>> traj = simulate(Scene((), robots=[Robot(arm)], timestep=0.001, duration=0.5))
>>> traj.robots["pendulum"].q.shape, traj.robots["pendulum"].tau.shape
((501, 1), (500, 1))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.dynamics.arm import arm_series_kernel
from contactmech.dynamics.controller import RobotState
from contactmech.dynamics.robot_contacts import (
    LinkGeometry,
    detect_with_robots,
    element_poses,
    link_geometry,
    pack_with_robots,
)
from contactmech.dynamics.robot_step import step_robots
from contactmech.dynamics.sensors import scene_sensor_log
from contactmech.dynamics.simulate import (
    MAX_STEPS,
    OVERLAP_DEPTH,
    Scene,
    StepLog,
    Trajectory,
    energy,
    step_count,
)
from contactmech.dynamics.stewart_trinkle import IslandKey
from contactmech.errors import InputError

__all__ = ["RobotTrajectory", "robot_trajectory", "simulate_robots"]


@dataclass(frozen=True, eq=False)
class RobotTrajectory:
    """Time series of one arm over ``T = steps + 1`` samples.

    ``q``, ``qd`` ``(T, n)`` joint angles (rad) and rates (rad/s); ``ee_pose`` ``(T, 3)``
    end-effector ``(x, y, phi)``; ``tau`` ``(steps, n)`` the (clipped) torques applied over
    step ``i`` (from ``times[i]`` to ``times[i + 1]``); ``contact_force`` ``(steps, 2)`` the
    world-frame contact force on the end-effector link over step ``i`` (impulse / h);
    ``link_forces`` ``(steps, n, 2)`` the same for every link; ``in_contact`` ``(steps,)``
    whether any link carried a contact impulse in step ``i``; ``controller_calls`` the
    indices of the steps before which the controller ran.
    """

    q: np.ndarray
    qd: np.ndarray
    ee_pose: np.ndarray
    tau: np.ndarray
    contact_force: np.ndarray
    link_forces: np.ndarray
    in_contact: np.ndarray
    controller_calls: np.ndarray


def initial_robot_overlaps(scene: Scene, geometry: LinkGeometry) -> list[tuple[str, str, float]]:
    """As :func:`~contactmech.dynamics.simulate.initial_overlaps`, with links named
    ``<arm>.link<i>`` (pairs that overlap at ``t = 0`` deeper than ``OVERLAP_DEPTH``)."""
    arms = [r.arm for r in scene.robots]
    n = len(scene.bodies)
    poses = np.array([b.pose for b in scene.bodies]).reshape(-1, 3)
    links = element_poses(geometry, arms, [a.q0 for a in arms if a.q0 is not None])
    contacts = detect_with_robots(
        scene.bodies, scene.static, geometry, poses, links, np.zeros(n), np.zeros(len(links)), 0.0
    )
    names = list(scene.names) + [e.name for e in geometry.elements]
    deepest: dict[tuple[str, str], float] = {}
    for k in np.flatnonzero(contacts.phi < -OVERLAP_DEPTH).tolist():
        a = names[int(contacts.body_a[k])]
        j = int(contacts.body_b[k])
        b = names[j] if j >= 0 else f"static {int(contacts.static[k])}"
        deepest[(a, b)] = max(deepest.get((a, b), 0.0), -float(contacts.phi[k]))
    return sorted(((a, b, d) for (a, b), d in deepest.items()), key=lambda r: -r[2])


def _clip(tau: np.ndarray, limits: np.ndarray | None) -> np.ndarray:
    return tau if limits is None else np.clip(tau, -limits, limits)


def simulate_robots(
    scene: Scene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
) -> Trajectory:
    """Run a scene with robots (module docstring); arguments as
    :func:`~contactmech.dynamics.simulate.simulate`."""

    n_steps = step_count(scene, duration, max_steps)
    h = scene.timestep
    arms = [r.arm for r in scene.robots]
    geometry = link_geometry(arms)
    n_bodies = len(scene.bodies)
    poses = np.zeros((n_steps + 1, n_bodies, 3))
    twists = np.zeros((n_steps + 1, n_bodies, 3))
    poses[0] = np.array([b.pose for b in scene.bodies]).reshape(-1, 3)
    twists[0] = np.array([b.twist for b in scene.bodies]).reshape(-1, 3)
    q = [np.zeros((n_steps + 1, a.n_joints)) for a in arms]
    qd = [np.zeros((n_steps + 1, a.n_joints)) for a in arms]
    taus = [np.zeros((n_steps, a.n_joints)) for a in arms]
    link_forces = [np.zeros((n_steps, a.n_joints, 2)) for a in arms]
    touching = [np.zeros(n_steps, dtype=bool) for _ in arms]
    calls: list[list[int]] = [[] for _ in arms]
    for r, arm in enumerate(arms):
        assert arm.q0 is not None and arm.qd0 is not None
        q[r][0], qd[r][0] = arm.q0, arm.qd0
    held = [np.zeros(a.n_joints) for a in arms]
    for robot in scene.robots:
        reset = getattr(robot.controller, "reset", None)
        if callable(reset):
            reset()
    counts = np.zeros(n_steps, dtype=int)
    penetration = np.zeros(n_steps)
    lifted = np.zeros(n_steps)
    log = StepLog(h)
    overlaps = initial_robot_overlaps(scene, geometry)
    log.warn_overlaps(overlaps, stacklevel=3)
    masses = np.array([b.mass for b in scene.bodies])
    gravity = np.asarray(scene.gravity, dtype=float)
    bases: Mapping[IslandKey, np.ndarray] = {}
    sensors = scene_sensor_log(scene, n_steps)
    packed = pack_with_robots(scene.bodies, scene.static, geometry)
    for i in range(n_steps):
        for r, robot in enumerate(scene.robots):
            ctrl = robot.controller
            if ctrl is None or i % max(int(ctrl.period), 1):
                continue
            prev = i - 1
            state = RobotState.measure_checked(
                robot.arm,
                i * h,
                q[r][i],
                qd[r][i],
                link_forces[r][prev, -1] if i else np.zeros(2),
                bool(touching[r][prev]) if i else False,
                sensors.latest(),
            )
            tau = np.asarray(ctrl(state), dtype=float)
            if tau.shape != (robot.arm.n_joints,) or not np.all(np.isfinite(tau)):
                raise InputError(
                    "tau",
                    tau.tolist(),
                    f"the controller must return {robot.arm.n_joints} finite torques "
                    f"(t = {i * h:.6g} s)",
                    f"robot '{robot.name}'",
                )
            held[r] = _clip(tau, robot.arm.torque_limits)
            calls[r].append(i)
        result = step_robots(
            scene.bodies,
            scene.static,
            arms,
            scene.settings,
            poses[i],
            twists[i],
            [x[i] for x in q],
            [x[i] for x in qd],
            held,
            geometry,
            bases,
            time=i * h,
            packed=packed,
        )
        bases = result.bases
        c = result.contacts
        if scene.sensors:
            links = [a.link_poses_checked(x[i]) for a, x in zip(arms, q, strict=True)]
            impulses = result.impulses
            sensors.record(i, c.body_a, c.body_b, c.point, c.normal, impulses, poses[i], links)
        poses[i + 1], twists[i + 1] = result.poses, result.twists
        for r in range(len(arms)):
            q[r][i + 1] = result.joint_angles[r]
            qd[r][i + 1] = result.joint_velocities[r]
            taus[r][i] = held[r]
            link_forces[r][i] = result.link_forces[r]
        contacts = result.contacts
        counts[i] = len(contacts)
        if len(contacts):
            penetration[i] = max(0.0, -float(contacts.phi.min()))
            lifted[i] = -float(masses @ (result.correction[:, :2] @ gravity)) if n_bodies else 0.0
            pushing = result.impulses[:, 0] > 0.0
            for side in (contacts.body_a, contacts.body_b):
                e = side[pushing] - n_bodies
                e = e[e >= 0]
                for r in np.unique(geometry.robot[e]).tolist():
                    touching[r][i] = True
        log.record(i, result.lcp_failures, result.lcp_size, result.messages)
        if on_step is not None:
            on_step(i)
    return robot_trajectory(
        scene,
        poses,
        twists,
        q,
        qd,
        taus,
        link_forces,
        touching,
        [np.array(c, dtype=int) for c in calls],
        initial_overlaps=tuple(overlaps),
        contact_counts=counts,
        penetration=penetration,
        max_penetration=float(penetration.max(initial=0.0)),
        correction_energy=lifted,
        sensors=sensors.readings(),
        **log.trajectory_fields(),
    )


def robot_trajectory(
    scene: Scene,
    poses: np.ndarray,
    twists: np.ndarray,
    q: Sequence[np.ndarray],
    qd: Sequence[np.ndarray],
    taus: Sequence[np.ndarray],
    link_forces: Sequence[np.ndarray],
    touching: Sequence[np.ndarray],
    calls: Sequence[np.ndarray],
    **fields: Any,
) -> Trajectory:
    """The :class:`Trajectory` of a robot run (the reference loop and the compiled one,
    :mod:`.robot_packed`): the bodies' ``poses, twists (T, B, 3)``, per arm ``q, qd (T, n)``,
    ``taus (T - 1, n)``, ``link_forces (T - 1, n, 2)``, ``touching (T - 1,)`` and the steps
    its controller ran ``calls``; ``energy`` adds the arms' (module docstring); ``fields``
    the counters of the run."""
    arms = [r.arm for r in scene.robots]
    gravity = np.asarray(scene.gravity, dtype=float)
    n_steps = poses.shape[0] - 1
    total = energy(scene.bodies, scene.gravity, poses, twists)
    robots = {}
    for r, arm in enumerate(arms):
        arm_energy, ee_pose = arm_series_kernel(
            arm.base,
            arm.lengths,
            arm.masses,
            arm.moments,
            arm.base_angle,
            np.ascontiguousarray(q[r]),
            np.ascontiguousarray(qd[r]),
            gravity,
        )
        total = total + arm_energy
        robots[arm.name] = RobotTrajectory(
            q=q[r],
            qd=qd[r],
            ee_pose=ee_pose,
            tau=taus[r],
            contact_force=link_forces[r][:, -1, :].copy(),
            link_forces=link_forces[r],
            in_contact=touching[r],
            controller_calls=calls[r],
        )
    return Trajectory(
        names=scene.names,
        times=np.arange(n_steps + 1) * scene.timestep,
        poses=poses,
        twists=twists,
        energy=total,
        steps=n_steps,
        robots=robots,
        **fields,
    )
