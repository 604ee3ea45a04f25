"""Localising an object of known shape by touch alone: a particle filter on the contact
manifold.

A finger moves along a ray (from ``start`` in direction ``d``) until it touches the object,
a convex polygon at an unknown planar pose ``x = (x, y, θ)``; the touch is the contact point
``c`` (noise ``σ_c``). The poses consistent with every touch so far form the *contact
manifold* ``{x : sdf(T(x)⁻¹ c_j) = 0 for all j, the ray free before c_j}`` — a set of measure
zero, so with a precise sensor a plain particle filter (weights ``exp(-sdf²/2σ_c²)`` on the
predicted particles) starves: almost no particle is near enough to it. Koval, Pollard &
Srinivasa (*Pose estimation for planar contact manipulation with manifold particle filters*,
IJRR 2015) sample on the manifold instead and weight by the prior there. Here each touch

1. projects every particle onto the manifold of all touches so far (Gauss–Newton on the
   signed distances, minimum-norm steps: the nearest consistent pose);
2. weights the projected pose ``x'`` by the prior density there (the object does not move,
   so the posterior on the manifold is the Gaussian prior restricted to it; the manifold's
   volume element is neglected), times ``exp(-Σ sdf²/2σ_c²)`` of what the projection left
   and zero where the ray would have passed through the object before ``c``;
3. resamples systematically, roughens by a fraction of the kernel bandwidth (Silverman's
   rule, θ scaled by the shape's size ``L``) and replaces a quarter of the set by fresh
   draws from the prior, so that a mode the touches have not yet ruled out is not lost.

The estimate is the weighted mean (angles by their circular mean); ``ess`` records the
effective sample size after every touch (:mod:`~contactmech.estimation.particle`).
``residual``: the RMS signed distance (m) of the touches from the object at the estimate.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.estimation.particle import effective_sample_size, systematic_resample
from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, positive_float, positive_int

__all__ = [
    "Touch",
    "TouchLocalization",
    "TouchMethod",
    "localize_by_touch",
    "polygon_sdf",
    "probe_contact",
]


class TouchMethod(TextEnum):
    """The manifold particle filter (projection, prior kernel density, resampling)."""

    MANIFOLD_PARTICLE_FILTER = "manifold_particle_filter"


@dataclass(frozen=True)
class Touch:
    """One probe: the finger's ``start`` ``(2,)``, unit ``direction`` ``(2,)`` and the
    ``contact`` point ``(2,)`` where it stopped (world frame, m)."""

    start: np.ndarray
    direction: np.ndarray
    contact: np.ndarray


def polygon_sdf(vertices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Signed distance ``(...,)`` of ``points`` ``(..., 2)`` to a convex polygon (``vertices``
    ``(V, 2)`` counter-clockwise): ``max_e (n_e · p - b_e)`` over its edges' outward normals,
    exact inside and on the faces' normal strips (a lower bound near the vertices outside).

    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> polygon_sdf(square, np.array([[0.5, 0.5], [0.5, 1.25]])).tolist()
    [-0.5, 0.25]
    """
    edges = np.roll(vertices, -1, axis=0) - vertices
    normals = np.column_stack([edges[:, 1], -edges[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, vertices)
    return np.asarray(np.max(points @ normals.T - offsets, axis=-1))


def probe_contact(vertices: Any, pose: Any, start: Any, direction: Any) -> np.ndarray | None:
    """Where a finger moving from ``start`` ``(2,)`` along ``direction`` ``(2,)`` first touches
    the polygon ``vertices`` ``(V, 2)`` at ``pose`` ``(3,)`` (world, ``(2,)``), or None if it
    misses: the nearest ray–edge intersection ``s + t d = a + λ (b - a)``, ``t ≥ 0``,
    ``0 ≤ λ ≤ 1`` (the probe a simulated touch sensor reports).

    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> probe_contact(square, [0.0, 0.0, 0.0], [-1.0, 0.5], [1.0, 0.0]).tolist()
    [0.0, 0.5]
    """
    verts = finite_array(vertices, "vertices", shape=(None, 2))
    x = finite_array(pose, "pose", shape=(3,))
    s = _to_object(x[None], finite_array(start, "start", shape=(2,))[None])[0, 0]
    d = finite_array(direction, "direction", shape=(2,))
    c, si = np.cos(x[2]), np.sin(x[2])
    d = np.array([c * d[0] + si * d[1], -si * d[0] + c * d[1]])
    best = np.inf
    for a, b in zip(verts, np.roll(verts, -1, axis=0), strict=True):
        mat = np.column_stack([d, a - b])
        if abs(np.linalg.det(mat)) < 1e-15:
            continue
        t, lam = np.linalg.solve(mat, a - s)
        if t >= 0 and -1e-12 <= lam <= 1 + 1e-12:
            best = min(best, float(t))
    if not np.isfinite(best):
        return None
    local = s + best * d
    return np.array([c * local[0] - si * local[1], si * local[0] + c * local[1]]) + x[:2]


def _to_object(poses: np.ndarray, points: np.ndarray) -> np.ndarray:
    """World ``points`` ``(m, 2)`` in the frames of ``poses`` ``(P, 3)`` → ``(P, m, 2)``."""
    d = points[None, :, :] - poses[:, None, :2]
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def _residuals(vertices: np.ndarray, poses: np.ndarray, contacts: np.ndarray) -> np.ndarray:
    return polygon_sdf(vertices, _to_object(poses, contacts))


def _project(vertices: np.ndarray, poses: np.ndarray, contacts: np.ndarray,
             length: float, sweeps: int = 10) -> np.ndarray:  # fmt: skip
    """Gauss–Newton with minimum-norm steps (θ scaled by ``length``) onto sdf = 0, each step
    at most ``length / 4`` long in the scaled coordinates (a trust region: the signed
    distance is only piecewise smooth)."""
    x = poses.copy()
    scale = np.array([1.0, 1.0, 1.0 / length])
    for _ in range(sweeps):
        r = _residuals(vertices, x, contacts)  # (P, m)
        jac = np.empty((*r.shape, 3))
        for k in range(3):
            step = np.zeros(3)
            step[k] = 1e-7 * scale[k] * length
            jac[..., k] = (_residuals(vertices, x + step, contacts) - r) / step[k]
        js = jac * scale  # in scaled coordinates (x, y, L θ)
        step = np.einsum("pkm,pm->pk", np.linalg.pinv(js), r)
        size = np.linalg.norm(step, axis=1, keepdims=True)
        x -= step * np.minimum(1.0, 0.25 * length / np.maximum(size, 1e-300)) * scale
    return x


def _ray_clear(vertices: np.ndarray, poses: np.ndarray, touch: Touch, sigma: float) -> np.ndarray:
    """``(P,)``: the finger's path from ``start`` to just before ``contact`` stays outside."""
    t = np.linspace(0.0, 1.0, 24)[:-1, None]
    path = touch.start + t * (touch.contact - touch.start) - 3 * sigma * touch.direction
    return np.asarray(np.all(_residuals(vertices, poses, path) > -sigma, axis=1))


@dataclass(frozen=True, kw_only=True)
class TouchLocalization(SolverResult):
    """The pose ``(3,)`` ``(x, y, θ)``, the final ``particles`` ``(N, 3)`` with ``weights``
    ``(N,)``, and ``ess`` ``(K,)`` the effective sample size (fraction of N) after each touch."""

    pose: np.ndarray
    particles: np.ndarray
    weights: np.ndarray
    ess: np.ndarray
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: TouchMethod


def localize_by_touch(
    vertices: Any,
    touches: Sequence[Touch],
    prior_mean: Any,
    prior_std: Any,
    *,
    particles: int = 400,
    contact_sigma: float = 5e-4,
    seed: int = 0,
) -> TouchLocalization:
    """The pose of the polygon ``vertices`` ``(V, 2)`` (object frame, counter-clockwise,
    convex) from ``touches``, starting from a Gaussian prior ``prior_mean`` ``(3,)``,
    ``prior_std`` ``(3,)`` (module docstring). ``SOLVED`` when the touches are explained
    within ``3 contact_sigma`` RMS at the estimate, ``INCONSISTENT`` otherwise."""
    verts = finite_array(vertices, "vertices", shape=(None, 2))
    mean = finite_array(prior_mean, "prior_mean", shape=(3,))
    std = finite_array(prior_std, "prior_std", shape=(3,))
    n = positive_int(particles, "particles", low=10)
    sigma = positive_float(contact_sigma, "contact_sigma")
    if not touches:
        raise InputError("touches", touches, "must list at least one touch")
    length = float(np.max(np.linalg.norm(verts - verts.mean(axis=0), axis=1)))
    rng = np.random.default_rng(seed)
    x = mean + std * rng.normal(size=(n, 3))
    metric = np.array([1.0, 1.0, length])
    contacts = np.empty((0, 2))
    ess: list[float] = []
    weights = np.full(n, 1.0 / n)
    for touch in touches:
        contacts = np.vstack([contacts, touch.contact])
        bandwidth = np.maximum(np.std(x * metric, axis=0) * n ** (-1.0 / 7.0), sigma)
        proj = _project(verts, x, contacts, length)
        # the prior's density at the projected poses (Koval et al.: weight by the prior)
        gap = proj - mean
        gap[:, 2] = np.angle(np.exp(1j * gap[:, 2]))
        log_prior = -0.5 * np.sum((gap / std) ** 2, axis=1)
        left = _residuals(verts, proj, contacts)
        log_w = log_prior - 0.5 * np.sum(left**2, axis=1) / sigma**2
        log_w[~_ray_clear(verts, proj, touch, sigma)] = -np.inf
        if not np.any(np.isfinite(log_w)):
            raise InputError("touches", len(ess), "no pose of the prior explains this touch")
        weights = np.exp(log_w - np.max(log_w))
        weights /= weights.sum()
        ess.append(effective_sample_size(weights) / n)
        keep = systematic_resample(weights, rng)
        x = proj[keep] + 0.2 * bandwidth / metric * rng.normal(size=(n, 3))
        fresh = rng.uniform(size=n) < 0.25
        x[fresh] = mean + std * rng.normal(size=(int(fresh.sum()), 3))
    pose = np.r_[np.average(proj[:, :2], axis=0, weights=weights),
                 np.angle(np.sum(weights * np.exp(1j * proj[:, 2])))]  # fmt: skip
    residual = float(np.sqrt(np.mean(_residuals(verts, pose[None], contacts) ** 2)))
    ok = residual <= 3 * sigma
    return TouchLocalization(
        pose=pose, particles=proj, weights=weights, ess=np.array(ess),
        status=EstimateStatus.SOLVED if ok else EstimateStatus.INCONSISTENT,
        message=f"{len(touches)} touches: RMS contact distance {residual:.2g} m, "
        f"ESS after each {', '.join(f'{e:.0%}' for e in ess)}",
        iterations=len(touches), residual=residual, tolerance=3 * sigma,
        method=TouchMethod.MANIFOLD_PARTICLE_FILTER,
    )  # fmt: skip
