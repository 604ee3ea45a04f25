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
   maps the cloud's centroid onto the model's;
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


def _batched_kabsch(
    src: np.ndarray, dst: np.ndarray, weight: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Weighted Kabsch of ``S`` paired sets ``(S, n, 3)``: ``R (S, 3, 3)``, ``t (S, 3)``."""
    wsum = np.maximum(weight.sum(axis=1), 1e-300)[:, None]
    cs = (weight[..., None] * src).sum(axis=1) / wsum
    cd = (weight[..., None] * dst).sum(axis=1) / wsum
    H = np.transpose(weight[..., None] * (src - cs[:, None]), (0, 2, 1)) @ (dst - cd[:, None])
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(np.transpose(Vt, (0, 2, 1)) @ np.transpose(U, (0, 2, 1))))
    D = np.zeros((len(d), 3, 3))
    D[:, 0, 0] = D[:, 1, 1] = 1.0
    D[:, 2, 2] = np.where(d == 0, 1.0, d)
    R = np.transpose(Vt, (0, 2, 1)) @ D @ np.transpose(U, (0, 2, 1))
    t = cd - (R @ cs[..., None])[..., 0]
    return R, t


def global_registration(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    distance: float,
    rng: np.random.Generator,
    starts: int = STARTS,
) -> tuple[IcpOutcome, int]:
    """The best ICP end point over ``starts`` start rotations (module docstring) and the
    total ICP steps taken. The outcome's transform maps observed points into the model."""
    n = len(points)
    pick = rng.choice(n, min(SUBSAMPLE, n), replace=False)
    sub = points[pick]
    sub_n = None if normals is None else normals[pick]
    R = _matrices(fibonacci_rotations(starts))
    t = model.centroid - R @ points.mean(axis=0)
    gate = np.full(starts, 0.5 * model.extent)
    steps = 0
    for _ in range(COARSE_STEPS):
        q = sub @ np.transpose(R, (0, 2, 1)) + t[:, None]
        d, j = model.nearest_approx(q)
        ok = d <= gate[:, None]
        if sub_n is not None:
            rn = sub_n @ np.transpose(R, (0, 2, 1))
            dots = (rn * model.normals[j]).sum(axis=2)
            ok &= (dots if model.oriented else np.abs(dots)) >= NORMAL_AGREEMENT
        w = ok.astype(float)
        dR, dt = _batched_kabsch(q, model.points[j], w)
        R = dR @ R
        t = (dR @ t[..., None])[..., 0] + dt
        rms = np.sqrt((w * np.where(ok, d, 0.0) ** 2).sum(axis=1) / np.maximum(w.sum(axis=1), 1.0))
        gate = np.maximum(distance, np.minimum(gate, 3.0 * rms))
        steps += 1
    q = sub @ np.transpose(R, (0, 2, 1)) + t[:, None]
    d, _ = model.nearest_approx(q)
    inside = d <= distance
    fitness = inside.mean(axis=1)
    rms = np.sqrt((np.where(inside, d, 0.0) ** 2).sum(axis=1) / np.maximum(inside.sum(axis=1), 1))
    order = np.lexsort((rms, -fitness))[:REFINED]
    best: IcpOutcome | None = None
    for s in order:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R[s], t[s]
        out = icp(
            model, points, normals, T, distance, gate=max(3 * distance, 3 * rms[s]), coarse=False
        )
        steps += out.iterations
        if best is None or (out.fitness, -out.rmse) > (best.fitness, -best.rmse):
            best = out
    assert best is not None
    return best, steps
