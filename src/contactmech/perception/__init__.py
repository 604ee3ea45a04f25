"""Perception for manipulation: from a depth image to object poses and grasps.

Cameras (:mod:`.camera`), depth rendering (:mod:`.render`) and sensor noise (:mod:`.noise`),
point clouds (:mod:`.cloud`), depth files (:mod:`.depth_io`), RANSAC planes and Euclidean
clusters (:mod:`.segment`), meshes of the grasp objects (:mod:`.shapes`), ICP (:mod:`.icp`),
global registration (:mod:`.registration`), render-and-compare (:mod:`.visibility`,
:mod:`.refine`), pose estimation (:mod:`.pose`), pose errors (:mod:`.metrics`) and grasps
without a model (:mod:`.cloud_grasps`).
"""

from contactmech.perception.camera import Camera, look_at_pose
from contactmech.perception.cloud import (
    depth_pixels,
    depth_to_points,
    estimate_normals,
    voxel_downsample,
)
from contactmech.perception.cloud_grasps import clear_of_plane, cloud_grasps
from contactmech.perception.depth_io import read_depth, write_depth_png
from contactmech.perception.metrics import (
    add_error,
    adds_error,
    rotation_error,
    translation_error,
)
from contactmech.perception.noise import DepthNoise, apply_noise
from contactmech.perception.pose import PoseResult, estimate_pose
from contactmech.perception.render import Rendering, render, render_depth
from contactmech.perception.segment import PlaneResult, cluster, ransac_iterations, segment_plane
from contactmech.perception.shapes import object_mesh
from contactmech.perception.status import PerceptionMethod, PerceptionStatus
from contactmech.perception.visibility import free_space_violation, points_depth

__all__ = [
    "Camera",
    "DepthNoise",
    "PerceptionMethod",
    "PerceptionStatus",
    "PlaneResult",
    "PoseResult",
    "Rendering",
    "add_error",
    "adds_error",
    "apply_noise",
    "clear_of_plane",
    "cloud_grasps",
    "cluster",
    "depth_pixels",
    "depth_to_points",
    "estimate_normals",
    "estimate_pose",
    "free_space_violation",
    "look_at_pose",
    "object_mesh",
    "points_depth",
    "ransac_iterations",
    "read_depth",
    "render",
    "render_depth",
    "rotation_error",
    "segment_plane",
    "translation_error",
    "voxel_downsample",
    "write_depth_png",
]
