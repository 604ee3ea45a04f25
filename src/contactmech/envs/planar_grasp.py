"""``contactmech/PlanarGrasp-v0``: choose a parallel-jaw grasp on a polygon, one step per episode.

* Object: at each reset a random convex polygon (the convex hull of ``3..max_vertices`` points
  at random angles and radii in ``radius`` (m) about the origin), or one of ``objects``
  (polygon object files, :mod:`~contactmech.files.object_file`, or
  :class:`~contactmech.grasp.objects.PolygonObject` s), drawn uniformly, with at most
  ``max_vertices`` vertices.
* Observation ``(2 V,)``, ``V = max_vertices``: the vertices about the area centroid,
  counter-clockwise from the one of least angle, the last repeated to fill ``V`` rows
  (a repeated vertex adds no edge), flattened ``(x_0, y_0, x_1, ...)``.
* Action ``(a_x, a_y, a_φ) ∈ [-1, 1]³``: the jaws close along the line through
  ``centroid + r_max (a_x, a_y)`` with direction ``φ = a_φ π / 2`` (``r_max`` the largest
  radius); each finger stops at the first boundary point it meets from outside
  (:meth:`~contactmech.grasp.objects.PolygonObject.first_exit`), normals into the object.
* Reward: the robust L1 Ferrari-Canny quality of the grasp
  (:func:`~contactmech.grasp.robust.robust_quality`, Weisz & Allen 2012, Mahler et al. 2016:
  its mean over ``robust_samples`` perturbed copies; ``mu`` for both fingers); 0 when the line
  misses the object, meets a corner or is wider than ``max_width``.
* Termination after the one step. ``info["is_success"]``: robust force closure, the
  ``robust_quantile`` (5 %) lower quantile of the quality is positive: the grasp holds in at
  least 95 % of the perturbed copies. ``info`` also has ``points``, ``normals`` ``(2, 2)``,
  ``width``, ``force_closure`` (nominal), ``quality`` (the reward).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from scipy.spatial import ConvexHull, QhullError

from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.files.object_file import load_object
from contactmech.grasp.model import Grasp
from contactmech.grasp.objects import PolygonObject, polygon_object
from contactmech.grasp.robust import robust_quality
from contactmech.validation import finite_float, nonnegative_float, positive_float, positive_int

__all__ = ["PlanarGraspEnv", "jaw_contacts", "random_polygon"]


def random_polygon(
    rng: np.random.Generator, max_vertices: int, radius: tuple[float, float]
) -> PolygonObject:
    """A random convex polygon: the hull of ``3..max_vertices`` points at uniform angles and
    radii in ``radius`` about the origin (redrawn until the hull has three vertices).

    >>> p = random_polygon(np.random.default_rng(0), 8, (0.02, 0.05))
    >>> 3 <= len(p.vertices) <= 8, p.area > 0
    (True, True)
    """
    while True:
        n = int(rng.integers(3, max_vertices + 1))
        angle = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
        r = rng.uniform(radius[0], radius[1], n)
        pts = np.column_stack([r * np.cos(angle), r * np.sin(angle)])
        try:
            hull = ConvexHull(pts)
        except QhullError:  # qhull refuses degenerate (collinear) draws: draw again
            continue
        if len(hull.vertices) >= 3 and hull.volume > 1e-6 * radius[1] ** 2:
            return polygon_object(pts[hull.vertices], name="random")


def jaw_contacts(
    obj: PolygonObject, center: np.ndarray, angle: float
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Where parallel jaws closing along the line through ``center`` ``(2,)`` with direction
    ``angle`` touch ``obj``: points and inward normals ``(2, 2)`` and ``ok`` (False when the
    line misses the polygon or meets a corner). Each finger comes from ``2 size`` away.

    >>> from contactmech.grasp.objects import box_object
    >>> p, n, ok = jaw_contacts(box_object(0.1, 0.06), np.zeros(2), 0.0)
    >>> p.tolist(), n.tolist(), ok
    ([[-0.05, 0.0], [0.05, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], True)
    """
    d = np.array([math.cos(angle), math.sin(angle)])
    reach = 2.0 * obj.size + float(np.linalg.norm(center - obj.centroid))
    origins = np.array([center - reach * d, center + reach * d])
    points, normals, ok = obj.first_exit(origins, np.array([d, -d]))
    hit = bool(ok.all()) and float((points[1] - points[0]) @ d) > 0.0
    return points, normals, hit


class PlanarGraspEnv(gym.Env[np.ndarray, np.ndarray]):
    """The environment of the module docstring."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        objects: Sequence[str | Path | PolygonObject] | None = None,
        *,
        mu: float = 0.5,
        max_width: float = 0.08,
        max_vertices: int = 8,
        radius: tuple[float, float] = (0.015, 0.045),
        robust_samples: int = 20,
        render_mode: str | None = None,
    ) -> None:
        self.mu = nonnegative_float(mu, "mu")
        self.max_width = positive_float(max_width, "max_width")
        self.max_vertices = positive_int(max_vertices, "max_vertices", low=3)
        lo = positive_float(radius[0], "radius")
        hi = finite_float(radius[1], "radius", low=lo)
        self.radius = (lo, hi)
        self.robust_samples = positive_int(robust_samples, "robust_samples")
        self.objects = tuple(self._object(o) for o in objects) if objects else ()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError("render_mode", render_mode, "must be rgb_array or None")
        self.render_mode = render_mode
        # a random polygon's vertices lie within ``hi`` of the origin, so within ``2 hi`` of
        # its centroid; a file object's within its size
        bound = max([2.0 * hi, *(o.size for o in self.objects)])
        self.bound = bound
        self.observation_space = spaces.Box(
            -bound, bound, shape=(2 * self.max_vertices,), dtype=np.float64
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float64)
        self.object: PolygonObject = polygon_object([[0, 0], [1, 0], [0, 1]])
        self.last: dict[str, Any] | None = None
        self._canvas: Any = None

    def _object(self, item: str | Path | PolygonObject) -> PolygonObject:
        obj = item if isinstance(item, PolygonObject) else load_object(item)
        if not isinstance(obj, PolygonObject):
            raise InputError("objects", str(item), "must be polygons (a planar grasp)")
        if len(obj.vertices) > self.max_vertices:
            raise InputError("objects", str(item), f"has more than {self.max_vertices} vertices")
        return obj

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw the object (``options["object"]``: a :class:`PolygonObject` to use instead)."""
        super().reset(seed=seed)
        if options is not None and "object" in options:
            self.object = self._object(options["object"])
        elif self.objects:
            self.object = self.objects[int(self.np_random.integers(len(self.objects)))]
        else:
            self.object = random_polygon(self.np_random, self.max_vertices, self.radius)
        self.last = None
        self._canvas = None
        return self._observe(), {}

    def grasp_of(self, action: Any) -> tuple[np.ndarray, np.ndarray, bool]:
        """The jaw contacts of ``action`` ``(3,)`` (:func:`jaw_contacts`), clipped to bounds."""
        a = np.clip(np.asarray(action, dtype=float).reshape(3), -1.0, 1.0)
        center = self.object.centroid + self.object.size * a[:2]
        return jaw_contacts(self.object, center, float(a[2]) * math.pi / 2.0)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Score the grasp of ``action``; the episode ends."""
        points, normals, ok = self.grasp_of(action)
        width = float(np.linalg.norm(points[1] - points[0])) if ok else 0.0
        info: dict[str, Any] = {
            "points": points,
            "normals": normals,
            "width": width,
            "force_closure": False,
            "quality": 0.0,
            "is_success": False,
        }
        if ok and width <= self.max_width:
            contacts = tuple(Contact(p, n, mu=self.mu) for p, n in zip(points, normals))
            grasp = Grasp(contacts, center=self.object.centroid)
            seed = int(self.np_random.integers(2**31))
            rq = robust_quality(grasp, samples=self.robust_samples, seed=seed)
            info["force_closure"] = rq.nominal > 0.0
            info["quality"] = rq.mean
            info["is_success"] = rq.quantile > 0.0
        self.last = info
        return self._observe(), float(info["quality"]), True, False, info

    def _observe(self) -> np.ndarray:
        v = self.object.vertices - self.object.centroid
        start = int(np.argmin(np.arctan2(v[:, 1], v[:, 0])))
        v = np.roll(v, -start, axis=0)
        pad = np.repeat(v[-1:], self.max_vertices - len(v), axis=0)
        return np.vstack([v, pad]).ravel()

    def render(self) -> np.ndarray | None:
        """An ``rgb_array`` frame: the object and the last grasp's fingers."""
        if self.render_mode != "rgb_array":
            return None
        from contactmech.viz.grasp_env import grasp_frame

        frame, self._canvas = grasp_frame(self, self._canvas)
        return frame
