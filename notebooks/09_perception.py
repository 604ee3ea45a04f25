# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 09. Perception: from a depth image to a grasp
#
# *Course outline, the perception block (cameras; detection, segmentation and localisation);
# Hartley & Zisserman, Multiple View Geometry, ch. 6 (the pinhole camera); Fischler & Bolles
# 1981 (RANSAC); Chen & Medioni 1992 and Low 2004 (point-to-plane ICP); Hinterstoisser et al.
# 2012 (ADD, ADD-S); ten Pas et al. 2017 (grasps from point clouds).*
#
# Every analysis so far started from an object whose pose was given. A robot starts from a
# depth image. In the course's order: a camera, the depth image it takes, the point cloud,
# the table plane, the objects' clusters, each object's pose by ICP, and a grasp.

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import trimesh

import contactmech
from contactmech.files.object_file import load_object
from contactmech.files.perceive_file import parse_scene
from contactmech.perception import (
    Camera,
    DepthNoise,
    cloud_grasps,
    cluster,
    depth_to_points,
    estimate_normals,
    estimate_pose,
    object_mesh,
    ransac_iterations,
    render_depth,
    rotation_error,
    segment_plane,
    translation_error,
    voxel_downsample,
)
from contactmech.perception.icp import pose_model
from contactmech.perception.pipeline import perceive, true_force_closure
from contactmech.spatial import rotvec_to_matrix
from contactmech.viz.perception import plot_perception

EXAMPLES = Path(contactmech.__file__).parent / "examples"
np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## The camera
#
# A pinhole camera (OpenCV axes: x right, y down, z forward) maps a point $(X, Y, Z)$ of its
# frame to the pixel $u = f_x X / Z + c_x$, $v = f_y Y / Z + c_y$; with its depth $Z$ the
# pixel maps back. `Camera.look_at` places it in the world.

# %%
cam = Camera.look_at([0.3, 0.0, 0.35], [0.0, 0.0, 0.0], width=240, height=180, fx=196.875)
p = np.array([[0.02, -0.03, 0.01]])
uv = cam.project(p)
z = cam.to_camera(p)[:, 2]
print("pixel", uv, "depth", z, "back", cam.unproject(uv, z))
assert np.allclose(cam.unproject(uv, z), p, atol=1e-12)

# %% [markdown]
# ## The depth image
#
# The renderer is a z-buffer: each pixel keeps the nearest surface along its ray, 0 where
# nothing is hit. A structured-light sensor's noise grows as $\sigma(z) = k z^2$.

# %%
ell = object_mesh(load_object(EXAMPLES / "object_l_shape.yaml"), thickness=0.03)
can = object_mesh(load_object(EXAMPLES / "object_cylinder.yaml"))


def rigid(yaw, position):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rotvec_to_matrix([0, 0, yaw]), position
    return T


ell_pose, can_pose = rigid(0.5, [0.0, -0.07, 0.015]), rigid(0.0, [-0.02, 0.07, 0.06])
slab = trimesh.creation.box([0.6, 0.6, 0.02])  # the table: its top is the plane z = 0
slab.apply_translation([0.0, 0.0, -0.01])
depth = render_depth(
    [slab, (ell, ell_pose), (can, can_pose)], cam, DepthNoise(gaussian=0.0015), seed=0
)
plt.imshow(np.where(depth > 0, depth, np.nan))
plt.colorbar(label="depth (m)")
plt.title("a rendered depth image")
plt.show()

# %% [markdown]
# ## The cloud, the table and the clusters
#
# Back-projecting every pixel with a return gives the cloud. The table is the dominant plane:
# RANSAC draws 3 points at a time, and to draw one all-inlier sample with probability $p$
# when a fraction $w$ of the points are inliers it needs $\lceil \ln(1-p) / \ln(1-w^3)
# \rceil$ draws (35 for $p = 0.99$, $w = 0.5$). What is left above the table splits into
# Euclidean clusters, one per object.

# %%
cloud = depth_to_points(depth, cam)
plane = segment_plane(cloud, 0.004, seed=0)
print("table normal", plane.normal, "offset", plane.offset, "inliers", len(plane.inliers))
assert abs(abs(plane.normal[2]) - 1) < 1e-3 and abs(plane.offset) < 2e-3
assert ransac_iterations(0.99, 0.5, 3) == 35
above = np.flatnonzero(np.sign(plane.normal[2]) * plane.distance(cloud) > 0.004)
groups = [above[g] for g in cluster(cloud[above], 0.01, 60)]
print("clusters of", [len(g) for g in groups], "points")
top = cloud[:, :2]
plt.scatter(*top[plane.inliers].T, s=1, c="lightgray", label="table")
for k, g in enumerate(groups):
    plt.scatter(*top[g].T, s=2, label=f"cluster {k}")
plt.axis("equal")
plt.legend()
plt.title("the cloud from above")
plt.show()

# %% [markdown]
# ## The pose by ICP
#
# Point-to-plane ICP matches each observed point to its nearest model sample and solves the
# linearised $\min \sum ((R q_i + t - m_i) \cdot n_i)^2$ for a small turn and shift, again
# and again. It is local: from a turned-over start it settles on a wrong pose (and says so:
# its fit is poor, or the model sits where the sensor saw through it). `auto` searches
# rotations globally and checks each candidate against the image.

# %%
# the L-shape's cluster: the one whose centre lies nearest its position
mine = min(groups, key=lambda g: np.linalg.norm(cloud[g, :2].mean(axis=0) - ell_pose[:2, 3]))
pts = cloud[mine]
normals = estimate_normals(pts, viewpoint=cam.center)
pts, normals = voxel_downsample(pts, 0.003, normals)
model = pose_model(ell, seed=0)
flip = ell_pose @ np.diag([-1.0, -1.0, 1.0, 1.0])  # turned half round about its axis
local = estimate_pose(model, pts, init=flip, method="point_to_plane", normals=normals,
                      camera=cam, depth=depth)  # fmt: skip
found = estimate_pose(model, pts, init=flip, normals=normals, camera=cam, depth=depth)
for name, res in (("ICP alone", local), ("auto", found)):
    print(f"{name}: {res.status.value}, {translation_error(res.pose, ell_pose) * 1000:.2f} mm, "
          f"{np.degrees(rotation_error(res.pose, ell_pose)):.2f} deg")  # fmt: skip
assert not local.success  # a wrong pose, and it says so
assert found.success and translation_error(found.pose, ell_pose) < 0.005

# %% [markdown]
# ## The whole pipeline, and a grasp
#
# `perceive` does all of the above for a scene file (here a mapping) and plans grasps on each
# estimate with the grasp planner, carried into the world; `--grasp model-free` samples
# antipodal pairs straight from the cloud instead. A grasp whose fingers would go through
# the table is dropped. The truth is known, so each grasp is re-checked on the true object.

# %%
scene = parse_scene(
    {
        "camera": {"fx": 196.875, "width": 240, "height": 180, "position": [0.3, 0.0, 0.35],
                   "look_at": [0.0, 0.0, 0.0]},
        "table": {"size": [0.6, 0.6]},
        "objects": [
            {"file": "object_l_shape.yaml", "thickness": 0.03, "position": [0.0, -0.07, 0.015],
             "orientation": [0.9689, 0, 0, 0.2474]},
            {"file": "object_cylinder.yaml", "position": [-0.02, 0.07, 0.06]},
        ],
        "noise": {"gaussian": 0.0015},
    },
    base=EXAMPLES,
)  # fmt: skip
out = perceive(scene, grasp=True)
for o in out.objects:
    g = o.grasps[0]
    print(o.name, o.result.status.value, f"{o.errors['translation'] * 1000:.2f} mm;",
          "best grasp holds the true object:", g.true_force_closure)  # fmt: skip
    assert g.true_force_closure
plot_perception(scene, out)
plt.show()

# %% [markdown]
# The can without its model: its cloud's silhouette offers antipodal pairs (the L-shape
# seen from above does not: no two opposite faces face the camera).

# %%
can_cloud = out.cloud[next(o for o in out.objects if o.name == "can").points]
can_n = estimate_normals(can_cloud, viewpoint=cam.center)
can_pts, can_n = voxel_downsample(can_cloud, 0.003, can_n)
free = cloud_grasps(can_pts, can_n, table=(np.array([0, 0, 1.0]), 0.0))
print(len(free), "grasps from the cloud; the best holds the true can:",
      true_force_closure(free[0].points, can, can_pose))  # fmt: skip

# %% [markdown]
# ## Exercises
#
# 1. With a third of the points on the table ($w = 1/3$), how many RANSAC draws give one
#    all-inlier sample with probability 0.99?
# 2. A camera 1 m above a plane, looking straight down: what depth does every pixel read?
# 3. Project the point $(0.1, 0, 1)$ of the camera frame with $f_x = 500$, $c_x = 320$ by
#    hand.

# %% tags=["solution", "hide-input"]
w = 1 / 3
draws = int(np.ceil(np.log(1 - 0.99) / np.log(1 - w**3)))
assert ransac_iterations(0.99, w, 3) == draws == 123  # ln(0.01) / ln(26/27) = 122.02
down = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=32, height=24, fx=60.0)
d = render_depth(slab, down)  # the table's top, z = 0
assert np.allclose(d[d > 0], 1.0, atol=1e-12) and (d > 0).all()
one = Camera(500.0, 500.0, 320.0, 240.0, 640, 480)
assert np.allclose(one.project([[0.1, 0.0, 1.0]]), [[500 * 0.1 / 1 + 320, 240]])
print("all exercise checks passed")
