"""Pushing with one point pusher: force control, motion cones, contact modes (notes §2.3.2).

Frames and signs
----------------
Everything is in the slider frame; twists are about the centre of friction ``ls.center``.
A pusher contact is a :class:`~contactmech.contact.Contact` at ``point`` with the inward
normal ``n`` (into the slider), its frame ``(n, t)``, ``t = z × n = (-n_y, n_x)``, and its
contact Jacobian ``J`` about the centre of friction: an edge force ``f_c`` (contact frame)
applies the wrench ``J f_c`` and a slider twist ``v`` moves the contact point with ``Jᵀ v``
(contact frame). The friction cone's generators ``(1, ±μ_p)`` (normalised) are the *left*
edge ``f_l ∝ n + μ_p t`` and the *right* edge ``f_r ∝ n - μ_p t``.

Modes: ``sliding_left`` means the pusher slides over the slider towards ``+t`` (the pusher
velocity lies on the ``+t`` side of the motion cone), so the friction it feels points to
``-t`` and the force on the slider is on the left edge ``f_l``; ``sliding_right`` likewise
with ``-t`` and ``f_r``; ``separating`` when the pusher does not move into the slider
(``v_p · n <= 0``).

Position control (Mason 1986; Lynch, Salisbury & Mason 1992; errata §2.3), in three stages:

1. *decide* the mode: edge twists ``v_l, v_r`` = limit-surface normals of the edge wrenches
   ``J f_{l,r}``, motion cone = their contact-point velocities; ``v_p`` inside the cone
   sticks (or, without the cone, the friction ratio of the sticking hypothesis decides);
2. *compute* the twist: sticking ``Jᵀ v = v_p``; for the ellipsoid
   ``v_x = ((c²+x²) v_px + x y v_py)/(c²+x²+y²)``, ``v_y = (x y v_px + (c²+y²) v_py)/(…)``,
   ``ω = (x v_y - y v_x)/c²`` with ``(x, y) = r``; for the exact surface the twist minimising
   the dissipation among those with contact velocity ``v_p`` (a 1-D convex problem whose
   optimality condition says the wrench passes through the contact); sliding
   ``v = κ v_edge`` with ``κ = (v_p · n)/(v_c,edge · n)``;
3. *re-check*: the contact force must be inside (sticking) or on the edge (sliding) of the
   friction cone and the contact velocity must match.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit
from scipy import optimize

from contactmech.contact import Contact, ContactModel, planar_jacobian
from contactmech.friction import cone_generators
from contactmech.pushing.exact_surface import exact_load_kernel, region_arrays
from contactmech.pushing.kinks import contact_wrench
from contactmech.pushing.limit_surface import (
    LimitSurface,
    LimitSurfaceModel,
    SolveStatus,
    limit_surface_wrench,
    twist_from_wrench,
)
from contactmech.result import SolverResult
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import nonnegative_float, vector

__all__ = [
    "ForcePushResult",
    "MotionCone",
    "PushMode",
    "PushResult",
    "contact_point_velocity",
    "force_push",
    "friction_edges",
    "motion_cone",
    "push_twist",
    "pusher_contact",
]

#: Aliases of the pushing entries of :class:`~contactmech.tolerances.Tolerances`.
EDGE_TOLERANCE = DEFAULT_TOLERANCES.push_edge
STICK_CHECK = DEFAULT_TOLERANCES.push_stick_check
MODE_RATIO_TOLERANCE = DEFAULT_TOLERANCES.push_mode_ratio
KINK_TOLERANCE = DEFAULT_TOLERANCES.push_kink
_IDENTITY_NORMAL = np.array([1.0, 0.0])  # contact frame = slider frame


class PushMode(enum.Enum):
    """Mode of a pusher contact (see the module docstring for left/right)."""

    STICKING = "sticking"
    SLIDING_LEFT = "sliding_left"
    SLIDING_RIGHT = "sliding_right"
    SEPARATING = "separating"


#: The old name of :class:`PushMode`, kept for code that imports it from here; not in
#: ``__all__``, so that ``ContactMode`` is one thing: the point mass's
#: (:class:`contactmech.dynamics.ContactMode`).
ContactMode = PushMode


def pusher_contact(point: Any, normal: Any, mu: Any, where: str = "") -> Contact:
    """Validated planar hard :class:`~contactmech.contact.Contact` of a pusher (``(2,)`` each)."""
    mu = nonnegative_float(mu, "mu", where)
    p = vector(point, "point", 2, where)
    n = vector(normal, "normal", 2, where)
    return Contact(point=p, normal=n, mu=mu, where=where)


def friction_edges(mu: float) -> np.ndarray:
    """Unit friction-cone edges in the contact frame, columns (left, right): ``(2, 2)``.

    The core's planar generators ``(1, ±μ)`` divided by ``√(1+μ²)``.

    >>> friction_edges(0.0)
    array([[1., 1.],
           [0., 0.]])
    """
    return cone_generators(ContactModel.HARD, mu, dim=2) / math.sqrt(1.0 + mu * mu) + 0.0


def contact_point_velocity(twist: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Velocity ``(v_x - ω r_y, v_y + ω r_x)`` of the body point ``r`` ``(2,)`` for ``twist``.

    ``Jᵀ v`` of a contact at ``r`` whose frame is the slider frame.

    >>> contact_point_velocity(np.array([1.0, 0.0, 2.0]), np.array([0.0, 1.0]))
    array([-1.,  0.])
    """
    jac = planar_jacobian(np.asarray(r, dtype=float), _IDENTITY_NORMAL, np.zeros(2))
    return jac.T @ np.asarray(twist, dtype=float)


@dataclass(frozen=True)
class MotionCone:
    """Motion cone of a point contact: rows ``(left, right)``.

    ``twists``: ``(2, 3)`` unit edge twists about the centre of friction; ``velocities``:
    ``(2, 2)`` unit contact-point velocities (the cone's edges, slider frame); ``forces``:
    ``(2, 2)`` unit friction-cone edges; ``residual``: worst normality angle of the edges.
    """

    twists: np.ndarray
    velocities: np.ndarray
    forces: np.ndarray
    status: SolveStatus
    message: str
    iterations: int
    residual: float


def _cone(
    ls: LimitSurface, jac: np.ndarray, frame: np.ndarray, mu: float, tolerances: Tolerances
) -> MotionCone:
    edges = friction_edges(mu)
    twists, velocities, worst, iterations = [], [], 0.0, 0
    status = SolveStatus.SOLVED
    for k in range(2):
        res = twist_from_wrench(ls, jac @ edges[:, k], tolerances)
        if res.status is not SolveStatus.SOLVED:
            status = res.status
        worst = max(worst, res.residual)
        iterations += res.iterations
        vc = frame @ (jac.T @ res.twist)
        twists.append(res.twist)
        velocities.append(vc / float(np.hypot(*vc)))
    message = "edges from the limit-surface normals of the friction-cone edges"
    return MotionCone(
        np.array(twists),
        np.array(velocities),
        (frame @ edges).T,
        status,
        message,
        iterations,
        worst,
    )


def motion_cone(
    ls: LimitSurface, point: Any, normal: Any, mu: Any, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> MotionCone:
    """Motion cone of a pusher at ``point`` (slider frame) with inward ``normal`` and ``mu``.

    >>> from contactmech.pushing.limit_surface import limit_surface
    >>> from contactmech.pushing.support import box_support
    >>> ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)
    >>> motion_cone(ls, [-0.045, 0.0], [1.0, 0.0], 0.3).velocities.round(4)
    array([[ 0.7762,  0.6305],
           [ 0.7762, -0.6305]])
    """
    contact = pusher_contact(point, normal, mu)
    return _cone(ls, contact.jacobian(ls.center), contact.frame(), contact.mu, tolerances)


@dataclass(frozen=True, kw_only=True)
class PushResult(SolverResult):
    """Outcome of a position-controlled point push.

    ``twist``: slider body twist ``(3,)`` at the centre of friction (m/s, rad/s) for the
    given pusher velocity; ``contact_velocity``: the slider point's velocity at the contact;
    ``slip``: pusher velocity minus it; ``force``: the contact force ``(2,)`` (N) that
    balances the limit-surface wrench (zero when separating); ``friction_ratio``:
    ``f_t / f_n`` of that force (re-checked against ``μ``); ``cone``: the motion cone
    (None when not asked for); ``residual`` the re-check, accepted up to ``tolerance``
    (``Tolerances.push_residual``); ``method`` the limit-surface model; ``success`` (from
    ``status``).
    """

    mode: PushMode
    twist: np.ndarray
    contact_velocity: np.ndarray
    slip: np.ndarray
    force: np.ndarray
    friction_ratio: float
    cone: MotionCone | None
    status: SolveStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: LimitSurfaceModel


@njit(cache=True)
def _sticking_omega_kernel(
    reg: tuple,
    x: float,
    y: float,
    vpx: float,
    vpy: float,
    span: float,
    guess: float,
) -> tuple[float, int, bool]:
    """Compiled root of ``g(ω) = W(base + ω u) · u`` (``u = (y, -x, 1)``; Brent's method).

    Same bracket expansion and tolerances as the reference (``xtol = 1e-14 span``,
    ``rtol = 1e-13``). A finite ``guess`` (e.g. extrapolated from the previous steps; NaN for
    none) first steps out from ``guess ± 10⁻⁴ span`` by factors of 4 until the root is
    bracketed (``g`` increases: ``D`` is convex along ``u``), the same root.
    Returns ``(ω, evaluations, bracketed)``.
    """

    def g(om: float) -> float:
        load = exact_load_kernel(reg, vpx + om * y, vpy - om * x, om)
        return load[0] * y - load[1] * x + load[2]

    warm = False
    count = 0
    if guess == guess:  # not NaN: step out from the guess, each point bounding one side
        d = 1e-4 * span
        lo = guess - d
        f_lo = g(lo)
        if f_lo > 0:
            hi, f_hi = lo, f_lo
            while f_lo > 0 and count < 60:
                hi, f_hi = lo, f_lo
                d, count = 4 * d, count + 1
                lo = guess - d
                f_lo = g(lo)
        else:
            hi = guess + d
            f_hi = g(hi)
            while f_hi < 0 and count < 60:
                lo, f_lo = hi, f_hi
                d, count = 4 * d, count + 1
                hi = guess + d
                f_hi = g(hi)
        warm = f_lo <= 0.0 and f_hi >= 0.0
    if not warm:
        lo, hi = -span, span
        f_lo = g(lo)
        while f_lo > 0 and count < 60:
            lo, count = 4 * lo, count + 1
            f_lo = g(lo)
        f_hi = g(hi)
        while f_hi < 0 and count < 120:
            hi, count = 4 * hi, count + 1
            f_hi = g(hi)
    if f_lo * f_hi > 0:
        return 0.0, count, False
    xtol, rtol = 1e-14 * span, 1e-13
    a, fa, b, fb = lo, f_lo, hi, f_hi
    if fa == 0.0:
        return a, count, True
    c, fc, d, e = a, fa, b - a, b - a
    for it in range(200):
        if fb * fc > 0:
            c, fc, d, e = a, fa, b - a, b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        delta = 0.5 * (xtol + rtol * abs(b))
        m = 0.5 * (c - b)
        if fb == 0.0 or abs(m) <= delta:
            return b, count + it, True
        if abs(e) >= delta and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:  # secant
                p, q = 2.0 * m * s, 1.0 - s
            else:  # inverse quadratic interpolation
                q, r = fa / fc, fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(delta * q), abs(e * q)):
                e, d = d, p / q
            else:
                d, e = m, m
        else:
            d, e = m, m
        a, fa = b, fb
        b = b + (d if abs(d) > delta else math.copysign(delta, m))
        fb = g(b)
    return b, count + 200, True


def _sticking_twist(ls: LimitSurface, r: np.ndarray, vp: np.ndarray) -> tuple[np.ndarray, int]:
    """Slider twist whose contact point at ``r`` moves with ``vp`` (sticking), iterations."""
    x, y = float(r[0]), float(r[1])
    if ls.model is LimitSurfaceModel.ELLIPSOID:
        # contact point in units of c (ξ, η) = (x, y) / c: no c², scale-free
        xi, eta = x / ls.c, y / ls.c
        den = 1.0 + xi * xi + eta * eta
        vx = ((1.0 + xi * xi) * vp[0] + xi * eta * vp[1]) / den
        vy = (xi * eta * vp[0] + (1.0 + eta * eta) * vp[1]) / den
        return np.array([vx, vy, (xi * vy - eta * vx) / ls.c]), 0
    base = np.array([vp[0], vp[1], 0.0])
    u = np.array([y, -x, 1.0])  # rotation about the contact: zero contact velocity
    span = float(np.hypot(*vp)) / ls.c
    if ls.compiled:
        omega, count, ok = _sticking_omega_kernel(
            region_arrays(ls.region), x, y, float(vp[0]), float(vp[1]), span, math.nan
        )
        if ok:
            return base + omega * u, int(count)

    reference = ls.with_compiled(False)

    def g(omega: float) -> float:  # d/dω D(base + ω u) = W · u = τ - r × f
        return float(limit_surface_wrench(reference, base + omega * u) @ u)

    lo, hi, count = -span, span, 0
    while g(lo) > 0 and count < 60:
        lo, count = 4 * lo, count + 1
    while g(hi) < 0 and count < 120:
        hi, count = 4 * hi, count + 1
    omega, info = optimize.brentq(g, lo, hi, xtol=1e-14 * span, rtol=1e-13, full_output=True)
    return base + omega * u, int(info.iterations) + count


def _decide(
    ls: LimitSurface,
    r: np.ndarray,
    frame: np.ndarray,
    mu: float,
    vp: np.ndarray,
    cone: MotionCone | None,
    tolerances: Tolerances,
) -> tuple[PushMode, np.ndarray | None, np.ndarray | None, int]:
    """Stage 1: the mode of a pusher moving into the slider; the sticking twist and its
    contact wrench when the friction ratio decided (else None), iterations."""
    n, t = frame[:, 0], frame[:, 1]
    if cone is not None:
        ang = math.atan2(float(vp @ t), float(vp @ n))
        ang_l = math.atan2(float(cone.velocities[0] @ t), float(cone.velocities[0] @ n))
        ang_r = math.atan2(float(cone.velocities[1] @ t), float(cone.velocities[1] @ n))
        if ang > ang_l + tolerances.push_edge:
            return PushMode.SLIDING_LEFT, None, None, 0
        if ang < ang_r - tolerances.push_edge:
            return PushMode.SLIDING_RIGHT, None, None, 0
        return PushMode.STICKING, None, None, 0
    # decide from the friction ratio of the sticking hypothesis (same boundaries)
    twist, its = _sticking_twist(ls, r, vp)
    w = contact_wrench(ls, twist, r, n, t, mu, tolerances=tolerances)
    fn, ft = float(w[:2] @ n), float(w[:2] @ t)
    if fn > 0 and abs(ft) <= mu * fn * (1 + tolerances.push_mode_ratio):
        return PushMode.STICKING, twist, w, its
    return (PushMode.SLIDING_LEFT if ft > 0 else PushMode.SLIDING_RIGHT), None, None, its


def _compute(
    ls: LimitSurface,
    jac: np.ndarray,
    mu: float,
    vp_c: np.ndarray,
    mode: PushMode,
    cone: MotionCone | None,
    tolerances: Tolerances,
) -> tuple[np.ndarray, SolveStatus, int]:
    """Stage 2, sliding: ``v = κ v_edge``, ``κ = (v_p · n)/(v_c,edge · n)``; status, iterations."""
    edge = 0 if mode is PushMode.SLIDING_LEFT else 1
    if cone is not None:
        edge_twist, status, iterations = cone.twists[edge], SolveStatus.SOLVED, 0
    else:
        res = twist_from_wrench(ls, jac @ friction_edges(mu)[:, edge], tolerances)
        edge_twist, status, iterations = res.twist, res.status, res.iterations
    return edge_twist * float(vp_c[0]) / float(jac[:, 0] @ edge_twist), status, iterations


def _recheck(
    ls: LimitSurface,
    twist: np.ndarray,
    r: np.ndarray,
    jac: np.ndarray,
    frame: np.ndarray,
    mu: float,
    vp: np.ndarray,
    mode: PushMode,
    tolerances: Tolerances,
    wrench: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, float, bool, float]:
    """Stage 3: contact velocity, force, friction ratio, verdict and residual of a push.

    ``wrench``: the contact wrench of ``twist`` when stage 1 already computed it.
    """
    n, t = frame[:, 0], frame[:, 1]
    vc = frame @ (jac.T @ twist)
    if wrench is None:
        edge = None
        if mode is not PushMode.STICKING:
            edge = frame @ friction_edges(mu)[:, 0 if mode is PushMode.SLIDING_LEFT else 1]
        wrench = contact_wrench(ls, twist, r, n, t, mu, edge, tolerances)
    # the wrench is a force through the contact: f = W_f, moment check τ = r × f
    force = wrench[:2]
    fn, ft = float(force @ n), float(force @ t)
    ratio = ft / fn if fn > 0 else math.inf
    moment_error = abs(wrench[2] - (r[0] * force[1] - r[1] * force[0])) / max(ls.tau_max, 1e-300)
    force_angle = math.atan2(abs(ft), fn)  # from the normal; > π/2 pulls
    speed = float(np.hypot(*vp))
    if mode is PushMode.STICKING:
        residual = max(float(np.hypot(*(vc - vp))) / speed, moment_error)
        ok = force_angle <= math.atan(mu) + tolerances.push_stick_check
    else:
        residual = max(abs(float((vc - vp) @ n)) / speed, moment_error)
        ok = abs(force_angle - math.atan(mu)) <= tolerances.push_stick_check
    return vc, force, ratio, ok and residual < tolerances.push_residual, residual


def push_twist(
    ls: LimitSurface,
    point: Any,
    normal: Any,
    mu: Any,
    pusher_velocity: Any,
    with_cone: bool = True,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> PushResult:
    """Slider twist for a point pusher moving at ``pusher_velocity`` (slider frame).

    ``point``, ``normal`` (inward), ``pusher_velocity``: ``(2,)``; ``mu >= 0``. Stages in the
    module docstring. ``with_cone=False`` skips the motion cone (``cone`` is None) and decides
    the mode from the friction ratio of the sticking hypothesis -- the same boundaries, since
    the map from wrenches to contact velocities is monotone. When the rotation centre sits on
    a support point (a kink of the exact surface) the force is the element of the
    subdifferential through the contact (:func:`~contactmech.pushing.kinks.contact_wrench`).

    >>> from contactmech.pushing.limit_surface import limit_surface
    >>> from contactmech.pushing.support import box_support
    >>> ls = limit_surface(box_support(0.09, 0.09), 0.35, 10.33)
    >>> res = push_twist(ls, [-0.045, 0.02], [1.0, 0.0], 0.3, [0.05, 0.0])
    >>> res.mode.value, res.twist.round(5)
    ('sticking', array([ 0.04446, -0.01246, -0.27696]))
    """
    contact = pusher_contact(point, normal, mu)
    vp = vector(pusher_velocity, "pusher_velocity", 2)
    return push_contact_twist(ls, contact, vp, with_cone, tolerances)


def push_contact_twist(
    ls: LimitSurface,
    contact: Contact,
    vp: np.ndarray,
    with_cone: bool = True,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> PushResult:
    """:func:`push_twist` for a validated pusher ``contact`` and velocity ``vp`` ``(2,)``."""
    r = contact.point - ls.center
    return point_push(ls, r, contact.jacobian(ls.center), contact.mu, vp, with_cone, tolerances)


def point_push(
    ls: LimitSurface,
    r: np.ndarray,
    jac: np.ndarray,
    mu: float,
    vp: np.ndarray,
    with_cone: bool = True,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> PushResult:
    """The three stages for a contact at ``r`` ``(2,)`` (about the centre of friction).

    ``jac``: the contact's Jacobian ``(3, 2)`` about the centre of friction (its top rows are
    the contact frame ``(n, t)``); inputs are taken as validated.
    """
    frame = jac[:2]
    cone = _cone(ls, jac, frame, mu, tolerances) if with_cone else None
    speed = float(np.hypot(*vp))
    vp_c = frame.T @ vp
    status = cone.status if cone is not None else SolveStatus.SOLVED
    iterations = cone.iterations if cone is not None else 0
    if speed == 0 or float(vp_c[0]) <= tolerances.push_separation * speed:
        zero2 = np.zeros(2)
        return PushResult(
            mode=PushMode.SEPARATING,
            twist=np.zeros(3),
            contact_velocity=zero2,
            slip=vp.copy(),
            force=zero2,
            friction_ratio=0.0,
            cone=cone,
            status=status,
            message="pusher does not move into the slider",
            iterations=iterations,
            residual=cone.residual if cone is not None else 0.0,
            tolerance=tolerances.push_residual,
            method=ls.model,
        )
    mode, twist, wrench, its = _decide(ls, r, frame, mu, vp, cone, tolerances)
    iterations += its
    if mode is PushMode.STICKING:
        if twist is None:
            twist, its = _sticking_twist(ls, r, vp)
            iterations += its
    else:
        twist, edge_status, its = _compute(ls, jac, mu, vp_c, mode, cone, tolerances)
        iterations += its
        if cone is None:
            status = edge_status
    vc, force, ratio, ok, residual = _recheck(
        ls, twist, r, jac, frame, mu, vp, mode, tolerances, wrench
    )
    status = status if ok else SolveStatus.NOT_CONVERGED
    message = (
        "re-checked"
        if status is SolveStatus.SOLVED
        else (f"check failed: friction ratio {ratio:.6g} vs mu {mu:g}, residual {residual:.2e}")
    )
    return PushResult(
        mode=mode,
        twist=twist + 0.0,
        contact_velocity=vc,
        slip=vp - vc,
        force=force,
        friction_ratio=ratio,
        cone=cone,
        status=status,
        message=message,
        iterations=iterations,
        residual=residual,
        tolerance=tolerances.push_residual,
        method=ls.model,
    )


@dataclass(frozen=True, kw_only=True)
class ForcePushResult(SolverResult):
    """Force control: unit twist direction ``(3,)``, whether the slider moves, load factor.

    ``load_factor >= 1`` means the applied wrench reaches the limit surface (quasi-static
    sliding along ``twist``); below 1 the slider stays put (``moves`` is False). ``status``
    ... ``method`` are those of the :class:`~contactmech.pushing.TwistResult` it came from.
    """

    twist: np.ndarray
    wrench: np.ndarray
    moves: bool
    load_factor: float
    status: SolveStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: LimitSurfaceModel


def force_push(
    ls: LimitSurface, point: Any, force: Any, tolerances: Tolerances = DEFAULT_TOLERANCES
) -> ForcePushResult:
    """Twist direction produced by ``force`` ``(2,)`` (N) at ``point`` (notes' three steps).

    1. ``w = J_c f = (f, r × f)``; 2. the support balances it, ``-w`` on the surface; 3. the
    twist is the surface normal there (:func:`twist_from_wrench`); update ``q += h v̂``.

    >>> from contactmech.pushing.limit_surface import limit_surface
    >>> from contactmech.pushing.support import disk_support
    >>> ls = limit_surface(disk_support(0.05), 0.5, 10.0)
    >>> r = force_push(ls, [-0.05, 0.0], [6.0, 0.0])
    >>> r.twist.round(12) + 0.0, r.moves
    (array([1., 0., 0.]), True)
    """
    p = vector(point, "point", 2)
    f = vector(force, "force", 2)
    jac = planar_jacobian(p, _IDENTITY_NORMAL, ls.center)  # contact frame = slider frame
    # the twist of a wrench does not depend on its size: map the unit force's wrench (its
    # torque r × f of a huge force at a huge lever would leave floating point) and scale
    # the load factor back
    size = math.hypot(float(f[0]), float(f[1]))
    res = twist_from_wrench(ls, jac @ (f / size if size > 0 else f), tolerances)
    load = float(res.load_factor) * size if size > 0 else res.load_factor
    moves = res.status is SolveStatus.SOLVED and load >= 1.0 - 1e-12
    return ForcePushResult(
        twist=res.twist,
        wrench=res.wrench,
        moves=moves,
        load_factor=load,
        status=res.status,
        message=res.message,
        iterations=res.iterations,
        residual=res.residual,
        tolerance=res.tolerance,
        method=res.method,
    )
