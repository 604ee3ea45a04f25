"""Pose estimation of a known model in a point cloud: :func:`estimate_pose` → :class:`PoseResult`.

Methods (``method=``), each one row of :data:`METHODS`:

- ``"point_to_plane"`` / ``"point_to_point"``: ICP from ``init`` (:mod:`.icp`); a local method,
  it converges to the nearest minimum;
- ``"global"``: ICP from many rotations (:mod:`.registration`), ``init`` ignored;
- ``"auto"`` (default): point-to-plane ICP from ``init`` when given, and the global search
  (skipped when the local answer already explains 99 % of the points); the best candidate
  wins. So ``auto`` succeeds from any start.

Candidates are ranked by fitness, then RMS distance; with the sensor's ``camera`` (and its
depth image) and a mesh model, by fitness minus the free-space violation
(:func:`~.visibility.free_space_violation`): a partial view that a turned-over pose explains
almost as well is decided by where the sensor saw through the model. ``global`` and ``auto``
then also refine each candidate against its rendered view (:func:`~.refine.refine_pose`),
which frees ICP from the minima where the model slid along a face or turned about it. A
model with a near-symmetry axis (a mug: a cup and its handle) then has the turn about that
axis settled by a 1-D search (:func:`~.axial.axial_search`); when the cloud does not decide
it (the handle hidden) the status is ``INACCURATE`` and the message says so. The motions
that a fit's normal equations leave free (a view that is mostly one flat face: the slides
along it and the turn about its normal; :func:`~.icp.free_directions`) are settled by the
image (:func:`~.refine.settle_free`), for each refined candidate before they are ranked
(one left a turn off would lose to a turned-over one) and for the final pose: the pose is
probed 2° (or 4 % of the model's size) away along each, both ways, and moves to a better
probe.

The re-check at the final pose: the fraction of observed points within ``distance`` of the
model surface (``fitness``) must reach ``min_fitness``, their RMS distance (``rmse``) stay
below ``distance`` and the free-space violation (with a camera) stay below
:data:`MAX_VIOLATION`, and (``global`` and ``auto`` with a camera) no probe of a free motion
may explain the image as well as the pose (the view does not fix that motion to the
accuracy a success vouches for; the message names it: a turn about, or a slide along, a
world direction); otherwise the status is ``INACCURATE`` (``success`` False), and
``ITERATION_LIMIT`` when ICP had not converged. ``distance`` defaults to 2 % of the model's size
(its bounding-box diagonal).

>>> import trimesh
>>> from contactmech.spatial import rotvec_to_matrix
>>> box = trimesh.creation.box([0.1, 0.06, 0.04])
>>> truth = np.eye(4); truth[:3, :3] = rotvec_to_matrix([0.1, -0.1, 0.05]); truth[:3, 3] = 0.01
>>> cloud = pose_model(box, samples=3000, seed=1).points @ truth[:3, :3].T + truth[:3, 3]
>>> res = estimate_pose(box, cloud, init=np.eye(4), method="point_to_plane")
>>> res.success, bool(np.abs(res.pose - truth).max() < 1e-3)
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.perception.axial import axial_search, symmetry_axis
from contactmech.perception.camera import Camera
from contactmech.perception.cloud import estimate_normals
from contactmech.perception.icp import MIN_PAIRS, IcpOutcome, icp, pose_model
from contactmech.perception.refine import (
    SETTLE_ANGLE,
    SETTLE_SHIFT,
    good_fit,
    invert,
    refine_pose,
    score,
    settle_free,
)
from contactmech.perception.registration import global_registration
from contactmech.perception.status import PerceptionMethod, PerceptionStatus
from contactmech.perception.visibility import free_space_violation, points_depth
from contactmech.result import SolverResult
from contactmech.spatial import matrix_to_quaternion
from contactmech.validation import finite_array, finite_float, positive_float, positive_int

__all__ = ["METHODS", "PoseResult", "estimate_pose", "invert"]

#: ``method=`` values of :func:`estimate_pose`.
METHODS = {m.value: m for m in PerceptionMethod if m is not PerceptionMethod.RANSAC}
#: Default inlier distance of :func:`estimate_pose`, relative to the model's size.
DISTANCE = 0.02
#: Default fitness the final pose must reach.
MIN_FITNESS = 0.8
#: Largest free-space violation (:mod:`.visibility`) of an accepted pose.
MAX_VIOLATION = 0.1


@dataclass(frozen=True, eq=False, kw_only=True)
class PoseResult(SolverResult):
    """A model's pose in the world: ``pose`` ``(4, 4)`` maps model to world coordinates.

    ``rmse`` (m) and ``fitness`` (in [0, 1]) are measured at the final pose (module
    docstring); ``residual`` is ``rmse``, ``tolerance`` the inlier ``distance``.
    """

    pose: np.ndarray
    rmse: float
    fitness: float
    status: PerceptionStatus
    message: str
    iterations: int
    tolerance: float
    method: PerceptionMethod
    violation: float = math.nan

    @property
    def residual(self) -> float:
        """The re-checked RMS distance at the final pose (``rmse``)."""
        return self.rmse

    @property
    def position(self) -> np.ndarray:
        """The model origin in the world, ``(3,)``."""
        return np.array(self.pose[:3, 3])

    @property
    def orientation(self) -> np.ndarray:
        """The rotation as a quaternion ``(w, x, y, z)``, ``w >= 0``."""
        return matrix_to_quaternion(self.pose[:3, :3])

    def to_dict(self) -> dict[str, Any]:
        return {
            "position": self.position.tolist(),
            "orientation": self.orientation.tolist(),
            "rmse": self.rmse if math.isfinite(self.rmse) else None,
            "fitness": self.fitness,
            "status": self.status.value,
            "success": self.success,
            "method": self.method.value,
            "iterations": self.iterations,
            "violation": self.violation if math.isfinite(self.violation) else None,
        }


def _result(
    out: IcpOutcome | None,
    steps: int,
    method: PerceptionMethod,
    distance: float,
    min_fitness: float,
    message: str = "",
    violation: float = math.nan,
    ambiguous: bool = False,
    unfixed: str = "",
) -> PoseResult:
    if out is None:
        return PoseResult(
            pose=np.eye(4),
            rmse=math.nan,
            fitness=0.0,
            status=PerceptionStatus.TOO_FEW_POINTS,
            message=message,
            iterations=steps,
            tolerance=distance,
            method=method,
        )
    fit = f"fitness {out.fitness:.3f}, rmse {out.rmse:.3g} m"
    if math.isfinite(violation):
        fit += f", free-space violation {violation:.3f}"
    if not (out.fitness >= min_fitness and out.rmse <= distance):
        status, text = PerceptionStatus.INACCURATE, f"poor fit: {fit} (needs {min_fitness:g})"
    elif violation > MAX_VIOLATION:
        status, text = PerceptionStatus.INACCURATE, f"contradicts the image: {fit}"
    elif ambiguous:
        status = PerceptionStatus.INACCURATE
        text = f"the turn about the model's axis is not seen (its handle hidden?): {fit}"
    elif unfixed:
        status = PerceptionStatus.INACCURATE
        text = f"the view does not fix {unfixed} (the image is explained as well there): {fit}"
    elif not out.converged:
        status, text = PerceptionStatus.ITERATION_LIMIT, f"ICP did not converge: {fit}"
    else:
        status, text = PerceptionStatus.SOLVED, f"converged: {fit}"
    return PoseResult(
        pose=invert(out.transform),
        rmse=out.rmse,
        fitness=out.fitness,
        status=status,
        message=text,
        iterations=steps,
        tolerance=distance,
        method=method,
        violation=violation,
    )


def estimate_pose(
    model: Any,
    points: Any,
    init: Any = None,
    method: str = "auto",
    seed: int = 0,
    *,
    normals: Any = None,
    viewpoint: Any = None,
    distance: float | None = None,
    min_fitness: float = MIN_FITNESS,
    max_iterations: int = 200,
    camera: Camera | None = None,
    depth: Any = None,
) -> PoseResult:
    """The pose ``(4, 4)``, model to world, of ``model`` in the observed ``points`` ``(N, 3)``.

    ``model``: a mesh (``vertices``/``faces``: a ``trimesh.Trimesh``, a
    :class:`~contactmech.grasp.mesh.MeshSolid`), points ``(M, 3)`` or a prepared
    :class:`~.icp.PoseModel`. ``init``: a model-to-world guess ``(4, 4)``. ``normals``
    ``(N, 3)`` of the observed points, or ``viewpoint`` ``(3,)`` (the sensor) to estimate them
    facing it; with neither, normals are estimated unoriented. See the module docstring for
    ``method``, ``distance`` and ``min_fitness``; ``seed`` draws the global search's subsample.
    ``camera`` (the sensor's) and ``depth`` (its whole image ``(height, width)``; by default
    the image of ``points`` alone) turn on render-and-compare for a mesh model (module
    docstring); ``viewpoint`` defaults to the camera's centre.
    """
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {', '.join(METHODS)}")
    chosen = METHODS[method]
    m = pose_model(model, seed=positive_int(seed, "seed", low=0))
    p = finite_array(points, "points", shape=(None, 3))
    tol = DISTANCE * m.extent if distance is None else positive_float(distance, "distance")
    least = finite_float(min_fitness, "min_fitness", low=0.0, high=1.0)
    steps_max = positive_int(max_iterations, "max_iterations")
    if len(p) < MIN_PAIRS:
        return _result(None, 0, chosen, tol, least, f"{len(p)} points: a pose needs {MIN_PAIRS}")
    observed = None
    if camera is not None:
        if not isinstance(camera, Camera):
            raise InputError("camera", type(camera).__name__, "must be a Camera")
        viewpoint = camera.center if viewpoint is None else viewpoint
        shape = (camera.height, camera.width)
        observed = (
            points_depth(p, camera) if depth is None else finite_array(depth, "depth", shape=shape)
        )
    view = None if viewpoint is None else finite_array(viewpoint, "viewpoint", shape=(3,))
    n: np.ndarray | None = None
    if normals is not None:
        n = finite_array(normals, "normals", shape=p.shape)
    else:
        # facing the sensor, or unoriented for a cloud model (compared by |cos|); an
        # oriented model needs oriented normals, so without a viewpoint it matches without
        n = estimate_normals(p, viewpoint=view) if view is not None or not m.oriented else None
    start = None
    if init is not None:
        start = invert(finite_array(init, "init", shape=(4, 4)))
    elif chosen in (PerceptionMethod.POINT_TO_PLANE, PerceptionMethod.POINT_TO_POINT):
        start = np.eye(4)
        start[:3, 3] = m.centroid - p.mean(axis=0)
    rng = np.random.default_rng(seed)
    candidates: list[IcpOutcome] = []
    steps = 0
    if start is not None and chosen is not PerceptionMethod.GLOBAL:
        out = icp(
            m,
            p,
            n,
            start,
            tol,
            gate=0.5 * m.extent,
            point_to_plane=chosen is not PerceptionMethod.POINT_TO_POINT,
            max_iterations=steps_max,
        )
        candidates.append(out)
        steps += out.iterations
    if chosen in (PerceptionMethod.GLOBAL, PerceptionMethod.AUTO):
        good = candidates and candidates[0].fitness >= 0.99 and candidates[0].rmse <= tol / 3
        if not good:  # an excellent local answer needs no global search
            penalty = None
            if observed is not None and m.mesh is not None and camera is not None:
                seen, cam = observed, camera

                def penalty(T: np.ndarray) -> float:
                    return free_space_violation(m.mesh, invert(T), cam, seen, tol)

            found, more = global_registration(m, p, n, tol, rng, viewpoint=view, penalty=penalty)
            candidates.extend(found)
            steps += more
    # a near symmetry (a mug's handle) leaves the turn about its axis to the 1-D search
    # (:mod:`.axial`); about an exact one (a can) every turn is the same pose
    searched = chosen in (PerceptionMethod.GLOBAL, PerceptionMethod.AUTO)
    axis = symmetry_axis(m, tol) if searched and observed is not None else None
    # the motions the cloud's fit leaves free are settled by the image (:mod:`.refine`);
    # the turn about a symmetry axis is the axial search's (or changes nothing)
    exclude = (
        None
        if axis is None
        else np.concatenate([axis.direction, np.cross(axis.point, axis.direction)])
    )
    violation = [math.nan] * len(candidates)
    if observed is not None and m.mesh is not None:
        assert camera is not None and n is not None  # a camera gives the viewpoint
        # the global methods refine (:mod:`.refine`) and settle each candidate (a candidate
        # left a turn off about a face's normal would lose to a turned-over one); once one
        # refines to a good fit the rest are only scored; the local methods are ICP alone
        done = not searched
        for i, c in enumerate(candidates):
            if done:
                violation[i] = free_space_violation(
                    m.mesh, invert(c.transform), camera, observed, tol
                )
                continue
            c, _, more = refine_pose(m, p, n, c, camera, observed, tol)
            candidates[i], violation[i], more2, _ = settle_free(
                m, p, n, c, camera, observed, tol, exclude
            )
            steps += more + more2
            done = good_fit(candidates[i], violation[i])
    k = max(range(len(candidates)), key=lambda i: score(candidates[i], violation[i]))
    best = candidates[k]
    ambiguous = False
    if axis is not None and not axis.exact and observed is not None:
        assert camera is not None and n is not None
        best, violation[k], more, ambiguous = axial_search(
            m, axis, p, n, best, camera, observed, tol
        )
        best, violation[k], more2 = refine_pose(m, p, n, best, camera, observed, tol)
        steps += more + more2
    if not best.converged:  # the global search's refinements are short: polish the winner
        best = icp(
            m, p, n, best.transform, tol, gate=3 * tol, coarse=False, max_iterations=steps_max
        )
        steps += best.iterations
        if observed is not None and m.mesh is not None:
            assert camera is not None
            violation[k] = free_space_violation(
                m.mesh, invert(best.transform), camera, observed, tol
            )
    unfixed = None
    if searched and observed is not None and m.mesh is not None:
        assert camera is not None and n is not None
        best, violation[k], more, unfixed = settle_free(
            m, p, n, best, camera, observed, tol, exclude
        )
        steps += more
    return _result(
        best,
        steps,
        chosen,
        tol,
        least,
        violation=violation[k],
        ambiguous=ambiguous,
        unfixed=_unfixed(best, unfixed, m.extent),
    )


def _unfixed(out: IcpOutcome, motion: np.ndarray | None, extent: float) -> str:
    """How the message names a model-frame ``motion`` ``[ω, v]`` ``(6,)`` of the observed
    points that the view does not fix, in the world frame of the pose ``out``; ``""``
    without one."""
    if motion is None:
        return ""
    R = out.transform[:3, :3].T  # model to world
    turn = float(np.linalg.norm(motion[:3]))
    if turn / SETTLE_ANGLE >= float(np.linalg.norm(motion[3:])) / (SETTLE_SHIFT * extent):
        axis = np.round(R @ motion[:3] / turn, 3).tolist()
        return f"the turn about the world axis {axis} by {math.degrees(turn):.1f} deg"
    shift = float(np.linalg.norm(motion[3:]))
    along = np.round(R @ motion[3:] / shift, 3).tolist()
    return f"the slide along the world direction {along} by {1000 * shift:.1f} mm"
