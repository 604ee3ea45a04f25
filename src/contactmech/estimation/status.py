"""The status of every estimation result: :class:`EstimateStatus`.

One vocabulary for contact sensing, contact formation, filtering and identification, so a
caller can test ``result.success`` (from :class:`contactmech.result.SolverResult`) whatever
produced the result.

>>> EstimateStatus.SOLVED.success, EstimateStatus.INCONSISTENT.success
(True, False)
"""

from __future__ import annotations

from contactmech.result import Status

__all__ = ["EstimateStatus"]


class EstimateStatus(Status):
    """How an estimate ended; only :attr:`SOLVED` counts as success.

    ``SOLVED``: the estimate was produced and its re-check passed. ``INCONSISTENT``: an
    estimate was produced but the data do not fit the model within the tolerance (the
    residual says by how much). ``DEGENERATE``: the data cannot decide (no force, too few
    samples, a rank-deficient design). ``NOT_CONVERGED``: an iterative or conic solver
    stopped without an answer. ``SOLVED`` and ``DEGENERATE`` are the shared members
    (:data:`contactmech.result.SHARED_STATUSES`); the own members are not success.
    """

    SOLVED = "solved"
    INCONSISTENT = "inconsistent"
    DEGENERATE = "degenerate"
    NOT_CONVERGED = "not_converged"
