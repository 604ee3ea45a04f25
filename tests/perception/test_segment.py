"""RANSAC planes and Euclidean clusters, on clouds whose plane and clusters are known by
construction (Fischler & Bolles 1981; the hypothesis count of Hartley & Zisserman 2004, §4.7.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.perception import PerceptionStatus, cluster, ransac_iterations, segment_plane


def tilted_plane_with_outliers(seed: int, n: int = 10_000, sigma: float = 0.001):
    """Half the points on the plane n.x + d = 0 (noise sigma along n), half outliers at least
    5 cm off it, spread over the same 1 m square."""
    rng = np.random.default_rng(seed)
    normal = np.array([0.2, -0.3, 1.0]) / np.linalg.norm([0.2, -0.3, 1.0])
    offset = -0.4
    u = np.cross(normal, [1.0, 0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    half = n // 2
    ab = rng.uniform(-0.5, 0.5, (n, 2))
    height = np.concatenate(
        [
            sigma * rng.standard_normal(half),
            rng.choice([-1, 1], n - half) * rng.uniform(0.05, 0.5, n - half),
        ]
    )
    points = -offset * normal + ab[:, :1] * u + ab[:, 1:] * v + height[:, None] * normal
    return points, normal, offset


def test_iteration_formula():
    """N = ceil(ln(1 - p) / ln(1 - w^s)) (H&Z eq. 4.18): 35 for p = 0.99, w = 0.5, s = 3;
    17 for w = 0.5, s = 2 (H&Z Table 4.3 row s = 2, 50 %: 17)."""
    assert ransac_iterations(0.99, 0.5, 3) == 35 == math.ceil(math.log(0.01) / math.log(0.875))
    assert ransac_iterations(0.99, 0.5, 2) == 17
    assert ransac_iterations(0.99, 0.5, 4) == 72  # H&Z Table 4.3: s = 4, 50 % -> 72


def test_plane_with_half_outliers():
    """10,000 points, 50 % outliers, sigma = 1 mm: normal within 0.5 deg, offset within 1 mm,
    and the adaptive count stops at the 35 hypotheses that w = 0.5 needs."""
    points, normal, offset = tilted_plane_with_outliers(seed=0)
    res = segment_plane(points, distance=0.005, seed=0)
    assert res.success and res.status is PerceptionStatus.SOLVED
    sign = np.sign(res.normal @ normal)
    angle = math.degrees(math.acos(min(1.0, abs(res.normal @ normal))))
    assert angle < 0.5
    assert abs(sign * res.offset - offset) < 0.001
    assert res.iterations == 35
    assert res.inlier_ratio == pytest.approx(0.5, abs=0.001)
    assert set(res.inliers.tolist()) == set(range(5000))
    assert res.residual == pytest.approx(0.001, rel=0.1)  # the RMS of the noise


def test_fixed_iterations_and_statuses():
    points, _, _ = tilted_plane_with_outliers(seed=1, n=400)
    assert segment_plane(points, 0.005, iterations=7, seed=2).iterations == 7
    few = segment_plane(points[:2], 0.005)
    assert few.status is PerceptionStatus.TOO_FEW_POINTS and not few.success
    line = np.column_stack([np.linspace(0, 1, 50), np.zeros(50), np.zeros(50)])
    assert segment_plane(line, 0.001).status is PerceptionStatus.DEGENERATE
    with pytest.raises(InputError, match="distance"):
        segment_plane(points, -1.0)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31), st.integers(1, 5))
def test_clusters_are_the_separated_blobs(seed, k):
    """Blobs of radius 1 cm whose centres are 10 cm apart: clustering at 2 cm finds exactly
    the blobs (Rusu 2009, §4.2), largest first, as a partition of the points."""
    rng = np.random.default_rng(seed)
    sizes = rng.integers(20, 60, k)
    centres = 0.1 * np.arange(k)[:, None] * np.array([1.0, 0.3, 0.0])
    blobs = [c + 0.01 * rng.uniform(-1, 1, (s, 3)) / math.sqrt(3) for c, s in zip(centres, sizes)]
    points = np.concatenate(blobs)
    found = cluster(points, 0.02, min_points=5)
    assert len(found) == k
    assert sorted(len(c) for c in found) == sorted(sizes.tolist())
    assert [len(c) for c in found] == sorted((len(c) for c in found), reverse=True)
    assert np.array_equal(np.sort(np.concatenate(found)), np.arange(len(points)))
    label = np.repeat(np.arange(k), sizes)
    assert all(len(set(label[c].tolist())) == 1 for c in found)


def test_cluster_min_points_and_empty():
    pts = np.array([[0, 0, 0], [0.01, 0, 0], [1.0, 0, 0]])
    assert [c.tolist() for c in cluster(pts, 0.05, min_points=2)] == [[0, 1]]
    assert cluster(np.zeros((0, 3)), 0.05) == []


def test_seed_is_the_fourth_argument() -> None:
    # the documented signature segment_plane(points, distance, iterations=None, seed=0):
    # a positional seed must not land in another parameter
    rng = np.random.default_rng(4)
    points = np.column_stack([rng.uniform(-1, 1, (200, 2)), rng.normal(0, 1e-3, 200)])
    a = segment_plane(points, 0.005, None, 3)
    b = segment_plane(points, 0.005, seed=3)
    np.testing.assert_array_equal(a.inliers, b.inliers)
    assert a.normal.tolist() == b.normal.tolist()
