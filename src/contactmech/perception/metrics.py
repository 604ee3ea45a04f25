"""Pose errors: ADD and ADD-S (Hinterstoisser et al. 2012), rotation and translation errors.

With model points ``x_i`` ``(M, 3)``, the estimate ``T̂ = [R̂, t̂]`` and the truth ``T = [R, t]``:

    ADD   = mean_i |T̂ x_i - T x_i|
    ADD-S = mean_i min_j |T̂ x_i - T x_j|      (for symmetric objects: a pose equivalent
                                               under a symmetry has ADD-S 0)
    rotation error    = angle(R̂^T R) in [0, pi]   (rad)
    translation error = |t̂ - t|

>>> T = np.eye(4); S = np.eye(4); S[:3, 3] = [0.003, 0.004, 0.0]
>>> pts = np.array([[0.0, 0, 0], [0.1, 0, 0]])
>>> add_error(pts, S, T), translation_error(S, T), rotation_error(S, T)
(0.005, 0.005, 0.0)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from contactmech.spatial import rotation_angle
from contactmech.validation import finite_array

__all__ = ["add_error", "adds_error", "rotation_error", "translation_error"]


def _pose(T: Any, name: str) -> np.ndarray:
    return finite_array(T, name, shape=(4, 4))


def _moved(points: np.ndarray, T: np.ndarray) -> np.ndarray:
    return np.asarray(points @ T[:3, :3].T + T[:3, 3])


def add_error(points: Any, estimate: Any, truth: Any) -> float:
    """ADD (m): the mean distance between the model ``points`` ``(M, 3)`` moved by the
    ``estimate`` and by the ``truth`` (both ``(4, 4)`` model-to-world)."""
    p = finite_array(points, "points", shape=(None, 3))
    a, b = _moved(p, _pose(estimate, "estimate")), _moved(p, _pose(truth, "truth"))
    return float(np.linalg.norm(a - b, axis=1).mean())


def adds_error(points: Any, estimate: Any, truth: Any) -> float:
    """ADD-S (m): the mean distance from each model point moved by the ``estimate`` to the
    nearest model point moved by the ``truth`` (a KD-tree query).

    >>> sq = np.array([[1.0, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]])
    >>> quarter = np.eye(4); quarter[:2, :2] = [[0, -1], [1, 0]]   # a symmetry of the square
    >>> adds_error(sq, quarter, np.eye(4)), round(add_error(sq, quarter, np.eye(4)), 6)
    (0.0, 2.0)
    """
    p = finite_array(points, "points", shape=(None, 3))
    a, b = _moved(p, _pose(estimate, "estimate")), _moved(p, _pose(truth, "truth"))
    return float(cKDTree(b).query(a)[0].mean())


def rotation_error(estimate: Any, truth: Any) -> float:
    """The angle (rad) of ``R̂^T R``: the smallest rotation between the two orientations."""
    return rotation_angle(_pose(estimate, "estimate")[:3, :3].T @ _pose(truth, "truth")[:3, :3])


def translation_error(estimate: Any, truth: Any) -> float:
    """``|t̂ - t|`` (m) of two poses ``(4, 4)``."""
    return float(np.linalg.norm(_pose(estimate, "estimate")[:3, 3] - _pose(truth, "truth")[:3, 3]))
