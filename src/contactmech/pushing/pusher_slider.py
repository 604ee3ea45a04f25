"""The pusher-slider model for control: state ``(x, y, θ, p_y)``, input ``(v_n, v_t)``.

A point pusher touches one *face* of a polygonal slider. The state is the slider frame's pose
in the world ``(x, y, θ)`` and the contact's offset ``p_y`` along the face (slider frame, along
the face tangent ``t = z × n`` from the point of the face in line with the centre of friction
along the inward normal ``n``). The input is the pusher's velocity ``(v_n, v_t)`` in the slider
frame, in the face's frame ``(n, t)``.

Face coordinates: about the centre of friction, the contact is at ``(ξ, η)`` with
``ξ = (m - c_f) · n`` (``< 0``: the face is behind the centre) and ``η = p_y``.

Sticking (Lynch, Salisbury & Mason 1992; Hogan & Rodriguez, WAFR 2016, eq. 4): with the
ellipsoidal limit surface ``Λ = diag(f_max², f_max², τ_max²)``, ``c = τ_max / f_max``, the
slider's twist at the centre of friction, in face coordinates, when the contact point moves
with ``w = (w_n, w_t)`` is ::

    v_n' = ((c² + ξ²) w_n + ξ η w_t) / (c² + ξ² + η²)
    v_t' = (ξ η w_n + (c² + η²) w_t) / (c² + ξ² + η²)
    ω    = (ξ v_t' - η v_n') / c²

Motion cone (Lynch et al. 1992; Hogan & Rodriguez eq. 6): the contact velocities of the twists
of the friction-cone edges ``n ± μ_p t`` have slopes ::

    γ_up   = (μ c² - ξ η + μ ξ²) / (c² + η² - μ ξ η)
    γ_down = (-μ c² - ξ η - μ ξ²) / (c² + η² + μ ξ η)

Modes (Hogan & Rodriguez eq. 7): sticking, ``γ_down v_n <= v_t <= γ_up v_n``: ``w = (v_n, v_t)``,
``ṗ_y = 0``; sliding up (``v_t > γ_up v_n``, :class:`~contactmech.pushing.PushMode`'s
``sliding_left``): ``w = (v_n, γ_up v_n)``, ``ṗ_y = v_t - γ_up v_n``; sliding down
(``sliding_right``): ``γ_down`` likewise. The world state moves with ``(ẋ, ẏ) = R(θ) v_o``, ``θ̇ =
ω``, ``v_o`` the twist of the slider-frame origin. :meth:`PusherSlider.linearize` gives the
Jacobians ``A = ∂f/∂x``, ``B = ∂f/∂u`` of each mode in closed form (checked against finite
differences in the tests).

>>> from contactmech.pushing import box_support, limit_surface
>>> box = box_support(0.09, 0.09)
>>> model = pusher_slider(limit_surface(box, 0.35, 1.053 * 9.81), box, "left", 0.3)
>>> model.dynamics([0, 0, 0, 0], [0.05, 0.0], "sticking").round(12) + 0.0
array([0.05, 0.  , 0.  , 0.  ])
>>> [round(g, 4) for g in model.cone(0.0)]
[0.8124, -0.8124]
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.pushing.limit_surface import LimitSurface, LimitSurfaceModel
from contactmech.pushing.support import SupportKind, SupportRegion
from contactmech.spatial import perp
from contactmech.validation import finite_array, nonnegative_float, vector

__all__ = ["Face", "PusherSlider", "PusherSliderMode", "face_of", "pusher_slider"]

#: Named faces of a box: the slider-frame direction of each face's *inward* normal.
FACE_NORMALS = {
    "left": (1.0, 0.0),
    "right": (-1.0, 0.0),
    "bottom": (0.0, 1.0),
    "top": (0.0, -1.0),
}


class PusherSliderMode(enum.Enum):
    """Contact mode of the pusher on its face (Hogan & Rodriguez's three modes)."""

    STICKING = "sticking"
    SLIDING_UP = "sliding_up"
    SLIDING_DOWN = "sliding_down"


@dataclass(frozen=True, eq=False)
class Face:
    """One face of a polygonal slider, slider frame.

    ``origin`` ``(2,)``: the point of the face where ``p_y = 0``; ``normal`` ``(2,)``: inward
    unit normal ``n``; ``tangent``: ``t = z × n``; ``low``, ``high``: the face's ends as
    ``p_y`` values (``low < 0 < high`` unless the centre of friction projects outside);
    ``name``: ``left``/``right``/``top``/``bottom`` or ``"edge k"``.
    """

    origin: np.ndarray
    normal: np.ndarray
    low: float
    high: float
    name: str

    @property
    def tangent(self) -> np.ndarray:
        """``t = z × n`` ``(2,)``."""
        return perp(self.normal)

    def point(self, p_y: float) -> np.ndarray:
        """The contact point ``origin + p_y t`` ``(2,)`` (slider frame)."""
        return self.origin + float(p_y) * self.tangent

    def offset(self, point: Any) -> float:
        """``p_y`` of a slider-frame point ``(2,)`` (its coordinate along ``t``)."""
        return float((np.asarray(point, dtype=float) - self.origin) @ self.tangent)


def face_of(shape: SupportRegion, center: Any, face: Any) -> Face:
    """The :class:`Face` of polygon ``shape`` named ``face`` or holding the point ``face``.

    ``p_y = 0`` is where the line through the centre of friction ``center`` ``(2,)`` along the
    face's normal meets the face (a push there translates the slider).

    >>> from contactmech.pushing.support import box_support
    >>> f = face_of(box_support(0.09, 0.09), [0.0, 0.0], "left")
    >>> f.origin.tolist(), f.normal.tolist(), round(f.high, 6)
    ([-0.045, 0.0], [1.0, 0.0], 0.045)
    """
    if shape.kind is not SupportKind.POLYGON:
        raise InputError("face", face, "the pusher-slider model needs a polygonal slider")
    a = shape.vertices
    b = np.roll(a, -1, axis=0)
    e = b - a
    lengths = np.hypot(e[:, 0], e[:, 1])
    normals = perp(e) / lengths[:, None]
    if isinstance(face, str):
        if face not in FACE_NORMALS:
            raise InputError("face", face, f"must be one of {sorted(FACE_NORMALS)} or a point")
        hits = np.nonzero(np.abs(normals @ np.array(FACE_NORMALS[face]) - 1.0) <= 1e-9)[0]
        if len(hits) != 1:
            raise InputError("face", face, "the slider has no such face (give a contact point)")
        k, name = int(hits[0]), face
    else:
        p = vector(face, "face", 2)
        lam = np.clip(np.einsum("ij,ij->i", p - a, e) / lengths**2, 0.0, 1.0)
        dist = np.hypot(*(p - (a + lam[:, None] * e)).T)
        k = int(np.argmin(dist))
        if dist[k] > 1e-4 * max(shape.size, 1e-300) + 1e-12:
            raise InputError("face", face, "the point is not on the slider's boundary")
        name = f"edge {k}"
    n = normals[k]
    t = perp(n)
    cf = vector(center, "center", 2)
    origin = a[k] + float((cf - a[k]) @ t) * t  # the face point in line with the centre
    ends = sorted(float((v - origin) @ t) for v in (a[k], b[k]))
    if not ends[0] < 0.0 < ends[1]:
        raise InputError("face", face, "the centre of friction does not project onto the face")
    return Face(origin + 0.0, n + 0.0, ends[0], ends[1], name)


def _mode(mode: PusherSliderMode | str) -> PusherSliderMode:
    try:
        return PusherSliderMode(mode)
    except ValueError:
        raise InputError("mode", mode, "must be sticking, sliding_up or sliding_down") from None


@dataclass(frozen=True, eq=False)
class PusherSlider:
    """The pusher-slider model of one face, on an ellipsoidal limit surface.

    ``ls``: the ellipsoidal :class:`~contactmech.pushing.LimitSurface` (``c = τ_max/f_max``,
    twists about ``ls.center``); ``face``: the pushed :class:`Face`; ``mu``: the pusher's
    friction. Arrays: ``state`` ``(4,)`` or ``(K, 4)``, ``u`` ``(2,)`` or ``(K, 2)``.
    Build with :func:`pusher_slider`.
    """

    ls: LimitSurface
    face: Face
    mu: float

    @property
    def xi(self) -> float:
        """``ξ = (origin - c_f) · n``: the face's signed distance along ``n`` from the CoF."""
        return float((self.face.origin - self.ls.center) @ self.face.normal)

    # ------------------------------------------------------------- motion cone

    def cone(self, p_y: Any) -> tuple[Any, Any]:
        """Motion-cone slopes ``(γ_up, γ_down)`` at ``p_y`` (scalars or ``(K,)``)."""
        (gu, gd), _ = self._cone(np.asarray(p_y, dtype=float))
        return (float(gu), float(gd)) if np.ndim(gu) == 0 else (gu, gd)

    def cone_slopes(self, p_y: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(γ_up, γ_down, dγ_up/dp_y, dγ_down/dp_y)`` at ``p_y`` ``(K,)`` (for linearising
        the motion-cone constraints)."""
        (gu, gd), (dgu, dgd) = self._cone(np.asarray(p_y, dtype=float))
        return gu, gd, dgu, dgd

    def _cone(self, eta: np.ndarray) -> tuple[tuple[Any, Any], tuple[Any, Any]]:
        """``(γ_up, γ_down)`` and their derivatives in ``η`` (quotient rule)."""
        c2, xi, mu = self.ls.c**2, self.xi, self.mu
        out, der = [], []
        for m in (mu, -mu):
            num = m * c2 - xi * eta + m * xi * xi
            den = c2 + eta * eta - m * xi * eta
            out.append(num / den)
            der.append((-xi * den - num * (2.0 * eta - m * xi)) / (den * den))
        return (out[0], out[1]), (der[0], der[1])

    def mode_of(self, state: Any, u: Any) -> PusherSliderMode:
        """The mode the motion cone assigns to input ``u`` ``(2,)`` at ``state`` ``(4,)``."""
        s = vector(state, "state", 4)
        v = vector(u, "u", 2)
        gu, gd = self.cone(s[3])
        if v[1] > gu * v[0]:
            return PusherSliderMode.SLIDING_UP
        if v[1] < gd * v[0]:
            return PusherSliderMode.SLIDING_DOWN
        return PusherSliderMode.STICKING

    # ------------------------------------------------------------- dynamics

    def _selector(
        self, eta: np.ndarray, mode: PusherSliderMode
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``w = P u`` and ``ṗ_y = b · u``: ``P (K,2,2)``, ``b (K,2)`` and their η-derivatives."""
        k = eta.shape[0]
        p, dp = np.zeros((k, 2, 2)), np.zeros((k, 2, 2))
        b, db = np.zeros((k, 2)), np.zeros((k, 2))
        p[:, 0, 0] = 1.0
        if mode is PusherSliderMode.STICKING:
            p[:, 1, 1] = 1.0
            return p, dp, b, db
        (gu, gd), (dgu, dgd) = self._cone(eta)
        g, dg = (gu, dgu) if mode is PusherSliderMode.SLIDING_UP else (gd, dgd)
        p[:, 1, 0], dp[:, 1, 0] = g, dg
        b[:, 0], b[:, 1], db[:, 0] = -g, 1.0, -dg
        return p, dp, b, db

    def _sticking_matrix(self, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(v_n', v_t', ω) = M(η) w`` in face coordinates: ``M (K,3,2)`` and ``∂M/∂η``."""
        c2, xi = self.ls.c**2, self.xi
        k = eta.shape[0]
        den = c2 + xi * xi + eta * eta
        dden = 2.0 * eta
        num = np.zeros((k, 2, 2))
        dnum = np.zeros((k, 2, 2))
        num[:, 0, 0], num[:, 0, 1] = c2 + xi * xi, xi * eta
        num[:, 1, 0], num[:, 1, 1] = xi * eta, c2 + eta * eta
        dnum[:, 0, 1], dnum[:, 1, 0], dnum[:, 1, 1] = xi, xi, 2.0 * eta
        lin = num / den[:, None, None]
        dlin = (dnum * den[:, None, None] - num * dden[:, None, None]) / (den**2)[:, None, None]
        m = np.zeros((k, 3, 2))
        dm = np.zeros((k, 3, 2))
        m[:, :2] = lin
        dm[:, :2] = dlin
        m[:, 2] = (xi * lin[:, 1] - eta[:, None] * lin[:, 0]) / c2
        dm[:, 2] = (xi * dlin[:, 1] - lin[:, 0] - eta[:, None] * dlin[:, 0]) / c2
        return m, dm

    def _body_map(self) -> np.ndarray:
        """``(3, 3)``: face-coordinate twist at the CoF → slider-frame twist of the origin."""
        n, t = self.face.normal, self.face.tangent
        cf = self.ls.center
        g = np.zeros((3, 3))
        g[:2, 0], g[:2, 1], g[2, 2] = n, t, 1.0
        g[:2, 2] = -perp(cf)  # v_o = v_cf + ω × (0 - c_f)
        return g

    def _batch(self, state: Any, u: Any) -> tuple[np.ndarray, np.ndarray, bool]:
        s = finite_array(state, "state")
        v = finite_array(u, "u")
        single = s.ndim == 1
        s, v = np.atleast_2d(s), np.atleast_2d(v)
        if s.shape[1:] != (4,) or v.shape[1:] != (2,) or len(s) != len(v):
            raise InputError("state", s.shape, "must be (4,) or (K, 4) with u (2,) or (K, 2)")
        return s, v, single

    def body_twist(self, state: Any, u: Any, mode: PusherSliderMode | str) -> np.ndarray:
        """Slider twist at the centre of friction, slider frame, ``(3,)`` or ``(K, 3)``.

        The quantity :func:`~contactmech.pushing.push_twist` returns.
        """
        s, v, single = self._batch(state, u)
        mode = _mode(mode)
        p, _, _, _ = self._selector(s[:, 3], mode)
        m, _ = self._sticking_matrix(s[:, 3])
        face_twist = np.einsum("kij,kj->ki", m, np.einsum("kij,kj->ki", p, v))
        n, t = self.face.normal, self.face.tangent
        out = np.column_stack([face_twist[:, :1] * n + face_twist[:, 1:2] * t, face_twist[:, 2]])
        return out[0] if single else out

    def dynamics(self, state: Any, u: Any, mode: PusherSliderMode | str) -> np.ndarray:
        """``ẋ = f_mode(x, u)`` ``(4,)`` or ``(K, 4)`` (module docstring)."""
        s, v, single = self._batch(state, u)
        f = self._dynamics(s, v, _mode(mode))
        return f[0] if single else f

    def _dynamics(self, s: np.ndarray, v: np.ndarray, mode: PusherSliderMode) -> np.ndarray:
        p, _, b, _ = self._selector(s[:, 3], mode)
        m, _ = self._sticking_matrix(s[:, 3])
        origin = np.einsum("ij,kj->ki", self._body_map(), np.einsum("kij,kj->ki", m @ p, v))
        co, si = np.cos(s[:, 2]), np.sin(s[:, 2])
        f = np.empty((len(s), 4))
        f[:, 0] = co * origin[:, 0] - si * origin[:, 1]
        f[:, 1] = si * origin[:, 0] + co * origin[:, 1]
        f[:, 2] = origin[:, 2]
        f[:, 3] = np.einsum("ki,ki->k", b, v)
        return f

    def linearize(
        self, state: Any, u: Any, mode: PusherSliderMode | str
    ) -> tuple[np.ndarray, np.ndarray]:
        """Jacobians ``A = ∂f/∂x`` ``(4, 4)`` and ``B = ∂f/∂u`` ``(4, 2)`` of a mode at
        ``(state, u)`` (or stacked ``(K, 4, 4)``, ``(K, 4, 2)``), in closed form.

        ``f = (R(θ) G M(η) P(η) u, ω, b(η) · u)``: ``∂/∂θ`` rotates by ``R'(θ)``, ``∂/∂η``
        differentiates ``M`` and ``P`` (the motion-cone slope), ``B`` is the map itself.

        >>> from contactmech.pushing import box_support, limit_surface
        >>> box = box_support(0.09, 0.09)
        >>> model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
        >>> a, b = model.linearize([0, 0, 0, 0], [0.05, 0.0], "sticking")
        >>> float(a[1, 2]), b[2].round(4)  # ẏ = v θ̃; ω = ξ v_t / (c² + ξ²)
        (0.05, array([  0.    , -14.0157]))
        """
        s, v, single = self._batch(state, u)
        mode = _mode(mode)
        p, dp, b, db = self._selector(s[:, 3], mode)
        m, dm = self._sticking_matrix(s[:, 3])
        g = self._body_map()
        mp = m @ p
        dmp = dm @ p + m @ dp
        body_b = np.einsum("ij,kjl->kil", g, mp)  # (K, 3, 2): u -> origin twist
        body_db = np.einsum("ij,kjl->kil", g, dmp)
        origin = np.einsum("kij,kj->ki", body_b, v)
        d_origin = np.einsum("kij,kj->ki", body_db, v)
        co, si = np.cos(s[:, 2]), np.sin(s[:, 2])
        rot = np.empty((len(s), 2, 2))
        rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1] = co, -si, si, co
        drot = np.empty((len(s), 2, 2))
        drot[:, 0, 0], drot[:, 0, 1], drot[:, 1, 0], drot[:, 1, 1] = -si, -co, co, -si
        a_mat = np.zeros((len(s), 4, 4))
        b_mat = np.zeros((len(s), 4, 2))
        a_mat[:, :2, 2] = np.einsum("kij,kj->ki", drot, origin[:, :2])
        a_mat[:, :2, 3] = np.einsum("kij,kj->ki", rot, d_origin[:, :2])
        a_mat[:, 2, 3] = d_origin[:, 2]
        a_mat[:, 3, 3] = np.einsum("ki,ki->k", db, v)
        b_mat[:, :2] = rot @ body_b[:, :2]
        b_mat[:, 2] = body_b[:, 2]
        b_mat[:, 3] = b
        return (a_mat[0], b_mat[0]) if single else (a_mat, b_mat)


def pusher_slider(ls: LimitSurface, shape: SupportRegion, face: Any, mu: Any) -> PusherSlider:
    """Build the :class:`PusherSlider` of ``face`` (a name or a boundary point ``(2,)``).

    ``ls``: the slider's limit surface; the model always uses its ellipsoid (the same support,
    ``f_max`` and ``τ_max``: :meth:`~contactmech.pushing.LimitSurface.with_model`);
    ``shape``: the polygonal outline; ``mu``: the pusher's friction (``>= 0``).
    """
    mu = nonnegative_float(mu, "mu")
    ellipsoid = ls.with_model(LimitSurfaceModel.ELLIPSOID)
    f = face_of(shape, ellipsoid.center, face)
    if not math.isfinite(ellipsoid.c) or ellipsoid.c <= 0:
        raise InputError("limit_surface", ellipsoid.c, "c = tau_max / f_max must be > 0")
    return PusherSlider(ellipsoid, f, mu)
