"""Batched form and force closure: millions of grasps through one compiled kernel (notes
§2.2.2–2.2.3).

:func:`force_closure_batch` and :func:`form_closure_batch` decide ``B`` grasps of ``N``
contacts each, given as arrays ``(B, N, d)``, with the verdicts of
:func:`~contactmech.grasp.closure.force_closure` and
:func:`~contactmech.grasp.closure.form_closure`: the same scale-free normalisation (lever
arms about the contacts' centroid divided by the characteristic length), the same rank test,
the same LP (LP2 in generator form, LP1 for form closure) with the same meaning of ``d*`` and
the same tolerances. The LP is solved by a small dense simplex compiled with numba
(:mod:`contactmech.grasp.batch_kernels`) instead of one HiGHS call per grasp. The rare grasp
whose simplex answer fails its re-check (badly scaled cones, e.g. ``mu`` of 1e6) is handed to
:mod:`.closure` itself, so it gets its verdict too (``method`` code 2).

Grasps stream through in chunks of :data:`CHUNK` grasps: besides the results (24 bytes per
grasp) the working memory does not grow with ``B``. A progress bar appears on stderr when a
batch runs longer than about a second (only on a terminal; ``progress=False`` turns it off,
``progress=True`` shows it from the start).

Status codes (``BatchClosureResult.status``) map to :class:`ClosureStatus` through
:data:`BATCH_STATUSES`: ``0`` closed, ``1`` rank deficient, ``2`` no internal force,
``3`` solver failed. ``BatchClosureResult.method`` codes are those of :data:`BATCH_METHODS`:
``0`` the rank test decided, ``1`` the compiled simplex, ``2`` the HiGHS path of :mod:`.closure`.

>>> import numpy as np
>>> points = np.array([[[-1.0, 0.0], [1.0, 0.0]], [[-1.0, 0.0], [1.0, 1.5]]])
>>> normals = np.array([[[1.0, 0.0], [-1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]]])
>>> r = force_closure_batch(points, normals, mu=0.5)
>>> r.closed.tolist(), r.d_star.round(9).tolist(), r.status.tolist()
([True, False], [0.5, 0.0], [0, 2])
>>> [s.value for s in r.statuses()]
['closed', 'no_internal_force']
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from contactmech.cone_models import ConeModel, batch_models, cone_model
from contactmech.contact import Contact, ContactModel
from contactmech.errors import InputError
from contactmech.friction import DEFAULT_EDGES, cone_generators
from contactmech.grasp.closure import (
    ClosureMethod,
    ClosureResult,
    ClosureStatus,
    force_closure,
    form_closure,
)
from contactmech.grasp.model import Grasp
from contactmech.progress import Progress
from contactmech.result import BatchSolverResult
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import MAX_MAGNITUDE, finite_float, positive_int

__all__ = [
    "BATCH_METHODS",
    "BATCH_STATUSES",
    "CHUNK",
    "BatchClosureResult",
    "force_closure_batch",
    "form_closure_batch",
]

#: Status code ``i`` of a batch result means ``BATCH_STATUSES[i]``.
BATCH_STATUSES: tuple[ClosureStatus, ...] = (
    ClosureStatus.CLOSED,
    ClosureStatus.RANK_DEFICIENT,
    ClosureStatus.NO_INTERNAL_FORCE,
    ClosureStatus.SOLVER_FAILED,
)

#: Method code ``i`` of a batch result means ``BATCH_METHODS[i]`` (:mod:`.closure`'s ``method``
#: names, with the compiled simplex as ``"simplex"``).
BATCH_METHODS: tuple[ClosureMethod, ...] = (
    ClosureMethod.RANK,
    ClosureMethod.SIMPLEX,
    ClosureMethod.LP,
)

#: Grasps per chunk: each chunk is converted, checked and decided on its own.
CHUNK = 16384

_SHOW_AFTER = 1.0  # seconds before an automatic progress bar appears


@dataclass(frozen=True, eq=False, kw_only=True)
class BatchClosureResult(BatchSolverResult):
    """Verdicts of a batch of closure tests; every array has length ``B`` (read-only).

    Attributes
    ----------
    closed:
        ``(B,)`` bool: the verdict, never ``True`` unless the answer re-checked.
    d_star:
        ``(B,)`` float64: the LP optimum, as ``ClosureResult.d_star`` (0 when the rank test
        decided or the solver failed).
    rank:
        ``(B,)`` int8: rank of the transmitted columns of ``G`` (force) or of ``G_n`` (form).
    status:
        ``(B,)`` int8 codes, ``BATCH_STATUSES[code]`` is the :class:`ClosureStatus`.
    method:
        ``(B,)`` int8: what decided, ``BATCH_METHODS[code]``: the rank test, the compiled
        simplex, or (for grasps whose simplex answer failed its re-check) the LP of :mod:`.closure`.
    iterations:
        ``(B,)`` int32: simplex pivots or HiGHS iterations (0 when the rank test decided).
    residual:
        ``(B,)`` float64: ``|W p|_inf / max(1, |W|_max |p|_max)`` of the LP answer, re-checked.
    test:
        ``"force"`` or ``"form"``.
    required_rank:
        3 (planar) or 6 (spatial).
    tolerance, rank_tolerance:
        The thresholds used: ``d*`` counts as positive when ``> tolerance``.
    """

    closed: np.ndarray
    d_star: np.ndarray
    rank: np.ndarray
    status: np.ndarray
    method: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    test: str
    required_rank: int
    tolerance: float
    rank_tolerance: float

    STATUSES: ClassVar[tuple[ClosureStatus, ...]] = BATCH_STATUSES
    """The batch core of :mod:`contactmech.result` (``success`` per grasp is
    ``ClosureStatus.success`` of its code; ``message`` the tally)."""

    def __len__(self) -> int:
        return int(self.closed.shape[0])

    def statuses(self) -> list[ClosureStatus]:
        """The status of every grasp as a :class:`ClosureStatus` (a list of ``B``)."""
        return [BATCH_STATUSES[int(code)] for code in self.status]

    def counts(self) -> dict[ClosureStatus, int]:
        """How many grasps ended with each status (every status listed, zeros included)."""
        tally = np.bincount(self.status.astype(np.int64), minlength=len(BATCH_STATUSES))
        return {s: int(tally[i]) for i, s in enumerate(BATCH_STATUSES)}


def force_closure_batch(
    points: Any,
    normals: Any,
    mu: Any,
    model: ContactModel | str = "hard",
    edges: int = DEFAULT_EDGES,
    torsion: Any = None,
    center: Any = None,
    progress: bool | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> BatchClosureResult:
    """Force closure of ``B`` grasps at once: rank test on ``G``, then LP2 (generator form).

    Parameters
    ----------
    points, normals:
        ``(B, N, d)`` with ``d = 2`` or ``3``: contact points and normals (into the object,
        nonzero, normalised here).
    mu:
        Coulomb coefficient, a scalar or ``(B, N)``, ``>= 0`` (``None`` allowed only for
        ``frictionless``).
    model:
        ``"hard"``, ``"frictionless"`` or ``"soft"`` (or a :class:`ContactModel`), for every
        contact.
    edges:
        Edges of the spatial polyhedral cones (ignored in the plane, where two are exact).
    torsion:
        Soft contacts only (required then): torsional capacity length, scalar or ``(B, N)``,
        ``> 0``.
    center:
        Reference point ``(d,)`` or ``(B, d)`` (default origin, as for a ``Grasp``). Closure
        does not depend on it; it is checked and accepted for symmetry with ``Grasp``.
    progress:
        ``None``: a bar on stderr if the batch takes longer than about a second; ``True``:
        from the start; ``False``: never. Only ever shown on a terminal.
    tolerances:
        Thresholds, as for :func:`~contactmech.grasp.closure.force_closure`.

    The verdict is ``rank = 3/6`` and ``d* > tolerances.closure`` with ``d*`` the optimum of
    ``max d  s.t.  W p = 0, p >= d 1, 1^T p <= N, p >= 0`` (notes §2.2.3; ``W``: the
    generator wrenches, torque rows over the characteristic length).

    >>> import numpy as np
    >>> p = np.array([[[1.0, 0, 0], [-1, 0, 0]]])
    >>> r = force_closure_batch(p, -p, mu=0.5, model="soft", torsion=0.1)
    >>> bool(r.closed[0]), int(r.rank[0])
    (True, 6)
    """
    where = "force_closure_batch"
    kind = ContactModel.parse(model, where)
    spec = batch_cone(kind, where, "; use force_closure")
    pts, nrm = _geometry(points, normals, where)
    batch, n, dim = pts.shape
    if spec.spatial_only and dim == 2:
        raise InputError(
            "model", kind.value, f"{kind.value} contacts are spatial only (d = 3)", where
        )
    n_edges = positive_int(edges, "edges", where, low=3)
    if mu is None and spec.friction:
        raise InputError("mu", mu, f"is required for {kind.value} contacts", where)
    mu_in = _coefficients(0.0 if mu is None else mu, "mu", batch, n, where, strict=False)
    if spec.torsional:
        if torsion is None:
            raise InputError("torsion", torsion, f"is required for {kind.value} contacts", where)
        tor_in = _coefficients(torsion, "torsion", batch, n, where, strict=True)
    elif torsion is not None:
        torsional = " and ".join(m.value for m in batch_models() if cone_model(m).torsional)
        raise InputError(
            "torsion", torsion, f"is for {torsional} contacts only (model is '{kind.value}')", where
        )
    else:
        tor_in = 0.0
    return _run(pts, nrm, mu_in, tor_in, center, kind, n_edges, "force", progress, tolerances)


def form_closure_batch(
    points: Any,
    normals: Any,
    center: Any = None,
    progress: bool | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> BatchClosureResult:
    """First-order form closure of ``B`` grasps: ``rank(G_n) = 3/6`` and LP1 ``d* > 0``.

    ``points``, ``normals``: ``(B, N, d)``; ``center``: ``(d,)`` or ``(B, d)``; ``progress``
    and ``tolerances`` as for :func:`force_closure_batch`.

    >>> import numpy as np
    >>> square = [[[1, 0.5], [-1, -0.5], [-0.5, -1], [0.5, 1]]]
    >>> inward = [[[-1, 0], [1, 0], [0, 1], [0, -1]]]
    >>> r = form_closure_batch(square, inward)
    >>> bool(r.closed[0]), int(r.rank[0])
    (True, 3)
    """
    where = "form_closure_batch"
    pts, nrm = _geometry(points, normals, where)
    kind = ContactModel.FRICTIONLESS
    return _run(pts, nrm, 0.0, 0.0, center, kind, DEFAULT_EDGES, "form", progress, tolerances)


def batch_cone(kind: ContactModel, where: str = "", hint: str = "") -> ConeModel:
    """The cone model of ``kind`` if the compiled batch kernels take it (it has a
    ``batch_code``), else :class:`InputError` naming the models they take."""
    spec = cone_model(kind)
    if spec.batch_code is None:
        supported = ", ".join(m.value for m in batch_models())
        raise InputError("model", kind.value, f"the batch path supports {supported}{hint}", where)
    return spec


def _run(
    pts: np.ndarray,
    nrm: np.ndarray,
    mu: float | np.ndarray,
    tor: float | np.ndarray,
    center: Any,
    kind: ContactModel,
    edges: int,
    test: str,
    progress: bool | None,
    tol: Tolerances,
) -> BatchClosureResult:
    """Check, convert and decide chunk by chunk; assemble the read-only result."""
    from contactmech.grasp.batch_kernels import closure_kernel

    batch, n, dim = pts.shape
    cen = _center(center, batch, dim)
    d_star = np.zeros(batch)
    rank = np.zeros(batch, dtype=np.int8)
    status = np.zeros(batch, dtype=np.int8)
    method = np.zeros(batch, dtype=np.int8)
    iterations = np.zeros(batch, dtype=np.int32)
    residual = np.zeros(batch)
    meter = _Meter(batch, f"{test} closure", progress)
    base, dmu, dtor = _generator_templates(kind, dim, edges)
    model_code = batch_cone(kind).batch_code
    assert model_code is not None  # batch_cone refuses a model without one
    failed_code = BATCH_STATUSES.index(ClosureStatus.SOLVER_FAILED)
    try:
        for start in range(0, batch, CHUNK):
            stop = min(start + CHUNK, batch)
            p = _checked_chunk(pts, "points", start, stop, tol, nonzero=False)
            q = _checked_chunk(nrm, "normals", start, stop, tol, nonzero=True)
            mu_c = _coefficient_chunk(mu, "mu", start, stop, n, strict=False)
            tor_c = _coefficient_chunk(tor, "torsion", start, stop, n, strict=True)
            if cen is not None and cen.ndim == 2:
                _checked_chunk(cen[:, None, :], "center", start, stop, tol, nonzero=False)
            closure_kernel(
                p,
                q,
                mu_c,
                tor_c,
                base,
                dmu,
                dtor,
                model_code,
                float(tol.closure),
                float(tol.rank),
                float(tol.friction),
                float(tol.friction_cap),
                float(tol.zero_length),
                d_star[start:stop],
                rank[start:stop],
                status[start:stop],
                iterations[start:stop],
                residual[start:stop],
            )
            method[start:stop] = np.where(rank[start:stop] < (3 if dim == 2 else 6), 0, 1)
            for k in np.flatnonzero(status[start:stop] == failed_code):
                r = _single_grasp_closure(p[k], q[k], mu_c[k], tor_c[k], kind, edges, test, tol)
                b = start + int(k)
                d_star[b], rank[b], residual[b] = r.d_star, r.rank, r.residual
                status[b] = BATCH_STATUSES.index(r.status)
                method[b] = BATCH_METHODS.index(r.method)
                iterations[b] = r.iterations
            meter.update(stop - start)
    finally:
        meter.close()
    closed = status == 0
    for arr in (closed, d_star, rank, status, method, iterations, residual):
        arr.setflags(write=False)
    return BatchClosureResult(
        closed=closed,
        d_star=d_star,
        rank=rank,
        status=status,
        method=method,
        iterations=iterations,
        residual=residual,
        test=test,
        required_rank=3 if dim == 2 else 6,
        tolerance=tol.closure,
        rank_tolerance=tol.rank,
    )


def _single_grasp_closure(
    points: np.ndarray,
    normals: np.ndarray,
    mu: np.ndarray,
    torsion: np.ndarray,
    kind: ContactModel,
    edges: int,
    test: str,
    tol: Tolerances,
) -> ClosureResult:
    """The verdict of :mod:`.closure` on one grasp (``(N, d)`` arrays): the fallback of the
    simplex."""
    contacts = [
        Contact(points[i], normals[i], mu=float(mu[i]), model=kind, torsion=float(torsion[i]))
        for i in range(points.shape[0])
    ]
    grasp = Grasp(tuple(contacts), friction_edges=edges)
    return force_closure(grasp, tolerances=tol) if test == "force" else form_closure(grasp, tol)


def _generator_templates(
    kind: ContactModel, dim: int, edges: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(base, dmu, dtor)`` with ``cone_generators(kind, mu, tau) = base + mu dmu + tau dtor``.

    Read off :func:`~contactmech.friction.cone_generators` itself, so the batch uses the very
    generators of :mod:`.closure`; the affine form is checked at a third point.
    """

    def gen(m: float, t: float) -> np.ndarray:
        return np.asarray(cone_generators(kind, m, t, dim, edges), dtype=float)

    g11 = gen(1.0, 1.0)
    dmu = gen(2.0, 1.0) - g11
    dtor = gen(1.0, 2.0) - g11
    base = g11 - dmu - dtor
    probe = gen(0.37, 0.21)
    if not np.allclose(probe, base + 0.37 * dmu + 0.21 * dtor, rtol=0.0, atol=1e-12):
        raise NotImplementedError(f"{kind.value} cone generators are not affine in mu, torsion")
    return (np.ascontiguousarray(base), np.ascontiguousarray(dmu), np.ascontiguousarray(dtor))


def _numeric(value: Any, name: str, where: str) -> np.ndarray:
    """``value`` as a real-number array (no copy of an ndarray), else :class:`InputError`."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "must be an array of numbers", where) from None
    if arr.dtype.kind not in "iuf":
        raise InputError(name, value, f"must be an array of numbers (dtype {arr.dtype})", where)
    return arr


def _geometry(points: Any, normals: Any, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Shape checks of ``points`` and ``normals``; values are checked chunk by chunk."""
    pts = _numeric(points, "points", where)
    nrm = _numeric(normals, "normals", where)
    if pts.ndim != 3 or pts.shape[2] not in (2, 3) or pts.shape[1] < 1:
        raise InputError(
            "points", f"shape {pts.shape}", "must have shape (B, N, d), N >= 1, d = 2 or 3", where
        )
    if nrm.shape != pts.shape:
        raise InputError(
            "normals", f"shape {nrm.shape}", f"must have the shape of points {pts.shape}", where
        )
    return pts, nrm


def _coefficients(
    value: Any, name: str, batch: int, n: int, where: str, strict: bool
) -> float | np.ndarray:
    """A scalar coefficient (checked now) or a ``(B, N)`` array (checked by chunk)."""
    arr = _numeric(value, name, where)
    if arr.ndim == 0:
        return finite_float(arr.item(), name, where, low=0.0, strict=strict)
    if arr.shape != (batch, n):
        raise InputError(
            name, f"shape {arr.shape}", f"must be a number or have shape (B, N) = {(batch, n)}"
        )
    return arr


def _center(center: Any, batch: int, dim: int) -> np.ndarray | None:
    if center is None:
        return None
    cen = _numeric(center, "center", "")
    if cen.shape == (dim,):
        _checked_chunk(cen[None, None, :], "center", 0, 1, DEFAULT_TOLERANCES, nonzero=False)
        return cen
    if cen.shape != (batch, dim):
        raise InputError("center", f"shape {cen.shape}", f"must have shape ({dim},) or (B, {dim})")
    return cen


def _first(bad: Any) -> tuple[int, ...]:
    """Index of the first ``True`` of ``bad`` (row-major)."""
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), bad.shape))


def _label(name: str, index: tuple[int, ...], start: int) -> str:
    if name == "center" and len(index) > 1:
        index = index[:1]
    return f"{name}[{', '.join(str(i) for i in (index[0] + start, *index[1:]))}]"


def _float_rows(arr: np.ndarray, start: int, stop: int) -> np.ndarray:
    """Rows ``start:stop`` as a writable C-contiguous float64 array (a view when possible):
    the one array type the kernel is compiled for (numba types read-only arrays apart)."""
    chunk = np.ascontiguousarray(arr[start:stop], dtype=np.float64)
    return chunk if chunk.flags.writeable else chunk.copy()


def _checked_chunk(
    arr: np.ndarray, name: str, start: int, stop: int, tol: Tolerances, nonzero: bool
) -> np.ndarray:
    """Rows ``start:stop`` of a ``(B, N, d)`` array as float64, finite, bounded (nonzero)."""
    chunk = _float_rows(arr, start, stop)
    with np.errstate(invalid="ignore", over="ignore"):
        bad = ~np.isfinite(chunk) | (np.abs(chunk) > MAX_MAGNITUDE)
    if bad.any():
        index = _first(np.any(bad, axis=2))
        raise InputError(
            _label(name, index, start),
            chunk[index],
            f"must be finite numbers of magnitude at most {MAX_MAGNITUDE:g}",
        )
    if nonzero:
        zero = np.sqrt(np.einsum("bnd,bnd->bn", chunk, chunk)) <= tol.zero_length
        if zero.any():
            index = _first(zero)
            raise InputError(_label(name, index, start), chunk[index], "must be nonzero")
    return chunk


def _coefficient_chunk(
    value: float | np.ndarray, name: str, start: int, stop: int, n: int, strict: bool
) -> np.ndarray:
    """Rows ``start:stop`` of a coefficient as a ``(rows, N)`` float64 array, checked."""
    if not isinstance(value, np.ndarray):
        return np.full((stop - start, n), float(value))
    chunk = _float_rows(value, start, stop)
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(chunk) | (chunk > MAX_MAGNITUDE)
    if bad.any():
        index = _first(bad)
        raise InputError(_label(name, index, start), chunk[index], "must be a finite number")
    low = chunk <= 0.0 if strict else chunk < 0.0
    if low.any():
        index = _first(low)
        raise InputError(
            _label(name, index, start), chunk[index], "must be > 0" if strict else "must be >= 0"
        )
    return chunk


class _Meter:
    """The project's :class:`~contactmech.progress.Progress` bar, opened only when useful.

    ``mode`` ``None`` opens it once the batch has run for :data:`_SHOW_AFTER` seconds with
    work left; ``True`` at once; ``False`` never. ``Progress`` itself stays silent unless
    stderr is a terminal.
    """

    def __init__(self, total: int, label: str, mode: bool | None) -> None:
        self.total = total
        self.label = label
        self.mode = mode
        self.done = 0
        self.start = time.perf_counter()
        self.bar: Any = None
        if mode is True:
            self._open()

    def _open(self) -> None:
        self.bar = Progress(self.total, self.label, stream=sys.stderr)
        self.bar.update(self.done)

    def update(self, n: int) -> None:
        self.done += n
        if self.bar is not None:
            self.bar.update(n)
        elif (
            self.mode is None
            and self.done < self.total
            and time.perf_counter() - self.start > _SHOW_AFTER
        ):
            self._open()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.__exit__(None, None, None)
