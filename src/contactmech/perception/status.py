"""The status vocabulary of perception results (:class:`PerceptionStatus`) and their methods.

The members spell the shared meanings of :mod:`contactmech.result` with the shared names
(``SOLVED``, ``INACCURATE``, ``ITERATION_LIMIT``, ``DEGENERATE``); ``TOO_FEW_POINTS`` is the
family's own (a cloud too small for the model: nothing was estimated).

>>> PerceptionStatus.SOLVED.success, PerceptionStatus.TOO_FEW_POINTS.success
(True, False)
"""

from __future__ import annotations

from contactmech.result import Status, TextEnum

__all__ = ["PerceptionMethod", "PerceptionStatus"]


class PerceptionStatus(Status):
    """How a plane fit or a pose estimate ended; ``success`` for ``SOLVED`` only (the shared
    rule of :class:`contactmech.result.Status`: the own ``TOO_FEW_POINTS`` is not success)."""

    SOLVED = "solved"  # the answer passed its re-check (inlier distance, fitness)
    INACCURATE = "inaccurate"  # an answer, but it fails its re-check (rmse, fitness, ...)
    ITERATION_LIMIT = "iteration_limit"  # the iteration budget ran out before convergence
    DEGENERATE = "degenerate"  # the points do not determine the model (collinear, ...)
    TOO_FEW_POINTS = "too_few_points"  # not enough points (or inliers) for the model


class PerceptionMethod(TextEnum):
    """What produced a perception result."""

    RANSAC = "ransac"
    POINT_TO_PLANE = "point_to_plane"
    POINT_TO_POINT = "point_to_point"
    GLOBAL = "global"
    AUTO = "auto"
