"""The shipped mug as a body in space: a compound of convex pieces.

The mug of :func:`contactmech.grasp.mesh.mug_mesh` (a cup: the profile outer wall, rim,
inner wall and floor revolved about ``z`` in ``segments`` steps) is not convex, and 3-D
contacts need convex shapes. Its polyhedral solid splits exactly into convex pieces:

* the floor: the prism of the outer ``segments``-gon of ``radius``, ``0 <= z <= wall``;
* the wall: one piece per segment, the hull of the eight corners of the sector between two
  consecutive angles, radii ``radius - wall`` to ``radius``, ``wall <= z <= height``.

* the handle (``handle``): the three boxes of :func:`~contactmech.grasp.mesh.
  mug_handle_boxes` (two struts and the bar between them).

The pieces meet only along faces, so their union is the mug and the compound's mass
properties are the mug's (:meth:`~.spatial_bodies.SpatialShape.compound`); the handle's
struts are sunk 2 mm into the wall, as the grasp mesh's are, and that overlap (about 0.4 %
of the volume) counts twice in both. The body's
``position`` is the centre of mass; ``offset`` says where that lies above the base centre.

>>> mug = mug_shape(segments=12)
>>> len(mug.parts), round(float(mug.offset[2]), 6) > 0.03
(13, True)
"""

from __future__ import annotations

import math

import numpy as np

from contactmech.dynamics.spatial_bodies import SpatialShape
from contactmech.errors import InputError
from contactmech.grasp.mesh import mug_handle_boxes
from contactmech.validation import positive_float, positive_int

__all__ = ["mug_shape"]


def mug_shape(
    radius: float = 0.04,
    height: float = 0.1,
    wall: float = 0.005,
    segments: int = 48,
    where: str = "",
    handle: bool = False,
) -> SpatialShape:
    """The mug (defaults: the shipped one) as a compound of ``segments + 1`` convex pieces,
    and three more for a ``handle`` (module docstring)."""
    r = positive_float(radius, "radius", where)
    h = positive_float(height, "height", where)
    w = positive_float(wall, "wall", where)
    if not (w < r and w < h):
        raise InputError("wall", wall, "must be thinner than the radius and the height", where)
    n = positive_int(segments, "segments", low=3, where=where)
    angles = 2 * math.pi * np.arange(n + 1) / n
    ring = np.column_stack([np.cos(angles), np.sin(angles)])
    floor = SpatialShape.mesh(
        [[*(r * ring[k]), z] for k in range(n) for z in (0.0, w)], where=where
    )
    # every wall sector is the first one turned about z: one hull, n placements
    sector = SpatialShape.mesh(
        [[*(rho * ring[m]), z] for m in (0, 1) for rho in (r - w, r) for z in (w, h)], where=where
    )
    parts = [(floor, floor.offset, np.eye(3))]
    for k in range(n):
        c, s = math.cos(angles[k]), math.sin(angles[k])
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        parts.append((sector, turn @ sector.offset, turn))
    if handle:
        for row in mug_handle_boxes(r, h, w):
            parts.append((SpatialShape.box(row[3:], where), row[:3], np.eye(3)))
    return SpatialShape.compound(parts, where)
