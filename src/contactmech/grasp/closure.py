"""Form closure and force closure tests (notes §2.2.2-2.2.3, with the errata).

Form closure (first order): ``rank(G_n) = 3`` (planar) / ``6`` (spatial) **and** LP1 finds
strictly compressive normal forces in the null space of ``G_n`` (``d* > 0``).

Force closure: ``rank(G) = 3 / 6`` **and** LP2 finds an internal force strictly inside the
(polyhedral) friction cones; with finger Jacobians also LP3 finds no structural internal force
(``N(G) ∩ N(J_f)`` holds no compressive force). ``exact=True`` replaces LP2 by a
second-order-cone program over the exact cones (Clarabel; each contact model gives its
conic block, see :mod:`contactmech.cone_models`), so grasps between the inscribed pyramid
and the exact cone are classified correctly.

Both rank tests and programs run on grasp matrices built from positions normalised by the
grasp's characteristic length about the contacts' centroid
(:func:`~contactmech.grasp.matrix.analysis_matrices`), so verdicts and ``d*`` do not depend
on the unit of length (tested from 1e-12 m to 1e9 m). Columns that a contact cannot transmit
(tangential ones when ``mu = 0``) are left out of the rank test; ``rank`` reports that rank.

References: Murray, Li & Sastry (1994), §5.4; Prattichizzo & Trinkle (2016), §28.4.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.cone_models import cone_model
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.friction import cone_generators, in_cone
from contactmech.grasp._programs import (
    ConicContact,
    ProgramAnswer,
    max_conic_margin,
    max_min_weight,
    max_structural_force,
)
from contactmech.grasp.matrix import AnalysisMatrices, analysis_matrices, matrix_rank
from contactmech.grasp.model import Grasp, cone_edges
from contactmech.result import SolverResult, Status, TextEnum
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import finite_array

__all__ = ["ClosureMethod", "ClosureResult", "ClosureStatus", "force_closure", "form_closure"]


class ClosureStatus(Status):
    """How a closure test ended."""

    CLOSED = "closed"
    RANK_DEFICIENT = "rank_deficient"
    NO_INTERNAL_FORCE = "no_internal_force"
    STRUCTURAL_FORCE = "structural_internal_force"
    SOLVER_FAILED = "solver_failed"

    __answers__ = frozenset({"CLOSED", "NO_INTERNAL_FORCE", "STRUCTURAL_FORCE"})


class ClosureMethod(TextEnum):
    """What decided a closure test (the names of :func:`force_closure`: ``method == "lp"``)."""

    RANK = "rank"
    """The rank test (``rank(G) <`` the wrench dimension)."""
    LP = "lp"
    """LP1 (form) or LP2 (force), solved by HiGHS."""
    LP3 = "lp3"
    """LP3 (with finger Jacobians)."""
    SOCP = "socp"
    """The exact second-order-cone test."""
    SIMPLEX = "simplex"
    """The compiled simplex of the batch test (:mod:`contactmech.grasp.batch`)."""


@dataclass(frozen=True, kw_only=True)
class ClosureResult(SolverResult):
    """Outcome of a closure test.

    Attributes
    ----------
    closed:
        The verdict. Never ``True`` unless every test passed and the answer re-checked.
    d_star:
        Optimum of the program that decided (0 when the rank test decided). For LP1/LP2 it
        is the smallest generator weight with total normal force at most ``N``.
    rank, required_rank:
        Rank of ``G_n`` (form) or ``G`` (force), and the rank needed (3 or 6).
    status, message:
        What decided, in words.
    success:
        The verdict was decided and re-checked (``status`` is not ``SOLVER_FAILED``); a
        property derived from ``status``.
    method:
        A :class:`ClosureMethod`: ``"rank"``, ``"lp"`` (LP1/LP2), ``"lp3"`` (finger
        Jacobians) or ``"socp"`` (exact).
    tolerance, rank_tolerance:
        The thresholds used: ``d*`` counts as positive when ``> tolerance``.
    forces:
        Contact-frame forces of the internal force found (``(K,)``, one block per contact),
        scaled so that the normal forces add up to ``N``; ``None`` if none was computed.
    residual:
        ``|G f|_inf`` of ``forces`` after solving (torque rows scaled), re-checked.
    lp3_d_star:
        Optimum of LP3 when finger Jacobians were given, else ``None``.
    """

    closed: bool
    d_star: float
    rank: int
    required_rank: int
    status: ClosureStatus
    message: str
    method: ClosureMethod
    tolerance: float
    rank_tolerance: float
    forces: np.ndarray | None = None
    residual: float = 0.0
    iterations: int = 0
    lp3_d_star: float | None = None


def _nonnegative(x: float) -> float:
    """``x`` clipped at 0, without negative zeros (solvers return -0.0 or -1e-17)."""
    return float(x) if x > 0 else 0.0


def _rank_failure(rank: int, need: int, what: str, tol: Tolerances) -> ClosureResult:
    return ClosureResult(
        closed=False,
        d_star=0.0,
        rank=rank,
        required_rank=need,
        status=ClosureStatus.RANK_DEFICIENT,
        message=f"rank({what}) = {rank} < {need}: some wrenches cannot be resisted",
        method=ClosureMethod.RANK,
        tolerance=tol.closure,
        rank_tolerance=tol.rank,
    )


def form_closure(grasp: Grasp, tolerances: Tolerances = DEFAULT_TOLERANCES) -> ClosureResult:
    """First-order form closure: ``rank(G_n) = 3/6`` and LP1 ``d* > 0``.

    >>> from contactmech import Contact
    >>> square = Grasp([Contact([1, 0.5], [-1, 0]), Contact([-1, -0.5], [1, 0]),
    ...                 Contact([-0.5, -1], [0, 1]), Contact([0.5, 1], [0, -1])])
    >>> r = form_closure(square)
    >>> r.closed, r.rank, r.method.value, r.success
    (True, 3, 'lp', True)
    """
    gn = analysis_matrices(grasp, tolerances).Gn
    need = grasp.wrench_dim
    rank = matrix_rank(gn, tolerances.rank)
    if rank < need:
        return _rank_failure(rank, need, "G_n", tolerances)
    answer = max_min_weight(gn, float(grasp.num_contacts))
    return _judge_lp(answer, gn, rank, need, "LP1", tolerances)


def _result(
    closed: bool,
    d: float,
    rank: int,
    need: int,
    status: ClosureStatus,
    message: str,
    method: ClosureMethod,
    tolerance: float,
    tol: Tolerances,
    forces: np.ndarray | None = None,
    residual: float = 0.0,
    iterations: int = 0,
    lp3_d_star: float | None = None,
) -> ClosureResult:
    return ClosureResult(
        closed=closed,
        d_star=_nonnegative(d),
        rank=rank,
        required_rank=need,
        status=status,
        message=message,
        method=method,
        tolerance=tolerance,
        rank_tolerance=tol.rank,
        forces=forces,
        residual=residual,
        iterations=iterations,
        lp3_d_star=lp3_d_star,
    )


def _relative_residual(A: np.ndarray, x: np.ndarray) -> float:
    """``|A x|_inf / max(1, |A|_max |x|_max)``: the re-check of an equality ``A x = 0``."""
    if x.size == 0:
        return 0.0
    scale = max(1.0, float(np.abs(A).max()) * float(np.abs(x).max()))
    return float(np.max(np.abs(A @ x))) / scale


def _judge_lp(
    answer: ProgramAnswer,
    W: np.ndarray,
    rank: int,
    need: int,
    name: str,
    tol: Tolerances,
    forces: np.ndarray | None = None,
) -> ClosureResult:
    """Verdict of LP1/LP2 from its answer, after re-checking ``W p = 0`` and ``p >= d``."""
    weights, d = answer.x, answer.d
    if not answer.optimal:
        return _result(
            False,
            0.0,
            rank,
            need,
            ClosureStatus.SOLVER_FAILED,
            f"{name} failed: {answer.message}",
            ClosureMethod.LP,
            tol.closure,
            tol,
            iterations=answer.iterations,
        )
    residual = _relative_residual(W, weights)
    min_weight = float(weights.min()) if weights.size else 0.0
    consistent = residual <= 1e-8 and min_weight >= d - 1e-8 * max(1.0, d)
    if d > tol.closure and not consistent:
        status, message = ClosureStatus.SOLVER_FAILED, f"{name} answer failed its re-check"
    elif d > tol.closure:
        status, message = ClosureStatus.CLOSED, f"{name}: d* = {d:.6g} > {tol.closure:g}"
    else:
        status = ClosureStatus.NO_INTERNAL_FORCE
        message = f"{name}: d* = {d:.3g} <= {tol.closure:g}: no strictly compressive internal force"
    closed = status is ClosureStatus.CLOSED
    return _result(
        closed,
        d,
        rank,
        need,
        status,
        message,
        ClosureMethod.LP,
        tol.closure,
        tol,
        weights if forces is None else forces,
        residual,
        answer.iterations,
    )


def force_closure(
    grasp: Grasp,
    edges: int | None = None,
    exact: bool = False,
    finger_jacobians: Sequence[np.ndarray] | np.ndarray | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> ClosureResult:
    """Force closure: rank test on ``G``, then LP2 (or the exact SOCP), then LP3 if asked.

    Parameters
    ----------
    grasp:
        The grasp.
    edges:
        Edges of the 3-D polyhedral cones (default: ``grasp.friction_edges``, itself 8 by
        default). Ignored in the plane (exact two-edge cones) and by ``exact=True``.
    exact:
        Use the true second-order cones (Clarabel) instead of polyhedral ones.
    finger_jacobians:
        Optional, one matrix per contact, ``J_f,i`` of shape ``(n_i, d)`` mapping the
        world-frame force at the contact to finger joint torques (``tau = J_f f``, notes
        §2.1; ``(n_i, 6)`` for a spatial force and moment), or one ``(n_joints, N d)``
        matrix for the whole hand. Enables LP3.
    tolerances:
        Thresholds (see :class:`~contactmech.tolerances.Tolerances`).

    ``forces`` of the result are contact-frame components (N and N m) of the internal force
    found, normal forces adding up to ``N``.

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> r = force_closure(pinch)
    >>> r.closed, round(r.d_star, 9), r.method.value
    (True, 0.5, 'lp')
    """
    am = analysis_matrices(grasp, tolerances)
    need = grasp.wrench_dim
    rank = matrix_rank(am.G[:, am.transmitted], tolerances.rank)
    if rank < need:
        return _rank_failure(rank, need, "G", tolerances)
    if exact:
        result = _exact_closure(grasp, am, rank, need, tolerances)
    else:
        n_edges = grasp.friction_edges if edges is None else cone_edges(edges)
        gens = [
            cone_generators(c.model, float(am.mu[i]), float(am.torsion[i]), c.dim, n_edges)
            for i, c in enumerate(grasp.contacts)
        ]
        blocks = _split(am.G, grasp)
        W = np.hstack([b @ g for b, g in zip(blocks, gens)])
        answer = max_min_weight(W, float(grasp.num_contacts))
        forces = _forces_from_weights(gens, answer.x) * am.column_scale
        result = _judge_lp(answer, W, rank, need, "LP2", tolerances, forces)
    if finger_jacobians is None or not result.closed:
        return result
    return _apply_lp3(grasp, am, result, finger_jacobians, tolerances)


def _bounds(grasp: Grasp) -> np.ndarray:
    return np.cumsum([0] + [c.num_components for c in grasp.contacts])


def _split(g: np.ndarray, grasp: Grasp) -> list[np.ndarray]:
    b = _bounds(grasp)
    return [g[:, b[i] : b[i + 1]] for i in range(grasp.num_contacts)]


def _forces_from_weights(gens: list[np.ndarray], weights: np.ndarray) -> np.ndarray:
    b = np.cumsum([0] + [g.shape[1] for g in gens])
    return np.concatenate([g @ weights[b[i] : b[i + 1]] for i, g in enumerate(gens)])


def _exact_closure(
    grasp: Grasp, am: AnalysisMatrices, rank: int, need: int, tol: Tolerances
) -> ClosureResult:
    """The SOCP ``max d  s.t.  G f = 0,  f_i - d e_n in K_i,  sum f_n <= N`` and its re-check."""
    starts = _bounds(grasp)[:-1]
    spec = [
        ConicContact(
            start=int(starts[i]),
            block=cone_model(c.model).conic_block(float(am.mu[i]), float(am.torsion[i]), c.dim),
        )
        for i, c in enumerate(grasp.contacts)
    ]
    answer = max_conic_margin(am.G, spec, float(grasp.num_contacts))
    if not answer.optimal:
        return _result(
            False,
            0.0,
            rank,
            need,
            ClosureStatus.SOLVER_FAILED,
            f"exact test failed: {answer.message}",
            ClosureMethod.SOCP,
            tol.conic,
            tol,
            iterations=answer.iterations,
        )
    f = answer.x[: am.G.shape[1]]
    d = answer.d
    residual = _relative_residual(am.G, f)
    inside = all(
        in_cone(
            _shifted_block(f, c, int(starts[i]), 0.5 * d),
            c.model,
            float(am.mu[i]),
            float(am.torsion[i]),
            tol=1e-7,
        )
        for i, c in enumerate(grasp.contacts)
    )
    consistent = residual <= 1e-7 and inside
    if d > tol.conic and not consistent:
        status, message = ClosureStatus.SOLVER_FAILED, "exact (SOCP) answer failed its re-check"
    elif d > tol.conic:
        status = ClosureStatus.CLOSED
        message = f"SOCP over the exact cones: d* = {d:.6g} > {tol.conic:g}"
    else:
        status = ClosureStatus.NO_INTERNAL_FORCE
        message = f"SOCP: d* = {d:.3g} <= {tol.conic:g}: no internal force inside the cones"
    closed = status is ClosureStatus.CLOSED
    return _result(
        closed,
        d,
        rank,
        need,
        status,
        message,
        ClosureMethod.SOCP,
        tol.conic,
        tol,
        f * am.column_scale,
        residual,
        answer.iterations,
    )


def _shifted_block(f: np.ndarray, contact: Contact, start: int, amount: float) -> np.ndarray:
    """Contact ``contact``'s block of ``f`` with ``amount`` taken off its normal component."""
    block = np.array(f[start : start + contact.num_components], dtype=float)
    block[0] -= amount
    return block


def _torque_map(grasp: Grasp, finger_jacobians: Sequence[np.ndarray] | np.ndarray) -> np.ndarray:
    """``T`` with ``tau = T f``: the finger Jacobians composed with the contact frames.

    Each contact's frame map sends its contact-frame components to the world-frame force
    (and, spatially, the moment) at the contact point: the Jacobian about the point itself.
    """
    d = grasp.dim
    to_world = [c.jacobian(c.point) for c in grasp.contacts]  # (3 or 6, k_i)
    allowed = (d,) if d == 2 else (d, 6)
    if isinstance(finger_jacobians, np.ndarray) and finger_jacobians.ndim == 2:
        hand = finite_array(finger_jacobians, "finger_jacobians", shape=(None, None))
        per, extra = divmod(hand.shape[1], grasp.num_contacts)
        if extra or per not in allowed:
            raise InputError("finger_jacobians", hand.shape, f"must have N*{d} columns")
        mats = [hand[:, i * per : (i + 1) * per] for i in range(grasp.num_contacts)]
        return np.hstack([m @ w[:per, :] for m, w in zip(mats, to_world)])
    given = list(finger_jacobians)
    if len(given) != grasp.num_contacts:
        raise InputError(
            "finger_jacobians", len(given), f"needs one matrix per contact ({grasp.num_contacts})"
        )
    total = sum(c.num_components for c in grasp.contacts)
    rows = []
    start = 0
    for i, (m, c, w) in enumerate(zip(given, grasp.contacts, to_world)):
        arr = finite_array(m, f"finger_jacobians[{i}]", shape=(None, None))
        if arr.shape[1] not in allowed:
            raise InputError(f"finger_jacobians[{i}]", arr.shape, f"must be (n_joints, {d})")
        block = np.zeros((arr.shape[0], total))
        block[:, start : start + c.num_components] = arr @ w[: arr.shape[1], :]
        rows.append(block)
        start += c.num_components
    return np.vstack(rows)


def _apply_lp3(
    grasp: Grasp,
    am: AnalysisMatrices,
    result: ClosureResult,
    finger_jacobians: Sequence[np.ndarray] | np.ndarray,
    tol: Tolerances,
) -> ClosureResult:
    """LP3 on top of a closed LP2/SOCP result: is there a structural internal force?"""
    T = _torque_map(grasp, finger_jacobians) * am.column_scale[None, :]
    norms = np.linalg.norm(T, axis=1, keepdims=True)
    T = np.divide(T, norms, out=np.zeros_like(T), where=norms > 0)
    normals = _bounds(grasp)[:-1]
    answer = max_structural_force(am.G, T, normals, float(grasp.num_contacts))
    if not answer.optimal or answer.d > tol.closure:
        if answer.optimal:
            status = ClosureStatus.STRUCTURAL_FORCE
            message = (
                f"LP3: d* = {answer.d:.6g} > {tol.closure:g}: an internal force needs no "
                "joint torque, so the fingers cannot control the squeeze"
            )
        else:
            status, message = ClosureStatus.SOLVER_FAILED, f"LP3 failed: {answer.message}"
        return _result(
            False,
            result.d_star,
            result.rank,
            result.required_rank,
            status,
            message,
            ClosureMethod.LP3,
            tol.closure,
            tol,
            answer.x * am.column_scale if answer.optimal else None,
            iterations=answer.iterations,
            lp3_d_star=answer.d,
        )
    return dataclasses.replace(
        result,
        message=result.message + "; LP3: no structural internal force",
        lp3_d_star=_nonnegative(answer.d),
    )
