"""Planning through contact (issue 11): optimisation over contact forces and wrenches.

:func:`static_balance` finds the least wrench a robot applies, together with contact forces
inside their friction cones, that holds an object in static equilibrium.
"""

from __future__ import annotations

from contactmech.planning.balance import (
    BalanceMethod,
    BalanceResult,
    BalanceStatus,
    static_balance,
)

__all__ = ["BalanceMethod", "BalanceResult", "BalanceStatus", "static_balance"]
