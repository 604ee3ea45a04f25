"""The shared core of every solver result: :class:`SolverResult`, :class:`ResultStatus`.

Every solver of contactmech returns a frozen, keyword-only dataclass (``kw_only=True``) that
carries, besides its answer, the same seven core attributes:

``success`` (bool)
    The answer was produced and re-checked: ``status.success``. It says the solver can be
    trusted, not that the answer is "yes" (a grasp that is not in force closure, or a push
    that separates, is a successful answer). Derived from ``status``, never stored, so the
    two cannot disagree.
``status`` (an :class:`~enum.Enum`)
    How the solve ended, in the family's own vocabulary (:class:`~contactmech.lcp.LCPStatus`,
    :class:`~contactmech.grasp.ClosureStatus`, :class:`~contactmech.pushing.SolveStatus`,
    ...); each member says, through its ``success`` property, whether it counts as success
    (the :class:`ResultStatus` protocol).
``message`` (str)
    What happened, in words.
``iterations`` (int)
    Pivots, sweeps, simplex or root-finder steps of the solve.
``residual`` (float)
    The re-check of the answer after solving (the family documents its definition).
``tolerance`` (float)
    The threshold the answer was checked or decided with.
``method`` (an :class:`~enum.Enum`)
    What produced the answer; a :class:`TextEnum` where the method was a string before, so
    comparisons with those strings and JSON output are unchanged.

One rule for a quantity a solver does not have: ``iterations`` is ``0`` when no iterative
solver ran (closed forms, case analyses); ``residual`` and ``tolerance`` are ``NaN`` when the
solver has no re-check or no threshold of its own (never ``0``, which would claim an exact
check). Such values stay out of every JSON output (which is unchanged).

>>> ClosedForm.CLOSED_FORM == "closed_form", str(ClosedForm.CLOSED_FORM)
(True, 'closed_form')
"""

from __future__ import annotations

from enum import Enum
from typing import TYPE_CHECKING, Protocol, runtime_checkable

__all__ = ["NOT_APPLICABLE", "ClosedForm", "ResultStatus", "SolverResult", "TextEnum"]

NOT_APPLICABLE = float("nan")
"""``residual`` / ``tolerance`` of a solver that has no re-check or no threshold (NaN)."""


@runtime_checkable
class ResultStatus(Protocol):
    """A status enum member that says whether it counts as success."""

    @property
    def name(self) -> str:
        """The member's name."""

    @property
    def success(self) -> bool:
        """True when a result with this status is a trustworthy answer."""


class TextEnum(str, Enum):
    """A ``str``-valued enum: equal to its value, and ``str()``/``format()`` give the value.

    For a name that was a plain string before (``ClosureResult.method == "lp"``), so every
    comparison, f-string and JSON dump of it is unchanged.
    """

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)


class ClosedForm(TextEnum):
    """The ``method`` of a result computed in closed form (no iterative solver)."""

    CLOSED_FORM = "closed_form"


class SolverResult:
    """Mixin of the core every solver result has (see the module docstring).

    A result class is a ``@dataclass(frozen=True, kw_only=True)`` deriving from this; it
    provides ``status``, ``message``, ``iterations``, ``residual``, ``tolerance`` and
    ``method`` as fields or properties, and gets ``success`` from ``status``.
    """

    __slots__ = ()

    if TYPE_CHECKING:  # read-only declarations: a subclass gives fields or properties

        @property
        def status(self) -> ResultStatus: ...

        @property
        def message(self) -> str: ...

        @property
        def iterations(self) -> int: ...

        @property
        def residual(self) -> float: ...

        @property
        def tolerance(self) -> float: ...

        @property
        def method(self) -> Enum: ...

    @property
    def success(self) -> bool:
        """``status.success``: the answer was produced and re-checked."""
        return bool(self.status.success)
