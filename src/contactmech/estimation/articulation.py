"""The joint behind a pose trajectory: rigid, prismatic, revolute or free.

Given poses ``(p_t, R_t)`` of a part (a door's handle, a drawer's front), each joint model
predicts them with a few parameters (Sturm, Stachniss & Burgard, *A probabilistic framework
for learning kinematic models of articulated objects*, JAIR 2011):

* rigid: ``p_t = p̄``, ``R_t = R̄``;
* prismatic: ``R_t = R̄`` and ``p_t = p̄ + s_t a`` (``a`` the first principal direction of the
  positions);
* revolute: ``R_t R_0ᵀ = Rot(a, θ_t)`` and the positions on a circle about the axis through
  ``c``: ``a`` the principal direction of the rotation vectors ``log(R_t R_0ᵀ)``, the circle
  by Kåsa's algebraic fit in the plane normal to ``a``;
* free: none of them fits.

The simplest model whose RMS position misfit is within ``3 position_noise`` and whose RMS
angle misfit is within ``3 angle_noise`` wins (rigid, then prismatic, then revolute).
``residual``: that model's RMS position misfit (m); ``tolerance``: ``3 position_noise``.
``point``: the point of the revolute axis nearest the positions' centroid; ``axis`` and
``point`` are NaN where the kind has none; ``motion``: the range of the joint coordinate
(m or rad).

>>> import numpy as np
>>> t = np.linspace(0.0, 1.0, 20)
>>> drawer = np.column_stack([0.3 * t, 0 * t, 0 * t + 0.5, 1 + 0 * t, 0 * t, 0 * t, 0 * t])
>>> fit = infer_articulation(drawer)
>>> fit.kind.value, fit.axis.round(6) + 0.0, round(fit.motion, 6)
('prismatic', array([1., 0., 0.]), 0.3)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from contactmech.errors import InputError
from contactmech.estimation.status import EstimateStatus
from contactmech.result import SolverResult, TextEnum
from contactmech.validation import finite_array, positive_float

__all__ = ["ArticulationMethod", "ArticulationResult", "JointKind", "infer_articulation"]


class JointKind(enum.Enum):
    """The joint a pose trajectory moves on."""

    RIGID = "rigid"
    PRISMATIC = "prismatic"
    REVOLUTE = "revolute"
    FREE = "free"


class ArticulationMethod(TextEnum):
    """Simplest joint model that explains the poses within the noise."""

    MODEL_SELECTION = "model_selection"


@dataclass(frozen=True, kw_only=True)
class ArticulationResult(SolverResult):
    """``kind``, unit ``axis`` ``(3,)``, ``point`` ``(3,)`` on a revolute axis, ``motion``,
    ``angle_residual`` (rad) and the misfits ``fits`` (m) of every model tried."""

    kind: JointKind
    axis: np.ndarray
    point: np.ndarray
    motion: float
    angle_residual: float
    fits: dict[str, float]
    status: EstimateStatus
    message: str
    iterations: int
    residual: float
    tolerance: float
    method: ArticulationMethod


def _principal(x: np.ndarray) -> np.ndarray:
    """Unit first principal direction of the rows of ``x`` (about the origin), ``(3,)``."""
    return np.asarray(np.linalg.svd(x, full_matrices=False)[2][0])


def _rms(rows: np.ndarray) -> float:
    """Root mean square of the row norms of ``rows`` ``(T, 3)``."""
    return float(np.sqrt(np.mean(np.sum(rows**2, axis=1))))


def _revolute(p: np.ndarray, rot: Rotation) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Revolute fit: unit axis, a point ``c`` on it, RMS position misfit (m) of the circle
    about it and RMS off-axis rotation (rad) of ``log(R_t R_0ᵀ)``.

    The axis comes from the rotations; the circle from the positions alone (Kåsa's algebraic
    fit in the plane normal to the axis: ``|x|² + d·x + e = 0``, linear in ``d, e``), so the
    orientation noise, magnified by the lever arm, stays out of the position misfit."""
    rotvec = (rot * rot[0].inv()).as_rotvec()
    axis = _principal(rotvec)
    angles = rotvec @ axis
    if angles[-1] < angles[0]:
        axis = -axis
    off_axis = _rms(rotvec - np.outer(rotvec @ axis, axis))
    mean = p.mean(axis=0)
    basis = np.linalg.svd(np.eye(3) - np.outer(axis, axis))[0][:, :2]  # the plane ⟂ axis
    flat = (p - mean) @ basis
    design = np.column_stack([flat, np.ones(len(p))])
    d = np.linalg.lstsq(design, -np.sum(flat**2, axis=1), rcond=None)[0]
    center = -0.5 * d[:2]
    radius = float(np.sqrt(max(center @ center - d[2], 0.0)))
    radial = np.linalg.norm(flat - center, axis=1) - radius
    height = (p - mean) @ axis
    misfit = float(np.sqrt(np.mean(radial**2 + (height - height.mean()) ** 2)))
    return axis, mean + basis @ center, misfit, off_axis


def infer_articulation(
    poses: Any, *, position_noise: float = 0.005, angle_noise: float = 0.02
) -> ArticulationResult:
    """The joint model of a pose trajectory (module docstring).

    ``poses`` ``(T, 7)``: positions (m) and unit quaternions ``(w, x, y, z)``, ``T >= 3``;
    ``position_noise`` (m) and ``angle_noise`` (rad): the measurement noise's standard
    deviations, which set the acceptance thresholds.
    """
    x = finite_array(poses, "poses", shape=(None, 7))
    tol_p = 3.0 * positive_float(position_noise, "position_noise")
    tol_a = 3.0 * positive_float(angle_noise, "angle_noise")
    nan3 = np.full(3, np.nan)
    if x.shape[0] < 3:
        return ArticulationResult(
            kind=JointKind.FREE, axis=nan3, point=nan3, motion=float("nan"),
            angle_residual=float("nan"), fits={}, status=EstimateStatus.DEGENERATE,
            message=f"{x.shape[0]} poses: need at least 3", iterations=0,
            residual=float("nan"), tolerance=tol_p, method=ArticulationMethod.MODEL_SELECTION,
        )  # fmt: skip
    p, quat = x[:, :3], x[:, 3:]
    norms = np.linalg.norm(quat, axis=1)
    if np.any(norms <= 0):
        raise InputError("poses", int(np.argmin(norms)), "row has a zero quaternion")
    rot = Rotation.from_quat((quat / norms[:, None])[:, [1, 2, 3, 0]])
    still = float(np.sqrt(np.mean((rot * rot.mean().inv()).magnitude() ** 2)))
    centred = p - p.mean(axis=0)
    line = _principal(centred)
    along = centred @ line
    axis, c, revolute_misfit, off_axis = _revolute(p, rot)
    fits = {
        "rigid": _rms(centred),
        "prismatic": _rms(centred - np.outer(along, line)),
        "revolute": revolute_misfit,
    }
    point, motion, angle_residual = nan3, 0.0, still
    if fits["rigid"] <= tol_p and still <= tol_a:
        kind, axis = JointKind.RIGID, nan3
    elif fits["prismatic"] <= tol_p and still <= tol_a:
        kind, axis = JointKind.PRISMATIC, line if along[-1] >= along[0] else -line
        motion = float(np.ptp(along))
    elif fits["revolute"] <= tol_p and off_axis <= tol_a:
        kind, angle_residual = JointKind.REVOLUTE, off_axis
        point = c
        motion = float(np.ptp((rot * rot[0].inv()).as_rotvec() @ axis))
    else:
        kind, axis, motion, angle_residual = JointKind.FREE, nan3, float("nan"), off_axis
    residual = fits.get(kind.value, min(fits.values()))
    return ArticulationResult(
        kind=kind, axis=axis, point=point, motion=motion, angle_residual=angle_residual,
        fits=fits, status=EstimateStatus.SOLVED, iterations=0, residual=residual,
        message=f"{kind.value}: position misfit {residual:.2g} m (accepted up to {tol_p:.2g})",
        tolerance=tol_p, method=ArticulationMethod.MODEL_SELECTION,
    )  # fmt: skip
