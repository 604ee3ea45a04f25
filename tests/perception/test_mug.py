"""The mug with its handle: the turn about its axis settled by the handle when it is seen
(:mod:`contactmech.perception.axial`), and said to be unseen when it is hidden. Truth known by
construction (rendered views); criteria of the issue: 5 mm and 2 deg from random rotations,
5 mm and 3 deg in the table scene."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.files.perceive_file import load_scene
from contactmech.grasp.mesh import mug_mesh
from contactmech.perception import (
    Camera,
    PerceptionStatus,
    depth_to_points,
    estimate_pose,
    render_depth,
    rotation_error,
    translation_error,
)
from contactmech.perception.axial import _fine_turn, _turn, axial_search, symmetry_axis
from contactmech.perception.cloud import estimate_normals
from contactmech.perception.icp import icp, pose_model
from contactmech.perception.pipeline import perceive
from contactmech.perception.refine import invert
from contactmech.spatial import quaternion_to_matrix, rotvec_to_matrix

from .conftest import rigid

#: The view decides the pose when at least this fraction of the mug's pixels change (by
#: more than 2 mm) both when the handle is taken away and when the mug is turned upside down
#: about its middle with the handle kept in place (a half turn about x: seen side on, with
#: neither mouth nor base in view, the symmetric handle cannot tell up from down).
SEEN = 0.05
#: Half a turn about x through the mug's middle.
UPSIDE_DOWN = rigid(rotvec_to_matrix([math.pi, 0, 0]), [0.0, 0.0, 0.1])


@pytest.fixture(scope="module")
def mug():
    return mug_mesh(handle=True)


@pytest.fixture(scope="module")
def mug_model(mug):
    return pose_model(mug, seed=0)


def _handle_seen(mug, truth, cam) -> bool:
    d = render_depth([(mug, truth)], cam)
    least = SEEN * np.sum(d > 0)
    plain = render_depth([(mug_mesh(), truth)], cam)
    flipped = render_depth([(mug, truth @ UPSIDE_DOWN)], cam)
    return bool(
        np.sum(np.abs(d - plain) > 0.002) >= least and np.sum(np.abs(d - flipped) > 0.002) >= least
    )


def test_axis_of_the_mug_and_the_cup(mug_model):
    """The axis is z through the origin (the revolve's); with the handle a near symmetry
    (a quarter turn moves the handle off the surface), without it an exact one; an L-shape
    has none."""
    axis = symmetry_axis(mug_model)
    assert axis is not None and not axis.exact
    assert abs(axis.direction[2]) > 0.999 and np.abs(axis.point[:2]).max() < 2e-3
    cup = symmetry_axis(pose_model(mug_mesh(), seed=0))
    assert cup is not None and cup.exact


def test_auto_settles_the_turn_by_the_handle(mug, mug_model):
    """``auto`` from random rotations (a 160 x 120 view): every pose called a success is
    within 5 mm and 2 deg (no wrong True), and each with the handle seen (``SEEN``) is found.
    Statistics over 100 rotations (seed 5, this view, 2026-12-22): of the 68 where the view
    decides the pose (``SEEN``), all 68 within 5 mm / 2 deg and ``solved``; of the 32 where it
    does not, 14 ``solved`` (within 5 mm / 2 deg: a few handle points were in view) and 18
    ``inaccurate``, the message saying the turn is not seen; no wrong success among the 100.
    Seed 7: 62 of 62 decided, 17 of the 38 others ``solved`` and 21 ``inaccurate``, no wrong
    success. Seed 11: 53 of 55 decided ``solved``, 2 ``inaccurate`` (turned over, the turn
    called unseen), 14 of the 45 others ``solved`` and 31 ``inaccurate``, no wrong success
    (its rotation 10 was one before the plateau test of the axial search, below). Seed 13:
    59 of 59 decided, 23 of the 41 others ``solved`` and 18 ``inaccurate``, and one wrong
    success, rotation 19, handle hidden, 2.2 deg off about the axis (the truth scores 1.000,
    the pose 0.991: the search's best is not the score's best; open). Here rotations 1 (not
    decided by the view) and 15 (decided; the global search's starts missed it while they
    put the cloud on the centroid of every model sample facing the sensor, the cup's hidden
    inner wall included)."""
    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], width=160, height=120, fx=131.25)
    rng = np.random.default_rng(5)
    seen = 0
    for i in range(16):
        R = quaternion_to_matrix(rng.standard_normal(4))
        if i not in (1, 15):
            continue
        truth = rigid(R, -R @ [0.015, 0.0, 0.05])  # the mug's middle at the origin
        cloud = depth_to_points(render_depth([(mug, truth)], cam), cam)
        res = estimate_pose(mug_model, cloud, camera=cam)
        close = translation_error(res.pose, truth) < 0.005
        close &= math.degrees(rotation_error(res.pose, truth)) < 2
        assert close or not res.success, res.message
        if _handle_seen(mug, truth, cam):
            seen += 1
            assert close and res.success, res.message
    assert seen >= 1


def test_a_plateau_of_hidden_turns_is_not_a_success(mug, mug_model):
    """Seed 11, rotation 10 of the view above: the handle hidden (``SEEN``), the truth turned
    about the axis (no ICP, 3 deg steps) scores (fitness minus free-space violation) within
    0.012 of its own 1.000 from 18 deg one way to 39 deg the other, while the search's steps
    either side of its winner (23.5 deg off, 1.000) land four pixels of violation below it
    (0.988, beyond the margin). Not a success, or a right one (5 mm / 2 deg)."""
    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], width=160, height=120, fx=131.25)
    q = np.random.default_rng(11).standard_normal((11, 4))[10]
    R = quaternion_to_matrix(q)
    truth = rigid(R, -R @ [0.015, 0.0, 0.05])
    assert not _handle_seen(mug, truth, cam)
    cloud = depth_to_points(render_depth([(mug, truth)], cam), cam)
    res = estimate_pose(mug_model, cloud, camera=cam)
    close = translation_error(res.pose, truth) < 0.005
    close &= math.degrees(rotation_error(res.pose, truth)) < 2
    assert close or not res.success, res.message


@pytest.mark.parametrize("handle_at", [0.0, 90.0])
def test_the_fine_turn_finishes_what_icp_leaves(mug, mug_model, handle_at):
    """Upright, the handle in view (at ``handle_at`` deg about z from the camera's side),
    the pose turned 5 deg about the axis: ICP does not turn it back (the cup's points fit at
    any turn, the handle's few, millimetres off, weigh nothing under the robust loss); the
    fine turn brings it within 0.2 deg, and the whole axial search from there (its candidates
    recentred and moved by a few ICP steps first) within 0.5 deg with the turn called seen."""
    cam = Camera.look_at([0.5, 0.0, 0.3], [0.0, 0.0, 0.05], width=160, height=120, fx=131.25)
    truth = rigid(rotvec_to_matrix([0, 0, math.radians(handle_at)]), [0.0, 0.0, 0.0])
    assert _handle_seen(mug, truth, cam)
    depth = render_depth([(mug, truth)], cam)
    cloud = depth_to_points(depth, cam)
    normals = estimate_normals(cloud, viewpoint=cam.center)
    axis = symmetry_axis(mug_model)
    tol = 0.02 * mug_model.extent
    start = truth @ _turn(axis, math.radians(5), False)
    turned = _fine_turn(mug_model, axis, cloud, start, 3 * tol)
    assert math.degrees(rotation_error(turned, truth)) < 0.2
    out = icp(mug_model, cloud, normals, invert(start), tol, 3 * tol, coarse=False)
    assert math.degrees(rotation_error(invert(out.transform), truth)) > 4
    best, _, _, ambiguous = axial_search(mug_model, axis, cloud, normals, out, cam, depth, tol)
    assert math.degrees(rotation_error(invert(best.transform), truth)) < 0.5
    assert not ambiguous


def test_hidden_handle_is_not_a_success(mug, mug_model):
    """Upright, the handle turned away from the camera behind the cup: every turn that keeps
    it hidden explains the image, so the status is ``inaccurate`` (the message says why), and
    the pose is right up to that turn (the cup's axis and position)."""
    cam = Camera.look_at([0.5, 0.0, 0.3], [0.0, 0.0, 0.05], width=160, height=120, fx=131.25)
    truth = rigid(rotvec_to_matrix([0, 0, math.pi]), [0.0, 0.0, 0.0])
    assert not _handle_seen(mug, truth, cam)
    cloud = depth_to_points(render_depth([(mug, truth)], cam), cam)
    res = estimate_pose(mug_model, cloud, camera=cam)
    assert res.status is PerceptionStatus.INACCURATE and not res.success
    assert "axis" in res.message
    axis = res.pose[:3, :3] @ [0, 0, 1.0]
    assert math.degrees(math.acos(min(1.0, axis[2]))) < 2
    assert np.linalg.norm(res.pose[:2, 3]) < 0.005


def test_mug_in_the_table_scene(tmp_path):
    """The pipeline (table removed, clusters, ``auto``) on the shipped scene's camera with the
    mug upright on the table, the handle seen, 1.5 mm sensor noise at 1 m, 320 x 240: within
    5 mm and 3 deg."""
    (tmp_path / "scene.yaml").write_text(
        """
camera: {fx: 262.5, width: 320, height: 240, position: [0.55, 0.05, 0.5],
         look_at: [0.0, 0.0, 0.0], up: [0, 0, 1]}
table: {size: [0.8, 0.8], height: 0.0}
objects:
  - {name: mug, shape: mug, handle: true, position: [0.0, -0.05, 0.0],
     orientation: [0.8660254, 0, 0, -0.5]}
noise: {gaussian: 0.0015, quantum: 0.0005}
seed: 0
"""
    )
    out = perceive(load_scene(tmp_path / "scene.yaml"))
    (o,) = out.objects
    assert o.result.success, o.result.message
    assert o.errors is not None
    assert o.errors["translation"] < 0.005 and math.degrees(o.errors["rotation"]) < 3
