"""The ``robots:`` list of a scene file (docs/file-formats.md, robot arms): planar arms and their
controllers.

Format (SI units, radians; optional keys show their defaults)::

    robots:
      - name: arm                   # required, unique among bodies and robots
        base: [0, 0]                # m, the first joint (fixed)
        base_angle: 0.0             # rad, direction of link 1 at q_1 = 0
        links:                      # from the base out, at least one
          - length: 0.5             # m, > 0
            mass: 1.0               # kg, > 0
            shape: capsule          # capsule (radius width / 2) | box
            width: 0.05             # m, > 0: the capsule's diameter or the box's width
            inertia: 0.0211         # kg m^2 about the link's centre; default m (l^2 + w^2) / 12
            mu: 0.5                 # >= 0, combined with the partner's as for bodies
        joint_angles: [0, 0]        # rad, relative to the previous link (one per link)
        joint_velocities: [0, 0]    # rad/s
        joint_limits: [[-3, 3], [-2, 2]]   # rad, lower < upper per joint (optional)
        torque_limits: [20, 10]     # N m, > 0 per joint: the controller's torques are clipped
        controller: {type: joint_pd, kp: 100, kd: 20, target: [0, 0], period: 1}

The controller types are those registered with
:func:`~contactmech.control.arm.base.register_controller` (``joint_pd`` and the other controllers
of :mod:`contactmech.control`); each refuses its unknown keys. A robot without ``controller``
gets zero torques. Every error is one :class:`~contactmech.errors.InputError` naming the file,
the robot (and link) and the field.

>>> robots = robots_from_list(
...     [{"name": "arm", "links": [{"length": 1.0, "mass": 2.0}], "joint_angles": [0.5],
...       "controller": {"type": "joint_pd", "kp": 0, "kd": 0}}], [0.0, -9.81], "scene")
>>> robots[0].name, robots[0].arm.links[0].shape.value, type(robots[0].controller).__name__
('arm', 'capsule', 'JointPD')
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from contactmech.dynamics.arm import Link, LinkShape, PlanarArm
from contactmech.dynamics.robot_step import Robot
from contactmech.errors import InputError
from contactmech.schema import check_keys, get_array, get_choice, get_float, get_vector

__all__ = ["robots_from_list"]

_ROBOT = (
    "name",
    "base",
    "base_angle",
    "links",
    "joint_angles",
    "joint_velocities",
    "joint_limits",
    "torque_limits",
    "controller",
)
_LINK = ("length", "mass", "shape", "width", "inertia", "mu")


def robots_from_list(items: Any, gravity: Sequence[float], where: str) -> list[Robot]:
    """The robots of a scene file's ``robots:`` list under world ``gravity`` ``(2,)``."""
    if not isinstance(items, list):
        raise InputError("robots", items, "must be a list", where)
    g = np.asarray(gravity, dtype=float)
    return [_robot(item, i, g, where) for i, item in enumerate(items)]


def _robot(item: Any, index: int, gravity: np.ndarray, where: str) -> Robot:
    if not isinstance(item, Mapping):
        raise InputError("robots", item, "each robot must be a mapping", f"{where}: robot {index}")
    name = item.get("name")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "is required (a non-empty text)", f"{where}: robot {index}")
    at = f"{where}: robot '{name}'"
    check_keys(item, _ROBOT, at, required=("name", "links"))
    raw_links = item["links"]
    if not isinstance(raw_links, list) or not raw_links:
        raise InputError("links", raw_links, "must be a non-empty list of links", at)
    links = tuple(_link(link, i, f"{at}, link {i}") for i, link in enumerate(raw_links))
    n = len(links)

    def joint_vector(key: str) -> np.ndarray | None:
        if item.get(key) is None:
            return None
        return get_vector(item, key, at, dims=(n,))

    limits = None
    if item.get("joint_limits") is not None:
        limits = get_array(item["joint_limits"], "joint_limits", at, ndim=2)
        if limits.shape != (n, 2):
            raise InputError(
                "joint_limits", item["joint_limits"], f"must be {n} pairs [lower, upper]", at
            )
    try:
        arm = PlanarArm(
            name,
            links,
            base=get_vector(item, "base", at, dims=(2,), default=[0.0, 0.0]),
            base_angle=get_float(item, "base_angle", at, default=0.0),
            q0=joint_vector("joint_angles"),
            qd0=joint_vector("joint_velocities"),
            joint_limits=limits,
            torque_limits=joint_vector("torque_limits"),
        )
    except InputError as exc:  # the arm's own checks: name the file and the robot
        raise InputError(exc.field, exc.value, exc.reason, at) from None
    _check_start(arm, at)
    if item.get("controller") is None:
        return Robot(arm)
    from contactmech.control import controller_from_dict  # registers every controller type

    return Robot(arm, controller_from_dict(item["controller"], arm, gravity, f"{at}, controller"))


def _link(data: Any, index: int, at: str) -> Link:
    check_keys(data, _LINK, at, required=("length", "mass"))
    inertia = None
    if data.get("inertia") is not None:
        inertia = get_float(data, "inertia", at, strictly_positive=True)
    return Link(
        length=get_float(data, "length", at, strictly_positive=True),
        mass=get_float(data, "mass", at, strictly_positive=True),
        shape=LinkShape(get_choice(data, "shape", at, [s.value for s in LinkShape], "capsule")),
        width=get_float(data, "width", at, default=0.05, strictly_positive=True),
        inertia=inertia,
        mu=get_float(data, "mu", at, default=0.5, minimum=0.0),
    )


def _check_start(arm: PlanarArm, at: str) -> None:
    """Initial joint angles must respect the joint limits."""
    if arm.joint_limits is None:
        return
    assert arm.q0 is not None
    lo, hi = arm.joint_limits[:, 0], arm.joint_limits[:, 1]
    outside = (arm.q0 < lo) | (arm.q0 > hi)
    if np.any(outside):
        j = int(np.argmax(outside))
        raise InputError(
            "joint_angles",
            arm.q0.tolist(),
            f"joint {j} starts outside its limits [{lo[j]:g}, {hi[j]:g}]",
            at,
        )
