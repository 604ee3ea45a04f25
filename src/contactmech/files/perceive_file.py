"""Perception scene files (YAML or JSON): what ``contactmech perceive`` looks at.

```yaml
camera:                        # a pinhole camera, OpenCV axes (x right, y down, z forward)
  fx: 525                      # focal lengths in pixels (fy defaults to fx)
  width: 640                   # image size (default 640 x 480)
  height: 480
  # cx, cy: principal point (default the image centre); distortion: [k1, k2, p1, p2, k3]
  position: [0.55, 0.0, 0.45]  # where it is, what it looks at and which way is up ...
  look_at: [0.0, 0.0, 0.0]
  up: [0, 0, 1]                # (default +z)
  # pose: [[...], ...]         # ... or its 4 x 4 camera-to-world transform instead
table:                         # optional: a slab whose top is the plane z = height
  size: [0.8, 0.8]             # (m, centred on the origin)
  height: 0.0                  # (default 0)
objects:                       # each a grasp object: an object file or the same keys inline
  - file: object_l_shape.yaml  # (relative to this file; or shape: ..., size: ..., ...)
    thickness: 0.03            # planar outlines are extruded this much (centred)
    position: [0.05, -0.08, 0.015]
    orientation: [1, 0, 0, 0]  # quaternion [w, x, y, z] (default identity)
noise:                         # optional sensor noise (contactmech.perception.noise)
  gaussian: 0.0015             # sigma(z) = k z^2; also quantum, grazing_angle, edge_jump,
                               # edge_dropout, dropout
seed: 0                        # the noise's and the estimators' seed
# depth: frame.png             # a recorded depth image instead of a rendering (16-bit PNG in
# depth_scale: 1000            # units per metre, or .npy in metres); the objects are then
#                              # the models to look for (position: the truth, if known)
# segmentation: {plane_distance: 0.004, cluster_distance: 0.01, min_points: 60}
```

Unknown keys anywhere, NaN or non-positive intrinsics, a camera whose image holds no object
(for a rendered scene), a pose that is not rigid and an object without a ``position`` in a
rendered scene are :class:`~contactmech.errors.InputError` s naming the field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.object_spec import parse_object
from contactmech.perception.camera import Camera
from contactmech.perception.depth_io import read_depth
from contactmech.perception.noise import DepthNoise
from contactmech.perception.shapes import object_mesh
from contactmech.schema import (
    check_keys,
    get_float,
    get_int,
    get_mapping,
    get_vector,
    read_document,
)
from contactmech.spatial import quaternion_to_matrix
from contactmech.validation import finite_array

__all__ = ["PerceiveScene", "SceneObject", "load_scene", "parse_scene"]

CAMERA_KEYS = ("fx", "fy", "cx", "cy", "width", "height", "distortion")
NOISE_KEYS = ("gaussian", "quantum", "grazing_angle", "edge_jump", "edge_dropout", "dropout")
SEGMENT_KEYS = ("plane_distance", "cluster_distance", "min_points")
#: Default segmentation settings (m, m, points).
SEGMENTATION = {"plane_distance": 0.004, "cluster_distance": 0.01, "min_points": 60}


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One object: its closed ``mesh`` in its frame and its ``pose`` (4 × 4, object to world;
    ``None`` when unknown, as for the models of a recorded image)."""

    name: str
    mesh: MeshSolid
    pose: np.ndarray | None


@dataclass(frozen=True, eq=False)
class PerceiveScene:
    """A validated scene file: the camera, the table (``None``: none), the objects, the sensor
    noise, the seed, a recorded ``depth`` image (``None``: render) and the segmentation."""

    source: str
    camera: Camera
    table: MeshSolid | None
    table_height: float
    objects: tuple[SceneObject, ...]
    noise: DepthNoise | None
    seed: int
    depth: np.ndarray | None
    segmentation: dict[str, float] = field(default_factory=lambda: dict(SEGMENTATION))


def _camera(data: Any, where: str) -> Camera:
    doc = check_keys(data, (*CAMERA_KEYS, "position", "look_at", "up", "pose"), where, ("fx",))
    fx = get_float(doc, "fx", where, strictly_positive=True)
    fy = get_float(doc, "fy", where, default=fx, strictly_positive=True)
    width = get_int(doc, "width", where, default=640, minimum=1, maximum=8192)
    height = get_int(doc, "height", where, default=480, minimum=1, maximum=8192)
    cx = get_float(doc, "cx", where, default=(width - 1) / 2)
    cy = get_float(doc, "cy", where, default=(height - 1) / 2)
    distortion = None
    if "distortion" in doc:
        distortion = get_vector(doc, "distortion", where, dims=(5,))
    if "pose" in doc:
        for key in ("position", "look_at", "up"):
            if key in doc:
                raise InputError(key, doc[key], "give a pose or position/look_at, not both", where)
        pose = finite_array(doc["pose"], "pose", where, shape=(4, 4))
        return Camera(fx, fy, cx, cy, width, height, pose=pose, distortion=distortion)
    for key in ("position", "look_at"):
        if key not in doc:
            raise InputError(key, None, "is required (or a 4 x 4 pose)", where)
    from contactmech.perception.camera import look_at_pose

    pose = look_at_pose(
        get_vector(doc, "position", where, dims=(3,)),
        get_vector(doc, "look_at", where, dims=(3,)),
        get_vector(doc, "up", where, dims=(3,), default=[0.0, 0.0, 1.0]),
    )
    return Camera(fx, fy, cx, cy, width, height, pose=pose, distortion=distortion)


def _table(data: Any, where: str) -> tuple[MeshSolid, float]:
    doc = check_keys(data, ("size", "height"), where, ("size",))
    size = get_vector(doc, "size", where, dims=(2,))
    if not np.all(size > 0):
        raise InputError("size", size.tolist(), "must be positive", where)
    top = get_float(doc, "height", where, default=0.0)
    from contactmech.grasp.solids import box_solid

    slab = object_mesh(box_solid([size[0], size[1], 0.02], name="table"))
    lifted = slab.vertices + np.array([0.0, 0.0, top - 0.01])
    return MeshSolid(lifted, slab.faces, True, "table"), top


def _object(data: Any, where: str, base: Path, rendered: bool) -> SceneObject:
    placement = ("position", "orientation", "thickness", "file")
    if not isinstance(data, dict):
        raise InputError("objects", data, "each object must be a mapping", where)
    doc = data
    shape_doc = {k: v for k, v in doc.items() if k not in placement}
    if "file" in doc:
        if shape_doc:
            key = next(iter(shape_doc))
            raise InputError(
                key, shape_doc[key], "give a file or the shape's keys, not both", where
            )
        path = base / str(doc["file"])
        shape_doc = read_document(path)
        obj = parse_object(shape_doc, str(path), path.parent)
    else:
        obj = parse_object(shape_doc, where, base)
    thickness = (
        get_float(doc, "thickness", where, strictly_positive=True) if "thickness" in doc else None
    )
    mesh = object_mesh(obj, thickness=thickness)
    pose = None
    if "position" in doc:
        pose = np.eye(4)
        pose[:3, 3] = get_vector(doc, "position", where, dims=(3,))
        q = get_vector(doc, "orientation", where, dims=(4,), default=[1.0, 0.0, 0.0, 0.0])
        if not np.linalg.norm(q) > 0:
            raise InputError("orientation", q.tolist(), "must be a non-zero quaternion", where)
        pose[:3, :3] = quaternion_to_matrix(q)
    elif "orientation" in doc:
        raise InputError("orientation", doc["orientation"], "needs a position", where)
    elif rendered:
        raise InputError("position", None, "is required to render the object", where)
    return SceneObject(str(getattr(obj, "name", "object")), mesh, pose)


def parse_scene(data: Any, source: str = "scene", base: Path | None = None) -> PerceiveScene:
    """The scene of a mapping (the document of a scene file, module docstring); paths are
    relative to ``base``."""
    keys = ("camera", "table", "objects", "noise", "seed", "depth", "depth_scale", "segmentation")
    doc = check_keys(data, keys, source, ("camera", "objects"))
    folder = Path(".") if base is None else base
    camera = _camera(get_mapping(doc, "camera", source), f"{source}: camera")
    depth = None
    if "depth" in doc:
        scale = (
            get_float(doc, "depth_scale", source, strictly_positive=True)
            if "depth_scale" in doc
            else None
        )
        depth = read_depth(folder / str(doc["depth"]), scale)
        if depth.shape != (camera.height, camera.width):
            raise InputError(
                "depth", list(depth.shape), f"must be {camera.height} x {camera.width}", source
            )
    elif "depth_scale" in doc:
        raise InputError("depth_scale", doc["depth_scale"], "is for a recorded depth image", source)
    table, top = (None, 0.0)
    if doc.get("table") is not None:
        table, top = _table(get_mapping(doc, "table", source), f"{source}: table")
    items = doc["objects"]
    if not isinstance(items, list) or not items:
        raise InputError("objects", items, "must be a non-empty list", source)
    objects = tuple(
        _object(item, f"{source}: objects[{i}]", folder, depth is None)
        for i, item in enumerate(items)
    )
    noise = None
    if doc.get("noise") is not None:
        nd = check_keys(get_mapping(doc, "noise", source), NOISE_KEYS, f"{source}: noise")
        noise = DepthNoise(**{k: get_float(nd, k, f"{source}: noise") for k in nd})
    seed = get_int(doc, "seed", source, default=0, minimum=0)
    seg = dict(SEGMENTATION)
    if "segmentation" in doc:
        sd = check_keys(
            get_mapping(doc, "segmentation", source), SEGMENT_KEYS, f"{source}: segmentation"
        )
        for key in ("plane_distance", "cluster_distance"):
            if key in sd:
                seg[key] = get_float(sd, key, f"{source}: segmentation", strictly_positive=True)
        if "min_points" in sd:
            seg["min_points"] = get_int(
                sd, "min_points", f"{source}: segmentation", default=60, minimum=1
            )
    return PerceiveScene(source, camera, table, top, objects, noise, seed, depth, seg)


def load_scene(path: str | Path) -> PerceiveScene:
    """Read and validate a scene file (module docstring)."""
    p = Path(path)
    return parse_scene(read_document(p), str(p), p.parent)
