"""Pose estimation on rendered clouds whose pose is known by construction: point-to-plane ICP
(Chen & Medioni 1992; Low 2004), the global search, ADD / ADD-S (Hinterstoisser et al. 2012)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.perception import (
    DepthNoise,
    PerceptionStatus,
    add_error,
    adds_error,
    depth_to_points,
    estimate_pose,
    render_depth,
    rotation_error,
    translation_error,
)
from contactmech.spatial import rotvec_to_matrix

from .conftest import rigid

TRUTH = rigid(rotvec_to_matrix([0.2, -0.1, 0.4]), [0.01, 0.0, 0.02])
#: 10 degrees about a horizontal axis and 2 cm along x: the start error of the ICP tests.
START_ERROR = rigid(
    rotvec_to_matrix(math.radians(10) * np.array([1.0, 1.0, 0.0]) / math.sqrt(2)), [0.02, 0, 0]
)


@pytest.fixture(scope="module")
def seen(ell, camera):
    return depth_to_points(render_depth([(ell, TRUTH)], camera), camera)


def test_icp_noiseless_is_exact(ell_model, seen, camera):
    """Point-to-plane ICP from a 10 deg / 2 cm error on a noiseless rendering: the exact pose
    to 1e-6 m (a rendered point lies exactly on the model surface)."""
    res = estimate_pose(
        ell_model, seen, init=TRUTH @ START_ERROR, method="point_to_plane", camera=camera
    )
    assert res.success and res.status is PerceptionStatus.SOLVED
    assert translation_error(res.pose, TRUTH) < 1e-6
    assert add_error(ell_model.points, res.pose, TRUTH) < 1e-6
    assert res.fitness > 0.99 and res.rmse < 0.1 * res.tolerance  # tangent planes at edges


def test_icp_with_sensor_noise(ell, ell_model, camera):
    """sigma = 1 mm of axial noise: within 1 mm and 0.5 deg."""
    z = float(np.linalg.norm(camera.center))
    noise = DepthNoise(gaussian=0.001 / z**2)
    cloud = depth_to_points(render_depth([(ell, TRUTH)], camera, noise, seed=1), camera)
    res = estimate_pose(
        ell_model, cloud, init=TRUTH @ START_ERROR, method="point_to_plane", camera=camera
    )
    assert res.success
    assert translation_error(res.pose, TRUTH) < 1e-3
    assert math.degrees(rotation_error(res.pose, TRUTH)) < 0.5
    assert res.rmse == pytest.approx(0.001, rel=0.5)  # the noise itself


def test_flip_defeats_icp_but_not_auto(ell_model, seen, camera):
    """From a 180 deg flip ICP alone converges to a wrong pose (and says so); auto finds it."""
    flip = TRUTH @ rigid(rotvec_to_matrix([math.pi, 0, 0]), [0, 0, 0])
    local = estimate_pose(ell_model, seen, init=flip, method="point_to_plane", camera=camera)
    assert not local.success and math.degrees(rotation_error(local.pose, TRUTH)) > 45
    res = estimate_pose(ell_model, seen, init=flip, method="auto", camera=camera)
    assert res.success
    assert translation_error(res.pose, TRUTH) < 1e-6 and rotation_error(res.pose, TRUTH) < 1e-6


def test_point_to_point_option(ell_model, seen, camera):
    """Point-to-point ICP (Besl & McKay 1992) gets close but, matching points to samples
    about 2 mm apart, not exact: within 1 mm and 0.5 deg."""
    res = estimate_pose(
        ell_model, seen, init=TRUTH @ START_ERROR, method="point_to_point", camera=camera
    )
    assert res.method == "point_to_point" and res.success
    assert translation_error(res.pose, TRUTH) < 1e-3
    assert math.degrees(rotation_error(res.pose, TRUTH)) < 0.5


def test_model_as_points_and_too_few(ell_model, seen, camera):
    """An (M, 3) model works from a small error (its normals are unoriented, so from a large
    one it may match a 1 cm wall's far side); 5 points are too few (a status, no error)."""
    near = TRUTH @ rigid(rotvec_to_matrix([0.0, 0.0, math.radians(2)]), [0.003, 0, 0])
    res = estimate_pose(ell_model.points, seen, init=near, method="point_to_plane", camera=camera)
    assert translation_error(res.pose, TRUTH) < 1e-3
    few = estimate_pose(ell_model, seen[:5])
    assert few.status is PerceptionStatus.TOO_FEW_POINTS and not few.success
    assert few.to_dict()["rmse"] is None


def test_adds_is_zero_for_a_symmetry():
    """ADD-S of a pose equivalent under a symmetry is 0 where ADD is not: a cylinder turned
    about its axis by one facet (the sampled points map onto each other)."""
    phi = 2 * math.pi * np.arange(24) / 24
    ring = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(24)])
    turned = rigid(rotvec_to_matrix([0, 0, 2 * math.pi / 24]), [0, 0, 0])
    assert adds_error(ring, turned, np.eye(4)) < 1e-12
    assert add_error(ring, turned, np.eye(4)) == pytest.approx(2 * math.sin(math.pi / 24))
    assert math.degrees(rotation_error(turned, np.eye(4))) == pytest.approx(15)


def test_auto_from_random_rotations_is_right_or_says_so(ell, ell_model):
    """The issue's figure: ``auto`` from random rotations of the L-shape (a 320 x 240 view)
    finds at least 95 % within 5 mm / 2 deg, and every pose it calls a success is one of those
    (no wrong True). Statistics over 100 rotations: 100 of 100 within 5 mm / 2 deg and
    ``solved`` for each of seeds 3, 5, 7, 11 and 13, the largest error 0.97 deg. Seed 7's
    first rotation was a wrong success (2.3 deg and 1.6 mm off: the cloud, almost only one
    face, leaves the turn about its normal to the outline, and the final fit did not move
    it), and so were seed 13's rotations 16 (2.7 deg) and 60 (turned over: the candidate
    near the truth, left 1.7 deg off, lost the ranking), until the image settled what the
    fit leaves free (``perception.refine.settle_free``; ``test_free_motions.py`` pins the
    cases; benchmarks/RESULTS.md). On these 24 (seed 3) it misses at most one, which a
    rate of 98.5 % passes with probability 0.95. The global search without the
    render-and-compare refinement (``perception.refine``) found 91 of the 100 and 22 of
    these 24 (it fails here)."""
    from contactmech.perception import Camera
    from contactmech.spatial import quaternion_to_matrix

    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], width=320, height=240, fx=262.5)
    rng = np.random.default_rng(3)
    right = 0
    for _ in range(24):
        truth = rigid(quaternion_to_matrix(rng.standard_normal(4)), [0.0, 0.0, 0.0])
        cloud = depth_to_points(render_depth([(ell, truth)], cam), cam)
        res = estimate_pose(ell_model, cloud, camera=cam)
        close = translation_error(res.pose, truth) < 0.005
        close &= math.degrees(rotation_error(res.pose, truth)) < 2
        assert close or not res.success
        right += close
    assert right >= 23  # 95.8 %


def test_lens_distortion_end_to_end(ell, ell_model):
    """Rendered through a distorted lens (Brown-Conrady, Kinect-like k1 = 0.2, k2 = -0.5,
    OpenCV's order) and unprojected with the same model, the cloud gives the pose: ICP within
    1 mm / 0.5 deg and auto from a flip within 5 mm / 2 deg (the renderer places a depth to
    half a pixel). Unprojected as if the lens were a pinhole, the same image fails the 0.5 deg
    bar, with over twice the ADD (0.62 against 0.18 mm): the distortion matters here."""
    from contactmech.perception import Camera

    dist = [0.2, -0.5, 0.001, -0.001, 0.3]
    lens = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], distortion=dist)
    off = rigid(np.eye(3), [0.08, 0.06, 0.0])  # away from the optical axis, where it bends
    truth = off @ TRUTH
    depth = render_depth([(ell, truth)], lens)
    cloud = depth_to_points(depth, lens)
    res = estimate_pose(
        ell_model, cloud, init=truth @ START_ERROR, method="point_to_plane", camera=lens
    )
    assert res.success
    assert translation_error(res.pose, truth) < 1e-3
    assert math.degrees(rotation_error(res.pose, truth)) < 0.5
    flip = truth @ rigid(rotvec_to_matrix([math.pi, 0, 0]), [0, 0, 0])
    auto = estimate_pose(ell_model, cloud, init=flip, camera=lens)
    assert auto.success and translation_error(auto.pose, truth) < 5e-3
    assert math.degrees(rotation_error(auto.pose, truth)) < 2
    pinhole = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0])
    wrong = depth_to_points(depth, pinhole)
    naive = estimate_pose(
        ell_model, wrong, init=truth @ START_ERROR, method="point_to_plane", camera=pinhole
    )
    assert math.degrees(rotation_error(naive.pose, truth)) > 0.5  # 0.73 deg against 0.30
    pts = ell_model.points
    assert add_error(pts, naive.pose, truth) > 2 * add_error(pts, res.pose, truth)
