"""Collision geometry of robot links and contact detection for scenes with robots.

Every link of a :class:`~contactmech.dynamics.arm.PlanarArm` becomes one or three collision
*elements*, ordinary :class:`~contactmech.dynamics.bodies.Body` shapes placed each step at the
link's pose, so that the narrow phase of :mod:`.collision` (and its dispatch table) serves
links exactly as it serves free bodies:

* ``box`` link: a ``length x width`` rectangle centred on the link's midpoint, along the link;
* ``capsule`` link: the same rectangle as its core plus two circles of radius ``width / 2``
  centred on the link's two joints. The union is exactly the capsule (the rectangle's corners
  lie on the circles). Where a flat capsule touches a surface, the core's corner and the end
  circle report the same contact; such duplicates (same element pair, points within
  ``DUPLICATE_DISTANCE`` of the width, parallel normals) are merged, keeping the deeper one.

Links collide with free bodies, static geometry and the links of *other* arms, never with the
links of their own arm (adjacent links overlap at every joint; a planar chain's self-collision
is left out, as in most planar teaching simulators).

Element numbering: in a :class:`~contactmech.dynamics.detection.ContactSet` of a scene with
``B`` free bodies, ``body_a``/``body_b`` index ``0 .. B-1`` for the bodies and ``B + e`` for
element ``e`` of :class:`LinkGeometry`.

>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("a", links=(Link(1.0, 1.0, width=0.1),))
>>> geo = link_geometry([arm])
>>> geo.robot.tolist(), geo.link.tolist(), geo.end.tolist()
([0, 0, 0], [0, 0, 0], [-1, 0, 1])
>>> element_poses(geo, [arm], [np.array([np.pi / 2])]).round(12).tolist()
[[0.0, 0.5, 1.570796326795], [0.0, 0.0, 1.570796326795], [0.0, 1.0, 1.570796326795]]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

from contactmech.dynamics.arm import LinkShape, PlanarArm
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.detection_kernels import PackedGeometry, pack_geometry, run_detection

__all__ = [
    "DUPLICATE_DISTANCE",
    "LinkGeometry",
    "detect_with_robots",
    "element_margins",
    "element_poses",
    "link_geometry",
    "link_margins_kernel",
    "pack_with_robots",
]

#: Contacts of one element pair closer than this fraction of the link width are one contact.
DUPLICATE_DISTANCE = 1e-6


@dataclass(frozen=True, eq=False)
class LinkGeometry:
    """The collision elements of every link of a scene's arms (``E`` elements).

    ``elements``: the shapes as bodies (only their shape, ``mu`` and ``restitution`` are
    used); ``robot (E,)`` and ``link (E,)``: the arm and link each belongs to; ``end (E,)``:
    ``-1`` for a link's core (placed at the link's midpoint), ``0``/``1`` for a capsule's
    circle at the link's first/second joint.
    """

    elements: tuple[Body, ...]
    robot: np.ndarray
    link: np.ndarray
    end: np.ndarray

    def __len__(self) -> int:
        return len(self.elements)


def link_geometry(arms: Sequence[PlanarArm]) -> LinkGeometry:
    """The collision elements of ``arms`` (module docstring), arm by arm, link by link."""
    elements: list[Body] = []
    robot: list[int] = []
    link: list[int] = []
    end: list[int] = []
    for r, arm in enumerate(arms):
        for i, ln in enumerate(arm.links):
            name = f"{arm.name}.link{i}"
            parts = [(-1, Shape.box(ln.length, ln.width, name))]
            if ln.shape == LinkShape.CAPSULE:
                cap = Shape.circle(ln.width / 2.0, name)
                parts += [(0, cap), (1, cap)]
            for e, shape in parts:
                elements.append(Body(name, shape, mass=ln.mass, mu=ln.mu))
                robot.append(r)
                link.append(i)
                end.append(e)
    as_int = lambda x: np.array(x, dtype=int)  # noqa: E731
    return LinkGeometry(tuple(elements), as_int(robot), as_int(link), as_int(end))


def element_poses(
    geometry: LinkGeometry, arms: Sequence[PlanarArm], q: Sequence[np.ndarray]
) -> np.ndarray:
    """World poses ``(E, 3)`` of the elements for joint angles ``q[r] (n_r,)`` of each arm
    (float arrays, not checked again: :meth:`~.arm.PlanarArm.joint_positions_checked`)."""
    out = np.zeros((len(geometry), 3))
    joints = [arm.joint_positions_checked(qr) for arm, qr in zip(arms, q, strict=True)]
    angles = [arm.link_angles_checked(qr) for arm, qr in zip(arms, q, strict=True)]
    for e in range(len(geometry)):
        r, i, end = int(geometry.robot[e]), int(geometry.link[e]), int(geometry.end[e])
        p = joints[r]
        out[e, :2] = 0.5 * (p[i] + p[i + 1]) if end < 0 else p[i + end]
        out[e, 2] = angles[r][i]
    return out


def element_margins(
    geometry: LinkGeometry,
    arms: Sequence[PlanarArm],
    q: Sequence[np.ndarray],
    qd: Sequence[Sequence[np.ndarray]],
    h: float,
) -> np.ndarray:
    """Speculative margins ``(E,)``: how far each element can move in one step, ``h`` times
    the largest speed of a point of its link (a rigid link's point speed is largest at one of
    its joints or at the rim, ``|v_joint| + |phi_dot| width / 2``) for each set of rates
    ``qd[s][r] (n_r,)`` (pass the pre-step and the free rates: the larger counts)."""
    out = np.zeros(len(geometry))
    for r, arm in enumerate(arms):
        rates = np.array([np.asarray(rate[r], dtype=float) for rate in qd])
        per_link = link_margins_kernel(
            arm.joint_positions_checked(q[r]), rates, arm.widths, float(h)
        )
        mine = geometry.robot == r
        out[mine] = per_link[geometry.link[mine]]
    return out


@njit(cache=True)
def link_margins_kernel(
    joints: np.ndarray, rates: np.ndarray, widths: np.ndarray, h: float
) -> np.ndarray:
    """Per link ``(n,)``: ``h`` times the largest speed of its points over the rate sets
    ``rates (S, n)``, for joint positions ``joints (n + 1, 2)`` and link widths ``(n,)``: the
    larger speed of its two joints plus the rim's ``|phi_dot_i| width_i / 2``, with joint
    ``k`` moving at ``sum_{j < k} phi_dot_j perp(p_(j+1) - p_j)`` (``phi_dot`` the absolute
    link rates, cumulative sums of the joint rates)."""
    n = len(widths)
    out = np.zeros(n)
    speed = np.empty(n + 1)
    for s in range(rates.shape[0]):
        vx = vy = omega = 0.0
        speed[0] = 0.0
        for j in range(n):
            omega += rates[s, j]
            vx -= omega * (joints[j + 1, 1] - joints[j, 1])
            vy += omega * (joints[j + 1, 0] - joints[j, 0])
            speed[j + 1] = math.hypot(vx, vy)
        omega = 0.0
        for i in range(n):
            omega += rates[s, i]
            reach = h * (max(speed[i], speed[i + 1]) + abs(omega) * widths[i] / 2.0)
            out[i] = max(out[i], reach)
    return out


def detect_with_robots(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    geometry: LinkGeometry,
    poses: np.ndarray,
    link_poses: np.ndarray,
    margins: np.ndarray,
    link_margins: np.ndarray,
    contact_distance: float,
    packed: PackedGeometry | None = None,
) -> ContactSet:
    """Contacts of bodies ``poses (B, 3)`` and link elements ``link_poses (E, 3)``.

    Element ``e`` is body index ``B + e`` in the result (module docstring); contacts between
    elements of one arm are dropped and a capsule's duplicate contacts merged. ``packed``:
    the scene of :func:`pack_with_robots` (packed here when ``None``; a loop packs it once).
    """
    n_bodies = len(bodies)
    all_poses = np.vstack([poses.reshape(-1, 3), link_poses.reshape(-1, 3)])
    all_margins = np.concatenate([margins, link_margins])
    g = pack_with_robots(bodies, statics, geometry) if packed is None else packed
    found = run_detection(g, all_poses, all_margins, contact_distance)
    if not len(found) or not len(geometry):
        return found
    return found.subset(np.flatnonzero(_not_duplicate(found, geometry, n_bodies)))


def pack_with_robots(
    bodies: Sequence[Body], statics: Sequence[StaticGeometry], geometry: LinkGeometry
) -> PackedGeometry:
    """The bodies, then the link elements (one group per arm: its links never collide with
    each other), and the static geometry packed for :func:`detect_with_robots`
    (:func:`~.detection_kernels.pack_geometry`)."""
    groups = np.concatenate([-np.ones(len(bodies), dtype=int), geometry.robot])
    return pack_geometry(list(bodies) + list(geometry.elements), statics, groups)


def _not_duplicate(found: ContactSet, geometry: LinkGeometry, n_bodies: int) -> np.ndarray:
    """Mask of contacts to keep: a capsule's end circle and core corner that report one
    contact (same link and partner, coincident points, parallel normals) keep the deeper."""
    keep = np.ones(len(found), dtype=bool)
    link_of = np.concatenate([-np.ones(n_bodies, dtype=int), np.arange(len(geometry))])

    def key(k: int) -> tuple[int, int, int, int, int]:
        a, b = int(found.body_a[k]), int(found.body_b[k])
        ea, eb = link_of[a], link_of[b] if b >= 0 else -1
        la = (int(geometry.robot[ea]), int(geometry.link[ea])) if ea >= 0 else (-1, a)
        lb = (int(geometry.robot[eb]), int(geometry.link[eb])) if eb >= 0 else (-1, b)
        return (*la, *lb, int(found.static[k]))

    groups: dict[tuple[int, int, int, int, int], list[int]] = {}
    linked = (found.body_a >= n_bodies) | (found.body_b >= n_bodies)
    for k in np.flatnonzero(linked).tolist():  # body-body contacts are left as they are
        groups.setdefault(key(k), []).append(k)
    widths = np.array([e.shape.radius for e in geometry.elements])
    for members in groups.values():
        if len(members) < 2:
            continue
        for i, k in enumerate(members):
            for j in members[:i]:
                if not keep[j]:
                    continue
                a = int(found.body_a[k])
                e = a - n_bodies if a >= n_bodies else int(found.body_b[k]) - n_bodies
                tol = DUPLICATE_DISTANCE * max(float(widths[e]), 1e-300)
                close = np.hypot(*(found.point[k] - found.point[j])) <= tol
                parallel = float(found.normal[k] @ found.normal[j]) > 1.0 - 1e-9
                if close and parallel:
                    drop = k if found.phi[k] >= found.phi[j] else j
                    keep[drop] = False
                    if drop == k:
                        break
    return keep
