"""Closed-form Dubins-like connections between two slider poses with sticking primitives.

A push segment is a :class:`~contactmech.planning.push.primitives.Primitive` held for a
duration ``t``: the pose moves as ``q ← q ∘ exp(t ξ)`` (``ξ`` the primitive's constant body
twist, the SE(2) exponential of :func:`~contactmech.pushing.trajectory.se2_step`). A
*connection* is a word turn–straight–turn ``A S C`` (Dubins 1957's CSC words; Lynch & Mason
1996 show the stably pushed slider is a Dubins-like car with a bounded curvature) whose
turns may be missing, and each of whose three pushes may use a different face; or two
straight pushes on two faces ``S₁ S₂`` (a sideways step without turning, the word a car
lacks).

Solving ``A S C`` exactly. A turn rotates the slider about its centre of rotation, a fixed
body point ``b`` (world point ``c``). Track the body point ``b_C`` (the centre of the last
turn): through ``A`` it circles ``c_A``, through ``S`` it translates by ``s R(θ₁) û`` (``û``
the straight push's unit direction, ``θ₁`` the heading after ``A``), and through ``C`` it must
stay at ``c_C = p_g + R(θ_g) b_C``. So, with ``D = c_C − c_A`` and ``Δb = b_C − b_A``,

    R(−θ₁) D = Δb + s û,     hence   s = −Δb·û ± √((Δb·û)² − |Δb|² + |D|²),

and ``θ₁ = ∠D − ∠(Δb + s û)``; the turn angles are ``θ₁ − θ₀`` and ``θ_g − θ₁`` taken
modulo 2π with the sign of each turn's ``ω``, the durations those angles over ``ω`` and
``s`` over the straight push's speed. A word with a missing turn fixes ``θ₁`` (``θ₀`` or
``θ_g``) and holds only when the remaining offset is along ``û`` (one push straight ahead is
the word ``S``), and a single turn ``A`` holds when the goal lies on its circle. Every
solution is re-checked by composing its segments (error below ``CONNECT_TOLERANCE``).

The cost of a connection is the pusher's path length (m), ``speed · Σ t``, plus
``switch_cost`` for every change of face (from ``face`` before the connection too).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from contactmech.planning.push.primitives import Primitive

__all__ = [
    "CONNECT_TOLERANCE",
    "Connection",
    "Segment",
    "connect",
    "end_pose",
    "se2_poses",
]

#: Largest composed end-pose error (m and rad, relative to 1 + the distance) of a connection.
CONNECT_TOLERANCE = 1e-9
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Segment:
    """One push: ``primitive`` held for ``duration`` (s)."""

    primitive: Primitive
    duration: float


@dataclass(frozen=True)
class Connection:
    """A word of segments and its ``cost`` (m, module docstring)."""

    segments: tuple[Segment, ...]
    cost: float


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def se2_poses(pose: np.ndarray, twist: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Poses ``(N, 3)`` of ``pose ∘ exp(t ξ)`` for each ``t`` in ``times`` ``(N,)``.

    The exponential of :func:`~contactmech.pushing.trajectory.se2_step`, vectorised.

    >>> se2_poses(np.zeros(3), np.array([1.0, 0.0, math.pi]), np.array([0.0, 1.0])).round(6) + 0.0
    array([[0.      , 0.      , 0.      ],
           [0.      , 0.63662 , 3.141593]])
    """
    t = np.asarray(times, dtype=float)
    phi = float(twist[2]) * t
    small = np.abs(phi) < 1e-8
    safe = np.where(small, 1.0, phi)
    a = np.where(small, 1.0 - phi * phi / 6.0, np.sin(safe) / safe)
    b = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
    ux, uy = float(twist[0]) * t, float(twist[1]) * t
    dx, dy = a * ux - b * uy, b * ux + a * uy
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    return np.column_stack([pose[0] + c * dx - s * dy, pose[1] + s * dx + c * dy, pose[2] + phi])


def end_pose(pose: np.ndarray, segments: Sequence[Segment]) -> np.ndarray:
    """The pose ``(3,)`` after the ``segments`` from ``pose`` (scalar :func:`se2_poses`)."""
    x, y, th = (float(v) for v in pose)
    for seg in segments:
        ux, uy, om = (float(v) * seg.duration for v in seg.primitive.twist)
        if abs(om) < 1e-8:
            a, b = 1.0 - om * om / 6.0, om / 2.0
        else:
            a, b = math.sin(om) / om, (1.0 - math.cos(om)) / om
        dx, dy = a * ux - b * uy, b * ux + a * uy
        c, s = math.cos(th), math.sin(th)
        x, y, th = x + c * dx - s * dy, y + s * dx + c * dy, th + om
    return np.array([x, y, th])


def _wrap_signed(angle: float, sign: float) -> float:
    """``angle`` modulo 2π in ``[0, 2π)`` (sign > 0) or ``(−2π, 0]`` (sign < 0)."""
    a = math.fmod(angle if sign > 0 else -angle, _TWO_PI)
    if a < 0:
        a += _TWO_PI
    if a > _TWO_PI - 1e-12:
        a = 0.0
    return a if sign > 0 else -a


def _angle_error(a: float, b: float) -> float:
    return abs(math.remainder(a - b, _TWO_PI))


def _cost(segments: Sequence[Segment], face: str | None, speed: float, switch_cost: float) -> float:
    cost, current = 0.0, face
    for seg in segments:
        cost += speed * seg.duration
        if current is not None and seg.primitive.face.name != current:
            cost += switch_cost
        current = seg.primitive.face.name
    return cost


def _rotate(theta: float, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(theta), math.sin(theta)
    return c * x - s * y, s * x + c * y


def _word_solutions(
    q0: np.ndarray, qg: np.ndarray, a: Primitive | None, s: Primitive, c: Primitive | None
) -> list[tuple[float, float, float]]:
    """Durations ``(t_A, t_S, t_C)`` solving the word ``A S C`` (module docstring).

    Plain floats: it runs for every word from every pose the search pops.
    """
    x0, y0, th0 = (float(v) for v in q0)
    xg, yg, thg = (float(v) for v in qg)
    speed = math.hypot(float(s.twist[0]), float(s.twist[1]))
    ux, uy = float(s.twist[0]) / speed, float(s.twist[1]) / speed
    scale = 1.0 + math.hypot(xg - x0, yg - y0)
    out = []
    if a is not None and c is not None:
        assert a.cor is not None and c.cor is not None
        ax, ay = (float(v) for v in a.cor)
        bx, by = (float(v) for v in c.cor)
        rx, ry = _rotate(th0, ax, ay)
        gx, gy = _rotate(thg, bx, by)
        dx, dy = xg + gx - x0 - rx, yg + gy - y0 - ry  # D = c_C - c_A
        ex, ey = bx - ax, by - ay  # Δb
        beta = ex * ux + ey * uy
        disc = beta * beta - (ex * ex + ey * ey) + (dx * dx + dy * dy)
        if disc < 0:
            return []
        for root in {-beta + math.sqrt(disc), -beta - math.sqrt(disc)}:
            if root < 0:
                continue
            wx, wy = ex + root * ux, ey + root * uy
            if math.hypot(wx, wy) < 1e-12 * scale:
                continue
            th1 = math.atan2(dy, dx) - math.atan2(wy, wx)
            phi1 = _wrap_signed(th1 - th0, a.omega)
            phi3 = _wrap_signed(thg - th1, c.omega)
            out.append((phi1 / a.omega, root / speed, phi3 / c.omega))
        return out
    if a is None and c is not None:  # S C: the heading is θ0 through S
        assert c.cor is not None
        bx, by = (float(v) for v in c.cor)
        gx, gy = _rotate(thg, bx, by)
        vx, vy = _rotate(-th0, xg + gx - x0, yg + gy - y0)
        vx, vy, th1 = vx - bx, vy - by, th0
    elif a is not None and c is None:  # A S: the heading is θg through S
        assert a.cor is not None
        ax, ay = (float(v) for v in a.cor)
        rx, ry = _rotate(th0, ax, ay)
        vx, vy = _rotate(-thg, xg - x0 - rx, yg - y0 - ry)
        vx, vy, th1 = vx + ax, vy + ay, thg
    else:  # S alone
        if _angle_error(th0, thg) > CONNECT_TOLERANCE:
            return []
        vx, vy = _rotate(-th0, xg - x0, yg - y0)
        th1 = th0
    along = vx * ux + vy * uy
    if along < 0 or abs(ux * vy - uy * vx) > CONNECT_TOLERANCE * scale:
        return []
    t_a = 0.0 if a is None else _wrap_signed(th1 - th0, a.omega) / a.omega
    t_c = 0.0 if c is None else _wrap_signed(thg - th1, c.omega) / c.omega
    return [(t_a, along / speed, t_c)]


def _two_straights(q0: np.ndarray, qg: np.ndarray, s1: Primitive, s2: Primitive) -> list[float]:
    """Durations of two straight pushes ``S₁ S₂`` (two faces, no turn) from ``q0`` to ``qg``:
    ``R(−θ₀)(p_g − p₀) = σ₁ û₁ + σ₂ û₂`` with ``σ₁, σ₂ >= 0`` (needs ``θ_g = θ₀``)."""
    if _angle_error(float(q0[2]), float(qg[2])) > CONNECT_TOLERANCE:
        return []
    basis = np.column_stack([s1.twist[:2], s2.twist[:2]])
    det = float(np.linalg.det(basis))
    if abs(det) < 1e-9 * float(np.hypot(*s1.twist[:2]) * np.hypot(*s2.twist[:2])):
        return []
    t1, t2 = np.linalg.solve(basis, _rot(-float(q0[2])) @ (qg[:2] - q0[:2]))
    return [float(t1), float(t2)] if t1 >= 0 and t2 >= 0 else []


def _single_turn(q0: np.ndarray, qg: np.ndarray, a: Primitive) -> list[float]:
    """Duration of the one turn ``a`` from ``q0`` to ``qg``, when the goal is on its circle."""
    assert a.cor is not None
    ca = q0[:2] + _rot(float(q0[2])) @ a.cor
    miss = _rot(-float(qg[2])) @ (qg[:2] - ca) + a.cor
    if float(np.hypot(*miss)) > CONNECT_TOLERANCE * (1.0 + float(np.hypot(*(qg[:2] - q0[:2])))):
        return []
    return [_wrap_signed(float(qg[2] - q0[2]), a.omega) / a.omega]


def connect(
    start: np.ndarray,
    goal: np.ndarray,
    primitives: Sequence[Primitive],
    face: str | None,
    speed: float,
    switch_cost: float,
) -> list[Connection]:
    """Every re-checked connection ``start → goal`` ``(3,)`` poses, cheapest first.

    ``face``: the face pushing before the connection (None at the start of a plan).

    >>> from contactmech.pushing import box_support, limit_surface
    >>> from contactmech.planning.push.primitives import push_primitives, slider_faces
    >>> box = box_support(0.09, 0.09)
    >>> ls = limit_surface(box, 0.35, 10.33)
    >>> prims = push_primitives(ls, slider_faces(box), 0.3, 0.05)
    >>> best = connect(np.zeros(3), np.array([0.1, 0.0, 0.0]), prims, None, 0.05, 0.02)[0]
    >>> [(s.primitive.label, round(s.duration, 9)) for s in best.segments], round(best.cost, 9)
    ([('left:straight', 2.0)], 0.1)
    """
    q0, qg = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    turns = [p for p in primitives if p.cor is not None]
    straights = [p for p in primitives if p.cor is None]
    scale = 1.0 + float(np.hypot(*(qg[:2] - q0[:2])))
    words: list[tuple[Segment, ...]] = []
    for a in [None, *turns]:
        for s in straights:
            for c in [None, *turns]:
                for durations in _word_solutions(q0, qg, a, s, c):
                    segs = tuple(
                        Segment(p, t)
                        for p, t in zip((a, s, c), durations)
                        if p is not None and t > 1e-12
                    )
                    words.append(segs)
    for a in turns:
        words.extend((Segment(a, t),) for t in _single_turn(q0, qg, a) if t > 0)
    for i, s1 in enumerate(straights):
        for s2 in straights[i + 1 :]:
            for pair in ((s1, s2), (s2, s1)):
                pair_times = _two_straights(q0, qg, *pair)
                if pair_times:
                    words.append(
                        tuple(Segment(p, t) for p, t in zip(pair, pair_times) if t > 1e-12)
                    )
    out, seen = [], set()
    for segs in words:
        key = tuple((s.primitive.label, round(s.duration, 9)) for s in segs)
        if key in seen:
            continue
        seen.add(key)
        end = end_pose(q0, segs)
        if float(np.hypot(*(end[:2] - qg[:2]))) > CONNECT_TOLERANCE * scale:
            continue
        if _angle_error(float(end[2]), float(qg[2])) > CONNECT_TOLERANCE * scale:
            continue
        out.append(Connection(segs, _cost(segs, face, speed, switch_cost)))
    out.sort(key=lambda w: (round(w.cost, 9), len(w.segments)))  # ties: fewest pushes
    return out
