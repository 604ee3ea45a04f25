"""A simulated run as JSON fields and as text (``contactmech simulate``, the demo report).

:func:`summary` gives the JSON summary of a :class:`~contactmech.dynamics.simulate.Trajectory`
(final time, steps, LCP failures and sizes, penetration, energy, the bodies' final states and,
for arms, :func:`robot_summary` and the ``engine`` that ran them, for sensors
:func:`~.sensors.sensor_summary`); :func:`format_final_states` the text table of each body's
and arm's final state (2-D: pose and twist; 3-D: position, quaternion, speed and spin).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.dynamics.sensors import sensor_summary
from contactmech.dynamics.simulate import Scene, Trajectory
from contactmech.dynamics.spatial_simulate import SpatialScene

__all__ = ["format_final_states", "robot_summary", "summary"]


def summary(scene: Scene | SpatialScene, traj: Trajectory) -> dict[str, Any]:
    """The JSON summary of a run."""
    return {
        "status": traj.status.value,
        "success": traj.success,
        "message": traj.message,
        "time": float(traj.times[-1]),
        "timestep": scene.timestep,
        "steps": traj.steps,
        "lcp_failures": traj.lcp_failures,
        "lcp_failure_messages": list(traj.failure_messages),
        "lcp_failed_steps": traj.failed_steps,
        "initial_overlaps": [
            {"a": a, "b": b, "depth": depth} for a, b, depth in traj.initial_overlaps
        ],
        "max_penetration": traj.max_penetration,
        "max_lcp_size": traj.max_lcp_size,
        "lcp": traj.lcp_summary(),
        "max_contacts": int(traj.contact_counts.max(initial=0)),
        "energy": {"initial": float(traj.energy[0]), "final": float(traj.energy[-1])},
        "bodies": traj.final_state()[: len(traj.names)],
        **({"engine": traj.engine} if traj.engine else {}),
        **(
            {"robots": _with_modes(scene, robot_summary(traj))}
            if traj.robots and isinstance(scene, Scene)
            else {}
        ),
        **(
            {"sensors": sensor_summary(scene.sensors, traj.sensors)}
            if isinstance(scene, Scene) and scene.sensors
            else {}
        ),
    }


def _with_modes(scene: Scene, robots: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Add ``modes`` and ``switch_times`` (s) of each arm driven by a mode schedule
    (:class:`~contactmech.control.arm.schedule.ModeSchedule`) to its summary."""
    for robot in scene.robots:
        switches = getattr(robot.controller, "switch_times", None)
        if switches is not None and robot.name in robots:
            robots[robot.name]["modes"] = list(getattr(robot.controller, "modes", []))
            robots[robot.name]["switch_times"] = [float(t) for t in switches]
    return robots


def robot_summary(traj: Trajectory) -> dict[str, dict[str, Any]]:
    """Per arm: final ``joint_angles``, ``joint_velocities``, ``end_effector`` ``[x, y, phi]``
    and a summary of the contact force on its end-effector link (``final``, ``max`` by
    magnitude, ``[f_x, f_y]`` in N, and ``steps_in_contact``)."""
    out = traj.robot_final_state()
    for name, rt in traj.robots.items():
        force = rt.contact_force
        if len(force):
            strongest = force[int(np.argmax(np.hypot(force[:, 0], force[:, 1])))]
            final = force[-1]
        else:
            strongest = final = np.zeros(2)
        out[name]["contact_force"] = {
            "final": final.tolist(),
            "max": strongest.tolist(),
            "steps_in_contact": int(rt.in_contact.sum()),
        }
    return out


def format_final_states(traj: Trajectory) -> str:
    """The text table of ``contactmech simulate``: each body's and arm's final state."""
    if traj.poses.shape[-1] == 7:
        return _format_final_states_3d(traj)
    lines = [
        f"{'body':<12} {'x (m)':>10} {'y (m)':>10} {'theta':>9} {'vx (m/s)':>10} "
        f"{'vy (m/s)':>10} {'omega':>9}"
    ]
    for b in traj.final_state()[: len(traj.names)]:
        (x, y), (vx, vy) = b["position"], b["velocity"]
        lines.append(
            f"{b['name']:<12} {x:>10.4f} {y:>10.4f} {b['angle']:>9.4f} {vx:>10.4f} "
            f"{vy:>10.4f} {b['angular_velocity']:>9.4f}"
        )
    for name, state in traj.robot_final_state().items():
        q = ", ".join(f"{v:.4f}" for v in state["joint_angles"])
        qd = ", ".join(f"{v:.4f}" for v in state["joint_velocities"])
        x, y, phi = state["end_effector"]
        lines.append(
            f"{name:<12} q = ({q}) rad, q_dot = ({qd}) rad/s, "
            f"end effector ({x:.4f}, {y:.4f}, {phi:.4f})"
        )
    lines.append(
        f"t = {traj.times[-1]:.4g} s, {traj.steps} steps, LCP failures: "
        f"{traj.lcp_failures}, max penetration: {traj.max_penetration:.3g} m"
    )
    return "\n".join(lines)


def _format_final_states_3d(traj: Trajectory) -> str:
    """The final-state table of a 3-D run: position, quaternion, speed and spin."""
    lines = [
        f"{'body':<12} {'x (m)':>9} {'y (m)':>9} {'z (m)':>9} {'orientation (w, x, y, z)':>32} "
        f"{'|v| (m/s)':>10} {'|w| (rad/s)':>11}"
    ]
    for b in traj.final_state():
        x, y, z = b["position"]
        q = "(" + ", ".join(f"{c:.4f}" for c in b["orientation"]) + ")"
        speed = float(np.linalg.norm(b["velocity"]))
        spin = float(np.linalg.norm(b["angular_velocity"]))
        lines.append(
            f"{b['name']:<12} {x:>9.4f} {y:>9.4f} {z:>9.4f} {q:>32} {speed:>10.4f} {spin:>11.4f}"
        )
    lines.append(
        f"t = {traj.times[-1]:.4g} s, {traj.steps} steps, LCP failures: "
        f"{traj.lcp_failures}, max penetration: {traj.max_penetration:.3g} m"
    )
    return "\n".join(lines)
