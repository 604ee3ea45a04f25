"""The two worked problems of contact-implicit trajectory optimisation (Posa, Cantu and Tedrake,
IJRR 2014).

Both are transcribed in the time-stepping form of Stewart and Trinkle
(:mod:`contactmech.dynamics.stewart_trinkle`, notes §2.4.2) that Posa, Cantu and Tedrake (IJRR 2014,
eqs. 7-12) optimise over: ``N`` intervals of length ``h = T / N``, states at the knots ``k = 0..N``,
inputs and contact forces (impulse / ``h``) on the intervals ``k = 0..N-1``, velocities implicit
(``v_{k+1}`` from the forces of interval ``k``), positions semi-implicit (``x_{k+1} = x_k + h
v_{k+1}``).

A body on the ground (height ``y`` of its lowest point, horizontal velocity ``v``), normal
force ``c_n`` and friction ``beta_1 - beta_2`` (the two-edge planar cone, exact), with the
sliding speed ``gamma``::

    m (v_{k+1} - v_k)   = h (f_k + beta_1 - beta_2)        (f: the applied horizontal force)
    m (vy_{k+1} - vy_k) = h (c_n - m g)
    0 <= y_{k+1}                  ⊥ c_n    >= 0             (no penetration; push only)
    0 <= gamma + v_{k+1}          ⊥ beta_1 >= 0             (beta_1 only when sliding to -x)
    0 <= gamma - v_{k+1}          ⊥ beta_2 >= 0             (beta_2 only when sliding to +x)
    0 <= mu c_n - beta_1 - beta_2 ⊥ gamma  >= 0             (slide only on the cone's edge)

Each pair ``0 <= a ⊥ b >= 0`` is relaxed to ``a b <= eps``
(:mod:`contactmech.planning.complementarity`). The same arithmetic functions of this module
build the CasADi constraints and, on the numpy answer, the re-check
(``dynamics_residual``, ``complementarity``).

**The re-check is relative to the problem's own magnitudes** (:class:`Scales`), so that it
certifies the same thing at every scale the inputs accept: a length ``L`` (the move, the box),
a time ``T`` (the duration), a velocity ``V = L / T`` and a force ``F = max(m g, m L / T²)``.
Each momentum row is divided by ``max(h F, m V)`` and
each position row by ``L``; each pair ``(a, b)`` is checked as ``max(-â, -b̂, â b̂)`` with
``â = a / s_a``, ``b̂ = b / s_b`` and ``(s_a, s_b)`` its pair's scales (``(L, F)`` for a gap
and its normal force, ``(V, F)`` for a sliding speed and a friction force). An absolute check
would pass a 1e-140 kg mass whose state jumps 1e5 m in one knot (its momenta are all tiny),
or a box of 1e-8 kg floating 3 cm above the table (``y c_n`` is tiny when ``c_n`` is).

**The program itself is posed in the same scales**: every decision variable is its value over
its magnitude (positions over ``L``, velocities over ``V``, forces over ``F``; problem (b)'s
finger speed over ``V``), every row is divided by its scale as in the re-check, each relaxed
pair reads ``â b̂ <= eps`` (``eps`` dimensionless) and the cost ``h sum u²`` is divided by
``T U²`` (``U`` the input's scale). IPOPT's absolute tolerances then mean the same at every
mass, length and time: a problem scaled by any factors the inputs accept is the same program,
and its answer the same up to those factors.

:class:`PointMassProblem` (a): the point mass of notes §2.4.1 pushed by a horizontal force
``u`` from rest at ``start`` to rest at ``goal``, minimising ``h sum u_k^2`` (``∫ u² dt``).
:class:`PushBoxProblem` (b): a point finger, a circle of radius ``r`` at the box's mid-height
whose horizontal velocity is the input, pushes a square box resting on the table; it starts
``start_gap`` from the box's left face and must end at least ``release_gap`` away from it,
the box at rest at ``goal``; cost ``h sum u_k^2``. The finger-box contact is frictionless
(its tangent is vertical, and neither body moves vertically); the push acts through the
box's centre line, so it exerts no moment and the box does not turn (a box of side ``a``
tips only if ``mu > 1``), and the finger never reaches the table (it is ``a / 2 - r`` above it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.constants import STANDARD_GRAVITY
from contactmech.errors import InputError
from contactmech.planning.complementarity import ComplementarityNLP
from contactmech.validation import finite_float, nonnegative_float, positive_float, positive_int

__all__ = [
    "MAX_KNOTS",
    "PointMassProblem",
    "PushBoxProblem",
    "Scales",
    "TrajoptSolution",
    "complementarity_violation",
    "ground_dynamics",
    "ground_pairs",
]

#: Most intervals a problem may have (each solve stays a few seconds below it).
MAX_KNOTS = 400


def ground_dynamics(
    m: float,
    h: float,
    g: float,
    x: Any,
    y: Any,
    v: Any,
    vy: Any,
    force: Any,
    cn: Any,
    friction: Any,
) -> list[Any]:
    """Residuals (each ``(N,)``) of a body on the ground: the module docstring's equations.

    ``x, y, v, vy`` ``(N + 1,)`` knot values, ``force, cn, friction`` ``(N,)`` interval values;
    numpy arrays or CasADi expressions.
    """
    return [
        m * (v[1:] - v[:-1]) - h * (force + friction),
        m * (vy[1:] - vy[:-1]) - h * (cn - m * g),
        x[1:] - x[:-1] - h * v[1:],
        y[1:] - y[:-1] - h * vy[1:],
    ]


def ground_pairs(
    mu: float, y_next: Any, v_next: Any, cn: Any, b1: Any, b2: Any, gamma: Any
) -> list[tuple[Any, Any]]:
    """The complementarity pairs ``(a, b)`` of a ground contact (module docstring)."""
    return [
        (y_next, cn),
        (gamma + v_next, b1),
        (gamma - v_next, b2),
        (mu * cn - b1 - b2, gamma),
    ]


@dataclass(frozen=True)
class Scales:
    """The magnitudes the re-check divides by (module docstring): ``length`` L (m),
    ``velocity`` V (m/s), ``force`` F (N), ``momentum`` ``max(h F, m V)`` (N s)."""

    length: float
    velocity: float
    force: float
    momentum: float

    @classmethod
    def of(
        cls,
        mass: float,
        gravity: float,
        h: float,
        duration: float,
        length: float,
    ) -> Scales:
        """The scales of a body of ``mass`` moved over ``length`` in ``duration``."""
        length = length if length > 0 else gravity * duration * duration
        velocity = length / duration
        f = max(mass * gravity, mass * length / duration**2)
        return cls(length, velocity, f, max(h * f, mass * velocity))

    def ground(self) -> list[tuple[float, float]]:
        """The scales of :func:`ground_pairs`' four pairs."""
        L, V, F = self.length, self.velocity, self.force
        return [(L, F), (V, F), (V, F), (F, V)]


def complementarity_violation(
    pairs: list[tuple[np.ndarray, np.ndarray]],
    scales: list[tuple[float, float]] | None = None,
) -> float:
    """``max`` over pairs of ``max(-â, -b̂, â b̂, 0)`` with ``â = a / s_a``, ``b̂ = b / s_b``
    (``scales`` ``[(s_a, s_b), ...]``, default 1): 0 exactly when every pair holds.

    >>> complementarity_violation([(np.array([0.0, 1.0]), np.array([2.0, 0.0]))])
    0.0
    >>> complementarity_violation([(np.array([1e-3]), np.array([2.0]))])
    0.002
    >>> complementarity_violation([(np.array([1e-3]), np.array([2.0]))], [(1e-3, 2.0)])
    1.0
    """
    worst = 0.0
    for i, (a, b) in enumerate(pairs):
        sa, sb = (1.0, 1.0) if scales is None else scales[i]
        a, b = np.asarray(a, dtype=float) / sa, np.asarray(b, dtype=float) / sb
        worst = max(worst, float(np.max(np.maximum(np.maximum(-a, -b), a * b), initial=0.0)))
    return worst


@dataclass(frozen=True)
class TrajoptSolution:
    """What a problem makes of the optimiser's answer (see :class:`TrajoptResult`)."""

    states: np.ndarray
    inputs: np.ndarray
    forces: np.ndarray
    poses: np.ndarray
    wrenches: np.ndarray
    normal_forces: np.ndarray
    dynamics_residual: float
    complementarity: float


def _common(obj: Any, where: str) -> None:
    set_ = object.__setattr__
    set_(obj, "duration", positive_float(obj.duration, "duration", where))
    set_(obj, "knots", positive_int(obj.knots, "knots", where, low=2))
    if obj.knots > MAX_KNOTS:
        raise InputError("knots", obj.knots, f"must be <= {MAX_KNOTS}", where)
    set_(obj, "mu", nonnegative_float(obj.mu, "mu", where))
    set_(obj, "gravity", positive_float(obj.gravity, "gravity", where))


def _block_vars(
    nlp: ComplementarityNLP, n: int, guess: dict[str, np.ndarray], sc: Scales
) -> dict[str, Any]:
    """Variables of a body on the ground: knot states and its contact forces, each scaled
    by its magnitude (positions ``L``, velocities ``V``, forces ``F``)."""
    unit = {"x": sc.length, "y": sc.length, "v": sc.velocity, "vy": sc.velocity}
    unit.update(cn=sc.force, b1=sc.force, b2=sc.force, gamma=sc.velocity)
    out = {
        name: nlp.variable(name, n + 1, guess=guess[name], scale=unit[name])
        for name in ("x", "y", "v", "vy")
    }
    for name in ("cn", "b1", "b2", "gamma"):
        out[name] = nlp.variable(name, n, lower=0.0, guess=guess[name], scale=unit[name])
    return out


def _ground_constraints(
    nlp: ComplementarityNLP, rows: list[Any], pairs: list[tuple[Any, Any]], sc: Scales
) -> None:
    """:func:`ground_dynamics`' rows (momentum rows over ``sc.momentum``, position rows over
    ``L``) and :func:`ground_pairs` (each over its pair's scales), all of order 1."""
    for r, scale in zip(rows, [sc.momentum] * 2 + [sc.length] * 2, strict=True):
        nlp.equal(r, scale)
    for (a, c), scales in zip(pairs, sc.ground(), strict=True):
        nlp.complementary(a, c, scales=scales)


def _fix(nlp: ComplementarityNLP, expr: Any, value: float, scale: float) -> None:
    nlp.equal(expr - value, scale)


@dataclass(frozen=True)
class PointMassProblem:
    """Problem (a): a point mass on the ground moved rest to rest by a horizontal force.

    ``mass`` (kg), ``mu``, ``start``/``goal`` (m), ``duration`` T (s), ``knots`` N
    (intervals), ``force_limit`` (N, ``|u| <= force_limit``), ``gravity`` (m/s²).
    Defaults: notes §2.4.1 with m = 1 kg, μ = 0.3, 0 -> 1 m in 2 s, |u| <= 10 N.
    """

    mass: float = 1.0
    mu: float = 0.3
    start: float = 0.0
    goal: float = 1.0
    duration: float = 2.0
    knots: int = 40
    force_limit: float = 10.0
    gravity: float = STANDARD_GRAVITY

    name = "point_mass"
    state_names = ("x", "y", "v_x", "v_y")
    input_names = ("u",)
    force_names = ("ground f_n", "ground f_t")
    contact_names = ("ground",)
    body_names = ("mass",)

    def __post_init__(self) -> None:
        where = "trajopt point_mass"
        _common(self, where)
        set_ = object.__setattr__
        set_(self, "mass", positive_float(self.mass, "mass", where))
        set_(self, "start", finite_float(self.start, "start", where))
        set_(self, "goal", finite_float(self.goal, "goal", where))
        set_(self, "force_limit", positive_float(self.force_limit, "force_limit", where))

    @property
    def h(self) -> float:
        """The interval length ``T / N`` (s)."""
        return self.duration / self.knots

    def build(self, nlp: ComplementarityNLP) -> None:
        """Variables, constraints and cost of the problem."""
        n, h, m, g = self.knots, self.h, self.mass, self.gravity
        s = np.linspace(0.0, 1.0, n + 1)
        dx = self.goal - self.start
        speed = dx / self.duration
        weight = m * g
        guess = {
            "x": self.start + dx * s,
            "y": np.zeros(n + 1),
            "v": np.full(n + 1, speed),
            "vy": np.zeros(n + 1),
            "cn": np.full(n, weight),
            "b1": np.full(n, self.mu * weight if speed < 0 else 0.0),
            "b2": np.full(n, self.mu * weight if speed > 0 else 0.0),
            "gamma": np.full(n, abs(speed)),
        }
        sc = self.scales()
        b = _block_vars(nlp, n, guess, sc)
        limit = self.force_limit
        u = nlp.variable("u", n, -limit, limit, self.mu * weight, scale=sc.force)
        _ground_constraints(
            nlp,
            ground_dynamics(m, h, g, b["x"], b["y"], b["v"], b["vy"], u, b["cn"], _fr(b)),
            ground_pairs(self.mu, b["y"][1:], b["v"][1:], b["cn"], b["b1"], b["b2"], b["gamma"]),
            sc,
        )
        for key, k, value, scale in (
            ("x", 0, self.start, sc.length),
            ("y", 0, 0.0, sc.length),
            ("v", 0, 0.0, sc.velocity),
            ("vy", 0, 0.0, sc.velocity),
            ("x", n, self.goal, sc.length),
            ("v", n, 0.0, sc.velocity),
        ):
            _fix(nlp, b[key][k], value, scale)
        nlp.objective = h * nlp.ca.sumsqr(u) / (self.duration * sc.force**2)

    def solution(self, values: list[np.ndarray]) -> TrajoptSolution:
        """The arrays of the answer and their re-check (numpy, same equations)."""
        x, y, v, vy, cn, b1, b2, gamma, u = values
        m, h, g = self.mass, self.h, self.gravity
        friction = b1 - b2
        res = ground_dynamics(m, h, g, x, y, v, vy, u, cn, friction)
        pairs = ground_pairs(self.mu, y[1:], v[1:], cn, b1, b2, gamma)
        sc = self.scales()
        poses = np.stack([x, y, np.zeros_like(x)], axis=1)[:, None, :]
        return TrajoptSolution(
            states=np.stack([x, y, v, vy], axis=1),
            inputs=u[:, None],
            forces=np.stack([cn, friction], axis=1),
            poses=poses,
            wrenches=np.stack([u, np.zeros_like(u), np.zeros_like(u)], axis=1)[:, None, :],
            normal_forces=cn[:, None],
            dynamics_residual=_residual(res, [sc.momentum] * 2 + [sc.length] * 2),
            complementarity=complementarity_violation(pairs, sc.ground()),
        )

    def scales(self) -> Scales:
        """The magnitudes of the program and its re-check: ``L = max(|goal - start|,
        |start|, |goal|)``, ``T`` (module docstring). Not the force limit: it bounds ``u``
        and may be far above the forces the move needs (10 N on a 1e-140 kg mass)."""
        length = max(abs(self.goal - self.start), abs(self.start), abs(self.goal))
        return Scales.of(self.mass, self.gravity, self.h, self.duration, length)

    @property
    def sliding_time(self) -> float:
        """How long the optimum slides: ``min(T, tau*)``, ``tau* = sqrt(6 |Δx| / (mu g))``
        (:mod:`contactmech.planning.trajopt`; ``T`` when ``mu = 0``)."""
        dx = abs(self.goal - self.start)
        if self.mu == 0.0:
            return self.duration
        return min(self.duration, math.sqrt(6.0 * dx / (self.mu * self.gravity)))

    @property
    def optimal_cost(self) -> float:
        """The continuous-time least ``∫ u² dt``: ``(mu m g)² tau + 12 m² Δx² / tau³`` at
        ``tau`` = :attr:`sliding_time`."""
        tau, dx = self.sliding_time, self.goal - self.start
        return (self.mu * self.mass * self.gravity) ** 2 * tau + 12.0 * (
            self.mass * dx
        ) ** 2 / tau**3

    def reference_input(self, times: np.ndarray, window_start: float = 0.0) -> np.ndarray:
        """The continuous-time optimum ``u(t)`` (:mod:`contactmech.planning.trajopt`):
        ``mu m g sign(Δx) + 6 m Δx (tau - 2 s) / tau³`` at ``s = t - window_start`` inside the
        sliding window ``[window_start, window_start + tau]``, 0 (sticking) outside it.
        ``times`` any shape; ``tau`` = :attr:`sliding_time`; where the window starts is free
        (every start in ``[0, T - tau]`` costs the same)."""
        dx, tau = self.goal - self.start, self.sliding_time
        s = np.asarray(times, dtype=float) - window_start
        offset = self.mu * self.mass * self.gravity * math.copysign(1.0, dx)
        u = offset + 6.0 * self.mass * dx * (tau - 2.0 * s) / tau**3
        return np.where((s >= 0.0) & (s <= tau), u, 0.0)


def _fr(b: dict[str, Any]) -> Any:
    return b["b1"] - b["b2"]


def _residual(res: list[np.ndarray], scales: list[float]) -> float:
    """Largest dynamics residual, each row divided by its scale (momentum, length)."""
    return max(float(np.max(np.abs(r), initial=0.0)) / s for r, s in zip(res, scales, strict=True))


@dataclass(frozen=True)
class PushBoxProblem:
    """Problem (b): a point finger (velocity input) pushes a box to ``goal`` and lets go.

    ``box_size`` a (m, square side), ``box_mass`` (kg), ``mu`` box-table, ``finger_radius``
    r (m), ``start_gap`` (m, finger to box face at t = 0), ``goal`` (m, box centre; it starts
    at 0), ``release_gap`` (m, least finger-box gap at t = T), ``duration`` (s), ``knots``,
    ``speed_limit`` (m/s, ``|u| <= speed_limit``), ``gravity``. Defaults:
    ``examples/plan_trajopt_push.yaml``.
    """

    box_size: float = 0.2
    box_mass: float = 1.0
    mu: float = 0.4
    finger_radius: float = 0.01
    start_gap: float = 0.1
    goal: float = 0.3
    release_gap: float = 0.02
    duration: float = 2.0
    knots: int = 50
    speed_limit: float = 1.0
    gravity: float = STANDARD_GRAVITY

    name = "push_box"
    state_names = ("box x", "box y", "box v_x", "box v_y", "finger x")
    input_names = ("finger v_x",)
    force_names = ("finger f_n", "table f_n", "table f_t")
    contact_names = ("finger", "table")
    body_names = ("box", "finger")

    def __post_init__(self) -> None:
        where = "trajopt push_box"
        _common(self, where)
        set_ = object.__setattr__
        for key in ("box_size", "box_mass", "finger_radius", "speed_limit"):
            set_(self, key, positive_float(getattr(self, key), key, where))
        for key in ("start_gap", "release_gap"):
            set_(self, key, nonnegative_float(getattr(self, key), key, where))
        set_(self, "goal", finite_float(self.goal, "goal", where))
        if self.finger_radius >= self.box_size / 2:
            raise InputError(
                "finger_radius", self.finger_radius, "must be below half the box size", where
            )
        needed = abs(self.start_gap) + abs(self.goal) + self.release_gap
        if needed > 0.95 * self.speed_limit * self.duration:
            raise InputError(
                "speed_limit",
                self.speed_limit,
                f"cannot move the finger {needed:g} m in {self.duration:g} s",
                where,
            )

    @property
    def h(self) -> float:
        """The interval length ``T / N`` (s)."""
        return self.duration / self.knots

    def scales(self) -> Scales:
        """The re-check's magnitudes: ``L = max(a, |goal|, start_gap)``, ``T`` (module
        docstring)."""
        length = max(self.box_size, abs(self.goal), self.start_gap)
        return Scales.of(self.box_mass, self.gravity, self.h, self.duration, length)

    @property
    def finger_start(self) -> float:
        """The finger centre's ``x`` at ``t = 0``."""
        return -(self.start_gap + self.box_size / 2 + self.finger_radius)

    def gap(self, box_x: Any, finger_x: Any) -> Any:
        """Finger-box gap ``x_b - a/2 - r - x_f`` (the finger is left of the box)."""
        return box_x - self.box_size / 2 - self.finger_radius - finger_x

    def _guess(self) -> dict[str, np.ndarray]:
        n, t = self.knots, np.linspace(0.0, 1.0, self.knots + 1)
        t1, t2 = 0.25, 0.8
        touch = self.gap(0.0, 0.0)  # finger x that touches the box at x = 0
        push = np.clip((t - t1) / (t2 - t1), 0.0, 1.0)
        box_x = self.goal * push
        finger = np.where(
            t < t1,
            self.finger_start + (touch - self.finger_start) * t / t1,
            box_x + touch - self.release_gap * np.clip((t - t2) / (1 - t2), 0, 1),
        )
        v = np.gradient(box_x, t * self.duration)
        weight = self.box_mass * self.gravity
        pushing = (v[1:] > 0).astype(float)
        return {
            "x": box_x,
            "y": np.zeros(n + 1),
            "v": v,
            "vy": np.zeros(n + 1),
            "cn": np.full(n, weight),
            "b1": np.zeros(n),
            "b2": self.mu * weight * pushing,
            "gamma": np.abs(v[1:]),
            "xf": finger,
            "u": np.diff(finger) / self.h,
            "lam": self.mu * weight * pushing,
        }

    def build(self, nlp: ComplementarityNLP) -> None:
        """Variables, constraints and cost of the problem."""
        n, h, m, g = self.knots, self.h, self.box_mass, self.gravity
        guess = self._guess()
        sc = self.scales()
        L, V = sc.length, sc.velocity
        b = _block_vars(nlp, n, guess, sc)
        xf = nlp.variable("xf", n + 1, guess=guess["xf"], scale=L)
        u = nlp.variable("u", n, -self.speed_limit, self.speed_limit, guess["u"], scale=V)
        lam = nlp.variable("lam", n, lower=0.0, guess=guess["lam"], scale=sc.force)
        nlp.complementary(self.gap(b["x"][1:], xf[1:]), lam, scales=(L, sc.force))
        _ground_constraints(
            nlp,
            ground_dynamics(m, h, g, b["x"], b["y"], b["v"], b["vy"], lam, b["cn"], _fr(b)),
            ground_pairs(self.mu, b["y"][1:], b["v"][1:], b["cn"], b["b1"], b["b2"], b["gamma"]),
            sc,
        )
        nlp.equal(xf[1:] - xf[:-1] - h * u, L)
        for expr, value, scale in (
            (b["x"][0], 0.0, L),
            (b["y"][0], 0.0, L),
            (b["v"][0], 0.0, V),
            (b["vy"][0], 0.0, V),
            (xf[0], self.finger_start, L),
            (b["x"][n], self.goal, L),
            (b["v"][n], 0.0, V),
        ):
            _fix(nlp, expr, value, scale)
        nlp.at_least(self.gap(b["x"][n], xf[n]), self.release_gap, L)
        nlp.objective = h * nlp.ca.sumsqr(u) / (self.duration * V**2)

    def solution(self, values: list[np.ndarray]) -> TrajoptSolution:
        """The arrays of the answer and their re-check (numpy, same equations)."""
        x, y, v, vy, cn, b1, b2, gamma, xf, u, lam = values
        m, h, g = self.box_mass, self.h, self.gravity
        friction = b1 - b2
        res = ground_dynamics(m, h, g, x, y, v, vy, lam, cn, friction)
        res.append(xf[1:] - xf[:-1] - h * u)
        pairs = [(self.gap(x[1:], xf[1:]), lam)]
        pairs += ground_pairs(self.mu, y[1:], v[1:], cn, b1, b2, gamma)
        sc = self.scales()
        zeros = np.zeros_like(x)
        half = self.box_size / 2
        poses = np.stack(
            [np.stack([x, y + half, zeros], axis=1), np.stack([xf, zeros + half, zeros], axis=1)],
            axis=1,
        )
        zu = np.zeros_like(u)
        return TrajoptSolution(
            states=np.stack([x, y, v, vy, xf], axis=1),
            inputs=u[:, None],
            forces=np.stack([lam, cn, friction], axis=1),
            poses=poses,
            wrenches=np.stack([lam, zu, zu], axis=1)[:, None, :],
            normal_forces=np.stack([lam, cn], axis=1),
            dynamics_residual=_residual(res, [sc.momentum] * 2 + [sc.length] * 3),
            complementarity=complementarity_violation(pairs, [(sc.length, sc.force), *sc.ground()]),
        )


#: The old name of :class:`PushBoxProblem`, kept for code that imports it (README before 0.1);
#: the top-level ``contactmech.PushProblem`` is a push *file* (:mod:`contactmech.files.push_file`).
PushProblem = PushBoxProblem
