"""Sticking-push primitives of a polygonal slider: its named faces and their constant twists.

A *face* is the edge of the slider outline whose outward normal is nearest to one of the
four directions ``left`` (−x), ``right`` (+x), ``top`` (+y) and ``bottom`` (−y) of the slider
frame (within 45°). A point pusher on a face has the inward normal ``n`` (the direction it
pushes), the tangent ``t = z × n = (−n_y, n_x)`` and the contact point ``m + p_y t``, ``m`` the
face's midpoint: for the ``left`` face of a box ``(n, t) = (x̂, ŷ)`` and ``p_y`` is the contact's
``y``, the convention of Hogan & Rodriguez (2016). The pusher velocity is given in the contact
frame, ``(v_n, v_t)``.

A *primitive* is a sticking push with a constant pusher velocity in the slider frame: while it
sticks the slider's body twist is constant, so the slider moves on an exact circular arc (or a
straight line) whatever the limit surface — the fact that makes the planner's paths replay in
the push simulator. Each face gives up to three (Lynch & Mason 1996 plan with the same kind of
finite set of stable pushes):

* ``straight``: the force along ``n`` on the line through the centre of friction — a pure
  translation along ``n`` (a force through the centre of friction is the wrench of a
  translation, for the exact surface as for the ellipsoid);
* ``ccw`` and ``cw``: the force along ``n`` at ``p_y = p_0 ± turn_fraction · L/2`` (``L`` the
  face length, ``p_0`` the straight push's offset): the tightest turns the face offers with a
  force at the middle of the friction cone, so the push sticks with the largest margin on
  both sides (the force along the normal lies inside the cone for every ``μ_p > 0``).

The twist of a force is the limit-surface normal of its wrench
(:func:`~contactmech.pushing.twist_from_wrench`); the pusher velocity is the velocity of the
contact point under that twist, scaled to ``speed``; and the primitive is re-checked with
:func:`~contactmech.pushing.push_twist` (mode sticking, re-checked, the same twist).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contactmech.errors import InputError
from contactmech.pushing.limit_surface import LimitSurface, SolveStatus, twist_from_wrench
from contactmech.pushing.motion_cone import PushMode, push_twist
from contactmech.pushing.support import SupportKind, SupportRegion
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "FACE_NAMES",
    "Primitive",
    "PrimitiveFace",
    "push_primitives",
    "slider_faces",
]

#: The face names, in the order plans list them.
FACE_NAMES = ("left", "right", "top", "bottom")
_OUTWARD = {"left": (-1.0, 0.0), "right": (1.0, 0.0), "top": (0.0, 1.0), "bottom": (0.0, -1.0)}
#: A face's outward normal must be within 45° of its direction.
_FACE_COS = math.cos(math.radians(45.0)) - 1e-12


@dataclass(frozen=True)
class PrimitiveFace:
    """One named face the planner's primitives push on: ``midpoint``, inward ``normal`` and
    ``tangent`` ``(2,)`` (slider frame) and ``half_length`` (m). (The pusher-slider model's
    face, with ends relative to the centre of friction, is
    :class:`contactmech.pushing.pusher_slider.Face`.)"""

    name: str
    midpoint: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    half_length: float

    def point(self, offset: float) -> np.ndarray:
        """The contact point ``m + p_y t`` ``(2,)`` at offset ``p_y``."""
        return self.midpoint + offset * self.tangent

    def contact_frame(self, velocity: np.ndarray) -> np.ndarray:
        """A slider-frame velocity ``(2,)`` as ``(v_n, v_t)``."""
        return np.array([velocity @ self.normal, velocity @ self.tangent])


@dataclass(frozen=True)
class Primitive:
    """A sticking push of constant slider-frame pusher velocity.

    ``kind``: ``straight``, ``ccw`` or ``cw``; ``offset``: ``p_y`` on ``face``; ``point`` the
    contact ``(2,)``; ``velocity``: pusher velocity ``(2,)`` (slider frame, norm ``speed``);
    ``twist``: the body twist ``(u_x, u_y, ω)`` of the slider-frame origin; ``cor``: its
    centre of rotation ``(−u_y/ω, u_x/ω)`` (slider frame; None for a translation).
    """

    face: PrimitiveFace
    kind: str
    offset: float
    point: np.ndarray
    velocity: np.ndarray
    twist: np.ndarray
    cor: np.ndarray | None

    @property
    def omega(self) -> float:
        """The slider's angular velocity (rad/s)."""
        return float(self.twist[2])

    @property
    def label(self) -> str:
        """``face:kind``."""
        return f"{self.face.name}:{self.kind}"


def slider_faces(shape: SupportRegion) -> dict[str, PrimitiveFace]:
    """The named faces of a polygonal outline (module docstring), by name.

    >>> from contactmech.pushing import box_support
    >>> f = slider_faces(box_support(0.09, 0.06))["top"]
    >>> f.midpoint.tolist(), f.normal.tolist(), f.tangent.tolist(), round(f.half_length, 6)
    ([0.0, 0.03], [-0.0, -1.0], [1.0, -0.0], 0.045)
    """
    if shape.kind is not SupportKind.POLYGON:
        raise InputError(
            "slider", shape.kind.value, "push planning needs a polygonal slider (named faces)"
        )
    verts = shape.vertices
    edges = np.roll(verts, -1, axis=0) - verts
    lengths = np.hypot(*edges.T)
    outward = np.column_stack([edges[:, 1], -edges[:, 0]]) / lengths[:, None]  # CCW polygon
    faces = {}
    for name in FACE_NAMES:
        score = outward @ np.array(_OUTWARD[name])
        k = int(np.argmax(score))
        if score[k] < _FACE_COS:
            continue
        normal = -outward[k] + 0.0
        faces[name] = PrimitiveFace(
            name=name,
            midpoint=verts[k] + 0.5 * edges[k],
            normal=normal,
            tangent=np.array([-normal[1], normal[0]]) + 0.0,
            half_length=0.5 * float(lengths[k]),
        )
    return faces


def _origin_twist(twist_cof: np.ndarray, center: np.ndarray) -> np.ndarray:
    """Body twist of the slider-frame origin from the twist about the centre of friction."""
    vx, vy, om = (float(v) for v in twist_cof)
    return np.array([vx + om * float(center[1]), vy - om * float(center[0]), om])


def _primitive(
    ls: LimitSurface,
    face: PrimitiveFace,
    kind: str,
    offset: float,
    mu: float,
    speed: float,
    tolerances: Tolerances,
) -> Primitive | None:
    """The normal-force push at ``offset`` on ``face``, or None when it does not re-check."""
    point = face.point(offset)
    r = point - ls.center
    n = face.normal
    wrench = np.array([n[0], n[1], r[0] * n[1] - r[1] * n[0]])
    res = twist_from_wrench(ls, wrench, tolerances)
    if res.status is not SolveStatus.SOLVED:
        return None
    v, om = res.twist[:2], float(res.twist[2])
    contact_velocity = np.array([v[0] - om * r[1], v[1] + om * r[0]])
    size = float(np.hypot(*contact_velocity))
    if size == 0.0 or contact_velocity @ n <= 0:
        return None
    vp = contact_velocity * (speed / size)
    push = push_twist(ls, point, n, mu, vp, with_cone=True, tolerances=tolerances)
    if push.mode is not PushMode.STICKING or not push.success:
        return None
    twist = _origin_twist(push.twist, ls.center)
    if kind == "straight":
        twist[2] = 0.0  # a force through the centre of friction: exactly a translation
        cor = None
    else:
        if abs(twist[2]) * face.half_length < 1e-9 * speed:
            return None
        kind = "ccw" if twist[2] > 0 else "cw"
        cor = np.array([-twist[1] / twist[2], twist[0] / twist[2]])
    return Primitive(face, kind, offset, point, vp, twist, cor)


def push_primitives(
    ls: LimitSurface,
    faces: dict[str, PrimitiveFace],
    mu: float,
    speed: float,
    turn_fraction: float = 0.8,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> tuple[Primitive, ...]:
    """The primitives (module docstring) of ``faces`` under the limit surface ``ls``.

    ``mu``: the pusher's friction; ``speed``: the pusher speed (m/s); ``turn_fraction`` in
    ``(0, 1)``: the turning contacts' distance from the straight push's, in half face lengths
    (clipped to stay that fraction inside the face).

    >>> from contactmech.pushing import box_support, limit_surface
    >>> box = box_support(0.09, 0.09)
    >>> ls = limit_surface(box, 0.35, 10.33, "exact")
    >>> prims = push_primitives(ls, {"left": slider_faces(box)["left"]}, 0.3, 0.05)
    >>> [(p.kind, round(p.offset, 4)) for p in prims]
    [('straight', 0.0), ('ccw', -0.036), ('cw', 0.036)]
    >>> prims[0].twist.round(12) + 0.0
    array([0.05, 0.  , 0.  ])
    """
    out = []
    for face in faces.values():
        p0 = float((ls.center - face.midpoint) @ face.tangent)
        limit = turn_fraction * face.half_length
        if abs(p0) <= limit:
            straight = _primitive(ls, face, "straight", p0, mu, speed, tolerances)
            if straight is not None:
                out.append(straight)
        turns = []
        for sign in (-1.0, 1.0):
            offset = float(np.clip(p0 + sign * limit, -limit, limit))
            if abs(offset - p0) > 0.1 * limit:
                prim = _primitive(ls, face, "turn", offset, mu, speed, tolerances)
                if prim is not None:
                    turns.append(prim)
        out.extend(sorted(turns, key=lambda p: p.kind))
    return tuple(out)
