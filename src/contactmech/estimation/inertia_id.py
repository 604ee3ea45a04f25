"""Link inertial parameters of a planar arm from joint trajectories and torques.

Each link ``i`` has four inertial parameters in its own frame (x along the link, origin at
its joint): ``π_i = (m, h_x, h_y, I)`` — mass, first moment ``h = m c`` (``c`` the centre of
mass) and the moment of inertia about the joint. The joint torques are linear in them,
``τ = Y(q, q̇, q̈) π`` (Atkeson, An & Hollerbach 1986), and the regressor ``Y`` comes from the
planar Newton–Euler recursion run once per parameter: with ``ω_i, α_i`` the link's rate and
acceleration, ``a_i`` its joint's acceleration, ``u_i`` its direction and ``H = h_x u +
h_y u^⊥``,

    F_i = m (a_i - g) + α_i H^⊥ - ω_i² H,   N_i = I α_i + H × (a_i - g),
    f_i = F_i + f_{i+1},   τ_i = N_i + τ_{i+1} + l_i u_i × f_{i+1}.

Not every parameter shows in the torques: the *base parameters* ``β = B π`` are the
combinations that do (Gautier & Khalil 1990), found by keeping the regressor's columns that
add rank in the order ``I, h_x, h_y, m`` link by link (``β_k = π_k + Σ K_kj π_j`` over the
dropped columns ``j``). Plain least squares estimates ``β`` with standard errors
``σ̂² (Y_βᵀ Y_β)⁻¹``; it can land where no physical arm exists. The physically consistent
estimate (Wensing, Kim & Slotine, *Linear matrix inequalities for physically consistent
inertial parameter identification*, 2017) solves

    minimise ‖Y π - τ‖² + ε ‖π - π₀‖²   subject to   [[I, h_x, h_y], [h_x, m, 0], [h_y, 0, m]] ⪰ 0,

per link — the planar form of the pseudo-inertia ``[[Σ, h], [hᵀ, m]] ⪰ 0`` (``I = tr Σ``):
``m ≥ 0`` and ``I ≥ |h|²/m`` (a non-negative inertia about the centre of mass). ``π₀``
(the arm's nominal parameters) and a tiny ``ε`` fix the parameters the torques cannot see.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.dynamics.arm import PlanarArm
from contactmech.errors import InputError
from contactmech.estimation.conic import conic_least_squares, svec_map
from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.spatial import cross2
from contactmech.validation import finite_array, finite_float, vector

__all__ = [
    "InertiaEstimate",
    "InertiaMethod",
    "arm_parameters",
    "identify_inertia",
    "inertia_regressor",
    "pseudo_inertia",
]

#: Names of a link's four parameters, in the order of ``π_i``.
PARAMETER_NAMES = ("m", "hx", "hy", "I")
_RANK_ORDER = (3, 1, 2, 0)  # I, h_x, h_y, m: the columns kept first for the base parameters


class InertiaMethod(TextEnum):
    """Least squares under the pseudo-inertia LMIs (an SDP through Clarabel)."""

    CONSISTENT_SDP = "consistent_sdp"


def arm_parameters(arm: PlanarArm) -> np.ndarray:
    """The nominal parameters ``(n, 4)`` of ``arm``'s uniform links: ``(m, m l/2, 0,
    I_c + m l²/4)`` (parallel-axis theorem about the joint).

    >>> from contactmech.dynamics.arm import Link
    >>> arm_parameters(PlanarArm("a", links=(Link(1.0, 3.0, width=1e-9),))).round(6)
    array([[3. , 1.5, 0. , 1. ]])
    """
    rows = [(k.mass, 0.5 * k.mass * k.length, 0.0, k.moment + k.mass * k.length**2 / 4)
            for k in arm.links]  # fmt: skip
    return np.array(rows)


def pseudo_inertia(params: Any) -> np.ndarray:
    """The planar pseudo-inertia LMI matrix ``(3, 3)`` of one link's ``(m, h_x, h_y, I)``."""
    m, hx, hy, inertia = vector(params, "params", 4)
    return np.array([[inertia, hx, hy], [hx, m, 0.0], [hy, 0.0, m]])


def inertia_regressor(
    arm: PlanarArm, q: Any, qd: Any, qdd: Any, gravity: Sequence[float] = (0.0, -9.81)
) -> np.ndarray:
    """``Y`` ``(T, n, 4 n)`` with ``τ_t = Y_t π`` for joint samples ``q, q̇, q̈`` ``(T, n)``
    (the recursion of the module docstring; ``π`` link by link, :data:`PARAMETER_NAMES`).

    >>> from contactmech.dynamics.arm import Link
    >>> arm = PlanarArm("a", links=(Link(1.0, 2.0),))
    >>> y = inertia_regressor(arm, [[0.0]], [[0.0]], [[1.0]])  # τ = I q̈ + g h_x cos q
    >>> y[0].round(4) + 0.0
    array([[0.  , 9.81, 0.  , 1.  ]])
    """
    n = arm.n_joints
    arrays = [
        finite_array(x, name, shape=(None, n)) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd"))
    ]
    q_, qd_, qdd_ = arrays
    if not q_.shape == qd_.shape == qdd_.shape:
        raise InputError("qd", qd_.shape, f"q, qd and qdd must all have shape {q_.shape}")
    g = vector(gravity, "gravity", 2)
    phi = arm.base_angle + np.cumsum(q_, axis=1)
    omega, alpha = np.cumsum(qd_, axis=1), np.cumsum(qdd_, axis=1)
    u = np.stack([np.cos(phi), np.sin(phi)], axis=2)  # (T, n, 2)
    up = np.stack([-u[..., 1], u[..., 0]], axis=2)
    steps = arm.lengths[None, :, None] * (alpha[..., None] * up - omega[..., None] ** 2 * u)
    acc = np.concatenate([np.zeros((len(q_), 1, 2)), np.cumsum(steps, axis=1)[:, :-1]], axis=1)
    rel = acc - g  # a_i - g, (T, n, 2)
    out = np.zeros((len(q_), n, 4 * n))
    for i in range(n):
        # wrench (F_i, N_i) of each of link i's parameters: (4, T, 2) forces, (4, T) moments
        hu, hup = u[:, i], up[:, i]
        force = np.stack([
            rel[:, i],
            alpha[:, i, None] * hup - omega[:, i, None] ** 2 * hu,
            -alpha[:, i, None] * hu - omega[:, i, None] ** 2 * hup,
            np.zeros_like(hu),
        ])  # fmt: skip
        moment = np.stack(
            [np.zeros(len(q_)), cross2(hu, rel[:, i]), cross2(hup, rel[:, i]), alpha[:, i]]
        )
        # propagate to joints i, i-1, ..., 0
        f, tau = force, moment
        for j in range(i, -1, -1):
            if j < i:
                tau = tau + cross2(arm.lengths[j] * u[None, :, j], f)
            out[:, j, 4 * i : 4 * i + 4] = tau.T
    return out


@dataclass(frozen=True, kw_only=True)
class InertiaEstimate(SolverResult):
    """Identified link parameters (module docstring).

    ``parameters`` ``(n, 4)`` the consistent estimate ``(m, h_x, h_y, I)`` per link, with
    ``masses`` ``(n,)``, ``centers`` ``(n, 2)`` and ``inertias`` (about the centre, ``(n,)``)
    read off it; ``base_map`` ``B`` ``(k, 4n)``, ``base_names`` (the kept column of each
    combination); ``base_parameters`` ``(k,)`` of the consistent estimate;
    ``least_squares`` ``(k,)`` and ``std_error`` ``(k,)`` the plain least-squares base
    estimate; ``least_squares_consistent``: whether any physical arm has those base
    parameters; ``min_eigenvalue``: the smallest eigenvalue of the estimate's pseudo-inertias
    (≥ 0 up to the solver's tolerance); ``residual``: the relative RMS torque misfit.
    """

    parameters: np.ndarray
    base_map: np.ndarray
    base_names: tuple[str, ...]
    base_parameters: np.ndarray
    least_squares: np.ndarray
    std_error: np.ndarray
    least_squares_consistent: bool
    min_eigenvalue: float
    samples: int
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: InertiaMethod

    @property
    def masses(self) -> np.ndarray:
        """Link masses ``(n,)`` (kg)."""
        return np.asarray(self.parameters[:, 0])

    @property
    def centers(self) -> np.ndarray:
        """Centres of mass ``(n, 2)`` in the link frames (m): ``h / m``."""
        return np.asarray(self.parameters[:, 1:3] / self.parameters[:, :1])

    @property
    def inertias(self) -> np.ndarray:
        """Moments of inertia about the centres of mass ``(n,)`` (kg m²): ``I - |h|²/m``."""
        p = self.parameters
        return np.asarray(p[:, 3] - (p[:, 1] ** 2 + p[:, 2] ** 2) / p[:, 0])


def _base_map(y: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:
    """``B`` ``(k, p)`` and names: columns kept in the order I, h_x, h_y, m link by link."""
    p = y.shape[1]
    order = [4 * i + k for i in range(p // 4) for k in _RANK_ORDER]
    scale = np.linalg.norm(y, axis=0).max()
    kept: list[int] = []
    for col in order:
        trial = y[:, [*kept, col]]
        if np.linalg.matrix_rank(trial, tol=1e-9 * scale * np.sqrt(len(y))) > len(kept):
            kept.append(col)
    dropped = [c for c in range(p) if c not in kept]
    b = np.zeros((len(kept), p))
    b[np.arange(len(kept)), kept] = 1.0
    if dropped:
        k_mat = np.linalg.lstsq(y[:, kept], y[:, dropped], rcond=None)[0]
        k_mat[np.abs(k_mat) < 1e-9] = 0.0
        b[:, dropped] = k_mat
    names = tuple(f"{PARAMETER_NAMES[c % 4]}_{c // 4}" for c in kept)
    return b, names


def _consistency_lmis(n: int) -> list[tuple[np.ndarray, np.ndarray | None]]:
    """The per-link LMI of the module docstring as ``svec`` maps of ``π`` ``(4n,)``."""
    lmis: list[tuple[np.ndarray, np.ndarray | None]] = []
    for i in range(n):
        blocks = np.zeros((4 * n, 3, 3))
        for k in range(4):
            e = np.zeros(4)
            e[k] = 1.0
            blocks[4 * i + k] = pseudo_inertia(e)
        lmis.append((svec_map(blocks), None))
    return lmis


def _log_arrays(log: Mapping[str, Any], n: int) -> tuple[np.ndarray, ...]:
    """``q, q̇, q̈, τ`` ``(T, n)`` from a log; ``qd``, ``qdd`` by second-order differences in
    ``t`` when absent."""
    for key in ("q", "tau"):
        if key not in log:
            raise InputError("log", sorted(log), f"needs column {key!r}")
    q = finite_array(log["q"], "q", shape=(None, n))
    tau = finite_array(log["tau"], "tau", shape=q.shape)
    derived: dict[str, np.ndarray] = {}
    for key, source in (("qd", q), ("qdd", None)):
        if key in log:
            derived[key] = finite_array(log[key], key, shape=q.shape)
            continue
        if "t" not in log:
            raise InputError("log", sorted(log), f"needs {key!r} or times 't' to differentiate")
        t = finite_array(log["t"], "t", shape=(q.shape[0],))
        base = derived["qd"] if source is None else source
        derived[key] = np.gradient(base, t, axis=0, edge_order=2)
    return q, derived["qd"], derived["qdd"], tau


def identify_inertia(
    arm: PlanarArm,
    log: Mapping[str, Any],
    *,
    gravity: Sequence[float] = (0.0, -9.81),
    prior: Any = None,
    tolerance: float = 0.05,
) -> InertiaEstimate:
    """Identify ``arm``'s link parameters from ``log`` (module docstring).

    ``log``: ``q`` and ``tau`` ``(T, n)`` (rad, N m) with ``qd``, ``qdd`` ``(T, n)`` or times
    ``t`` ``(T,)`` to differentiate; ``prior`` ``(n, 4)`` (default :func:`arm_parameters`)
    fixes what the torques cannot see; ``tolerance`` bounds the relative RMS torque misfit
    (``INCONSISTENT`` above). Fewer torque samples than base parameters: ``DEGENERATE``.
    """
    n = arm.n_joints
    q, qd, qdd, tau = _log_arrays(log, n)
    tolerance = finite_float(tolerance, "tolerance", low=0.0)
    pi0 = arm_parameters(arm) if prior is None else finite_array(prior, "prior", shape=(n, 4))
    y = inertia_regressor(arm, q, qd, qdd, gravity).reshape(-1, 4 * n)
    rhs = tau.reshape(-1)
    b, names = _base_map(y)
    k = len(names)
    nan_k = np.full(k, np.nan)
    common = {"base_map": b, "base_names": names, "samples": q.shape[0],
              "method": InertiaMethod.CONSISTENT_SDP, "tolerance": tolerance}  # fmt: skip
    if len(rhs) <= k:
        return InertiaEstimate(
            parameters=np.full((n, 4), np.nan), base_parameters=nan_k, least_squares=nan_k,
            std_error=nan_k, least_squares_consistent=False, min_eigenvalue=float("nan"),
            status=EstimateStatus.DEGENERATE, iterations=0, residual=float("nan"),
            message=f"{len(rhs)} torque samples for {k} base parameters", **common,
        )  # fmt: skip
    y_base = y @ np.linalg.pinv(b)  # columns of the kept parameters: Y = Y_β B
    beta, *_ = np.linalg.lstsq(y_base, rhs, rcond=None)
    sigma2 = float(np.sum((y_base @ beta - rhs) ** 2)) / (len(rhs) - k)
    std_error = np.sqrt(sigma2 * np.diag(np.linalg.inv(y_base.T @ y_base)))
    lmis = _consistency_lmis(n)
    # is any consistent π mapped to the least-squares β? (distance, scaled by |β|)
    reach = conic_least_squares(b, beta, psd=lmis)
    ls_consistent = bool(
        reach.ok and np.linalg.norm(b @ reach.x - beta) <= 1e-6 * np.linalg.norm(beta)
    )
    eps = 1e-6 * float(np.linalg.norm(y, axis=0).max())
    g = np.vstack([y, eps * np.eye(4 * n)])
    h = np.concatenate([rhs, eps * pi0.reshape(-1)])
    sol = conic_least_squares(g, h, psd=lmis)
    if not sol.ok:
        return InertiaEstimate(
            parameters=np.full((n, 4), np.nan), base_parameters=nan_k, least_squares=beta,
            std_error=std_error, least_squares_consistent=ls_consistent,
            min_eigenvalue=float("nan"), status=EstimateStatus.NOT_CONVERGED,
            iterations=sol.iterations, residual=float("nan"),
            message=f"Clarabel: {sol.status}", **common,
        )  # fmt: skip
    params = sol.x.reshape(n, 4)
    min_eig = min(float(np.linalg.eigvalsh(pseudo_inertia(p)).min()) for p in params)
    residual = float(np.linalg.norm(y @ sol.x - rhs) / max(np.linalg.norm(rhs), 1e-300))
    ok = residual <= tolerance
    return InertiaEstimate(
        parameters=params, base_parameters=b @ sol.x, least_squares=beta, std_error=std_error,
        least_squares_consistent=ls_consistent, min_eigenvalue=min_eig,
        status=EstimateStatus.SOLVED if ok else EstimateStatus.INCONSISTENT,
        iterations=sol.iterations, residual=residual,
        message=f"{k} base parameters from {len(rhs)} torques: torque misfit {residual:.2g}"
        + ("" if ls_consistent else "; plain least squares is not physically consistent")
        + ("" if ok else f" > {tolerance:g}"),
        **common,
    )  # fmt: skip
