"""Grasp synthesis (notes §2.2.4): sample, filter by force closure, rank.

Objects: planar polygons and disks (:mod:`.objects`), primitive solids (:mod:`.solids`) and
triangle meshes (:mod:`.mesh`). On a solid the parallel jaw's fingers are soft contacts with
the torsion of a uniformly pressed disk pad (:data:`PAD_RADIUS`); point contacts are hard.

Two samplers, both drawing every random number from one seeded :class:`numpy.random.Generator`
so that the same seed gives the same grasps:

- :func:`sample_point_grasps`: ``K`` hard point contacts, each uniform by arc length on the
  boundary, normals into the object;
- :func:`sample_antipodal_grasps`: a parallel-jaw gripper. A first contact is drawn uniform by
  length; a direction is drawn inside its friction cone (angle uniform in
  ``(-atan mu, atan mu)`` about the inward normal, so ``mu -> 0`` gives the normal itself); the
  ray along it (:func:`cone_directions`) is cast through the object and the second contact
  is its FIRST exit (not the farthest boundary point: on a thin wall the jaw closes on the
  near wall); pairs wider than the maximum opening, or whose ray hits a corner, are dropped.

:func:`score_grasps` then decides force closure with
:func:`~contactmech.grasp.batch.force_closure_batch` (its ``d_star`` is the LP margin) and
computes the L1 Ferrari–Canny ``epsilon`` with
:func:`~contactmech.grasp.quality_batch.ferrari_canny_batch` and ``sigma_min(D G)``
(:func:`~contactmech.grasp.quality.min_singular_value`) as one batched SVD, all about the
object's centroid with the torque scale ``1 / L`` (``L`` the largest centroid-to-contact
distance). :func:`plan_grasps` keeps the force-closure grasps and ranks them by a metric.

>>> from contactmech.grasp.objects import box_object
>>> plan = plan_grasps(box_object(0.1, 0.06), mu=0.5, max_width=0.2, samples=200, seed=1)
>>> plan.grasps[0].force_closure, plan.grasps[0].antipodal
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.friction import DEFAULT_EDGES
from contactmech.grasp.batch import force_closure_batch
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.objects import GraspObject
from contactmech.grasp.quality_batch import ferrari_canny_batch
from contactmech.grasp.solids import Solid
from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import nonnegative_float, positive_float, positive_int

__all__ = [
    "GRIPPERS",
    "MAX_CONTACTS",
    "MAX_MEMORY",
    "MAX_SAMPLES",
    "METRICS",
    "PAD_RADIUS",
    "PAD_TORSION",
    "GraspPlan",
    "GraspPlanMethod",
    "GraspPlanStatus",
    "PlannedGrasp",
    "antipodal_mask",
    "check_grasp_sizes",
    "cone_directions",
    "grasp_memory",
    "min_singular_batch",
    "pad_torsion",
    "plan_grasp",
    "plan_grasps",
    "sample_antipodal_grasps",
    "sample_point_grasps",
    "score_grasps",
]

#: Ranking metrics of :func:`plan_grasps` (``--metric``).
METRICS = ("ferrari_canny", "min_singular", "d_star")
#: Grippers of :func:`plan_grasps` (``--gripper``).
GRIPPERS = ("parallel-jaw", "points")
#: Radius (m) of a parallel-jaw finger pad on a solid. Its fingers are soft contacts whose
#: torsional capacity is that of a uniformly pressed disk pad, ``|tau_n| <= (2/3) mu a f_n``
#: (integrate ``mu p r`` over the disk, ``p = f_n / (pi a^2)``): ``torsion = (2/3) mu a``.
PAD_RADIUS = 0.005
#: The factor 2/3 of the pad's torsional capacity (see :data:`PAD_RADIUS`).
PAD_TORSION = 2.0 / 3.0


def pad_torsion(dim: int, gripper: str, mu: float, pad_radius: float = PAD_RADIUS) -> float | None:
    """Torsion length of a finger: ``PAD_TORSION * mu * pad_radius`` for a parallel jaw on a
    solid (``dim == 3``) with friction, else ``None`` (hard point contacts).

    The pad is the gripper's, not the object's: its radius does not scale with the object,
    so a 5 mm pad on a 1 µm sphere resists torsion far beyond that sphere's size (closure
    tests cap it at ``Tolerances.friction_cap`` times the grasp's size). Scale ``pad_radius``
    with the object to pose the same problem at another scale.

    >>> pad_torsion(3, "parallel-jaw", 0.6)
    0.002
    >>> pad_torsion(2, "parallel-jaw", 0.6) is None
    True
    """
    if dim != 3 or gripper != "parallel-jaw" or mu <= 0:
        return None
    return PAD_TORSION * mu * positive_float(pad_radius, "pad_radius")


def sample_point_grasps(
    obj: GraspObject | Solid | MeshSolid, count: int, contacts: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """``count`` grasps of ``contacts`` points uniform by length on the boundary.

    Returns points and inward normals, both ``(count, contacts, d)``.
    """
    count = positive_int(count, "samples")
    k = positive_int(contacts, "contacts")
    p, n = obj.sample_boundary(count * k, rng)
    return p.reshape(count, k, obj.dim), n.reshape(count, k, obj.dim)


def sample_antipodal_grasps(
    obj: GraspObject | Solid | MeshSolid,
    count: int,
    mu: float,
    max_width: float | None,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parallel-jaw pairs from ``count`` rays cast inside the friction cone (see module).

    Returns points and inward normals ``(M, 2, d)`` and the widths ``(M,)`` of the ``M <=
    count`` pairs whose first exit is not a corner and lies within ``max_width`` (``None``:
    no limit).
    """
    count = positive_int(count, "samples")
    mu = nonnegative_float(mu, "mu")
    limit = math.inf if max_width is None else positive_float(max_width, "max_width")
    p1, n1 = obj.sample_boundary(count, rng)
    d = cone_directions(n1, mu, rng)
    p2, n2, ok = obj.first_exit(p1, d)
    width = np.linalg.norm(p2 - p1, axis=1)
    keep = ok & (width <= limit)
    points = np.stack([p1[keep], p2[keep]], axis=1)
    normals = np.stack([n1[keep], n2[keep]], axis=1)
    return points, normals, width[keep]


def cone_directions(normals: np.ndarray, mu: float, rng: np.random.Generator) -> np.ndarray:
    """Unit directions inside the friction cones about ``normals`` ``(n, d)``.

    Planar: the angle off the normal is uniform in ``(-atan mu, atan mu)``. Spatial: uniform
    over the cone's solid angle, ``cos(theta)`` uniform in ``[cos(atan mu), 1]`` and the
    azimuth uniform in ``[0, 2 pi)`` (a tangent basis from the axis least aligned with ``n``).
    """
    n = np.asarray(normals, dtype=float)
    count, dim = n.shape
    half = math.atan(mu)
    if dim == 2:
        alpha = half * rng.uniform(-1.0, 1.0, count)
        c, s = np.cos(alpha), np.sin(alpha)
        return np.stack([c * n[:, 0] - s * n[:, 1], s * n[:, 0] + c * n[:, 1]], axis=1)
    cos_t = np.asarray(rng.uniform(math.cos(half), 1.0, count))
    phi = rng.uniform(0.0, 2.0 * math.pi, count)
    helper = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(n, t1)
    sin_t = np.sqrt(np.maximum(1.0 - cos_t * cos_t, 0.0))
    tangent = np.cos(phi)[:, None] * t1 + np.sin(phi)[:, None] * t2
    return np.asarray(cos_t[:, None] * n + sin_t[:, None] * tangent)


def antipodal_mask(
    points: Any, normals: Any, mu: float, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> np.ndarray:
    """:func:`~contactmech.grasp.antipodal.is_antipodal` of ``B`` pairs at once.

    ``points``, ``normals``: ``(B, 2, d)`` (unit normals into the object); the pair is
    antipodal iff ``mu cos a_i - sin a_i > tolerances.cone`` at both contacts, ``a_i`` the
    angle between the chord (pointing away from contact ``i``) and normal ``i``, and
    ``mu > tolerances.friction``. Returns ``(B,)`` booleans.
    """
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    chord = p[:, 1] - p[:, 0]
    length = np.linalg.norm(chord, axis=1)
    ok = length > 0
    u = chord / np.where(ok, length, 1.0)[:, None]
    good = ok & (mu > tolerances.friction)
    for direction, normal in ((u, n[:, 0]), (-u, n[:, 1])):
        cos_a = (direction * normal).sum(axis=1)
        sin_a = np.linalg.norm(direction - cos_a[:, None] * normal, axis=1)
        margin = np.where(cos_a > 0, mu * cos_a - sin_a, -1.0)
        good &= margin > tolerances.cone
    return np.asarray(good)


def _torque_scale(points: np.ndarray, center: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(points - center, axis=2).max(axis=1)
    return 1.0 / np.where(length > 0, length, 1.0)


def min_singular_batch(points: Any, normals: Any, center: Any) -> np.ndarray:
    """``sigma_min(D G)`` of ``B`` planar hard-contact grasps, ``(B,)``.

    ``points``, ``normals``: ``(B, K, 2)``; ``center``: ``(2,)``. Each contact contributes the
    columns ``[f; lambda (p - c) x f]`` for ``f`` its normal and tangent, ``lambda = 1 / L``
    as :func:`~contactmech.grasp.quality.min_singular_value`; zero singular values are
    appended when ``2 K < 3``.
    """
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    c = np.asarray(center, dtype=float)
    lam = _torque_scale(p, c)
    t = np.stack([-n[..., 1], n[..., 0]], axis=-1)
    r = p - c
    cols = []
    for f in (n, t):
        torque = (r[..., 0] * f[..., 1] - r[..., 1] * f[..., 0]) * lam[:, None]
        cols.append(np.concatenate([f, torque[..., None]], axis=-1))
    G = np.concatenate(cols, axis=1).transpose(0, 2, 1)  # (B, 3, 2K)
    if G.shape[0] == 0:
        return np.zeros(0)
    s = np.linalg.svd(G, compute_uv=False)
    if s.shape[1] < 3:
        return np.zeros(G.shape[0])
    return np.asarray(s.min(axis=1))


def score_grasps(
    points: Any, normals: Any, mu: float, center: Any, torsion: float | None = None
) -> dict[str, np.ndarray]:
    """Force closure and every metric of ``B`` grasps ``(B, K, d)`` about ``center`` ``(d,)``.

    Hard contacts, or soft ones (spatial only) when ``torsion`` is given. Returns
    ``force_closure`` (bool), ``d_star``, ``ferrari_canny`` (L1 epsilon, normal edge
    normalisation) and ``min_singular``, each ``(B,)``. Planar ``min_singular`` is one batched
    SVD; spatial grasps go through :func:`~contactmech.grasp.quality.min_singular_value`.
    """
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    if p.shape[0] == 0:
        empty = np.zeros(0)
        return {
            "force_closure": empty.astype(bool),
            "d_star": empty,
            "ferrari_canny": empty,
            "min_singular": empty,
        }
    model = "hard" if torsion is None else "soft"
    closure = force_closure_batch(
        p, n, mu, model=model, torsion=torsion, center=center, progress=False
    )
    quality = ferrari_canny_batch(p, n, mu, model=model, torsion=torsion, center=center)
    if p.shape[2] == 2:
        sigma = min_singular_batch(p, n, center)
    else:
        sigma = _min_singular_loop(p, n, mu, center, torsion)
    return {
        "force_closure": np.asarray(closure.closed, dtype=bool),
        "d_star": np.asarray(closure.d_star, dtype=float),
        "ferrari_canny": np.asarray(quality.epsilon, dtype=float),
        "min_singular": sigma,
    }


def _min_singular_loop(
    p: np.ndarray, n: np.ndarray, mu: float, center: Any, torsion: float | None
) -> np.ndarray:
    from contactmech.contact import Contact, ContactModel
    from contactmech.grasp.model import Grasp
    from contactmech.grasp.quality import min_singular_value

    model = ContactModel.HARD if torsion is None else ContactModel.SOFT
    out = np.empty(p.shape[0])
    for b in range(p.shape[0]):
        contacts = tuple(
            Contact(p[b, k], n[b, k], mu=mu, model=model, torsion=torsion or 0.0)
            for k in range(p.shape[1])
        )
        out[b] = min_singular_value(Grasp(contacts, center=center))
    return out


@dataclass(frozen=True)
class PlannedGrasp:
    """One ranked grasp: points and inward normals ``(K, d)`` in the object frame."""

    rank: int
    points: np.ndarray
    normals: np.ndarray
    width: float
    quality: dict[str, float]
    force_closure: bool
    antipodal: bool | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "rank": self.rank,
            "contacts": [
                {"point": (p + 0.0).tolist(), "normal": (n + 0.0).tolist()}  # no -0.0
                for p, n in zip(self.points, self.normals)
            ],
            "width": self.width,
            "quality": dict(self.quality),
            "force_closure": self.force_closure,
            "antipodal": self.antipodal,
        }


class GraspPlanStatus(Status):
    """How grasp synthesis ended: ``SOLVED`` when some sampled grasp is in force closure
    (the verdicts re-checked by :func:`~contactmech.grasp.force_closure_batch`), ``NOT_FOUND``
    when none is (no grasp to return: not a success, :mod:`contactmech.result`)."""

    SOLVED = "solved"
    NOT_FOUND = "not_found"


class GraspPlanMethod(TextEnum):
    """How the grasps were found: uniform sampling of the surface, ranked by the metric."""

    SAMPLING = "sampling"


@dataclass(frozen=True, kw_only=True)
class GraspPlan(SolverResult):
    """The outcome of :func:`plan_grasps`: the best grasps, best first, and the counts.

    The core of :mod:`contactmech.result`: ``status`` (:class:`GraspPlanStatus`),
    ``iterations`` the grasps sampled, ``tolerance`` the force-closure threshold; no
    residual of its own (NaN).
    """

    object: GraspObject | Solid | MeshSolid
    gripper: str
    mu: float
    metric: str
    grasps: tuple[PlannedGrasp, ...]
    sampled: int
    candidates: int
    closed: int
    tolerance: float = NOT_APPLICABLE
    residual: float = NOT_APPLICABLE
    method: GraspPlanMethod = GraspPlanMethod.SAMPLING

    @property
    def status(self) -> GraspPlanStatus:
        """``SOLVED`` when some sampled grasp is in force closure, else ``NOT_FOUND``."""
        return GraspPlanStatus.SOLVED if self.closed > 0 else GraspPlanStatus.NOT_FOUND

    @property
    def iterations(self) -> int:
        """The grasps sampled."""
        return self.sampled

    @property
    def message(self) -> str:
        """The counts in words."""
        return f"{self.closed} of {self.sampled} sampled grasps in force closure"

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object.to_dict(),
            "gripper": {"type": self.gripper, "mu": self.mu, "metric": self.metric},
            "sampled": self.sampled,
            "candidates": self.candidates,
            "force_closure": self.closed,
            "grasps": [g.to_dict() for g in self.grasps],
        }


#: Most grasps :func:`plan_grasps` samples: checked before any work (a typo must not run for
#: hours; 1e5 grasps are scored in about a minute).
MAX_SAMPLES = 100_000
#: Most contacts of a ``points`` grasp (beyond it the wrench hulls grow without purpose).
MAX_CONTACTS = 16
#: Most memory (bytes) the scoring of the sampled grasps may need, estimated first
#: (:func:`grasp_memory`).
MAX_MEMORY = 2 * 1024**3


def grasp_memory(samples: int, contacts: int, dim: int) -> int:
    """Estimated bytes to score ``samples`` grasps of ``contacts`` contacts in ``dim`` = 2 or 3:
    ``samples × contacts × (DEFAULT_EDGES + 2) × w × 8 × 4`` with ``w`` = 3 or 6 the wrench
    dimension (each contact's cone generators as wrenches, float64, about four live copies
    in the batch paths).

    >>> grasp_memory(1000, 2, 2)
    1920000
    """
    w = 3 if dim == 2 else 6
    return int(samples) * int(contacts) * (DEFAULT_EDGES + 2) * w * 8 * 4


def check_grasp_sizes(samples: int, contacts: int, dim: int, field: str = "samples") -> None:
    """Refuse sizes over :data:`MAX_SAMPLES`, :data:`MAX_CONTACTS` or :data:`MAX_MEMORY`
    before any work: :class:`InputError` naming ``field`` (or ``contacts``) and the cap."""
    samples = positive_int(samples, field)
    contacts = positive_int(contacts, "contacts")
    if samples > MAX_SAMPLES:
        raise InputError(field, samples, f"must be <= {MAX_SAMPLES:,} (checked before sampling)")
    if contacts > MAX_CONTACTS:
        raise InputError("contacts", contacts, f"must be <= {MAX_CONTACTS} per grasp")
    need = grasp_memory(samples, contacts, dim)
    if need > MAX_MEMORY:
        raise InputError(
            field,
            samples,
            f"with {contacts} contacts would need about {need / 1024**3:.3g} GiB to score "
            f"(limit {MAX_MEMORY / 1024**3:g} GiB); sample fewer",
        )


def plan_grasps(
    obj: GraspObject | Solid | MeshSolid,
    gripper: str = "parallel-jaw",
    contacts: int = 2,
    mu: float = 0.5,
    max_width: float | None = None,
    metric: str = "ferrari_canny",
    top: int = 5,
    samples: int = 1000,
    seed: int = 0,
    pad_radius: float = PAD_RADIUS,
) -> GraspPlan:
    """Sample ``samples`` grasps, keep those in force closure, rank them by ``metric``.

    ``gripper``: ``"parallel-jaw"`` (two contacts, ``max_width`` the opening; default: no
    limit; on a solid its fingers are pads of radius ``pad_radius``, :func:`pad_torsion`) or
    ``"points"`` (``contacts`` point contacts). Ties in the metric keep the sampling
    order, so the result is a function of ``seed``. ``samples``, ``contacts`` and the memory
    they need are capped before any work (:func:`check_grasp_sizes`).
    """
    if gripper not in GRIPPERS:
        raise InputError("gripper", gripper, f"must be one of {', '.join(GRIPPERS)}")
    if metric not in METRICS:
        raise InputError("metric", metric, f"must be one of {', '.join(METRICS)}")
    mu = nonnegative_float(mu, "mu")
    top = positive_int(top, "top")
    rng = np.random.default_rng(positive_int(seed, "seed", low=0))
    check_grasp_sizes(samples, contacts, obj.dim)
    if gripper == "parallel-jaw":
        if contacts != 2:
            raise InputError("contacts", contacts, "a parallel-jaw gripper has 2 contacts")
        points, normals, width = sample_antipodal_grasps(obj, samples, mu, max_width, rng)
    else:
        if max_width is not None:
            raise InputError("max_width", max_width, "is for the parallel-jaw gripper only")
        points, normals = sample_point_grasps(obj, samples, contacts, rng)
        width = np.zeros(points.shape[0])
        for k in range(points.shape[1]):  # the widest pair, one contact at a time (no K² copy)
            gap = np.linalg.norm(points - points[:, k : k + 1, :], axis=2).max(axis=1)
            width = np.maximum(width, gap)
    torsion = pad_torsion(obj.dim, gripper, mu, pad_radius)
    scores = score_grasps(points, normals, mu, obj.centroid, torsion)
    closed = np.flatnonzero(scores["force_closure"])
    order = closed[np.argsort(-scores[metric][closed], kind="stable")][:top]
    pair = antipodal_mask(points, normals, mu) if points.shape[1] == 2 else None
    grasps = tuple(
        PlannedGrasp(
            rank=r + 1,
            points=points[i],
            normals=normals[i],
            width=float(width[i]),
            quality={m: float(scores[m][i]) for m in METRICS},
            force_closure=True,
            antipodal=None if pair is None else bool(pair[i]),
        )
        for r, i in enumerate(order)
    )
    return GraspPlan(
        object=obj,
        gripper=gripper,
        mu=mu,
        metric=metric,
        grasps=grasps,
        sampled=int(samples),
        candidates=int(points.shape[0]),
        closed=int(closed.size),
        tolerance=DEFAULT_TOLERANCES.closure,
    )


#: :func:`plan_grasps` under the ``plan_<problem>`` name every planner of the plan-problem
#: registry has (:data:`~contactmech.files.plan_problems.PLAN_PROBLEMS`).
plan_grasp = plan_grasps
