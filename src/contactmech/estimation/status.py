"""The status of every estimation result: :class:`EstimateStatus`.

One vocabulary for contact sensing, contact formation, filtering and identification, so a
caller can test ``result.success`` (from :class:`contactmech.result.SolverResult`) whatever
produced the result.

>>> EstimateStatus.SOLVED.success, EstimateStatus.INCONSISTENT.success
(True, False)
"""

from __future__ import annotations

import enum

__all__ = ["EstimateStatus"]


class EstimateStatus(enum.Enum):
    """How an estimate ended; only :attr:`SOLVED` counts as success.

    ``SOLVED``: the estimate was produced and its re-check passed. ``INCONSISTENT``: an
    estimate was produced but the data do not fit the model within the tolerance (the
    residual says by how much). ``DEGENERATE``: the data cannot decide (no force, too few
    samples, a rank-deficient design). ``NOT_CONVERGED``: an iterative or conic solver
    stopped without an answer.
    """

    SOLVED = "solved"
    INCONSISTENT = "inconsistent"
    DEGENERATE = "degenerate"
    NOT_CONVERGED = "not_converged"

    @property
    def success(self) -> bool:
        """Only :attr:`SOLVED` is a trustworthy answer."""
        return self is EstimateStatus.SOLVED
