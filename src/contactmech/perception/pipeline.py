"""From a depth image to object poses and grasps: :func:`perceive`.

1. the depth image is rendered from the scene (:func:`~.render.render`, with the sensor
   noise; a camera that sees none of the objects is an error) or read from a recording;
2. back-projected to a cloud (:func:`~.cloud.depth_to_points`), the table removed as the
   dominant RANSAC plane (:func:`~.segment.segment_plane`) together with what lies below it;
   each cluster's normals are estimated facing the camera and the cluster downsampled to
   :data:`VOXEL` (:func:`~.cloud.voxel_downsample`) before its pose is estimated;
3. the rest split into Euclidean clusters (:func:`~.segment.cluster`);
4. each cluster is fitted with every model of the scene not smaller than it
   (:func:`~.pose.estimate_pose`, ``auto``, render-and-compare against the whole image) and
   the clusters are assigned to models greedily by score (fitness minus free-space
   violation), one cluster per model;
5. where the scene gives the truth, each estimate's translation and rotation errors and its
   ADD and ADD-S (:mod:`.metrics`) are reported;
6. with ``grasp="model"`` (or ``True``), grasps are planned on each estimated object with
   the grasp planner (:func:`~contactmech.grasp.synthesis.plan_grasps`, parallel jaw) and
   carried into the world by the estimated pose; with ``grasp="model-free"`` they are
   sampled straight from the object's cluster and its normals, downsampled to :data:`VOXEL`
   (:func:`~.cloud_grasps.cloud_grasps`), no model needed. Either way grasps whose fingers
   would go through the table plane are dropped (:func:`~.cloud_grasps.clear_of_plane`) and,
   where the truth is known, each is re-checked on the true object
   (:func:`true_force_closure`).

>>> from contactmech.perception.status import PerceptionStatus
>>> PerceptionStatus.SOLVED.success
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError
from scipy.spatial.distance import pdist

from contactmech.errors import InputError
from contactmech.files.perceive_file import PerceiveScene, SceneObject
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.synthesis import PAD_RADIUS, PAD_TORSION, plan_grasps, score_grasps
from contactmech.perception.cloud import depth_to_points, estimate_normals, voxel_downsample
from contactmech.perception.cloud_grasps import clear_of_plane, cloud_grasps
from contactmech.perception.icp import pose_model
from contactmech.perception.metrics import (
    add_error,
    adds_error,
    rotation_error,
    translation_error,
)
from contactmech.perception.noise import apply_noise
from contactmech.perception.pose import PoseResult, estimate_pose
from contactmech.perception.render import render
from contactmech.perception.segment import PlaneResult, cluster, segment_plane

__all__ = [
    "GRASP_MODES",
    "ObjectEstimate",
    "Perception",
    "WorldGrasp",
    "perceive",
    "true_force_closure",
]

#: ``grasp=`` modes of :func:`perceive` (``perceive --grasp MODE``).
GRASP_MODES = ("model", "model-free")

#: Voxel (m) of the clusters' downsampling before pose estimation.
VOXEL = 0.003
#: A cluster whose diameter exceeds this times a model's size (its box's diagonal) is not
#: that model.
SPAN_SLACK = 1.2
#: Finger friction of the planned grasps.
GRASP_MU = 0.5
#: Grasps sampled and kept per object, and the jaw's largest opening (m) without a model.
GRASP_SAMPLES = 400
GRASP_TOP = 3
GRASP_WIDTH = 0.1


@dataclass(frozen=True)
class WorldGrasp:
    """A parallel-jaw grasp in the world: ``points`` and inward ``normals`` ``(2, 3)``, its
    ``quality`` on the estimated object and, with the truth, whether it is in force closure
    on the true object (``None``: unknown)."""

    rank: int
    points: np.ndarray
    normals: np.ndarray
    width: float
    quality: float
    true_force_closure: bool | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "rank": self.rank,
            "points": self.points.tolist(),
            "normals": self.normals.tolist(),
            "width": self.width,
            "ferrari_canny": self.quality,
            "true_force_closure": self.true_force_closure,
        }


@dataclass(frozen=True, eq=False)
class ObjectEstimate:
    """One object found: the model's ``name``, its cluster's point indices, the pose estimate
    and, with the truth, its errors (m, rad; ``None`` unknown) and the world grasps."""

    name: str
    points: np.ndarray
    result: PoseResult
    errors: dict[str, float] | None
    grasps: tuple[WorldGrasp, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        out = {"name": self.name, "points": len(self.points)} | self.result.to_dict()
        out["message"] = self.result.message
        if self.errors is not None:
            out["errors"] = dict(self.errors)
        if self.grasps:
            out["grasps"] = [g.to_dict() for g in self.grasps]
        return out


@dataclass(frozen=True, eq=False)
class Perception:
    """The outcome of :func:`perceive`: the depth image, the cloud, the table plane, the
    clusters (index arrays into the cloud) and the objects found."""

    depth: np.ndarray
    cloud: np.ndarray
    table: PlaneResult | None
    clusters: tuple[np.ndarray, ...]
    objects: tuple[ObjectEstimate, ...]


def true_force_closure(
    points: np.ndarray, mesh: MeshSolid, truth: np.ndarray, mu: float = GRASP_MU
) -> bool:
    """Whether a parallel jaw closing along the world grasp ``points`` ``(2, 3)`` holds the
    true object (``mesh`` at ``truth``): the jaws close along the line through the two points
    from their midpoint until they meet the true surface (:meth:`MeshSolid.first_exit`), and
    the contacts found there are checked for force closure (soft contacts, as the planner's)."""
    inv = np.linalg.inv(truth)
    local = points @ inv[:3, :3].T + inv[:3, 3]
    axis = local[1] - local[0]
    length = float(np.linalg.norm(axis))
    if not length > 0:
        return False
    axis /= length
    mid = local.mean(axis=0)
    hits, normals, ok = mesh.first_exit(np.stack([mid, mid]), np.stack([-axis, axis]))
    if not ok.all():
        return False
    torsion = PAD_TORSION * mu * PAD_RADIUS
    scores = score_grasps(hits[None], normals[None], mu, mesh.centroid, torsion)
    return bool(scores["force_closure"][0])


def _diameter(points: np.ndarray) -> float:
    """The largest distance between two of ``points`` ``(N, 3)`` (over their convex hull's
    vertices; a rotated object's axis-aligned box would overstate it)."""
    try:
        hull = points[ConvexHull(points).vertices]
    except QhullError:  # flat or too few: every point is a candidate
        hull = points
    return float(pdist(hull).max()) if len(hull) > 1 else 0.0


def _errors(model: MeshSolid, estimate: np.ndarray, truth: np.ndarray) -> dict[str, float]:
    pts = model.vertices
    return {
        "translation": translation_error(estimate, truth),
        "rotation": rotation_error(estimate, truth),
        "add": add_error(pts, estimate, truth),
        "adds": adds_error(pose_model(model, samples=2000).points, estimate, truth),
    }


def _world_grasps(
    planned: Any, pose: np.ndarray, obj: SceneObject, table: tuple[np.ndarray, float] | None
) -> tuple[WorldGrasp, ...]:
    """The planned grasps carried into the world by ``pose``, those clear of the ``table``
    plane, the first :data:`GRASP_TOP` of them, each re-checked on the true object."""
    out: list[WorldGrasp] = []
    for g in planned:
        world = g.points @ pose[:3, :3].T + pose[:3, 3]
        if table is not None and not clear_of_plane(world[None], table[0], table[1])[0]:
            continue
        normals = g.normals @ pose[:3, :3].T
        closed = None if obj.pose is None else true_force_closure(world, obj.mesh, obj.pose)
        rank = len(out) + 1
        out.append(WorldGrasp(rank, world, normals, g.width, g.quality["ferrari_canny"], closed))
        if len(out) == GRASP_TOP:
            break
    return tuple(out)


def _grasps(
    mode: str,
    obj: SceneObject,
    pose: np.ndarray,
    points: np.ndarray,
    normals: np.ndarray,
    table: tuple[np.ndarray, float] | None,
    seed: int,
) -> tuple[WorldGrasp, ...]:
    """Grasps on one object: planned on its model at the estimated ``pose``, or sampled from
    its cluster ``points`` ``(N, 3)`` with outward ``normals`` (world frame; module docstring)."""
    if mode == "model-free":
        found = cloud_grasps(
            points, normals, GRASP_MU, GRASP_WIDTH, GRASP_SAMPLES, GRASP_TOP, seed, table
        )
        return _world_grasps(found, np.eye(4), obj, None)
    plan = plan_grasps(obj.mesh, mu=GRASP_MU, top=GRASP_SAMPLES, samples=GRASP_SAMPLES, seed=seed)
    return _world_grasps(plan.grasps, pose, obj, table)


def perceive(scene: PerceiveScene, grasp: bool | str = False) -> Perception:
    """Run the pipeline of the module docstring on ``scene``; ``grasp``: ``False`` (none),
    ``True`` or ``"model"`` (the planner on each estimate) or ``"model-free"`` (from the
    cloud)."""
    mode = "model" if grasp is True else grasp or None
    if mode is not None and mode not in GRASP_MODES:
        raise InputError("grasp", grasp, f"must be one of {', '.join(GRASP_MODES)}")
    cam = scene.camera
    if scene.depth is None:
        items: list[Any] = [] if scene.table is None else [scene.table]
        items += [(o.mesh, o.pose) for o in scene.objects]
        frame = render(items, cam)
        first = 0 if scene.table is None else 1
        if not np.any(frame.object_index >= first):
            raise InputError(
                "camera", cam.center.tolist(), "sees none of the objects", scene.source
            )
        depth = frame.depth if scene.noise is None else apply_noise(frame, scene.noise, scene.seed)
    else:
        depth = scene.depth
    cloud = depth_to_points(depth, cam)
    seg = scene.segmentation
    table: PlaneResult | None = None
    support: tuple[np.ndarray, float] | None = None  # the table plane, normal to the camera
    keep = np.ones(len(cloud), dtype=bool)
    if len(cloud) >= 3:
        table = segment_plane(cloud, seg["plane_distance"], seed=scene.seed)
        if table.success:
            side = np.sign(table.normal @ cam.center + table.offset)  # the camera's side
            height = side * table.distance(cloud)
            keep = height > seg["plane_distance"]
            support = (side * table.normal, float(side * table.offset))
    rest = np.flatnonzero(keep)
    groups = cluster(cloud[rest], seg["cluster_distance"], int(seg["min_points"]))
    clusters = tuple(rest[g] for g in groups)
    models = [pose_model(o.mesh, seed=scene.seed) for o in scene.objects]
    fits: list[tuple[float, int, int, PoseResult]] = []
    for c, idx in enumerate(clusters):
        pts = cloud[idx]
        normals = estimate_normals(pts, viewpoint=cam.center)
        pts, normals = voxel_downsample(pts, VOXEL, normals)
        span = _diameter(pts)
        for k, model in enumerate(models):
            if span > SPAN_SLACK * model.extent:
                continue  # the cluster is larger than the model: not this one
            res = estimate_pose(
                model, pts, seed=scene.seed, normals=normals, camera=cam, depth=depth
            )
            violation = 0.0 if math.isnan(res.violation) else res.violation
            fits.append((res.fitness - violation, c, k, res))
    fits.sort(key=lambda f: (-f[0], f[1], f[2]))
    used_c: set[int] = set()
    used_k: set[int] = set()
    found: list[ObjectEstimate] = []
    for _, c, k, res in fits:
        if c in used_c or k in used_k:
            continue
        used_c.add(c)
        used_k.add(k)
        obj = scene.objects[k]
        errors = None if obj.pose is None else _errors(obj.mesh, res.pose, obj.pose)
        grasps: tuple[WorldGrasp, ...] = ()
        if mode == "model-free":
            pts = cloud[clusters[c]]
            pts, normals = voxel_downsample(pts, VOXEL, estimate_normals(pts, viewpoint=cam.center))
            grasps = _grasps(mode, obj, res.pose, pts, normals, support, scene.seed)
        elif mode == "model" and res.success:
            grasps = _grasps(mode, obj, res.pose, cloud[:0], cloud[:0], support, scene.seed)
        found.append(ObjectEstimate(obj.name, clusters[c], res, errors, grasps))
    found.sort(key=lambda o: [x.name for x in scene.objects].index(o.name))
    return Perception(depth, cloud, table, clusters, tuple(found))
