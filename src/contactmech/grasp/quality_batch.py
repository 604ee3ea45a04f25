"""Batched Ferrari-Canny epsilon over ``(B, N, d)`` arrays (:mod:`.quality` grasp by grasp).

:func:`ferrari_canny_batch` gives, grasp by grasp, the answer of
:func:`~contactmech.grasp.quality.ferrari_canny` on the same contacts: the same
conventions (edges, torque scale ``1 / L``, edge normalisation, torques about the centre),
the same statuses and tolerances. Inputs are checked and converted chunk by chunk with the
helpers of :mod:`contactmech.grasp.batch`. Planar L1 grasps (hard or frictionless) go
through the compiled closed form of :mod:`contactmech.grasp.quality_kernels` (no Qhull);
the others through the per-grasp hull code of :mod:`contactmech.grasp.quality` on wrenches
built for the whole chunk in one numpy pass. numba is imported on the first call only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from contactmech.cone_models import ContactModel
from contactmech.errors import InputError
from contactmech.friction import DEFAULT_EDGES
from contactmech.grasp.model import cone_edges
from contactmech.grasp.quality import (
    EDGE_NORMALIZATIONS,
    NORMS,
    QualityStatus,
    _choice,
    _hull_answer,
)
from contactmech.result import NOT_APPLICABLE, BatchSolverResult
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import positive_float

__all__ = [
    "BATCH_QUALITY_METHODS",
    "BATCH_QUALITY_STATUSES",
    "BatchQualityResult",
    "ferrari_canny_batch",
]


#: Status code ``i`` of a batch result means ``BATCH_QUALITY_STATUSES[i]``.
BATCH_QUALITY_STATUSES: tuple[QualityStatus, ...] = (
    QualityStatus.INSIDE,
    QualityStatus.ORIGIN_OUTSIDE,
    QualityStatus.RANK_DEFICIENT,
    QualityStatus.FLAT,
    QualityStatus.HULL_FAILED,
)
#: Method code ``i`` of a batch result means ``BATCH_QUALITY_METHODS[i]``.
BATCH_QUALITY_METHODS: tuple[str, ...] = ("closed_form", "qhull")


@dataclass(frozen=True, eq=False, kw_only=True)
class BatchQualityResult(BatchSolverResult):
    """Ferrari-Canny epsilon of ``B`` grasps; arrays are read-only.

    ``epsilon`` ``(B,)``; ``status`` ``(B,)`` int8, ``BATCH_QUALITY_STATUSES[code]``;
    ``facet_normal`` ``(B, w)`` (zeros where no facet was found); ``torque_scale`` ``(B,)``;
    ``method`` ``(B,)`` int8, ``BATCH_QUALITY_METHODS[code]`` (the compiled planar L1 closed
    form or the per-grasp Qhull path); ``norm``, ``edges``, ``edge_normalization``.
    """

    epsilon: np.ndarray
    status: np.ndarray
    facet_normal: np.ndarray
    torque_scale: np.ndarray
    method: np.ndarray
    norm: str
    edges: int
    edge_normalization: str

    def __len__(self) -> int:
        return int(self.epsilon.shape[0])

    STATUSES: ClassVar[tuple[QualityStatus, ...]] = BATCH_QUALITY_STATUSES
    """The batch core of :mod:`contactmech.result`: ``success`` per grasp is
    ``QualityStatus.success`` of its code, ``message`` the tally; the closed form and Qhull
    are not iterative (``iterations`` 0) and have no re-check or threshold of their own
    (``residual``, ``tolerance`` NaN)."""

    @property
    def iterations(self) -> np.ndarray:  # type: ignore[override]
        """``(B,)`` zeros: no iterative solver ran."""
        return np.zeros(len(self), dtype=np.int32)

    @property
    def residual(self) -> np.ndarray:  # type: ignore[override]
        """``(B,)`` NaN: no re-check of its own."""
        return np.full(len(self), NOT_APPLICABLE)

    @property
    def tolerance(self) -> float:
        """NaN: no threshold of its own."""
        return NOT_APPLICABLE

    def statuses(self) -> list[QualityStatus]:
        """The status of every grasp as a :class:`QualityStatus`."""
        return [BATCH_QUALITY_STATUSES[int(c)] for c in self.status]


def ferrari_canny_batch(
    points: Any,
    normals: Any,
    mu: Any,
    model: ContactModel | str = "hard",
    edges: int = DEFAULT_EDGES,
    torsion: Any = None,
    center: Any = None,
    norm: str = "L1",
    torque_scale: float | None = None,
    edge_normalization: str = "normal",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> BatchQualityResult:
    """:func:`ferrari_canny` of ``B`` grasps given as arrays, same conventions and answers.

    ``points``, ``normals``: ``(B, N, d)``; ``mu``, ``torsion`` (soft only): scalars or
    ``(B, N)``; ``model``: ``"hard"``, ``"frictionless"`` or ``"soft"`` for every contact;
    ``center``: ``(d,)`` or ``(B, d)`` (default the origin); ``torque_scale``: default
    ``1 / L`` per grasp (``L`` the largest distance from the centre to a contact). Planar L1
    grasps go through the compiled closed form (:mod:`.quality_kernels`), the others through
    the per-grasp Qhull path on wrenches built in one numpy pass.

    >>> square = [[[1, .5], [-1, -.5], [.5, 1], [-.5, -1]]]
    >>> inward = [[[-1, 0], [1, 0], [0, -1], [0, 1]]]
    >>> r = ferrari_canny_batch(square, inward, None, model="frictionless", torque_scale=1.0)
    >>> r.epsilon.round(12).tolist(), [s.value for s in r.statuses()]
    ([0.353553390593], ['inside'])
    """
    from contactmech.grasp import batch as _b
    from contactmech.grasp.quality_kernels import (
        batch_wrenches,
        planar_l1_kernel,
        planar_wrenches,
    )

    where = "ferrari_canny_batch"
    kind = ContactModel.parse(model, where)
    spec = _b.batch_cone(kind, where)
    which = _choice(norm, "norm", NORMS)
    normalization = _choice(edge_normalization, "edge_normalization", EDGE_NORMALIZATIONS)
    n_edges = cone_edges(edges)
    pts, nrm = _b._geometry(points, normals, where)
    batch, n, dim = pts.shape
    if spec.spatial_only and dim == 2:
        raise InputError("model", kind.value, f"{kind.value} contacts are spatial only", where)
    if mu is None and spec.friction:
        raise InputError("mu", mu, f"is required for {kind.value} contacts", where)
    mu_in = _b._coefficients(0.0 if mu is None else mu, "mu", batch, n, where, strict=False)
    soft = spec.torsional
    if (torsion is None) == soft:
        raise InputError(
            "torsion", torsion, "is required for soft contacts, and only for them", where
        )
    tor_in = _b._coefficients(torsion if soft else 0.0, "torsion", batch, n, where, strict=soft)
    lam_given = None if torque_scale is None else positive_float(torque_scale, "torque_scale")
    cen = _b._center(center, batch, dim)
    tol = tolerances
    gens = _b._generator_templates(kind, dim, n_edges)
    eps, status = np.zeros(batch), np.zeros(batch, dtype=np.int8)
    normal, lam = np.zeros((batch, 3 if dim == 2 else 6)), np.zeros(batch)
    closed_form = dim == 2 and which == "L1"
    for start in range(0, batch, _b.CHUNK):
        stop = min(start + _b.CHUNK, batch)
        p = _b._checked_chunk(pts, "points", start, stop, tol, nonzero=False)
        q = _b._checked_chunk(nrm, "normals", start, stop, tol, nonzero=True)
        q = q / np.linalg.norm(q, axis=2, keepdims=True)
        m = _b._coefficient_chunk(mu_in, "mu", start, stop, n, strict=False)
        t = _b._coefficient_chunk(tor_in, "torsion", start, stop, n, strict=soft)
        if cen is None or cen.ndim == 1:
            c = np.zeros((stop - start, dim)) + (0.0 if cen is None else cen)
        else:
            c = _b._checked_chunk(cen[:, None, :], "center", start, stop, tol, nonzero=False)
            c = np.ascontiguousarray(c[:, 0])
        length = np.linalg.norm(p - c[:, None, :], axis=2).max(axis=1)
        length = np.where(length > 0, length, 1.0)
        lam[start:stop] = 1.0 / length if lam_given is None else lam_given
        m = tol.effective_mu(m) if spec.friction else np.zeros_like(m)
        t = tol.effective_torsion(t, length[:, None])
        force = normalization == "force"
        if closed_form:
            W = np.empty((stop - start, n * (2 if spec.friction else 1), 3))
            planar_wrenches(p, q, m, c, lam[start:stop], spec.friction, force, W)
            planar_l1_kernel(
                W, tol.rank, tol.closure, eps[start:stop], status[start:stop], normal[start:stop]
            )
            continue
        W = batch_wrenches(p, q, m, t, c, lam[start:stop], gens, kind, force)
        owner = np.repeat(np.arange(n), W.shape[1] // n)
        for k in range(stop - start):
            a = _hull_answer(W[k], owner, which, tol)
            eps[start + k] = a.epsilon
            status[start + k] = BATCH_QUALITY_STATUSES.index(a.status)
            if a.facet_normal is not None:
                normal[start + k] = a.facet_normal
    method = np.full(batch, 0 if closed_form else 1, dtype=np.int8)
    for arr in (eps, status, normal, lam, method):
        arr.setflags(write=False)
    return BatchQualityResult(
        epsilon=eps,
        status=status,
        facet_normal=normal,
        torque_scale=lam,
        method=method,
        norm=which,
        edges=n_edges,
        edge_normalization=normalization,
    )
