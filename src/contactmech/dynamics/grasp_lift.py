"""Grasps that lift: a planned grasp tried in the 3-D step, squeezing and lifting its object.

The object is the grasp object's solid (a box, sphere or cylinder of :mod:`contactmech.grasp.
solids`, the mug as its convex pieces, or a convex mesh: :func:`lift_shape`) of mass
``mass``, at rest where the grasp was planned (object frame = world frame, z up), with no
table: the hand holds it from the first step. One finger per
contact, each a free rigid body of mass ``m_f`` touching the object at the contact point
``p_i``:

* parallel jaw: a square pad (side ``2 PAD_RADIUS``, :data:`~contactmech.grasp.synthesis.
  PAD_RADIUS`; :data:`PAD_THICKNESS` thick) whose face is tangent to the object at ``p_i``, so
  a flat face gives a patch that resists torsion as the planner's soft pad does; where that
  pad would start inside the object (tangent to a concave surface, such as the mug's inner
  wall: a rigid flat pad cannot sit there, and backed off it would touch one tilted facet
  along an edge, off ``p_i``; deeper than the contact slop, :data:`~.contact_law.
  CONTACT_SLOP`, not an overlap of rounding), the finger is a point finger instead;
* points: a sphere of radius :data:`FINGER_RADIUS` touching at ``p_i`` (a hard point contact).

Finger model: force control (the hand as a feed-forward source of force and moment). Finger
``i`` of mass ``m_f`` carries the constant world force ``F_i = f_i + m_f (a - g)`` and the
constant torque ``d n_i x f_i + M_i``: the first term balances the contact force at its
surface (``d`` the depth of its centre behind ``p_i``), so it neither tips nor rolls while the
contact force is the planned one; ``M_i = -T l / K`` is its share of the moment about the
object's centre that the forces leave (for two contacts the torque about the chord, which a
pad's patch passes on as torsion; a parallel jaw's point finger passes none, so its pads
share it, ``K`` their number). Its rotational inertia is :data:`WRIST_INERTIA` times its
solid's (the wrist that holds it). The contact force it is to press with is

    ``f_i = s u_i + l_i``,

``u`` the unit internal force of the grasp (``G u = 0``; for two contacts ``u_1 = -u_2`` along
the chord ``p_2 - p_1``; for more, the internal force of force closure's LP2,
:func:`contactmech.grasp.closure.force_closure`, made exactly internal by projecting onto the
null space of ``G``) scaled to a mean normal component of 1, ``s`` the squeeze (N), and ``l``
contact forces that carry the object's weight and its lift acceleration ``a`` (``G (6, 3
K)`` maps contact forces to the wrench about the object's centre of mass; :func:`load_forces`
meets the force rows exactly and the torque rows by least squares). So
a grasp that sticks moves as one rigid group at acceleration ``a`` (fingers and object), and it
sticks iff the contact forces the step finds lie in the friction cones (for two contacts,
with torsion about the chord carried by the pads' patch, when there is one). The default
squeeze is :data:`SQUEEZE_SAFETY` times the least ``s`` that puts every ``f_i`` inside its
exact cone (:func:`least_squeeze`; for two opposed flat fingers on a box of mass ``m`` it is
``m (g + a) / (2 mu)``, the closed form of ``tests/dynamics/test_spatial_grasp.py``).

Friction in the run is the exact cone (``friction: {model: cone}``). The grasp held iff no
step failed and the slip (:func:`contact_slip`: the largest distance, over the run and the
contacts, between the object's material point that started at a contact and the finger's)
stays within ``slip_tolerance`` (default :data:`SLIP_FRACTION` of the object's extent).

On a curved surface a rigid pad touches at one point, so the torsion about the chord that the
planner credits to a soft pad (:func:`~contactmech.grasp.synthesis.pad_torsion`) is absent
from the run: a sphere held off its centre swings about the chord, and that slip is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.contact import Contact, contact_frame
from contactmech.dynamics.contact_law import CONTACT_SLOP
from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape
from contactmech.dynamics.spatial_collision import Placed3, collide_pair
from contactmech.dynamics.spatial_mug import mug_shape
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.errors import InputError
from contactmech.grasp.closure import force_closure
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.model import Grasp
from contactmech.grasp.objects import GraspObject
from contactmech.grasp.solids import BoxSolid, CylinderSolid, Solid, SphereSolid
from contactmech.grasp.synthesis import PAD_RADIUS, GraspPlan, PlannedGrasp
from contactmech.result import SolverResult, Status, TextEnum
from contactmech.spatial import matrix_to_quaternion, quaternion_to_matrix, skew
from contactmech.validation import nonnegative_float, positive_float, positive_int

__all__ = [
    "FINGER_RADIUS",
    "PAD_THICKNESS",
    "SLIP_FRACTION",
    "SQUEEZE_SAFETY",
    "WRIST_INERTIA",
    "LiftMethod",
    "LiftResult",
    "LiftStatus",
    "contact_slip",
    "grasp_forces",
    "least_squeeze",
    "lift_scene",
    "lift_shape",
    "load_forces",
    "simulate_lift",
    "simulate_plan",
]

#: Thickness (m) of a parallel-jaw pad along its normal.
PAD_THICKNESS = 0.004
#: Radius (m) of a point finger (a sphere).
FINGER_RADIUS = 0.005
#: A finger's rotational inertia over its own solid's: the wrist that holds its orientation.
WRIST_INERTIA = 100.0
#: The default squeeze over the least that holds (:func:`least_squeeze`).
SQUEEZE_SAFETY = 2.0
#: The default slip tolerance over the object's extent.
SLIP_FRACTION = 0.01


class LiftStatus(Status):
    """How a lift ended: ``HELD`` and ``SLIPPED`` (the object moved relative to the fingers
    beyond the slip tolerance: it slid, swung or dropped) are verdicts (success: the question
    "does it hold?" was answered); ``UNSUPPORTED`` an object the 3-D step cannot take (a
    planar object, a non-convex mesh); ``FAILED`` a run whose LCP failed or missed its
    tolerance."""

    HELD = "held"
    SLIPPED = "slipped"
    UNSUPPORTED = "unsupported"
    FAILED = "failed"

    __answers__ = frozenset({"HELD", "SLIPPED"})


class LiftMethod(TextEnum):
    """What produced the verdict: the 3-D Stewart–Trinkle step (exact cone), or nothing."""

    SPATIAL_STEP = "spatial_step"
    NONE = "none"


@dataclass(frozen=True, kw_only=True)
class LiftResult(SolverResult):
    """One grasp's lift: ``rank`` (the plan's), ``held``, ``lift`` the rise of the object's
    centre of mass at the end (m), ``hand_lift`` the fingers' mean rise (m), ``slip`` the
    largest slip at a contact (m, :func:`contact_slip`), ``squeeze`` the squeeze
    ``s`` (N); ``iterations`` the steps, ``residual`` the largest LCP residual, ``tolerance``
    the slip tolerance (m)."""

    rank: int
    status: LiftStatus
    message: str
    held: bool = False
    lift: float = math.nan
    hand_lift: float = math.nan
    slip: float = math.nan
    squeeze: float = math.nan
    iterations: int = 0
    residual: float = math.nan
    tolerance: float = math.nan
    method: LiftMethod = LiftMethod.NONE

    def to_dict(self) -> dict[str, Any]:
        """JSON fields (NaN as ``None``)."""

        def num(x: float) -> float | None:
            return None if not math.isfinite(x) else float(x)

        return {
            "rank": self.rank,
            "status": self.status.value,
            "success": self.success,
            "message": self.message,
            "held": self.held,
            "lift": num(self.lift),
            "hand_lift": num(self.hand_lift),
            "slip": num(self.slip),
            "squeeze": num(self.squeeze),
            "steps": self.iterations,
            "residual": num(self.residual),
            "slip_tolerance": num(self.tolerance),
        }


def lift_shape(obj: GraspObject | Solid | MeshSolid) -> tuple[SpatialShape | None, str]:
    """The object's shape for the 3-D step about its centre of mass (its ``offset`` the centre
    in the object's frame), or ``None`` and the reason: a box, sphere or cylinder solid as
    that primitive; a mug made by :func:`~contactmech.grasp.mesh.mug_mesh` (``shape: mug``)
    as the compound of its convex pieces (:func:`~contactmech.dynamics.spatial_mug.
    mug_shape`, which tile it exactly); any other mesh as a convex mesh body if it is convex
    (no convex decomposition is made, so a non-convex one is ``None``); a planar object
    ``None``.

    >>> from contactmech.grasp.mesh import mug_mesh
    >>> len(lift_shape(mug_mesh())[0].parts)   # floor + 48 wall sectors
    49
    """
    if isinstance(obj, BoxSolid):
        return SpatialShape.box(obj.size), ""
    if isinstance(obj, SphereSolid):
        return SpatialShape.sphere(obj.radius), ""
    if isinstance(obj, CylinderSolid):
        return SpatialShape.cylinder(obj.radius, obj.height), ""
    if isinstance(obj, MeshSolid) and obj.mug is not None:
        m = obj.mug
        return mug_shape(m.radius, m.height, m.wall, m.segments, handle=m.handle), ""
    if isinstance(obj, MeshSolid):
        try:
            return SpatialShape.mesh(obj.vertices, obj.faces), ""
        except InputError:
            return None, (
                f"the mesh '{obj.name}' is not convex: the 3-D step takes convex shapes and "
                "makes no convex decomposition (a mug of shape: mug lifts as its convex pieces)"
            )
    return None, f"'{obj.name}' is planar: a lift needs a 3-D object"


def _force_matrix(points: np.ndarray, com: np.ndarray) -> np.ndarray:
    """``G (6, 3 K)``: contact forces at ``points (K, 3)`` to the wrench about ``com``."""
    return np.vstack(
        [np.hstack([np.eye(3)] * len(points)), np.hstack([skew(p - com) for p in points])]
    )


def _internal_force(points: np.ndarray, normals: np.ndarray, mu: float, com: np.ndarray) -> Any:
    """Unit internal force ``u (K, 3)`` (module docstring), or ``None`` if the grasp has none
    inside its cones."""
    if len(points) == 2:
        chord = points[1] - points[0]
        u = np.array([chord, -chord]) / np.linalg.norm(chord)
    else:
        grasp = Grasp(tuple(Contact(p, n, mu=mu) for p, n in zip(points, normals)), center=com)
        closure = force_closure(grasp)
        if not closure.closed or closure.forces is None:
            return None
        local = closure.forces.reshape(-1, 3)
        u = np.array([contact_frame(n) @ f for n, f in zip(normals, local)])
        g = _force_matrix(points, com)
        flat = u.ravel()
        u = (flat - np.linalg.pinv(g) @ (g @ flat)).reshape(-1, 3)
    mean_normal = float(np.einsum("kd,kd->k", u, normals).mean())
    return u / mean_normal if mean_normal > 0 else None


def _cone_margins(forces: np.ndarray, normals: np.ndarray, mu: float) -> np.ndarray:
    """``mu f_n - |f_t|`` per contact (``>= 0`` inside the exact cone)."""
    fn = np.einsum("kd,kd->k", forces, normals)
    ft = forces - fn[:, None] * normals
    return np.asarray(mu * fn - np.linalg.norm(ft, axis=1))


def load_forces(points: Any, com: Any, load: Any) -> np.ndarray:
    """Contact forces ``(K, 3)`` that carry ``load``, a force ``(3,)`` or a wrench ``(6,)``
    about ``com`` (force first; a force alone asks for no torque): the force exactly, the
    torque as nearly as the contacts can (least squares). ``f = f_0 + N y``, ``f_0`` the equal
    shares of the force, ``N`` a basis of the forces that add up to zero and ``y`` the
    least-norm minimiser of ``|T (f_0 + N y) - torque|``, ``T (3, 3 K)`` the torque rows of
    ``G``. Two contacts cannot take a torque about their chord (left to the pads' patch).

    >>> load_forces([[-1, 0, 0], [1, 0, 0]], [0.5, 0, 0], [0, 0, 2.0]).round(12).tolist()
    [[0.0, 0.0, 0.5], [0.0, 0.0, 1.5]]
    """
    p = np.asarray(points, dtype=float)
    k = len(p)
    wrench = np.zeros(6)
    given = np.ravel(np.asarray(load, dtype=float))
    wrench[: len(given)] = given
    f0 = np.tile(wrench[:3] / k, k)
    sums = np.hstack([np.eye(3)] * k)
    basis = np.linalg.svd(sums)[2][3:].T  # (3 K, 3 K - 3): null space of the sums
    torque = _force_matrix(p, np.asarray(com, dtype=float))[3:]
    y = np.linalg.lstsq(torque @ basis, wrench[3:] - torque @ f0, rcond=None)[0]
    return np.asarray(f0 + basis @ y).reshape(k, 3)


def grasp_forces(
    points: Any, normals: Any, mu: float, com: Any, load: Any, squeeze: float
) -> np.ndarray | None:
    """The contact forces ``f (K, 3)`` a lift presses with (module docstring): ``squeeze``
    times the unit internal force plus :func:`load_forces`, ``load`` the force ``(3,)``
    (``m (a - g)``) or wrench ``(6,)`` the contacts carry; ``None`` if the grasp has no
    internal force inside its cones.

    >>> f = grasp_forces([[-1, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], 0.5, [0, 0, 0],
    ...                  [0, 0, 2.0], 3.0)
    >>> (f.round(12) + 0.0).tolist()
    [[3.0, 0.0, 1.0], [-3.0, 0.0, 1.0]]
    """
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    c = np.asarray(com, dtype=float)
    u = _internal_force(p, n, mu, c)
    if u is None:
        return None
    return np.asarray(squeeze * u + load_forces(p, c, load))


def least_squeeze(
    points: Any, normals: Any, mu: float, com: Any, load: Any, tolerance: float = 1e-9
) -> float:
    """The least squeeze ``s >= 0`` with every contact force of :func:`grasp_forces` in its
    exact cone (``inf`` if none). Each margin ``mu f_n - |f_t|`` is concave in ``s`` and
    positive for large ``s``, so the feasible set is ``[s*, inf)``; bisection to
    ``tolerance`` relative.

    >>> s = least_squeeze([[-1, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], 0.5, [0, 0, 0],
    ...                   [0, 0, 2.0])
    >>> round(s, 6)  # each contact carries 1 N: s = 1 / mu
    2.0
    """
    p, n = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    c = np.asarray(com, dtype=float)
    u = _internal_force(p, n, mu, c)
    if u is None:
        return math.inf
    carry = load_forces(p, c, load)

    def inside(s: float) -> bool:
        return bool((_cone_margins(s * u + carry, n, mu) >= 0).all())

    if inside(0.0):
        return 0.0
    high = 1.0 + float(np.linalg.norm(load))
    for _ in range(200):
        if inside(high):
            break
        high *= 2.0
    else:
        return math.inf
    low = 0.0
    while high - low > tolerance * high:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if inside(mid) else (mid, high)
    return high


def contact_slip(poses: Any, points: Any) -> float:
    """The largest slip (m) of a grasp over a run: ``max_{t, i} |m_0(t) - m_i(t)|``, ``m_b(t)
    = x_b(t) + R_b(t) R_b(0)^T (p_i - x_b(0))`` the material point of body ``b`` that started
    at contact ``p_i``, body 0 the object and body ``i`` (``1..K``) the finger that touched it
    there. ``poses (T, 1 + K, 7)``, ``points (K, 3)``.

    >>> still = np.tile([0.0, 0, 0, 1, 0, 0, 0], (2, 2, 1))
    >>> contact_slip(still, [[0.01, 0, 0]])
    0.0
    """
    q = np.asarray(poses, dtype=float)
    p = np.asarray(points, dtype=float)
    k = len(p)

    def material(t: int, body: int, point: np.ndarray) -> np.ndarray:
        r0 = quaternion_to_matrix(q[0, body, 3:])
        rt = quaternion_to_matrix(q[t, body, 3:])
        return np.asarray(q[t, body, :3] + rt @ (r0.T @ (point - q[0, body, :3])))

    worst = 0.0
    for t in range(q.shape[0]):
        for i in range(k):
            gap = material(t, 0, p[i]) - material(t, 1 + i, p[i])
            worst = max(worst, float(np.linalg.norm(gap)))
    return worst


def _finger(
    name: str,
    gripper: str,
    point: np.ndarray,
    normal: np.ndarray,
    mass: float,
    mu: float,
    force: np.ndarray,
    contact: np.ndarray,
    moment: np.ndarray,
) -> SpatialBody:
    """A finger touching at ``point``, pushed by ``force`` and turned by the torque that
    balances the ``contact`` force it is to press with, plus the ``moment`` it is to apply
    to the object (module docstring)."""
    if gripper == "parallel-jaw":
        shape = SpatialShape.box([PAD_THICKNESS, 2 * PAD_RADIUS, 2 * PAD_RADIUS])
        depth = PAD_THICKNESS / 2
    else:
        shape, depth = SpatialShape.sphere(FINGER_RADIUS), FINGER_RADIUS
    held = replace(shape, inertia_per_mass=WRIST_INERTIA * shape.inertia_per_mass)
    return SpatialBody(
        name,
        held,
        mass,
        position=point - depth * normal,
        orientation=matrix_to_quaternion(contact_frame(normal)),
        mu=mu,
        force=force,
        torque=np.cross(depth * normal, contact) + moment,
    )


def _overlap(finger: SpatialBody, obj: Placed3) -> float:
    """The deepest overlap (m) of ``finger`` with ``obj`` at the start (0 if none)."""
    pad = Placed3(finger.shape, finger.position, quaternion_to_matrix(finger.orientation))
    return max(
        (-phi for piece in obj.pieces() for _, _, phi in collide_pair(pad, piece, 0.0)),
        default=0.0,
    )


def lift_scene(
    shape: SpatialShape,
    mass: float,
    points: Any,
    normals: Any,
    forces: Any,
    mu: float,
    gripper: str = "parallel-jaw",
    *,
    finger_mass: float = 0.02,
    acceleration: float = 0.0,
    wrench: Any = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    timestep: float = 1e-3,
    duration: float = 0.25,
) -> SpatialScene:
    """The scene of a lift (module docstring): the object of ``shape`` and ``mass`` with its
    centre at ``shape.offset`` and the constant disturbance ``wrench (6,)`` (force, torque) on
    it, and one finger per contact ``points``, ``normals (K, 3)`` pressing with the contact
    forces ``forces (K, 3)`` (those of :func:`grasp_forces`, which carry the disturbance too
    when it is in their load), every finger lifting at ``acceleration`` (m/s²); friction
    ``mu``, the exact cone, standard gravity."""
    m_f = positive_float(finger_mass, "finger_mass")
    com = np.asarray(shape.offset, dtype=float)
    p, n = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    f = np.asarray(forces, dtype=float).reshape(-1, 3)
    w = np.asarray(wrench, dtype=float)
    up = np.array([0.0, 0.0, acceleration + STANDARD_GRAVITY])  # a - g
    body = SpatialBody("object", shape, mass, position=com, mu=mu, force=w[:3], torque=w[3:])
    left = _force_matrix(p, com)[3:] @ f.ravel() + w[3:]  # the torque the forces leave
    placed = Placed3(shape, com, np.eye(3))
    kinds = [
        "points"
        if gripper == "parallel-jaw"
        and _overlap(_finger("pad", gripper, pk, nk, m_f, mu, *np.zeros((3, 3))), placed)
        > CONTACT_SLOP
        else gripper
        for pk, nk in zip(p, n)
    ]
    pads = kinds.count("parallel-jaw")  # the leftover moment goes to those that pass torsion
    fingers = [
        _finger(
            f"finger{k}",
            kind,
            pk,
            nk,
            m_f,
            mu,
            fk + m_f * up,
            fk,
            -left / (pads or len(p)) if kind == gripper else np.zeros(3),
        )
        for k, (kind, pk, nk, fk) in enumerate(zip(kinds, p, n, f))
    ]
    return SpatialScene(
        (body, *fingers),
        timestep=positive_float(timestep, "timestep"),
        duration=positive_float(duration, "duration"),
        friction_model="cone",
    )


def simulate_lift(
    obj: GraspObject | Solid | MeshSolid,
    grasp: PlannedGrasp,
    mu: float,
    gripper: str = "parallel-jaw",
    *,
    mass: float = 0.1,
    finger_mass: float = 0.02,
    squeeze: float | None = None,
    acceleration: float = 2.0,
    duration: float = 0.25,
    timestep: float = 1e-3,
    slip_tolerance: float | None = None,
) -> LiftResult:
    """Squeeze ``obj`` (``mass`` kg) at ``grasp``'s contacts and lift it at ``acceleration``
    (m/s²) for ``duration`` s (module docstring); fingers of ``finger_mass`` kg and friction
    ``mu``; ``squeeze`` (N) default :data:`SQUEEZE_SAFETY` times :func:`least_squeeze`."""
    m = positive_float(mass, "mass")
    m_f = positive_float(finger_mass, "finger_mass")
    a = nonnegative_float(acceleration, "acceleration")
    mu = nonnegative_float(mu, "mu")
    shape, reason = lift_shape(obj)
    if shape is None or isinstance(obj, GraspObject):
        return LiftResult(rank=grasp.rank, status=LiftStatus.UNSUPPORTED, message=reason)
    tol = SLIP_FRACTION * obj.extent if slip_tolerance is None else slip_tolerance
    tol = positive_float(tol, "slip_tolerance")
    up = np.array([0.0, 0.0, a + STANDARD_GRAVITY])  # a - g
    com = np.asarray(shape.offset, dtype=float)
    points, normals = np.asarray(grasp.points), np.asarray(grasp.normals)
    need = least_squeeze(points, normals, mu, com, m * up)
    s = SQUEEZE_SAFETY * need if squeeze is None else nonnegative_float(squeeze, "squeeze")
    forces = grasp_forces(points, normals, mu, com, m * up, s)
    if forces is None or not math.isfinite(s):
        return LiftResult(
            rank=grasp.rank,
            status=LiftStatus.SLIPPED,
            message="no squeeze holds: the grasp has no internal force inside its cones",
            tolerance=tol,
            method=LiftMethod.SPATIAL_STEP,
        )
    scene = lift_scene(
        shape,
        m,
        points,
        normals,
        forces,
        mu,
        gripper,
        finger_mass=m_f,
        acceleration=a,
        timestep=timestep,
        duration=duration,
    )
    traj = simulate(scene)
    slip = contact_slip(traj.poses, points)
    rise = traj.poses[-1, :, 2] - traj.poses[0, :, 2]
    lift = float(rise[0])
    common = dict(
        rank=grasp.rank,
        lift=lift,
        hand_lift=float(rise[1:].mean()),
        slip=slip,
        squeeze=s,
        iterations=traj.steps,
        residual=float(traj.residual),
        tolerance=tol,
        method=LiftMethod.SPATIAL_STEP,
    )
    if traj.lcp_failures or traj.steps_over_tolerance:
        text = f"{traj.lcp_failures} LCP failures, {traj.steps_over_tolerance} steps over tolerance"
        return LiftResult(status=LiftStatus.FAILED, message=text, **common)  # type: ignore[arg-type]
    held = slip <= tol
    text = (
        f"held: lifted {lift:.4g} m, slip {slip:.3g} m <= {tol:.3g} m"
        if held
        else f"slipped: slip {slip:.3g} m > {tol:.3g} m (lifted {lift:.4g} m)"
    )
    status = LiftStatus.HELD if held else LiftStatus.SLIPPED
    return LiftResult(status=status, message=text, held=held, **common)  # type: ignore[arg-type]


def simulate_plan(plan: GraspPlan, top: int = 3, **settings: Any) -> tuple[LiftResult, ...]:
    """:func:`simulate_lift` for the ``top`` best grasps of ``plan`` (its ``mu`` and gripper;
    ``settings`` the keywords of :func:`simulate_lift`)."""
    k = positive_int(top, "simulate_top")
    return tuple(
        simulate_lift(plan.object, g, plan.mu, plan.gripper, **settings) for g in plan.grasps[:k]
    )
