"""Segmentation of a point cloud: RANSAC planes and Euclidean clusters.

:func:`segment_plane` is RANSAC (Fischler & Bolles 1981): planes through ``s = 3`` random
points, scored by their inliers (points within ``distance``), with the adaptive number of
hypotheses (Hartley & Zisserman 2004, §4.7.1, Algorithm 4.5)

    N = ⌈ln(1 - p) / ln(1 - w^s)⌉

for confidence ``p`` and the inlier ratio ``w`` of the best plane so far (:func:`ransac_iterations`;
35 for ``p = 0.99, w = 0.5, s = 3``); the best plane is then refitted by least squares (total
least squares: the normal is the smallest singular vector of the centred inliers) and its inliers
recomputed. The plane is ``n . x + offset = 0`` with unit ``n``.

:func:`cluster` is Euclidean clustering (Rusu 2009, §4.2): the connected components of the graph
joining points closer than ``distance`` (:meth:`scipy.spatial.cKDTree.query_pairs` and
:func:`scipy.sparse.csgraph.connected_components`), which is DBSCAN with ``min_samples = 1``.

>>> ransac_iterations(0.99, 0.5, 3)
35
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from contactmech.perception.status import PerceptionMethod, PerceptionStatus
from contactmech.result import SolverResult
from contactmech.validation import finite_array, finite_float, positive_float, positive_int

__all__ = ["PlaneResult", "cluster", "ransac_iterations", "segment_plane"]

#: Hypotheses evaluated per vectorised batch of :func:`segment_plane`.
BATCH = 64
#: Upper bound of the adaptive hypothesis count of :func:`segment_plane`.
MAX_ITERATIONS = 10_000


def ransac_iterations(confidence: float, inlier_ratio: float, sample: int = 3) -> int:
    """``⌈ln(1 - p) / ln(1 - w^s)⌉``: hypotheses needed to draw one all-inlier sample of
    ``s`` points with probability ``p`` when a fraction ``w`` of the points are inliers
    (Hartley & Zisserman 2004, eq. 4.18). ``w = 1`` needs 1; ``w = 0`` never succeeds (a
    huge number is returned).

    >>> ransac_iterations(0.99, 0.8), ransac_iterations(0.99, 1.0)
    (7, 1)
    """
    p = finite_float(confidence, "confidence", low=0.0, high=1.0)
    w = finite_float(inlier_ratio, "inlier_ratio", low=0.0, high=1.0)
    s = positive_int(sample, "sample")
    good = w**s
    if good >= 1.0 or p <= 0.0:
        return 1
    if good <= 0.0 or p >= 1.0:
        return 2**62
    return max(1, math.ceil(math.log(1.0 - p) / math.log1p(-good)))


@dataclass(frozen=True, eq=False, kw_only=True)
class PlaneResult(SolverResult):
    """A plane ``normal . x + offset = 0`` fitted by :func:`segment_plane`.

    ``inliers`` are indices into the points; ``residual`` the RMS distance of the inliers to
    the refined plane (re-checked against ``tolerance``, the inlier distance); ``iterations``
    the hypotheses drawn; ``inlier_ratio`` ``len(inliers) / N``.
    """

    normal: np.ndarray
    offset: float
    inliers: np.ndarray
    inlier_ratio: float
    status: PerceptionStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: PerceptionMethod = PerceptionMethod.RANSAC

    def distance(self, points: Any) -> np.ndarray:
        """Signed distances ``(N,)`` of ``points`` ``(N, 3)`` to the plane."""
        return np.asarray(
            finite_array(points, "points", shape=(None, 3)) @ self.normal + self.offset
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "normal": self.normal.tolist(),
            "offset": self.offset,
            "inliers": len(self.inliers),
            "inlier_ratio": self.inlier_ratio,
            "status": self.status.value,
            "iterations": self.iterations,
            "residual": self.residual,
        }


def _fit(points: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Total least squares plane of ``points``: ``(normal, offset, second singular value)``."""
    c = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - c, full_matrices=False)
    n = vt[-1]
    return n, float(-n @ c), float(s[1] if len(s) > 1 else 0.0)


def segment_plane(
    points: Any,
    distance: float,
    iterations: int | None = None,
    seed: int = 0,
    *,
    confidence: float = 0.99,
) -> PlaneResult:
    """The dominant plane of ``points`` ``(N, 3)`` by RANSAC (module docstring).

    ``iterations``: a fixed number of hypotheses; ``None`` (default) adapts it to the best
    inlier ratio with ``confidence``, up to :data:`MAX_ITERATIONS`. The status is
    ``SOLVED``, ``ITERATION_LIMIT`` (the adaptive count was not reached),
    ``TOO_FEW_POINTS`` (fewer than 3 points or inliers), ``DEGENERATE`` (collinear) or
    ``INACCURATE`` (the refit's RMS distance exceeds ``distance``).

    >>> rng = np.random.default_rng(0)
    >>> floor = np.column_stack([rng.random((200, 2)), np.zeros(200)])
    >>> res = segment_plane(floor, 0.001)
    >>> res.success, np.abs(res.normal).round(6).tolist(), len(res.inliers)
    (True, [0.0, 0.0, 1.0], 200)
    """
    p = finite_array(points, "points", shape=(None, 3))
    tol = positive_float(distance, "distance")
    fixed = None if iterations is None else positive_int(iterations, "iterations")
    rng = np.random.default_rng(positive_int(seed, "seed", low=0))
    n_pts = len(p)

    def result(status: PerceptionStatus, message: str, **fields: Any) -> PlaneResult:
        base: dict[str, Any] = {
            "normal": np.full(3, np.nan),
            "offset": math.nan,
            "inliers": np.zeros(0, dtype=np.int64),
            "inlier_ratio": 0.0,
            "iterations": 0,
            "residual": math.nan,
        }
        base.update(fields)
        return PlaneResult(status=status, message=message, tolerance=tol, **base)

    if n_pts < 3:
        return result(PerceptionStatus.TOO_FEW_POINTS, f"{n_pts} points: a plane needs 3")
    scale = float(np.abs(p - p.mean(axis=0)).max()) or 1.0
    best_count, best_plane = 0, (np.zeros(3), 0.0)
    needed = fixed if fixed is not None else MAX_ITERATIONS
    drawn = 0
    while drawn < needed:
        size = min(BATCH, needed - drawn)
        idx = np.stack([rng.choice(n_pts, 3, replace=False) for _ in range(size)])
        a, b, c = p[idx[:, 0]], p[idx[:, 1]], p[idx[:, 2]]
        normal = np.cross(b - a, c - a)
        length = np.linalg.norm(normal, axis=1)
        ok = length > 1e-12 * scale * scale
        normal = normal / np.where(ok, length, 1.0)[:, None]
        offset = -np.einsum("ij,ij->i", normal, a)
        counts = np.where(ok, (np.abs(p @ normal.T + offset) <= tol).sum(axis=0), 0)
        for j in range(size):  # sequential bookkeeping: the count is that of a serial loop
            drawn += 1
            if counts[j] > best_count:
                best_count, best_plane = int(counts[j]), (normal[j], float(offset[j]))
                if fixed is None:
                    needed = min(MAX_ITERATIONS, ransac_iterations(confidence, best_count / n_pts))
            if drawn >= needed:
                break
    if best_count < 3:
        return result(
            PerceptionStatus.DEGENERATE if best_count == 0 else PerceptionStatus.TOO_FEW_POINTS,
            f"no plane with 3 inliers within {tol:g} in {drawn} hypotheses",
            iterations=drawn,
        )
    n, d = best_plane
    inliers = np.flatnonzero(np.abs(p @ n + d) <= tol)
    for _ in range(2):  # refit on the inliers, then recompute them with the refined plane
        n, d, spread = _fit(p[inliers])
        refined = np.flatnonzero(np.abs(p @ n + d) <= tol)
        if len(refined) < 3:
            break
        inliers = refined
    n, d, spread = _fit(p[inliers])
    if n[np.argmax(np.abs(n))] < 0:  # a deterministic sign: largest component positive
        n, d = -n, -d
    rms = float(np.sqrt(np.mean((p[inliers] @ n + d) ** 2)))
    fields = {
        "normal": n,
        "offset": d,
        "inliers": inliers,
        "inlier_ratio": len(inliers) / n_pts,
        "iterations": drawn,
        "residual": rms,
    }
    if spread <= 1e-12 * scale:
        return result(PerceptionStatus.DEGENERATE, "the inliers are collinear", **fields)
    if not rms <= tol:
        return result(PerceptionStatus.INACCURATE, f"RMS distance {rms:.3g} > {tol:g}", **fields)
    if fixed is None and drawn < needed:
        return result(
            PerceptionStatus.ITERATION_LIMIT,
            f"stopped at {drawn} hypotheses, {needed} needed for confidence {confidence:g}",
            **fields,
        )
    return result(
        PerceptionStatus.SOLVED,
        f"{len(inliers)} inliers ({len(inliers) / n_pts:.1%}) in {drawn} hypotheses",
        **fields,
    )


def cluster(points: Any, distance: float, min_points: int = 1) -> list[np.ndarray]:
    """Euclidean clusters of ``points`` ``(N, 3)``: index arrays of the connected components
    of the ``distance`` graph with at least ``min_points`` points, largest first (ties by
    their first index).

    >>> pts = [[0, 0, 0], [0.01, 0, 0], [1, 0, 0], [1.01, 0, 0], [1.02, 0, 0], [5, 5, 5]]
    >>> [c.tolist() for c in cluster(pts, 0.05, min_points=2)]
    [[2, 3, 4], [0, 1]]
    """
    p = finite_array(points, "points", shape=(None, 3))
    radius = positive_float(distance, "distance")
    least = positive_int(min_points, "min_points")
    if len(p) == 0:
        return []
    pairs = cKDTree(p).query_pairs(radius, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(p), len(p)))
    _, labels = connected_components(graph, directed=False)
    order = np.argsort(labels, kind="stable")
    groups = np.split(order, np.flatnonzero(np.diff(labels[order])) + 1)
    keep = [g for g in groups if len(g) >= least]
    keep.sort(key=lambda g: (-len(g), int(g[0])))
    return keep
