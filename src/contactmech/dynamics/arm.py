"""Planar serial-chain robot arms: kinematics and rigid-body dynamics (notes §2.1).

An arm is a fixed base at ``base`` with revolute joints ``q_1..q_n``, each angle relative to
the previous link; link ``i`` has length ``l_i`` and points along the absolute angle

    phi_i = base_angle + q_1 + ... + q_i.

Joint ``i`` sits at ``p_i = base + sum_{k < i} l_k (cos phi_k, sin phi_k)``; the end effector
is ``p_{n+1}``. Link ``i``'s centre of mass is its midpoint ``c_i = p_i + (l_i / 2) u_i`` with
``u_i = (cos phi_i, sin phi_i)`` (uniform links). The Jacobian of a point ``p`` fixed to link
``i`` has column ``j <= i`` equal to ``perp(p - p_j)`` with ``perp(x, y) = (-y, x)`` (planar
``z x r``) and zero columns for ``j > i``.

Equations of motion (Lagrange; e.g. Lynch & Park, *Modern Robotics*, §8.1):

    M(q) q_dd + C(q, q_d) q_d + g(q) = tau + J_c(q)^T lambda,

* ``M(q) = sum_i m_i J_{c_i}^T J_{c_i} + I_i w_i w_i^T`` with ``w_i = (1, .., 1, 0, .., 0)``
  (``i`` ones: link ``i`` turns at ``q_d_1 + .. + q_d_i``) and ``I_i`` about the link's centre;
* ``C(q, q_d) q_d = M_dot q_d - (1/2) d/dq (q_d^T M q_d)`` (the Coriolis and centrifugal
  torques; computed as ``sum_i m_i J_{c_i}^T J_dot_{c_i} q_d``, :func:`arm_terms_kernel`);
* ``g(q) = -sum_i m_i J_{c_i}^T g_vec`` for the gravity vector ``g_vec`` (world, m/s^2).

A link is a capsule (radius ``r``) or a box (width ``w``) around the segment from its joint to
the next; its default inertia about the centre is that of a uniform ``l x w`` rectangle,
``m (l^2 + w^2) / 12`` with ``w = 2 r`` for a capsule (a documented approximation: the caps'
mass is not modelled separately).

>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)))
>>> arm.end_effector([0.0, np.pi / 2])[:2].round(12) + 0.0
array([1., 1.])
>>> arm.jacobian([0.0, np.pi / 2]).round(12) + 0.0
array([[-1., -1.],
       [ 1.,  0.]])
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numba import njit

from contactmech.errors import InputError
from contactmech.validation import finite_array, finite_float, positive_float, vector

__all__ = [
    "Link",
    "LinkShape",
    "PlanarArm",
    "arm_free_kernel",
    "arm_joints_kernel",
    "arm_series_kernel",
    "arm_terms_kernel",
]


class LinkShape(str, enum.Enum):
    """The collision shape of a link around its joint-to-joint segment. A ``str`` enum,
    compared with ``==``: pytest's importlib mode may load this module twice, and the
    members of the two copies are equal as strings though not identical."""

    CAPSULE = "capsule"
    BOX = "box"


@dataclass(frozen=True)
class Link:
    """One link: ``length`` (m), ``mass`` (kg), collision ``shape`` of thickness ``width``.

    ``width`` is the capsule's diameter or the box's width (m); ``inertia`` (kg m^2, about the
    link's centre) defaults to ``m (l^2 + w^2) / 12``.
    """

    length: float
    mass: float
    shape: LinkShape = LinkShape.CAPSULE
    width: float = 0.05
    inertia: float | None = None
    mu: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", positive_float(self.length, "length"))
        object.__setattr__(self, "mass", positive_float(self.mass, "mass"))
        object.__setattr__(self, "width", positive_float(self.width, "width"))
        object.__setattr__(self, "mu", finite_float(self.mu, "mu", low=0.0))
        try:
            object.__setattr__(self, "shape", LinkShape(self.shape))
        except ValueError:
            raise InputError("shape", self.shape, "must be 'capsule' or 'box'") from None
        if self.inertia is None:
            inertia = self.mass * (self.length**2 + self.width**2) / 12.0
        else:
            inertia = positive_float(self.inertia, "inertia")
        object.__setattr__(self, "inertia", inertia)

    @property
    def moment(self) -> float:
        """The inertia about the centre (kg m^2), never ``None`` after construction."""
        assert self.inertia is not None
        return float(self.inertia)


@dataclass(frozen=True, eq=False)
class PlanarArm:
    """A planar serial arm with a fixed base.

    ``links``: the ``n`` links from the base out; ``q0``/``qd0``: ``(n,)`` initial joint angles
    (rad) and rates (rad/s); ``joint_limits``: ``(n, 2)`` lower/upper angles or ``None``;
    ``torque_limits``: ``(n,)`` absolute torque bounds (N m) or ``None``.
    """

    name: str
    links: tuple[Link, ...]
    base: np.ndarray = field(default_factory=lambda: np.zeros(2))
    base_angle: float = 0.0
    q0: np.ndarray | None = None
    qd0: np.ndarray | None = None
    joint_limits: np.ndarray | None = None
    torque_limits: np.ndarray | None = None

    def __post_init__(self) -> None:
        where = f"robot {self.name!r}"
        links = tuple(self.links)
        if not links:
            raise InputError("links", self.links, "must list at least one link", where)
        n = len(links)
        object.__setattr__(self, "links", links)
        object.__setattr__(self, "base", vector(self.base, "base", 2, where).copy())
        object.__setattr__(self, "base_angle", finite_float(self.base_angle, "base_angle", where))
        q0 = np.zeros(n) if self.q0 is None else vector(self.q0, "q0", n, where).copy()
        qd0 = np.zeros(n) if self.qd0 is None else vector(self.qd0, "qd0", n, where).copy()
        object.__setattr__(self, "q0", q0)
        object.__setattr__(self, "qd0", qd0)
        if self.joint_limits is not None:
            lim = finite_array(self.joint_limits, "joint_limits", where, shape=(n, 2)).copy()
            if np.any(lim[:, 0] >= lim[:, 1]):
                raise InputError("joint_limits", self.joint_limits, "need lower < upper", where)
            object.__setattr__(self, "joint_limits", lim)
        if self.torque_limits is not None:
            tl = vector(self.torque_limits, "torque_limits", n, where).copy()
            if np.any(tl <= 0):
                raise InputError("torque_limits", self.torque_limits, "must all be > 0", where)
            object.__setattr__(self, "torque_limits", tl)

    # -- kinematics ---------------------------------------------------------------------------
    @property
    def n_joints(self) -> int:
        return len(self.links)

    @cached_property
    def lengths(self) -> np.ndarray:
        """Link lengths ``(n,)`` (m)."""
        return np.array([link.length for link in self.links])

    @cached_property
    def widths(self) -> np.ndarray:
        """Link widths ``(n,)`` (m: a capsule's diameter, a box's width)."""
        return np.array([link.width for link in self.links])

    @cached_property
    def masses(self) -> np.ndarray:
        """Link masses ``(n,)`` (kg)."""
        return np.array([link.mass for link in self.links])

    def _q(self, q: Any) -> np.ndarray:
        return vector(q, "q", self.n_joints, f"robot {self.name!r}")

    # The public methods check their arguments (:mod:`contactmech.validation`); the
    # simulator's loop checks the joint state once at its boundary and calls the
    # ``*_checked`` methods, which take float arrays of the right shape as they are.

    def link_angles(self, q: Any) -> np.ndarray:
        """Absolute link angles ``phi_i``, shape ``(n,)``."""
        return self.link_angles_checked(self._q(q))

    def link_angles_checked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`link_angles` of a checked ``q (n,)`` (float, finite; not re-checked)."""
        return self.base_angle + np.cumsum(q)

    def joint_positions(self, q: Any) -> np.ndarray:
        """Positions of joints ``1..n`` and of the end effector, shape ``(n + 1, 2)``."""
        return self._joints(self.link_angles(q))

    def joint_positions_checked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`joint_positions` of a checked ``q (n,)``."""
        return self._joints(self.link_angles_checked(q))

    def _joints(self, phi: np.ndarray) -> np.ndarray:
        return arm_joints_kernel(self.base, self.lengths, phi)

    def end_effector(self, q: Any) -> np.ndarray:
        """End-effector pose ``(x, y, phi_n)``, shape ``(3,)`` (``q`` checked once)."""
        return self.end_effector_checked(self._q(q))

    def end_effector_checked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`end_effector` of a checked ``q (n,)``."""
        phi = self.link_angles_checked(q)
        p = self._joints(phi)[-1]
        return np.array([p[0], p[1], phi[-1]])

    def link_poses(self, q: Any) -> np.ndarray:
        """Centre pose ``(x, y, phi_i)`` of every link, shape ``(n, 3)``."""
        return self.link_poses_checked(self._q(q))

    def link_poses_checked(self, q: np.ndarray) -> np.ndarray:
        """:meth:`link_poses` of a checked ``q (n,)``."""
        phi = self.link_angles_checked(q)
        joints = self._joints(phi)
        centres = 0.5 * (joints[:-1] + joints[1:])
        return np.column_stack([centres, phi])

    def point_jacobian(self, q: Any, link: int, point: Any) -> np.ndarray:
        """Jacobian ``(2, n)`` of a world point ``point`` ``(2,)`` fixed to link ``link``."""
        if not 0 <= int(link) < self.n_joints:
            raise InputError("link", link, f"must be in 0..{self.n_joints - 1}")
        p = vector(point, "point", 2)
        return self._point_jacobian(self.joint_positions(q), int(link), p)

    def _point_jacobian(self, joints: np.ndarray, link: int, p: np.ndarray) -> np.ndarray:
        jac = np.zeros((2, self.n_joints))
        r = p - joints[: int(link) + 1]
        jac[0, : int(link) + 1] = -r[:, 1]
        jac[1, : int(link) + 1] = r[:, 0]
        return jac

    def jacobian(self, q: Any, *, orientation: bool = False) -> np.ndarray:
        """End-effector Jacobian ``(2, n)``; with ``orientation``, ``(3, n)`` of ``(x, y, phi)``."""
        return self.jacobian_checked(self._q(q), orientation=orientation)

    def jacobian_checked(self, q: np.ndarray, *, orientation: bool = False) -> np.ndarray:
        """:meth:`jacobian` of a checked ``q (n,)``."""
        joints = self.joint_positions_checked(q)
        jac = self._point_jacobian(joints, self.n_joints - 1, joints[-1])
        if orientation:
            jac = np.vstack([jac, np.ones(self.n_joints)])
        return jac

    # -- dynamics -----------------------------------------------------------------------------
    @cached_property
    def moments(self) -> np.ndarray:
        """Link inertias about their centres ``(n,)`` (kg m^2)."""
        return np.array([link.moment for link in self.links])

    def mass_matrix(self, q: Any) -> np.ndarray:
        """``M(q)``, shape ``(n, n)``, symmetric positive definite."""
        return self.dynamics_terms_checked(self._q(q), np.zeros(self.n_joints), np.zeros(2))[0]

    def coriolis(self, q: Any, qd: Any) -> np.ndarray:
        """Coriolis and centrifugal torques ``C(q, q_d) q_d``, shape ``(n,)``."""
        qd = vector(qd, "qd", self.n_joints, f"robot {self.name!r}")
        return self.dynamics_terms_checked(self._q(q), qd, np.zeros(2))[1]

    def gravity_torques(self, q: Any, gravity: Sequence[float] | np.ndarray) -> np.ndarray:
        """``g(q) = -sum_i m_i J_{c_i}^T g_vec`` for world gravity ``g_vec`` ``(2,)``, ``(n,)``."""
        return self.gravity_torques_checked(self._q(q), vector(gravity, "gravity", 2))

    def gravity_torques_checked(self, q: np.ndarray, gravity: np.ndarray) -> np.ndarray:
        """:meth:`gravity_torques` of checked ``q (n,)`` and ``gravity (2,)``."""
        return self.dynamics_terms_checked(q, np.zeros(self.n_joints), gravity)[2]

    def dynamics_terms(
        self, q: Any, qd: Any, gravity: Sequence[float] | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M(q) (n, n), C(q, q_d) q_d (n,), g(q) (n,))`` from one Jacobian evaluation
        (what a simulator step needs; the same values as the three separate methods)."""
        q = self._q(q)
        qd = vector(qd, "qd", self.n_joints, f"robot {self.name!r}")
        return self.dynamics_terms_checked(q, qd, vector(gravity, "gravity", 2))

    def dynamics_terms_checked(
        self, q: np.ndarray, qd: np.ndarray, gravity: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`dynamics_terms` of checked ``q, qd (n,)`` and ``gravity (2,)``
        (:func:`arm_terms_kernel`)."""
        return arm_terms_kernel(
            self.lengths, self.masses, self.moments, self.base_angle, q, qd, gravity
        )

    def energy(self, q: Any, qd: Any, gravity: Sequence[float] | np.ndarray) -> float:
        """Kinetic plus potential energy ``(1/2) q_d^T M q_d - sum_i m_i g_vec . c_i`` (J)."""
        qd = vector(qd, "qd", self.n_joints)
        return self.energy_checked(self._q(q), qd, vector(gravity, "gravity", 2))

    def energy_checked(self, q: np.ndarray, qd: np.ndarray, gravity: np.ndarray) -> float:
        """:meth:`energy` of checked ``q, qd (n,)`` and ``gravity (2,)``."""
        centres = self.link_poses_checked(q)[:, :2]
        m = self.dynamics_terms_checked(q, qd, gravity)[0]
        return float(0.5 * qd @ m @ qd - self.masses @ (centres @ gravity))

    def forward_dynamics(
        self, q: Any, qd: Any, tau: Any, gravity: Sequence[float] | np.ndarray
    ) -> np.ndarray:
        """Joint accelerations ``M^-1 (tau - C q_d - g)`` without contact, shape ``(n,)``."""
        tau = vector(tau, "tau", self.n_joints)
        m, coriolis, grav = self.dynamics_terms(q, qd, gravity)
        return np.asarray(np.linalg.solve(m, tau - coriolis - grav))


@njit(cache=True)
def arm_joints_kernel(base: np.ndarray, lengths: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Joint positions ``p_1 = base``, ``p_(i+1) = p_i + l_i u_i`` and the end effector,
    ``(n + 1, 2)``, for absolute link angles ``phi (n,)`` (module docstring)."""
    n = len(phi)
    out = np.empty((n + 1, 2))
    out[0, 0], out[0, 1] = base[0], base[1]
    for i in range(n):
        out[i + 1, 0] = out[i, 0] + lengths[i] * math.cos(phi[i])
        out[i + 1, 1] = out[i, 1] + lengths[i] * math.sin(phi[i])
    return out


@njit(cache=True)
def arm_free_kernel(
    lengths: np.ndarray,
    masses: np.ndarray,
    moments: np.ndarray,
    base_angle: float,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    gravity: np.ndarray,
    h: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One step's free motion of an arm: ``M(q) (n, n)``, its Cholesky factor ``L`` (``M = L
    L^T``) and ``L^-1`` (``(n, n)`` each: the step's scaled rates, :mod:`.robot_step`), and
    ``q_d* = q_d + h M^-1 (tau - C q_d - g) (n,)`` (semi-implicit Euler;
    :func:`arm_terms_kernel`)."""
    m, c, g = arm_terms_kernel(lengths, masses, moments, base_angle, q, qd, gravity)
    lower = np.linalg.cholesky(m)
    return m, lower, np.linalg.inv(lower), qd + h * np.linalg.solve(m, tau - c - g)


@njit(cache=True)
def arm_terms_kernel(
    lengths: np.ndarray,
    masses: np.ndarray,
    moments: np.ndarray,
    base_angle: float,
    q: np.ndarray,
    qd: np.ndarray,
    gravity: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``M(q) (n, n)``, ``C(q, q_d) q_d (n,)`` and ``g(q) (n,)`` of a planar serial arm (module
    docstring), link by link from the centre-of-mass Jacobians.

    With ``u_k = (cos phi_k, sin phi_k)``, ``omega_k = q_d_1 + .. + q_d_k`` and ``a_ik = l_k``
    (``k < i``), ``l_i / 2`` (``k = i``): ``c_i = base + sum_{k <= i} a_ik u_k``, column ``j``
    of ``J_{c_i}`` is ``sum_{j <= k <= i} a_ik perp(u_k)``, and ``J_dot_{c_i} q_d = -sum_k a_ik
    omega_k^2 u_k`` (the centre's acceleration at ``q_dd = 0``). Then ``M = sum_i m_i J_i^T J_i
    + I_i w_i w_i^T``, ``g = -sum_i m_i J_i^T g_vec`` and, the rotational blocks being
    constant, ``C q_d = sum_i m_i J_i^T J_dot_i q_d`` (Lagrange's equations for ``M = sum_i
    m_i J_i^T J_i + const``; Spong, Hutchinson and Vidyasagar, *Robot Modeling and Control*,
    §7.2; tests/dynamics/test_robots.py checks it against ``M_dot q_d - grad(q_d^T M q_d)/2``
    and the two-link closed form of §7.3).
    """
    n = len(q)
    ux, uy, w2 = np.empty(n), np.empty(n), np.empty(n)
    phi, omega = base_angle, 0.0
    for k in range(n):
        phi += q[k]
        omega += qd[k]
        ux[k], uy[k], w2[k] = math.cos(phi), math.sin(phi), omega * omega
    m = np.zeros((n, n))
    c = np.zeros(n)
    g = np.zeros(n)
    jac = np.zeros((2, n))
    for i in range(n):
        sx = sy = ax = ay = 0.0
        for k in range(i, -1, -1):
            a = lengths[k] * (0.5 if k == i else 1.0)
            sx -= a * uy[k]
            sy += a * ux[k]
            jac[0, k], jac[1, k] = sx, sy
            ax -= a * w2[k] * ux[k]
            ay -= a * w2[k] * uy[k]
        mi = masses[i]
        for r in range(i + 1):
            g[r] -= mi * (jac[0, r] * gravity[0] + jac[1, r] * gravity[1])
            c[r] += mi * (jac[0, r] * ax + jac[1, r] * ay)
            for s in range(i + 1):
                m[r, s] += mi * (jac[0, r] * jac[0, s] + jac[1, r] * jac[1, s]) + moments[i]
    return m, c, g


@njit(cache=True)
def arm_series_kernel(
    base: np.ndarray,
    lengths: np.ndarray,
    masses: np.ndarray,
    moments: np.ndarray,
    base_angle: float,
    q: np.ndarray,
    qd: np.ndarray,
    gravity: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Per sample of a joint trajectory ``q, qd (T, n)``: the energy ``(T,)`` of
    :meth:`PlanarArm.energy` (``q_d^T M q_d / 2 - sum_i m_i g_vec . c_i``, J) and the
    end-effector pose ``(T, 3)`` of :meth:`PlanarArm.end_effector` (a simulation's series,
    computed in one call)."""
    steps, n = q.shape
    energy = np.empty(steps)
    ee = np.empty((steps, 3))
    for s in range(steps):
        phi = base_angle + np.cumsum(q[s])
        joints = arm_joints_kernel(base, lengths, phi)
        m = arm_terms_kernel(lengths, masses, moments, base_angle, q[s], qd[s], gravity)[0]
        kinetic = 0.0
        for i in range(n):
            row = 0.0
            for j in range(n):
                row += m[i, j] * qd[s, j]
            kinetic += qd[s, i] * row
        potential = 0.0
        for i in range(n):
            cx = 0.5 * (joints[i, 0] + joints[i + 1, 0])
            cy = 0.5 * (joints[i, 1] + joints[i + 1, 1])
            potential += masses[i] * (cx * gravity[0] + cy * gravity[1])
        energy[s] = 0.5 * kinetic - potential
        ee[s, 0], ee[s, 1], ee[s, 2] = joints[n, 0], joints[n, 1], phi[n - 1]
    return energy, ee
