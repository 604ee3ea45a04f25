"""Scenes with robot arms on the compiled step: the Python side of :mod:`.robot_kernels`.

:func:`simulate_robots_packed` takes the arguments of
:func:`~.robot_simulate.simulate_robots`, packs the scene once (the bodies and the link
elements of :func:`~.robot_contacts.pack_with_robots`, the arms' parameters and their
controllers as arrays), runs :func:`~.robot_kernels.run_robot_kernel` over preallocated
arrays (in chunks only when a progress callback is given) and returns the same
:class:`~.simulate.Trajectory`, ``robots`` included.

Which controllers compile (:func:`packed_controller`): none (zero torques),
:class:`~contactmech.control.arm.joint_pd.JointPD` (``type: joint_pd``, joint-space PD with
gravity compensation and feed-forward), :class:`~contactmech.control.arm.task_space.
TaskSpace` (``type: task_space``, operational-space PD on a held target or a sampled path)
and :class:`~contactmech.control.arm.impedance.Impedance` (``type: impedance``, and
``dmp_impedance``, an impedance on a DMP's rollout); a subclass compiles only when it adds
no more than a constructor. Every other controller (force, hybrid, dmp_hybrid, mode
schedules, any callable) is Python code the kernel cannot call: :func:`robot_compile_reason`
says so, ``simulate(engine="auto")`` then runs the reference step (``Trajectory.engine``
gives the reason) and ``engine="compiled"`` refuses the scene with it.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> from contactmech.dynamics.robot_step import Robot
>>> arm = PlanarArm("pendulum", links=(Link(1.0, 1.0),), q0=[-1.0])
>>> scene = Scene((), robots=[Robot(arm)], timestep=0.001, duration=0.5)
>>> robot_compile_reason(scene) is None
True
>>> traj = simulate_robots_packed(scene)
>>> traj.robots["pendulum"].q.shape, traj.lcp_failures
((501, 1), 0)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from contactmech.dynamics.robot_contacts import link_geometry, pack_with_robots
from contactmech.dynamics.robot_control_kernels import CTRL_NONE, N_PAR, PackedController
from contactmech.dynamics.robot_kernels import run_robot_kernel
from contactmech.dynamics.robot_simulate import initial_robot_overlaps, robot_trajectory
from contactmech.dynamics.robot_step import Robot
from contactmech.dynamics.sensors import scene_sensor_log
from contactmech.dynamics.simulate import (
    MAX_MESSAGES,
    MAX_STEPS,
    Scene,
    StepLog,
    Trajectory,
    step_count,
)
from contactmech.dynamics.simulate_kernels import _failure_message, _params
from contactmech.dynamics.step_kernels import S_FAILED_STEPS, S_FAILURES, S_LOGGED, S_MAX_SIZE
from contactmech.errors import InputError
from contactmech.lcp import LCPMethod

__all__ = [
    "packed_controller",
    "robot_compile_reason",
    "simulate_robots_packed",
]


#: What a subclass of a compiled controller may define and still compile.
_CONSTRUCTION = frozenset(
    {"__init__", "__module__", "__qualname__", "__doc__", "__dict__", "__weakref__",
     "__annotations__", "__firstlineno__", "__static_attributes__", "__parameters__",
     "__orig_bases__"}
)  # fmt: skip


def packed_controller(robot: Robot) -> PackedController | None:
    """A robot's controller packed for the kernel (zero torques without one), or ``None``
    when it is Python code the kernel cannot run: a controller compiles when it offers
    ``packed()`` (:class:`~.controller.Controller`) and its class adds nothing but a
    constructor to the class that defined ``packed`` (a subclass overriding a method may
    change the torques: it is Python code)."""
    n = robot.arm.n_joints
    ctrl = robot.controller
    if ctrl is None:
        none = np.zeros(N_PAR)
        return PackedController(CTRL_NONE, 1, np.zeros((n, 4)), none, np.zeros((1, 7)), none[:2])
    packer = getattr(ctrl, "packed", None)
    mro = type(ctrl).__mro__
    owner = next((i for i, c in enumerate(mro) if "packed" in vars(c)), None)
    if packer is None or owner is None:
        return None
    if any(set(vars(c)) - _CONSTRUCTION for c in mro[:owner]):
        return None  # a subclass that changes a method may change the torques
    packed = packer()
    assert isinstance(packed, PackedController)
    return packed


def robot_compile_reason(scene: Scene) -> str | None:
    """Why the compiled step cannot run ``scene`` with robots (``None``: it can): an LCP
    method other than ``auto``, kinematic bodies, or a controller written in Python
    (:func:`packed_controller`)."""
    if scene.lcp_method is not LCPMethod.AUTO:
        return "the compiled step needs lcp_method 'auto'"
    kinematic = [b.name for b in scene.bodies if b.kinematic]
    if kinematic:
        return f"the compiled step has no kinematic bodies ({', '.join(kinematic)})"
    for robot in scene.robots:
        if packed_controller(robot) is None:
            kind = type(robot.controller).__name__
            return (
                f"the controller of robot '{robot.name}' ({kind}) is Python code; the compiled "
                "step runs joint_pd, task_space, impedance (and dmp_impedance) or no controller"
            )
    return None


def _arms(scene: Scene) -> dict[str, np.ndarray]:
    """The arms and their controllers as the arrays of :func:`~.robot_kernels.run_robot_kernel`."""
    arms = [r.arm for r in scene.robots]
    sizes = [a.n_joints for a in arms]
    inf = np.inf
    packed = [p for p in (packed_controller(r) for r in scene.robots) if p is not None]
    assert len(packed) == len(arms)
    cat = np.concatenate
    return {
        "a_off": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
        "a_len": cat([a.lengths for a in arms]),
        "a_mass": cat([a.masses for a in arms]),
        "a_mom": cat([a.moments for a in arms]),
        "a_width": cat([a.widths for a in arms]),
        "a_base": np.array([a.base for a in arms], dtype=float).reshape(-1, 2),
        "a_base_angle": np.array([a.base_angle for a in arms], dtype=float),
        "a_lim": cat(
            [np.zeros((a.n_joints, 2)) if a.joint_limits is None else a.joint_limits for a in arms]
        ),
        "has_lim": np.array([a.joint_limits is not None for a in arms], dtype=np.bool_),
        "a_tlim": cat(
            [np.full(a.n_joints, inf) if a.torque_limits is None else a.torque_limits for a in arms]
        ),
        "c_kind": np.array([p.kind for p in packed], dtype=np.int64),
        "c_period": np.array([p.period for p in packed], dtype=np.int64),
        "c_gains": cat([p.gains for p in packed]),
        "c_par": np.array([p.par for p in packed]).reshape(-1, N_PAR),
        "c_ref": cat([p.ref for p in packed]),
        "c_ref_off": np.concatenate([[0], np.cumsum([len(p.ref) for p in packed])]).astype(
            np.int64
        ),
        "c_grav": np.array([p.gravity for p in packed], dtype=float).reshape(-1, 2),
    }


def simulate_robots_packed(
    scene: Scene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
    chunk: int = 0,
) -> Trajectory:
    """:func:`~.robot_simulate.simulate_robots` through :func:`~.robot_kernels.
    run_robot_kernel` (the same arguments, checks, warnings and trajectory); ``on_step`` and
    ``chunk`` as :func:`~.simulate_kernels.simulate_packed`. A scene it cannot run
    (:func:`robot_compile_reason`) is an :class:`~contactmech.errors.InputError`."""
    reason = robot_compile_reason(scene)
    if reason is not None:
        raise InputError("engine", "compiled", reason, "simulate")
    n_steps = step_count(scene, duration, max_steps)
    arms = [r.arm for r in scene.robots]
    geometry = link_geometry(arms)
    startup = StepLog(scene.timestep)
    overlaps = initial_robot_overlaps(scene, geometry)
    startup.warn_overlaps(overlaps, stacklevel=3)
    g = pack_with_robots(scene.bodies, scene.static, geometry)
    n_bodies, n_arms = len(scene.bodies), len(arms)
    packed = _arms(scene)
    n_joints = int(packed["a_off"][-1])
    poses = np.zeros((n_steps + 1, n_bodies, 3))
    twists = np.zeros((n_steps + 1, n_bodies, 3))
    poses[0] = np.array([b.pose for b in scene.bodies]).reshape(n_bodies, 3)
    twists[0] = np.array([b.twist for b in scene.bodies]).reshape(n_bodies, 3)
    q = np.zeros((n_steps + 1, n_joints))
    qd = np.zeros((n_steps + 1, n_joints))
    for r, arm in enumerate(arms):
        assert arm.q0 is not None and arm.qd0 is not None
        a, b = packed["a_off"][r], packed["a_off"][r + 1]
        q[0, a:b], qd[0, a:b] = arm.q0, arm.qd0
    tau = np.zeros((n_steps, n_joints))
    forces = np.zeros((n_steps, n_joints, 2))
    touching = np.zeros((n_steps, n_arms), dtype=np.bool_)
    called = np.zeros((n_steps, n_arms), dtype=np.bool_)
    held = np.zeros(n_joints)
    counts = np.zeros(n_steps, dtype=np.int64)
    penetration = np.zeros(n_steps)
    lifted = np.zeros(n_steps)
    e_radius = np.array([e.shape.radius for e in geometry.elements], dtype=float)
    elements = (
        geometry.robot.astype(np.int64),
        geometry.link.astype(np.int64),
        geometry.end.astype(np.int64),
        e_radius,
    )
    detect = bool(scene.bodies or scene.static or n_arms > 1)
    ci = np.zeros((16, 4), dtype=np.int64)
    cf = np.zeros((16, 7))
    prev_trip = np.zeros((16, 4), dtype=np.int64)
    prev_isl = np.zeros((16, 2), dtype=np.int64)
    prev_count = np.zeros(2, dtype=np.int64)
    stats = np.zeros(9, dtype=np.int64)
    log = np.zeros((MAX_MESSAGES, 5), dtype=np.int64)
    params = _params(scene)
    off = packed["a_off"]
    per_arm = [slice(int(off[r]), int(off[r + 1])) for r in range(n_arms)]
    bad = np.zeros(3, dtype=np.int64)
    imp = np.zeros((16, 2))
    sensors = scene_sensor_log(scene, n_steps)
    if scene.sensors:  # one step per call: the sensors read each step's contacts and impulses
        chunk = 1
    done = 0
    size = chunk if chunk > 0 else (8 if on_step is not None else n_steps)
    while done < n_steps:
        stop = min(n_steps, done + size)
        t0 = time.perf_counter()
        args: tuple[Any, ...] = (
            g.body_i, g.body_f, g.verts, g.static_i, g.static_f, g.static_verts, params, detect,
            *elements, *packed.values(), poses, twists, q, qd, tau, forces, touching, called,
            held, counts, penetration, lifted, done, stop, ci, cf, prev_trip, prev_isl,
            prev_count, stats, log, bad, imp,
        )  # fmt: skip
        ci, cf, prev_trip, prev_isl, imp = run_robot_kernel(*args)
        if bad[0]:
            _refuse_torques(scene, tau, int(bad[1]), int(bad[2]), packed["a_off"])
        elapsed = time.perf_counter() - t0
        if scene.sensors and not bad[0]:
            k = int(counts[done])
            links = [a.link_poses_checked(q[done, s]) for a, s in zip(arms, per_arm, strict=True)]
            sensors.record(done, ci[:k, 0], ci[:k, 1], cf[:k, :2], cf[:k, 2:4], imp[:k],
                           poses[done], links)  # fmt: skip
        if on_step is not None:
            for i in range(done, stop):
                on_step(i)
            if chunk <= 0:
                size = max(1, min(100_000, int(size * 0.25 / max(elapsed, 1e-6))))
        done = stop
    messages = startup.messages
    messages.extend(_failure_message(row, scene.timestep) for row in log[: int(stats[S_LOGGED])])
    return robot_trajectory(
        scene,
        poses,
        twists,
        [q[:, s] for s in per_arm],
        [qd[:, s] for s in per_arm],
        [tau[:, s] for s in per_arm],
        [forces[:, s] for s in per_arm],
        [touching[:, r] for r in range(n_arms)],
        [np.flatnonzero(called[:, r]) for r in range(n_arms)],
        initial_overlaps=tuple(overlaps),
        contact_counts=counts,
        penetration=penetration,
        max_penetration=float(penetration.max(initial=0.0)),
        correction_energy=lifted,
        lcp_failures=int(stats[S_FAILURES]),
        failed_steps=int(stats[S_FAILED_STEPS]),
        max_lcp_size=int(stats[S_MAX_SIZE]),
        messages=tuple(messages[:MAX_MESSAGES]),
        sensors=sensors.readings(),
    )


def _refuse_torques(scene: Scene, tau: np.ndarray, i: int, r: int, off: np.ndarray) -> None:
    """The reference loop's error for robot ``r``'s non-finite torques ``tau[i]`` before step
    ``i``."""
    robot = scene.robots[r]
    raise InputError(
        "tau",
        tau[i, off[r] : off[r + 1]].tolist(),
        f"the controller must return {robot.arm.n_joints} finite torques "
        f"(t = {i * scene.timestep:.6g} s)",
        f"robot '{robot.name}'",
    )
