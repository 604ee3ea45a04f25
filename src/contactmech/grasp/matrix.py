"""Grasp matrices ``G`` and ``G_n`` (notes §2.2.1).

``G = [J_1 ... J_N]`` stacks the contact Jacobians about the grasp's reference point, so
``w = G f`` maps all contact-frame force components (contact by contact, each in the order
of :mod:`contactmech.contact`) to the object wrench. ``G_n`` keeps only the normal columns:
``w = G_n f_n``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactmech.cone_models import cone_model
from contactmech.contact import jacobian_from_frame
from contactmech.grasp.model import Grasp
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "AnalysisMatrices",
    "analysis_matrices",
    "grasp_matrix",
    "matrix_rank",
    "normal_grasp_matrix",
    "scale_torque_rows",
]


def grasp_matrix(grasp: Grasp) -> np.ndarray:
    """The grasp matrix ``G``: ``(3, K)`` planar or ``(6, K)`` spatial, ``K = sum k_i``.

    Reference: Prattichizzo & Trinkle (2016), §28.2; notes eq. ``w = G f``.

    >>> from contactmech import Contact
    >>> g = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> grasp_matrix(g)
    array([[ 1.,  0., -1.,  0.],
           [ 0.,  1.,  0., -1.],
           [ 0., -1.,  0., -1.]])
    """
    return np.hstack([c.jacobian(grasp.center) for c in grasp.contacts])


def normal_grasp_matrix(grasp: Grasp) -> np.ndarray:
    """``G_n``: the normal column of each contact's Jacobian, shape ``(3, N)`` or ``(6, N)``.

    >>> from contactmech import Contact
    >>> g = Grasp([Contact([0, 1], [0, -1]), Contact([1, 0], [-1, 0])])
    >>> normal_grasp_matrix(g)
    array([[ 0., -1.],
           [-1.,  0.],
           [ 0.,  0.]])
    """
    return np.column_stack([c.jacobian(grasp.center)[:, 0] for c in grasp.contacts])


@dataclass(frozen=True)
class AnalysisMatrices:
    """Grasp matrices normalised for rank tests and programs (see :func:`analysis_matrices`).

    Attributes
    ----------
    G, Gn:
        ``(w, K)`` and ``(w, N)``, about the contacts' centroid, torque rows divided by
        ``length``, soft torsion columns multiplied by the contact's ``torsion``.
    column_scale:
        ``(K,)``: a normalised component times this is the physical one (N or N m).
    transmitted:
        ``(K,)`` mask of the components the contacts can transmit (no tangential columns
        when ``mu`` is negligible, no torsion column when ``torsion`` is).
    mu, torsion:
        ``(N,)`` effective coefficients (negligible ones set to 0, huge ``mu`` capped;
        ``torsion`` is 1 for a soft contact with torsion, as the normalised torsion variable
        is ``tau / torsion``, ``torsion`` the effective, capped one of ``column_scale``).
    length:
        The characteristic length used.
    """

    G: np.ndarray
    Gn: np.ndarray
    column_scale: np.ndarray
    transmitted: np.ndarray
    mu: np.ndarray
    torsion: np.ndarray
    length: float


def analysis_matrices(grasp: Grasp, tol: Tolerances = DEFAULT_TOLERANCES) -> AnalysisMatrices:
    """Normalised matrices on which closure verdicts are decided.

    Closure does not depend on the reference point (moving it multiplies ``G`` on the left
    by an invertible matrix), nor on units. So positions are normalised first: with ``c``
    the centroid of the contacts and ``L`` the largest distance from it (the characteristic
    length; when the contacts coincide to rounding, ``L <= zero_length * max|p|``, the lever
    arms are 0 and ``L = 1``), the
    Jacobians are taken at ``(p - c) / L`` about the origin, which is ``G`` about ``c`` with
    its torque rows divided by ``L``. A soft contact's torsional moment is measured in units
    of ``torsion`` (its column ``(0, n) / L`` times ``torsion``). This keeps rank tests and
    programs well conditioned for any size (tested from 1e-12 m to 1e9 m) and any reference
    point. Coefficients at or below ``tol.friction`` (``torsion`` relative to ``L``) count
    as 0, those above ``tol.friction_cap`` as that (:meth:`~contactmech.tolerances.
    Tolerances.effective_mu`): the cone and the torsional capacity are then within 1e-4 of
    the half-space, and the matrices stay well conditioned at any accepted ``mu`` or size.
    """
    points = grasp.points
    centroid = points.mean(axis=0)
    offsets = points - centroid
    spread = _largest_norm(offsets)
    size = float(np.abs(points).max())
    if spread > 0.0 and spread > tol.zero_length * size:
        length = spread
        offsets = offsets / length
    else:  # the contacts coincide to rounding: no lever arms
        length = 1.0
        offsets = np.zeros_like(offsets)
    jacobians = []
    torque_only: list[bool] = []  # the torsion columns (0, n)
    scale: list[float] = []
    mask: list[bool] = []
    mus, torsions = [], []
    for c, r in zip(grasp.contacts, offsets):
        spec = cone_model(c.model)
        jacobians.append(jacobian_from_frame(r, c.frame(), c.model))
        mu = float(tol.effective_mu(c.mu)) if spec.friction else 0.0
        torsion = float(tol.effective_torsion(c.torsion, length)) if spec.torsional else 0.0
        has_torsion = torsion > 0.0
        mus.append(mu)
        torsions.append(1.0 if has_torsion else 0.0)
        tangential = spec.tangential(c.dim)
        scale += [1.0] * (1 + tangential)
        mask += [True] + [mu > 0] * tangential
        torque_only += [False] * (1 + tangential)
        if spec.torsional:
            scale.append(torsion if has_torsion else c.torsion)
            mask.append(has_torsion)
            torque_only.append(True)
    column_scale = np.array(scale)
    G = np.hstack(jacobians)
    # torsion columns (0, n): torque rows divided by L, variable tau / torsion
    G = G * np.where(torque_only, column_scale / length, 1.0)[None, :]
    normal_columns = np.cumsum([0] + [c.num_components for c in grasp.contacts])[:-1]
    return AnalysisMatrices(
        G=G,
        Gn=G[:, normal_columns],
        column_scale=column_scale,
        transmitted=np.array(mask, dtype=bool),
        mu=np.array(mus),
        torsion=np.array(torsions),
        length=length,
    )


def _largest_norm(rows: np.ndarray) -> float:
    """``max_i |rows_i|`` without under- or overflow (rows scaled by their largest entry)."""
    top = float(np.abs(rows).max())
    if top == 0.0:
        return 0.0
    return top * float(np.linalg.norm(rows / top, axis=1).max())


def scale_torque_rows(matrix: np.ndarray, length: float) -> np.ndarray:
    """Divide the torque rows of a wrench matrix by a length (rows 2 or 3..5)."""
    scaled = np.array(matrix, dtype=float, copy=True)
    first = 2 if scaled.shape[0] == 3 else 3
    scaled[first:] /= length
    return scaled


def matrix_rank(matrix: np.ndarray, rtol: float) -> int:
    """Numerical rank: singular values above ``rtol * s_max`` (0 for an all-zero matrix)."""
    if matrix.size == 0:
        return 0
    s = np.linalg.svd(matrix, compute_uv=False)
    if s.size == 0 or s[0] == 0.0:
        return 0
    return int(np.sum(s > rtol * s[0]))
