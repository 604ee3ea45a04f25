"""Pushing-MPC timings: ``PYTHONPATH=src:. python -m benchmarks.bench_mpc [--quick]``.

One control step of the family-of-modes MPC (three QPs, N = 35, Hogan & Rodriguez's weights)
at states of a closed-loop figure-eight run (exact-surface plant, started 5 mm and 0.1 rad
off), against the same three QPs posed through cvxpy (the baseline a student would write:
the problem built with ``cp.Variable`` each step and solved by OSQP with the same
tolerances). Both are handed the same sequence of (time, state) pairs; the value is the
*median* CPU time of one control step (ms, ``time.thread_time``: the machine is shared, and
wall-clock times under load measure the other jobs too; ``main`` prints the wall-clock
median beside it), and the two must pick the same mode and a first input within 1e-3 m/s.
The target is a median under 20 ms on this machine; the ratio is the baseline's time
over ours.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

import numpy as np

from benchmarks.workload import FidelityCheck, Measurement, PeerMissing, Workload, speed_ratio
from contactmech.control.push.loop import track_push
from contactmech.control.push.mpc import (
    MODES,
    FamilyOfModesMPC,
    MPCSettings,
    PusherSliderMode,
    wrap_angle,
)
from contactmech.control.push.reference import Figure8Reference, LineReference
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import pusher_slider

BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 1.053 * 9.81)
MODEL = pusher_slider(LS, BOX, "left", 0.3)
SETTINGS = MPCSettings()
TARGET_MS = 20.0
#: Wall-clock medians (ms) of the last measurements, for ``main``.
WALL: dict[str, float] = {}


def _states(count: int) -> list[tuple[float, np.ndarray]]:
    """(time, state) pairs of a closed-loop figure-eight run started off the reference."""
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    exact = limit_surface(BOX, 0.35, 1.053 * 9.81, "exact")
    run = track_push(
        MODEL, exact, BOX, ref, duration=count * SETTINGS.dt, initial_offset=[0.005, 0, 0.1, 0]
    )
    return [(float(t), x) for t, x in zip(run.times[:-1], run.states[:-1])]


def _ours(pairs: list[tuple[float, np.ndarray]]) -> Callable[[], Measurement]:
    def measure() -> Measurement:
        mpc = FamilyOfModesMPC(MODEL, Figure8Reference(MODEL, 0.15, 0.05), SETTINGS)
        mpc.control(*pairs[0])  # warm-up
        times, walls, answers = [], [], []
        for t, x in pairs:
            start, wall = time.thread_time(), time.perf_counter()
            step = mpc.control(t, x)
            times.append(time.thread_time() - start)
            walls.append(time.perf_counter() - wall)
            answers.append((step.mode, step.u))
        WALL["ours"] = 1e3 * statistics.median(walls)
        return Measurement(1e3 * statistics.median(times), answers)

    return measure


def _cvxpy_step(cp: object, t: float, state: np.ndarray) -> tuple[PusherSliderMode, np.ndarray]:
    """The three QPs of one step, posed with cvxpy variables (the student's version)."""
    s, n, h = SETTINGS, SETTINGS.horizon, SETTINGS.dt
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    xs, us = ref.at(t + h * np.arange(n + 1))
    x0 = state - xs[0]
    x0[2] = wrap_angle(x0[2])
    a_st, b_st = MODEL.linearize(xs[:n], us[:n], "sticking")
    gu, gd, dgu, dgd = MODEL.cone_slopes(xs[:n, 3])
    lo, hi = MODEL.face.low, MODEL.face.high
    margin = s.face_margin * 0.5 * (hi - lo)
    best: tuple[float, PusherSliderMode, np.ndarray] | None = None
    for mode in MODES:
        x = cp.Variable((n + 1, 4))  # type: ignore[attr-defined]
        u = cp.Variable((n, 2))  # type: ignore[attr-defined]
        cons = [x[0] == x0]
        cost = s.R[2] / h**2 * cp.square(x[1, 3] - x[0, 3])  # type: ignore[attr-defined]
        for k in range(n):
            a, b = (a_st[k], b_st[k]) if k else MODEL.linearize(xs[0], us[0], mode)
            offset = (b - b_st[k]) @ us[k]
            cons.append(x[k + 1] == x[k] + h * (a @ x[k] + b @ u[k] + offset))
            vn, vt = us[k, 0] + u[k, 0], us[k, 1] + u[k, 1]
            up = vt - gu[k] * vn - dgu[k] * us[k, 0] * x[k, 3]
            down = vt - gd[k] * vn - dgd[k] * us[k, 0] * x[k, 3]
            if k > 0 or mode is PusherSliderMode.STICKING:
                cons += [up <= 0, down >= 0]
            elif mode is PusherSliderMode.SLIDING_UP:
                cons.append(up >= 0)
            else:
                cons.append(down <= 0)
            cons += [vn >= 0, vn <= s.v_max, vt >= -s.v_max, vt <= s.v_max]
            p = xs[k + 1, 3] + x[k + 1, 3]
            cons += [p >= lo + margin, p <= hi - margin]
            weights = s.Q if k + 1 < n else s.Q_N
            cost += cp.sum(cp.multiply(weights, cp.square(x[k + 1])))  # type: ignore[attr-defined]
            cost += cp.sum(cp.multiply(s.R[:2], cp.square(u[k])))  # type: ignore[attr-defined]
        prob = cp.Problem(cp.Minimize(cost), cons)  # type: ignore[attr-defined]
        prob.solve(solver="OSQP", eps_abs=1e-5, eps_rel=1e-5, max_iter=20000)
        if prob.status == "optimal" and (best is None or prob.value < best[0]):
            best = (float(prob.value), mode, us[0] + u.value[0])
    if best is None:
        raise RuntimeError("cvxpy solved none of the three QPs")
    return best[1], np.clip(best[2], [0.0, -s.v_max], s.v_max)


def _peer(pairs: list[tuple[float, np.ndarray]]) -> Callable[[], Measurement]:
    def measure() -> Measurement:
        try:
            import cvxpy as cp
        except ImportError:
            raise PeerMissing("cvxpy is not installed (the bench extra)") from None
        times, walls, answers = [], [], []
        for t, x in pairs:
            start, wall = time.thread_time(), time.perf_counter()
            answers.append(_cvxpy_step(cp, t, x))
            times.append(time.thread_time() - start)
            walls.append(time.perf_counter() - wall)
        WALL["peer"] = 1e3 * statistics.median(walls)
        return Measurement(1e3 * statistics.median(times), answers)

    return measure


def _agree(ours: object, peer: object) -> bool:
    pairs = list(zip(ours, peer))  # type: ignore[call-overload]
    return all(m1 == m2 and float(np.abs(u1 - u2).max()) <= 1e-3 for (m1, u1), (m2, u2) in pairs)


def workloads(quick: bool) -> list[Workload]:
    """The MPC row: median time of one control step (three QPs), ours vs cvxpy."""
    pairs = _states(40 if quick else 150)
    peer_pairs = pairs[:: 4 if quick else 5]
    ours = _ours(pairs)

    def ours_then_subset() -> Measurement:
        m = ours()
        every = 4 if quick else 5
        return Measurement(m.value, m.answer[::every])  # type: ignore[index]

    return [
        Workload(
            group="mpc",
            name="pushing MPC, one control step (3 QPs, N = 35)",
            unit="ms/step (CPU)",
            ours=ours_then_subset,
            peer_name="the same QPs through cvxpy + OSQP",
            peer=_peer(peer_pairs),
            agree=_agree,
            note=f"target: median < {TARGET_MS:g} ms per step on this machine",
        )
    ]


def _tracking(kind: str) -> Callable[[], dict[str, float]]:
    """The closed-loop targets on the exact-surface plant (also tests/control)."""

    def measure() -> dict[str, float]:
        exact = limit_surface(BOX, 0.35, 1.053 * 9.81, "exact")
        if kind == "line":
            ref = LineReference(MODEL, 0.05, 0.0)
            run = track_push(
                MODEL, exact, BOX, ref, duration=10.0, initial_offset=[0, 0, 0.2618, 0]
            )
            return {
                "final position error [mm] (< 3)": 1e3 * run.tracking.final_position_error,
                "final heading error [deg] (< 2)": math.degrees(run.tracking.final_angle_error),
            }
        fig8 = Figure8Reference(MODEL, 0.15, 0.05)
        run = track_push(MODEL, exact, BOX, fig8, duration=fig8.period)
        return {"RMS position error [mm] (< 5)": 1e3 * run.tracking.rms_position}

    return measure


def fidelity(quick: bool) -> list[FidelityCheck]:
    """The tracking targets: line from a 15° heading error (10 s), one figure-eight loop."""
    engine = "family-of-modes MPC"
    return [
        FidelityCheck("push MPC: line at 0.05 m/s from 15°, after 10 s", engine, _tracking("line")),
        FidelityCheck("push MPC: figure-eight r = 0.15 m, one loop", engine, _tracking("fig8")),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer control steps")
    args = parser.parse_args()
    for w in workloads(args.quick):
        ours = w.ours()
        assert w.peer is not None
        peer = w.peer()
        ratio = speed_ratio(ours.value, peer.value, w.higher_is_better)
        agree = w.agree(ours.answer, peer.answer) if w.agree is not None else None
        met = "met" if ours.value < TARGET_MS else "NOT met"
        print(
            f"{w.name}: ours {ours.value:.2f} {w.unit} (target < {TARGET_MS:g}: {met}; "
            f"wall-clock {WALL['ours']:.2f} ms), cvxpy {peer.value:.1f} {w.unit} (wall-clock "
            f"{WALL['peer']:.1f} ms), ratio {ratio:.1f}x, agree {agree}"
        )
    for check in fidelity(args.quick):
        for metric, value in check.measure().items():
            print(f"{check.scenario}: {metric} = {value:.3f}")


if __name__ == "__main__":
    main()
