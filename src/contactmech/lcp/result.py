"""The answer of an LCP solver: :class:`LCPResult` and its status :class:`LCPStatus`.

Kernels (pure functions on arrays, to be compiled later) report their outcome as a small
integer code; :data:`STATUS_OF_CODE` turns a code into the :class:`LCPStatus` seen by users.

>>> LCPStatus.SOLVED.value
'solved'
>>> STATUS_OF_CODE[CODE_RAY]
<LCPStatus.RAY_TERMINATION: 'ray_termination'>
>>> LCPStatus.SOLVED.success, LCPAlgorithm.LEMKE == "lemke"
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.result import SolverResult, Status, TextEnum

__all__ = [
    "CODE_DIVERGED",
    "CODE_ITERATION_LIMIT",
    "CODE_NO_SOLUTION",
    "CODE_RAY",
    "CODE_SOLVED",
    "CODE_UNSUITABLE",
    "STATUS_OF_CODE",
    "LCPAlgorithm",
    "LCPResult",
    "LCPStatus",
    "new_result",
]


class LCPStatus(Status):
    """How an LCP solve ended."""

    SOLVED = "solved"
    """``z`` passed the certificate check (see :mod:`contactmech.lcp.certificate`)."""
    RAY_TERMINATION = "ray_termination"
    """Lemke's method found no blocking variable (a secondary ray): no answer this way."""
    ITERATION_LIMIT = "iteration_limit"
    """The pivot or sweep limit was reached before convergence."""
    NO_SOLUTION_FOUND = "no_solution_found"
    """Every complementary basis was tried (enumeration): the LCP has no solution."""
    FAILED_CHECK = "failed_check"
    """The solver claimed a solution that failed its certificate check."""
    UNSUITABLE = "unsuitable"
    """The method does not apply to this matrix (e.g. PGS with a diagonal entry <= 0)."""
    DIVERGED = "diverged"
    """The iterates grew without bound (PGS on a matrix it does not suit)."""


class LCPAlgorithm(TextEnum):
    """The algorithm that produced an :class:`LCPResult` (``LCPResult.method``).

    :class:`~contactmech.lcp.LCPMethod` is what is asked of ``solve`` (``auto`` included);
    this is what answered. Equal to its old string name (``result.method == "lemke"``).
    """

    LEMKE = "lemke"
    PGS = "pgs"
    ENUMERATE = "enumerate"
    TRIVIAL = "trivial"
    """``q >= 0`` (or ``n = 0``) made ``z = 0`` the answer."""


# Integer codes returned by the kernels (compilable: plain module-level ints).
CODE_SOLVED = 0
CODE_RAY = 1
CODE_ITERATION_LIMIT = 2
CODE_NO_SOLUTION = 3
CODE_UNSUITABLE = 4
CODE_DIVERGED = 5

STATUS_OF_CODE: tuple[LCPStatus, ...] = (
    LCPStatus.SOLVED,
    LCPStatus.RAY_TERMINATION,
    LCPStatus.ITERATION_LIMIT,
    LCPStatus.NO_SOLUTION_FOUND,
    LCPStatus.UNSUITABLE,
    LCPStatus.DIVERGED,
)
"""Kernel code -> status (index = code)."""


@dataclass(frozen=True, kw_only=True)
class LCPResult(SolverResult):
    """The outcome of :func:`contactmech.lcp.solve` for ``LCP(M, q)`` of size ``n``.

    Attributes
    ----------
    z:
        ``(n,)`` the answer, or on failure the solver's last iterate (always finite).
    w:
        ``(n,)`` ``M z + q``, recomputed from ``z``.
    success:
        True only if ``status`` is :attr:`LCPStatus.SOLVED` (the certificate passed); a
        property derived from ``status``.
    status:
        How the solve ended.
    message:
        Human explanation (for ``auto``: every method tried and how it ended).
    iterations:
        Pivots (Lemke), sweeps (PGS) or bases tried (enumeration) of the returned attempt.
    residual:
        ``max(-min z, -min w, |z . w|)``.
    relative_residual:
        Each part of the residual divided by its own scale (``|z|`` for ``-min z``, the size
        of the terms of ``w`` for ``-min w``, their product for ``z . w``); see
        :mod:`contactmech.lcp.certificate`. This is what is checked against ``tolerance``.
    projection_error:
        Siconos' ``||z - max(0, z - w)|| / max(1, ||q||)``.
    tolerance:
        The relative tolerance the certificate was checked with.
    method:
        The :class:`LCPAlgorithm` that produced this answer: ``"lemke"``, ``"pgs"``,
        ``"enumerate"``, or ``"trivial"`` when ``q >= 0`` (or ``n = 0``) made ``z = 0`` the
        answer (equal to those strings).
    basis:
        ``(n,)`` bool, which ``z_i`` are basic in the final complementary basis: Lemke's
        final basis, or ``z > 0`` for the other methods. Pass it as ``solve(..., basis=)``
        of the next, similar LCP (the next time step) to try that basis first.
    """

    z: np.ndarray
    w: np.ndarray
    status: LCPStatus
    message: str
    iterations: int
    residual: float
    relative_residual: float
    projection_error: float
    tolerance: float
    method: LCPAlgorithm
    basis: np.ndarray

    def as_dict(self) -> dict[str, Any]:
        """A JSON-able summary (lists and plain numbers)."""
        return {
            "success": self.success,
            "status": self.status.value,
            "method": self.method.value,
            "message": self.message,
            "n": int(self.z.shape[0]),
            "z": self.z.tolist(),
            "w": self.w.tolist(),
            "residual": self.residual,
            "relative_residual": self.relative_residual,
            "projection_error": self.projection_error,
            "tolerance": self.tolerance,
            "iterations": self.iterations,
            "basis": self.basis.tolist(),
        }


_new = object.__new__


def new_result(
    z: np.ndarray,
    w: np.ndarray,
    status: LCPStatus,
    message: str,
    iterations: int,
    residual: float,
    relative_residual: float,
    projection_error: float,
    tolerance: float,
    method: LCPAlgorithm,
    basis: np.ndarray,
) -> LCPResult:
    """The :class:`LCPResult` of these fields, built without the dataclass ``__init__``.

    A frozen dataclass sets each field through ``object.__setattr__``; filling the instance
    dictionary at once gives the same (equal, still frozen) object about three times faster,
    which matters for the many small LCPs of a simulation. (``success`` is derived from
    ``status``.)
    """
    result = _new(LCPResult)
    result.__dict__.update(
        {
            "z": z,
            "w": w,
            "status": status,
            "message": message,
            "iterations": iterations,
            "residual": residual,
            "relative_residual": relative_residual,
            "projection_error": projection_error,
            "tolerance": tolerance,
            "method": method,
            "basis": basis,
        }
    )
    return result
