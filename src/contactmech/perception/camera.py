"""Pinhole cameras (OpenCV convention) with optional Brown–Conrady lens distortion.

The camera frame has x right, y down and z forward (OpenCV, Hartley & Zisserman 2004 §6.1);
``pose`` is the 4 × 4 camera-to-world transform ``T_world_camera``; pixel ``(u, v)`` has
``u`` along the image's columns and ``v`` along its rows, pixel centres at integers. A world
point ``X`` maps to the camera point ``x_c = R^T (X - t)`` and to the pixel

    u = fx x'' + cx,   v = fy y'' + cy,   (x', y') = (x_c / z_c, y_c / z_c)

where ``(x'', y'')`` is ``(x', y')`` after distortion (Brown 1966; OpenCV's ``projectPoints``)
with ``r^2 = x'^2 + y'^2``:

    x'' = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x' y' + p2 (r^2 + 2 x'^2)
    y'' = y' (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y'^2) + 2 p2 x' y'

:meth:`Camera.unproject` inverts it by Newton's method on the 2 × 2 system.

>>> cam = Camera(500.0, 500.0, 320.0, 240.0, 640, 480)
>>> cam.project([[0.1, -0.05, 1.0]]).tolist()
[[370.0, 215.0]]
>>> cam.unproject([[370.0, 215.0]], [1.0]).round(12).tolist()
[[0.1, -0.05, 1.0]]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import finite_array, finite_float, positive_float, positive_int

__all__ = ["Camera", "look_at_pose"]

#: Newton steps of :meth:`Camera.unproject` with distortion (quadratic convergence: 2 or 3
#: steps reach machine precision for the distortions of real lenses).
UNDISTORT_STEPS = 20


def look_at_pose(eye: Any, target: Any, up: Any = (0.0, 0.0, 1.0)) -> np.ndarray:
    """The camera-to-world pose of a camera at ``eye`` looking at ``target``, ``(4, 4)``.

    Columns of ``R`` are the camera axes in the world: ``z = (target - eye) / |.|``, ``y`` the
    component of ``-up`` orthogonal to ``z`` (down in the image), ``x = y × z`` (right).

    >>> look_at_pose([0, 0, 1], [0, 0, 0], up=[0, 1, 0])[:3, :3].astype(int).tolist()
    [[1, 0, 0], [0, -1, 0], [0, 0, -1]]
    """
    e = finite_array(eye, "position", shape=(3,))
    z = finite_array(target, "look_at", shape=(3,)) - e
    u = finite_array(up, "up", shape=(3,))
    if not np.linalg.norm(z) > 0:
        raise InputError("look_at", np.asarray(target).tolist(), "must differ from the position")
    z = z / np.linalg.norm(z)
    y = -(u - (u @ z) * z)
    if not float(np.linalg.norm(y)) > 1e-9 * max(float(np.linalg.norm(u)), 1e-300):
        raise InputError("up", u.tolist(), "must not be parallel to the viewing direction")
    y = y / np.linalg.norm(y)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([np.cross(y, z), y, z])
    pose[:3, 3] = e
    return pose


def _rigid(pose: Any) -> np.ndarray:
    T = finite_array(pose, "pose", shape=(4, 4))
    R = T[:3, :3]
    if not np.allclose(T[3], [0, 0, 0, 1]) or not np.allclose(R.T @ R, np.eye(3), atol=1e-9):
        raise InputError("pose", T.tolist(), "must be a rigid 4 x 4 transform")
    if not np.linalg.det(R) > 0:
        raise InputError("pose", T.tolist(), "must be a rotation (det R = +1), not a reflection")
    return T


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: intrinsics in pixels, image size, pose, distortion ``(5,)``.

    ``distortion`` is ``(k1, k2, p1, p2, k3)`` in OpenCV's order (zeros: none).
    """

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int
    pose: Any = None
    distortion: Any = None
    rotation: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("fx", "fy"):
            object.__setattr__(self, name, positive_float(getattr(self, name), name))
        for name in ("cx", "cy"):
            object.__setattr__(self, name, finite_float(getattr(self, name), name))
        for name in ("width", "height"):
            object.__setattr__(self, name, positive_int(getattr(self, name), name))
        pose = np.eye(4) if self.pose is None else _rigid(self.pose)
        dist = np.zeros(5) if self.distortion is None else self.distortion
        dist = finite_array(dist, "distortion", shape=(5,))
        pose.setflags(write=False)
        dist.setflags(write=False)
        object.__setattr__(self, "pose", pose)
        object.__setattr__(self, "distortion", dist)
        object.__setattr__(self, "rotation", pose[:3, :3])

    @classmethod
    def look_at(
        cls,
        eye: Any,
        target: Any,
        up: Any = (0.0, 0.0, 1.0),
        *,
        fx: float = 525.0,
        fy: float | None = None,
        width: int = 640,
        height: int = 480,
        cx: float | None = None,
        cy: float | None = None,
        distortion: Any = None,
    ) -> Camera:
        """A camera at ``eye`` looking at ``target`` (:func:`look_at_pose`); by default a
        Kinect-like 640 × 480 sensor with ``fx = fy = 525`` and the principal point at the
        image centre ``((width - 1) / 2, (height - 1) / 2)``.

        >>> Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0]).project([[0, 0, 0]]).tolist()
        [[319.5, 239.5]]
        """
        w, h = positive_int(width, "width"), positive_int(height, "height")
        return cls(
            fx,
            fx if fy is None else fy,
            (w - 1) / 2 if cx is None else cx,
            (h - 1) / 2 if cy is None else cy,
            w,
            h,
            pose=look_at_pose(eye, target, up),
            distortion=distortion,
        )

    @property
    def intrinsics(self) -> np.ndarray:
        """The 3 × 3 matrix ``K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]``."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def center(self) -> np.ndarray:
        """The optical centre in the world, ``(3,)``."""
        return np.array(self.pose[:3, 3])

    def to_camera(self, points: Any) -> np.ndarray:
        """World points ``(N, 3)`` in the camera frame: ``x_c = R^T (X - t)``."""
        p = finite_array(points, "points", shape=(None, 3))
        return np.asarray((p - self.pose[:3, 3]) @ self.rotation)

    def distort(self, xy: np.ndarray) -> np.ndarray:
        """Normalised image coordinates ``(N, 2)`` through the lens model (module docstring)."""
        k1, k2, p1, p2, k3 = self.distortion
        x, y = xy[:, 0], xy[:, 1]
        r2 = x * x + y * y
        radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        return np.stack(
            [
                x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y,
            ],
            axis=1,
        )

    def undistort(self, xy: np.ndarray) -> np.ndarray:
        """The inverse of :meth:`distort` ``(N, 2)``: Newton's method from ``xy`` itself."""
        if not np.any(self.distortion):
            return np.array(xy, dtype=float)
        k1, k2, p1, p2, k3 = self.distortion
        target = np.asarray(xy, dtype=float)
        q = target.copy()
        for _ in range(UNDISTORT_STEPS):
            x, y = q[:, 0], q[:, 1]
            r2 = x * x + y * y
            radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
            dradial = 2 * (k1 + r2 * (2 * k2 + 3 * k3 * r2))  # d radial / d r2, times 2
            jxx = radial + x * x * dradial + 2 * p1 * y + 6 * p2 * x
            jxy = x * y * dradial + 2 * p1 * x + 2 * p2 * y
            jyx = x * y * dradial + 2 * p1 * x + 2 * p2 * y
            jyy = radial + y * y * dradial + 6 * p1 * y + 2 * p2 * x
            r = self.distort(q) - target
            det = jxx * jyy - jxy * jyx
            det = np.where(det != 0, det, 1.0)
            step = np.stack([(jyy * r[:, 0] - jxy * r[:, 1]), (jxx * r[:, 1] - jyx * r[:, 0])], 1)
            q = q - step / det[:, None]
            if np.all(np.abs(r) <= 1e-15 * (1 + np.abs(target))):
                break
        return q

    def project(self, points: Any) -> np.ndarray:
        """World points ``(N, 3)`` to pixels ``(N, 2)`` (module docstring). Points at or behind
        the camera (``z_c <= 0``) have no image: their pixels are NaN."""
        pc = self.to_camera(points)
        z = pc[:, 2]
        front = z > 0
        xy = pc[:, :2] / np.where(front, z, 1.0)[:, None]
        xy = self.distort(xy)
        uv = np.stack([self.fx * xy[:, 0] + self.cx, self.fy * xy[:, 1] + self.cy], axis=1)
        return np.where(front[:, None], uv, np.nan)

    def unproject(self, uv: Any, depth: Any) -> np.ndarray:
        """Pixels ``(N, 2)`` with depths ``(N,)`` (metres along z) to world points ``(N, 3)``."""
        pix = finite_array(uv, "uv", shape=(None, 2))
        z = finite_array(depth, "depth", shape=(pix.shape[0],))
        xy = np.stack([(pix[:, 0] - self.cx) / self.fx, (pix[:, 1] - self.cy) / self.fy], axis=1)
        xy = self.undistort(xy)
        pc = np.column_stack([xy * z[:, None], z])
        return np.asarray(pc @ self.rotation.T + self.pose[:3, 3])

    def rays(self) -> np.ndarray:
        """Camera-frame ray directions ``(height, width, 3)`` with ``z = 1`` of every pixel
        centre (undistorted): a depth image times them gives the camera-frame points."""
        v, u = np.mgrid[0 : self.height, 0 : self.width].astype(float)
        xy = np.stack([(u.ravel() - self.cx) / self.fx, (v.ravel() - self.cy) / self.fy], axis=1)
        xy = self.undistort(xy)
        ones = np.ones((xy.shape[0], 1))
        return np.concatenate([xy, ones], axis=1).reshape(self.height, self.width, 3)

    def to_dict(self) -> dict[str, Any]:
        return {
            "fx": self.fx,
            "fy": self.fy,
            "cx": self.cx,
            "cy": self.cy,
            "width": self.width,
            "height": self.height,
            "pose": self.pose.tolist(),
            "distortion": self.distortion.tolist(),
        }
