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
   maps the cloud's centroid onto the centroid of the model samples that face the sensor at
   that rotation (the model's centroid when the viewpoint is unknown);
2. all ``S`` starts run point-to-point ICP together on a subsample of the cloud, with normal
   agreement and a shrinking gate; each step is one batched SVD and one lookup of the model's
   nearest-sample grid (:meth:`~.icp.PoseModel.nearest_approx`, exact to a grid cell, ample
   for the coarse search) instead of a KD-tree query;
3. the best few (by fitness, then RMS distance) are refined by point-to-plane ICP
   (:func:`~contactmech.perception.icp.icp`) on the whole cloud; the best refined one wins.

>>> q = fibonacci_rotations(4)
>>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=1), 1))
((4, 4), True)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numba
import numpy as np

from contactmech.perception.icp import NORMAL_AGREEMENT, IcpOutcome, PoseModel, icp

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


@numba.njit(cache=True)
def _coarse_icp(
    sub: np.ndarray,
    sub_n: np.ndarray,
    use_normals: bool,
    oriented: bool,
    R: np.ndarray,
    t: np.ndarray,
    model_points: np.ndarray,
    model_normals: np.ndarray,
    grid: np.ndarray,
    origin: np.ndarray,
    cell: float,
    gate0: float,
    distance: float,
    steps: int,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Point-to-point ICP of ``sub`` ``(n, 3)`` from each start ``R[s], t[s]`` (updated in
    place) against the model's nearest-sample grid, with normal agreement and the gate
    shrinking to three times the RMS distance; returns each start's final fitness (within
    ``distance``) and RMS distance over the matched points."""
    size = grid.shape[0]
    n = sub.shape[0]
    S = R.shape[0]
    fitness = np.zeros(S)
    rms_out = np.full(S, np.inf)
    q = np.empty(3)
    pairs_src = np.empty((n, 3))
    pairs_dst = np.empty((n, 3))
    for s in range(S):
        gate = gate0
        for step in range(steps + 1):
            wsum = 0.0
            cs = np.zeros(3)
            cd = np.zeros(3)
            sq = 0.0
            hits = 0
            for i in range(n):
                for a in range(3):
                    q[a] = R[s, a, 0] * sub[i, 0] + R[s, a, 1] * sub[i, 1] + R[s, a, 2] * sub[i, 2]
                    q[a] += t[s, a]
                c0 = int(np.floor((q[0] - origin[0]) / cell))
                c1 = int(np.floor((q[1] - origin[1]) / cell))
                c2 = int(np.floor((q[2] - origin[2]) / cell))
                if c0 < 0 or c1 < 0 or c2 < 0 or c0 >= size or c1 >= size or c2 >= size:
                    continue
                j = grid[c0, c1, c2]
                d2 = 0.0
                for a in range(3):
                    d2 += (q[a] - model_points[j, a]) ** 2
                d = np.sqrt(d2)
                if step == steps:  # the final evaluation
                    if d <= distance:
                        hits += 1
                        sq += d2
                    continue
                if d > gate:
                    continue
                if use_normals:
                    dot = 0.0
                    for a in range(3):
                        rn = R[s, a, 0] * sub_n[i, 0] + R[s, a, 1] * sub_n[i, 1]
                        dot += (rn + R[s, a, 2] * sub_n[i, 2]) * model_normals[j, a]
                    if not oriented:
                        dot = abs(dot)
                    if dot < NORMAL_AGREEMENT:
                        continue
                k = int(wsum)
                for a in range(3):
                    pairs_src[k, a] = q[a]
                    pairs_dst[k, a] = model_points[j, a]
                    cs[a] += q[a]
                    cd[a] += model_points[j, a]
                wsum += 1.0
                sq += d2
            if step == steps:
                fitness[s] = hits / n
                rms_out[s] = np.sqrt(sq / hits) if hits > 0 else np.inf
                break
            k = int(wsum)
            if k < 3:
                break
            cs /= wsum
            cd /= wsum
            H = np.zeros((3, 3))
            for i in range(k):
                for a in range(3):
                    for b in range(3):
                        H[a, b] += (pairs_src[i, a] - cs[a]) * (pairs_dst[i, b] - cd[b])
            U, _, Vt = np.linalg.svd(H)
            V = Vt.T
            D = np.eye(3)
            if np.linalg.det(V @ U.T) < 0:
                D[2, 2] = -1.0
            dR = V @ D @ U.T
            dt = cd - dR @ cs
            R[s] = dR @ R[s]
            t[s] = dR @ t[s] + dt
            gate = max(distance, min(gate, 3.0 * np.sqrt(sq / wsum)))
    return fitness, rms_out


def _start_centres(
    model: PoseModel, R: np.ndarray, points: np.ndarray, viewpoint: np.ndarray | None
) -> np.ndarray:
    """Where the cloud's centroid should land in the model frame for each start rotation
    ``R`` ``(S, 3, 3)``: the centroid of the model samples facing the viewpoint (a sensor sees
    only those, so the centroid of a partial view is theirs, not the model's), or the model's
    centroid without a viewpoint."""
    if viewpoint is None:
        return np.broadcast_to(model.centroid, (len(R), 3))
    towards = R @ (np.asarray(viewpoint, dtype=float) - points.mean(axis=0))  # (S, 3)
    facing = (model.normals @ towards.T > 0).T.astype(float)  # (S, M)
    count = facing.sum(axis=1, keepdims=True)
    centres = facing @ model.points / np.maximum(count, 1.0)
    return np.where(count > 0, centres, model.centroid)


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
    fitness, rms = _coarse_icp(
        np.ascontiguousarray(sub),
        np.ascontiguousarray(sub if sub_n is None else sub_n),
        sub_n is not None,
        model.oriented,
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
