"""The general convex narrow phase as kernels: cores, support functions, GJK and EPA of
:mod:`.spatial_convex` (whose docstring states the method and its sources; its functions are
the Python fronts of these), and the 3-vector algebra of every spatial narrow-phase kernel;
the clipped manifold of a pair is :func:`~.spatial_manifold_kernels.convex_pair_kernel`.

A placed shape is a *core* tuple (:func:`place_kernel`): ``(kind, center (3,), R (3, 3),
half, rho, radius, size, vertices (V, 3), face_normals (F, 3), faces (F, M))`` with ``kind``
one of :data:`CORE_POINT`, :data:`CORE_SEGMENT`, :data:`CORE_CYLINDER`, :data:`CORE_POLYTOPE`,
``half`` the half length of a segment or cylinder (along ``R``'s ``z``), ``rho`` the
cylinder's radius, ``radius`` the swept ball's, ``size`` the bounding radius, and the
polytope's world vertices, outward unit face normals and faces (vertex index rows padded with
``-1``; empty for the other kinds). A simplex is three ``(4, 3)`` arrays, the points of the
Minkowski difference ``M = A - B`` and of the two cores, and a count.

Ties resolve to the first candidate (the first vertex of largest ``d . v``, the first
face of least distance), so the answers do not depend on anything but the placement.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from contactmech.dynamics.spatial_bodies import SpatialShape, SpatialShapeType

__all__ = [
    "CAP_ALIGNMENT",
    "CAP_POINTS",
    "CORE_CYLINDER",
    "CORE_POINT",
    "CORE_POLYTOPE",
    "CORE_SEGMENT",
    "GJK_TOLERANCE",
    "KIND_BOX",
    "KIND_CAPSULE",
    "KIND_CYLINDER",
    "KIND_MESH",
    "KIND_OTHER",
    "KIND_SPHERE",
    "MAX_ITERATIONS",
    "RELATIVE_TOLERANCE",
    "body_core_kernel",
    "closest_contact_kernel",
    "closest_segment_points",
    "epa_kernel",
    "gjk_kernel",
    "place_kernel",
    "shape_code",
]

#: Rim points of a cylinder's cap in its manifold polygon (on the body's x and y axes, as on
#: a plane: a standing cylinder rests on four points).
CAP_POINTS = 4
#: GJK and EPA iteration caps (a polytope pair converges in far fewer).
MAX_ITERATIONS = 96
#: Relative tolerance of EPA's convergence test (times the pair's size).
RELATIVE_TOLERANCE = 1e-10
#: GJK stops when the distance is known within this fraction of the pair's size (a curved
#: face nearly parallel to a flat one converges only linearly).
GJK_TOLERANCE = 1e-9
#: A cylinder offers its cap when ``|a . d|`` exceeds this, its side line otherwise.
CAP_ALIGNMENT = 0.7071067811865476

CORE_POINT, CORE_SEGMENT, CORE_CYLINDER, CORE_POLYTOPE = range(4)
#: A body's shape in packed arrays (:func:`shape_code`): the kind and ``dims (3,)``, a
#: sphere's radius, a box's half sizes, a capsule's or cylinder's ``(radius, length, 0)``;
#: a mesh's vertices and faces are packed beside (:func:`~.spatial_kernels.pack_spatial`).
KIND_SPHERE = 0
KIND_BOX = 1
KIND_CAPSULE = 2
KIND_CYLINDER = 3
#: Compounds: their pieces run the Python narrow phase, each through these kernels.
KIND_OTHER = 4
KIND_MESH = 5
_EPS = float(np.finfo(float).eps)
#: Faces (and horizon edges) an EPA polytope may hold; a convex one of ``V`` vertices has
#: ``2 V - 4`` faces.
_FACE_CAPACITY = 8 * (4 + MAX_ITERATIONS)

_BOX_CORNERS = np.array(
    [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
)
#: The six faces of a box (counter-clockwise seen from outside) and their outward normals.
_BOX_FACES = np.array(
    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]],
    dtype=np.int64,
)
_BOX_NORMALS = np.array([[-1.0, 0, 0], [1, 0, 0], [0, -1.0, 0], [0, 1, 0], [0, 0, -1.0], [0, 0, 1]])

Core = tuple[Any, ...]


@njit(cache=True)
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def _norm(a: np.ndarray) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@njit(cache=True)
def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


@njit(cache=True)
def _to_world(local: np.ndarray, scale: np.ndarray, c: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``c + (local * scale) R^T`` row by row (``scale (3,)``; zero ``c`` for directions)."""
    out = np.empty((local.shape[0], 3))
    for i in range(local.shape[0]):
        x, y, z = local[i, 0] * scale[0], local[i, 1] * scale[1], local[i, 2] * scale[2]
        for d in range(3):
            out[i, d] = c[d] + (x * R[d, 0] + y * R[d, 1] + z * R[d, 2])
    return out


@njit(cache=True)
def place_kernel(
    kind: int,
    half: float,
    rho: float,
    radius: float,
    size: float,
    c: np.ndarray,
    R: np.ndarray,
    box_half: np.ndarray,
    vertices: np.ndarray,
    face_normals: np.ndarray,
    faces: np.ndarray,
) -> Core:
    """The core tuple of a placed shape (module docstring): a box by its half sizes
    ``box_half (3,)`` (then ``vertices`` and the faces are ignored), a mesh by its body-frame
    ``vertices (V, 3)``, ``face_normals (F, 3)`` and ``faces (F, M)``; ``box_half`` all zero
    for a mesh."""
    # fresh C arrays: every core has one numba type, whatever the inputs' layout or flags
    ones, centre, rotation = np.ones(3), np.empty(3), np.empty((3, 3))
    centre[:] = c
    rotation[:, :] = R
    if kind == CORE_POLYTOPE and box_half.max() > 0.0:
        v = _to_world(_BOX_CORNERS, box_half, centre, rotation)
        normals = _to_world(_BOX_NORMALS, ones, np.zeros(3), rotation)
        rows = np.empty((6, 4), dtype=np.int64)
        rows[:, :] = _BOX_FACES
    else:
        v = _to_world(vertices, ones, centre, rotation)
        normals = _to_world(face_normals, ones, np.zeros(3), rotation)
        rows = np.empty((faces.shape[0], faces.shape[1]), dtype=np.int64)
        rows[:, :] = faces
    return (kind, centre, rotation, half, rho, radius, size, v, normals, rows)


def shape_code(shape: SpatialShape) -> tuple[int, np.ndarray]:
    """The kind and ``dims (3,)`` of a shape (module docstring of the kinds)."""
    dims = np.zeros(3)
    kind = shape.type
    if kind is SpatialShapeType.SPHERE:
        dims[0] = shape.radius
        return KIND_SPHERE, dims
    if kind is SpatialShapeType.BOX:
        return KIND_BOX, 0.5 * np.asarray(shape.size, dtype=float)
    if kind in (SpatialShapeType.CAPSULE, SpatialShapeType.CYLINDER):
        dims[:2] = shape.radius, shape.length
        return (KIND_CAPSULE if kind is SpatialShapeType.CAPSULE else KIND_CYLINDER), dims
    return (KIND_OTHER if shape.parts else KIND_MESH), dims


@njit(cache=True)
def body_core_kernel(
    kind: int,
    dims: np.ndarray,
    size: float,
    c: np.ndarray,
    R: np.ndarray,
    vertices: np.ndarray,
    face_normals: np.ndarray,
    faces: np.ndarray,
) -> Core:
    """The core of a body shape (:func:`shape_code`; ``size`` its bounding radius, the mesh
    arrays in the body frame, empty for the other kinds) at ``c, R``: a sphere is a point
    swept by its radius, a capsule a segment, a cylinder and a box or mesh their own cores."""
    core, half, rho, radius = CORE_POLYTOPE, 0.0, 0.0, 0.0
    if kind == KIND_SPHERE:
        core, radius = CORE_POINT, dims[0]
    elif kind == KIND_CAPSULE:
        core, half, radius = CORE_SEGMENT, 0.5 * dims[1], dims[0]
    elif kind == KIND_CYLINDER:
        core, half, rho = CORE_CYLINDER, 0.5 * dims[1], dims[0]
    box = dims.copy() if kind == KIND_BOX else np.zeros(3)
    return place_kernel(core, half, rho, radius, size, c, R, box, vertices, face_normals, faces)


@njit(cache=True)
def _support(core: Core, d: np.ndarray) -> np.ndarray:
    """The core's point farthest along ``d`` (:mod:`.spatial_convex`)."""
    kind, c, R, half = core[0], core[1], core[2], core[3]
    if kind == CORE_POINT:
        return c.copy()
    if kind == CORE_POLYTOPE:
        verts = core[7]
        best, top = 0, -np.inf
        for i in range(verts.shape[0]):
            s = verts[i, 0] * d[0] + verts[i, 1] * d[1] + verts[i, 2] * d[2]
            if s > top:
                best, top = i, s
        return verts[best].copy()
    axis = R[:, 2]
    along = _dot(axis, d)
    out = c + (half if along >= 0 else -half) * axis
    if kind == CORE_SEGMENT:
        return out
    radial = d - along * axis
    size = _norm(radial)
    if size > 1e-12 * np.abs(d).max():
        return out + (core[4] / size) * radial
    return out


@njit(cache=True)
def _minkowski(a: Core, b: Core, d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    pa, pb = _support(a, d), _support(b, -d)
    return pa - pb, pa, pb


@njit(cache=True)
def _segment(p: np.ndarray, q: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """The point of segment ``pq`` nearest the origin: ``(count, used (3,), weights (3,))``."""
    used, w = np.zeros(3, dtype=np.int64), np.zeros(3)
    e = q - p
    ee = _dot(e, e)
    t = -_dot(p, e) / ee if ee > 0 else 0.0
    if t <= 0.0:
        w[0] = 1.0
        return 1, used, w
    if t >= 1.0:
        used[0], w[0] = 1, 1.0
        return 1, used, w
    used[1], w[0], w[1] = 1, 1.0 - t, t
    return 2, used, w


@njit(cache=True)
def _pair(i: int, j: int, t: float) -> tuple[int, np.ndarray, np.ndarray]:
    used, w = np.zeros(3, dtype=np.int64), np.zeros(3)
    used[0], used[1], w[0], w[1] = i, j, 1.0 - t, t
    return 2, used, w


@njit(cache=True)
def _one(i: int) -> tuple[int, np.ndarray, np.ndarray]:
    used, w = np.zeros(3, dtype=np.int64), np.zeros(3)
    used[0], w[0] = i, 1.0
    return 1, used, w


@njit(cache=True)
def _triangle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """The point of triangle ``abc`` nearest the origin (Ericson §5.1.5), as :func:`_segment`."""
    ab, ac = b - a, c - a
    d1, d2 = -_dot(ab, a), -_dot(ac, a)
    if d1 <= 0 and d2 <= 0:
        return _one(0)
    d3, d4 = -_dot(ab, b), -_dot(ac, b)
    if d3 >= 0 and d4 <= d3:
        return _one(1)
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return _pair(0, 1, d1 / (d1 - d3))
    d5, d6 = -_dot(ab, c), -_dot(ac, c)
    if d6 >= 0 and d5 <= d6:
        return _one(2)
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return _pair(0, 2, d2 / (d2 - d6))
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        return _pair(1, 2, (d4 - d3) / ((d4 - d3) + (d5 - d6)))
    den = va + vb + vc
    if den <= 0:  # degenerate (flat) triangle: its best edge (the first of least distance)
        pts = (a, b, c)
        best_i, best_j, best_t, best_d = 0, 1, 0.0, np.inf
        for i, j in ((0, 1), (0, 2), (1, 2)):
            p, e = pts[i], pts[j] - pts[i]
            ee = _dot(e, e)
            t = min(1.0, max(0.0, -_dot(p, e) / ee)) if ee > 0 else 0.0
            x = (1.0 - t) * p + t * pts[j]
            if _dot(x, x) < best_d:
                best_i, best_j, best_t, best_d = i, j, t, _dot(x, x)
        return _pair(best_i, best_j, best_t)
    used, w = np.zeros(3, dtype=np.int64), np.zeros(3)
    v, t = vb / den, vc / den
    used[1], used[2], w[0], w[1], w[2] = 1, 2, 1.0 - v - t, v, t
    return 3, used, w


@njit(cache=True)
def _others(skip: int) -> tuple[int, int, int]:
    """The three of ``0, 1, 2, 3`` other than ``skip``, in order."""
    if skip == 0:
        return 1, 2, 3
    if skip == 1:
        return 0, 2, 3
    return (0, 1, 3) if skip == 2 else (0, 1, 2)


@njit(cache=True)
def _contains_origin(pts: np.ndarray) -> bool:
    """Whether the tetrahedron ``pts (4, 3)`` holds the origin (each face plane has it on the
    inside)."""
    for skip in range(4):
        i, j, k = _others(skip)
        n = _cross(pts[j] - pts[i], pts[k] - pts[i])
        if _dot(n, pts[skip] - pts[i]) * -_dot(n, pts[i]) < 0:
            return False
    return True


@njit(cache=True)
def _closest_on_simplex(
    sw: np.ndarray, sa: np.ndarray, sb: np.ndarray, count: int
) -> tuple[np.ndarray, int, np.ndarray, np.ndarray]:
    """The point of the simplex nearest the origin; the simplex is cut in place to the
    smallest sub-simplex holding it; the matching points of the two cores (barycentric
    weights; Ericson §5.1)."""
    if count == 4 and _contains_origin(sw):
        pa = 0.25 * sa[0] + 0.25 * sa[1] + 0.25 * sa[2] + 0.25 * sa[3]
        pb = 0.25 * sb[0] + 0.25 * sb[1] + 0.25 * sb[2] + 0.25 * sb[3]
        return np.zeros(3), 4, pa, pb
    best_d = np.inf
    best_m, best_used, best_w = 0, np.zeros(4, dtype=np.int64), np.zeros(4)
    for skip in range(4 if count == 4 else 1):
        idx = np.arange(3)
        if count == 4:
            idx[0], idx[1], idx[2] = _others(skip)
            m, used, w = _triangle(sw[idx[0]], sw[idx[1]], sw[idx[2]])
        elif count == 3:
            m, used, w = _triangle(sw[0], sw[1], sw[2])
        elif count == 2:
            m, used, w = _segment(sw[0], sw[1])
        else:
            m, used, w = _one(0)
        x = np.zeros(3)
        for r in range(m):
            x = x + w[r] * sw[idx[used[r]]]
        if _dot(x, x) < best_d:
            best_d, best_m = _dot(x, x), m
            for r in range(m):
                best_used[r], best_w[r] = idx[used[r]], w[r]
    point, pa, pb = np.zeros(3), np.zeros(3), np.zeros(3)
    for r in range(best_m):  # ascending indices: compacting in place is safe
        i = best_used[r]
        point = point + best_w[r] * sw[i]
        pa = pa + best_w[r] * sa[i]
        pb = pb + best_w[r] * sb[i]
        sw[r], sa[r], sb[r] = sw[i], sa[i], sb[i]
    return point, best_m, pa, pb


@njit(cache=True)
def gjk_kernel(
    a: Core, b: Core, limit: float, sw: np.ndarray, sa: np.ndarray, sb: np.ndarray
) -> tuple[float, np.ndarray, np.ndarray, int]:
    """Distance of two cores and their closest points ``(dist, p_a, p_b, count)``; the last
    simplex in ``sw, sa, sb (4, 3)``. ``dist = 0`` when they touch or overlap (the simplex
    then seeds :func:`epa_kernel`); ``inf`` once a support plane separates them by more than
    ``limit``."""
    scale = a[6] + b[6]
    v = a[1] - b[1]
    count = 0
    pa, pb = a[1].copy(), b[1].copy()
    for _ in range(MAX_ITERATIONS):
        vv = _dot(v, v)
        if vv <= (RELATIVE_TOLERANCE * scale) ** 2:
            return 0.0, pa, pb, count
        w, wa, wb = _minkowski(a, b, -v)
        vw = _dot(v, w)
        if vw > limit * math.sqrt(vv):  # the plane normal to v through w separates by more
            return np.inf, pa, pb, count
        if vv - vw <= GJK_TOLERANCE * scale * math.sqrt(vv) + 8 * _EPS * scale * scale:
            break  # no support point gets closer (beyond rounding): v is the closest point
        repeated = False
        for s in range(count):
            if w[0] == sw[s, 0] and w[1] == sw[s, 1] and w[2] == sw[s, 2]:
                repeated = True
        if repeated:
            break  # a repeated support point: rounding keeps v from reaching the test
        sw[count], sa[count], sb[count] = w, wa, wb
        v, count, pa, pb = _closest_on_simplex(sw, sa, sb, count + 1)
        if count == 4:
            return 0.0, pa, pb, count
    return _norm(v), pa, pb, count


@njit(cache=True)
def _plane_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit ``u, v`` with ``(u, v, n)`` right-handed."""
    other = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = _cross(n, other)
    u = u / _norm(u)
    return u, _cross(n, u)


@njit(cache=True)
def _off(pts: np.ndarray, m: int, w: np.ndarray) -> float:
    """How far ``w`` lies from the affine hull of the first ``m`` points."""
    if m == 1:
        return _norm(w - pts[0])
    if m == 2:
        e = pts[1] - pts[0]
        return _norm(_cross(e, w - pts[0])) / max(_norm(e), 1e-300)
    n = _cross(pts[1] - pts[0], pts[2] - pts[0])
    return abs(_dot(n, w - pts[0])) / max(_norm(n), 1e-300)


@njit(cache=True)
def _tetrahedron(
    a: Core, b: Core, vw: np.ndarray, va: np.ndarray, vb: np.ndarray, count: int, tol: float
) -> None:
    """Grow GJK's last simplex (the first ``count`` rows) to a tetrahedron of ``M`` with
    volume: each new vertex the support point, along a few directions, farthest from the
    hull of the others."""
    axes = np.vstack((np.eye(3), -np.eye(3)))
    if count == 0:
        vw[0], va[0], vb[0] = _minkowski(a, b, axes[0])
        count = 1
    while count < 4:
        if count == 1:
            dirs = axes.copy()
        elif count == 2:
            e = vw[1] - vw[0]
            size = _norm(e)
            u, v = _plane_basis(e / size) if size > 0 else (axes[0].copy(), axes[1].copy())
            dirs = np.vstack((u, -u, v, -v, u + v, -u - v)).reshape(6, 3)
        else:
            n = _cross(vw[1] - vw[0], vw[2] - vw[0])
            size = _norm(n)
            n = n / size if size > 0 else axes[2].copy()
            dirs = np.vstack((n, -n)).reshape(2, 3)
        found, gain = False, tol
        bw, ba, bb = axes[0].copy(), axes[0].copy(), axes[0].copy()
        for r in range(dirs.shape[0]):
            w, wa, wb = _minkowski(a, b, dirs[r])
            g = _off(vw, count, w)
            if g > gain:
                found, gain, bw, ba, bb = True, g, w, wa, wb
        if not found:  # M is flat here: no volume to expand (never for a solid pair)
            bw, ba, bb = _minkowski(a, b, axes[count % 3])
        vw[count], va[count], vb[count] = bw, ba, bb
        count += 1


@njit(cache=True)
def _plane(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> tuple[float, np.ndarray]:
    n = _cross(q - p, r - p)
    size = _norm(n)
    if size == 0.0:
        return np.inf, np.array([0.0, 0.0, 1.0])
    n = n / size
    return _dot(n, p), n


@njit(cache=True)
def _barycentric(p: np.ndarray, q: np.ndarray, r: np.ndarray, x: np.ndarray) -> np.ndarray:
    e0, e1, e2 = q - p, r - p, x - p
    d00, d01, d11 = _dot(e0, e0), _dot(e0, e1), _dot(e1, e1)
    d20, d21 = _dot(e2, e0), _dot(e2, e1)
    den = d00 * d11 - d01 * d01
    if den <= 0:
        return np.array([1.0, 0.0, 0.0])
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    return np.array([1.0 - v - w, v, w])


@njit(cache=True)
def epa_kernel(
    a: Core, b: Core, sw: np.ndarray, sa: np.ndarray, sb: np.ndarray, count: int
) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Least penetration of two touching or overlapping cores from GJK's last simplex
    (``count`` rows of ``sw, sa, sb``): ``(depth, n, p_a, p_b)`` with ``n`` the outward
    normal of ``M`` there (``A`` must move along ``-n``). Each round takes the face nearest
    the origin, adds the support point along its normal, and replaces the faces that point
    sees by the fan from it to their horizon (van den Bergen 2001)."""
    tol = RELATIVE_TOLERANCE * (a[6] + b[6])
    cap = 4 + MAX_ITERATIONS
    vw, va, vb = np.empty((cap, 3)), np.empty((cap, 3)), np.empty((cap, 3))
    vw[:count], va[:count], vb[:count] = sw[:count], sa[:count], sb[:count]
    _tetrahedron(a, b, vw, va, vb, count, tol)
    nv = 4
    inside = (vw[0] + vw[1] + vw[2] + vw[3]) / 4.0
    faces = np.empty((_FACE_CAPACITY, 3), dtype=np.int64)
    dist = np.empty(_FACE_CAPACITY)
    normal = np.empty((_FACE_CAPACITY, 3))
    nf = 0
    for skip in range(4):
        i, j, k = _others(skip)
        n = _cross(vw[j] - vw[i], vw[k] - vw[i])
        if _dot(n, vw[i] - inside) <= 0:
            j, k = k, j
        faces[nf, 0], faces[nf, 1], faces[nf, 2] = i, j, k
        dist[nf], normal[nf] = _plane(vw[i], vw[j], vw[k])
        nf += 1
    edges = np.empty((_FACE_CAPACITY, 2), dtype=np.int64)
    alive = np.empty(_FACE_CAPACITY, dtype=np.bool_)
    visible = np.empty(_FACE_CAPACITY, dtype=np.bool_)
    # the round whose normal has the least support value n . w, the least upper bound of the
    # depth seen (min over n of h_M(n) is the depth): the answer if the rounds run out or
    # rounding breaks the polytope (a face farther than that bound)
    upper, kept_face, kept_depth, kept_n = np.inf, (0, 1, 2), np.inf, normal[0].copy()
    for _ in range(MAX_ITERATIONS):
        best = 0
        for f in range(1, nf):
            if dist[f] < dist[best]:
                best = f
        face, depth, n = (faces[best, 0], faces[best, 1], faces[best, 2]), dist[best], normal[best]
        if depth > upper + tol:
            break
        w, wa, wb = _minkowski(a, b, n)
        if _dot(n, w) < upper:
            upper, kept_face, kept_depth, kept_n = _dot(n, w), face, depth, n.copy()
        if _dot(n, w) - depth <= tol or nv == cap:
            kept_face, kept_depth, kept_n = face, depth, n.copy()
            break
        vw[nv], va[nv], vb[nv] = w, wa, wb
        new = nv
        nv += 1
        ne = 0
        for f in range(nf):
            visible[f] = _dot(normal[f], w - vw[faces[f, 0]]) > 0
            if not visible[f]:
                continue
            for e in range(3):
                p, q = faces[f, e], faces[f, (e + 1) % 3]
                twin = -1
                for s in range(ne):
                    if alive[s] and edges[s, 0] == q and edges[s, 1] == p:
                        twin = s
                        break
                if twin >= 0:
                    alive[twin] = False
                    continue
                seen = False
                for s in range(ne):
                    if alive[s] and edges[s, 0] == p and edges[s, 1] == q:
                        seen = True
                if not seen and ne < _FACE_CAPACITY:
                    edges[ne, 0], edges[ne, 1], alive[ne] = p, q, True
                    ne += 1
        kept = 0
        for f in range(nf):  # the faces it cannot see, in order, then the fan
            if not visible[f]:
                faces[kept], dist[kept], normal[kept] = faces[f], dist[f], normal[f]
                kept += 1
        for s in range(ne):
            if alive[s] and kept < _FACE_CAPACITY:
                p, q = edges[s, 0], edges[s, 1]
                faces[kept, 0], faces[kept, 1], faces[kept, 2] = p, q, new
                dist[kept], normal[kept] = _plane(vw[p], vw[q], vw[new])
                kept += 1
        nf = kept
    f0, f1, f2 = kept_face
    wt = _barycentric(vw[f0], vw[f1], vw[f2], kept_depth * kept_n)
    pa = wt[0] * va[f0] + wt[1] * va[f1] + wt[2] * va[f2]
    pb = wt[0] * vb[f0] + wt[1] * vb[f1] + wt[2] * vb[f2]
    return max(kept_depth, 0.0), kept_n, pa, pb


@njit(cache=True)
def closest_segment_points(
    pa0: np.ndarray, d1: np.ndarray, pb0: np.ndarray, d2: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Closest points of the segments ``p + s d`` (``s`` in [0, 1]; ``d = 0`` a point; all
    ``(3,)`` float arrays), Ericson, *Real-Time Collision Detection*, §5.1.9."""
    r = pa0 - pb0
    aa, ee, f = _dot(d1, d1), _dot(d2, d2), _dot(d2, r)
    if aa <= 0 and ee <= 0:
        return pa0, pb0
    if aa <= 0:
        return pa0, pb0 + min(1.0, max(0.0, f / ee)) * d2
    c = _dot(d1, r)
    if ee <= 0:
        return pa0 + min(1.0, max(0.0, -c / aa)) * d1, pb0
    bb = _dot(d1, d2)
    den = aa * ee - bb * bb
    s = min(1.0, max(0.0, (bb * f - c * ee) / den)) if den > 1e-12 * aa * ee else 0.0
    t = (bb * s + f) / ee
    if t < 0:
        t, s = 0.0, min(1.0, max(0.0, -c / aa))
    elif t > 1:
        t, s = 1.0, min(1.0, max(0.0, (bb - c) / aa))
    return pa0 + s * d1, pb0 + t * d2


@njit(cache=True)
def _ends(core: Core) -> tuple[np.ndarray, np.ndarray]:
    """A point or segment core as ``p + s d``, ``s`` in [0, 1]."""
    if core[0] == CORE_POINT:
        return core[1].copy(), np.zeros(3)
    axis = core[2][:, 2]
    return core[1] - core[3] * axis, 2 * core[3] * axis


@njit(cache=True)
def closest_contact_kernel(
    a: Core, b: Core, limit: float
) -> tuple[np.ndarray, float, np.ndarray, np.ndarray]:
    """The one deepest contact of two cores: normal into ``a``, core ``phi`` (without the
    radii; ``inf`` beyond ``limit``) and the core points ``p_a``, ``p_b``: two point or
    segment cores in closed form, any other pair by GJK, then EPA when they touch."""
    round_a = a[0] == CORE_POINT or a[0] == CORE_SEGMENT
    if round_a and (b[0] == CORE_POINT or b[0] == CORE_SEGMENT):
        (p1, d1), (p2, d2) = _ends(a), _ends(b)
        pa, pb = closest_segment_points(p1, d1, p2, d2)
        d = pa - pb
        dist = _norm(d)
        if dist > 1e-12 * (a[6] + b[6]):
            return d / dist, dist, pa, pb
        axis_a = a[2][:, 2].copy()
        n = _cross(axis_a, b[2][:, 2].copy())
        if _norm(n) < 1e-9:
            other = np.array([1.0, 0.0, 0.0]) if abs(axis_a[0]) < 0.9 else np.array([0.0, 1, 0])
            n = _cross(axis_a, other)
        n = n / _norm(n)
        return (n if _dot(n, a[1] - b[1]) >= 0 else -n), 0.0, pa, pb
    sw, sa, sb = np.empty((4, 3)), np.empty((4, 3)), np.empty((4, 3))
    dist, pa, pb, count = gjk_kernel(a, b, limit, sw, sa, sb)
    if dist == np.inf:
        return a[2][:, 2].copy(), dist, pa, pb
    if dist > 0.0:
        return (pa - pb) / dist, dist, pa, pb
    depth, n, pa, pb = epa_kernel(a, b, sw, sa, sb, count)
    return -n, -depth, pa, pb
