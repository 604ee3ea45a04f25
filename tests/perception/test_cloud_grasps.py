"""Grasps without a model (GPD, ten Pas et al. 2017; Dex-Net, Mahler et al. 2016): antipodal
pairs of a rendered cloud, re-checked on the true object; fingers kept off the table."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from contactmech.files.object_file import load_object
from contactmech.grasp.synthesis import PAD_RADIUS, antipodal_mask
from contactmech.perception import (
    Camera,
    DepthNoise,
    depth_to_points,
    estimate_normals,
    object_mesh,
    render_depth,
    voxel_downsample,
)
from contactmech.perception.cloud_grasps import FINGER_DEPTH, clear_of_plane, cloud_grasps
from contactmech.perception.pipeline import true_force_closure
from contactmech.spatial import rotvec_to_matrix

from .conftest import EXAMPLES, rigid

UP = np.array([0.0, 0.0, 1.0])
SEEDS = 400


def test_fingers_clear_the_table_by_the_pad_geometry():
    """A level grasp at height h clears the table iff h > pad radius; tilted by a, the outer
    finger behind the lower contact reaches FINGER_DEPTH sin(a) lower and the pad's rim
    r cos(a) below its centre (a disc of radius r whose axis makes angle a with the
    horizontal)."""
    r = PAD_RADIUS
    level = np.array([[[0.0, 0, 0], [0.05, 0, 0]]])
    for h, ok in ((r + 1e-4, True), (r - 1e-4, False)):
        assert clear_of_plane(level + np.array([0, 0, h]), UP, 0.0)[0] == ok
    a = math.radians(30)
    chord = 0.05 * np.array([math.cos(a), 0.0, math.sin(a)])
    low = FINGER_DEPTH * math.sin(a) + r * math.cos(a)  # the lowest point below contact 0
    tilted = np.stack([np.zeros(3), chord])[None]
    assert clear_of_plane(tilted + np.array([0, 0, low + 1e-4]), UP, 0.0)[0]
    assert not clear_of_plane(tilted + np.array([0, 0, low - 1e-4]), UP, 0.0)[0]
    # the plane's offset: n . x + offset = 0 is the table top at z = 0.1
    assert not clear_of_plane(level + np.array([0, 0, 0.1]), UP, -0.1)[0]


@pytest.fixture(scope="module")
def can():
    return object_mesh(load_object(EXAMPLES / "object_cylinder.yaml"))


def _view(mesh, pose, seed):
    """A 240 x 180 view with 1.5 mm (at 1 m) noise of ``mesh`` at ``pose`` on a table top at
    z = 0; the cloud above the table with normals facing the camera."""
    table = trimesh.creation.box([0.6, 0.6, 0.02])
    table.apply_translation([0, 0, -0.01])
    cam = Camera.look_at([0.3, 0.0, 0.35], [0.0, 0.0, 0.0], width=240, height=180, fx=196.875)
    depth = render_depth([table, (mesh, pose)], cam, DepthNoise(gaussian=0.0015), seed=seed)
    pts = depth_to_points(depth, cam)
    pts = pts[pts[:, 2] > 0.004]
    return voxel_downsample(pts, 0.003, estimate_normals(pts, viewpoint=cam.center))


def test_best_cloud_grasp_holds_the_true_can(can):
    """The can (6 cm across) at 8 random places and turns on the table: a grasp is found
    from the cloud alone in at least 7 and the best one found is in force closure on the
    true can in at least 7 (8 and 8 on this seeded set; on 20 other placements, seed 1: found
    in 20, the best held in 18, 90 %); every grasp returned is antipodal, within the opening
    and clear of the table."""
    rng = np.random.default_rng(0)
    found = held = 0
    for i in range(8):
        yaw = rng.uniform(0, 2 * math.pi)
        pose = rigid(rotvec_to_matrix([0, 0, yaw]), [*rng.uniform(-0.05, 0.05, 2), 0.06])
        pts, n = _view(can, pose, seed=i)
        grasps = cloud_grasps(pts, n, max_width=0.1, table=(UP, 0.0), seed=i, samples=SEEDS)
        if not grasps:
            continue
        found += 1
        held += true_force_closure(grasps[0].points, can, pose)
        both = np.stack([g.points for g in grasps]), np.stack([g.normals for g in grasps])
        assert antipodal_mask(*both, 0.5).all()
        assert all(g.width <= 0.1 for g in grasps) and clear_of_plane(both[0], UP, 0.0).all()
    assert found >= 7 and held >= 7


def test_a_box_seen_from_one_side_offers_no_pair():
    """A box on the table shows its top and two adjacent sides, no two opposite faces: no
    antipodal pair exists in the cloud, and none is claimed."""
    box = trimesh.creation.box([0.06, 0.1, 0.04])
    pts, n = _view(box, rigid(rotvec_to_matrix([0, 0, 0.5]), [0.0, 0.0, 0.02]), seed=0)
    assert cloud_grasps(pts, n, max_width=0.1, table=(UP, 0.0)) == ()
