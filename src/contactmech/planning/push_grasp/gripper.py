"""The planar parallel-jaw gripper of push–grasp planning: its shape and a direct grasp's
capture region in closed form.

Hand frame (pose ``(x, y, φ)`` in the world): ``x_H`` is the closing axis, ``y_H`` the
approach axis (the fingers point along ``+y_H``), the origin the middle of the palm's inner
face. With the jaws open to ``s`` the fingers are the rectangles ``x ∈ ±[s/2, s/2 + w]``,
``y ∈ [0, ℓ]`` (``w`` the finger's width, ``ℓ`` its length) and the palm the bar
``|x| ≤ s/2 + w``, ``y ∈ [−w, 0]`` (:func:`hand_polygons`). Hand and object both lie on the
table, as in the planar analysis of Dogar & Srinivasa (2010, *Push-grasping with dexterous
hands*, IROS).

A *direct grasp* lowers the open hand at a fixed pose around the object's expected pose and
closes the jaws. For a ``2b × 2a`` box (``b`` along the closing axis) whose pose relative to
the expected one is ``(e_x, e_y, θ)`` in the hand frame, it captures the box when

* no finger lands on it: ``|e_x| + h_x(θ) <= s/2`` with ``h_x = b|cos θ| + a|sin θ|``, the
  box's half-extent along ``x_H``;
* the palm does not land on it: ``y* + e_y − h_y(θ) >= 0`` with ``h_y = a|cos θ| + b|sin θ|``
  and ``y*`` the depth of the expected centre in the pocket;
* the closing jaws, which square the box up (Goldberg 1993, *Orienting polygonal parts
  without sensors*: parallel jaws rotate a box to its nearest face-aligned orientation),
  overlap its faces: ``y* + e_y − a <= ℓ``.

A grasp places the box's near face at the middle of the fingers, ``y* = ℓ/2 + a``. For pose
errors uniform in ``|e_x| <= D_x``, ``|e_y| <= D_y``, ``|θ| <= Θ`` (``Θ < π/2``) the
captured fraction is (:func:`direct_capture_fraction`)

    P = (1/Θ) ∫₀^Θ F_x(θ) F_y(θ) dθ,
    F_x = clip((s/2 − h_x(θ)) / D_x, 0, 1),
    F_y = clip((U − max(−D_y, h_y(θ) − y*)) / (2 D_y), 0, 1),   U = min(D_y, ℓ + a − y*),

which is integrated exactly: the clips switch where ``p cos θ + q sin θ = c``
(``θ = atan2(q, p) ± acos(c / hypot(p, q))``), and between switches the integrand is a
product of two terms ``k₀ + k_c cos θ + k_s sin θ``, whose antiderivative is elementary.

>>> g = ParallelJawGripper(max_opening=0.1, finger_width=0.01, finger_length=0.03)
>>> round(direct_capture_fraction(g, (0.02, 0.03), (0.02, 0.02, 0.0)), 6)  # ℓ/(2 D_y)
0.75
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import finite_float, nonnegative_float, positive_float

__all__ = [
    "SHORT",
    "ParallelJawGripper",
    "direct_capture_fraction",
    "grasp_depth",
    "hand_polygons",
    "to_hand",
    "to_world",
]


#: Pieces of the capture integral shorter than this (rad) are integrated by the midpoint rule.
SHORT = 1e-5


@dataclass(frozen=True)
class ParallelJawGripper:
    """A planar parallel-jaw gripper: ``max_opening`` (m, between the fingers' inner faces),
    ``finger_width`` and ``finger_length`` (m), the fingers' ``mu``, the reachable hand angles
    ``yaw`` ``(low, high)`` (rad, world) and the hand's ``speed`` (m/s) when it pushes."""

    max_opening: float
    finger_width: float
    finger_length: float
    mu: float = 0.5
    yaw: tuple[float, float] = (-math.pi, math.pi)
    speed: float = 0.05

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        where = "gripper"
        set_(self, "max_opening", positive_float(self.max_opening, "max_opening", where))
        set_(self, "finger_width", positive_float(self.finger_width, "finger_width", where))
        set_(self, "finger_length", positive_float(self.finger_length, "finger_length", where))
        set_(self, "mu", nonnegative_float(self.mu, "mu", where))
        set_(self, "speed", positive_float(self.speed, "speed", where))
        if len(tuple(self.yaw)) != 2:
            raise InputError("yaw", self.yaw, "must be [low, high] (rad)", where)
        low, high = (finite_float(v, "yaw", where) for v in self.yaw)
        if not low <= high:
            raise InputError("yaw", self.yaw, "must be [low, high] with low <= high", where)
        set_(self, "yaw", (low, high))

    def reachable(self, angle: float) -> float | None:
        """``angle`` (rad) moved by a multiple of 2π into :attr:`yaw`, or None if it cannot be."""
        low, high = self.yaw
        turned = low + (angle - low) % (2.0 * math.pi)
        return turned if turned <= high + 1e-12 else None


def hand_polygons(gripper: ParallelJawGripper, opening: float) -> tuple[np.ndarray, ...]:
    """The two fingers and the palm, counter-clockwise vertices ``(4, 2)`` in the hand frame,
    the jaws open to ``opening`` (module docstring).

    >>> g = ParallelJawGripper(0.08, 0.01, 0.04)
    >>> [p.min(axis=0).round(3).tolist() for p in hand_polygons(g, 0.08)]
    [[-0.05, 0.0], [0.04, 0.0], [-0.05, -0.01]]
    """
    s, w, ell = opening / 2.0, gripper.finger_width, gripper.finger_length

    def rect(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    return (rect(-s - w, -s, 0.0, ell), rect(s, s + w, 0.0, ell), rect(-s - w, s + w, -w, 0.0))


def to_world(pose: Any, points: np.ndarray) -> np.ndarray:
    """Points ``(..., 2)`` of the frame at ``pose`` ``(x, y, φ)`` in the world."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    p = np.asarray(points, dtype=float)
    return np.stack(
        [pose[0] + c * p[..., 0] - s * p[..., 1], pose[1] + s * p[..., 0] + c * p[..., 1]], -1
    )


def to_hand(hand: Any, pose: Any) -> np.ndarray:
    """World poses ``(..., 3)`` expressed in the frame at ``hand`` ``(x, y, φ)``."""
    q = np.asarray(pose, dtype=float)
    c, s = math.cos(hand[2]), math.sin(hand[2])
    dx, dy = q[..., 0] - hand[0], q[..., 1] - hand[1]
    return np.stack([c * dx + s * dy, -s * dx + c * dy, q[..., 2] - hand[2]], -1)


def grasp_depth(gripper: ParallelJawGripper, half_depth: float) -> float:
    """``y*``: the expected centre's depth in the pocket, the near face at the fingers'
    middle (``ℓ/2 + a``, ``a`` the object's half-extent along the approach)."""
    return gripper.finger_length / 2.0 + half_depth


def _trig_roots(p: float, q: float, c: float, lo: float, hi: float) -> list[float]:
    """The ``θ ∈ (lo, hi)`` with ``p cos θ + q sin θ = c``."""
    r = math.hypot(p, q)
    if r == 0.0 or abs(c) > r:
        return []
    phi, delta = math.atan2(q, p), math.acos(c / r)
    out = []
    for base in (phi - delta, phi + delta):
        for k in (-1, 0, 1):
            t = base + 2.0 * math.pi * k
            if lo < t < hi:
                out.append(t)
    return out


def _antiderivative(
    f: tuple[float, float, float], g: tuple[float, float, float], t: float
) -> float:
    """``∫ (f₀ + f_c cos + f_s sin)(g₀ + g_c cos + g_s sin) dθ`` at ``t``."""
    a0, ac, as_ = f
    b0, bc, bs = g
    s, c = math.sin(t), math.cos(t)
    return (
        a0 * b0 * t
        + (a0 * bc + ac * b0) * s
        - (a0 * bs + as_ * b0) * c
        + ac * bc * (t / 2.0 + math.sin(2.0 * t) / 4.0)
        + as_ * bs * (t / 2.0 - math.sin(2.0 * t) / 4.0)
        + (ac * bs + as_ * bc) * s * s / 2.0
    )


def direct_capture_fraction(
    gripper: ParallelJawGripper,
    half_size: Sequence[float],
    uncertainty: Sequence[float],
    opening: float | None = None,
) -> float:
    """The fraction of the uncertainty region a direct grasp captures (module docstring).

    ``half_size``: ``(b, a)`` the box's half-extents along the closing and the approach axis
    (m); ``uncertainty``: ``(D_x, D_y, Θ)`` (m, m, rad; ``Θ < π/2``, zeros allowed);
    ``opening``: the jaws' opening (default ``max_opening``).
    """
    b, a = (positive_float(v, "half_size") for v in half_size)
    dx, dy, big = (nonnegative_float(v, "uncertainty") for v in uncertainty)
    if big >= math.pi / 2:
        raise InputError("uncertainty", big, "the angle bound must be < pi/2 rad")
    s2 = (gripper.max_opening if opening is None else positive_float(opening, "opening")) / 2
    depth = grasp_depth(gripper, a)
    upper = gripper.finger_length + a - depth

    def fx(t: float) -> float:
        h = b * math.cos(t) + a * math.sin(t)
        if dx == 0.0:
            return 1.0 if h <= s2 else 0.0
        return min(1.0, max(0.0, (s2 - h) / dx))

    def fy(t: float) -> float:
        h = a * math.cos(t) + b * math.sin(t)
        top, bottom = min(dy, upper), max(-dy, h - depth)
        if dy == 0.0:
            return 1.0 if bottom <= 0.0 <= top else 0.0
        return min(1.0, max(0.0, (top - bottom) / (2.0 * dy)))

    if big == 0.0:
        return fx(0.0) * fy(0.0)
    # the linear pieces of F_x and F_y as (k0, kc, ks), chosen at each sub-interval's middle
    cuts = {0.0, big}
    for p, q, c in (
        (b, a, s2 - dx),
        (b, a, s2),
        (a, b, depth - dy),
        (a, b, depth + min(dy, upper)),
    ):
        cuts.update(_trig_roots(p, q, c, 0.0, big))
    edges = sorted(cuts)
    total = 0.0
    for lo, hi in itertools.pairwise(edges):
        mid = 0.5 * (lo + hi)
        f: tuple[float, float, float] = (fx(mid), 0.0, 0.0)
        if dx > 0 and 0.0 < f[0] < 1.0:
            f = (s2 / dx, -b / dx, -a / dx)
        g: tuple[float, float, float] = (fy(mid), 0.0, 0.0)
        sloped = a * math.cos(mid) + b * math.sin(mid) - depth > -dy
        if dy > 0 and sloped and 0.0 < g[0] < 1.0:
            g = ((min(dy, upper) + depth) / (2 * dy), -a / (2 * dy), -b / (2 * dy))
        if hi - lo < SHORT:  # the antiderivatives would cancel: the midpoint rule is exact to
            total += fx(mid) * fy(mid) * (hi - lo)  # (hi - lo)³, far below rounding here
        else:
            total += _antiderivative(f, g, hi) - _antiderivative(f, g, lo)
    return min(1.0, max(0.0, total / big))
