"""Point clouds from depth images: back-projection, normals, voxel downsampling.

- :func:`depth_to_points`: every pixel with a return, ``X = R (z K^-1 [u, v, 1]) + t``
  (the camera's pinhole model inverted, lens distortion included);
- :func:`estimate_normals`: the normal of the least-squares plane through each point's ``k``
  nearest neighbours, i.e. the eigenvector of the smallest eigenvalue of their covariance
  (Hoppe et al. 1992), turned towards the viewpoint (a sensor only sees surfaces facing it);
- :func:`voxel_downsample`: the centroid of the points in each cubic voxel of side ``voxel``.

Neighbourhoods come from :class:`scipy.spatial.cKDTree`.

>>> from contactmech.perception.camera import Camera
>>> cam = Camera(2.0, 2.0, 1.0, 1.0, 3, 3)
>>> depth_to_points(np.array([[0, 0, 0], [0, 2.0, 0], [0, 0, 0]]), cam).tolist()
[[0.0, 0.0, 2.0]]
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from contactmech.errors import InputError
from contactmech.perception.camera import Camera
from contactmech.validation import finite_array, positive_float, positive_int

__all__ = ["depth_pixels", "depth_to_points", "estimate_normals", "voxel_downsample"]


def _depth_image(depth: Any, camera: Camera) -> np.ndarray:
    if not isinstance(camera, Camera):
        raise InputError("camera", type(camera).__name__, "must be a Camera")
    d = finite_array(depth, "depth", shape=(camera.height, camera.width))
    if np.any(d < 0):
        raise InputError("depth", float(d.min()), "must be >= 0 (0 = no return)")
    return d


def depth_pixels(depth: Any, camera: Camera) -> np.ndarray:
    """The pixels ``(N, 2)`` ``(u, v)`` with a return, in the order of :func:`depth_to_points`."""
    v, u = np.nonzero(_depth_image(depth, camera) > 0)
    return np.column_stack([u, v]).astype(float)


def depth_to_points(depth: Any, camera: Camera) -> np.ndarray:
    """World points ``(N, 3)`` of the pixels of ``depth`` ``(height, width)`` with a return
    (row-major order; zeros dropped)."""
    d = _depth_image(depth, camera)
    v, u = np.nonzero(d > 0)
    return camera.unproject(np.column_stack([u, v]).astype(float), d[v, u])


def estimate_normals(points: Any, k: int = 16, viewpoint: Any = None) -> np.ndarray:
    """Unit normals ``(N, 3)`` of a cloud ``(N, 3)`` from its ``k`` nearest neighbours (module
    docstring), each turned to face ``viewpoint`` ``(3,)`` when given (``n . (viewpoint - p)
    >= 0``). Fewer than 3 points give no plane: :class:`~contactmech.errors.InputError`.

    >>> rng = np.random.default_rng(0)
    >>> p = np.column_stack([rng.random((50, 2)), np.zeros(50)])
    >>> n = estimate_normals(p, k=8, viewpoint=[0, 0, 1])
    >>> bool(np.allclose(n, [0, 0, 1]))
    True
    """
    p = finite_array(points, "points", shape=(None, 3))
    if len(p) < 3:
        raise InputError("points", len(p), "need at least 3 points for normals")
    k = min(positive_int(k, "k", low=3), len(p))
    _, idx = cKDTree(p).query(p, k=k)
    nb = p[idx]
    centred = nb - nb.mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", centred, centred)
    _, vectors = np.linalg.eigh(cov)
    normals = vectors[:, :, 0]
    if viewpoint is not None:
        eye = finite_array(viewpoint, "viewpoint", shape=(3,))
        flip = np.einsum("ij,ij->i", normals, eye - p) < 0
        normals[flip] *= -1
    return np.asarray(normals)


def voxel_downsample(points: Any, voxel: float, normals: Any = None) -> tuple[np.ndarray, ...]:
    """The centroid ``(M, 3)`` of the points in each voxel of side ``voxel`` (cells
    ``floor(p / voxel)``), ordered by cell; with ``normals`` ``(N, 3)``, also their normalised
    mean per voxel. Returns ``(points,)`` or ``(points, normals)``.

    >>> voxel_downsample([[0.1, 0, 0], [0.3, 0, 0], [1.5, 0, 0]], 1.0)[0].tolist()
    [[0.2, 0.0, 0.0], [1.5, 0.0, 0.0]]
    """
    p = finite_array(points, "points", shape=(None, 3))
    size = positive_float(voxel, "voxel")
    cells = np.floor(p / size).astype(np.int64)
    _, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    out = np.zeros((len(counts), 3))
    np.add.at(out, inverse, p)
    out /= counts[:, None]
    if normals is None:
        return (out,)
    n = finite_array(normals, "normals", shape=p.shape)
    mean = np.zeros_like(out)
    np.add.at(mean, inverse, n)
    length = np.linalg.norm(mean, axis=1, keepdims=True)
    return out, mean / np.where(length > 0, length, 1.0)
