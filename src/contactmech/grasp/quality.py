"""Grasp quality metrics: the Ferrari-Canny epsilon and the singular values of ``G``.

**Ferrari-Canny** (Ferrari & Canny 1992, "Planning optimal grasps"; Miller & Allen 1999,
GraspIt!). Each contact ``i`` contributes its *primitive wrenches* ``w_ij = D J_i s_ij``:
``s_ij`` the generators of its inscribed polyhedral cone (the registry
:mod:`contactmech.cone_models`), ``J_i`` its contact Jacobian about the grasp's ``center``,
``D = diag(I, lambda I)`` multiplies torques by the torque scale ``lambda``. The grasp wrench
space (GWS) is

* ``norm="L1"`` (total normal force <= 1): ``W_1 = conv( U_ij {w_ij} )``;
* ``norm="Linf"`` (each contact's normal force <= 1):
  ``W_inf = sum_i conv({0} U {w_ij}_j)`` (a Minkowski sum),

and ``epsilon`` is the radius of the largest ball about the origin inside it: the smallest
distance from the origin to a facet plane, ``epsilon = min_u max_{w in W} u . w`` over unit
``u``, and 0 when the origin is not strictly inside. ``W_1 (subset) W_inf`` (each
``conv({0} U W_i)`` contains ``0``, so the sum contains every ``w_ij``), hence
``epsilon_inf >= epsilon_1``.

Conventions (parameters with defaults):

* ``edges = 8``: edges of the 3-D cones (ignored in the plane, where two are exact);
* ``torque_scale = 1 / L`` with ``L = Grasp.characteristic_length()`` (the largest distance
  from ``center`` to a contact), so ``epsilon`` does not depend on the unit of length;
* ``edge_normalization="normal"``: every edge ``n + mu t`` has unit normal component (the
  registry's generators, ``f_n = 1``); ``"force"``: every edge has unit force
  ``|n + mu t| = 1`` (a soft contact's torsional generators ``(1, 0, 0, +-torsion)`` have unit
  force already and keep their moment);
* torques about the grasp's ``center``.

Friction coefficients at or below ``tolerances.friction`` count as 0 and those above
``tolerances.friction_cap`` as that (torsion: relative to ``L``), as in :mod:`.closure`.
``epsilon`` counts as 0 when it is at most ``tolerances.closure`` times the largest primitive
wrench. Degenerate wrench sets never reach the hull code: the rank of
the wrenches and the affine dimension of the L1 set are checked first, and a Qhull failure is
a status too.

**Singular values** (Li & Sastry 1988, "Task-oriented optimal grasping by multifingered robot
hands"): of the scaled grasp matrix ``D G`` (``(w, K)``, every contact-frame column): its
smallest singular value, the volume ``V_w prod_i sigma_i`` of the ellipsoid
``{D G f : |f| <= 1}`` (``V_w`` the volume of the unit ``w``-ball; 0 when rank-deficient)
and the isotropy ``sigma_min / sigma_max``.

**Reading d* beside these.** :mod:`.closure`'s ``d_star`` is the margin of the closure LP (the
smallest generator weight of an internal force), a certificate of force closure whose scale depends
on the LP's normalisation, not a quality; ``epsilon`` is the quality (the worst-case wrench the
grasp resists per unit of total normal force).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from contactmech.cone_models import cone_model
from contactmech.errors import InputError
from contactmech.friction import DEFAULT_EDGES
from contactmech.grasp.closure import force_closure
from contactmech.grasp.matrix import grasp_matrix, matrix_rank
from contactmech.grasp.model import Grasp, cone_edges
from contactmech.result import SolverResult, Status, TextEnum
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import finite_array, positive_float

__all__ = [
    "EDGE_NORMALIZATIONS",
    "NORMS",
    "FerrariCannyResult",
    "GraspQuality",
    "QualityMethod",
    "QualityStatus",
    "ferrari_canny",
    "ferrari_canny_from_wrenches",
    "grasp_quality",
    "isotropy",
    "min_singular_value",
    "primitive_wrenches",
    "wrench_ellipsoid_volume",
]

#: The grasp-wrench-space norms ``ferrari_canny`` accepts.
NORMS: tuple[str, ...] = ("L1", "Linf")
#: The edge normalisations: unit normal component, or unit force.
EDGE_NORMALIZATIONS: tuple[str, ...] = ("normal", "force")

_RECHECK = 1e-8  # relative mismatch of the support re-check that downgrades an answer


class QualityStatus(Status):
    """Why ``epsilon`` has its value; every member but ``HULL_FAILED`` is a trustworthy
    answer (``success``), a zero epsilon included."""

    INSIDE = "inside"  # the origin is strictly inside: epsilon > 0
    ORIGIN_OUTSIDE = "origin_outside"  # the origin is on or outside the boundary
    RANK_DEFICIENT = "rank_deficient"  # the wrenches span fewer than w dimensions
    FLAT = "flat_wrench_set"  # full span but the L1 hull is flat (misses the origin)
    HULL_FAILED = "hull_failed"  # Qhull's answer failed its re-check

    __answers__ = frozenset({"INSIDE", "ORIGIN_OUTSIDE", "FLAT"})


class QualityMethod(TextEnum):
    """What decided epsilon: the rank test alone, or the convex hull (Qhull)."""

    RANK = "rank"
    HULL = "qhull"


@dataclass(frozen=True, eq=False, kw_only=True)
class FerrariCannyResult(SolverResult):
    """The Ferrari-Canny epsilon of a grasp and what decided it.

    Attributes
    ----------
    epsilon:
        Radius of the largest origin-centred ball inside the GWS (0 unless ``INSIDE``).
    status, message:
        Why (see :class:`QualityStatus`), in words.
    norm:
        ``"L1"`` or ``"Linf"``.
    wrenches:
        ``(K, w)`` primitive wrenches, one per row, torques multiplied by ``torque_scale``.
    wrench_contacts:
        ``(K,)`` the contact of each wrench (``None`` for :func:`ferrari_canny_from_wrenches`).
    facet_normal:
        ``(w,)`` unit outward normal ``u`` of the deciding facet (the GWS lies in
        ``u . x <= epsilon``); ``None`` when no hull was built.
    facet_wrenches:
        Rows of ``wrenches`` on that facet (L1), or attaining each contact's positive support
        in ``u`` (Linf: the facet's vertices are their sums).
    torque_scale, edges, edge_normalization:
        The conventions used.
    rank:
        Rank of the wrenches (``tolerances.rank``), ``w`` needed.
    iterations:
        Facets of the hull examined (0 when no hull was built).
    residual:
        ``|h(u) - epsilon| / max|w|`` with ``h`` the support function of the GWS recomputed
        from the wrenches: the re-check of the hull's answer.
    tolerance:
        ``epsilon`` at or below this (absolute) counts as 0.
    """

    epsilon: float
    status: QualityStatus
    message: str
    norm: str
    wrenches: np.ndarray
    wrench_contacts: np.ndarray | None
    facet_normal: np.ndarray | None
    facet_wrenches: tuple[int, ...]
    torque_scale: float
    edges: int
    edge_normalization: str
    rank: int
    iterations: int
    residual: float
    tolerance: float

    @property
    def method(self) -> QualityMethod:
        """``HULL`` when a hull was built and decided, ``RANK`` when the rank test did."""
        return (
            QualityMethod.RANK
            if self.status is QualityStatus.RANK_DEFICIENT
            else (QualityMethod.HULL)
        )


def _choice(value: Any, field: str, options: tuple[str, ...]) -> str:
    for option in options:
        if isinstance(value, str) and value.lower() == option.lower():
            return option
    raise InputError(field, value, f"must be one of {', '.join(options)}")


def _torque_scale(grasp: Grasp, torque_scale: Any) -> float:
    if torque_scale is None:
        return 1.0 / grasp.characteristic_length()
    return positive_float(torque_scale, "torque_scale")


def _scale_torques(matrix: np.ndarray, lam: float) -> np.ndarray:
    """``D M``: rows 2 (planar) or 3..5 (spatial) of a ``(w, m)`` matrix times ``lam``."""
    out = np.array(matrix, dtype=float)
    out[(2 if out.shape[0] == 3 else 3) :] *= lam
    return out


def primitive_wrenches(
    grasp: Grasp,
    edges: int = DEFAULT_EDGES,
    torque_scale: float | None = None,
    edge_normalization: str = "normal",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> tuple[np.ndarray, np.ndarray, float]:
    """The primitive wrenches ``w_ij = D J_i s_ij`` (rows), their contacts and ``lambda``.

    Returns ``(W, contacts, lambda)``: ``W`` ``(K, w)``, ``contacts`` ``(K,)`` int.

    >>> from contactmech import Contact
    >>> g = Grasp([Contact([0, 1], [0, -1], mu=0.5), Contact([0, -1], [0, 1], mu=0.5)])
    >>> W, owner, lam = primitive_wrenches(g)
    >>> W, owner.tolist(), lam
    (array([[ 0.5, -1. , -0.5],
           [-0.5, -1. ,  0.5],
           [-0.5,  1. , -0.5],
           [ 0.5,  1. ,  0.5]]), [0, 0, 1, 1], 1.0)
    """
    n_edges = cone_edges(edges)
    normalization = _choice(edge_normalization, "edge_normalization", EDGE_NORMALIZATIONS)
    lam = _torque_scale(grasp, torque_scale)
    length = grasp.characteristic_length()
    blocks, owners = [], []
    for i, c in enumerate(grasp.contacts):
        spec = cone_model(c.model)
        mu = float(tolerances.effective_mu(c.mu)) if spec.friction else 0.0
        torsion = float(tolerances.effective_torsion(c.torsion, length)) if spec.torsional else 0.0
        gens = spec.generators(mu, torsion, c.dim, n_edges)
        if normalization == "force":
            forces = gens[: 1 + spec.tangential(c.dim)]
            gens = gens / np.linalg.norm(forces, axis=0, keepdims=True)
        blocks.append(_scale_torques(c.jacobian(grasp.center) @ gens, lam).T)
        owners.append(np.full(gens.shape[1], i))
    return np.vstack(blocks) + 0.0, np.concatenate(owners), lam


@dataclass(frozen=True)
class _Answer:
    epsilon: float
    status: QualityStatus
    message: str
    facet_normal: np.ndarray | None
    facet_wrenches: tuple[int, ...]
    rank: int
    iterations: int
    residual: float
    tolerance: float


def _support(W: np.ndarray, groups: np.ndarray | None, u: np.ndarray) -> tuple[float, np.ndarray]:
    """Support ``h(u)`` of the GWS and the mask of the wrenches that attain it.

    L1 (``groups is None``): ``max_k u . w_k``. Linf: ``sum_i max(0, max_{k in i} u . w_k)``.
    """
    dots = W @ u
    scale = float(np.abs(W).max()) if W.size else 1.0
    near = 1e-9 * max(scale, 1e-300)
    if groups is None:
        top = float(dots.max())
        return top, dots >= top - near
    total = 0.0
    mask = np.zeros(dots.shape, dtype=bool)
    for g in np.unique(groups):
        members = groups == g
        top = float(dots[members].max())
        if top > near:
            total += top
            mask |= members & (dots >= top - near)
    return total, mask


def _minkowski_points(W: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """Candidate vertices of ``sum_i conv({0} U W_i)``, pruned to hull vertices as it grows."""
    points = np.zeros((1, W.shape[1]))
    for g in np.unique(groups):
        block = np.vstack([np.zeros((1, W.shape[1])), W[groups == g]])
        points = (points[:, None, :] + block[None, :, :]).reshape(-1, W.shape[1])
        points = np.unique(points, axis=0)
        if points.shape[0] > W.shape[1] + 1:
            try:
                points = points[ConvexHull(points).vertices]
            except QhullError:  # a lower-dimensional partial sum: keep every point
                pass
    return points


def _epsilon(
    W: np.ndarray, groups: np.ndarray | None, tol: Tolerances, hull_points: np.ndarray
) -> _Answer:
    """``epsilon`` of the GWS whose hull has vertices among ``hull_points``."""
    w = W.shape[1]
    scale = float(np.linalg.norm(W, axis=1).max())
    threshold = tol.closure * scale
    rank = matrix_rank(W.T, tol.rank)

    def zero(status: QualityStatus, message: str, **more: Any) -> _Answer:
        fields: dict[str, Any] = dict(facet_normal=None, facet_wrenches=(), iterations=0)
        fields.update(more)
        return _Answer(0.0, status, message, rank=rank, residual=0.0, tolerance=threshold, **fields)

    if rank < w:
        return zero(
            QualityStatus.RANK_DEFICIENT,
            f"the primitive wrenches span {rank} < {w} dimensions (rank-deficient G, "
            "e.g. coincident or too few contacts): the origin is not strictly inside",
        )
    if groups is None:
        affine = matrix_rank((W[1:] - W[0]).T, tol.rank) if W.shape[0] > 1 else 0
        if affine < w:
            return zero(
                QualityStatus.FLAT,
                f"the primitive wrenches lie in a {affine}-dimensional plane that misses "
                "the origin",
            )
    try:
        hull = ConvexHull(hull_points)
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "error"
        return zero(QualityStatus.FLAT, f"the wrench set is flat to rounding (Qhull: {first})")
    offsets = -hull.equations[:, -1]
    j = int(np.argmin(offsets))
    u = hull.equations[j, :-1] / np.linalg.norm(hull.equations[j, :-1])
    distance = float(offsets[j])
    h, mask = _support(W, groups, u)
    residual = abs(h - distance) / scale
    facet = tuple(int(k) for k in np.flatnonzero(mask))
    common = dict(facet_normal=u, facet_wrenches=facet, iterations=len(offsets))
    if residual > _RECHECK:
        return _Answer(
            0.0,
            QualityStatus.HULL_FAILED,
            f"the hull's nearest facet failed its re-check (support mismatch {residual:.2g})",
            rank=rank,
            residual=residual,
            tolerance=threshold,
            **common,
        )
    if distance <= threshold:
        message = (
            f"the origin is not strictly inside the grasp wrench space (nearest facet at "
            f"{distance:.3g} <= {threshold:.3g}): no force closure"
        )
        status, eps = QualityStatus.ORIGIN_OUTSIDE, 0.0
    else:
        status, eps = QualityStatus.INSIDE, distance
        message = f"epsilon = {distance:.6g}: nearest of {len(offsets)} facets"
    return _Answer(
        eps, status, message, rank=rank, residual=residual, tolerance=threshold, **common
    )


def _hull_answer(W: np.ndarray, owner: np.ndarray | None, norm: str, tol: Tolerances) -> _Answer:
    """``epsilon`` of the primitive wrenches ``W`` (``(K, w)``) in ``norm``.

    The origin is strictly inside either GWS iff the wrenches positively span R^w, so the L1
    answer decides Linf's status; only then is the (costly, in 6-D) Minkowski sum built.
    """
    l1 = _epsilon(W, None, tol, W)
    if norm == "L1" or l1.status is QualityStatus.RANK_DEFICIENT:
        return l1
    assert owner is not None
    if l1.status is not QualityStatus.INSIDE:
        status = QualityStatus.ORIGIN_OUTSIDE if l1.status is QualityStatus.FLAT else l1.status
        return dataclasses.replace(l1, status=status, message=l1.message + " (decided on L1)")
    return _epsilon(W, owner, tol, _minkowski_points(W, owner))


def ferrari_canny(
    grasp: Grasp,
    norm: str = "L1",
    edges: int = DEFAULT_EDGES,
    torque_scale: float | None = None,
    edge_normalization: str = "normal",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> FerrariCannyResult:
    """The Ferrari-Canny ``epsilon`` of ``grasp`` (see the module docstring for the GWS).

    Parameters
    ----------
    grasp:
        Hard, soft (with ``torsion``), soft-elliptic or frictionless contacts, planar or
        spatial; torques about ``grasp.center``.
    norm:
        ``"L1"`` (total normal force <= 1) or ``"Linf"`` (each normal force <= 1).
    edges:
        Edges of the 3-D polyhedral cones (>= 3; ignored in the plane).
    torque_scale:
        ``lambda``, torques multiplied by it; default ``1 / grasp.characteristic_length()``.
    edge_normalization:
        ``"normal"`` (edges ``n + mu t``) or ``"force"`` (edges of unit length).

    Four frictionless contacts on the square ``[-1, 1]^2`` (tests/grasp/test_quality.py):
    ``epsilon = h / sqrt(1 + 4 h^2)`` with ``h = lambda / 2``.

    >>> from contactmech import Contact
    >>> square = Grasp([Contact([1, .5], [-1, 0], model="frictionless"),
    ...                 Contact([-1, -.5], [1, 0], model="frictionless"),
    ...                 Contact([.5, 1], [0, -1], model="frictionless"),
    ...                 Contact([-.5, -1], [0, 1], model="frictionless")])
    >>> r = ferrari_canny(square, torque_scale=1.0)
    >>> round(r.epsilon, 12), round(0.5 / 2.0**0.5, 12), r.status.value
    (0.353553390593, 0.353553390593, 'inside')
    >>> ferrari_canny(square.with_contacts(square.contacts[:3])).status.value  # a triangle
    'flat_wrench_set'
    """
    which = _choice(norm, "norm", NORMS)
    W, owner, lam = primitive_wrenches(grasp, edges, torque_scale, edge_normalization, tolerances)
    answer = _hull_answer(W, owner, which, tolerances)
    return _result(answer, which, W, owner, lam, int(edges), edge_normalization)


def _result(
    a: _Answer,
    norm: str,
    W: np.ndarray,
    owner: np.ndarray | None,
    lam: float,
    edges: int,
    normalization: str,
) -> FerrariCannyResult:
    for arr in (W, owner, a.facet_normal):
        if arr is not None:
            arr.setflags(write=False)
    return FerrariCannyResult(
        epsilon=a.epsilon,
        status=a.status,
        message=a.message,
        norm=norm,
        wrenches=W,
        wrench_contacts=owner,
        facet_normal=a.facet_normal,
        facet_wrenches=a.facet_wrenches,
        torque_scale=lam,
        edges=edges,
        edge_normalization=_choice(normalization, "edge_normalization", EDGE_NORMALIZATIONS),
        rank=a.rank,
        iterations=a.iterations,
        residual=a.residual,
        tolerance=a.tolerance,
    )


def ferrari_canny_from_wrenches(
    wrenches: Any, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> FerrariCannyResult:
    """The L1 ``epsilon`` of given primitive wrenches, ``(K, 3)`` or ``(K, 6)`` (one per row).

    The wrenches are taken as given (``torque_scale`` 1: scale torques yourself).

    >>> r = ferrari_canny_from_wrenches([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0],
    ...                                  [0, 0, 1], [0, 0, -1]])
    >>> round(r.epsilon, 12), r.status.value    # the octahedron: 1 / sqrt(3)
    (0.57735026919, 'inside')
    """
    W = finite_array(wrenches, "wrenches", shape=(None, None)).copy()
    if W.shape[1] not in (3, 6) or W.shape[0] < 1:
        raise InputError("wrenches", f"shape {W.shape}", "must have shape (K, 3) or (K, 6)")
    if not np.any(W):
        raise InputError("wrenches", "all zero", "needs at least one nonzero wrench")
    answer = _hull_answer(W, None, "L1", tolerances)
    return _result(answer, "L1", W, None, 1.0, 0, "normal")


def _singular_values(grasp: Grasp, torque_scale: float | None) -> np.ndarray:
    """Singular values of ``D G`` (``w`` of them, zeros appended when ``K < w``)."""
    G = _scale_torques(grasp_matrix(grasp), _torque_scale(grasp, torque_scale))
    s = np.linalg.svd(G, compute_uv=False)
    return np.concatenate([s, np.zeros(G.shape[0] - s.size)])


def min_singular_value(grasp: Grasp, torque_scale: float | None = None) -> float:
    """``sigma_min(D G)``: the smallest wrench gain over unit contact forces (Li & Sastry).

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> round(min_singular_value(pinch), 12)   # D G D G^T = 2 I (lambda = 1): sigma = sqrt 2
    1.414213562373
    """
    return float(_singular_values(grasp, torque_scale).min())


def wrench_ellipsoid_volume(grasp: Grasp, torque_scale: float | None = None) -> float:
    """Volume ``V_w prod sigma_i`` of ``{D G f : |f| <= 1}``, ``V_w = pi^(w/2) / Gamma(w/2 + 1)``.

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> round(wrench_ellipsoid_volume(pinch) / (4 * np.pi / 3), 12)   # 2^(3/2)
    2.828427124746
    """
    s = _singular_values(grasp, torque_scale)
    w = s.size
    ball = math.pi ** (w / 2) / math.gamma(w / 2 + 1)
    return float(ball * np.prod(s))


def isotropy(grasp: Grasp, torque_scale: float | None = None) -> float:
    """``sigma_min(D G) / sigma_max(D G)`` in ``[0, 1]`` (1: every wrench equally easy).

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> isotropy(pinch)   # D G D G^T = 2 I
    1.0
    """
    s = _singular_values(grasp, torque_scale)
    return float(s.min() / s.max())


@dataclass(frozen=True, eq=False, kw_only=True)
class GraspQuality:
    """Every metric of one grasp (:func:`grasp_quality`); ``epsilon`` is
    ``ferrari_canny.epsilon``, ``d_star`` and ``force_closure`` the LP2 answer of
    :mod:`.closure`."""

    epsilon: float
    ferrari_canny: FerrariCannyResult
    min_singular_value: float
    wrench_ellipsoid_volume: float
    isotropy: float
    d_star: float
    force_closure: bool
    torque_scale: float

    def to_dict(self) -> dict[str, Any]:
        """Plain numbers for JSON output."""
        fc = self.ferrari_canny
        return {
            "ferrari_canny": self.epsilon,
            "ferrari_canny_status": fc.status.value,
            "norm": fc.norm,
            "min_singular": self.min_singular_value,
            "wrench_ellipsoid_volume": self.wrench_ellipsoid_volume,
            "isotropy": self.isotropy,
            "d_star": self.d_star,
            "force_closure": self.force_closure,
            "torque_scale": self.torque_scale,
        }


def grasp_quality(
    grasp: Grasp,
    norm: str = "L1",
    edges: int = DEFAULT_EDGES,
    torque_scale: float | None = None,
    edge_normalization: str = "normal",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> GraspQuality:
    """All metrics: Ferrari-Canny, the singular-value metrics and :mod:`.closure`'s ``d_star``.

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> q = grasp_quality(pinch)   # the GWS is the tetrahedron (+-1, +-.5, -+.5), (+-1, -+.5, +-.5)
    >>> round(q.epsilon, 12), q.force_closure, round(q.d_star, 9)
    (0.333333333333, True, 0.5)
    """
    fc = ferrari_canny(grasp, norm, edges, torque_scale, edge_normalization, tolerances)
    closure = force_closure(grasp, edges=edges, tolerances=tolerances)
    return GraspQuality(
        epsilon=fc.epsilon,
        ferrari_canny=fc,
        min_singular_value=min_singular_value(grasp, torque_scale),
        wrench_ellipsoid_volume=wrench_ellipsoid_volume(grasp, torque_scale),
        isotropy=isotropy(grasp, torque_scale),
        d_star=closure.d_star,
        force_closure=closure.closed,
        torque_scale=fc.torque_scale,
    )
