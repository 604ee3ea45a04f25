"""Contact detection for a whole scene: broad phase, narrow phase, materials.

``detect_contacts`` returns every contact with ``phi < contact_distance + m_a + m_b`` where
``m_i`` is body ``i``'s speculative margin (the distance it can travel in one step, supplied
by the stepper), so that fast bodies are caught before they pass through each other. Body
pairs come from :func:`~contactmech.dynamics.broadphase.sweep_and_prune`; each body is
tested against every half-plane by its bounding circle and against static polygons by their
bounding boxes. Kinematic bodies (:mod:`.kinematic`) are tested against dynamic bodies
only. Friction and restitution of each pair follow
:func:`~contactmech.dynamics.bodies.combine_friction` / ``combine_restitution``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.dynamics.bodies import (
    Body,
    ShapeType,
    StaticGeometry,
    combine_friction,
    combine_restitution,
)
from contactmech.dynamics.broadphase import aabbs, overlaps, sweep_and_prune
from contactmech.dynamics.collision import Placed, collide, place, place_static

__all__ = ["ContactSet", "detect_contacts"]


@dataclass(frozen=True, eq=False)
class ContactSet:
    """``K`` contacts as arrays (one contact per row).

    ``body_a (K,)`` is the body the ``normal (K, d)`` points into; ``body_b (K,)`` the other
    body or ``-1`` for static geometry (then ``static (K,)`` is its index, else ``-1``).
    ``point (K, d)`` (``d`` = 2 in the plane, 3 in space), signed distance ``phi (K,)``,
    pair ``mu (K,)`` and ``restitution (K,)``.
    """

    body_a: np.ndarray
    body_b: np.ndarray
    static: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    phi: np.ndarray
    mu: np.ndarray
    restitution: np.ndarray

    def __len__(self) -> int:
        return int(self.phi.shape[0])

    @classmethod
    def empty(cls, dim: int = 2) -> ContactSet:
        """No contacts, with ``point`` and ``normal`` of shape ``(0, dim)``."""
        i, f = np.zeros(0, dtype=int), np.zeros(0)
        return cls(i, i, i, np.zeros((0, dim)), np.zeros((0, dim)), f, f, f)

    def subset(self, idx: np.ndarray) -> ContactSet:
        """The contacts ``idx`` (indices or a mask), in that order."""
        return ContactSet(
            self.body_a[idx],
            self.body_b[idx],
            self.static[idx],
            self.point[idx],
            self.normal[idx],
            self.phi[idx],
            self.mu[idx],
            self.restitution[idx],
        )


def _bounds(placed: Placed) -> np.ndarray:
    v = placed.vertices
    return np.concatenate([v.min(axis=0), v.max(axis=0)])


def detect_contacts(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    groups: np.ndarray | None = None,
) -> ContactSet:
    """All contacts of ``bodies`` at ``poses (B, 3)`` with speculative ``margins (B,)``.

    ``groups (B,)`` (optional): bodies with the same group ``>= 0`` are never tested against
    each other (the links of one robot arm, :mod:`.robot_contacts`).
    """
    placed = [place(b.shape, p) for b, p in zip(bodies, poses, strict=True)]
    radii = np.array([b.shape.radius for b in bodies])
    rows: list[tuple[int, int, int, np.ndarray, np.ndarray, np.ndarray, float, float]] = []

    def add(
        a: int,
        b: int,
        s: int,
        found: tuple[np.ndarray, np.ndarray, np.ndarray],
        mu: float,
        e: float,
    ) -> None:
        points, normals, phi = found
        if len(phi):
            rows.append((a, b, s, points, normals, phi, mu, e))

    boxes = aabbs(poses[:, :2], radii, margins)
    kinematic = np.array([b.kinematic for b in bodies], dtype=bool)
    for i, j in sweep_and_prune(boxes):
        if kinematic[i] and kinematic[j]:
            continue  # both motions prescribed: nothing to resolve
        if groups is not None and groups[i] >= 0 and groups[i] == groups[j]:
            continue
        margin = contact_distance + margins[i] + margins[j]
        bi, bj = bodies[i], bodies[j]
        add(
            i,
            j,
            -1,
            collide(placed[i], placed[j], margin),
            combine_friction(bi.mu, bj.mu),
            combine_restitution(bi.restitution, bj.restitution),
        )
    for s, geometry in enumerate(statics):
        other = place_static(geometry)
        if geometry.type is ShapeType.HALFPLANE:
            reach = (poses[:, :2] - geometry.point) @ geometry.normal - radii - margins
            near = np.flatnonzero(reach < contact_distance)
        else:
            near = np.flatnonzero(overlaps(boxes, _bounds(other)[None, :]))
        for i in near[~kinematic[near]].tolist():
            body = bodies[i]
            add(
                i,
                -1,
                s,
                collide(placed[i], other, contact_distance + margins[i]),
                combine_friction(body.mu, geometry.mu),
                combine_restitution(body.restitution, geometry.restitution),
            )
    if not rows:
        return ContactSet.empty()
    counts = [len(r[5]) for r in rows]

    def column(k: int, dtype: type = float) -> np.ndarray:
        return np.repeat(np.array([r[k] for r in rows], dtype=dtype), counts)

    return ContactSet(
        body_a=column(0, int),
        body_b=column(1, int),
        static=column(2, int),
        point=np.vstack([r[3] for r in rows]),
        normal=np.vstack([r[4] for r in rows]),
        phi=np.concatenate([r[5] for r in rows]),
        mu=column(6),
        restitution=column(7),
    )
