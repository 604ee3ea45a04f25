"""Compiled contact detection: the scene loop of :mod:`.detection` as a numba kernel over
packed arrays.

This is the one scene loop: :func:`~.detection.detect_contacts` (the reference step, the
robot step) and the compiled step both run :func:`detect_kernel` (the readable Python loop it
replaced is kept in the tests as its oracle, ``tests/dynamics/test_compiled_collision.py``).
It calls the pair kernels of :mod:`.collision_kernels` (through
:func:`~.collision_kernels.narrow_phase_kernel`), the very functions
:func:`~.collision.collide` calls, places polygons with
:func:`~.collision_kernels.place_rows_kernel` as :func:`~.collision.place` does, and takes
its body pairs from the sort and sweep of :func:`~.broadphase.sweep_and_prune_kernel`.
A scene is packed once by
:func:`pack_geometry` into a :class:`PackedGeometry` of flat arrays:

* ``body_i (B, 5)`` int64: shape kind (:data:`KIND_CIRCLE`, :data:`KIND_POLYGON`), first
  vertex row, vertex count, group (bodies of one group ``>= 0`` are never paired: the links
  of one arm; ``-1`` none), kinematic flag (kinematic bodies meet dynamic bodies only);
  ``body_f (B, 10)`` float64: bounding radius, mass, inertia, mu,
  restitution, force ``(2)``, force point ``(2)``, torque;
* ``verts (V, 4)``: body-frame polygon vertices and outward edge normals, one row each;
* ``static_i (S, 3)`` (kind :data:`KIND_HALFPLANE` or :data:`KIND_POLYGON`, first row, count),
  ``static_f (S, 11)``: point ``(2)``, normal ``(2)``, mu, restitution, bounds ``(4)``,
  bounding radius; ``static_verts (SV, 4)`` world vertices and normals of static polygons
  and the one row ``(point, normal)`` of each half-plane (the rows of :class:`~.collision.Placed`).

Contacts are written into growable buffers ``ci (cap, 4)`` int64 ``(body_a, body_b, static,
pair key)`` and ``cf (cap, 7)`` float64 ``(p_x, p_y, n_x, n_y, phi, mu, e)``; the pair key
orders contacts exactly as the reference does (body pairs ``(i, j)`` sorted, then static
geometry ``s`` by body), which lets the stepper match a contact with the previous step's.

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> ground = StaticGeometry.halfplane([0, 0], [0, 1])
>>> box = Body("b", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05])
>>> c = detect_contacts_packed([box], [ground], np.array([box.pose]), np.zeros(1), 1e-4)
>>> c.point.round(12).tolist(), c.phi.round(12).tolist()
([[-0.1, 0.0], [0.1, 0.0]], [0.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numba import njit

from contactmech.dynamics.bodies import SHAPES, Body, ShapeType, StaticGeometry
from contactmech.dynamics.broadphase import sweep_and_prune_kernel
from contactmech.dynamics.collision_kernels import (
    KIND_CIRCLE,
    KIND_HALFPLANE,
    KIND_OF,
    KIND_POLYGON,
    narrow_phase_kernel,
    place_rows_kernel,
)
from contactmech.dynamics.contact_law import combine_friction, combine_restitution
from contactmech.dynamics.detection import ContactSet

__all__ = [
    "KIND_CIRCLE",
    "KIND_HALFPLANE",
    "KIND_POLYGON",
    "PackedGeometry",
    "detect_contacts_packed",
    "detect_kernel",
    "pack_geometry",
    "place_kernel",
    "run_detection",
]


class PackedGeometry(NamedTuple):
    """Bodies and static geometry as flat arrays (module docstring)."""

    body_i: np.ndarray
    body_f: np.ndarray
    verts: np.ndarray
    static_i: np.ndarray
    static_f: np.ndarray
    static_verts: np.ndarray


def pack_geometry(
    bodies: Sequence[Body], statics: Sequence[StaticGeometry], groups: np.ndarray | None = None
) -> PackedGeometry:
    """Pack validated ``bodies`` and ``statics`` into the arrays the kernels read
    (``groups (B,)``: as :func:`~.detection.detect_contacts`)."""
    body_i = np.zeros((len(bodies), 5), dtype=np.int64)
    body_f = np.zeros((len(bodies), 10))
    rows: list[np.ndarray] = []
    start = 0
    for i, b in enumerate(bodies):
        shape = b.shape
        kind = KIND_OF[SHAPES[shape.type].geometry]
        count = 0
        if kind == KIND_POLYGON:
            count = len(shape.vertices)
            rows.append(np.hstack([shape.vertices, shape.normals]))
        group = -1 if groups is None else int(groups[i])
        body_i[i] = (kind, start, count, group, int(b.kinematic))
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
            static_i[s] = (KIND_HALFPLANE, start, 1)
            start += 1
            srows.append(np.array([[*g.point, *g.normal]], dtype=float))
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
    (:func:`~.collision_kernels.place_rows_kernel`, as :func:`~.collision.place`)."""
    for i in range(body_i.shape[0]):
        if body_i[i, 0] != KIND_POLYGON:
            continue
        a, b = body_i[i, 1], body_i[i, 1] + body_i[i, 2]
        place_rows_kernel(verts[a:b], poses[i, 0], poses[i, 1], poses[i, 2], world[a:b])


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
def _body_pairs(poses: np.ndarray, radii: np.ndarray, margins: np.ndarray) -> np.ndarray:
    """Sorted codes ``i * B + j`` (``i < j``) of overlapping bounding boxes: the boxes of
    :func:`~.broadphase.aabbs` through :func:`~.broadphase.sweep_and_prune_kernel`."""
    n = poses.shape[0]
    boxes = np.empty((n, 4))
    for i in range(n):
        g = radii[i] + margins[i]
        boxes[i, 0] = poses[i, 0] - g
        boxes[i, 1] = poses[i, 1] - g
        boxes[i, 2] = poses[i, 0] + g
        boxes[i, 3] = poses[i, 1] + g
    return sweep_and_prune_kernel(boxes)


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
    longest = 2
    for i in range(n):
        longest = max(longest, body_i[i, 2])
    out = np.empty((longest, 5))
    codes = _body_pairs(poses, radii, margins)
    m = codes.shape[0]
    # one loop (one narrow-phase call site, less to compile): the body pairs in order, then
    # each static geometry s against the bodies near it
    for u in range(m + static_i.shape[0] * n):
        if u < m:
            i = codes[u] // n
            j = codes[u] - i * n
            if body_i[i, 4] == 1 and body_i[j, 4] == 1:
                continue  # both motions prescribed: nothing to resolve
            if body_i[i, 3] >= 0 and body_i[i, 3] == body_i[j, 3]:
                continue
            ids = (i, j, -1, codes[u])
            kind_b = body_i[j, 0]
            cb = poses[j, :2]
            rb = radii[j]
            pb = world[body_i[j, 1] : body_i[j, 1] + body_i[j, 2]]
            margin = contact_distance + margins[i] + margins[j]
            mat = (
                combine_friction(body_f[i, 3], body_f[j, 3]),
                combine_restitution(body_f[i, 4], body_f[j, 4]),
            )
        else:
            s = (u - m) // n
            i = (u - m) - s * n
            if body_i[i, 4] == 1:
                continue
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
        found = narrow_phase_kernel(
            body_i[i, 0], poses[i, :2], radii[i], pa, kind_b, cb, rb, pb, margin, out
        )
        ci, cf = _grow(ci, cf, k + found)
        for r in range(found):
            ci[k, 0] = ids[0]
            ci[k, 1] = ids[1]
            ci[k, 2] = ids[2]
            ci[k, 3] = ids[3]
            for c in range(5):
                cf[k, c] = out[r, c]
            cf[k, 5] = mat[0]
            cf[k, 6] = mat[1]
            k += 1
    return k, ci, cf


def detect_contacts_packed(
    bodies: Sequence[Body],
    statics: Sequence[StaticGeometry],
    poses: np.ndarray,
    margins: np.ndarray,
    contact_distance: float,
    packed: PackedGeometry | None = None,
) -> ContactSet:
    """:func:`~.detection.detect_contacts` with an already packed scene (``packed``, from
    :func:`pack_geometry`; packed here when ``None``)."""
    g = pack_geometry(bodies, statics) if packed is None else packed
    return run_detection(g, poses, margins, contact_distance)


def run_detection(
    g: PackedGeometry, poses: np.ndarray, margins: np.ndarray, contact_distance: float
) -> ContactSet:
    """Place the packed scene ``g`` at ``poses (B, 3)`` and run :func:`detect_kernel`."""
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


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
detect_contacts_compiled = detect_contacts_packed
