"""The ``auto`` policy of the LCP solvers, written once as data.

``solve(M, q, method="auto")`` (:mod:`.solve`) and the compiled island solve of the
simulator (:func:`~contactmech.dynamics.island_kernels.solve_kernel`) both walk the rows of
:data:`AUTO_POLICY` in order: ``z = 0`` when ``q >= 0``; else each row whose condition holds
is tried, and the first certified answer is returned (an attempt marked ``conclusive``
also ends the walk when it proves that no solution exists). When every attempt fails, the
first attempt's answer is reported. A change to the attempt order, a fallback or a
covering vector is one edit of this table; a new method (a large-island solver, say) joins
``auto`` by one row here, plus its kernel in the two dispatchers that run the rows.

==========  ===============  ================  ============================================
algorithm   covering vector  condition         why
==========  ===============  ================  ============================================
lemke       given, else e    always            warm-started from the given basis
lemke       ramp ``i / n``   always            another path through degenerate bases
lemke       pseudo-random    ``n <= 4096``     ``default_rng(AUTO_SEED).uniform(0.1, 1, n)``
pgs         --               ``M`` sym. PSD    converges there (Cottle-Pang-Stone Thm 5.2.4)
enumerate   --               ``n <= 10``       exhaustive; a "no solution" is conclusive
==========  ===============  ================  ============================================

The simulator's islands come first, before any matrix is formed (:data:`ISLAND_POLICY`,
walked by :func:`~contactmech.dynamics.step_kernels.run_kernel`):

===========  =======================================  ========================================
algorithm    condition                                why
===========  =======================================  ========================================
nsgs         ``K >= NSGS_MIN_CONTACTS`` contacts      a sweep costs ``O(K)``, no ``4K x 4K``
                                                      matrix (:mod:`~contactmech.dynamics.nsgs`)
the table    NSGS missed, ``K <= DENSE_MAX_CONTACTS`` finished by the rows above, certified
the table    ``K < NSGS_MIN_CONTACTS``                Lemke is exact and fast there
===========  =======================================  ========================================

:data:`AUTO_PLAN` is the same table as an integer array ``(A, 5)`` (``PLAN_*`` columns) for
compiled code, and :func:`covering_vector` fills a covering vector by its rule for both.

>>> [(a.algorithm.value, a.covering.name, a.condition.name) for a in AUTO_POLICY][:2]
[('lemke', 'GIVEN_OR_ONES', 'ALWAYS'), ('lemke', 'RAMP', 'ALWAYS')]
>>> d = np.empty(4); covering_vector(COVER_RAMP, d); d.tolist()
[0.25, 0.5, 0.75, 1.0]
>>> AUTO_PLAN.shape
(5, 5)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numba import njit

from contactmech.lcp.result import LCPAlgorithm

__all__ = [
    "AUTO_ENUMERATION_MAX_N",
    "AUTO_PLAN",
    "AUTO_POLICY",
    "AUTO_SEED",
    "DENSE_MAX_CONTACTS",
    "ISLAND_POLICY",
    "NSGS_MIN_CONTACTS",
    "RANDOM_COVER_MAX_N",
    "Attempt",
    "Condition",
    "Covering",
    "applies",
    "covering_vector",
]

AUTO_ENUMERATION_MAX_N = 10
"""``auto`` falls back to enumeration only up to this size (``2^10`` bases, ~30 ms)."""

NSGS_MIN_CONTACTS = 48
"""Islands of at least this many contacts are solved by NSGS first. Measured on hex piles
of circles at rest (CPU time per step after the first, compiled step): NSGS is faster than
the dense Lemke step from the smallest pile on (24 contacts: 99,700 against 25,100 steps/s;
78: 29,500 against 2,130; 281: 2,870 against 69), so speed alone would put the line lower;
it sits above the islands of the fidelity figures (stacks of up to 20 boxes, at most 40
contacts), which keep Lemke's exact answers (no creep, drift or sink above rounding)."""

DENSE_MAX_CONTACTS = 320
"""An island NSGS could not bring to the tolerance is solved again by the dense table when
it has at most this many contacts (an LCP of ``4 x 320`` unknowns, ~13 MB); larger islands
keep NSGS's last iterate and the step reports the miss."""

AUTO_SEED = 20240611
"""Seed of the pseudo-random covering vector (fixed: ``auto`` is deterministic)."""

RANDOM_COVER_MAX_N = 4096
"""The pseudo-random covering vector is tabulated for LCPs of up to this size."""

_RANDOM_COVER = np.random.default_rng(AUTO_SEED).uniform(0.1, 1.0, RANDOM_COVER_MAX_N)
_RANDOM_COVER.setflags(write=False)


class Covering(enum.IntEnum):
    """How an attempt's covering vector ``d > 0`` of Lemke's method is chosen."""

    GIVEN_OR_ONES = 0
    """The ``covering`` option of ``solve``, else ``e = (1, ..., 1)``."""
    RAMP = 1
    """``d_i = (i + 1) / n``."""
    RANDOM = 2
    """The first ``n`` draws of ``default_rng(AUTO_SEED).uniform(0.1, 1)``."""
    NONE = 3
    """Not Lemke's method."""


class Condition(enum.IntEnum):
    """When an attempt of ``auto`` is made."""

    ALWAYS = 0
    SYMMETRIC_PSD = 1
    """``M`` is symmetric positive semi-definite (to the tolerance, relative to ``|M|``)."""
    SMALL = 2
    """``n <= AUTO_ENUMERATION_MAX_N``."""
    TABULATED = 3
    """``n <= RANDOM_COVER_MAX_N``."""


@dataclass(frozen=True)
class Attempt:
    """One row of the ``auto`` policy: which algorithm, with which covering vector, when.

    ``warm``: the attempt starts from the given basis (the caller's warm start);
    ``conclusive``: its "no solution" answer ends ``auto`` (enumeration's proof).
    """

    algorithm: LCPAlgorithm
    covering: Covering
    condition: Condition
    warm: bool = False
    conclusive: bool = False

    @property
    def label(self) -> str:
        """The name the result's message gives this attempt."""
        if self.algorithm is not LCPAlgorithm.LEMKE:
            return self.algorithm.value
        return f"Lemke's method ({self.covering.name.lower()} covering vector)"


AUTO_POLICY: tuple[Attempt, ...] = (
    Attempt(LCPAlgorithm.LEMKE, Covering.GIVEN_OR_ONES, Condition.ALWAYS, warm=True),
    Attempt(LCPAlgorithm.LEMKE, Covering.RAMP, Condition.ALWAYS),
    Attempt(LCPAlgorithm.LEMKE, Covering.RANDOM, Condition.TABULATED),
    Attempt(LCPAlgorithm.PGS, Covering.NONE, Condition.SYMMETRIC_PSD),
    Attempt(LCPAlgorithm.ENUMERATE, Covering.NONE, Condition.SMALL, conclusive=True),
)
"""The attempts of ``auto`` after ``q >= 0``, in order (module docstring)."""

#: Integer codes of the algorithms in :data:`AUTO_PLAN` (compiled code reads ints).
ALGORITHM_CODES: tuple[LCPAlgorithm, ...] = (
    LCPAlgorithm.LEMKE,
    LCPAlgorithm.PGS,
    LCPAlgorithm.ENUMERATE,
)
ALGO_LEMKE, ALGO_PGS, ALGO_ENUMERATE = range(3)
#: Columns of :data:`AUTO_PLAN`.
PLAN_ALGORITHM, PLAN_COVERING, PLAN_CONDITION, PLAN_WARM, PLAN_CONCLUSIVE = range(5)
#: The enum members as plain ints (compile-time constants in numba code).
COVER_GIVEN_OR_ONES = int(Covering.GIVEN_OR_ONES)
COVER_RAMP = int(Covering.RAMP)
COVER_RANDOM = int(Covering.RANDOM)
COND_SYMMETRIC_PSD = int(Condition.SYMMETRIC_PSD)
COND_SMALL = int(Condition.SMALL)
COND_TABULATED = int(Condition.TABULATED)

AUTO_PLAN = np.array(
    [
        (
            ALGORITHM_CODES.index(a.algorithm),
            int(a.covering),
            int(a.condition),
            int(a.warm),
            int(a.conclusive),
        )
        for a in AUTO_POLICY
    ],
    dtype=np.int64,
)
""":data:`AUTO_POLICY` as an ``(A, 5)`` int64 array (``PLAN_*`` columns) for compiled code."""
AUTO_PLAN.setflags(write=False)


ISLAND_POLICY: tuple[tuple[str, str], ...] = (
    ("nsgs", f"K >= {NSGS_MIN_CONTACTS}"),
    ("auto", f"NSGS missed the tolerance and K <= {DENSE_MAX_CONTACTS}"),
    ("auto", f"K < {NSGS_MIN_CONTACTS}"),
)
"""The island rows of the module docstring as ``(algorithm, condition)`` text (the compiled
step reads the two thresholds)."""


@njit(cache=True)
def applies(condition: int, n: int, symmetric_psd: bool) -> bool:
    """Whether an attempt with ``condition`` (a :class:`Condition` code) is made on an LCP of
    size ``n``; ``symmetric_psd`` is the driver's verdict on ``M`` (only read for
    ``SYMMETRIC_PSD``)."""
    if condition == COND_SYMMETRIC_PSD:
        return symmetric_psd
    if condition == COND_SMALL:
        return n <= AUTO_ENUMERATION_MAX_N
    if condition == COND_TABULATED:
        return n <= RANDOM_COVER_MAX_N
    return True


@njit(cache=True)
def covering_vector(rule: int, d: np.ndarray) -> None:
    """Fill ``d (n,)`` with the covering vector of ``rule`` (a :class:`Covering` code):
    ones, the ramp ``(i + 1) / n`` or the tabulated pseudo-random vector."""
    n = d.shape[0]
    for i in range(n):
        if rule == COVER_RAMP:
            d[i] = (i + 1.0) / n
        elif rule == COVER_RANDOM:
            d[i] = _RANDOM_COVER[i]
        else:
            d[i] = 1.0
