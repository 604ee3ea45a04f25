"""Robust grasp quality under uncertainty, as Dex-Net's robust metrics.

A grasp's quality ``Q`` (``ferrari_canny``, ``min_singular`` or ``d_star``) is computed on
``S`` perturbed copies of the grasp (Mahler et al. 2016, "Dex-Net 1.0", and Weisz & Allen
2012, "Pose error robust grasping from contact wrench space metrics": the expected quality
under Gaussian uncertainty, estimated by Monte-Carlo sampling). Each sample ``s`` and contact
``i`` draws independent standard normals ``z``:

- position: ``p_i' = p_i + sigma_position z_pos`` (isotropic, ``d`` components);
- normal: rotated by a small random angle and re-normalised. Planar: by the angle
  ``sigma_normal z``; spatial: about the tangent-plane axis of the rotation vector
  ``v = sigma_normal (z_1 t_1 + z_2 t_2)``, ``n' = cos|v| n + sin|v| v / |v|`` (``t_1, t_2``
  the contact frame's tangents);
- friction: ``mu_i' = max(0, mu_i + sigma_mu z_mu)`` (frictionless contacts keep theirs).

Torsion, models, the centre and the torque scale (``1 / L`` of the unperturbed grasp) are kept,
so every sample is measured in the same units as the nominal. The random numbers are drawn in
a fixed order from one :class:`numpy.random.Generator` seeded with ``seed``, whatever the
sigmas (common random numbers: the same seed compares sigmas on the same draws). The samples
and the unperturbed grasp (``nominal``) are scored in one call of the batch path
(:func:`~contactmech.grasp.quality_batch.ferrari_canny_batch`,
:func:`~contactmech.grasp.batch.force_closure_batch`); ``min_singular``, and grasps that
mix contact models or use ``soft_elliptic`` contacts (no batch kernel), go grasp by grasp.

Reported: the ``mean`` and ``std`` of the samples and the lower ``quantile`` at level ``q``
(the smallest sample value ``x`` with ``F(x) >= q``, ``F`` the empirical distribution).
Note: ``quantile <= mean`` is typical but not a theorem (99 samples at 1 and one at 0 have
mean 0.99 and a 5 % quantile of 1).

>>> from contactmech import Contact, Grasp
>>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
>>> r = robust_quality(pinch, samples=50, seed=1)
>>> round(r.nominal, 6), r.quantile <= r.mean <= r.nominal, r.status.value
(0.333333, True, 'solved')
>>> still = robust_quality(pinch, samples=5, sigma_position=0, sigma_normal=0, sigma_mu=0)
>>> bool((still.values == still.nominal).all())
True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

from contactmech.cone_models import ContactModel, cone_model
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.grasp.model import Grasp
from contactmech.grasp.synthesis import PAD_RADIUS, PAD_TORSION, GraspPlan, PlannedGrasp
from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import finite_float, nonnegative_float, positive_int

__all__ = [
    "DEFAULT_ROBUST_SAMPLES",
    "DEFAULT_SIGMA_MU",
    "DEFAULT_SIGMA_NORMAL",
    "DEFAULT_SIGMA_POSITION",
    "ROBUST_METRICS",
    "ROBUST_POOL",
    "RobustMethod",
    "RobustPlan",
    "RobustQuality",
    "RobustStatus",
    "perturbed_contacts",
    "planned_grasp",
    "rank_robust",
    "robust_quality",
]

#: Metrics :func:`robust_quality` samples.
ROBUST_METRICS = ("ferrari_canny", "min_singular", "d_star")
#: Default number of perturbed samples.
DEFAULT_ROBUST_SAMPLES = 100
#: Default position noise, as a fraction of the grasp's characteristic length ``L``
#: (``sigma_position=None``): 2 % of ``L``.
DEFAULT_SIGMA_POSITION = 0.02
#: Default normal noise: 0.05 rad (about 3 degrees) per rotation axis.
DEFAULT_SIGMA_NORMAL = 0.05
#: Default friction noise (absolute): 0.05.
DEFAULT_SIGMA_MU = 0.05


class RobustStatus(Status):
    """How the sampling ended; every member but ``FAILED`` is a trustworthy answer."""

    SOLVED = "solved"  # every sample scored
    PARTIAL = "partial"  # some samples' solves failed: left out of the statistics
    FAILED = "failed"  # no sample could be scored

    __answers__ = frozenset({"PARTIAL"})


class RobustMethod(TextEnum):
    """How the samples were scored: in one batch call, or grasp by grasp."""

    BATCH = "batch"
    LOOP = "loop"


@dataclass(frozen=True, eq=False, kw_only=True)
class RobustQuality(SolverResult):
    """Statistics of a metric over perturbed copies of a grasp (:func:`robust_quality`).

    ``mean``, ``std``, ``quantile`` (the lower quantile at level ``q``) of the scored samples;
    ``nominal``: the metric of the unperturbed grasp (same path); ``samples``: how many were
    drawn; ``values`` ``(samples,)`` every sample's value (0 for a failed one); ``failed``:
    how many failed; the resolved sigmas (``sigma_position`` absolute) and ``seed``.
    """

    metric: str
    mean: float
    quantile: float
    q: float
    std: float
    samples: int
    nominal: float
    values: np.ndarray
    failed: int
    sigma_position: float
    sigma_normal: float
    sigma_mu: float
    seed: int
    status: RobustStatus
    message: str
    method: RobustMethod
    iterations: int = 0
    residual: float = NOT_APPLICABLE
    tolerance: float = NOT_APPLICABLE

    def to_dict(self) -> dict[str, Any]:
        """Plain numbers for JSON output."""
        return {
            "metric": self.metric,
            "nominal": self.nominal,
            "mean": self.mean,
            "quantile": self.quantile,
            "q": self.q,
            "std": self.std,
            "samples": self.samples,
            "failed": self.failed,
            "sigma_position": self.sigma_position,
            "sigma_normal": self.sigma_normal,
            "sigma_mu": self.sigma_mu,
            "seed": self.seed,
            "status": self.status.value,
        }


def perturbed_contacts(
    grasp: Grasp,
    samples: int,
    sigma_position: float,
    sigma_normal: float,
    sigma_mu: float,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points, unit normals ``(samples, N, d)`` and friction ``(samples, N)`` of perturbed
    copies of ``grasp`` (see the module docstring); all sigmas absolute."""
    n, d = grasp.num_contacts, grasp.dim
    z_pos = rng.standard_normal((samples, n, d))
    z_rot = rng.standard_normal((samples, n, d - 1))
    z_mu = rng.standard_normal((samples, n))
    points = grasp.points[None] + sigma_position * z_pos
    nominal = grasp.normals
    if d == 2:
        angle = sigma_normal * z_rot[..., 0]
        c, s = np.cos(angle), np.sin(angle)
        nx, ny = nominal[None, :, 0], nominal[None, :, 1]
        normals = np.stack([c * nx - s * ny, s * nx + c * ny], axis=-1)
    else:
        frames = np.array([c.frame() for c in grasp.contacts])  # (N, 3, 3): n, t1, t2
        v = sigma_normal * (
            z_rot[..., :1] * frames[None, :, :, 1] + z_rot[..., 1:] * frames[None, :, :, 2]
        )
        size = np.linalg.norm(v, axis=-1, keepdims=True)
        axis = v / np.where(size > 0, size, 1.0)
        normals = np.cos(size) * nominal[None] + np.sin(size) * axis
    normals = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    mu0 = np.array([c.mu for c in grasp.contacts])
    friction = np.array([cone_model(c.model).friction for c in grasp.contacts])
    mu = np.where(friction[None], np.maximum(mu0[None] + sigma_mu * z_mu, 0.0), mu0[None])
    return points, normals, mu


def robust_quality(
    grasp: Grasp,
    metric: str = "ferrari_canny",
    samples: int = DEFAULT_ROBUST_SAMPLES,
    sigma_position: float | None = None,
    sigma_normal: float = DEFAULT_SIGMA_NORMAL,
    sigma_mu: float = DEFAULT_SIGMA_MU,
    quantile: float = 0.05,
    seed: int = 0,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> RobustQuality:
    """Mean, spread and lower quantile of ``metric`` over ``samples`` perturbed copies.

    Parameters
    ----------
    grasp:
        Any grasp; torques about ``grasp.center`` with ``lambda = 1 / L``
        (``L = grasp.characteristic_length()``), cones with ``grasp.friction_edges`` edges.
    metric:
        ``"ferrari_canny"`` (L1 epsilon, normal edge normalisation), ``"min_singular"``
        (``sigma_min(D G)``) or ``"d_star"`` (the force-closure LP margin).
    samples:
        Number of perturbed copies (default :data:`DEFAULT_ROBUST_SAMPLES`, 100).
    sigma_position:
        Standard deviation of each point coordinate (length); default ``None``:
        :data:`DEFAULT_SIGMA_POSITION` ``* L`` (2 % of ``L``).
    sigma_normal:
        Standard deviation (rad) of the normal's rotation per axis (default 0.05).
    sigma_mu:
        Standard deviation of each ``mu`` (default 0.05); perturbed values are clipped at 0.
    quantile:
        Level ``q`` in ``(0, 1)`` of the lower quantile (default 0.05).
    seed:
        Seed of the generator (default 0): the same seed gives the same numbers.
    """
    if not isinstance(grasp, Grasp):
        raise InputError("grasp", type(grasp).__name__, "must be a Grasp")
    if metric not in ROBUST_METRICS:
        raise InputError("metric", metric, f"must be one of {', '.join(ROBUST_METRICS)}")
    count = positive_int(samples, "samples")
    length = grasp.characteristic_length()
    if sigma_position is None:
        sp = DEFAULT_SIGMA_POSITION * length
    else:
        sp = nonnegative_float(sigma_position, "sigma_position")
    sn = nonnegative_float(sigma_normal, "sigma_normal")
    sm = nonnegative_float(sigma_mu, "sigma_mu")
    q = finite_float(quantile, "quantile", low=0.0, high=1.0, strict=True)
    if q >= 1.0:
        raise InputError("quantile", quantile, "must be in (0, 1)")
    rng = np.random.default_rng(positive_int(seed, "seed", low=0))
    pts, nrm, mu = perturbed_contacts(grasp, count, sp, sn, sm, rng)
    pts = np.concatenate([grasp.points[None], pts])  # row 0: the unperturbed grasp
    nrm = np.concatenate([grasp.normals[None], nrm])
    mu = np.concatenate([np.array([[c.mu for c in grasp.contacts]]), mu])
    models = {c.model for c in grasp.contacts}
    kind = next(iter(models))
    batched = cone_model(kind).batch_code is not None
    if metric != "min_singular" and len(models) == 1 and batched:
        values, ok = _batch_scores(grasp, metric, kind, pts, nrm, mu, 1.0 / length, tolerances)
        method = RobustMethod.BATCH
    else:
        values, ok = _loop_scores(grasp, metric, pts, nrm, mu, 1.0 / length, tolerances)
        method = RobustMethod.LOOP
    nominal, values, ok = float(values[0]), values[1:], ok[1:]
    failed = int(count - ok.sum())
    values = np.where(ok, values, 0.0) + 0.0
    values.setflags(write=False)
    common = dict(
        metric=metric,
        q=q,
        samples=count,
        nominal=nominal,
        values=values,
        failed=failed,
        sigma_position=sp,
        sigma_normal=sn,
        sigma_mu=sm,
        seed=int(seed),
        method=method,
    )
    if failed == count:
        return RobustQuality(
            mean=0.0,
            quantile=0.0,
            std=0.0,
            status=RobustStatus.FAILED,
            message=f"no sample of {metric} could be scored",
            **common,  # type: ignore[arg-type]
        )
    good = values[ok]
    if np.ptp(good) == 0.0:  # all equal: no rounding in the sum (zero noise gives nominal)
        mean, std = float(good[0]), 0.0
    else:
        mean, std = float(good.mean()), float(good.std())
    low = float(np.quantile(good, q, method="inverted_cdf"))
    status = RobustStatus.PARTIAL if failed else RobustStatus.SOLVED
    message = (
        f"{metric} over {good.size} perturbed grasps: mean {mean:.4g}, {q:g}-quantile "
        f"{low:.4g}, nominal {nominal:.4g}"
        + (f"; {failed} samples failed and were left out" if failed else "")
    )
    return RobustQuality(
        mean=mean,
        quantile=low,
        std=std,
        status=status,
        message=message,
        **common,  # type: ignore[arg-type]
    )


def _batch_scores(
    grasp: Grasp,
    metric: str,
    kind: ContactModel,
    pts: np.ndarray,
    nrm: np.ndarray,
    mu: np.ndarray,
    lam: float,
    tol: Tolerances,
) -> tuple[np.ndarray, np.ndarray]:
    from contactmech.grasp.batch import BATCH_STATUSES, force_closure_batch
    from contactmech.grasp.quality_batch import ferrari_canny_batch

    spec = cone_model(kind)
    friction = mu if spec.friction else None
    torsion = None
    if spec.torsional:
        torsion = np.broadcast_to(np.array([c.torsion for c in grasp.contacts]), mu.shape)
    if metric == "ferrari_canny":
        r = ferrari_canny_batch(
            pts,
            nrm,
            friction,
            model=kind,
            edges=grasp.friction_edges,
            torsion=torsion,
            center=grasp.center,
            torque_scale=lam,
            tolerances=tol,
        )
        return np.array(r.epsilon), np.asarray(r.success)
    c = force_closure_batch(
        pts,
        nrm,
        friction,
        model=kind,
        edges=grasp.friction_edges,
        torsion=torsion,
        center=grasp.center,
        progress=False,
        tolerances=tol,
    )
    ok = np.array([BATCH_STATUSES[int(s)].success for s in c.status])
    return np.array(c.d_star), ok


def _loop_scores(
    grasp: Grasp,
    metric: str,
    pts: np.ndarray,
    nrm: np.ndarray,
    mu: np.ndarray,
    lam: float,
    tol: Tolerances,
) -> tuple[np.ndarray, np.ndarray]:
    from contactmech.grasp.closure import force_closure
    from contactmech.grasp.quality import ferrari_canny, min_singular_value

    values, ok = np.zeros(len(pts)), np.ones(len(pts), dtype=bool)
    for s in range(len(pts)):
        contacts = [
            Contact(
                pts[s, i],
                nrm[s, i],
                mu=float(mu[s, i]),
                model=c.model,
                torsion=c.torsion,
                tangent=c.tangent,
            )
            for i, c in enumerate(grasp.contacts)
        ]
        g = grasp.with_contacts(contacts)
        if metric == "min_singular":
            values[s] = min_singular_value(g, torque_scale=lam)
        elif metric == "ferrari_canny":
            r = ferrari_canny(g, edges=grasp.friction_edges, torque_scale=lam, tolerances=tol)
            values[s], ok[s] = r.epsilon, r.success
        else:
            f = force_closure(g, tolerances=tol)
            values[s], ok[s] = f.d_star, f.success
        if not math.isfinite(values[s]):
            values[s], ok[s] = 0.0, False
    return values, ok


#: With ``robust`` ranking, :func:`rank_robust` re-scores the best ``ROBUST_POOL * top``
#: grasps of the nominal ranking (sampling every candidate would cost ``samples`` times
#: the whole plan).
ROBUST_POOL = 4


def planned_grasp(plan: GraspPlan, planned: PlannedGrasp) -> Grasp:
    """The :class:`Grasp` that :func:`~contactmech.grasp.synthesis.plan_grasps` scored for
    ``planned``: hard contacts with the plan's ``mu`` (soft pads of torsion
    ``PAD_TORSION mu PAD_RADIUS`` for a parallel jaw on a solid), about the centroid."""
    obj = plan.object
    soft = obj.dim == 3 and plan.gripper == "parallel-jaw" and plan.mu > 0
    torsion = PAD_TORSION * plan.mu * PAD_RADIUS if soft else 0.0
    model = ContactModel.SOFT if soft else ContactModel.HARD
    contacts = tuple(
        Contact(p, n, mu=plan.mu, model=model, torsion=torsion)
        for p, n in zip(planned.points, planned.normals)
    )
    return Grasp(contacts, center=obj.centroid, name=f"{obj.name}#{planned.rank}")


@dataclass(frozen=True, kw_only=True)
class RobustPlan(SolverResult):
    """A plan re-ranked by the robust lower quantile: ``plan`` (ranks renumbered) and the
    :class:`RobustQuality` of each of its grasps, in order.

    The core of :mod:`contactmech.result`: the plan's status when it found no grasp, else
    the worst of the grasps' robust statuses (``FAILED``, then ``PARTIAL``, then ``SOLVED``);
    ``iterations`` the samples scored in all; ``method`` that of the scoring.
    """

    plan: GraspPlan
    robust: tuple[RobustQuality, ...]
    pool: int

    @property
    def status(self) -> Status:
        """See the class docstring."""
        if not self.plan.success or not self.robust:
            return self.plan.status
        order = (RobustStatus.FAILED, RobustStatus.PARTIAL, RobustStatus.SOLVED)
        return min((r.status for r in self.robust), key=order.index)

    @property
    def message(self) -> str:
        """The plan's counts and the robust scoring."""
        return f"{self.plan.message}; {len(self.robust)} re-ranked of {self.pool}"

    @property
    def iterations(self) -> int:
        """Samples scored over every grasp."""
        return sum(r.iterations for r in self.robust)

    @property
    def residual(self) -> float:
        """No re-check of its own (NaN)."""
        return NOT_APPLICABLE

    @property
    def tolerance(self) -> float:
        """The plan's force-closure threshold."""
        return self.plan.tolerance

    @property
    def method(self) -> Enum:
        """The scoring method of the grasps (the plan's when none was scored)."""
        return self.robust[0].method if self.robust else self.plan.method

    def to_dict(self) -> dict[str, Any]:
        """``plan.to_dict()`` with ``"robust": {"mean", "quantile", "q", "samples", ...}``
        in every grasp and the settings under ``"robust_settings"``."""
        out = self.plan.to_dict()
        for g, r in zip(out["grasps"], self.robust):
            g["robust"] = {
                "mean": r.mean,
                "quantile": r.quantile,
                "q": r.q,
                "samples": r.samples,
                "std": r.std,
                "nominal": r.nominal,
                "status": r.status.value,
            }
        first = self.robust[0] if self.robust else None
        out["robust_settings"] = {
            "metric": self.plan.metric,
            "pool": self.pool,
            "samples": None if first is None else first.samples,
            "sigma_position": None if first is None else first.sigma_position,
            "sigma_normal": None if first is None else first.sigma_normal,
            "sigma_mu": None if first is None else first.sigma_mu,
            "q": None if first is None else first.q,
        }
        return out


def rank_robust(plan: GraspPlan, top: int, **settings: Any) -> RobustPlan:
    """Re-rank ``plan`` (best first) by the robust lower quantile of ``plan.metric``.

    Every grasp of ``plan`` (plan it with ``top = ROBUST_POOL * top``) gets
    :func:`robust_quality` (``settings``: ``samples``, ``sigma_position``, ``sigma_normal``,
    ``sigma_mu``, ``quantile``, ``seed``); the ``top`` best by quantile, then mean, are
    kept, ties in the nominal order.
    """
    top = positive_int(top, "top")
    scored = [
        (robust_quality(planned_grasp(plan, g), metric=plan.metric, **settings), k, g)
        for k, g in enumerate(plan.grasps)
    ]
    scored.sort(key=lambda item: (-item[0].quantile, -item[0].mean, item[1]))
    kept = scored[:top]
    grasps = tuple(dataclasses.replace(g, rank=r + 1) for r, (_, _, g) in enumerate(kept))
    return RobustPlan(
        plan=dataclasses.replace(plan, grasps=grasps),
        robust=tuple(r for r, _, _ in kept),
        pool=len(scored),
    )
