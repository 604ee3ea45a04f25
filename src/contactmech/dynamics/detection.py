"""Contact detection for a whole scene: broad phase, narrow phase, materials.

``detect_contacts`` returns every contact with ``phi < contact_distance + m_a + m_b`` where
``m_i`` is body ``i``'s speculative margin (the distance it can travel in one step, supplied
by the stepper), so that fast bodies are caught before they pass through each other. Body
pairs come from :func:`~contactmech.dynamics.broadphase.sweep_and_prune`; each body is
tested against every half-plane by its bounding circle and against static polygons by their
bounding boxes. Kinematic bodies (:mod:`.kinematic`) are tested against dynamic bodies
only. Friction and restitution of each pair follow
:func:`~contactmech.dynamics.bodies.combine_friction` / ``combine_restitution``.

Contacts are ordered by pair: the body pairs ``(i, j)`` sorted, then each static geometry
``s`` against the bodies in index order (the step matches a contact with the previous
step's by this order). The loop is written once, as the kernel
:func:`~.detection_kernels.detect_kernel`, which the compiled step calls too.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.dynamics.bodies import Body, StaticGeometry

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
    each other (the links of one robot arm, :mod:`.robot_contacts`). Runs the scene kernel
    :func:`~.detection_kernels.detect_kernel` (module docstring).

    >>> from contactmech.dynamics.bodies import Shape
    >>> ground = StaticGeometry.halfplane([0, 0], [0, 1])
    >>> box = Body("b", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05])
    >>> c = detect_contacts([box], [ground], np.array([box.pose]), np.zeros(1), 1e-4)
    >>> c.point.round(12).tolist(), c.phi.round(12).tolist(), c.static.tolist()
    ([[-0.1, 0.0], [0.1, 0.0]], [0.0, 0.0], [0, 0])
    """
    from contactmech.dynamics.detection_kernels import pack_geometry, run_detection

    packed = pack_geometry(bodies, statics, groups)
    return run_detection(packed, poses, margins, contact_distance)
