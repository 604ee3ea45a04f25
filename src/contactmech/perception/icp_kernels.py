"""Compiled pieces of ICP and its global search: point-to-point ICP on a model's
nearest-sample grid from many starts at once, and where each start should put the cloud.

:func:`coarse_icp_kernel` is the coarse stage of both the global search
(:mod:`.registration`: hundreds of start rotations on a subsample of the cloud) and of
point-to-plane ICP from one start (:func:`~.icp.icp`: its point-to-point start on about a
thousand points). Each step matches every point to the model sample nearest to the centre of
its grid cell (:meth:`~.icp.PoseModel.nearest_approx`: within a cell of the true nearest
sample, ample for a stage that only has to come near), rejects pairs whose normals disagree
and pairs beyond the gate, and applies the closed-form rotation of the cross-covariance's SVD
(Arun, Huang & Blostein 1987, with Umeyama's 1991 sign fix), as :func:`~.icp.kabsch` does.
The gate shrinks to three times the RMS distance of the pairs, but never below ``distance``
(so ``distance`` equal to the starting gate keeps it fixed).

:func:`visible_centres_kernel` gives each start rotation of the global search the centroid of
the model samples a sensor would see from the cloud's side: those facing it that no sample
nearer to it hides, by a z-buffer over a square grid of cells across the view direction (an
orthographic view: the object is small against its distance from the sensor), one sample
per cell, so weighted by projected area as the sensor's pixels weigh the cloud. A partial
view's centroid is theirs; the samples that merely face the sensor also hold a concave
model's hidden inner faces (a mug's inner wall behind its outer one), whose centroid lies
centimetres off.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["CONVERGED", "RAN", "TOO_FEW", "coarse_icp_kernel", "visible_centres_kernel"]

#: What each start of :func:`coarse_icp_kernel` ended with: all its steps, an update below
#: the tolerance, fewer pairs than needed.
RAN, CONVERGED, TOO_FEW = 0, 1, 2


@numba.njit(cache=True)
def coarse_icp_kernel(
    sub: np.ndarray,
    sub_n: np.ndarray,
    use_normals: bool,
    oriented: bool,
    agreement: float,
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
    tol_rotation: float,
    tol_move: float,
    min_pairs: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Point-to-point ICP of ``sub`` ``(n, 3)`` (normals ``sub_n`` ``(n, 3)``, used when
    ``use_normals``: pairs agree when the cosine, or its magnitude unless ``oriented``, is at
    least ``agreement``) from each start ``R[s]`` ``(S, 3, 3)``, ``t[s]`` ``(S, 3)``, updated in
    place, for at most ``steps`` steps (module docstring). A start stops early once an update
    moves less than ``tol_rotation`` (``|dR - I|`` Frobenius) and ``tol_move`` (``|dt|``, m),
    and fails with fewer than ``min_pairs`` pairs. Returns per start the fitness (the share of
    points within ``distance`` of their sample) and RMS distance of those at the final pose,
    the steps taken (ints) and how it ended (:data:`RAN`, :data:`CONVERGED`,
    :data:`TOO_FEW`)."""
    size = grid.shape[0]
    n = sub.shape[0]
    S = R.shape[0]
    fitness = np.zeros(S)
    rms_out = np.full(S, np.inf)
    taken = np.zeros(S, dtype=np.int64)
    ended = np.zeros(S, dtype=np.int64)
    q = np.empty(3)
    pairs_src = np.empty((n, 3))
    pairs_dst = np.empty((n, 3))
    for s in range(S):
        gate = gate0
        final = False
        for step in range(steps + 1):
            final = final or step == steps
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
                if final:  # the final evaluation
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
                    if dot < agreement:
                        continue
                k = int(wsum)
                for a in range(3):
                    pairs_src[k, a] = q[a]
                    pairs_dst[k, a] = model_points[j, a]
                    cs[a] += q[a]
                    cd[a] += model_points[j, a]
                wsum += 1.0
                sq += d2
            if final:
                fitness[s] = hits / n
                rms_out[s] = np.sqrt(sq / hits) if hits > 0 else np.inf
                break
            k = int(wsum)
            if k < max(min_pairs, 3):
                ended[s] = TOO_FEW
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
            taken[s] += 1
            gate = max(distance, min(gate, 3.0 * np.sqrt(sq / wsum)))
            turn = np.sqrt(np.sum((dR - np.eye(3)) ** 2))
            if turn < tol_rotation and np.sqrt(np.sum(dt**2)) < tol_move:
                ended[s] = CONVERGED
                final = True
    return fitness, rms_out, taken, ended


@numba.njit(cache=True)
def visible_centres_kernel(
    towards: np.ndarray, points: np.ndarray, normals: np.ndarray, centre: np.ndarray, cell: float
) -> np.ndarray:  # pragma: no cover - compiled
    """The centroid ``(S, 3)`` of the samples ``points`` ``(M, 3)`` (outward ``normals``
    ``(M, 3)``) seen along each direction ``towards[s]`` ``(S, 3)`` (unit, model frame, from
    the model to the sensor): per cell of side ``cell`` of the plane across it (a grid about
    ``centre`` ``(3,)`` wide enough for every sample), the facing sample nearest to the
    sensor (module docstring); ``centre`` where no sample faces it."""
    S = towards.shape[0]
    M = points.shape[0]
    reach = 0.0
    for i in range(M):
        reach = max(reach, np.sqrt(np.sum((points[i] - centre) ** 2)))
    side = int(2 * reach / cell) + 2
    best = np.empty(side * side)
    owner = np.empty(side * side, dtype=np.int64)
    out = np.empty((S, 3))
    for s in range(S):
        d = towards[s]
        u = np.cross(d, np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0]))
        u /= np.sqrt(np.sum(u**2))
        v = np.cross(d, u)
        best[:] = -np.inf
        owner[:] = -1
        for i in range(M):
            if normals[i, 0] * d[0] + normals[i, 1] * d[1] + normals[i, 2] * d[2] <= 0:
                continue
            r = points[i] - centre
            a = int((r[0] * u[0] + r[1] * u[1] + r[2] * u[2] + reach) / cell)
            b = int((r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + reach) / cell)
            k = a * side + b
            h = r[0] * d[0] + r[1] * d[1] + r[2] * d[2]
            if h > best[k]:
                best[k], owner[k] = h, i
        total = np.zeros(3)
        count = 0
        for k in range(side * side):
            if owner[k] >= 0:
                total += points[owner[k]]
                count += 1
        out[s] = total / count if count > 0 else centre
    return out
