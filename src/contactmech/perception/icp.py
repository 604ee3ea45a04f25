"""Iterative closest point: a model's surface samples, and the ICP loop.

:func:`pose_model` turns a mesh (or an ``(M, 3)`` cloud) into a :class:`PoseModel`: surface
points uniform by area with their outward normals and a KD-tree over them, built once.
:func:`icp` aligns an observed cloud to it. The loop maps the *observed* points into the model
frame (so that the tree is never rebuilt, and every observed point, the visible part of the
surface, has a true partner on the full model), and at each step:

1. matches each point to its nearest model sample within the gate (``cKDTree.query``),
   rejecting pairs whose normals disagree by more than 60° (the two sides of a thin wall);
2. solves for the update: **point-to-plane** (Chen & Medioni 1992), linearised as in Low (2004):
   ``min Σ ((q_i + ω × q_i + v - m_i) · n_i)²``, the 6 × 6 normal equations of
   ``A = [q_i × n_i, n_i]``, ``b = (m_i - q_i) · n_i``, applied as the exact rotation
   ``exp(ω)`` (Rodrigues); or **point-to-point** (Besl & McKay 1992), the closed-form rotation
   of the cross-covariance's SVD (Arun, Huang & Blostein 1987, with Umeyama's 1991 sign fix);
3. weighs the point-to-plane residuals by the Cauchy loss with a robust scale
   (:func:`cauchy_weights`), so that matches across an edge of the model or onto a wrong wall
   do not bias the fit; the gate stays fixed (wide enough for the start's error).

Point-to-plane ICP starts with point-to-point steps until their update is below
:data:`COARSE_STEP` (point-to-plane alone slides along the planes of a view that constrains
them weakly, point-to-point converges slowly but from farther), then finishes point-to-plane.
Coarse to fine: the point-to-point start uses about :data:`COARSE_POINTS` of a larger cloud
(every k-th point) and matches them through the model's nearest-sample grid
(:meth:`PoseModel.nearest_approx`, compiled: :func:`~.icp_kernels.coarse_icp_kernel`), since
it only has to come near and its many slow steps would otherwise cost most of the time; the
point-to-plane steps run on those points too until their update is below
:data:`MIDDLE_STEP`, so that the whole cloud's KD-tree queries (most of the time) serve only
the last few steps. It stops when the update is below ``1e-10`` (rad, and times the model's
size in metres), or below ``1e-6`` while the residual no longer changes (:data:`PLATEAU`),
and reports ``rmse`` (RMS distance of the matched points to the model surface) and
``fitness`` (the fraction of observed points within ``distance`` of a model sample) at the
final pose (:func:`evaluate`); an update below ``1e-10`` is not applied, so the pairs that
found it are that re-check.

>>> import trimesh
>>> model = pose_model(trimesh.creation.box([0.1, 0.06, 0.04]), samples=2000, seed=0)
>>> bool(model.extent > 0.12), model.points.shape, model.oriented
(True, (2000, 3), True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from contactmech.errors import InputError
from contactmech.perception.cloud import estimate_normals
from contactmech.perception.icp_kernels import TOO_FEW, coarse_icp_kernel
from contactmech.spatial import rotvec_to_matrix
from contactmech.validation import finite_array, positive_int

__all__ = [
    "IcpOutcome",
    "PoseModel",
    "cauchy_weights",
    "free_directions",
    "icp",
    "kabsch",
    "pose_model",
]

#: Cosine of the largest angle between matched normals (60°).
NORMAL_AGREEMENT = 0.5
#: Update size (rad, and relative to the model size) at which ICP has converged.
CONVERGED_STEP = 1e-10
#: Converged also when the RMS point-to-plane residual changes by less than ``PLATEAU`` times
#: the model's size in a step smaller than ``PLATEAU_STEP`` (a faceted symmetric model drifts
#: about its axis by ever smaller steps that change nothing).
PLATEAU = 1e-12
PLATEAU_STEP = 1e-6
#: Update size below which point-to-plane ICP switches from its point-to-point start, and
#: the points that start uses (every ``N // COARSE_POINTS``-th of a larger cloud).
COARSE_STEP = 1e-4
COARSE_POINTS = 1000
#: Update size at which the point-to-plane steps on those points hand over to the whole cloud.
MIDDLE_STEP = 1e-6
#: Cells per side of a model's nearest-sample lookup grid, and its margin around the model
#: (relative to the model's size).
GRID_SIZE = 48
GRID_PAD = 0.25
#: Relative eigenvalue of the point-to-plane normal equations below which a direction counts
#: as unconstrained (a symmetry; :func:`_stable_step`): a 48-facet cylinder's turn about its
#: axis has about 1e-4, the weakest direction of the L-shape and box views 1e-2.
UNCONSTRAINED = 1e-3
#: Surface samples of a mesh model: their spacing relative to the model's size, and bounds.
SPACING = 0.01
MIN_SAMPLES = 4000
MAX_SAMPLES = 40_000
#: Fewest matched pairs that determine a pose.
MIN_PAIRS = 6


@dataclass(frozen=True, eq=False)
class PoseModel:
    """Surface samples ``points`` ``(M, 3)`` and normals ``(M, 3)`` of a model, in its frame.

    ``oriented``: the normals point out of the model (from a mesh); otherwise their sign is
    unknown (from a cloud) and matching compares ``|cos|``. ``extent``: the bounding box's
    diagonal, the model's length scale. ``mesh``: the mesh it was sampled from (``None`` for
    a cloud), for render-and-compare (:mod:`.visibility`).
    """

    points: np.ndarray
    normals: np.ndarray
    oriented: bool
    tree: cKDTree
    extent: float
    centroid: np.ndarray
    grid: np.ndarray
    grid_origin: np.ndarray
    grid_cell: float
    mesh: Any = None

    def nearest_approx(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(distance, index)`` of the model sample nearest to the centre of the grid cell of
        each point ``q`` ``(..., 3)`` (the distance is the exact one to that sample): a
        lookup table for the global search's many coarse queries, within a cell of the true
        nearest sample. Points outside the grid get ``inf`` and index 0."""
        cell = np.floor((q - self.grid_origin) / self.grid_cell).astype(np.int64)
        size = self.grid.shape[0]
        inside = np.all((cell >= 0) & (cell < size), axis=-1)
        c = np.where(inside[..., None], cell, 0)
        j = self.grid[c[..., 0], c[..., 1], c[..., 2]]
        d = np.linalg.norm(q - self.points[j], axis=-1)
        return np.where(inside, d, np.inf), j


def pose_model(model: Any, samples: int | None = None, seed: int = 0) -> PoseModel:
    """A :class:`PoseModel` of a mesh (``vertices`` and ``faces``: ``samples`` points uniform
    by area, Osada et al. 2002, with outward face normals) or of points ``(M, 3)`` (normals
    from 16 neighbours). A :class:`PoseModel` is returned unchanged.

    ``samples`` defaults to enough for a spacing ``sqrt(area / samples)`` of
    :data:`SPACING` times the model's size, at least :data:`MIN_SAMPLES` and at most
    :data:`MAX_SAMPLES`: a point on the surface is then within about half a spacing of a
    sample, well inside the default inlier distance (2 % of the size), whatever the shape."""
    if isinstance(model, PoseModel):
        return model
    if hasattr(model, "vertices") and hasattr(model, "faces"):
        from contactmech.grasp.mesh import mesh_solid

        solid = mesh_solid(np.asarray(model.vertices), np.asarray(model.faces))
        if samples is None:
            size = float(np.linalg.norm(np.ptp(solid.vertices, axis=0)))
            wanted = float(solid.face_areas.sum()) / (SPACING * size) ** 2
            count = int(min(MAX_SAMPLES, max(MIN_SAMPLES, math.ceil(wanted))))
        else:
            count = positive_int(samples, "samples", low=10)
        rng = np.random.default_rng(positive_int(seed, "seed", low=0))
        points, inward = solid.sample_boundary(count, rng)
        normals, oriented, mesh = -inward, True, solid
    else:
        points = finite_array(model, "model", shape=(None, 3))
        if len(points) < MIN_PAIRS:
            raise InputError("model", len(points), f"needs at least {MIN_PAIRS} points")
        normals, oriented, mesh = estimate_normals(points), False, None
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = float(np.linalg.norm(hi - lo))
    if not extent > 0:
        raise InputError("model", extent, "has no extent (all points coincide)")
    tree = cKDTree(points)
    centre = (lo + hi) / 2
    span = float((hi - lo).max()) + 2 * GRID_PAD * extent
    cell = span / GRID_SIZE
    origin = centre - span / 2
    axis = origin[None] + cell * (np.arange(GRID_SIZE) + 0.5)[:, None]
    centres = np.stack(np.meshgrid(axis[:, 0], axis[:, 1], axis[:, 2], indexing="ij"), -1)
    grid = tree.query(centres.reshape(-1, 3))[1].reshape((GRID_SIZE,) * 3)
    return PoseModel(
        points, normals, oriented, tree, extent, points.mean(axis=0), grid, origin, cell, mesh
    )


def kabsch(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The rigid transform ``(4, 4)`` minimising ``Σ |R s_i + t - t_i|²`` of paired points
    ``(N, 3)`` (Arun et al. 1987; Umeyama 1991: ``R = U diag(1, 1, det(U V^T)) V^T``).

    >>> s = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    >>> kabsch(s, s + [1, 2, 3])[:3, 3].round(12).tolist()
    [1.0, 2.0, 3.0]
    """
    cs, ct = source.mean(axis=0), target.mean(axis=0)
    H = (source - cs).T @ (target - ct)
    U, _, Vt = np.linalg.svd(H)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0])
    R = Vt.T @ D @ U.T
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, ct - R @ cs
    return T


@dataclass(frozen=True)
class IcpOutcome:
    """What :func:`icp` ends with: ``transform`` ``(4, 4)`` maps observed points into the
    model frame (the pose is its inverse)."""

    transform: np.ndarray
    rmse: float
    fitness: float
    iterations: int
    converged: bool
    pairs: int


def cauchy_weights(residuals: np.ndarray, extent: float) -> np.ndarray:
    """IRLS weights ``1 / (1 + (r / c)^2)`` of the Cauchy loss with the robust scale
    ``c = 2.385 * 1.4826 * MAD(r)`` (95 % efficiency under Gaussian noise; Holland & Welsch
    1977), floored at ``1e-9 * extent``: noiseless matches on the right face keep weight 1
    while the few across an edge of the model fade out."""
    mad = float(np.median(np.abs(residuals - np.median(residuals))))
    c = max(2.385 * 1.4826 * mad, 1e-9 * extent)
    return np.asarray(1.0 / (1.0 + (residuals / c) ** 2))


def _agree(model: PoseModel, rotated_normals: np.ndarray | None, j: np.ndarray) -> np.ndarray:
    if rotated_normals is None:
        return np.ones(len(j), dtype=bool)
    dots = np.einsum("ij,ij->i", rotated_normals, model.normals[j])
    if not model.oriented:
        dots = np.abs(dots)
    return np.asarray(dots >= NORMAL_AGREEMENT)


def evaluate(
    model: PoseModel, points: np.ndarray, T: np.ndarray, distance: float
) -> tuple[float, float]:
    """``(rmse, fitness)`` of the observed ``points`` mapped by ``T`` into the model frame.

    A point is matched when its nearest model sample is within ``distance``; ``fitness`` is
    the matched fraction and ``rmse`` the RMS distance of the matched points to the model
    surface, the tangent plane of their nearest sample (the distance to the sample itself
    would measure the sampling density, about half a sample spacing, not the fit). Normals
    play no part: estimated normals are unreliable along edges, and a thin wall's far side is
    farther than ``distance`` whenever the wall is thicker than it.
    """
    q = points @ T[:3, :3].T + T[:3, 3]
    d, j = model.tree.query(q, distance_upper_bound=distance)
    return _measure(model, q, d, j, distance)


def _measure(
    model: PoseModel, q: np.ndarray, d: np.ndarray, j: np.ndarray, distance: float
) -> tuple[float, float]:
    """``(rmse, fitness)`` (:func:`evaluate`) of the points ``q`` ``(N, 3)`` in the model
    frame from their nearest samples ``j`` at distances ``d`` (``inf`` beyond a bound of at
    least ``distance``)."""
    ok = d < distance
    if not ok.any():
        return math.inf, 0.0
    jj = j[ok]
    plane = np.einsum("ij,ij->i", q[ok] - model.points[jj], model.normals[jj])
    return float(np.sqrt(np.mean(plane**2))), float(ok.mean())


def _point_to_point_start(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    T: np.ndarray,
    gate: float,
    max_iterations: int,
) -> tuple[np.ndarray, int, bool]:
    """The point-to-point start of point-to-plane ICP (module docstring) from ``T``
    (observed to model): ``(T, steps taken, enough pairs)``; on about :data:`COARSE_POINTS`
    of the ``points`` ``(N, 3)``, with the fixed ``gate``, at most three quarters of
    ``max_iterations`` steps, against the model's nearest-sample grid
    (:func:`~.icp_kernels.coarse_icp_kernel`)."""
    stride = max(1, len(points) // COARSE_POINTS)
    sub = np.ascontiguousarray(points[::stride])
    R = np.ascontiguousarray(T[None, :3, :3])
    t = np.ascontiguousarray(T[None, :3, 3])
    _, _, taken, ended = coarse_icp_kernel(
        sub,
        sub if normals is None else np.ascontiguousarray(normals[::stride]),
        normals is not None,
        model.oriented,
        NORMAL_AGREEMENT,
        R,
        t,
        model.points,
        model.normals,
        model.grid,
        model.grid_origin,
        model.grid_cell,
        gate,
        gate,  # a fixed gate
        max(1, 3 * max_iterations // 4),
        COARSE_STEP,
        COARSE_STEP * model.extent,
        MIN_PAIRS,
    )
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = R[0], t[0]
    return out, int(taken[0]), bool(ended[0] != TOO_FEW)


def _normal_equations(
    A: np.ndarray, w: np.ndarray, extent: float, basis: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(H, eigenvalues, eigenvectors)`` of the weighted point-to-plane normal equations
    ``H = Sᵀ Aᵀ W A S`` in units of rad and model sizes (``S = diag(1, 1, 1, e, e, e)``, ``e``
    the model's ``extent``), restricted to the columns of ``basis`` ``(6, k)`` (orthonormal;
    all six directions by default): ``H`` ``(k, k)``, ascending eigenvalues ``(k,)``, and
    eigenvectors ``(6, k)`` in those scaled units."""
    scale = np.array([1.0, 1.0, 1.0, extent, extent, extent])
    B = np.eye(6) if basis is None else basis
    As = (A * scale) @ B
    H = As.T @ (w[:, None] * As)
    values, vectors = np.linalg.eigh(H)
    return H, values, B @ vectors


def _stable_step(A: np.ndarray, b: np.ndarray, w: np.ndarray, extent: float) -> np.ndarray:
    """The point-to-plane update ``(6,)`` minimising ``Σ w (A x - b)²`` in the directions the
    matches constrain: the normal equations in units of rad and model sizes
    (:func:`_normal_equations`), solved through their eigenvectors, dropping those whose
    eigenvalue is below :data:`UNCONSTRAINED` times the largest (a symmetry of the model: the
    turn about a cylinder's axis, the slide along a plane; Gelfand et al. 2003). So a
    symmetric object converges instead of drifting."""
    scale = np.array([1.0, 1.0, 1.0, extent, extent, extent])
    _, values, vectors = _normal_equations(A, w, extent)
    g = vectors.T @ ((A * scale).T @ (w * b))
    keep = values > UNCONSTRAINED * max(float(values[-1]), 1e-300)
    y = vectors[:, keep] @ (g[keep] / values[keep])
    return np.asarray(y * scale)


def _match(
    model: PoseModel, points: np.ndarray, normals: np.ndarray | None, T: np.ndarray, gate: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The observed ``points`` mapped by ``T`` into the model frame ``q`` ``(N, 3)``, the
    distance ``(N,)`` and index ``(N,)`` of each one's nearest model sample within ``gate``
    (``inf`` beyond), and which pairs are kept (within the gate, normals agreeing)."""
    q = points @ T[:3, :3].T + T[:3, 3]
    d, j = model.tree.query(q, distance_upper_bound=gate)
    ok = np.isfinite(d)
    if normals is not None:
        ok[ok] &= _agree(model, normals[ok] @ T[:3, :3].T, j[ok])
    return q, d, j, ok


def _plane_rows(
    model: PoseModel, q: np.ndarray, j: np.ndarray, pivot: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The linearised point-to-plane system (module docstring) of the points ``q`` ``(K, 3)``
    (model frame) paired with the samples ``j``: rows ``A = [(q - pivot) × n, n]`` ``(K, 6)``
    (turns about ``pivot``, the origin by default) and residuals ``b = (m - q) · n``
    ``(K,)``."""
    n = model.normals[j]
    lever = q if pivot is None else q - pivot
    A = np.concatenate([np.cross(lever, n), n], axis=1)
    return A, np.einsum("ij,ij->i", model.points[j] - q, n)


def free_directions(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    T: np.ndarray,
    gate: float,
    exclude: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``(motions (k, 6), centre (3,))``: the motions that the point-to-plane fit at ``T``
    (observed to model) leaves free, rows ``[ω, v]`` (rad and m, in the model frame: a point
    ``q`` moves by ``ω × (q - centre) + v``) about the centroid ``centre`` of the matched
    points, each of unit norm in units of rad and model sizes, the least constrained first.
    They are the eigenvectors of the fit's weighted normal equations that
    :func:`_stable_step` drops (Gelfand et al. 2003, who centre the points the same way):
    the pairs within ``gate`` with agreeing normals and the Cauchy weights of their
    residuals, as a step of :func:`icp` weighs them. ``exclude``: a motion ``(6,)``
    ``[ω, v]`` about the model's origin left out of the analysis (a symmetry axis's turn,
    settled elsewhere). Fewer than :data:`MIN_PAIRS` pairs leave every motion free."""
    q, _, j, ok = _match(model, points, normals, T, gate)
    centre = q[ok].mean(axis=0) if ok.any() else model.centroid
    scale = np.array([1.0, 1.0, 1.0, model.extent, model.extent, model.extent])
    basis = None
    if exclude is not None:  # about the centre: v + ω × centre
        e = np.asarray(exclude, dtype=float)
        e = np.concatenate([e[:3], e[3:] + np.cross(e[:3], centre)]) / scale
        basis = np.linalg.qr(np.column_stack([e / np.linalg.norm(e), np.eye(6)]))[0][:, 1:6]
    if ok.sum() < MIN_PAIRS:
        return (np.eye(6) if basis is None else basis).T * scale, centre
    A, b = _plane_rows(model, q[ok], j[ok], centre)
    _, values, vectors = _normal_equations(A, cauchy_weights(b, model.extent), model.extent, basis)
    free = values <= UNCONSTRAINED * max(float(values[-1]), 1e-300)
    return np.asarray(vectors[:, free].T * scale), centre


def _steps(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    T: np.ndarray,
    distance: float,
    gate: float,
    point_to_plane: bool,
    first: int,
    last: int,
    stop: float,
) -> tuple[np.ndarray, int, bool, int, tuple[float, float] | None]:
    """ICP steps ``first..last`` on ``points`` from ``T`` until the update is below ``stop``
    (or below :data:`PLATEAU_STEP` on a plateau): ``(T, last step, converged, pairs, (rmse,
    fitness) measured at ``T`` or None)``."""
    it, pairs, last_cost = first - 1, 0, math.inf
    for it in range(first, last + 1):
        q, d, j, ok = _match(model, points, normals, T, gate)
        pairs = int(ok.sum())
        if pairs < MIN_PAIRS:
            break
        qo, m = q[ok], model.points[j[ok]]
        plateau = False
        if point_to_plane:
            A, b = _plane_rows(model, qo, j[ok])
            x = _stable_step(A, b, cauchy_weights(b, model.extent), model.extent)
            cost = float(np.sqrt(np.mean(b * b)))
            plateau = abs(cost - last_cost) <= PLATEAU * model.extent
            last_cost = cost
            step = np.eye(4)
            step[:3, :3] = rotvec_to_matrix(x[:3])
            step[:3, 3] = x[3:]
            size = max(float(np.linalg.norm(x[:3])), float(np.linalg.norm(x[3:])) / model.extent)
        else:
            step = kabsch(qo, m)
            size = max(
                float(np.linalg.norm(step[:3, :3] - np.eye(3))),
                float(np.linalg.norm(step[:3, 3])) / model.extent,
            )
        if size < stop and gate >= distance:
            # an update this small changes nothing: the pose stays where these pairs were
            # found, and they are the re-check (:func:`evaluate`) at it
            return T, it, True, pairs, _measure(model, q, d, j, distance)
        T = step @ T
        if size < stop or (plateau and size < PLATEAU_STEP):
            return T, it, True, pairs, None
    return T, it, False, pairs, None


def icp(
    model: PoseModel,
    points: np.ndarray,
    normals: np.ndarray | None,
    init: np.ndarray,
    distance: float,
    gate: float,
    point_to_plane: bool = True,
    max_iterations: int = 200,
    coarse: bool = True,
) -> IcpOutcome:
    """ICP from ``init`` (observed-to-model, ``(4, 4)``), gate starting at ``gate`` (module
    docstring). ``normals`` ``(N, 3)`` of the observed points (facing the sensor) or ``None``;
    ``coarse``: start point-to-plane ICP with point-to-point steps and point-to-plane steps
    on about :data:`COARSE_POINTS` points (module docstring)."""
    T = np.array(init, dtype=float)
    it = 0
    if coarse and point_to_plane:
        T, it, enough = _point_to_point_start(model, points, normals, T, gate, max_iterations)
        stride = max(1, len(points) // COARSE_POINTS)
        if enough and stride > 1 and it < max_iterations:
            sub = points[::stride]
            sub_n = None if normals is None else normals[::stride]
            T, it, _, _, _ = _steps(
                model, sub, sub_n, T, distance, gate, True, it + 1, max_iterations, MIDDLE_STEP
            )
        if not enough:
            rmse, fitness = evaluate(model, points, T, distance)
            return IcpOutcome(T, rmse, fitness, it, False, 0)
    T, it, converged, pairs, measured = _steps(
        model,
        points,
        normals,
        T,
        distance,
        gate,
        point_to_plane,
        it + 1,
        max_iterations,
        CONVERGED_STEP,
    )
    rmse, fitness = evaluate(model, points, T, distance) if measured is None else measured
    return IcpOutcome(T, rmse, fitness, it, converged, pairs)
