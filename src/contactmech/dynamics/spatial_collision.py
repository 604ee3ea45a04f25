"""Narrow phase in space: contact points, normals and signed distances of shape pairs.

Each function returns rows ``(point (3,), normal (3,), phi)`` for one pair, with the normal
pointing *into the first body* of the pair (the direction the contact pushes it; design
notes) and ``phi`` the signed distance along it (``< 0`` penetrating). Only points with
``phi < reach`` are returned (``reach`` = contact distance plus the speculative margins).
:data:`PAIRS` maps a pair of shape types to its exact special function; every other pair
(capsules, cylinders and convex meshes with anything) goes to the general convex method of
:mod:`.spatial_convex` (GJK, EPA and face clipping), so every pair of body shapes meets.

Manifolds: a box or cylinder resting on a face touches along a polygon; its corners (at most
four, :func:`reduce_manifold`) are the contacts, so boxes rest flat without rocking.

* shape–plane: the shape's support points below ``reach``: a sphere's lowest point, a
  box's or a convex mesh's vertices, a capsule's two end spheres, a cylinder's deepest rim
  point per cap and four rim points per cap (its flat face);
* sphere–sphere and sphere–box: the closest points (inside a box, the nearest face);
* box–box: separating axes (3 + 3 face normals, 9 edge cross products; Gottschalk, Lin and
  Manocha 1996). A face axis clips the incident face of the other box against the
  reference face's side planes (Sutherland–Hodgman); an edge axis gives one contact at the
  closest points of the two support edges. Face axes are preferred unless an edge axis
  separates more by a relative ``5 %`` (plus ``1e-4`` of the box size; as Box2D and ODE
  do, to keep manifolds stable).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from contactmech.dynamics.spatial_bodies import SpatialShapeType
from contactmech.dynamics.spatial_convex import convex_pair
from contactmech.dynamics.spatial_manifold import (
    Placed3,
    Rows,
    clip_polygon,
    dedupe_rows,
    reduce_manifold,
)

__all__ = ["PAIRS", "Placed3", "collide_pair", "reduce_manifold", "shape_plane"]

#: Rim points per cylinder cap tested against a plane (besides the deepest one).
RIM_POINTS = 4
#: An edge axis beats the best face axis only when it separates more by this fraction.
EDGE_PREFERENCE = 0.05


def shape_plane(body: Placed3, point: np.ndarray, normal: np.ndarray, reach: float) -> Rows:
    """Contacts of a placed shape with the half-space below the plane (``normal`` outward)."""
    shape, c = body.shape, body.center
    kind = shape.type
    cand: list[tuple[np.ndarray, float]] = []
    if kind is SpatialShapeType.SPHERE:
        cand.append((c - shape.radius * normal, float(normal @ (c - point)) - shape.radius))
    elif kind is SpatialShapeType.BOX:
        for v in body.corners():
            cand.append((v, float(normal @ (v - point))))
    elif kind is SpatialShapeType.MESH:
        for v in body.center + shape.vertices @ body.R.T:
            cand.append((v, float(normal @ (v - point))))
    elif kind is SpatialShapeType.CAPSULE:
        a = body.axis() * (0.5 * shape.length)
        for e in (c - a, c + a):
            cand.append((e - shape.radius * normal, float(normal @ (e - point)) - shape.radius))
    elif kind is SpatialShapeType.CYLINDER:
        a = body.axis()
        radial = -(normal - (normal @ a) * a)
        b1, b2 = body.R[:, 0], body.R[:, 1]
        for e in (c - 0.5 * shape.length * a, c + 0.5 * shape.length * a):
            rims = [
                e + shape.radius * (np.cos(t) * b1 + np.sin(t) * b2)
                for t in 2.0 * np.pi * np.arange(RIM_POINTS) / RIM_POINTS
            ]
            size = float(np.linalg.norm(radial))
            if size > 1e-9:
                rims.append(e + shape.radius * radial / size)
            for p in rims:
                cand.append((p, float(normal @ (p - point))))
    else:  # pragma: no cover - PLANE bodies are refused by SpatialBody
        raise AssertionError(kind)
    rows = [(p, normal, phi) for p, phi in cand if phi < reach]
    return dedupe_rows(reduce_manifold(rows))


def sphere_sphere(a: Placed3, b: Placed3, reach: float) -> Rows:
    """Two balls: normal from ``b``'s centre to ``a``'s, point on ``b``'s surface."""
    d = a.center - b.center
    dist = float(np.linalg.norm(d))
    phi = dist - a.shape.radius - b.shape.radius
    if phi >= reach:
        return []
    n = d / dist if dist > 0 else np.array([0.0, 0.0, 1.0])
    return [(b.center + b.shape.radius * n, n, phi)]


def sphere_box(a: Placed3, b: Placed3, reach: float) -> Rows:
    """A ball ``a`` and a box ``b``: the box point closest to the centre (or, from inside,
    the nearest face); the normal points into the ball."""
    half = 0.5 * b.shape.size
    local = b.R.T @ (a.center - b.center)
    closest = np.clip(local, -half, half)
    d = local - closest
    dist = float(np.linalg.norm(d))
    if dist > 0.0:
        n_local, phi = d / dist, dist - a.shape.radius
    else:  # centre inside the box: leave through the nearest face
        gaps = half - np.abs(local)
        i = int(np.argmin(gaps))
        n_local = np.zeros(3)
        n_local[i] = 1.0 if local[i] >= 0 else -1.0
        closest = local.copy()
        closest[i] = half[i] * n_local[i]
        phi = -float(gaps[i]) - a.shape.radius
    if phi >= reach:
        return []
    return [(b.center + b.R @ closest, b.R @ n_local, phi)]


def box_box(a: Placed3, b: Placed3, reach: float) -> Rows:
    """Two boxes by separating axes (module docstring); normals point into ``a``."""
    ha, hb = 0.5 * a.shape.size, 0.5 * b.shape.size
    t = b.center - a.center
    scale = max(float(ha.max()), float(hb.max()))
    face_axes = np.concatenate([a.R.T, b.R.T])  # (6, 3)
    face_seps = _separations(face_axes, t, a.R, ha, b.R, hb).tolist()
    # a's faces unless b's separate more beyond rounding: ties (parallel faces) resolve the
    # same way in every frame, so the manifold moves with a rigid motion (argmax: the first)
    ka = int(np.argmax(face_seps[:3]))
    kb = 3 + int(np.argmax(face_seps[3:]))
    k_face = kb if face_seps[kb] > face_seps[ka] + 1e-9 * scale else ka
    best_face = (face_seps[k_face], k_face, face_axes[k_face])
    # edge axes a_i x b_j, in the order i then j; nearly parallel edges give no axis
    crossed = np.cross(a.R.T[:, None, :], b.R.T[None, :, :]).reshape(9, 3)
    sizes = np.linalg.norm(crossed, axis=1)
    best_edge: tuple[float, int, int, np.ndarray] | None = None
    valid = np.flatnonzero(sizes >= 1e-6)
    if len(valid):
        axes = crossed[valid] / sizes[valid, None]
        seps = _separations(axes, t, a.R, ha, b.R, hb)
        m = int(np.argmax(seps))
        best_edge = (float(seps[m]), int(valid[m]) // 3, int(valid[m]) % 3, axes[m])
    face_sep = best_face[0]
    if face_sep >= reach:
        return []
    if (
        best_edge is not None
        and best_edge[0] > face_sep + EDGE_PREFERENCE * abs(face_sep) + 1e-4 * scale
    ):
        if best_edge[0] >= reach:
            return []
        return _edge_contact(a, b, ha, hb, t, best_edge)
    _, k, axis = best_face
    if k < 3:  # reference face on a, incident face on b: normal into a is -n_ref
        n_ref = axis if axis @ t > 0 else -axis
        rows = _clip_faces(a, ha, k, n_ref, b, hb, reach)
        return [(p, -n_ref, phi) for p, _, phi in rows]
    n_ref = axis if axis @ t < 0 else -axis  # b's face towards a
    return _clip_faces(b, hb, k - 3, n_ref, a, ha, reach)


def _separations(
    axes: np.ndarray, t: np.ndarray, ra: np.ndarray, ha: np.ndarray, rb: np.ndarray, hb: np.ndarray
) -> np.ndarray:
    """Gaps ``(N,)`` of the two boxes' projections on unit ``axes (N, 3)`` (``< 0``
    overlapping): ``|u . t| - sum_i |u . a_i| h_a,i - sum_j |u . b_j| h_b,j``."""
    return np.abs(axes @ t) - np.abs(axes @ ra) @ ha - np.abs(axes @ rb) @ hb


def _clip_faces(
    ref: Placed3,
    h_ref: np.ndarray,
    k: int,
    n_ref: np.ndarray,
    inc: Placed3,
    h_inc: np.ndarray,
    reach: float,
) -> Rows:
    """Points of ``inc``'s incident face clipped to ``ref``'s face ``k`` (outward ``n_ref``);
    rows are on ``inc`` with ``phi`` their height above the reference face and the normal
    ``n_ref`` (into ``inc``)."""
    face_center = ref.center + n_ref * h_ref[k]
    # incident face: the face of inc most anti-parallel to n_ref
    dots = inc.R.T @ n_ref
    j = int(np.argmax(np.abs(dots)))
    sign = -1.0 if dots[j] > 0 else 1.0
    u, v = [m for m in range(3) if m != j]
    center = inc.center + sign * h_inc[j] * inc.R[:, j]
    poly = [
        center + su * h_inc[u] * inc.R[:, u] + sv * h_inc[v] * inc.R[:, v]
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))
    ]
    for m in range(3):
        if m == k:
            continue
        side = ref.R[:, m]
        for s in (1.0, -1.0):
            poly = clip_polygon(poly, s * side, float(s * side @ ref.center) + h_ref[m])
            if not poly:
                return []
    rows = []
    for p in poly:
        phi = float(n_ref @ (p - face_center))
        if phi < reach:
            rows.append((p, n_ref, phi))
    return dedupe_rows(reduce_manifold(rows))


def _edge_contact(
    a: Placed3,
    b: Placed3,
    ha: np.ndarray,
    hb: np.ndarray,
    t: np.ndarray,
    edge: tuple[float, int, int, np.ndarray],
) -> Rows:
    """One contact at the closest points of the support edges along the axis."""
    sep, i, j, axis = edge
    if axis @ t < 0:
        axis = -axis  # from a towards b
    pa = a.center + a.R @ (np.sign(a.R.T @ axis) * ha * (np.arange(3) != i))
    pb = b.center + b.R @ (-np.sign(b.R.T @ axis) * hb * (np.arange(3) != j))
    da, db = a.R[:, i], b.R[:, j]
    # closest points of the lines pa + s da, pb + r db
    w = pa - pb
    aa, bb, cc, dd, ee = da @ da, da @ db, db @ db, da @ w, db @ w
    den = aa * cc - bb * bb
    s = (bb * ee - cc * dd) / den if den > 1e-12 else 0.0
    r = (aa * ee - bb * dd) / den if den > 1e-12 else 0.0
    s = float(np.clip(s, -ha[i], ha[i]))
    r = float(np.clip(r, -hb[j], hb[j]))
    point = 0.5 * ((pa + s * da) + (pb + r * db))
    return [(point, -axis, sep)]


def _swap(
    fn: Callable[[Placed3, Placed3, float], Rows],
) -> Callable[[Placed3, Placed3, float], Rows]:
    """The pair function with the bodies exchanged: normals flipped, points kept."""

    def swapped(a: Placed3, b: Placed3, reach: float) -> Rows:
        return [(p, -n, phi) for p, n, phi in fn(b, a, reach)]

    return swapped


S, B = SpatialShapeType.SPHERE, SpatialShapeType.BOX
#: ``(type of a, type of b) -> rows`` for body pairs (normals into ``a``).
PAIRS: dict[
    tuple[SpatialShapeType, SpatialShapeType], Callable[[Placed3, Placed3, float], Rows]
] = {
    (S, S): sphere_sphere,
    (S, B): sphere_box,
    (B, S): _swap(sphere_box),
    (B, B): box_box,
}


def collide_pair(a: Placed3, b: Placed3, reach: float) -> Rows:
    """Contacts of two placed shapes (normals into ``a``): the exact pair of :data:`PAIRS`
    where there is one, the general convex method (:func:`~.spatial_convex.convex_pair`)
    for every other pair."""
    return PAIRS.get((a.shape.type, b.shape.type), convex_pair)(a, b, reach)
