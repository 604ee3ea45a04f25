"""The pivoting block: its setup, kinematics on the arc, contact maps and quasi-dynamic replay.

A rectangular block of size ``(a, b)`` (body frame at its centre of mass, axes along its
sides), mass ``m`` and inertia ``I`` about the centre, pose ``q = (x, y, θ)`` in the world,
stands on a horizontal table whose surface passes through the pivot corner ``c``. The pivot
corner is the block's lower-left corner ``r_c = (−a/2, −b/2)`` (body frame); the block turns
counter-clockwise about it, lifting its right side. While the corner sticks the pose lies on
the arc

    ``p(θ) = c − R(θ) r_c``,   ``q(θ) = (p(θ), θ)``,

and the other corners stay above the table for ``0 <= θ <= π/2``.

The quasi-dynamic model (derived in :mod:`contactmech.planning.pivot`)::

    q_{t+1} = q_t + h² M⁻¹ (τ_t + Σ_i J_iᵀ(q_t) f_{i,t} − g),   M = diag(m, m, I),
    g = (0, m g, 0)

Velocity does not carry over from step to step: each step starts at rest, so the wrench of a
step is what moves the block by ``q_{t+1} − q_t`` in ``h`` from rest (and holds it against
gravity). ``τ_t`` is the robot's wrench at the centre in world axes ``(f_x, f_y, τ)``;
``J_iᵀ f_i`` maps contact ``i``'s force, in its own frame ``(f_n, f_t)`` (normal into the
block, ``t = z × n``, :func:`~contactmech.contact.contact_frame`), to a wrench about the
centre, ``(F, (P_i − p) × F)`` with ``F = [n t] f_i`` and ``P_i`` the contact point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.contact import contact_frame
from contactmech.errors import InputError
from contactmech.result import TextEnum
from contactmech.spatial import cross2, rot2
from contactmech.validation import (
    finite_array,
    finite_float,
    positive_float,
    positive_int,
    vector,
    weight_matrix,
)

__all__ = [
    "PivotReplay",
    "PivotSetup",
    "PivotVariant",
    "arc_pose",
    "contact_maps",
    "pivot_setup",
    "replay_pivot",
]

#: The table's normal (world, into the block) and its contact frame ``(n, t)``.
TABLE_NORMAL = np.array([0.0, 1.0])

#: Most steps a plan may have (the QP has about 7 variables a step).
MAX_STEPS = 100_000


class PivotVariant(TextEnum):
    """What drives the block: a wrench at its centre, or one finger contact on a face."""

    WRENCH = "wrench"
    FINGER = "finger"


@dataclass(frozen=True)
class PivotSetup:
    """A validated pivoting problem (see :func:`pivot_setup` for the meaning of each field).

    ``finger_point`` / ``finger_normal`` (body frame, ``(2,)``; the normal points into the
    block) and ``finger_mu`` are ``None`` for the wrench variant. ``Q_w`` is ``(3, 3)``,
    ``Q_f`` is ``(k, k)`` with ``k = 2`` (table) or ``4`` (table, finger).
    """

    size: np.ndarray
    mass: float
    inertia: float
    goal_angle: float
    start_angle: float
    steps: int
    time_step: float
    mu: float
    corner: np.ndarray
    variant: PivotVariant
    finger_point: np.ndarray | None
    finger_normal: np.ndarray | None
    finger_mu: float | None
    gravity: float
    Q_w: np.ndarray
    Q_f: np.ndarray

    @property
    def corner_body(self) -> np.ndarray:
        """The pivot corner in the body frame, ``(−a/2, −b/2)``."""
        return -0.5 * self.size

    @property
    def mass_matrix(self) -> np.ndarray:
        """``M = diag(m, m, I)``, ``(3, 3)``."""
        return np.diag([self.mass, self.mass, self.inertia])

    @property
    def gravity_wrench(self) -> np.ndarray:
        """``g = (0, m g, 0)``: the generalised gravity force of the model (``−g`` pulls)."""
        return np.array([0.0, self.mass * self.gravity, 0.0])

    @property
    def contact_names(self) -> tuple[str, ...]:
        """The contacts, in the order of the force arrays: ``table`` and maybe ``finger``."""
        return ("table", "finger") if self.variant is PivotVariant.FINGER else ("table",)

    @property
    def mus(self) -> tuple[float, ...]:
        """Each contact's friction coefficient, in :attr:`contact_names` order."""
        if self.finger_mu is None:
            return (self.mu,)
        return (self.mu, self.finger_mu)

    def times(self) -> np.ndarray:
        """``t_k = k h``, ``(T + 1,)``."""
        return self.time_step * np.arange(self.steps + 1)

    def desired_angles(self) -> np.ndarray:
        """The desired arc's angles, evenly spaced from start to goal, ``(T + 1,)``."""
        return np.linspace(self.start_angle, self.goal_angle, self.steps + 1)

    def desired_poses(self) -> np.ndarray:
        """``q^d_k = q(θ^d_k)`` on the arc about the corner, ``(T + 1, 3)``."""
        return np.array([arc_pose(self, float(t)) for t in self.desired_angles()])


def _weight(value: Any, size: int, name: str) -> np.ndarray:
    """A symmetric positive-semidefinite weight: ``None`` (identity), a number or a matrix."""
    if value is not None and np.ndim(value) == 0:
        return finite_float(value, name, low=0.0) * np.eye(size)
    return weight_matrix(value, size, name)


def _face_normal(point: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The inward normal (body frame) of the one face ``point`` lies on."""
    half = 0.5 * size
    tol = 1e-9 * float(size.max())
    faces = [
        (abs(point[0] - half[0]) <= tol, (-1.0, 0.0)),
        (abs(point[0] + half[0]) <= tol, (1.0, 0.0)),
        (abs(point[1] - half[1]) <= tol, (0.0, -1.0)),
        (abs(point[1] + half[1]) <= tol, (0.0, 1.0)),
    ]
    inside = bool(np.all(np.abs(point) <= half + tol))
    on = [normal for hit, normal in faces if hit]
    if not inside or not on:
        raise InputError("finger_point", point.tolist(), "must lie on a face of the block")
    if len(on) > 1:
        raise InputError("finger_point", point.tolist(), "is a corner (two faces): move it")
    return np.array(on[0])


def pivot_setup(
    size: Any,
    mass: float,
    goal_angle: float,
    *,
    inertia: float | None = None,
    start_angle: float = 0.0,
    steps: int = 20,
    time_step: float = 0.05,
    mu: float = 0.5,
    corner: Any = (0.0, 0.0),
    variant: str | PivotVariant = "wrench",
    finger_point: Any = None,
    finger_mu: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    Q_w: Any = None,
    Q_f: Any = None,
) -> PivotSetup:
    """Validate the arguments of :func:`~contactmech.planning.plan_pivot` into a setup.

    ``size``: ``(a, b)`` in m; ``inertia`` about the centre (default ``m (a² + b²) / 12``);
    angles in radians with ``0 <= start_angle, goal_angle <= π/2`` and distinct; ``steps``
    ``T``; ``time_step`` ``h`` in s; ``mu`` the table's friction at the corner; ``corner``
    the pivot corner's world position ``(x, y)`` (the table's height is its ``y``);
    ``finger_point`` the finger's contact point on a face, body frame (variant ``finger``
    only) and ``finger_mu`` its friction; ``Q_w``, ``Q_f`` a number (times ``I``) or a
    symmetric positive-semidefinite matrix (identity when omitted).
    """
    try:
        kind = PivotVariant(variant)
    except ValueError:
        raise InputError("variant", variant, "must be wrench or finger") from None
    dims = vector(size, "size", 2)
    if not np.all(dims > 0.0):
        raise InputError("size", dims.tolist(), "must be positive")
    m = positive_float(mass, "mass")
    inertia_value = m * float(dims @ dims) / 12.0 if inertia is None else inertia
    big_i = positive_float(inertia_value, "inertia")
    half_pi = math.pi / 2
    goal = finite_float(goal_angle, "goal_angle", low=0.0, high=half_pi)
    start = finite_float(start_angle, "start_angle", low=0.0, high=half_pi)
    if goal == start:
        raise InputError("goal_angle", goal_angle, "must differ from start_angle")
    n = positive_int(steps, "steps")
    if n > MAX_STEPS:
        raise InputError("steps", steps, f"must be <= {MAX_STEPS}")
    h = positive_float(time_step, "time_step")
    point = normal = None
    fmu = None
    if kind is PivotVariant.FINGER:
        if finger_point is None:
            raise InputError("finger_point", None, "is required for the finger variant")
        point = vector(finger_point, "finger_point", 2)
        normal = _face_normal(point, dims)
        fmu = finite_float(0.5 if finger_mu is None else finger_mu, "finger_mu", low=0.0)
        if Q_w is not None:
            raise InputError("Q_w", Q_w, "has no use in the finger variant (no robot wrench)")
    elif finger_point is not None or finger_mu is not None:
        field = "finger_point" if finger_point is not None else "finger_mu"
        raise InputError(
            field,
            finger_point if finger_point is not None else finger_mu,
            "belongs to the finger variant (variant: finger)",
        )
    k = 4 if kind is PivotVariant.FINGER else 2
    return PivotSetup(
        size=dims,
        mass=m,
        inertia=big_i,
        goal_angle=goal,
        start_angle=start,
        steps=n,
        time_step=h,
        mu=finite_float(mu, "mu", low=0.0),
        corner=vector(corner, "corner", 2),
        variant=kind,
        finger_point=point,
        finger_normal=normal,
        finger_mu=fmu,
        gravity=finite_float(gravity, "gravity", low=0.0),
        Q_w=_weight(Q_w, 3, "Q_w"),
        Q_f=_weight(Q_f, k, "Q_f"),
    )


def arc_pose(setup: PivotSetup, theta: float) -> np.ndarray:
    """The pose ``(c − R(θ) r_c, θ)`` with the pivot corner at ``c``, ``(3,)``."""
    p = setup.corner - rot2(theta) @ setup.corner_body
    return np.array([p[0], p[1], theta])


def contact_maps(setup: PivotSetup, pose: np.ndarray) -> list[np.ndarray]:
    """``J_iᵀ`` at ``pose`` for each contact (table, then finger): ``(3, 2)`` matrices that
    map a force ``(f_n, f_t)`` in the contact's frame to its wrench about the centre.

    The table acts at the pivot corner with normal ``(0, 1)``; the finger at its body point,
    with the face's inward normal rotated into the world.
    """
    rot = rot2(float(pose[2]))
    centre = pose[:2]
    contacts = [(centre + rot @ setup.corner_body, TABLE_NORMAL)]
    if setup.finger_point is not None and setup.finger_normal is not None:
        contacts.append((centre + rot @ setup.finger_point, rot @ setup.finger_normal))
    maps = []
    for point, normal in contacts:
        frame = contact_frame(normal)
        arm = point - centre
        maps.append(np.vstack([frame, cross2(arm, frame.T)[None, :]]))
    return maps


@dataclass(frozen=True)
class PivotReplay:
    """Poses ``(T + 1, 3)`` and table forces ``(T, 2)`` of a replay (:func:`replay_pivot`),
    the largest distance (m) of the replayed corner from its place, and the number of steps
    solved (``residual`` is ``inf`` and the remaining poses repeat when a step has no
    solution)."""

    poses: np.ndarray
    table_forces: np.ndarray
    residual: float
    iterations: int


def _nearest_root(f: Any, theta: float) -> float | None:
    """The root of ``f`` (vectorised over angles) nearest ``theta`` within ±π, or None."""
    from scipy.optimize import brentq

    grid = theta + np.linspace(-math.pi, math.pi, 1441)
    values = f(grid)
    exact = np.flatnonzero(values == 0.0)
    change = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    candidates = [float(grid[i]) for i in exact]
    for i in change:
        candidates.append(
            float(
                brentq(
                    lambda x: float(f(np.array([x]))[0]),
                    grid[i],
                    grid[i + 1],
                    xtol=1e-15,
                    rtol=1e-15,
                )
            )
        )
    if not candidates:
        return None
    return min(candidates, key=lambda x: abs(x - theta))


def replay_pivot(setup: PivotSetup, inputs: np.ndarray) -> PivotReplay:
    """Replay the robot's inputs in the quasi-dynamic model, the table reacting at the corner.

    ``inputs``: ``(T, 3)`` robot wrenches at the centre (variant ``wrench``) or ``(T, 2)``
    finger forces in the finger's frame (variant ``finger``). Each step starts at the
    replay's own pose ``q_t`` and finds the table force ``λ`` that keeps the corner where it
    is, with ``u_t`` the robot's wrench (``J_fingerᵀ(q_t) f_t`` for a finger)::

        q_{t+1} = q_t + h² M⁻¹ (u_t + J_tableᵀ(q_t) λ − g),
        p_{t+1} + R(θ_{t+1}) r_c = c                     (two equations: λ has two entries)

    The corner force cannot do work about the corner: with ``n = J_1 × J_2`` (the cross
    product of the two columns of ``J_tableᵀ``, so ``nᵀ J_tableᵀ = 0``) the step's angle
    solves the scalar equation ``nᵀ (M (q(θ) − q_t) − h² (u_t − g)) = 0`` on the arc ``q(θ)``;
    its root nearest ``θ_t`` (the least rotation; bracketed on a grid over ±π and refined by
    Brent's method) gives ``λ`` by least squares, and ``q_{t+1}`` is then computed from the
    update above, so ``residual`` (the corner's distance from ``c``) checks the whole step.
    The replay does not impose the friction cone; a plan's forces are inside it. It is open
    loop: the block is an inverted pendulum about its corner, so a difference in the inputs
    (or round-off) grows by about ``1 + h² m g ℓ / I_c`` a step (``ℓ`` the centre's distance
    from the corner, ``I_c`` the inertia about it): long steps of small blocks amplify it.
    """
    T = setup.steps
    width = 2 if setup.variant is PivotVariant.FINGER else 3
    u_all = finite_array(inputs, "inputs", shape=(T, width))
    mdiag = np.diag(setup.mass_matrix)
    h2 = setup.time_step**2
    poses = np.zeros((T + 1, 3))
    poses[0] = arc_pose(setup, setup.start_angle)
    table = np.zeros((T, 2))
    worst = 0.0
    count = 0
    rc = setup.corner_body
    for t in range(T):
        q = poses[t]
        maps = contact_maps(setup, q)
        u = u_all[t] if width == 3 else maps[1] @ u_all[t]
        jt = maps[0]
        normal = np.cross(jt[:, 0], jt[:, 1])
        push = h2 * (u - setup.gravity_wrench)

        def work(
            thetas: np.ndarray,
            q: np.ndarray = q,
            normal: np.ndarray = normal,
            push: np.ndarray = push,
        ) -> np.ndarray:
            c, s = np.cos(thetas), np.sin(thetas)
            px = setup.corner[0] - (c * rc[0] - s * rc[1])
            py = setup.corner[1] - (s * rc[0] + c * rc[1])
            dq = np.stack([px - q[0], py - q[1], thetas - q[2]])
            return np.asarray(normal @ (mdiag[:, None] * dq - push[:, None]))

        theta = _nearest_root(work, float(q[2]))
        count += 1
        if theta is None:  # no angle balances the step: the corner cannot hold
            worst = math.inf
            poses[t + 1 :] = q
            break
        target = arc_pose(setup, theta)
        rhs = mdiag * (target - q) / h2 - (u - setup.gravity_wrench)
        lam = np.linalg.lstsq(jt, rhs, rcond=None)[0]
        nxt = q + h2 * (u + jt @ lam - setup.gravity_wrench) / mdiag
        phi = nxt[:2] + rot2(float(nxt[2])) @ rc - setup.corner
        worst = max(worst, float(np.abs(phi).max()))
        poses[t + 1] = nxt
        table[t] = lam
    return PivotReplay(poses=poses, table_forces=table, residual=worst, iterations=count)
