"""The status vocabulary of perception results (:class:`PerceptionStatus`) and their methods.

>>> PerceptionStatus.CONVERGED.success, PerceptionStatus.TOO_FEW_POINTS.success
(True, False)
"""

from __future__ import annotations

import enum

from contactmech.result import TextEnum

__all__ = ["PerceptionMethod", "PerceptionStatus"]


class PerceptionStatus(enum.Enum):
    """How a plane fit or a pose estimate ended; ``success`` for ``CONVERGED`` only."""

    CONVERGED = "converged"  # the answer passed its re-check
    MAX_ITERATIONS = "max_iterations"  # the iteration budget ran out before convergence
    POOR_FIT = "poor_fit"  # converged, but the fit fails its re-check (rmse or fitness)
    TOO_FEW_POINTS = "too_few_points"  # not enough points (or inliers) for the model
    DEGENERATE = "degenerate"  # the points do not determine the model (collinear, ...)

    @property
    def success(self) -> bool:
        """True when the answer passed its re-check."""
        return self is PerceptionStatus.CONVERGED


class PerceptionMethod(TextEnum):
    """What produced a perception result."""

    RANSAC = "ransac"
    POINT_TO_PLANE = "point_to_plane"
    POINT_TO_POINT = "point_to_point"
    GLOBAL = "global"
    AUTO = "auto"
