"""The shared core of every solver result: :class:`SolverResult`, :class:`ResultStatus`.

Every solver of contactmech returns a frozen, keyword-only dataclass (``kw_only=True``) that
carries, besides its answer, the same seven core attributes:

``success`` (bool)
    ``status.success``: the result holds what was asked for, re-checked (the rule below).
    Derived from ``status``, never stored, so the two cannot disagree.
``status`` (a :class:`Status`)
    How the solve ended, in the family's own enum (:class:`~contactmech.lcp.LCPStatus`,
    :class:`~contactmech.grasp.ClosureStatus`, :class:`~contactmech.pushing.SolveStatus`,
    ...), every one derived from :class:`Status`; each member says, through its ``success``
    property, whether it counts as success (the rule below).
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

**The success rule.** ``success`` is True when the result holds what was asked for and it
passed its re-check. A *test* asks for a verdict or a prediction (is this grasp in force
closure? how good is it? what does this push do?): every certified verdict is a success, a
"no" included -- :attr:`~contactmech.grasp.ClosureStatus.RANK_DEFICIENT` (the wrenches span
too few dimensions: certainly not closed), ``NO_INTERNAL_FORCE``, ``ORIGIN_OUTSIDE``, a push
that separates. A *construction* asks for an object (a solution of this LCP, a plan, a
trajectory, a run that tracks its reference): when there is none, ``success`` is False and the
status says why -- ``INFEASIBLE`` (whether IPOPT found the program locally infeasible or an
enumeration certified that no solution exists), ``NOT_FOUND``, a run that lost what it
tracked. So a certified "no" and a certified "infeasible" are treated alike: each is success
exactly when it answers the question that was asked. A failure to decide (a solver that
stopped, an answer whose re-check failed, a divergent run) is never success.

**Shared statuses.** :data:`SHARED_STATUSES` holds the members with one meaning everywhere
(``SOLVED``, ``COMPLETED``, ``RANK_DEFICIENT``, ``INACCURATE``, ``INFEASIBLE``,
``NOT_FOUND``, ``ITERATION_LIMIT``, ``DIVERGED``, ``DEGENERATE``, ``FAILED``): their value and their
``success`` flag are fixed here. A new result class (a pose estimate, a filter, an expert)
declares its status enum as a subclass of :class:`Status` (or of :class:`TextStatus` for
string-valued members), spells every shared meaning with the shared member
(``SOLVED = "solved"``, ``FAILED = "failed"``; a different value for a shared name is refused
when the class is created), adds members of its own only for meanings the shared ones do not
have, and lists in ``__answers__`` those of its own members that count as success (the others
do not). Its result is a ``@dataclass(frozen=True, kw_only=True)`` deriving from
:class:`SolverResult` with the core attributes above; ``tests/core/test_result_vocabulary.py``
finds every subclass of :class:`SolverResult` and of :class:`Status` and checks them.

>>> class PoseStatus(Status):
...     SOLVED = "solved"
...     AMBIGUOUS = "ambiguous"  # own member, not success (not in __answers__)
...     FAILED = "failed"
>>> [s.success for s in PoseStatus]
[True, False, False]

One rule for a quantity a solver does not have: ``iterations`` is ``0`` when no iterative
solver ran (closed forms, case analyses); ``residual`` and ``tolerance`` are ``NaN`` when the
solver has no re-check or no threshold of its own (never ``0``, which would claim an exact
check). Such values stay out of every JSON output (which is unchanged).

>>> ClosedForm.CLOSED_FORM == "closed_form", str(ClosedForm.CLOSED_FORM)
(True, 'closed_form')
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, runtime_checkable

import numpy as np

__all__ = [
    "NOT_APPLICABLE",
    "SHARED_STATUSES",
    "BatchSolverResult",
    "ClosedForm",
    "ResultStatus",
    "SharedStatus",
    "SolverResult",
    "Status",
    "TextEnum",
    "TextStatus",
]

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


@dataclass(frozen=True)
class SharedStatus:
    """A status with one meaning in every family: its ``value``, ``success`` and ``meaning``."""

    value: str
    success: bool
    meaning: str


SHARED_STATUSES: Mapping[str, SharedStatus] = MappingProxyType(
    {
        "SOLVED": SharedStatus("solved", True, "the answer was produced and passed its re-check"),
        "COMPLETED": SharedStatus(
            "completed", True, "a run reached the end of its duration, doing what it was asked"
        ),
        "RANK_DEFICIENT": SharedStatus(
            "rank_deficient",
            True,
            "a certified 'no': the wrenches span fewer dimensions than the wrench space",
        ),
        "INACCURATE": SharedStatus(
            "inaccurate", False, "an answer was produced but failed its re-check"
        ),
        "INFEASIBLE": SharedStatus(
            "infeasible", False, "the problem has no answer (or the solver found none exists)"
        ),
        "NOT_FOUND": SharedStatus(
            "not_found", False, "a search ended without finding what was asked for"
        ),
        "ITERATION_LIMIT": SharedStatus(
            "iteration_limit", False, "the iteration limit was reached before convergence"
        ),
        "DIVERGED": SharedStatus("diverged", False, "the iterates or the state grew without bound"),
        "DEGENERATE": SharedStatus(
            "degenerate", False, "the input admits no unique answer (a zero wrench, ...)"
        ),
        "FAILED": SharedStatus("failed", False, "the solver or the run stopped without an answer"),
    }
)
"""The shared members of every status enum, by name (the module docstring's rule)."""


class Status(Enum):
    """Base of every status enum: ``success`` by the module docstring's rule.

    A member named in :data:`SHARED_STATUSES` has its value and flag; any other member is
    success exactly when its name is in the family's ``__answers__``.
    """

    __answers__: ClassVar[frozenset[str]] = frozenset()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        members = cls.__dict__.get("_member_map_", {})
        for name, member in members.items():
            shared = SHARED_STATUSES.get(name)
            if shared is not None and member.value != shared.value:
                raise TypeError(
                    f"{cls.__name__}.{name} = {member.value!r}: the shared status {name} "
                    f"has the value {shared.value!r}"
                )
        extra = set(cls.__answers__) - (set(members) - set(SHARED_STATUSES))
        if members and extra:
            raise TypeError(f"{cls.__name__}.__answers__ names {sorted(extra)}: not own members")

    @property
    def success(self) -> bool:
        """True when a result with this status holds what was asked for, re-checked."""
        shared = SHARED_STATUSES.get(self.name)
        if shared is not None:
            return shared.success
        return self.name in type(self).__answers__

    @property
    def meaning(self) -> str | None:
        """The shared meaning of this member (:data:`SHARED_STATUSES`), None for an own one."""
        shared = SHARED_STATUSES.get(self.name)
        return None if shared is None else shared.meaning


class TextStatus(TextEnum, Status):
    """A :class:`Status` whose members are also ``str`` (equal to their values)."""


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


class BatchSolverResult(SolverResult):
    """The batch form of the core: one answer per problem of a batch of ``B``.

    ``status``, ``method``, ``iterations``, ``residual`` and ``success`` are ``(B,)`` arrays
    (``status`` and ``method`` integer codes into the family's tables, ``STATUSES`` and
    ``METHODS``, which a subclass names as class attributes); ``message`` is one line for the
    whole batch and ``tolerance`` the one threshold every problem was decided with.
    ``success`` is ``STATUSES[code].success`` per problem.
    """

    __slots__ = ()

    STATUSES: ClassVar[tuple[Status, ...]] = ()
    """``STATUSES[code]`` is the status of code ``code``."""

    if TYPE_CHECKING:  # the batch core: arrays where the single core has scalars

        @property
        def status(self) -> np.ndarray: ...  # type: ignore[override]

        @property
        def iterations(self) -> np.ndarray: ...  # type: ignore[override]

        @property
        def residual(self) -> np.ndarray: ...  # type: ignore[override]

        @property
        def method(self) -> np.ndarray: ...  # type: ignore[override]

    @property
    def success(self) -> np.ndarray:  # type: ignore[override]
        """``(B,)`` bool: the status flag of each problem's status code."""
        ok = np.array([s.success for s in self.STATUSES], dtype=bool)
        return ok[np.asarray(self.status).astype(np.intp)]

    @property
    def message(self) -> str:
        """How many problems ended with each status, e.g. ``"3 closed, 1 rank_deficient"``."""
        tally = np.bincount(np.asarray(self.status).astype(np.intp), minlength=len(self.STATUSES))
        parts = [f"{int(n)} {s.value}" for s, n in zip(self.STATUSES, tally) if n]
        return ", ".join(parts) if parts else "empty batch"
