"""Replaying a grasp's closing in the Stewart–Trinkle simulator and checking what it holds.

:func:`grasp_scene` builds a top-down planar :class:`~contactmech.dynamics.Scene` (no
gravity: the plane is the table): the object a free polygon of its mass, the two fingers
kinematic boxes (:mod:`contactmech.dynamics.kinematic`) whose paths close the jaws at the
hand's ``speed`` from the opening they start at to the object's width along the closing axis
and then hold still for a tenth of the closing time. Hand, object and fingers share the
fingers' ``mu``. :func:`replay_grasp` simulates it and takes the contacts between the fingers
and the object at the end (:func:`~contactmech.dynamics.detection.detect_contacts`, normals
turned into the object); the grasp it ends in is decided by
:func:`~contactmech.grasp.closure.force_closure` about the object's centroid. The support
friction of the table is not in this simulator; the pushes before the grasp are replayed by
the quasi-static push simulator (:mod:`contactmech.planning.push.plan`) and the sweep of a
push-grasp by :func:`~.capture.sweep_captures`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactmech.contact import Contact
from contactmech.dynamics.bodies import Body, Shape
from contactmech.dynamics.detection import detect_contacts
from contactmech.dynamics.simulate import Scene, Trajectory, simulate
from contactmech.grasp.closure import ClosureResult, force_closure
from contactmech.grasp.model import Grasp
from contactmech.planning.push_grasp.gripper import ParallelJawGripper, to_world

__all__ = ["GraspReplay", "grasp_scene", "replay_grasp"]

#: Hold time after closing, as a fraction of the closing time.
HOLD = 0.1


@dataclass(frozen=True)
class GraspReplay:
    """A replayed closing: the ``trajectory`` (bodies ``object``, ``finger_left``,
    ``finger_right``), the final object pose ``(3,)``, the finger–object contacts at the end
    (``points``, ``normals`` into the object, ``(K, 2)``) and their ``closure`` verdict."""

    trajectory: Trajectory
    final_pose: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    closure: ClosureResult | None

    @property
    def force_closure(self) -> bool:
        """The replay ends with the object held in force closure."""
        return bool(self.closure is not None and self.closure.closed)


def grasp_scene(
    gripper: ParallelJawGripper,
    vertices: np.ndarray,
    mass: float,
    object_pose: np.ndarray,
    hand: np.ndarray,
    width: float,
    opening: float | None = None,
    timestep: float = 0.002,
) -> Scene:
    """The closing of the jaws from ``opening`` (default ``max_opening``) to ``width`` with the
    hand at ``hand`` ``(3,)`` and the object (outline ``vertices`` ``(V, 2)`` about its
    centroid) at ``object_pose`` ``(3,)``, both world."""
    start = (gripper.max_opening if opening is None else opening) / 2.0
    end = min(width / 2.0, start)
    w, ell = gripper.finger_width, gripper.finger_length
    closing = max((start - end) / gripper.speed, timestep)
    times = np.array([0.0, closing, closing * (1.0 + HOLD)])
    bodies = [
        Body(
            "object",
            Shape.polygon(vertices),
            mass,
            position=object_pose[:2],
            angle=float(object_pose[2]),
            mu=gripper.mu,
        )
    ]
    for name, side in (("finger_left", -1.0), ("finger_right", 1.0)):
        centres = np.array([[side * (s + w / 2.0), ell / 2.0] for s in (start, end, end)])
        world = to_world(hand, centres)
        path = np.column_stack([times, world, np.full(3, hand[2])])
        bodies.append(Body(name, Shape.box(w, ell), 1.0, mu=gripper.mu, kinematic=True, path=path))
    return Scene(bodies, (), timestep=timestep, duration=float(times[-1]), gravity=(0.0, 0.0))


def replay_grasp(scene: Scene, mu: float) -> GraspReplay:
    """Simulate :func:`grasp_scene`'s scene and decide the grasp it ends in (module docstring)."""
    traj = simulate(scene)
    poses = traj.poses[-1]
    contacts = detect_contacts(
        scene.bodies, (), poses, np.zeros(len(scene.bodies)), 10.0 * scene.contact_distance
    )
    on_object = (contacts.body_a == 0) | (contacts.body_b == 0)
    sign = np.where(contacts.body_a[on_object] == 0, 1.0, -1.0)
    points = contacts.point[on_object]
    normals = contacts.normal[on_object] * sign[:, None]
    closure = None
    if len(points):
        contacts_held = tuple(Contact(p, n, mu=mu) for p, n in zip(points, normals))
        grasp = Grasp(contacts_held, center=poses[0, :2])
        closure = force_closure(grasp)
    return GraspReplay(traj, poses[0].copy(), points, normals, closure)
