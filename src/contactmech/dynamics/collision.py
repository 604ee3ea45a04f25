"""Narrow-phase collision detection: signed distances, contact points and normals.

Every routine ``collide(a, b, margin)`` takes two placed shapes (world frame) and returns the
contacts whose signed distance ``phi`` is below ``margin`` as arrays ``points (k, 2)``,
``normals (k, 2)``, ``phi (k,)``:

* ``normal`` points from ``b`` into ``a`` (the direction in which the contact pushes ``a``;
  ``b`` is pushed along ``-normal``), the project's "normal into the body" convention;
* ``phi`` is the signed distance along the normal: ``> 0`` apart, ``< 0`` penetrating;
* ``point`` is the midpoint between the two surfaces along the normal.

Pairs (``BOX`` uses the polygon routines; static geometry is always ``b``):

=====================  ==========================================================
circle - circle        centre distance minus radii
circle - polygon       closest boundary point (outside) or least-penetrated face (inside)
polygon - polygon      separating-axis test; reference face = face of largest separation,
                       incident face of the other polygon clipped to the reference face's
                       side planes -> up to two points (a face contact gives two)
any - half-plane       circle: its lowest point; polygon: every vertex below the margin
=====================  ==========================================================

The separating-axis separation of two apart polygons is a lower bound of their distance
(exact for face-vertex configurations), which is conservative for speculative contacts.

The formulas are written once, as the numba kernels of :mod:`.collision_kernels`:
:data:`NARROW_PHASE` maps each pair of placed types to its kernel, :func:`collide` calls it
from Python, and the compiled detection calls the same kernels. :func:`place` puts a body
in the world with :func:`~.collision_kernels.place_rows_kernel`, which the compiled step
calls too.

>>> from contactmech.dynamics.bodies import Shape
>>> a = place(Shape.circle(1.0), np.array([0.0, 1.5, 0.0]))
>>> b = place(Shape.circle(0.5), np.zeros(3))
>>> points, normals, phi = collide(a, b, margin=0.1)
>>> points.tolist(), normals.tolist(), phi.tolist()
([[0.0, 0.5]], [[0.0, 1.0]], [0.0])
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from contactmech.dynamics.bodies import SHAPES, Shape, ShapeType, StaticGeometry
from contactmech.dynamics.collision_kernels import (
    circle_circle_kernel,
    circle_halfplane_kernel,
    circle_polygon_kernel,
    place_rows_kernel,
    polygon_circle_kernel,
    polygon_halfplane_kernel,
    polygon_polygon_kernel,
)
from contactmech.errors import InputError

__all__ = [
    "NARROW_PHASE",
    "PLACE",
    "PLACERS",
    "Placed",
    "collide",
    "place",
    "place_static",
]

Contacts = tuple[np.ndarray, np.ndarray, np.ndarray]

_NO_ROWS = np.zeros((0, 4))
_NO_ROWS.setflags(write=False)


@dataclass(frozen=True, eq=False)
class Placed:
    """A shape placed in the world. ``type`` is CIRCLE, POLYGON (boxes too) or HALFPLANE.

    ``center`` ``(2,)`` (circle/polygon centroid, or a point of a half-plane's boundary);
    ``rows`` ``(N, 4)`` the kernels' rows ``(v_x, v_y, n_x, n_y)``: world vertex and outward
    edge normal of a polygon, the single row ``(p_x, p_y, n_x, n_y)`` of a half-plane, none
    for a circle. :attr:`vertices` and :attr:`normals` ``(N, 2)`` are views of them (a
    half-plane has no vertices and its normal as ``normals[0]``).
    """

    type: ShapeType
    center: np.ndarray
    radius: float
    rows: np.ndarray

    @property
    def vertices(self) -> np.ndarray:
        """``(N, 2)`` world vertices of a polygon (none for circles and half-planes)."""
        return self.rows[:0, 0:2] if self.type is ShapeType.HALFPLANE else self.rows[:, 0:2]

    @property
    def normals(self) -> np.ndarray:
        """``(N, 2)`` outward edge normals of a polygon; ``normals[0]`` of a half-plane."""
        return self.rows[:, 2:4]


def _place_circle(shape: Shape, pose: np.ndarray) -> Placed:
    center = np.array([pose[0], pose[1]], dtype=float)
    return Placed(ShapeType.CIRCLE, center, shape.radius, _NO_ROWS)


def _place_polygon(shape: Shape, pose: np.ndarray) -> Placed:
    rows = np.empty((len(shape.vertices), 4))
    body = np.ascontiguousarray(np.hstack([shape.vertices, shape.normals]), dtype=float)
    place_rows_kernel(body, float(pose[0]), float(pose[1]), float(pose[2]), rows)
    center = np.array([pose[0], pose[1]], dtype=float)
    return Placed(ShapeType.POLYGON, center, shape.radius, rows)


Place = Callable[[Shape, np.ndarray], Placed]

#: How each geometry of the shape table :data:`~.bodies.SHAPES` is put into the world.
PLACERS: dict[ShapeType, Place] = {
    ShapeType.CIRCLE: _place_circle,
    ShapeType.POLYGON: _place_polygon,
}

#: The placer of each body shape type (derived from :data:`~.bodies.SHAPES`: a box is placed
#: as a polygon); the placed type keys :data:`NARROW_PHASE`.
PLACE: dict[ShapeType, Place] = {
    kind: PLACERS[row.geometry] for kind, row in SHAPES.items() if row.body
}


def place(shape: Shape, pose: np.ndarray) -> Placed:
    """World geometry of a body ``shape`` at ``pose`` ``(x, y, theta)`` (via :data:`PLACE`)."""
    try:
        placer = PLACE[shape.type]
    except KeyError:
        raise InputError("shape", shape.type.value, "cannot be a body's shape") from None
    return placer(shape, pose)


def place_static(geometry: StaticGeometry) -> Placed:
    """World geometry of a static half-plane or polygon."""
    if geometry.type is ShapeType.HALFPLANE:
        row = np.array([[*geometry.point, *geometry.normal]], dtype=float)
        return Placed(ShapeType.HALFPLANE, np.array(geometry.point, dtype=float), np.inf, row)
    assert geometry.shape is not None
    return place(geometry.shape, np.array([geometry.point[0], geometry.point[1], 0.0]))


PairKernel = Callable[..., int]
"""``kernel(ca, ra, pa, cb, rb, pb, margin, out) -> count`` (:mod:`.collision_kernels`)."""

#: Narrow-phase kernel of each pair of placed types ``(a.type, b.type)`` (boxes are placed
#: as polygons; the second shape may be static). The compiled dispatcher
#: :func:`~.collision_kernels.narrow_phase_kernel` is tested to cover exactly these pairs.
NARROW_PHASE: dict[tuple[ShapeType, ShapeType], PairKernel] = {
    (ShapeType.CIRCLE, ShapeType.CIRCLE): circle_circle_kernel,
    (ShapeType.CIRCLE, ShapeType.POLYGON): circle_polygon_kernel,
    (ShapeType.POLYGON, ShapeType.CIRCLE): polygon_circle_kernel,
    (ShapeType.POLYGON, ShapeType.POLYGON): polygon_polygon_kernel,
    (ShapeType.CIRCLE, ShapeType.HALFPLANE): circle_halfplane_kernel,
    (ShapeType.POLYGON, ShapeType.HALFPLANE): polygon_halfplane_kernel,
}


def collide(a: Placed, b: Placed, margin: float) -> Contacts:
    """Contacts of ``a`` against ``b`` with ``phi < margin`` (normals into ``a``): ``points
    (k, 2)``, ``normals (k, 2)``, ``phi (k,)`` from the pair's kernel in :data:`NARROW_PHASE`."""
    out = np.empty((max(2, a.rows.shape[0]), 5))
    kernel = NARROW_PHASE[(a.type, b.type)]
    k = kernel(a.center, a.radius, a.rows, b.center, b.radius, b.rows, float(margin), out)
    return out[:k, 0:2].copy(), out[:k, 2:4].copy(), out[:k, 4].copy()
