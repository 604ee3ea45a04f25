"""Render-and-compare refinement: correct a pose in the directions the cloud leaves free.

ICP matches each observed point to the model, so model surface that the sensor should have
seen but did not pulls on nothing. Two local minima follow on partial views of a thin object:
the model slides along a face by about a wall's width (the points past its edge are unmatched),
and, seen nearly edge-on, it turns about the normal of the one large face in view (the few
points on the other faces barely resist). The rendered view of the model is not fooled: its
visible points (:func:`~.visibility.visible_points`) then lie where the cloud has none.

:func:`refine_pose` repeats, while the candidate's score (fitness minus free-space violation)
improves, for at most :data:`ROUNDS` rounds:

1. move the pose so that the centroid of the model's visible points lands on the cloud's
   centroid (undoes a slide);
2. :data:`TWO_WAY_STEPS` steps of two-way point-to-plane ICP: the residuals of the observed
   points against the model's tangent planes (as in :func:`~.icp.icp`) together with those
   of the visible model points against the observed points' tangent planes (each visible
   model point paired with its nearest observed point), so that unexplained model surface
   pulls too: correspondences in both directions, with the model's side taken from its
   rendering rather than from all of its surface (most of which the sensor cannot see);
3. point-to-plane ICP (:func:`~.icp.icp`), :data:`ICP_STEPS` steps.

At the true pose of a noiseless rendering the visible model points are the observed points
themselves (the same pixels of the same surface), so the true pose is a fixed point.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from contactmech.perception.camera import Camera
from contactmech.perception.icp import MIN_PAIRS, IcpOutcome, PoseModel, _stable_step, icp
from contactmech.perception.visibility import free_space_violation, visible_points
from contactmech.spatial import rotvec_to_matrix

__all__ = ["good_fit", "invert", "refine_pose", "score"]

#: Rounds of :func:`refine_pose`, two-way steps and ICP steps of each.
ROUNDS = 3
TWO_WAY_STEPS = 6
ICP_STEPS = 40
#: A candidate this good (fitness, free-space violation) needs no refinement.
GOOD_FITNESS = 0.99
GOOD_VIOLATION = 0.01


def invert(T: np.ndarray) -> np.ndarray:
    """The inverse ``(4, 4)`` of a rigid transform: ``[R^T, -R^T t]``.

    >>> T = np.eye(4); T[:3, 3] = [1.0, 2.0, 3.0]
    >>> invert(T)[:3, 3].tolist()
    [-1.0, -2.0, -3.0]
    """
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def score(out: IcpOutcome, violation: float) -> tuple[float, float]:
    """The ranking key of a candidate: fitness minus free-space violation (to 1e-3; ``nan``
    counts 0), then the smaller RMS distance."""
    return round(out.fitness - float(np.nan_to_num(violation)), 3), -out.rmse


def good_fit(out: IcpOutcome, violation: float) -> bool:
    """A candidate that needs no refinement: fitness at least :data:`GOOD_FITNESS` and
    free-space violation at most :data:`GOOD_VIOLATION`."""
    return out.fitness >= GOOD_FITNESS and violation <= GOOD_VIOLATION


def _two_way(
    m: PoseModel,
    points: np.ndarray,
    normals: np.ndarray,
    tree: cKDTree,
    T: np.ndarray,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
) -> np.ndarray:
    """``T`` (observed to model) after :data:`TWO_WAY_STEPS` two-way steps (module docstring),
    pairs gated at three times ``distance``."""
    assert m.mesh is not None
    gate = 3 * distance
    for _ in range(TWO_WAY_STEPS):
        R = T[:3, :3]
        q = points @ R.T + T[:3, 3]
        d, j = m.tree.query(q, distance_upper_bound=gate)
        ok = np.isfinite(d)
        seen = visible_points(m.mesh, invert(T), camera, observed, distance)
        if len(seen) == 0:
            break
        d2, k = tree.query(seen, distance_upper_bound=gate)
        ok2 = np.isfinite(d2)
        if ok.sum() + ok2.sum() < MIN_PAIRS:
            break
        source = np.concatenate([q[ok], q[k[ok2]]])
        target = np.concatenate([m.points[j[ok]], seen[ok2] @ R.T + T[:3, 3]])
        nu = np.concatenate([m.normals[j[ok]], normals[k[ok2]] @ R.T])
        A = np.concatenate([np.cross(source, nu), nu], axis=1)
        b = np.einsum("ij,ij->i", target - source, nu)
        x = _stable_step(A, b, np.ones(len(b)), m.extent)
        step = np.eye(4)
        step[:3, :3], step[:3, 3] = rotvec_to_matrix(x[:3]), x[3:]
        T = step @ T
    return T


def refine_pose(
    m: PoseModel,
    points: np.ndarray,
    normals: np.ndarray,
    out: IcpOutcome,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
) -> tuple[IcpOutcome, float, int]:
    """``(outcome, its free-space violation, ICP steps taken)`` of the candidate ``out`` of the
    mesh model ``m`` in the observed ``points`` ``(N, 3)`` with ``normals`` ``(N, 3)`` after
    the rounds of the module docstring; ``observed`` is the sensor's depth image
    ``(height, width)`` taken with ``camera``, ``distance`` the inlier distance."""
    assert m.mesh is not None
    violation = free_space_violation(m.mesh, invert(out.transform), camera, observed, distance)
    steps = 0
    tree: cKDTree | None = None
    for _ in range(ROUNDS):
        if good_fit(out, violation):
            break
        pose = invert(out.transform)
        seen = visible_points(m.mesh, pose, camera, observed, distance)
        if len(seen) < MIN_PAIRS:
            break
        pose[:3, 3] += points.mean(axis=0) - seen.mean(axis=0)
        tree = cKDTree(points) if tree is None else tree
        T = _two_way(m, points, normals, tree, invert(pose), camera, observed, distance)
        trial = icp(
            m, points, normals, T, distance, 3 * distance, coarse=False, max_iterations=ICP_STEPS
        )
        steps += trial.iterations + TWO_WAY_STEPS
        v = free_space_violation(m.mesh, invert(trial.transform), camera, observed, distance)
        if not math.isfinite(trial.rmse) or score(trial, v) <= score(out, violation):
            break
        out, violation = trial, v
    return out, violation, steps
