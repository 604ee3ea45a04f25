"""Compiled contact detection: the narrow phase of :mod:`.collision` and the scene loop of
:mod:`.detection` as numba kernels over packed arrays.

The kernels repeat the reference routines operation by operation (same signed distances,
contact points, normals, pair order and contact order), so that the compiled step of
:mod:`.compiled_step` and the reference step agree to rounding. A scene is packed once by
:func:`pack_geometry` into a :class:`PackedGeometry` of flat arrays:

* ``body_i (B, 3)`` int64: shape kind (:data:`KIND_CIRCLE`, :data:`KIND_POLYGON`), first
  vertex row, vertex count; ``body_f (B, 10)`` float64: bounding radius, mass, inertia, mu,
  restitution, force ``(2)``, force point ``(2)``, torque;
* ``verts (V, 4)``: body-frame polygon vertices and outward edge normals, one row each;
* ``static_i (S, 3)`` (kind :data:`KIND_HALFPLANE` or :data:`KIND_POLYGON`, first row, count),
  ``static_f (S, 11)``: point ``(2)``, normal ``(2)``, mu, restitution, bounds ``(4)``,
  bounding radius; ``static_verts (SV, 4)`` world vertices and normals of static polygons.

Contacts are written into growable buffers ``ci (cap, 4)`` int64 ``(body_a, body_b, static,
pair key)`` and ``cf (cap, 7)`` float64 ``(p_x, p_y, n_x, n_y, phi, mu, e)``; the pair key
orders contacts exactly as the reference does (body pairs ``(i, j)`` sorted, then static
geometry ``s`` by body), which lets the stepper match a contact with the previous step's.

Broad phase: sort and sweep on the bounding boxes' ``x`` extent (Ericson, *Real-Time
Collision Detection*, §7.5), ``O(B log B + pairs)``; pairs are then sorted as in
:func:`~contactmech.dynamics.broadphase.sweep_and_prune`.

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> ground = StaticGeometry.halfplane([0, 0], [0, 1])
>>> box = Body("b", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05])
>>> c = detect_contacts_compiled([box], [ground], np.array([box.pose]), np.zeros(1), 1e-4)
>>> c.point.round(12).tolist(), c.phi.round(12).tolist()
([[-0.1, 0.0], [0.1, 0.0]], [0.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numba import njit

from contactmech.dynamics.bodies import Body, ShapeType, StaticGeometry
from contactmech.dynamics.contact_law import combine_friction, combine_restitution
from contactmech.dynamics.detection import ContactSet

__all__ = [
    "KIND_CIRCLE",
    "KIND_HALFPLANE",
    "KIND_POLYGON",
    "PackedGeometry",
    "detect_contacts_compiled",
    "detect_kernel",
    "pack_geometry",
    "place_kernel",
]

KIND_CIRCLE = 0
KIND_POLYGON = 1
KIND_HALFPLANE = 2

#: Same value as :data:`contactmech.dynamics.collision._REFERENCE_BIAS`.
_REFERENCE_BIAS = 1e-9


class PackedGeometry(NamedTuple):
    """Bodies and static geometry as flat arrays (module docstring)."""

    body_i: np.ndarray
    body_f: np.ndarray
    verts: np.ndarray
    static_i: np.ndarray
    static_f: np.ndarray
    static_verts: np.ndarray


def pack_geometry(bodies: Sequence[Body], statics: Sequence[StaticGeometry]) -> PackedGeometry:
    """Pack validated ``bodies`` and ``statics`` into the arrays the kernels read."""
    body_i = np.zeros((len(bodies), 3), dtype=np.int64)
    body_f = np.zeros((len(bodies), 10))
    rows: list[np.ndarray] = []
    start = 0
    for i, b in enumerate(bodies):
        shape = b.shape
        count = 0
        if shape.type is not ShapeType.CIRCLE:
            count = len(shape.vertices)
            rows.append(np.hstack([shape.vertices, shape.normals]))
        kind = KIND_CIRCLE if shape.type is ShapeType.CIRCLE else KIND_POLYGON
        body_i[i] = (kind, start, count)
        start += count
        body_f[i] = (
            shape.radius,
            b.mass,
            b.inertia,
            b.mu,
            b.restitution,
            b.force[0],
            b.force[1],
            b.force_point[0],
            b.force_point[1],
            b.torque,
        )
    verts = np.vstack(rows) if rows else np.zeros((0, 4))
    static_i = np.zeros((len(statics), 3), dtype=np.int64)
    static_f = np.zeros((len(statics), 11))
    srows: list[np.ndarray] = []
    start = 0
    for s, g in enumerate(statics):
        if g.type is ShapeType.HALFPLANE:
            static_i[s] = (KIND_HALFPLANE, start, 0)
            static_f[s] = (*g.point, *g.normal, g.mu, g.restitution, 0, 0, 0, 0, math.inf)
            continue
        assert g.shape is not None
        # place_static: vertices @ rot2(0).T + centre, which is exactly vertices + centre
        world = g.shape.vertices + g.point
        count = len(world)
        static_i[s] = (KIND_POLYGON, start, count)
        start += count
        srows.append(np.hstack([world, g.shape.normals]))
        lo, hi = world.min(axis=0), world.max(axis=0)
        static_f[s] = (*g.point, 0.0, 0.0, g.mu, g.restitution, *lo, *hi, g.shape.radius)
    static_verts = np.vstack(srows) if srows else np.zeros((0, 4))
    return PackedGeometry(
        body_i,
        body_f,
        np.ascontiguousarray(verts),
        static_i,
        static_f,
        np.ascontiguousarray(static_verts),
    )


@njit(cache=True)
def place_kernel(
    poses: np.ndarray, body_i: np.ndarray, verts: np.ndarray, world: np.ndarray
) -> None:
    """World vertices and normals ``world (V, 4)`` of every polygon body at ``poses (B, 3)``
    (``R(theta) v + c`` and ``R(theta) n``, as :func:`~.collision.place`)."""
    for i in range(body_i.shape[0]):
        if body_i[i, 0] != KIND_POLYGON:
            continue
        c = math.cos(poses[i, 2])
        s = math.sin(poses[i, 2])
        x, y = poses[i, 0], poses[i, 1]
        for r in range(body_i[i, 1], body_i[i, 1] + body_i[i, 2]):
            vx, vy, nx, ny = verts[r, 0], verts[r, 1], verts[r, 2], verts[r, 3]
            world[r, 0] = (vx * c + vy * -s) + x
            world[r, 1] = (vx * s + vy * c) + y
            world[r, 2] = nx * c + ny * -s
            world[r, 3] = nx * s + ny * c


@njit(cache=True)
def _grow(ci: np.ndarray, cf: np.ndarray, need: int) -> tuple[np.ndarray, np.ndarray]:
    if need <= ci.shape[0]:
        return ci, cf
    cap = max(2 * ci.shape[0], need, 16)
    ci2 = np.empty((cap, ci.shape[1]), dtype=np.int64)
    cf2 = np.empty((cap, cf.shape[1]))
    ci2[: ci.shape[0]] = ci
    cf2[: cf.shape[0]] = cf
    return ci2, cf2


@njit(cache=True)
def _put(
    ci: np.ndarray,
    cf: np.ndarray,
    k: int,
    ids: tuple[int, int, int, int],
    px: float,
    py: float,
    nx: float,
    ny: float,
    phi: float,
    mat: tuple[float, float],
) -> None:
    """Write contact ``k``: ``ids = (body_a, body_b, static, pair key)``, point, normal,
    ``phi`` and ``mat = (mu, e)``."""
    ci[k, 0] = ids[0]
    ci[k, 1] = ids[1]
    ci[k, 2] = ids[2]
    ci[k, 3] = ids[3]
    cf[k, 0] = px
    cf[k, 1] = py
    cf[k, 2] = nx + 0.0
    cf[k, 3] = ny + 0.0
    cf[k, 4] = phi
    cf[k, 5] = mat[0]
    cf[k, 6] = mat[1]


@njit(cache=True)
def _point_polygon(cx: float, cy: float, pv: np.ndarray) -> tuple[float, float, float]:
    """Signed distance of ``(cx, cy)`` to the convex polygon ``pv (N, 4)`` and the outward
    unit direction (:func:`~.collision._point_polygon`)."""
    m = pv.shape[0]
    best = -np.inf
    i = 0
    for r in range(m):
        s = (cx - pv[r, 0]) * pv[r, 2] + (cy - pv[r, 1]) * pv[r, 3]
        if s > best:
            best = s
            i = r
    if best <= 0.0:
        return best, pv[i, 2], pv[i, 3]
    dmin = np.inf
    dx_best = 0.0
    dy_best = 0.0
    for r in range(m):
        q = r + 1 if r + 1 < m else 0
        ex = pv[q, 0] - pv[r, 0]
        ey = pv[q, 1] - pv[r, 1]
        t = ((cx - pv[r, 0]) * ex + (cy - pv[r, 1]) * ey) / (ex * ex + ey * ey)
        t = min(max(t, 0.0), 1.0)
        dx = cx - (pv[r, 0] + t * ex)
        dy = cy - (pv[r, 1] + t * ey)
        dist = math.hypot(dx, dy)
        if dist < dmin:
            dmin = dist
            dx_best = dx
            dy_best = dy
    return dmin, dx_best / dmin, dy_best / dmin


@njit(cache=True)
def _max_separation(p: np.ndarray, q: np.ndarray) -> tuple[float, int]:
    best = -np.inf
    face = 0
    for i in range(p.shape[0]):
        worst = np.inf
        for j in range(q.shape[0]):
            s = (q[j, 0] - p[i, 0]) * p[i, 2] + (q[j, 1] - p[i, 1]) * p[i, 3]
            if s < worst:
                worst = s
        if worst > best:
            best = worst
            face = i
    return best, face


@njit(cache=True)
def _polygon_polygon(
    ci: np.ndarray,
    cf: np.ndarray,
    k: int,
    ids: tuple[int, int, int, int],
    pa: np.ndarray,
    pb: np.ndarray,
    ra: float,
    rb: float,
    margin: float,
    mat: tuple[float, float],
) -> int:
    """Separating axes and reference-face clipping (:func:`~.collision.polygon_polygon`);
    writes up to two contacts from row ``k`` (the caller made room); returns the new count."""
    sep_a, face_a = _max_separation(pa, pb)
    sep_b, face_b = _max_separation(pb, pa)
    if max(sep_a, sep_b) >= margin:
        return k
    scale = max(ra, rb)
    if sep_b >= sep_a - _REFERENCE_BIAS * scale:
        ref, inc, face, sign = pb, pa, face_b, 1.0
    else:
        ref, inc, face, sign = pa, pb, face_a, -1.0
    nx, ny = ref[face, 2], ref[face, 3]
    f2 = face + 1 if face + 1 < ref.shape[0] else 0
    r1x, r1y = ref[face, 0], ref[face, 1]
    r2x, r2y = ref[f2, 0], ref[f2, 1]
    j = 0
    low = np.inf
    for r in range(inc.shape[0]):
        d = inc[r, 2] * nx + inc[r, 3] * ny
        if d < low:
            low = d
            j = r
    j2 = j + 1 if j + 1 < inc.shape[0] else 0
    x0, y0, x1, y1 = inc[j, 0], inc[j, 1], inc[j2, 0], inc[j2, 1]
    length = math.sqrt((r2x - r1x) * (r2x - r1x) + (r2y - r1y) * (r2y - r1y))
    tx, ty = (r2x - r1x) / length, (r2y - r1y) / length
    # clip to -t . x <= -t . r1
    off = -(tx * r1x + ty * r1y)
    d0 = (x0 * -tx + y0 * -ty) - off
    d1 = (x1 * -tx + y1 * -ty) - off
    if d0 > 0.0 and d1 > 0.0:
        return k
    if not (d0 <= 0.0 and d1 <= 0.0):
        f = d0 / (d0 - d1)
        xx, yy = x0 + (x1 - x0) * f, y0 + (y1 - y0) * f
        if d0 <= 0.0:
            x1, y1 = xx, yy
        else:
            x0, y0 = xx, yy
    # clip to t . x <= t . r2
    off = tx * r2x + ty * r2y
    d0 = (x0 * tx + y0 * ty) - off
    d1 = (x1 * tx + y1 * ty) - off
    if d0 > 0.0 and d1 > 0.0:
        return k
    if not (d0 <= 0.0 and d1 <= 0.0):
        f = d0 / (d0 - d1)
        xx, yy = x0 + (x1 - x0) * f, y0 + (y1 - y0) * f
        if d0 <= 0.0:
            x1, y1 = xx, yy
        else:
            x0, y0 = xx, yy
    for m in range(2):
        x = x0 if m == 0 else x1
        y = y0 if m == 0 else y1
        sd = nx * (x - r1x) + ny * (y - r1y)
        if sd < margin:
            h = sd / 2.0
            _put(ci, cf, k, ids, x - nx * h, y - ny * h, sign * nx, sign * ny, sd, mat)
            k += 1
    return k


@njit(cache=True)
def _collide(
    ci: np.ndarray,
    cf: np.ndarray,
    k: int,
    ids: tuple[int, int, int, int],
    kind_a: int,
    ca: np.ndarray,
    ra: float,
    pa: np.ndarray,
    kind_b: int,
    cb: np.ndarray,
    rb: float,
    pb: np.ndarray,
    nb: np.ndarray,
    margin: float,
    mat: tuple[float, float],
) -> tuple[int, np.ndarray, np.ndarray]:
    """Dispatch on ``(kind_a, kind_b)`` as :data:`~.collision.NARROW_PHASE`; body ``a`` gets
    the normals. ``c*`` centres ``(2,)``, ``p*`` placed vertices ``(N, 4)``, ``nb`` the
    half-plane normal. Returns ``(count, ci, cf)`` (the buffers may have grown)."""
    ci, cf = _grow(ci, cf, k + 2)
    if kind_b == KIND_HALFPLANE:
        if kind_a == KIND_CIRCLE:
            sd = (ca[0] - cb[0]) * nb[0] + (ca[1] - cb[1]) * nb[1]
            phi = sd - ra
            if phi < margin:
                h = (ra + sd) / 2.0
                _put(ci, cf, k, ids, ca[0] - nb[0] * h, ca[1] - nb[1] * h, nb[0], nb[1], phi, mat)
                k += 1
            return k, ci, cf
        ci, cf = _grow(ci, cf, k + pa.shape[0])
        for r in range(pa.shape[0]):
            sd = (pa[r, 0] - cb[0]) * nb[0] + (pa[r, 1] - cb[1]) * nb[1]
            if sd < margin:
                h = sd / 2.0
                _put(
                    ci,
                    cf,
                    k,
                    ids,
                    pa[r, 0] - h * nb[0],
                    pa[r, 1] - h * nb[1],
                    nb[0],
                    nb[1],
                    sd,
                    mat,
                )
                k += 1
        return k, ci, cf
    if kind_a == KIND_CIRCLE and kind_b == KIND_CIRCLE:
        dx, dy = ca[0] - cb[0], ca[1] - cb[1]
        dist = math.hypot(dx, dy)
        nx, ny = (dx / dist, dy / dist) if dist > 0.0 else (0.0, 1.0)
        phi = dist - ra - rb
        if phi < margin:
            h = rb + phi / 2.0
            _put(ci, cf, k, ids, cb[0] + nx * h, cb[1] + ny * h, nx, ny, phi, mat)
            k += 1
        return k, ci, cf
    if kind_a == KIND_CIRCLE:  # circle a, polygon b
        dist, nx, ny = _point_polygon(ca[0], ca[1], pb)
        phi = dist - ra
        if phi < margin:
            h = ra + phi / 2.0
            _put(ci, cf, k, ids, ca[0] - nx * h, ca[1] - ny * h, nx, ny, phi, mat)
            k += 1
        return k, ci, cf
    if kind_b == KIND_CIRCLE:  # polygon a, circle b: normal flipped
        dist, nx, ny = _point_polygon(cb[0], cb[1], pa)
        phi = dist - rb
        if phi < margin:
            h = rb + phi / 2.0
            _put(ci, cf, k, ids, cb[0] - nx * h, cb[1] - ny * h, -nx, -ny, phi, mat)
            k += 1
        return k, ci, cf
    k = _polygon_polygon(ci, cf, k, ids, pa, pb, ra, rb, margin, mat)
    return k, ci, cf


@njit(cache=True)
def _argsort(keys: np.ndarray) -> np.ndarray:
    """Stable ascending order of ``keys (n,)`` (bottom-up merge sort; a few loops compile
    much faster than numba's ``np.argsort``)."""
    n = keys.shape[0]
    a = np.empty(n, dtype=np.int64)
    for i in range(n):
        a[i] = i
    b = np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = min(lo + width, n)
            hi = min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                if keys[a[j]] < keys[a[i]]:
                    b[k] = a[j]
                    j += 1
                else:
                    b[k] = a[i]
                    i += 1
                k += 1
            while i < mid:
                b[k] = a[i]
                i += 1
                k += 1
            while j < hi:
                b[k] = a[j]
                j += 1
                k += 1
        a, b = b, a
        width *= 2
    return a


@njit(cache=True)
def _body_pairs(poses: np.ndarray, radii: np.ndarray, margins: np.ndarray) -> np.ndarray:
    """Sorted codes ``i * B + j`` (``i < j``) of overlapping bounding boxes (sort and sweep)."""
    n = poses.shape[0]
    lo = np.empty((n, 2))
    hi = np.empty((n, 2))
    xmin = np.empty(n)
    for i in range(n):
        g = radii[i] + margins[i]
        xmin[i] = poses[i, 0] - g
        lo[i, 0] = poses[i, 0] - g
        lo[i, 1] = poses[i, 1] - g
        hi[i, 0] = poses[i, 0] + g
        hi[i, 1] = poses[i, 1] + g
    order = _argsort(xmin)
    codes = np.empty(max(4 * n, 16), dtype=np.int64)
    m = 0
    for u in range(n):
        i = order[u]
        for w in range(u + 1, n):
            j = order[w]
            if lo[j, 0] > hi[i, 0]:
                break
            if lo[i, 1] <= hi[j, 1] and lo[j, 1] <= hi[i, 1]:
                if m == codes.shape[0]:
                    bigger = np.empty(2 * m, dtype=np.int64)
                    bigger[:m] = codes
                    codes = bigger
                codes[m] = min(i, j) * n + max(i, j)
                m += 1
    keys = np.empty(m)
    for u in range(m):
        keys[u] = codes[u]  # codes < B^2 are exact in float64
    rank = _argsort(keys)
    pairs = np.empty(m, dtype=np.int64)
    for u in range(m):
        pairs[u] = codes[rank[u]]
    return pairs


@njit(cache=True)
def detect_kernel(
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    body_i: np.ndarray,
    body_f: np.ndarray,
    world: np.ndarray,
    static_i: np.ndarray,
    static_f: np.ndarray,
    static_verts: np.ndarray,
    ci: np.ndarray,
    cf: np.ndarray,
) -> tuple[int, np.ndarray, np.ndarray]:
    """All contacts at ``poses (B, 3)`` with margins ``(B,)`` (as
    :func:`~.detection.detect_contacts`); ``world`` from :func:`place_kernel`. Returns
    ``(K, ci, cf)``: the first ``K`` rows of the (possibly regrown) buffers."""
    n = poses.shape[0]
    k = 0
    radii = body_f[:, 0]
    none = np.zeros(2)
    codes = _body_pairs(poses, radii, margins)
    m = codes.shape[0]
    # one loop (one narrow-phase call site, less to compile): the body pairs in order, then
    # each static geometry s against the bodies near it
    for u in range(m + static_i.shape[0] * n):
        if u < m:
            i = codes[u] // n
            j = codes[u] - i * n
            ids = (i, j, -1, codes[u])
            kind_b = body_i[j, 0]
            cb = poses[j, :2]
            rb = radii[j]
            pb = world[body_i[j, 1] : body_i[j, 1] + body_i[j, 2]]
            nb = none
            margin = contact_distance + margins[i] + margins[j]
            mat = (
                combine_friction(body_f[i, 3], body_f[j, 3]),
                combine_restitution(body_f[i, 4], body_f[j, 4]),
            )
        else:
            s = (u - m) // n
            i = (u - m) - s * n
            kind_b = static_i[s, 0]
            cb = static_f[s, 0:2]
            nb = static_f[s, 2:4]
            g = radii[i] + margins[i]
            if kind_b == KIND_HALFPLANE:
                reach = (poses[i, 0] - cb[0]) * nb[0] + (poses[i, 1] - cb[1]) * nb[1]
                if not reach - radii[i] - margins[i] < contact_distance:
                    continue
            elif not (
                poses[i, 0] - g <= static_f[s, 8]
                and static_f[s, 6] <= poses[i, 0] + g
                and poses[i, 1] - g <= static_f[s, 9]
                and static_f[s, 7] <= poses[i, 1] + g
            ):
                continue
            ids = (i, -1, s, n * n + s * n + i)
            rb = static_f[s, 10]
            pb = static_verts[static_i[s, 1] : static_i[s, 1] + static_i[s, 2]]
            margin = contact_distance + margins[i]
            mat = (
                combine_friction(body_f[i, 3], static_f[s, 4]),
                combine_restitution(body_f[i, 4], static_f[s, 5]),
            )
        pa = world[body_i[i, 1] : body_i[i, 1] + body_i[i, 2]]
        k, ci, cf = _collide(
            ci, cf, k, ids, body_i[i, 0], poses[i, :2], radii[i], pa,
            kind_b, cb, rb, pb, nb, margin, mat,
        )  # fmt: skip
    return k, ci, cf


def detect_contacts_compiled(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    packed: PackedGeometry | None = None,
) -> ContactSet:
    """:func:`~.detection.detect_contacts` through the compiled kernels (same arguments)."""
    g = pack_geometry(bodies, statics) if packed is None else packed
    p = np.ascontiguousarray(poses, dtype=float)
    world = np.zeros_like(g.verts)
    place_kernel(p, g.body_i, g.verts, world)
    ci = np.zeros((16, 4), dtype=np.int64)
    cf = np.zeros((16, 7))
    k, ci, cf = detect_kernel(
        p,
        np.ascontiguousarray(margins, dtype=float),
        float(contact_distance),
        g.body_i,
        g.body_f,
        world,
        g.static_i,
        g.static_f,
        g.static_verts,
        ci,
        cf,
    )
    return ContactSet(
        body_a=ci[:k, 0].copy(),
        body_b=ci[:k, 1].copy(),
        static=ci[:k, 2].copy(),
        point=cf[:k, 0:2].copy(),
        normal=cf[:k, 2:4].copy(),
        phi=cf[:k, 4].copy(),
        mu=cf[:k, 5].copy(),
        restitution=cf[:k, 6].copy(),
    )
