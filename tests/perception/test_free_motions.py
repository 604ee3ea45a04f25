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
from hypothesis import given, settings
from hypothesis import strategies as st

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
#: A box, and 400 points on the middle of its top face (z = 0.02) with that face's normal.
BOX = pose_model(trimesh.creation.box([0.1, 0.08, 0.04]), seed=0)
_TOP = np.random.default_rng(0).uniform([-0.04, -0.03], [0.04, 0.03], (400, 2))
TOP = np.column_stack([_TOP, np.full(400, 0.02)])


@settings(max_examples=20, deadline=None)
@given(
    q=st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1),
    t=st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3),
)
def test_one_face_leaves_its_plane_motions_free(q, t):
    """Points on one face, in any pose: the fit leaves exactly the motions that keep the face
    in its plane free (Gelfand et al. 2003, a plane's three): the turn about its normal and
    the slides along it, in the model frame whatever the pose (z: the face normal)."""
    pose = rigid(quaternion_to_matrix(np.asarray(q)), t)
    cloud = TOP @ pose[:3, :3].T + pose[:3, 3]
    normals = np.tile(pose[:3, 2], (len(TOP), 1))
    free, centre = free_directions(BOX, cloud, normals, invert(pose), 0.005)
    assert free.shape == (3, 6)
    assert np.allclose(centre, TOP.mean(axis=0), atol=1e-9)
    np.testing.assert_allclose(free[:, [0, 1, 5]], 0.0, atol=1e-9)  # no tilt, no lift


def _view(ell, seed: int, index: int):
    """The camera, truth, depth image and cloud of rotation ``index`` (from 0) of ``seed`` in
    the random-rotation test."""
    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], **VIEW)
    q = np.random.default_rng(seed).standard_normal((index + 1, 4))[index]
    truth = rigid(quaternion_to_matrix(q), [0, 0, 0])
    depth = render_depth([(ell, truth)], cam)
    return cam, truth, depth, depth_to_points(depth, cam)


@pytest.fixture(scope="module")
def face_on(ell):
    """Seed 7's first rotation of that test: the L-shape seen almost only through its end
    face (356 of 377 points), the rest a few points along edges."""
    return _view(ell, 7, 0)


def test_seed_7_is_no_wrong_success(ell_model, face_on):
    """``auto`` on that view: ``solved`` and within 2 deg / 5 mm (0.28 deg, 0.2 mm). It was
    called ``solved`` 2.3 deg and 1.6 mm off (the turn about the face's normal that the
    cloud's fit left free; benchmarks/RESULTS.md)."""
    cam, truth, _, cloud = face_on
    res = estimate_pose(ell_model, cloud, camera=cam)
    assert res.success, res.message
    assert math.degrees(rotation_error(res.pose, truth)) < 2
    assert translation_error(res.pose, truth) < 0.005


def test_seed_13_turned_over_is_no_wrong_success(ell, ell_model):
    """Seed 13's rotation 60: ``solved`` and within 2 deg / 5 mm. The global search's
    candidate near the truth had been refined to 1.7 deg off, where its free-space violation
    (0.067) let a turned-over pose 98 mm away (fitness 0.981, violation 0.044) outscore it
    by 0.004, and that one was called ``solved``; settled before the ranking, it wins."""
    cam, truth, _, cloud = _view(ell, 13, 60)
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
