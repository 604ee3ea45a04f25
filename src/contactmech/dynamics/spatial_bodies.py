"""Rigid bodies and static geometry in space: shapes, mass properties, materials.

A body's pose ``(x, y, z, qw, qx, qy, qz)`` is the world position of its centre of mass and
its orientation (unit quaternion, scalar first); its twist ``(v, omega)`` holds the velocity
of the centre of mass and the angular velocity, both in the world frame (design notes). Each
shape is centred on its centre of mass with its principal axes along the body axes, so the
body-frame inertia is diagonal. Mass properties of uniform solids of mass ``m``:

* sphere of radius ``r``: ``I = 2 m r^2 / 5``;
* box of full sizes ``(a, b, c)``: ``I = m diag(b^2 + c^2, a^2 + c^2, a^2 + b^2) / 12``;
* cylinder of radius ``r`` and length ``L`` along ``z``: ``I_xx = I_yy = m (3 r^2 + L^2) / 12``,
  ``I_zz = m r^2 / 2``;
* capsule (a cylinder of radius ``r`` and length ``L`` along ``z`` capped by two hemispheres),
  the masses split by volume, ``m_c`` the cylinder's and ``m_s`` the two hemispheres':
  ``I_zz = m_c r^2 / 2 + 2 m_s r^2 / 5``, ``I_xx = I_yy = m_c (3 r^2 + L^2) / 12 + m_s (2 r^2
  / 5 + L^2 / 4 + 3 L r / 8)`` (each hemisphere's centre of mass lies ``3 r / 8`` from its
  flat face; parallel-axis theorem).

A compound (:meth:`SpatialShape.compound`) is a rigid union of convex parts, its mass
properties summed by the parallel-axis theorem; a mesh's or a compound's inertia tensor need
not be diagonal.

Materials combine as in the plane (:mod:`.contact_law`: geometric-mean friction, maximum
restitution).

>>> body = SpatialBody("b", SpatialShape.box([0.1, 0.2, 0.3]), mass=12.0)
>>> np.diag(body.inertia).round(12).tolist()
[0.13, 0.1, 0.05]
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.dynamics.spatial_kinematic import spatial_path_pose, validate_spatial_path
from contactmech.errors import InputError
from contactmech.spatial import quaternion_to_matrix
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import nonnegative_float, positive_float, vector

__all__ = ["Part", "SpatialBody", "SpatialShape", "SpatialShapeType", "SpatialStatic"]


class SpatialShapeType(enum.Enum):
    """Kinds of geometry in space. ``PLANE`` is static only."""

    SPHERE = "sphere"
    BOX = "box"
    CAPSULE = "capsule"
    CYLINDER = "cylinder"
    MESH = "mesh"
    COMPOUND = "compound"
    PLANE = "plane"


@dataclass(frozen=True, eq=False)
class SpatialShape:
    """Body geometry about its centre of mass: ``type``, ``radius`` (sphere, capsule and
    cylinder), ``size (3,)`` full box sizes, ``length`` (capsule and cylinder, along the body
    ``z`` axis), ``inertia_per_mass (3,)`` the principal moments over the mass (for a mesh
    the diagonal of ``inertia_tensor``), ``bounding_radius`` the radius of the smallest
    sphere about the centre holding it; a mesh's ``vertices (V, 3)`` about its centre of
    mass, its hull's ``edges (E, 2)`` (those of its polygonal faces: no triangulation
    diagonals), ``inertia_tensor (3, 3)`` over the mass and ``offset (3,)`` where its
    centre of mass lay in the given coordinates, and its hull's polygonal faces: outward
    unit ``face_normals (F, 3)`` and ``faces (F, M)``, each row the face's vertex indices
    counter-clockwise about its normal, padded with ``-1``;
    ``volume`` (m³); a compound's convex ``parts`` (:meth:`compound`)."""

    type: SpatialShapeType
    radius: float = 0.0
    size: np.ndarray = field(default_factory=lambda: np.zeros(3))
    length: float = 0.0
    inertia_per_mass: np.ndarray = field(default_factory=lambda: np.zeros(3))
    bounding_radius: float = 0.0
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    edges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=int))
    inertia_tensor: np.ndarray | None = None
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    face_normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=int))
    volume: float = 0.0
    parts: tuple[Part, ...] = ()

    @classmethod
    def mesh(
        cls, vertices: Any, faces: Any = None, hull: bool = False, where: str = ""
    ) -> SpatialShape:
        """A convex solid: the convex hull of ``vertices (V, 3)`` (a point set is taken as
        its hull), or a mesh with ``faces (F, 3)`` that must be convex unless ``hull`` says to
        use its convex hull (documented choice for non-convex meshes: no decomposition).
        Mass properties of the uniform solid (trimesh's polyhedral integrals)."""
        import trimesh

        v = np.asarray(vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 3 or len(v) < 4 or not np.isfinite(v).all():
            raise InputError("vertices", "...", "must be at least 4 finite points [x, y, z]", where)
        if faces is not None:
            solid = trimesh.Trimesh(v, np.asarray(faces, dtype=int), process=True)
            if not hull and not solid.is_convex:
                raise InputError(
                    "type",
                    "mesh",
                    "the mesh is not convex: 3-D contacts need convex shapes (add hull: true "
                    "to simulate its convex hull; no convex decomposition is made)",
                    where,
                )
            v = np.asarray(solid.vertices, dtype=float)
        try:
            solid = trimesh.convex.convex_hull(v)
        except Exception as exc:  # Qhull: flat or degenerate point sets
            raise InputError("vertices", "...", f"have no 3-D convex hull ({exc})", where) from None
        if not solid.volume > 1e-12 * float(np.ptp(v, axis=0).max()) ** 3:
            raise InputError("vertices", "...", "span no volume (a flat or degenerate hull)", where)
        com = np.asarray(solid.center_mass, dtype=float)
        tensor = np.asarray(solid.moment_inertia, dtype=float) / float(solid.mass)
        local = np.asarray(solid.vertices, dtype=float) - com
        normals, faces = _hull_faces(solid, local)
        for arr in (local, tensor, com, normals, faces):
            arr.setflags(write=False)
        return cls(
            SpatialShapeType.MESH,
            inertia_per_mass=np.diag(tensor).copy(),
            bounding_radius=float(np.linalg.norm(local, axis=1).max()),
            vertices=local,
            edges=_face_edges(faces),
            inertia_tensor=tensor,
            offset=com,
            face_normals=normals,
            faces=faces,
            volume=float(solid.volume),
        )

    @classmethod
    def sphere(cls, radius: Any, where: str = "") -> SpatialShape:
        """A ball of ``radius > 0``."""
        r = positive_float(radius, "radius", where)
        k = 0.4 * r * r
        return cls(
            SpatialShapeType.SPHERE,
            r,
            inertia_per_mass=np.full(3, k),
            bounding_radius=r,
            volume=4.0 / 3.0 * math.pi * r**3,
        )

    @classmethod
    def box(cls, size: Any, where: str = "") -> SpatialShape:
        """A box of full sizes ``(a, b, c) > 0`` along the body axes."""
        s = vector(size, "size", 3, where).copy()
        if not (s > 0).all():
            raise InputError("size", size, "every side must be > 0", where)
        if s.min() <= DEFAULT_TOLERANCES.zero_length * max(1.0, float(s.max())):
            raise InputError(
                "size", size, "box has a side of zero length relative to the others", where
            )
        a, b, c = s * s
        moments = np.array([b + c, a + c, a + b]) / 12.0
        s.setflags(write=False)
        return cls(
            SpatialShapeType.BOX,
            size=s,
            inertia_per_mass=moments,
            bounding_radius=0.5 * float(np.linalg.norm(s)),
            volume=float(np.prod(s)),
        )

    @classmethod
    def cylinder(cls, radius: Any, length: Any, where: str = "") -> SpatialShape:
        """A solid cylinder of ``radius`` and ``length`` along the body ``z`` axis."""
        r = positive_float(radius, "radius", where)
        h = positive_float(length, "length", where)
        side = (3 * r * r + h * h) / 12.0
        return cls(
            SpatialShapeType.CYLINDER,
            r,
            length=h,
            inertia_per_mass=np.array([side, side, r * r / 2.0]),
            bounding_radius=math.hypot(r, h / 2.0),
            volume=math.pi * r * r * h,
        )

    @classmethod
    def capsule(cls, radius: Any, length: Any, where: str = "") -> SpatialShape:
        """A capsule: the points within ``radius`` of the segment of ``length`` along ``z``."""
        r = positive_float(radius, "radius", where)
        h = positive_float(length, "length", where)
        v_cyl, v_sph = math.pi * r * r * h, 4.0 / 3.0 * math.pi * r**3
        mc, ms = v_cyl / (v_cyl + v_sph), v_sph / (v_cyl + v_sph)
        izz = mc * r * r / 2.0 + ms * 0.4 * r * r
        ixx = mc * (3 * r * r + h * h) / 12.0 + ms * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0)
        return cls(
            SpatialShapeType.CAPSULE,
            r,
            length=h,
            inertia_per_mass=np.array([ixx, ixx, izz]),
            bounding_radius=r + h / 2.0,
            volume=v_cyl + v_sph,
        )

    @classmethod
    def compound(cls, parts: Any, where: str = "") -> SpatialShape:
        """A rigid union of convex shapes: ``parts`` rows ``(shape, position (3,), rotation
        (3, 3))`` placing each in the given frame. Uniform density: each part's mass is its
        share of the summed volume (the parts must not overlap), the centre of mass their
        volume-weighted mean, and the inertia over the mass the sum of the parts' turned
        tensors moved by the parallel-axis theorem, ``sum_k (V_k / V) (R_k J_k R_k^T +
        |d_k|^2 1 - d_k d_k^T)`` with ``d_k`` a part's centre from the compound's. The parts
        are stored about that centre (``offset`` keeps where it lay).

        >>> two = SpatialShape.compound([(SpatialShape.box([1, 1, 1]), [0, 0, 0.5], np.eye(3)),
        ...                             (SpatialShape.box([1, 1, 1]), [0, 0, -0.5], np.eye(3))])
        >>> np.diag(two.inertia_tensor).round(12).tolist()  # a 1 x 1 x 2 box's
        [0.416666666667, 0.416666666667, 0.166666666667]
        """
        rows = list(parts)
        if not rows:
            raise InputError("parts", parts, "must list at least one shape", where)
        shapes, offsets, turns = [], [], []
        for k, row in enumerate(rows):
            shape, position, rotation = row
            if shape.type in (SpatialShapeType.COMPOUND, SpatialShapeType.PLANE):
                raise InputError("parts", shape.type.value, f"part {k} must be convex", where)
            shapes.append(shape)
            offsets.append(vector(position, "position", 3, f"{where} part {k}"))
            turns.append(np.asarray(rotation, dtype=float).reshape(3, 3))
        volumes = np.array([p.volume for p in shapes])
        share = volumes / volumes.sum()
        com = share @ np.array(offsets)
        tensor = np.zeros((3, 3))
        placed = []
        for w, shape, x, R in zip(share, shapes, offsets, turns, strict=True):
            own = shape.inertia_tensor
            own = np.diag(shape.inertia_per_mass) if own is None else own
            d = x - com
            tensor += w * (R @ own @ R.T + (d @ d) * np.eye(3) - np.outer(d, d))
            placed.append(Part(shape, _frozen(d), _frozen(R)))
        reach = max(float(np.linalg.norm(p.position)) + p.shape.bounding_radius for p in placed)
        for arr in (tensor, com):
            arr.setflags(write=False)
        return cls(
            SpatialShapeType.COMPOUND,
            inertia_per_mass=np.diag(tensor).copy(),
            bounding_radius=reach,
            inertia_tensor=tensor,
            offset=com,
            volume=float(volumes.sum()),
            parts=tuple(placed),
        )


@dataclass(frozen=True, eq=False)
class Part:
    """One convex piece of a compound shape: ``shape`` at ``position (3,)`` with
    ``rotation (3, 3)`` in the compound's frame (about its centre of mass)."""

    shape: SpatialShape
    position: np.ndarray
    rotation: np.ndarray


@dataclass(frozen=True, eq=False)
class SpatialBody:
    """A rigid body in space.

    ``position``/``velocity``/``angular_velocity`` ``(3,)`` world frame; ``orientation`` a
    quaternion ``(w, x, y, z)`` (normalised here); ``force`` a constant world force at the
    centre of mass; ``torque`` a constant world torque. ``inertia (3, 3)`` (body frame, about
    the centre of mass) follows from the shape and the mass, and so does its
    ``inverse_inertia`` (computed once, for the step). ``kinematic`` bodies follow
    ``path`` (rows ``[t, x, y, z, qw, qx, qy, qz]``, :mod:`.spatial_kinematic`; the body
    starts at its first pose) or, without one, hold their pose. Every error names the body
    and the field.
    """

    name: str
    shape: SpatialShape
    mass: float
    position: Any = (0.0, 0.0, 0.0)
    orientation: Any = (1.0, 0.0, 0.0, 0.0)
    velocity: Any = (0.0, 0.0, 0.0)
    angular_velocity: Any = (0.0, 0.0, 0.0)
    mu: float = 0.5
    restitution: float = 0.0
    force: Any = (0.0, 0.0, 0.0)
    torque: Any = (0.0, 0.0, 0.0)
    kinematic: bool = False
    path: Any = None
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)), init=False)
    inverse_inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)), init=False)

    def __post_init__(self) -> None:
        where = f"body '{self.name}'"
        set_ = object.__setattr__
        if self.shape.type is SpatialShapeType.PLANE:
            raise InputError("shape", "plane", "a plane is static geometry, not a body", where)
        set_(self, "mass", positive_float(self.mass, "mass", where))
        for key in ("position", "velocity", "angular_velocity", "force", "torque"):
            set_(self, key, _frozen(vector(getattr(self, key), key, 3, where)))
        q = vector(self.orientation, "orientation", 4, where)
        norm = float(np.linalg.norm(q))
        if norm <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("orientation", self.orientation, "must be a nonzero quaternion", where)
        set_(self, "orientation", _frozen(q / norm))
        set_(self, "mu", nonnegative_float(self.mu, "mu", where))
        e = nonnegative_float(self.restitution, "restitution", where)
        if e > 1.0:
            raise InputError("restitution", self.restitution, "must be <= 1", where)
        set_(self, "restitution", e)
        tensor = self.shape.inertia_tensor
        moments = np.diag(self.shape.inertia_per_mass) if tensor is None else tensor
        set_(self, "inertia", _frozen(self.mass * moments))
        set_(self, "inverse_inertia", _frozen(np.linalg.inv(self.inertia)))
        if not isinstance(self.kinematic, bool):
            raise InputError("kinematic", self.kinematic, "must be true or false", where)
        if self.path is not None:
            if not self.kinematic:
                raise InputError("path", "...", "needs kinematic: true", where)
            path = validate_spatial_path(self.path, where)
            set_(self, "path", path)
            pose = spatial_path_pose(path, float(path[0, 0]))
            set_(self, "position", _frozen(pose[:3]))
            set_(self, "orientation", _frozen(pose[3:]))

    @property
    def pose(self) -> np.ndarray:
        """Initial pose ``(7,)``: position and quaternion."""
        return np.concatenate([self.position, self.orientation])

    @property
    def twist(self) -> np.ndarray:
        """Initial twist ``(6,)``: velocity and angular velocity (world frame)."""
        return np.concatenate([self.velocity, self.angular_velocity])


@dataclass(frozen=True, eq=False)
class SpatialStatic:
    """Immovable geometry in space.

    A plane (:meth:`plane`): the half-space below the plane through ``point`` with unit
    ``normal`` pointing into free space (``(x - point) . normal <= 0`` is solid). A solid
    (:meth:`solid`, of a :meth:`SpatialShape.box` or :meth:`SpatialShape.mesh`): ``shape``
    centred on ``point`` (its centre of mass, world frame) and turned by the unit quaternion
    ``orientation`` (``normal`` is zero)."""

    type: SpatialShapeType
    point: np.ndarray
    normal: np.ndarray
    mu: float = 0.5
    restitution: float = 0.0
    shape: SpatialShape | None = None
    orientation: np.ndarray = field(default_factory=lambda: _frozen(np.array([1.0, 0, 0, 0])))

    @classmethod
    def plane(
        cls,
        point: Any = (0.0, 0.0, 0.0),
        normal: Any = (0.0, 0.0, 1.0),
        mu: Any = 0.5,
        restitution: Any = 0.0,
        where: str = "",
    ) -> SpatialStatic:
        """The half-space below the plane through ``point`` with outward ``normal``."""
        p = vector(point, "point", 3, where)
        n = vector(normal, "normal", 3, where)
        length = float(np.linalg.norm(n))
        if length <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("normal", normal, "must be nonzero", where)
        m, e = _material(mu, restitution, where)
        return cls(SpatialShapeType.PLANE, _frozen(p), _frozen(n / length), m, e)

    @classmethod
    def solid(
        cls,
        shape: SpatialShape,
        position: Any = (0.0, 0.0, 0.0),
        orientation: Any = (1.0, 0.0, 0.0, 0.0),
        mu: Any = 0.5,
        restitution: Any = 0.0,
        where: str = "",
    ) -> SpatialStatic:
        """A fixed box or convex mesh whose own frame sits at ``position`` turned by
        ``orientation`` (a mesh's vertices are given in that frame, so its centre of mass
        lies at ``position + R offset``).

        >>> table = SpatialStatic.solid(SpatialShape.box([1, 1, 0.1]), [0, 0, -0.05])
        >>> table.type.value, table.point.tolist()
        ('box', [0.0, 0.0, -0.05])
        """
        if shape.type not in (SpatialShapeType.BOX, SpatialShapeType.MESH):
            raise InputError("type", shape.type.value, "a static solid is a box or a mesh", where)
        p = vector(position, "position", 3, where)
        q = vector(orientation, "orientation", 4, where)
        norm = float(np.linalg.norm(q))
        if norm <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("orientation", orientation, "must be a nonzero quaternion", where)
        q = q / norm
        center = p + quaternion_to_matrix(q) @ shape.offset
        m, e = _material(mu, restitution, where)
        return cls(shape.type, _frozen(center), _frozen(np.zeros(3)), m, e, shape, _frozen(q))


def _material(mu: Any, restitution: Any, where: str) -> tuple[float, float]:
    e = nonnegative_float(restitution, "restitution", where)
    if e > 1.0:
        raise InputError("restitution", restitution, "must be <= 1", where)
    return nonnegative_float(mu, "mu", where), e


def _hull_faces(solid: Any, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The polygonal faces of a convex hull: trimesh's coplanar facets and its lone
    triangles, each as its outward normal and its vertices in counter-clockwise order."""
    in_facet = np.zeros(len(solid.faces), dtype=bool)
    normals = [np.asarray(n, dtype=float) for n in solid.facets_normal]
    for group in solid.facets:
        in_facet[group] = True
    normals += [np.asarray(n, dtype=float) for n in solid.face_normals[~in_facet]]
    size = float(np.ptp(local, axis=0).max())
    rows = []
    for n in normals:
        height = local @ n
        on = np.flatnonzero(height >= height.max() - 1e-9 * size)
        u = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        v = np.cross(n, u)
        rel = local[on] - local[on].mean(axis=0)
        rows.append(on[np.argsort(np.arctan2(rel @ v, rel @ u))])
    width = max(len(r) for r in rows)
    faces = np.full((len(rows), width), -1, dtype=int)
    for k, r in enumerate(rows):
        faces[k, : len(r)] = r
    return np.array(normals), faces


def _face_edges(faces: np.ndarray) -> np.ndarray:
    """The distinct vertex pairs ``(E, 2)`` that bound the polygons ``faces (F, M)``."""
    pairs = set()
    for row in faces:
        ring = row[row >= 0].tolist()
        for i, j in zip(ring, ring[1:] + ring[:1], strict=True):
            pairs.add((min(i, j), max(i, j)))
    return np.array(sorted(pairs), dtype=int).reshape(-1, 2)


def _frozen(a: np.ndarray) -> np.ndarray:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out
