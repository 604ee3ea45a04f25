"""Perception against Open3D: ``python -m benchmarks.bench_perception [--quick]``.

Two workloads on the same clouds, side by side in one run:

- point-to-plane ICP on 10,000-point clouds: the shipped L-shape (extruded 3 cm) sampled
  twice (two independent 10k samples of its surface, so no point has an exact partner), the
  observed one moved by a known pose, both started 10 deg / 2 cm from it. Ours is
  :func:`contactmech.perception.estimate_pose` (``point_to_plane``) on a prepared model;
  Open3D's is ``registration_icp`` with ``TransformationEstimationPointToPlane`` on the
  same target points and normals (it builds its KD-tree per call, ours its KD-tree and
  nearest-sample grid once with the model: the model build is timed separately in the
  note). Both get the same inputs: the model's points and outward normals and the observed
  points (no observed normals, which Open3D's point-to-plane does not use and ours would
  only use to reject pairs across a thin wall). Time per registration (ms); they agree when
  both are within 1 mm and 0.5 deg of the truth.
- global registration over the same random poses of the rendered L-shape (a 320 x 240
  camera): ours ``estimate_pose(method="global")`` with render-and-compare; Open3D's FPFH
  features with RANSAC (``registration_ransac_based_on_feature_matching``, Rusu et al. 2009)
  then point-to-plane ICP, both on the cloud downsampled to 3 mm. The value is the share (%)
  within 5 mm and 2 deg of the truth (higher is better); "agree" says whether ours is at
  least Open3D's.

Open3D (``open3d-cpu``, the bench extra) is a peer only: nothing in src/ or tests imports it.
"""

from __future__ import annotations

import math
import time
from importlib import resources
from typing import Any

import numpy as np

from benchmarks.workload import Measurement, PeerMissing, Workload, standalone_main

__all__ = ["main", "workloads"]

POINTS = 10_000
VOXEL = 0.003


def _ell() -> Any:
    from contactmech.files.object_file import load_object
    from contactmech.perception import object_mesh

    path = resources.files("contactmech") / "examples" / "object_l_shape.yaml"
    return object_mesh(load_object(str(path)), thickness=0.03)


def _rigid(R: np.ndarray, t: Any) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _close(T: np.ndarray, truth: np.ndarray, metres: float, degrees: float) -> bool:
    from contactmech.perception import rotation_error, translation_error

    return bool(
        translation_error(T, truth) < metres and math.degrees(rotation_error(T, truth)) < degrees
    )


def _o3d() -> Any:
    try:
        import open3d
    except ImportError:
        raise PeerMissing("open3d") from None
    return open3d


def _icp_case() -> dict[str, Any]:
    from contactmech.perception.icp import pose_model
    from contactmech.spatial import rotvec_to_matrix

    mesh = _ell()
    start = time.perf_counter()
    model = pose_model(mesh, samples=POINTS, seed=0)
    build = time.perf_counter() - start
    rng = np.random.default_rng(1)
    seen, _ = mesh.sample_boundary(POINTS, rng)
    truth = _rigid(rotvec_to_matrix([0.3, -0.2, 0.5]), [0.1, 0.05, 0.02])
    observed = seen @ truth[:3, :3].T + truth[:3, 3]
    error = _rigid(
        rotvec_to_matrix(math.radians(10) * np.array([1, 1, 0]) / math.sqrt(2)), [0.02, 0, 0]
    )
    return {
        "model": model,
        "observed": observed,
        "truth": truth,
        "init": truth @ error,
        "build": build,
    }


def _best(run: Any, repeats: int) -> tuple[float, Any]:
    best, answer = math.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        answer = run()
        best = min(best, time.perf_counter() - start)
    return best, answer


def workloads(quick: bool) -> list[Workload]:
    """ICP time on 10k points and global registration success, against Open3D."""
    case = _icp_case()
    repeats = 2 if quick else 5
    poses = 20 if quick else 100

    def ours_icp() -> Measurement:
        from contactmech.perception import estimate_pose

        def run() -> np.ndarray:
            res = estimate_pose(
                case["model"], case["observed"], init=case["init"], method="point_to_plane"
            )
            return res.pose

        seconds, pose = _best(run, repeats)
        return Measurement(1000 * seconds, _close(pose, case["truth"], 1e-3, 0.5))

    def peer_icp() -> Measurement:
        o3d = _o3d()
        reg = o3d.pipelines.registration
        target = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(case["model"].points))
        target.normals = o3d.utility.Vector3dVector(case["model"].normals)
        source = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(case["observed"]))
        init = np.linalg.inv(case["init"])  # Open3D maps source (observed) onto the target

        def run() -> np.ndarray:
            out = reg.registration_icp(
                source, target, 0.5 * case["model"].extent * 0.2, init,
                reg.TransformationEstimationPointToPlane(),
                reg.ICPConvergenceCriteria(max_iteration=200),
            )  # fmt: skip
            return np.linalg.inv(out.transformation)

        seconds, pose = _best(run, repeats)
        return Measurement(1000 * seconds, _close(pose, case["truth"], 1e-3, 0.5))

    scenes = _scenes(poses)

    def ours_global() -> Measurement:
        from contactmech.perception import estimate_pose

        hits = 0
        for cam, pts, truth in scenes["views"]:
            res = estimate_pose(scenes["model"], pts, method="global", camera=cam)
            hits += _close(res.pose, truth, 5e-3, 2.0)
        return Measurement(100.0 * hits / poses, hits)

    def peer_global() -> Measurement:
        o3d = _o3d()
        reg = o3d.pipelines.registration
        model = scenes["model"]
        target = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(model.points))
        target.normals = o3d.utility.Vector3dVector(model.normals)
        target = target.voxel_down_sample(VOXEL)
        param = o3d.geometry.KDTreeSearchParamHybrid(radius=5 * VOXEL, max_nn=100)
        t_feat = reg.compute_fpfh_feature(target, param)
        hits = 0
        for _, pts, truth in scenes["views"]:
            source = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts)).voxel_down_sample(
                VOXEL
            )
            source.estimate_normals(
                o3d.geometry.KDTreeSearchParamHybrid(radius=3 * VOXEL, max_nn=30)
            )
            s_feat = reg.compute_fpfh_feature(source, param)
            coarse = reg.registration_ransac_based_on_feature_matching(
                source, target, s_feat, t_feat, True, 1.5 * VOXEL,
                reg.TransformationEstimationPointToPoint(False), 3,
                [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9),
                 reg.CorrespondenceCheckerBasedOnDistance(1.5 * VOXEL)],
                reg.RANSACConvergenceCriteria(100000, 0.999),
            )  # fmt: skip
            fine = reg.registration_icp(
                source, target, 1.5 * VOXEL, coarse.transformation,
                reg.TransformationEstimationPointToPlane(),
            )  # fmt: skip
            hits += _close(np.linalg.inv(fine.transformation), truth, 5e-3, 2.0)
        return Measurement(100.0 * hits / poses, hits)

    return [
        Workload(
            group="perception",
            name="point-to-plane ICP, 10k points",
            unit="ms/registration",
            ours=ours_icp,
            peer_name="Open3D registration_icp",
            peer=peer_icp,
            agree=lambda a, b: bool(a) and bool(b),
            target=0.5,
            note=f"L-shape, 10 deg / 2 cm start; model build (once) {1000 * case['build']:.0f} ms",
        ),
        Workload(
            group="perception",
            name=f"global registration, {poses} random poses",
            unit="% within 5 mm / 2 deg",
            ours=ours_global,
            peer_name="Open3D FPFH + RANSAC + ICP",
            peer=peer_global,
            higher_is_better=True,
            agree=lambda a, b: a is not None and b is not None and a >= b,
            target=1.0,
            note="rendered L-shape, 320 x 240 camera, 3 mm voxels for Open3D",
        ),
    ]


def _scenes(poses: int) -> dict[str, Any]:
    from contactmech.perception import Camera, depth_to_points, render_depth
    from contactmech.perception.icp import pose_model
    from contactmech.spatial import quaternion_to_matrix

    mesh = _ell()
    cam = Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0], width=320, height=240, fx=262.5)
    rng = np.random.default_rng(0)
    views = []
    for _ in range(poses):
        truth = _rigid(quaternion_to_matrix(rng.standard_normal(4)), [0.0, 0.0, 0.0])
        views.append((cam, depth_to_points(render_depth([(mesh, truth)], cam), cam), truth))
    return {"model": pose_model(mesh, seed=0), "views": views}


def main() -> None:
    standalone_main(__doc__, workloads, "20 poses, 2 repeats", value_digits=1, ratio_digits=2)


if __name__ == "__main__":
    main()
