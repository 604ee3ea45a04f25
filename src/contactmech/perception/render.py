"""Depth images of triangle meshes: a compiled z-buffer rasteriser (numba).

Each triangle is transformed into the camera frame, clipped against the near plane
``z = near`` (Sutherland–Hodgman), projected by the pinhole model and scan-converted over its
pixel bounding box with edge functions (Pineda 1988); a pixel centre inside the triangle
(edges inclusive) gets the depth

    z = 1 / (1/z_0 + b_1 (1/z_1 - 1/z_0) + b_2 (1/z_2 - 1/z_0)),

``b_i`` the screen-space barycentric weights: ``1/z`` is affine in screen coordinates for a
planar triangle, so this is the exact depth of the triangle along the pixel's ray
(perspective-correct interpolation; Heckbert & Moreton 1991), and a triangle of constant depth
renders to exactly that depth. The nearest triangle wins (z-buffer). Pixels that see nothing
have depth 0, as depth sensors report.

Why a rasteriser and not trimesh's ray casting: trimesh needs ``rtree`` (and ``embreex`` to be
fast) for rays, which are not dependencies; ``benchmarks/bench_perception.py`` measures the
frame rate of this renderer against Open3D's Embree ray casting on the same scene.

With lens distortion the image is rendered for the undistorted pinhole and each distorted
pixel takes the depth of the pinhole pixel nearest to its undistorted position (an error of at
most half a pixel in where a depth is seen, none in the depth of a surface).

>>> import trimesh
>>> cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=64, height=48, fx=60.0)
>>> plane = trimesh.creation.box([2.0, 2.0, 0.01])
>>> _ = plane.apply_translation([0, 0, -0.005])   # top face at z = 0, 1 m from the camera
>>> d = render(plane, cam).depth
>>> d.shape, float(d.min()), float(d.max())
((48, 64), 1.0, 1.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from contactmech.errors import InputError
from contactmech.perception.camera import Camera
from contactmech.perception.noise import DepthNoise, apply_noise
from contactmech.validation import finite_array, positive_float

__all__ = ["Rendering", "render", "render_depth", "scene_triangles"]

#: Default near plane (m): triangles are clipped at ``z = NEAR`` in the camera frame.
NEAR = 1e-3


@dataclass(frozen=True)
class Rendering:
    """A rendered frame: ``depth`` ``(H, W)`` (0 = no return), ``object_index`` ``(H, W)``
    (the index of the object seen, -1 for none), ``cos_incidence`` ``(H, W)`` (``|cos|`` of
    the angle between the pixel's ray and the surface normal, 0 for none) and the camera."""

    depth: np.ndarray
    object_index: np.ndarray
    cos_incidence: np.ndarray
    camera: Camera


def _mesh_arrays(item: Any, where: str) -> tuple[np.ndarray, np.ndarray]:
    """``(vertices (V, 3), faces (F, 3))`` of a mesh, or of a ``(mesh, 4 x 4 pose)`` pair."""
    pose = None
    if isinstance(item, tuple | list) and len(item) == 2:
        item, pose = item
    if not (hasattr(item, "vertices") and hasattr(item, "faces")):
        raise InputError("objects", type(item).__name__, "must be a mesh or (mesh, pose)", where)
    v = finite_array(item.vertices, "vertices", where, shape=(None, 3))
    f = np.asarray(item.faces)
    if f.ndim != 2 or f.shape[1] != 3 or not np.issubdtype(f.dtype, np.integer):
        raise InputError("faces", f.shape, "must be an (F, 3) integer array", where)
    if f.size and (f.min() < 0 or f.max() >= len(v)):
        raise InputError("faces", int(f.max()), "index a missing vertex", where)
    if pose is not None:
        T = finite_array(pose, "pose", where, shape=(4, 4))
        v = v @ T[:3, :3].T + T[:3, 3]
    return v, f


def scene_triangles(objects: Any) -> tuple[np.ndarray, np.ndarray]:
    """World triangles ``(F, 3, 3)`` of ``objects`` and the object of each ``(F,)``.

    ``objects``: one mesh (anything with ``vertices`` ``(V, 3)`` and ``faces`` ``(F, 3)``:
    a ``trimesh.Trimesh``, a :class:`~contactmech.grasp.mesh.MeshSolid`), a ``(mesh, pose)``
    pair (``pose`` the 4 × 4 mesh-to-world transform), or a sequence of them.
    """
    if hasattr(objects, "vertices") or (
        isinstance(objects, tuple) and len(objects) == 2 and hasattr(objects[0], "vertices")
    ):
        objects = [objects]
    if not isinstance(objects, Sequence) or len(objects) == 0:
        raise InputError("objects", objects, "must be a mesh or a non-empty list of meshes")
    tris, owner = [], []
    for i, item in enumerate(objects):
        v, f = _mesh_arrays(item, f"object {i}")
        tris.append(v[f])
        owner.append(np.full(len(f), i, dtype=np.int64))
    return np.concatenate(tris), np.concatenate(owner)


def _clip_near(tri: np.ndarray, owner: np.ndarray, near: float) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame triangles clipped against ``z >= near`` (Sutherland–Hodgman)."""
    behind = tri[:, :, 2] < near
    nb = behind.sum(axis=1)
    keep_tri, keep_owner = [tri[nb == 0]], [owner[nb == 0]]
    for k in np.flatnonzero((nb > 0) & (nb < 3)):
        poly = []
        for a in range(3):
            p, q = tri[k, a], tri[k, (a + 1) % 3]
            if p[2] >= near:
                poly.append(p)
            if (p[2] >= near) != (q[2] >= near):
                s = (near - p[2]) / (q[2] - p[2])
                poly.append(p + s * (q - p))
        for j in range(1, len(poly) - 1):
            keep_tri.append(np.array([[poly[0], poly[j], poly[j + 1]]]))
            keep_owner.append(owner[k : k + 1])
    return np.concatenate(keep_tri), np.concatenate(keep_owner)


@numba.njit(cache=True)
def _rasterise(
    tri: np.ndarray,
    intrinsics: np.ndarray,
    depth: np.ndarray,
    index: np.ndarray,
    cos: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Z-buffer scan conversion of camera-frame triangles ``tri`` ``(F, 3, 3)`` (all in
    front of the near plane) into ``depth`` (``inf`` = empty), the triangle ``index`` and
    the ``|cos|`` of the incidence; ``intrinsics`` = ``(fx, fy, cx, cy)``."""
    height, width = depth.shape
    fx, fy, cx, cy = intrinsics[0], intrinsics[1], intrinsics[2], intrinsics[3]
    for f in range(tri.shape[0]):
        iz0, iz1, iz2 = 1.0 / tri[f, 0, 2], 1.0 / tri[f, 1, 2], 1.0 / tri[f, 2, 2]
        u0, v0 = fx * tri[f, 0, 0] * iz0 + cx, fy * tri[f, 0, 1] * iz0 + cy
        u1, v1 = fx * tri[f, 1, 0] * iz1 + cx, fy * tri[f, 1, 1] * iz1 + cy
        u2, v2 = fx * tri[f, 2, 0] * iz2 + cx, fy * tri[f, 2, 1] * iz2 + cy
        area = (u1 - u0) * (v2 - v0) - (v1 - v0) * (u2 - u0)
        if area == 0.0 or not np.isfinite(area):
            continue
        lo_u = max(0, int(np.ceil(min(u0, u1, u2))))
        hi_u = min(width - 1, int(np.floor(max(u0, u1, u2))))
        lo_v = max(0, int(np.ceil(min(v0, v1, v2))))
        hi_v = min(height - 1, int(np.floor(max(v0, v1, v2))))
        if lo_u > hi_u or lo_v > hi_v:
            continue
        e1 = tri[f, 1] - tri[f, 0]
        e2 = tri[f, 2] - tri[f, 0]
        nx = e1[1] * e2[2] - e1[2] * e2[1]
        ny = e1[2] * e2[0] - e1[0] * e2[2]
        nz = e1[0] * e2[1] - e1[1] * e2[0]
        nn = np.sqrt(nx * nx + ny * ny + nz * nz)
        slack = -1e-12
        for y in range(lo_v, hi_v + 1):
            for x in range(lo_u, hi_u + 1):
                w0 = ((u2 - u1) * (y - v1) - (v2 - v1) * (x - u1)) / area
                w1 = ((u0 - u2) * (y - v2) - (v0 - v2) * (x - u2)) / area
                w2 = ((u1 - u0) * (y - v0) - (v1 - v0) * (x - u0)) / area
                if w0 < slack or w1 < slack or w2 < slack:
                    continue
                z = 1.0 / (iz0 + w1 * (iz1 - iz0) + w2 * (iz2 - iz0))
                if z < depth[y, x]:
                    depth[y, x] = z
                    index[y, x] = f
                    rx, ry = (x - cx) / fx, (y - cy) / fy
                    c = abs(rx * nx + ry * ny + nz) / (nn * np.sqrt(rx * rx + ry * ry + 1.0))
                    cos[y, x] = c if nn > 0 else 0.0


def render(objects: Any, camera: Camera, near: float = NEAR) -> Rendering:
    """Render ``objects`` (see :func:`scene_triangles`) with ``camera``: exact z-depths,
    the object seen by each pixel and the incidence of its ray (module docstring)."""
    if not isinstance(camera, Camera):
        raise InputError("camera", type(camera).__name__, "must be a Camera")
    near = positive_float(near, "near")
    tri, owner = scene_triangles(objects)
    tri_c, owner = _clip_near((tri - camera.pose[:3, 3]) @ camera.rotation, owner, near)
    shape = (camera.height, camera.width)
    depth, index, cos = np.full(shape, np.inf), np.full(shape, -1, dtype=np.int64), np.zeros(shape)
    k = np.array([camera.fx, camera.fy, camera.cx, camera.cy])
    _rasterise(np.ascontiguousarray(tri_c), k, depth, index, cos)
    if np.any(camera.distortion):
        depth, index, cos = _distorted(camera, depth, index, cos)
    hit = index >= 0
    obj = np.where(hit, owner[np.maximum(index, 0)], -1) if len(owner) else index
    return Rendering(np.where(hit, depth, 0.0), obj, np.where(hit, cos, 0.0), camera)


def _distorted(
    camera: Camera, depth: np.ndarray, index: np.ndarray, cos: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Resample a pinhole rendering at the undistorted positions of the distorted pixels."""
    rays = camera.rays()
    u = np.rint(camera.fx * rays[..., 0] + camera.cx).astype(np.int64)
    v = np.rint(camera.fy * rays[..., 1] + camera.cy).astype(np.int64)
    inside = (u >= 0) & (u < camera.width) & (v >= 0) & (v < camera.height)
    uc, vc = np.clip(u, 0, camera.width - 1), np.clip(v, 0, camera.height - 1)
    return (
        np.where(inside, depth[vc, uc], np.inf),
        np.where(inside, index[vc, uc], -1),
        np.where(inside, cos[vc, uc], 0.0),
    )


def render_depth(
    objects: Any, camera: Camera, noise: DepthNoise | None = None, seed: int = 0
) -> np.ndarray:
    """The depth image ``(height, width)`` in metres of ``objects`` seen by ``camera``, 0 where
    nothing is hit, with the sensor ``noise`` (:class:`~.noise.DepthNoise`) drawn from
    ``seed``: :func:`render` then :func:`~.noise.apply_noise`.

    >>> import trimesh
    >>> cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=8, height=6, fx=8.0)
    >>> box = trimesh.creation.box([0.2, 0.2, 0.2])
    >>> d = render_depth(box, cam)
    >>> round(float(d[3, 4]), 12), float(d[0, 0])   # the box's top at 0.9 m; a corner: nothing
    (0.9, 0.0)
    """
    frame = render(objects, camera)
    if noise is None:
        return frame.depth
    return apply_noise(frame, noise, seed)
