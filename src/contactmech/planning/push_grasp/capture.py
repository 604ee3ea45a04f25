"""Fast replays of a grasp under pose uncertainty: the direct grasp's footprint test and the
push-grasp's quasi-static sweep, batched over Monte Carlo samples of the object's pose.

Poses are in the hand frame of :mod:`.gripper` (the palm's inner face on ``y = 0``, the
fingers along ``+y``), of the object's centre of friction.

**Direct grasp** (:func:`direct_captures`): the open hand is lowered at its pose; a sample is
captured when the object's footprint overlaps neither finger nor the palm
(:func:`~contactmech.planning.obstacles.footprints_collide`, the same polygon test the push
planner uses) and the jaws, which square the object up about its centre (Goldberg 1993),
overlap it: the squared-up footprint's nearest point lies within the finger length. Its
rate is predicted in closed form by :func:`~.gripper.direct_capture_fraction`.

**Push-grasp** (:func:`sweep_captures`, Dogar & Srinivasa 2010): the open hand starts behind
the uncertainty region and moves ``distance`` along ``+y``; the palm pushes the object into
the pocket, then the jaws close. One step of hand travel ``δ`` for every sample at once:

1. the object's lowest vertex (nearest the palm) is its contact; two vertices on the palm
   (a face flat on it, within 1 % of the object's size) push it straight: it rides
   with the hand (a line contact straddling the centre of friction, Lynch & Mason 1996);
2. no vertex on the palm: the hand closes the gap (the object does not move);
3. one vertex ``r`` (about the centre of friction) on the palm, inward normal ``n`` and hand
   velocity ``v_p`` in the object frame: the quasi-static point push on the ellipsoidal limit
   surface (Lynch, Salisbury & Mason 1992), with ``c`` the surface's ratio ``m_max / f_max``,
   ``p = (−r_y, r_x)`` and ``A = I + p pᵀ / c²``: sticking gives ``v = A⁻¹ v_p``,
   ``ω = p·v / c²`` while ``f ∝ v`` lies in the friction cone ``|f·t| <= μ f·n``; otherwise
   the force is the cone's edge ``f_e = n + σ μ t`` (``σ`` the sign of ``f·t``) and
   ``v = k f_e``, ``ω = k p·f_e / c²`` with ``k = (v_p·n) / (n·A f_e)`` (the normal velocities
   match). :func:`batch_point_push` is this map; the tests check it against
   :func:`~contactmech.pushing.motion_cone.push_twist` with the ellipsoidal surface. The pose
   moves by the SE(2) exponential of the twist and the hand by ``δ``; a step that turns the
   object past flat (another vertex of the face becomes the lowest) ends at the angle where
   the face lies on the palm;
4. a vertex pushed across a finger's inner face from inside the pocket is put back on it (the
   finger is a wall); a vertex that enters a finger's band through its tip, or a fingertip
   inside the object, is a strike: the sample is lost.

A sample is captured when it was never struck and ends inside the pocket (every vertex
between the fingers' inner faces, ahead of the palm, its nearest point within the finger
length); the jaws then square it up and hold it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactmech.planning.obstacles import PolygonObstacle, footprint, footprints_collide
from contactmech.planning.push_grasp.gripper import ParallelJawGripper, hand_polygons

__all__ = [
    "SweepResult",
    "batch_point_push",
    "direct_captures",
    "sample_poses",
    "sweep_captures",
]

#: Hand travel per step of the sweep, relative to the object's size.
STEP = 0.05
#: Two vertices within this fraction of the object's size from the palm: a face lies on it.
FLAT = 0.01


def sample_poses(mean: np.ndarray, bounds: np.ndarray, count: int, seed: int) -> np.ndarray:
    """``count`` poses ``(count, 3)`` uniform in ``mean ± bounds`` (one seeded generator)."""
    rng = np.random.default_rng(seed)
    return np.asarray(mean + rng.uniform(-1.0, 1.0, (count, 3)) * bounds)


def batch_point_push(
    r: np.ndarray, n: np.ndarray, vp: np.ndarray, mu: float, c: float
) -> tuple[np.ndarray, np.ndarray]:
    """Twists of ``B`` point pushes on the ellipsoidal limit surface (module docstring, 3).

    ``r``, ``n``, ``vp``: ``(B, 2)`` contact points about the centre of friction, inward unit
    normals and pusher velocities (object frame, ``vp·n > 0``); ``c`` (m). Returns the
    velocities of the centre of friction ``(B, 2)`` and the rates ``(B,)``, object frame.
    """
    p = np.stack([-r[:, 1], r[:, 0]], axis=1)
    c2 = c * c
    pv = np.sum(p * vp, axis=1)
    v = vp - p * (pv / (c2 + np.sum(p * p, axis=1)))[:, None]  # A⁻¹ v_p (Sherman–Morrison)
    t = np.stack([-n[:, 1], n[:, 0]], axis=1)
    fn, ft = np.sum(v * n, axis=1), np.sum(v * t, axis=1)
    slide = (fn <= 0) | (np.abs(ft) > mu * fn)
    if np.any(slide):
        sigma = np.where(ft >= 0, 1.0, -1.0)[slide]
        fe = n[slide] + (sigma * mu)[:, None] * t[slide]
        ps = p[slide]
        afe = fe + ps * (np.sum(ps * fe, axis=1) / c2)[:, None]
        k = np.sum(vp[slide] * n[slide], axis=1) / np.sum(n[slide] * afe, axis=1)
        v[slide] = k[:, None] * fe
    omega = np.sum(p * v, axis=1) / c2
    return v, omega


def _rotate(angle: np.ndarray, vec: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vec[:, 0] - s * vec[:, 1], s * vec[:, 0] + c * vec[:, 1]], axis=1)


def _se2_displacement(v: np.ndarray, omega: np.ndarray, dt: float) -> np.ndarray:
    """Body-frame displacement ``(B, 2)`` of a constant body twist over ``dt``."""
    wt = omega * dt
    small = np.abs(wt) < 1e-9
    safe = np.where(small, 1.0, omega)
    a = np.where(small, dt, np.sin(wt) / safe)
    b = np.where(small, 0.5 * omega * dt * dt, (1.0 - np.cos(wt)) / safe)
    return np.stack([a * v[:, 0] - b * v[:, 1], b * v[:, 0] + a * v[:, 1]], axis=1)


@dataclass(frozen=True)
class SweepResult:
    """A batched sweep: ``captured`` ``(B,)``, ``struck`` ``(B,)``, the final poses ``(B, 3)``
    in the hand frame at the end, ``steps`` taken and, per sample, the hand travel after which
    a face lay flat on the palm ``seated_at`` ``(B,)`` (NaN: never)."""

    captured: np.ndarray
    struck: np.ndarray
    poses: np.ndarray
    steps: int
    seated_at: np.ndarray


def _inside_pocket(feet: np.ndarray, half: float, length: float, tol: float) -> np.ndarray:
    x, y = feet[..., 0], feet[..., 1]
    return (
        np.all(np.abs(x) <= half + tol, axis=1)
        & np.all(y >= -tol, axis=1)
        & (y.min(axis=1) <= length)
    )


def sweep_captures(
    gripper: ParallelJawGripper,
    vertices: np.ndarray,
    c: float,
    mu_pusher: float,
    poses: np.ndarray,
    distance: float,
    opening: float | None = None,
) -> SweepResult:
    """The push-grasp of every sample (module docstring).

    ``vertices`` ``(V, 2)``: the object's convex outline about its centre of friction; ``c``:
    its limit surface's ``m_max / f_max`` (m); ``mu_pusher``: hand–object friction;
    ``poses`` ``(B, 3)``: the object's start poses in the hand frame at the start of the
    sweep; ``distance``: the hand's travel (m).
    """
    q = np.array(poses, dtype=float)
    count = len(q)
    size = float(np.hypot(*vertices.T).max())
    half = (gripper.max_opening if opening is None else opening) / 2.0
    length = gripper.finger_length
    tol = 1e-9 * size
    parts = [PolygonObstacle(p) for p in hand_polygons(gripper, 2.0 * half)]
    struck = footprints_collide(footprint(vertices, q), parts, 0.0)
    seated = np.zeros(count, dtype=bool)
    seated_at = np.full(count, np.nan)
    delta = STEP * size
    travel, steps = 0.0, 0
    while travel < distance - 1e-15:
        h = min(delta, distance - travel)
        travel += h
        steps += 1
        active = np.flatnonzero(~struck & ~seated)
        if active.size == 0:
            break
        qa = q[active]
        feet = footprint(vertices, qa)
        before = feet[..., 1].copy()
        order = np.argsort(feet[..., 1], axis=1)
        low = np.take_along_axis(feet[..., 1], order[:, :1], axis=1)[:, 0]
        second = np.take_along_axis(feet[..., 1], order[:, 1:2], axis=1)[:, 0]
        flat = (low <= tol) & (second - low <= FLAT * size)
        seated[active[flat]] = True
        seated_at[active[flat]] = travel - h
        touch = (low <= tol) & ~flat
        move = np.zeros((len(active), 3))
        move[:, 1] = -np.minimum(h, np.maximum(low, 0.0))  # the hand closes the gap
        if np.any(touch):
            idx = order[touch, 0]
            r = vertices[idx]
            theta = qa[touch, 2]
            n = _rotate(-theta, np.tile([0.0, 1.0], (len(idx), 1)))
            vp = gripper.speed * n
            v, omega = batch_point_push(r, n, vp, mu_pusher, c)
            dt = h / gripper.speed
            disp = _rotate(theta, _se2_displacement(v, omega, dt))
            move[touch, 0] = disp[:, 0]
            move[touch, 1] = disp[:, 1] - h
            move[touch, 2] = omega * dt
        move[flat, 1] = 0.0
        qa = qa + move
        if np.any(touch):  # a turn past flat: the face lands on the palm (the event, exactly)
            rows = np.flatnonzero(touch)
            after = np.argmin(footprint(vertices, qa[rows])[..., 1], axis=1)
            crossed = after != idx
            if np.any(crossed):
                d = vertices[after[crossed]] - vertices[idx[crossed]]
                flat_angle = np.arctan2(-d[:, 1], d[:, 0])
                current = qa[rows[crossed], 2]
                qa[rows[crossed], 2] = (
                    current + np.remainder(flat_angle - current + np.pi / 2, np.pi) - np.pi / 2
                )
        feet = footprint(vertices, qa)
        qa[:, 1] += np.maximum(0.0, -feet[..., 1].min(axis=1))  # stays on the palm
        feet = footprint(vertices, qa)
        out = (np.abs(feet[..., 0]) > half) & (feet[..., 1] < length)
        through_tip = out & (before >= length)
        tip = np.array([[-half, length], [half, length]])
        poke = np.zeros(len(active), dtype=bool)
        for corner in tip:
            poke |= _contains(feet, corner)
        hit = np.any(through_tip, axis=1) | poke
        over = np.where(out & ~through_tip, np.abs(feet[..., 0]) - half, 0.0)
        push = np.where(np.any(feet[..., 0] > half, axis=1), -over.max(axis=1), over.max(axis=1))
        qa[:, 0] += push
        q[active] = qa
        struck[active[hit]] = True
    feet = footprint(vertices, q)
    captured = ~struck & _inside_pocket(feet, half, length, 1e-6 * size)
    return SweepResult(captured, struck, q, steps, seated_at)


def _contains(feet: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Whether the convex counter-clockwise footprints ``(B, V, 2)`` contain ``point``."""
    a, b = feet, np.roll(feet, -1, axis=1)
    cross = (b[..., 0] - a[..., 0]) * (point[1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
        point[0] - a[..., 0]
    )
    return np.all(cross > 0, axis=1)


def direct_captures(
    gripper: ParallelJawGripper,
    vertices: np.ndarray,
    poses: np.ndarray,
    opening: float | None = None,
    square: float = 0.0,
) -> np.ndarray:
    """Which samples a direct grasp captures (module docstring): ``(B,)``.

    ``poses`` ``(B, 3)``: the object's poses in the hand frame of the grasp; ``square``: the
    squared-up orientation (rad, the grasp's face pair along the closing axis).
    """
    q = np.asarray(poses, dtype=float)
    half = (gripper.max_opening if opening is None else opening) / 2.0
    parts = [PolygonObstacle(p) for p in hand_polygons(gripper, 2.0 * half)]
    clear = ~footprints_collide(footprint(vertices, q), parts, 0.0)
    squared = q.copy()
    squared[:, 2] = square
    nearest = footprint(vertices, squared)[..., 1].min(axis=1)
    return np.asarray(clear & (nearest <= gripper.finger_length))
