"""The turn about a near-symmetry axis: what a handle decides, and when nothing does.

A mug is a surface of revolution plus a handle. Its cup fits the cloud equally well at every
turn about its axis, so ICP and the global search settle that turn only through the handle's
few points, and often do not. :func:`axial_search` settles it by a 1-D search: the pose turned
about the model's axis in :data:`TURNS` steps, each also turned upside down, is scored as the
candidates of :mod:`.pose` are (fitness minus free-space violation,
:func:`~.refine.score`) after moving it so that its visible part's centroid lands on the
cloud's; the best few are turned to the least truncated squared distance of the cloud to the
model over a fine grid of angles across one step (:func:`_fine_turn`) and polished by
point-to-plane ICP. The fine turn is needed because ICP alone does not finish the turn from
a step away: a handle a few degrees off leaves its points millimetres from the model while
the cup's fit to a fraction of one, so the robust weights (:func:`~.icp.cauchy_weights`) take
the handle's points, the only ones that decide the turn, for outliers. When the handle is
hidden the turn is unobservable (every turn that keeps the handle out of sight explains the
image): the best turn of the search at least :data:`APART` from the final winner then
scores as well as the winner after its own polish (ICP alone: the fine turn would let it
wander across the range the hidden handle leaves open, towards the winner) within
:data:`MARGIN` and stays at least half of :data:`APART` from it, or the winner itself
turned about the axis by a multiple of 5° at least half of :data:`APART` away
(:func:`_plateau`) scores as well within :data:`MARGIN`, and the search says so. The second
test is needed because the range a hidden handle leaves open is a plateau of the score,
not a flat: its turns differ by a few pixels of free-space violation (0.3 % of the mug's
pixels each at 160 x 120), so the search's steps either side of a winner on it can both
fall beyond :data:`MARGIN` (0.988 against 1.000) while the truth, between two steps, scores
as well as the winner (``tests/perception/test_mug.py``).

:func:`symmetry_axis` finds the axis of a model: the eigenvector of the scatter matrix of the
surface normals ``Σ n nᵀ`` whose eigenvalue stands apart from the other two, equal ones
(the walls' normals spread evenly about the axis of a surface of revolution), through the
centre of the circle fitted (Kåsa 1976, trimmed) to the samples whose normals are
perpendicular to it, at the middle of the model's length along it (the pivot of the upside
down turn). It is a near-symmetry when the model turned about it by a quarter turn
keeps at least :data:`NEAR_SYMMETRY` of its samples on its surface, an exact one (a cylinder,
a cup without handle: a turn changes nothing to be decided) when it keeps
:data:`EXACT_SYMMETRY`.

>>> from contactmech.grasp.mesh import mug_mesh
>>> from contactmech.perception.icp import pose_model
>>> axis = symmetry_axis(pose_model(mug_mesh(handle=True), seed=0))
>>> bool(abs(axis.direction[2]) > 0.999), bool(np.abs(axis.point[:2]).max() < 2e-3), axis.exact
(True, True, False)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contactmech.perception.camera import Camera
from contactmech.perception.cloud import depth_to_points
from contactmech.perception.icp import MIN_PAIRS, IcpOutcome, PoseModel, evaluate, icp
from contactmech.perception.metrics import rotation_error
from contactmech.perception.refine import invert, score
from contactmech.perception.render import render
from contactmech.perception.visibility import free_space_violation
from contactmech.spatial import rotvec_to_matrix

__all__ = ["Axis", "axial_search", "symmetry_axis"]

#: Turns about the axis tried by :func:`axial_search` (each also upside down).
TURNS = 24
#: Angles of the fine 1-D search about the axis across one step of :data:`TURNS`.
FINE_TURNS = 31
#: ICP steps of each turned candidate.
SHORT_STEPS = 8
#: Candidates polished by ICP, and their ICP steps.
POLISHED = 2
POLISH_STEPS = 40
#: Smallest turn (rad) between the winner and a rival that would make it ambiguous (one
#: step of the search: the hidden handle leaves a range of turns, all that keep it hidden).
APART = math.radians(15)
#: Score difference within which a rival is as good as the winner.
MARGIN = 0.01
#: Turns of the winner about the axis that :func:`_plateau` scores (5° apart).
RIVAL_TURNS = 72
#: Relative gap of the two equal normal-scatter eigenvalues, and the least of the third.
EQUAL = 0.05
DISTINCT = 0.1
#: Fraction of samples a quarter turn keeps on the surface: near and exact symmetry.
NEAR_SYMMETRY = 0.8
EXACT_SYMMETRY = 0.995


@dataclass(frozen=True)
class Axis:
    """A model's (near-)symmetry axis in its frame: ``point`` ``(3,)``, unit ``direction``
    ``(3,)``; ``exact``: the model is symmetric about it (module docstring)."""

    point: np.ndarray
    direction: np.ndarray
    exact: bool


def _turn(axis: Axis, angle: float, flip: bool) -> np.ndarray:
    """The model-frame motion ``(4, 4)``: turn by ``angle`` about the axis, then (``flip``)
    half a turn about a perpendicular through ``axis.point``."""
    a = axis.direction
    R = rotvec_to_matrix(angle * a)
    if flip:
        side = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        R = rotvec_to_matrix(math.pi * side / np.linalg.norm(side)) @ R
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, axis.point - R @ axis.point
    return T


def _kept(m: PoseModel, T: np.ndarray, distance: float) -> float:
    q = m.points @ T[:3, :3].T + T[:3, 3]
    d, _ = m.tree.query(q, distance_upper_bound=distance)
    return float(np.isfinite(d).mean())


def symmetry_axis(m: PoseModel, distance: float | None = None) -> Axis | None:
    """The near-symmetry axis of a mesh model (module docstring), or ``None``; samples
    within ``distance`` (default 2 % of the model's size, the default inlier distance) of
    the surface count as kept."""
    if not m.oriented:
        return None
    tol = 0.02 * m.extent if distance is None else distance
    values, vectors = np.linalg.eigh(m.normals.T @ m.normals / len(m.normals))
    gaps = [abs(values[1] - values[0]), abs(values[2] - values[1])]
    lone = 2 if gaps[0] < gaps[1] else 0  # the eigenvalue apart from the equal pair
    pair = values[[0, 1]] if lone == 2 else values[[1, 2]]
    if abs(pair[1] - pair[0]) > EQUAL * pair.max():
        return None
    if abs(values[lone] - pair.mean()) < DISTINCT * pair.mean():
        return None
    a = vectors[:, lone]
    u = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    wall = np.abs(m.normals @ a) < 0.1
    if wall.sum() < MIN_PAIRS:
        return None
    xy = np.column_stack([m.points[wall] @ u, m.points[wall] @ v])
    keep = np.ones(len(xy), dtype=bool)
    for _ in range(3):  # Kåsa's fit x² + y² + D x + E y + F = 0, trimmed to its best 80 %
        A = np.column_stack([xy[keep], np.ones(int(keep.sum()))])
        coef = np.linalg.lstsq(A, -(xy[keep] ** 2).sum(axis=1), rcond=None)[0]
        centre = -coef[:2] / 2
        rho = np.linalg.norm(xy - centre, axis=1)
        radius = math.sqrt(max(float(centre @ centre - coef[2]), 0.0))
        keep = np.abs(rho - radius) <= np.quantile(np.abs(rho - radius), 0.8)
    span = m.points @ a
    along = float(span.min() + span.max()) / 2  # upside down about the middle
    axis = Axis(centre[0] * u + centre[1] * v + along * a, a, False)
    kept = _kept(m, _turn(axis, math.pi / 2, False), tol)
    if kept < NEAR_SYMMETRY:
        return None
    return Axis(axis.point, a, kept >= EXACT_SYMMETRY)


def _candidate(
    m: PoseModel,
    points: np.ndarray,
    normals: np.ndarray,
    pose: np.ndarray,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
) -> tuple[np.ndarray, tuple[float, float]]:
    """The model-to-world ``pose`` recentred on the cloud by its visible part, after
    :data:`SHORT_STEPS` ICP steps, and its score."""
    assert m.mesh is not None
    model = render([(m.mesh, pose)], camera).depth
    seen = np.where(observed > 0, observed, np.inf)
    keep = (model > 0) & (model <= seen + distance)
    visible = depth_to_points(np.where(keep, model, 0.0), camera)
    out = pose.copy()
    if len(visible) >= MIN_PAIRS:
        out[:3, 3] += points.mean(axis=0) - visible.mean(axis=0)
    trial = icp(
        m,
        points,
        normals,
        invert(out),
        distance,
        3 * distance,
        coarse=False,
        max_iterations=SHORT_STEPS,
    )
    violation = free_space_violation(m.mesh, invert(trial.transform), camera, observed, distance)
    return invert(trial.transform), score(trial, violation)


def _fine_turn(
    m: PoseModel, axis: Axis, points: np.ndarray, pose: np.ndarray, gate: float
) -> np.ndarray:
    """The model-to-world ``pose`` turned about ``axis`` by the angle, within half a step of
    the search either way, that minimises the mean squared point-to-plane distance of the
    ``points`` ``(N, 3)`` to their nearest model samples, each truncated at ``gate``
    (:data:`FINE_TURNS` angles, then the vertex of the parabola through the least and its
    neighbours)."""
    half = math.pi / TURNS
    angles = np.linspace(-half, half, FINE_TURNS)
    inside = invert(pose)
    local = points @ inside[:3, :3].T + inside[:3, 3]  # the points in the model frame
    cost = np.empty(FINE_TURNS)
    for i, a in enumerate(angles):
        back = invert(_turn(axis, float(a), False))  # the model turned by a: points by -a
        q = local @ back[:3, :3].T + back[:3, 3]
        d, j = m.tree.query(q, distance_upper_bound=gate)
        ok = np.isfinite(d)
        r = np.full(len(q), gate)
        r[ok] = np.einsum("ij,ij->i", q[ok] - m.points[j[ok]], m.normals[j[ok]])
        cost[i] = float(np.mean(np.minimum(r * r, gate * gate)))
    k = int(np.argmin(cost))
    angle = float(angles[k])
    if 0 < k < FINE_TURNS - 1:  # the parabola's vertex through k - 1, k, k + 1
        curve = cost[k - 1] - 2 * cost[k] + cost[k + 1]
        if curve > 0:
            angle += 0.5 * (cost[k - 1] - cost[k + 1]) / curve * (angles[1] - angles[0])
    return np.asarray(pose @ _turn(axis, angle, False))


def _plateau(
    m: PoseModel,
    axis: Axis,
    points: np.ndarray,
    win: np.ndarray,
    best: IcpOutcome,
    best_v: float,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
) -> bool:
    """Whether the winner ``win`` (model to world ``(4, 4)``, its outcome ``best`` and
    free-space violation ``best_v``) turned about ``axis`` by some multiple of a
    :data:`RIVAL_TURNS`-th of a turn at least half of :data:`APART` from it scores (fitness
    minus free-space violation, :func:`~.refine.score`) as well as the winner within
    :data:`MARGIN`. A turn about the axis moves the cup onto itself, so the turned winner
    needs no ICP: only the handle tells it from the winner, and a hidden handle leaves a
    plateau of turns that the steps of the search can straddle (their short ICP lands
    beside it, a few pixels of free-space violation below the winner)."""
    assert m.mesh is not None
    bar = score(best, best_v)[0] - MARGIN
    for k in range(1, RIVAL_TURNS):
        angle = 2 * math.pi * k / RIVAL_TURNS
        if min(angle, 2 * math.pi - angle) < APART / 2:
            continue
        pose = win @ _turn(axis, angle, False)
        _, fitness = evaluate(m, points, invert(pose), distance)
        violation = free_space_violation(m.mesh, pose, camera, observed, distance)
        if fitness - violation >= bar:
            return True
    return False


def axial_search(
    m: PoseModel,
    axis: Axis,
    points: np.ndarray,
    normals: np.ndarray,
    out: IcpOutcome,
    camera: Camera,
    observed: np.ndarray,
    distance: float,
) -> tuple[IcpOutcome, float, int, bool]:
    """``(outcome, its free-space violation, ICP steps, ambiguous)``: the candidate ``out``
    of the mesh model ``m`` in ``points`` ``(N, 3)`` with ``normals`` ``(N, 3)`` turned about
    ``axis`` (module docstring); ``observed`` is the depth image ``(height, width)`` of
    ``camera``, ``distance`` the inlier distance. ``ambiguous``: the turn about a
    near-symmetry axis is not decided by the cloud (never for an exact symmetry, where
    every turn is the same pose)."""
    pose = invert(out.transform)
    tried = []
    for flip in (False, True):
        for k in range(TURNS):
            angle = 2 * math.pi * k / TURNS
            cand, key = _candidate(
                m, points, normals, pose @ _turn(axis, angle, flip), camera, observed, distance
            )
            tried.append((key, angle, flip, cand))
    tried.sort(key=lambda c: c[0], reverse=True)
    steps = 0

    def polish(start: np.ndarray) -> tuple[IcpOutcome, float]:
        nonlocal steps
        trial = icp(
            m,
            points,
            normals,
            invert(start),
            distance,
            3 * distance,
            coarse=False,
            max_iterations=POLISH_STEPS,
        )
        steps += trial.iterations
        v = free_space_violation(m.mesh, invert(trial.transform), camera, observed, distance)
        return trial, v

    # the winners are turned finely (:func:`_fine_turn`), then polished
    polished = [
        polish(c[3] if axis.exact else _fine_turn(m, axis, points, c[3], 3 * distance))
        for c in tried[:POLISHED]
    ]
    violation = free_space_violation(m.mesh, pose, camera, observed, distance)
    best, best_v = max([(out, violation), *polished], key=lambda w: score(*w))
    if axis.exact:
        return best, best_v, steps, False
    # the rival: the best turn at least APART from the final winner, polished as it is (a fine
    # turn would let it wander across a range a hidden handle leaves open, to the winner)
    win = invert(best.transform)
    rival = next((c for c in tried if rotation_error(c[3], win) >= APART), None)
    ambiguous = False
    if rival is not None:
        r_out, r_v = polish(rival[3])
        # a rival that ICP brought back to the winner is no rival
        turn = rotation_error(invert(r_out.transform), win)
        close = score(r_out, r_v)[0] >= score(best, best_v)[0] - MARGIN
        ambiguous = close and turn >= APART / 2
    return (
        best,
        best_v,
        steps,
        ambiguous or _plateau(m, axis, points, win, best, best_v, camera, observed, distance),
    )
