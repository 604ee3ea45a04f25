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

What the cloud's fit leaves free, the image must decide. A partial view that is mostly one
flat face fixes only that face's plane through point-to-plane residuals: on a noiseless
rendering its points fit exactly, the robust scale (:func:`~.icp.cauchy_weights`, a median)
collapses and the few points on other faces weigh nothing, so the final fit's normal
equations drop the slides along the face and the turn about its normal
(:func:`~.icp.free_directions`; Gelfand et al. 2003), and the pose keeps there whatever its
start left, up to two degrees off (unweighted, the fit does not move either: those points
sit within a sample spacing of an edge, where the nearest sample's tangent plane is as wrong
at the truth as beside it). Only the outline decides these motions. :func:`settle_free`
probes each free motion at the accuracy a ``solved`` pose vouches for (:data:`SETTLE_ANGLE`,
:data:`SETTLE_SHIFT`), both ways: when both probes score worse (fitness minus free-space
violation, unrounded) the image rules the pose out there, and were the score unimodal along
that line the truth would lie between them; when a probe scores better the pose moves there
(then point-to-plane ICP fixes the other directions) and is probed again; when a probe
scores the same the image does not fix that motion to that accuracy, and it is returned.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from contactmech.perception.camera import Camera
from contactmech.perception.icp import (
    MIN_PAIRS,
    IcpOutcome,
    PoseModel,
    _stable_step,
    evaluate,
    free_directions,
    icp,
)
from contactmech.perception.visibility import free_space_violation, visible_points
from contactmech.spatial import rotvec_to_matrix

__all__ = ["good_fit", "invert", "refine_pose", "score", "settle_free"]

#: Rounds of :func:`refine_pose`, two-way steps and ICP steps of each.
ROUNDS = 3
TWO_WAY_STEPS = 6
ICP_STEPS = 40
#: A candidate this good (fitness, free-space violation) needs no refinement.
GOOD_FITNESS = 0.99
GOOD_VIOLATION = 0.01
#: Where :func:`settle_free` probes a free motion: a turn of this angle (rad), or a shift of
#: this fraction of the model's size (5.3 mm for the 13 cm L-shape), whichever is reached
#: first: the accuracy the tests hold ``auto`` to (5 mm and 2°).
SETTLE_ANGLE = math.radians(2.0)
SETTLE_SHIFT = 0.04
#: Moves of :func:`settle_free` towards a better probe before it gives up.
SETTLE_ROUNDS = 4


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


def _moved(T: np.ndarray, x: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """``T`` (observed to model) after the model-frame motion ``x`` ``[ω, v]`` ``(6,)`` about
    ``centre`` ``(3,)``: ``q → exp(ω) (q - centre) + centre + v``."""
    step = np.eye(4)
    step[:3, :3] = rotvec_to_matrix(x[:3])
    step[:3, 3] = centre + x[3:] - step[:3, :3] @ centre
    return step @ T


def settle_free(
    m: PoseModel,
    points: np.ndarray,
    normals: np.ndarray,
    out: IcpOutcome,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
    exclude: np.ndarray | None = None,
) -> tuple[IcpOutcome, float, int, np.ndarray | None]:
    """``(outcome, its free-space violation, ICP steps taken, a motion the image does not
    fix or None)`` of the candidate ``out`` of the mesh model ``m`` in the observed
    ``points`` ``(N, 3)`` with ``normals`` ``(N, 3)``, its free motions settled by the image
    (module docstring): ``observed`` is the sensor's depth image ``(height, width)`` taken
    with ``camera``, ``distance`` the inlier distance, ``exclude`` a motion ``(6,)`` left to
    another search (:func:`~.icp.free_directions`). The motion returned ``[ω, v]`` ``(6,)``
    (model frame, about the matched points' centroid) is the probe that scored as well as
    the pose once no probe scores better; or the better probe when the pose is still
    improving after :data:`SETTLE_ROUNDS` moves or when ICP from it ends no better."""
    assert m.mesh is not None
    mesh = m.mesh

    def merit(T: np.ndarray) -> tuple[float, float]:
        v = free_space_violation(mesh, invert(T), camera, observed, distance)
        return evaluate(m, points, T, distance)[1] - v, v

    violation = free_space_violation(mesh, invert(out.transform), camera, observed, distance)
    base, steps, moves = out.fitness - violation, 0, 0
    while True:
        free, centre = free_directions(m, points, normals, out.transform, 3 * distance, exclude)
        best: tuple[float, np.ndarray] | None = None
        tie = None
        for x in free:
            reach = max(
                float(np.linalg.norm(x[:3])) / SETTLE_ANGLE,
                float(np.linalg.norm(x[3:])) / (SETTLE_SHIFT * m.extent),
            )
            for probe in (x / reach, -x / reach):
                value, _ = merit(_moved(out.transform, probe, centre))
                if value == base:
                    tie = probe if tie is None else tie  # the least constrained first
                elif value > base and (best is None or value > best[0]):
                    best = (value, probe)
        if best is None or moves == SETTLE_ROUNDS:
            return out, violation, steps, tie if best is None else best[1]
        start = _moved(out.transform, best[1], centre)
        trial = icp(m, points, normals, start, distance, 3 * distance, coarse=False)
        steps += trial.iterations
        value, v = merit(trial.transform)
        if not math.isfinite(trial.rmse) or value <= base:
            return out, violation, steps, best[1]
        out, violation, base, moves = trial, v, value, moves + 1
