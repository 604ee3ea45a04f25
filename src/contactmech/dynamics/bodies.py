"""Planar rigid bodies and static geometry: shapes, mass properties, materials.

A body's pose ``(x, y, theta)`` is the world position of its **centroid** and its angle; its
twist ``(v_x, v_y, omega)`` is taken about the centroid. Polygon vertices are given in the
body frame and shifted so that the centroid is the origin (a box of size ``(w, h)`` is the
polygon ``(+-w/2, +-h/2)``). The mass matrix of a body is ``diag(m, m, I)`` with ``I`` about
the centroid, so the planar Newton-Euler equations carry no velocity-product terms.

Mass properties (uniform density, area ``A``):

* circle of radius ``r``: ``I = m r^2 / 2``;
* box ``w x h``: ``I = m (w^2 + h^2) / 12``;
* convex polygon, triangle fan from the origin over edges ``(p_i, p_{i+1})`` with
  ``c_i = p_i x p_{i+1}``: ``A = sum c_i / 2``, centroid ``sum c_i (p_i + p_{i+1}) / (6 A)``,
  polar second moment about the origin ``J_O = sum c_i (p_i.p_i + p_i.p_{i+1} +
  p_{i+1}.p_{i+1}) / 12``; then ``I = m (J_O / A - |centroid|^2)`` (parallel-axis theorem).

Material combination of two surfaces (documented choice, as in Box2D;
:func:`combine_friction` and :func:`combine_restitution` live in :mod:`.contact_law`, which
both steps call, and are re-exported here):

* friction: geometric mean ``mu = sqrt(mu_a mu_b)``, exact when ``mu_a == mu_b``, so a body
  with ``mu`` resting on static geometry with the same ``mu`` sees exactly ``mu``;
  a frictionless surface makes the pair frictionless;
* restitution: the maximum ``e = max(e_a, e_b)``, so a bouncy ball bounces on any floor.

>>> box = Shape.box(0.2, 0.1)
>>> body = Body("b", box, mass=2.0)
>>> round(body.inertia, 12)
0.008333333333
>>> combine_friction(0.5, 0.5), combine_restitution(0.2, 0.7)
(0.5, 0.7)
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.dynamics.contact_law import combine_friction, combine_restitution
from contactmech.dynamics.kinematic import path_pose, path_twist, validate_path
from contactmech.errors import InputError
from contactmech.spatial import cross2, perp, rot2
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import (
    MAX_MAGNITUDE,
    finite_float,
    nonnegative_float,
    positive_float,
    vector,
)

__all__ = [
    "SHAPES",
    "Body",
    "Shape",
    "ShapeKind",
    "ShapeType",
    "StaticGeometry",
    "combine_friction",
    "combine_restitution",
    "polygon_mass_properties",
]


class ShapeType(enum.Enum):
    """Kinds of geometry; :data:`SHAPES` says what each is and where it may be used."""

    CIRCLE = "circle"
    BOX = "box"
    POLYGON = "polygon"
    HALFPLANE = "halfplane"


@dataclass(frozen=True)
class ShapeKind:
    """One row of the shape table :data:`SHAPES`.

    ``geometry``: the type the shape is placed, collided and drawn as (a box is a polygon);
    the placers of :mod:`.collision`, the narrow phase (:data:`~.collision.NARROW_PHASE`,
    keyed by geometry pairs), the compiled kinds and the drawers are keyed by it.
    ``body``: it can be a body's shape; ``static``: it can be static geometry.
    """

    geometry: ShapeType
    body: bool
    static: bool


SHAPES: dict[ShapeType, ShapeKind] = {
    ShapeType.CIRCLE: ShapeKind(ShapeType.CIRCLE, body=True, static=False),
    ShapeType.BOX: ShapeKind(ShapeType.POLYGON, body=True, static=False),
    ShapeType.POLYGON: ShapeKind(ShapeType.POLYGON, body=True, static=True),
    ShapeType.HALFPLANE: ShapeKind(ShapeType.HALFPLANE, body=False, static=True),
}
"""The shape table. A shape type that is geometrically one we have (a regular polygon, say)
is one member above, one row here, its constructor and its reader in the scene file; a new
geometry adds its placer, its narrow-phase kernels and its outline, each keyed by it
(``tests/dynamics/test_shape_table.py`` checks that every place covers the table)."""


def polygon_mass_properties(vertices: np.ndarray) -> tuple[float, np.ndarray, float]:
    """Area, centroid ``(2,)`` and polar second moment per unit mass about the centroid.

    ``vertices``: ``(N, 2)`` counter-clockwise. Triangle-fan formulas of the module docstring.

    >>> area, c, k = polygon_mass_properties(np.array([[0, 0], [2, 0], [2, 1], [0, 1.0]]))
    >>> area, c.tolist(), round(k, 12)
    (2.0, [1.0, 0.5], 0.416666666667)
    """
    p = np.asarray(vertices, dtype=float)
    q = np.roll(p, -1, axis=0)
    c = cross2(p, q)
    area = float(c.sum()) / 2.0
    centroid = (c[:, None] * (p + q)).sum(axis=0) / (6.0 * area)
    j_origin = float((c * ((p * p).sum(1) + (p * q).sum(1) + (q * q).sum(1))).sum()) / 12.0
    k = j_origin / area - float(centroid @ centroid)
    return area, centroid, k


def _convex_ccw(vertices: Any, where: str) -> np.ndarray:
    """Validate a convex polygon; return it counter-clockwise without collinear vertices."""
    try:
        p = np.asarray(vertices, dtype=float)
    except (TypeError, ValueError):
        raise InputError("vertices", vertices, "must be a list of [x, y] points", where) from None
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3:
        raise InputError("vertices", vertices, "must be at least 3 points [x, y]", where)
    if not np.all(np.isfinite(p)):
        raise InputError("vertices", vertices, "must be finite", where)
    if float(np.abs(p).max()) > MAX_MAGNITUDE:
        raise InputError(
            "vertices", vertices, f"is beyond the accepted magnitude {MAX_MAGNITUDE:g}", where
        )
    scale = float(np.abs(p).max())
    area2 = float(cross2(p, np.roll(p, -1, axis=0)).sum())
    if abs(area2) <= DEFAULT_TOLERANCES.zero_length * scale**2:  # relative: any unit
        raise InputError("vertices", vertices, "polygon has zero area", where)
    if area2 < 0:
        p = p[::-1].copy()
    edges = np.roll(p, -1, axis=0) - p
    turn = cross2(np.roll(edges, 1, axis=0), edges)  # turn at each vertex
    eps = DEFAULT_TOLERANCES.zero_length * scale**2  # relative, as the zero-area test
    if np.any(turn < -eps):
        raise InputError("vertices", vertices, "polygon is not convex (or its edges cross)", where)
    keep = turn > eps
    p = p[keep]
    # A convex polygon winds once: the turning angles sum to 2 pi (a star would wind twice).
    e = np.roll(p, -1, axis=0) - p
    angles = np.arctan2(cross2(np.roll(e, 1, axis=0), e), (np.roll(e, 1, axis=0) * e).sum(1))
    if abs(float(angles.sum()) - 2.0 * math.pi) > 1e-6:
        raise InputError("vertices", vertices, "polygon is not convex (it winds twice)", where)
    return p


@dataclass(frozen=True, eq=False)
class Shape:
    """Body geometry in the body frame (centroid at the origin).

    Build with :meth:`circle`, :meth:`box` or :meth:`polygon`. For polygons, ``vertices``
    ``(N, 2)`` are counter-clockwise and ``normals`` ``(N, 2)`` are the outward unit normals of
    the edges ``(v_i, v_{i+1})``; ``area_moment`` is ``I / m`` about the centroid;
    ``radius`` is the circle radius or the polygon's bounding radius.
    ``offset`` is where the given vertices had their centroid (subtracted).
    """

    type: ShapeType
    radius: float
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    area_moment: float = 0.0
    offset: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @classmethod
    def circle(cls, radius: float, where: str = "") -> Shape:
        """A disk of ``radius > 0``; ``I/m = r^2 / 2``."""
        r = positive_float(radius, "radius", where)
        return cls(ShapeType.CIRCLE, r, area_moment=r * r / 2.0)

    @classmethod
    def box(cls, width: float, height: float, where: str = "") -> Shape:
        """A ``width x height`` rectangle; ``I/m = (w^2 + h^2) / 12``."""
        w = positive_float(width, "size", where)
        h = positive_float(height, "size", where)
        # polygon()'s zero-area test on these vertices (twice the area against max |vertex|
        # squared: relative, so a 2e-7 x 1e-7 m box is as good as a 0.2 x 0.1 m one)
        if 2.0 * w * h <= DEFAULT_TOLERANCES.zero_length * max(w / 2, h / 2) ** 2:
            raise InputError(
                "size", [width, height], "box has zero area relative to its size", where
            )
        v = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
        return cls._from_ccw(ShapeType.BOX, v)

    @classmethod
    def polygon(cls, vertices: Any, where: str = "") -> Shape:
        """A convex polygon (either winding; collinear vertices dropped; non-convex rejected)."""
        return cls._from_ccw(ShapeType.POLYGON, _convex_ccw(vertices, where))

    @classmethod
    def _from_ccw(cls, kind: ShapeType, ccw: np.ndarray) -> Shape:
        _, centroid, k = polygon_mass_properties(ccw)
        v = ccw - centroid
        edges = np.roll(v, -1, axis=0) - v
        normals = -perp(edges / np.linalg.norm(edges, axis=1, keepdims=True))
        radius = float(np.linalg.norm(v, axis=1).max())
        for arr in (v, normals, centroid):
            arr.setflags(write=False)
        return cls(kind, radius, v, normals, k, centroid)

    @property
    def is_polygon(self) -> bool:
        """True for shapes with vertices (boxes and polygons)."""
        return len(self.vertices) > 0


@dataclass(frozen=True, eq=False)
class Body:
    """A planar rigid body.

    ``position``/``velocity`` ``(2,)`` are the centroid's; ``force`` ``(2,)`` is a constant
    world-frame force applied at the body-frame point ``force_point`` ``(2,)`` (relative to the
    centroid, so it turns with the body), ``torque`` a constant torque. Validation happens
    here (the public boundary); every error names the body and the field.
    """

    name: str
    shape: Shape
    mass: float
    position: Any = (0.0, 0.0)
    angle: float = 0.0
    velocity: Any = (0.0, 0.0)
    angular_velocity: float = 0.0
    mu: float = 0.5
    restitution: float = 0.0
    force: Any = (0.0, 0.0)
    force_point: Any = (0.0, 0.0)
    torque: float = 0.0
    kinematic: bool = False
    path: Any = None
    inertia: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        where = f"body '{self.name}'"
        set_ = object.__setattr__
        set_(self, "mass", positive_float(self.mass, "mass", where))
        for key in ("position", "velocity", "force", "force_point"):
            set_(self, key, _vec2(getattr(self, key), key, where))
        for key in ("angle", "angular_velocity", "torque"):
            set_(self, key, finite_float(getattr(self, key), key, where))
        set_(self, "mu", nonnegative_float(self.mu, "mu", where))
        e = nonnegative_float(self.restitution, "restitution", where)
        if e > 1.0:
            raise InputError("restitution", self.restitution, "must be <= 1", where)
        set_(self, "restitution", e)
        inertia = self.mass * self.shape.area_moment
        if not 0.0 < inertia < math.inf:
            # a shape of 1e-80 m has an area moment of 1e-320: it underflows float64
            raise InputError(
                "shape",
                f"{self.shape.type.value} of size {self.shape.radius:.3g} m",
                f"gives a moment of inertia of {inertia:.3g} kg m^2 with mass {self.mass:.3g} "
                "(outside float64's range: scale the scene's lengths or masses)",
                where,
            )
        set_(self, "inertia", inertia)
        self._prescribe(where)

    def _prescribe(self, where: str) -> None:
        """Validate ``kinematic``/``path``; a path sets the initial pose and twist."""
        if not isinstance(self.kinematic, bool):
            raise InputError("kinematic", self.kinematic, "must be true or false", where)
        if self.path is None:
            return
        if not self.kinematic:
            raise InputError("path", "...", "needs kinematic: true", where)
        path = validate_path(self.path, where)
        set_ = object.__setattr__
        set_(self, "path", path)
        pose, twist = path_pose(path, 0.0), path_twist(path, 0.0)
        set_(self, "position", _vec2(pose[:2], "position", where))
        set_(self, "angle", float(pose[2]))
        set_(self, "velocity", _vec2(twist[:2], "velocity", where))
        set_(self, "angular_velocity", float(twist[2]))

    @property
    def pose(self) -> np.ndarray:
        """Initial pose ``(x, y, theta)``."""
        return np.array([self.position[0], self.position[1], self.angle])

    @property
    def twist(self) -> np.ndarray:
        """Initial twist ``(v_x, v_y, omega)``."""
        return np.array([self.velocity[0], self.velocity[1], self.angular_velocity])

    def world_vertices(self, pose: np.ndarray) -> np.ndarray:
        """Polygon vertices ``(N, 2)`` in the world at ``pose``."""
        return self.shape.vertices @ rot2(float(pose[2])).T + pose[:2]


@dataclass(frozen=True, eq=False)
class StaticGeometry:
    """Immovable geometry: a half-plane or a convex polygon (world coordinates).

    Half-plane: the solid side is ``(x - point) . normal <= 0``; ``normal`` (normalised
    here) points into free space. Polygon: ``shape`` holds the vertices relative to the
    centroid ``point``.
    """

    type: ShapeType
    point: np.ndarray
    normal: np.ndarray = field(default_factory=lambda: np.zeros(2))
    shape: Shape | None = None
    mu: float = 0.5
    restitution: float = 0.0

    @classmethod
    def halfplane(
        cls, point: Any, normal: Any, mu: float = 0.5, restitution: float = 0.0, where: str = ""
    ) -> StaticGeometry:
        """The half-plane below the line through ``point`` with outward ``normal``."""
        p = _vec2(point, "point", where)
        n = _vec2(normal, "normal", where)
        length = float(np.linalg.norm(n))
        if length <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("normal", normal, "must be nonzero", where)
        return cls(ShapeType.HALFPLANE, p, n / length, None, *_material(mu, restitution, where))

    @classmethod
    def polygon(
        cls, vertices: Any, mu: float = 0.5, restitution: float = 0.0, where: str = ""
    ) -> StaticGeometry:
        """A fixed convex polygon with world ``vertices`` ``(N, 2)``."""
        shape = Shape.polygon(vertices, where)
        return cls(
            ShapeType.POLYGON,
            shape.offset.copy(),
            np.zeros(2),
            shape,
            *_material(mu, restitution, where),
        )


def _material(mu: Any, restitution: Any, where: str) -> tuple[float, float]:
    e = nonnegative_float(restitution, "restitution", where)
    if e > 1.0:
        raise InputError("restitution", restitution, "must be <= 1", where)
    return nonnegative_float(mu, "mu", where), e


def _vec2(value: Any, key: str, where: str) -> np.ndarray:
    """A read-only finite ``(2,)`` vector (:func:`contactmech.validation.vector`)."""
    arr = vector(value, key, 2, where).copy()  # a copy: the caller's array stays writeable
    arr.setflags(write=False)
    return arr
