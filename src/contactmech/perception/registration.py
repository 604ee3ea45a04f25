"""Global registration: a pose from an unknown start, by ICP from many rotations at once.

Why not FPFH features with RANSAC (Rusu et al. 2009): on the small, partial clouds of a table-top
object (a few hundred points after downsampling, mostly planar patches) the features of
different points look alike and RANSAC's correspondences are mostly wrong. The search here needs
no features: ICP converges from any start within its basin (a few tens of degrees), so starting
it from a set of rotations that covers SO(3) finely enough and keeping the best end point finds
the global optimum. ``benchmarks/bench_perception.py`` compares it with Open3D's FPFH + RANSAC
on the same 100 poses.

1. the start rotations are the super-Fibonacci spiral (Alexa 2022), ``S`` quaternions spread
   uniformly over the 3-sphere (:func:`fibonacci_rotations`), each with the translation that
   maps the cloud's centroid onto the centroid of the model samples that the sensor sees at
   that rotation (facing it and not hidden by nearer ones; the model's centroid when the
   viewpoint is unknown);
2. all ``S`` starts run point-to-point ICP together on a subsample of the cloud, with normal
   agreement and a shrinking gate (:func:`~.icp_kernels.coarse_icp_kernel`); each step is one
   SVD per start and one lookup of the model's nearest-sample grid
   (:meth:`~.icp.PoseModel.nearest_approx`, exact to a grid cell, ample for the coarse search)
   instead of a KD-tree query;
3. the best few (by fitness, then RMS distance) are refined by point-to-plane ICP
   (:func:`~contactmech.perception.icp.icp`) on the whole cloud; the best refined one wins.

>>> q = fibonacci_rotations(4)
>>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=1), 1))
((4, 4), True)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from contactmech.perception.icp import NORMAL_AGREEMENT, IcpOutcome, PoseModel, icp
from contactmech.perception.icp_kernels import coarse_icp_kernel, visible_centres_kernel

__all__ = ["STARTS", "fibonacci_rotations", "global_registration"]

#: Start rotations of :func:`global_registration`.
STARTS = 320
#: Points of the cloud the batched starts use.
SUBSAMPLE = 160
#: Point-to-point steps of the batched starts.
COARSE_STEPS = 14
#: Starts refined on the whole cloud.
REFINED = 6
#: Distinct starts screened by the penalty (render-and-compare) when one is given.
SCREENED = 24
#: ICP steps of each refinement (the winner is polished to convergence by the caller).
REFINE_STEPS = 30
#: Cell of the z-buffer that finds the model samples seen at a start, relative to the model's
#: size: about three sample spacings (:data:`~.icp.SPACING`), so that the samples of a surface
#: seen face on leave no cell empty through which a hidden one would show.
VISIBLE_CELL = 0.03
#: Smallest rotation (rad) between two refined starts.
DISTINCT = math.radians(30)

_PSI = 1.533751168755204288118041  # the root of psi^4 = psi + 4 (Alexa 2022)


def fibonacci_rotations(count: int) -> np.ndarray:
    """``count`` unit quaternions ``(count, 4)`` ``(w, x, y, z)`` of the super-Fibonacci
    spiral (Alexa 2022, Algorithm 1): ``s = i + 1/2``, ``r = sqrt(s / n)``,
    ``R = sqrt(1 - s / n)``, ``a = 2 pi s / sqrt(2)``, ``b = 2 pi s / psi``,
    ``q = (r sin a, r cos a, R sin b, R cos b)``."""
    s = np.arange(count) + 0.5
    r, rr = np.sqrt(s / count), np.sqrt(1.0 - s / count)
    a, b = 2 * math.pi * s / math.sqrt(2.0), 2 * math.pi * s / _PSI
    return np.stack([r * np.sin(a), r * np.cos(a), rr * np.sin(b), rr * np.cos(b)], axis=1)


def _matrices(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def _start_centres(
    model: PoseModel, R: np.ndarray, points: np.ndarray, viewpoint: np.ndarray | None
) -> np.ndarray:
    """Where the cloud's centroid should land in the model frame for each start rotation
    ``R`` ``(S, 3, 3)``: the centroid of the model samples seen from the viewpoint
    (:func:`~.icp_kernels.visible_centres_kernel`; a sensor sees only those, so the centroid
    of a partial view is theirs, not the model's), or the model's centroid without a
    viewpoint."""
    if viewpoint is None:
        return np.broadcast_to(model.centroid, (len(R), 3))
    towards = R @ (np.asarray(viewpoint, dtype=float) - points.mean(axis=0))  # (S, 3)
    towards /= np.maximum(np.linalg.norm(towards, axis=1, keepdims=True), 1e-300)
    cell = VISIBLE_CELL * model.extent
    return visible_centres_kernel(towards, model.points, model.normals, model.centroid, cell)


def _distinct(R: np.ndarray, order: np.ndarray, count: int) -> list[int]:
    """The first ``count`` starts of ``order`` whose rotations ``R`` are more than
    :data:`DISTINCT` apart (non-maximum suppression): the best of each basin, so that one
    near-symmetric basin (a face seen turned over) cannot fill every refinement slot."""
    chosen: list[int] = []
    bound = 1 + 2 * math.cos(DISTINCT)  # tr(Ra^T Rb) = 1 + 2 cos(angle between them)
    for s in order:
        if all(np.sum(R[s] * R[c]) < bound for c in chosen):
            chosen.append(int(s))
            if len(chosen) == count:
                break
    return chosen


def global_registration(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    distance: float,
    rng: np.random.Generator,
    starts: int = STARTS,
    viewpoint: np.ndarray | None = None,
    penalty: Callable[[np.ndarray], float] | None = None,
) -> tuple[list[IcpOutcome], int]:
    """The refined ICP end points of the best :data:`REFINED` of ``starts`` start rotations,
    best first (by fitness, then RMS distance; module docstring), and the total ICP steps
    taken. Each outcome's transform maps observed points into the model. ``penalty`` (of an
    observed-to-model transform, e.g. its free-space violation) re-ranks the best
    :data:`SCREENED` distinct starts by fitness minus penalty before they are refined."""
    n = len(points)
    pick = rng.choice(n, min(SUBSAMPLE, n), replace=False)
    sub = points[pick]
    sub_n = None if normals is None else normals[pick]
    R = np.ascontiguousarray(_matrices(fibonacci_rotations(starts)))
    t = np.ascontiguousarray(_start_centres(model, R, points, viewpoint) - R @ points.mean(axis=0))
    fitness, rms, _, _ = coarse_icp_kernel(
        np.ascontiguousarray(sub),
        np.ascontiguousarray(sub if sub_n is None else sub_n),
        sub_n is not None,
        model.oriented,
        NORMAL_AGREEMENT,
        R,
        t,
        model.points,
        model.normals,
        model.grid,
        model.grid_origin,
        model.grid_cell,
        0.5 * model.extent,
        distance,
        COARSE_STEPS,
        0.0,
        0.0,
        3,
    )
    steps = starts * COARSE_STEPS
    order = _distinct(R, np.lexsort((rms, -fitness)), REFINED if penalty is None else SCREENED)
    if penalty is not None:
        scored = []
        for s in order:
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = R[s], t[s]
            scored.append(fitness[s] - penalty(T))
        order = [order[k] for k in np.argsort(-np.asarray(scored), kind="stable")[:REFINED]]
    refined: list[IcpOutcome] = []
    for s in order:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R[s], t[s]
        gate = max(3 * distance, min(3 * float(rms[s]), 0.5 * model.extent))
        out = icp(
            model, points, normals, T, distance, gate, coarse=False, max_iterations=REFINE_STEPS
        )
        refined.append(out)
        steps += refined[-1].iterations
    refined.sort(key=lambda out: (-out.fitness, out.rmse))
    return refined, steps
