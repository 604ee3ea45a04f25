"""Render and compare: how much of a posed model the sensor should have seen but did not.

A partial view of an object can be explained almost as well by a wrong pose (a flat face seen
from the front fits the back face turned over); what tells them apart is free space: a ray that
returned a depth ``z`` (or nothing) passed unobstructed up to ``z``, so a model surface nearer
than ``z - distance`` on that ray contradicts the image (the "free-space violation" of
render-and-compare pose verification; Hinterstoisser et al. 2012, §4; Wang et al. 2019).
:func:`free_space_violation` renders the model at a candidate pose with the sensor's camera and
returns the fraction of its pixels that do so (0: consistent with the image; 1: the model sits
where the sensor saw through it). :func:`visible_points` gives the points of the rendered
model the sensor could have seen (those not hidden behind an observed surface): their centroid
is where a right pose puts the observed cloud's centroid (:mod:`.pose` recentres a pose that
slid along a face with it).

>>> import trimesh
>>> from contactmech.perception.render import render_depth
>>> cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=40, height=30, fx=40.0)
>>> box = trimesh.creation.box([0.2, 0.2, 0.2])
>>> seen = render_depth(box, cam)
>>> moved = np.eye(4); moved[0, 3] = 0.15
>>> free_space_violation(box, np.eye(4), cam, seen, 0.005)
0.0
>>> free_space_violation(box, moved, cam, seen, 0.005) > 0.3   # seen through where it moved
True
"""

from __future__ import annotations

from typing import Any

import numpy as np

from contactmech.perception.camera import Camera
from contactmech.perception.cloud import depth_to_points
from contactmech.perception.render import render
from contactmech.validation import finite_array

__all__ = ["free_space_violation", "points_depth", "visible_points"]


def points_depth(points: Any, camera: Camera) -> np.ndarray:
    """The depth image ``(height, width)`` of a cloud ``(N, 3)``: each point's camera-frame
    ``z`` at its nearest pixel, the nearest point winning; 0 where no point falls."""
    p = finite_array(points, "points", shape=(None, 3))
    z = camera.to_camera(p)[:, 2]
    uv = np.rint(camera.project(p))
    ok = np.all(np.isfinite(uv), axis=1)
    u, v = uv[ok, 0].astype(np.int64), uv[ok, 1].astype(np.int64)
    inside = (u >= 0) & (u < camera.width) & (v >= 0) & (v < camera.height)
    depth = np.full(camera.height * camera.width, np.inf)
    np.minimum.at(depth, v[inside] * camera.width + u[inside], z[ok][inside])
    return np.where(np.isfinite(depth), depth, 0.0).reshape(camera.height, camera.width)


def free_space_violation(
    mesh: Any, pose: Any, camera: Camera, observed: np.ndarray, distance: float
) -> float:
    """The fraction of the pixels of ``mesh`` at ``pose`` (model to world, ``(4, 4)``) seen by
    ``camera`` whose depth is nearer than the ``observed`` depth ``(height, width)`` (0 = no
    return: the ray saw nothing, free to infinity) by more than ``distance``; 0 when the model
    is out of view."""
    model = render([(mesh, pose)], camera).depth
    hit = model > 0
    if not hit.any():
        return 0.0
    seen = np.where(observed > 0, observed, np.inf)
    return float(np.mean(model[hit] < seen[hit] - distance))


def visible_points(
    mesh: Any, pose: Any, camera: Camera, observed: np.ndarray, distance: float
) -> np.ndarray:
    """The world points ``(K, 3)`` of the pixels of ``mesh`` at ``pose`` (model to world,
    ``(4, 4)``) seen by ``camera`` that the ``observed`` depth ``(height, width)`` does not hide:
    the model is no farther than the observed surface plus ``distance`` there (or the ray saw
    nothing). An occluder in front of the object so removes the model pixels it covers in
    the image as well.

    >>> import trimesh
    >>> cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=40, height=30, fx=40.0)
    >>> box = trimesh.creation.box([0.2, 0.2, 0.2])
    >>> top = visible_points(box, np.eye(4), cam, np.zeros((30, 40)), 0.005)
    >>> bool(np.allclose(top[:, 2], 0.1))   # only the top face faces the camera
    True
    """
    model = render([(mesh, pose)], camera).depth
    seen = np.where(observed > 0, observed, np.inf)
    keep = (model > 0) & (model <= seen + distance)
    return depth_to_points(np.where(keep, model, 0.0), camera)
