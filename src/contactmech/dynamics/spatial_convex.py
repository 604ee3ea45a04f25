"""Contact between any two convex shapes in space: GJK, EPA and face clipping.

Every shape is a *core* swept by a ball of radius ``r`` (van den Bergen, Collision Detection
in Interactive 3D Environments, 2003, §4.3.3): a sphere is a point with ``r`` its radius, a
capsule a segment with ``r`` its radius; a box, a convex mesh and a cylinder are their own
cores (``r = 0``). Each core has a support function ``s(d) = argmax_{x in core} d . x``:

* point ``c``: ``c``; segment ``c +- (L / 2) a``: the end with ``a . d >= 0``;
* cylinder (radius ``rho``, axis ``a``, length ``L``): ``c + sign(a . d) (L / 2) a + rho u``
  with ``u`` the unit part of ``d`` normal to ``a``;
* polytope (box, mesh): the vertex of largest ``d . v``.

The distance of two cores is the distance of the origin from their Minkowski difference
``M = A - B`` (support ``s_A(d) - s_B(-d)``): GJK (Gilbert, Johnson and Keerthi 1988; the
closest point of each simplex by Ericson, Real-Time Collision Detection, 2005, §5.1) while
they are apart, and the expanding polytope algorithm (EPA; van den Bergen 2001) for the
depth and direction of least penetration when the cores overlap or touch. Two point or
segment cores (capsules) meet in closed form (closest points of two segments, Ericson
§5.1.9), whose difference has no volume for EPA. The contact normal ``n`` points into the
first body, ``phi = |p_A - p_B| - r_A - r_B`` (or minus the penetration depth).

Manifold (as Jolt Physics and Box2D build it): the *supporting features* of the two shapes
along the normal — a polytope's face whose outward normal is most aligned, a cylinder's cap
(``CAP_POINTS`` rim points) or its side line, a capsule's segment — are clipped: the
incident feature against the side planes (edges extruded along ``n``) of the reference
polygon (the better-aligned one; ties go to the first body), each clipped point's ``phi``
measured along ``n`` to the reference plane. Points with ``phi < reach`` are kept, with the
exact GJK/EPA point when it is deeper than every clipped one (a tilted cylinder's rim); at
most four remain (:func:`~.spatial_manifold.reduce_manifold`). Parallel capsules give the
overlap of their segments. The contact point reported is midway between the two surfaces,
so exchanging the bodies only flips the normals.

The method runs compiled (:mod:`.spatial_convex_kernels`, the clipping in
:mod:`.spatial_manifold_kernels`): the functions here are its Python
fronts on :class:`~.spatial_manifold.Placed3` shapes, and the compiled detection of
:mod:`.spatial_kernels` calls the same kernels.

>>> from contactmech.dynamics.spatial_bodies import SpatialShape
>>> from contactmech.dynamics.spatial_manifold import Placed3
>>> rod = SpatialShape.capsule(0.02, 0.2)
>>> lying = np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # axis along x
>>> a = Placed3(rod, np.array([0.0, 0.0, 0.07]), lying)
>>> b = Placed3(SpatialShape.box([0.4, 0.4, 0.1]), np.zeros(3), np.eye(3))
>>> rows = convex_pair(a, b, reach=0.1)
>>> sorted(round(float(p[0]), 9) for p, _, _ in rows), [round(f, 12) for _, _, f in rows]
([-0.1, 0.1], [0.0, 0.0])
"""

from __future__ import annotations

import numpy as np

from contactmech.dynamics.spatial_convex_kernels import (
    CAP_POINTS,
    KIND_MESH,
    body_core_kernel,
    closest_segment_points,
    epa_kernel,
    gjk_kernel,
    shape_code,
)
from contactmech.dynamics.spatial_manifold import Placed3, Rows
from contactmech.dynamics.spatial_manifold_kernels import convex_pair_kernel

__all__ = ["CAP_POINTS", "Core", "closest_segment_points", "convex_pair", "epa", "gjk"]

#: One point of the simplex: ``(a - b, a, b)``.
Vertex = tuple[np.ndarray, np.ndarray, np.ndarray]

_NO_VERTICES = np.zeros((0, 3))
_NO_FACES = np.zeros((0, 4), dtype=np.int64)


class Core:
    """A placed convex shape as the kernels' core (:func:`~.spatial_convex_kernels.
    body_core_kernel`): ``packed``, and a polytope's world ``vertices (V, 3)``, outward unit
    ``face_normals (F, 3)`` and ``faces (F, M)`` (vertex index rows padded with ``-1``;
    empty for the other shapes)."""

    __slots__ = ("packed",)

    def __init__(self, body: Placed3) -> None:
        shape = body.shape
        kind, dims = shape_code(shape)
        mesh = kind == KIND_MESH
        self.packed = body_core_kernel(
            kind,
            dims,
            float(shape.bounding_radius),
            np.ascontiguousarray(body.center, dtype=float),
            np.ascontiguousarray(body.R, dtype=float),
            np.ascontiguousarray(shape.vertices, dtype=float) if mesh else _NO_VERTICES,
            np.ascontiguousarray(shape.face_normals, dtype=float) if mesh else _NO_VERTICES,
            np.ascontiguousarray(shape.faces, dtype=np.int64) if mesh else _NO_FACES,
        )

    @property
    def vertices(self) -> np.ndarray:
        return self.packed[7]

    @property
    def face_normals(self) -> np.ndarray:
        return self.packed[8]

    @property
    def faces(self) -> np.ndarray:
        return self.packed[9]


def gjk(
    a: Core, b: Core, limit: float = np.inf
) -> tuple[float, np.ndarray, np.ndarray, list[Vertex]]:
    """Distance of two cores and their closest points ``(dist, p_a, p_b, simplex)``;
    ``dist = 0`` when they touch or overlap, with the last simplex (for :func:`epa`). Stops
    early with ``dist = inf`` once a support plane separates them by more than ``limit``
    (:func:`~.spatial_convex_kernels.gjk_kernel`)."""
    sw, sa, sb = np.empty((4, 3)), np.empty((4, 3)), np.empty((4, 3))
    dist, pa, pb, count = gjk_kernel(a.packed, b.packed, float(limit), sw, sa, sb)
    return dist, pa, pb, [(sw[i], sa[i], sb[i]) for i in range(count)]


def epa(
    a: Core, b: Core, simplex: list[Vertex]
) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Least penetration of two touching or overlapping cores: ``(depth, n, p_a, p_b)``
    with ``n`` the outward normal of ``M`` there (``A`` must move along ``-n``;
    :func:`~.spatial_convex_kernels.epa_kernel`)."""
    sw, sa, sb = np.zeros((4, 3)), np.zeros((4, 3)), np.zeros((4, 3))
    for i, (w, pa, pb) in enumerate(simplex):
        sw[i], sa[i], sb[i] = w, pa, pb
    return epa_kernel(a.packed, b.packed, sw, sa, sb, len(simplex))


def convex_pair(a: Placed3, b: Placed3, reach: float) -> Rows:
    """Contacts of two placed convex shapes (module docstring); normals into ``a``
    (:func:`~.spatial_manifold_kernels.convex_pair_kernel`)."""
    out = np.empty((8, 7))
    k = convex_pair_kernel(Core(a).packed, Core(b).packed, float(reach), out, 0)
    return [(out[i, :3].copy(), out[i, 3:6].copy(), float(out[i, 6])) for i in range(k)]
