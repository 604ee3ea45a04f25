"""What the cloud's fit leaves free, the image settles (:func:`~contactmech.perception.refine.
settle_free`), or the result says it does not: rendered views whose truth is known by
construction; the free motions are those of the point-to-plane normal equations (Gelfand et
al. 2003, "Geometrically stable sampling for the ICP algorithm")."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import trimesh

from contactmech.perception import (
    Camera,
    PerceptionStatus,
    depth_to_points,
    estimate_pose,
    render_depth,
    rotation_error,
    translation_error,
)
from contactmech.perception.cloud import estimate_normals
from contactmech.perception.icp import free_directions, icp, pose_model
from contactmech.perception.refine import _moved, invert, settle_free
from contactmech.spatial import quaternion_to_matrix

from .conftest import rigid

#: The 320 x 240 view of the random-rotation test in ``test_pose.py``.
VIEW = {"width": 320, "height": 240, "fx": 262.5}


@pytest.fixture(scope="module")
def face_on(ell):
    """Seed 7's first rotation of that test: the L-shape seen almost only through its end
    face (356 of 377 points), the rest a few points along edges."""
    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], **VIEW)
    truth = rigid(quaternion_to_matrix(np.random.default_rng(7).standard_normal(4)), [0, 0, 0])
    depth = render_depth([(ell, truth)], cam)
    return cam, truth, depth, depth_to_points(depth, cam)


def test_seed_7_is_no_wrong_success(ell_model, face_on):
    """``auto`` on that view: ``solved`` and within 2 deg / 5 mm (0.28 deg, 0.2 mm). It was
    called ``solved`` 2.3 deg and 1.6 mm off (the turn about the face's normal that the
    cloud's fit left free; benchmarks/RESULTS.md)."""
    cam, truth, _, cloud = face_on
    res = estimate_pose(ell_model, cloud, camera=cam)
    assert res.success, res.message
    assert math.degrees(rotation_error(res.pose, truth)) < 2
    assert translation_error(res.pose, truth) < 0.005


def test_turn_about_the_face_normal_is_free_and_the_image_settles_it(ell_model, face_on):
    """From the truth turned 2.3 deg about the seen face's normal through the cloud's centre
    (as the wrong success was), point-to-plane ICP does not move (its normal equations drop
    that turn and the two slides along the face: the robust weights keep the face alone);
    the settling probes at 2 deg find the better side and end within 2 deg, certified. At
    the truth itself the view leaves the turn free too, and the probes certify it there."""
    cam, truth, depth, cloud = face_on
    normals = estimate_normals(cloud, viewpoint=cam.center)
    tol = 0.02 * ell_model.extent
    T = invert(truth)
    free, centre = free_directions(ell_model, cloud, normals, T, 3 * tol)
    assert len(free) >= 2
    face = ell_model.normals[ell_model.tree.query(cloud @ T[:3, :3].T + T[:3, 3])[1]]
    axis = np.median(face, axis=0) / np.linalg.norm(np.median(face, axis=0))
    turn = [abs(x[:3] @ axis) / np.linalg.norm(x) for x in free]
    assert max(turn) > 0.99  # a pure turn about the face normal is among them
    start = _moved(T, np.concatenate([math.radians(2.3) * axis, np.zeros(3)]), centre)
    stuck = icp(ell_model, cloud, normals, start, tol, 3 * tol, coarse=False)
    assert math.degrees(rotation_error(invert(stuck.transform), truth)) > 2
    assert stuck.fitness == 1.0 and stuck.rmse < 0.2 * tol  # the cloud fits there too
    out, violation, _, unfixed = settle_free(ell_model, cloud, normals, stuck, cam, depth, tol)
    assert unfixed is None and violation < 0.02
    assert math.degrees(rotation_error(invert(out.transform), truth)) < 2
    exact = icp(ell_model, cloud, normals, T, tol, 3 * tol, coarse=False)
    assert settle_free(ell_model, cloud, normals, exact, cam, depth, tol)[3] is None


def test_a_slide_the_view_does_not_fix_is_no_success():
    """A 60 cm bar seen from 29 cm, its ends out of the image (the cloud spans 35 cm of it):
    every slide along it by up to 12 cm explains the image exactly, so ``auto`` returns
    ``inaccurate`` and the message names the slide (along the bar, world x)."""
    bar = trimesh.creation.box([0.6, 0.05, 0.03])
    cam = Camera.look_at([0.0, -0.15, 0.25], [0.0, 0.0, 0.0], width=80, height=60, fx=65.6)
    depth = render_depth(bar, cam)
    cloud = depth_to_points(depth, cam)
    assert np.ptp(cloud[:, 0]) < 0.4
    res = estimate_pose(pose_model(bar, seed=0), cloud, camera=cam)
    assert res.status is PerceptionStatus.INACCURATE and not res.success
    assert "does not fix the slide along the world direction" in res.message
    assert re.search(r"direction \[-?1\.0, -?0\.0, -?0\.0\]", res.message), res.message
