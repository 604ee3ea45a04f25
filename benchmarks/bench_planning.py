"""Pivot planning vs the same QP modelled in CVXPY: ``python -m benchmarks.bench_planning``.

:func:`contactmech.planning.plan_pivot` (input checks, the arc, the contact
maps, the sparse block-diagonal QP handed to Clarabel, the re-check) against the same
fixed-arc program written in CVXPY and solved by CVXPY's Clarabel interface, on the same
problem in the same run. The peer gets the right-hand sides ``b_t = M Δq_t / h² + g`` and
the contact maps prebuilt by our own model, before the clock starts; CVXPY's modelling
and canonicalisation are timed (that is what using it costs), with the tolerances ours uses
(1e-11). Answers agree when every force and wrench matches to 1e-6 of the largest entry.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from benchmarks.timing import best_time
from benchmarks.workload import Measurement, PeerMissing, Workload, standalone_main
from contactmech.planning import pivot_setup, plan_pivot
from contactmech.planning.pivot_model import contact_maps

__all__ = ["cvxpy_pivot", "main", "workloads"]

BLOCK = {"size": [0.1, 0.1], "mass": 0.5, "goal_angle": math.pi / 4}


def cvxpy_pivot(steps: int, finger: bool) -> Callable[[], np.ndarray]:
    """The fixed-arc pivot QP in CVXPY: a function that models and solves it, returning
    ``(T, 2 C + 3)`` forces and wrenches (the model's data built before it is returned)."""
    try:
        import cvxpy as cp
    except ImportError as error:  # pragma: no cover - cvxpy is optional
        raise PeerMissing("cvxpy is not installed") from error
    setup = pivot_setup(**BLOCK, steps=steps, time_step=1.0 / steps, **_finger(finger))
    poses = setup.desired_poses()
    maps = [contact_maps(setup, q) for q in poses[:-1]]
    b = np.diff(poses, axis=0) * np.diag(setup.mass_matrix) * steps**2 + setup.gravity_wrench

    def solve() -> np.ndarray:
        C = len(setup.mus)
        f = cp.Variable((steps, 2 * C))
        w = cp.Variable((steps, 3))
        cons = []
        for c, mu in enumerate(setup.mus):
            fn, ft = f[:, 2 * c], f[:, 2 * c + 1]
            cons += [fn >= 0, ft <= mu * fn, -ft <= mu * fn]
        for t in range(steps):
            total = sum(maps[t][c] @ f[t, 2 * c : 2 * c + 2] for c in range(C))
            cons.append(total + (0 if finger else w[t]) == b[t])
        if finger:
            cons.append(w == 0)
        cost = 0.5 * cp.sum_squares(f) + (0 if finger else 0.5 * cp.sum_squares(w))
        cp.Problem(cp.Minimize(cost), cons).solve(
            solver=cp.CLARABEL, tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11
        )
        return np.hstack([f.value, w.value if not finger else np.zeros((steps, 3))])

    return solve


def _finger(finger: bool) -> dict[str, object]:
    if not finger:
        return {}
    return {"variant": "finger", "finger_point": [0.05, 0.03], "finger_mu": 0.6}


def _row(steps: int, finger: bool) -> Workload:
    kind = "finger" if finger else "wrench"

    def call() -> np.ndarray:
        r = plan_pivot(**BLOCK, steps=steps, time_step=1.0 / steps, **_finger(finger))
        wrenches = np.zeros((steps, 3)) if finger else r.wrenches
        return np.hstack([r.forces.reshape(steps, -1), wrenches])

    def ours() -> Measurement:
        return Measurement(1e3 * best_time(call, budget=1.0, repeat=3), call())

    def peer() -> Measurement:
        solve = cvxpy_pivot(steps, finger)
        return Measurement(1e3 * best_time(solve, budget=1.0, repeat=3), solve())

    def agree(a: object, b: object) -> bool:
        x, y = np.asarray(a), np.asarray(b)
        return bool(np.abs(x - y).max() <= 1e-6 * max(1.0, float(np.abs(y).max())))

    return Workload(
        group="planning",
        name=f"pivot plan, {kind}, {steps} steps",
        unit="ms/plan",
        ours=ours,
        peer_name="CVXPY + Clarabel",
        peer=peer,
        agree=agree,
        note="plan_pivot end to end; CVXPY modelling + solve of the same QP",
    )


def workloads(quick: bool) -> list[Workload]:
    """The wrench and finger pivots of plan_pivot.yaml, over 100 or 1000 steps."""
    steps = 100 if quick else 1000
    return [_row(steps, False), _row(steps, True)]


def main() -> None:
    standalone_main(__doc__, workloads, "fewer steps")


if __name__ == "__main__":
    main()
