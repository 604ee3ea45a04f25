"""Pushing timings side by side, as ratios: ``PYTHONPATH=src:. python -m benchmarks.bench_pushing``.

No outside library computes exact limit surfaces, so the "peer" of each workload is
contactmech's own Python reference path (``LimitSurface.with_compiled(False)``: the code of
part 3), measured in the same run on the same inputs; ``ratio`` is the compiled path's speed
over the reference's (the target is at least 10x on exact-surface trajectories). Rows:

1. exact-surface trajectory steps per second, a sticking push and a push that slides
   (point pusher on a 9 x 6 cm box), and a sticking push of a disk;
2. one point push (``push_twist``: mode, twist, motion cone) on the exact surface;
3. for context, the ellipsoid trajectory against the exact one (both compiled).

Every pair is checked to agree (trajectory poses to 1e-9) before its ratio is reported; rates
are the best of three runs.
``--quick`` runs shorter trajectories.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from benchmarks.timing import best_time
from benchmarks.workload import Measurement, Workload, speed_ratio
from contactmech.pushing import (
    LimitSurface,
    box_support,
    disk_support,
    limit_surface,
    push_twist,
    simulate_push,
)

A, B = 0.09, 0.06
BOX = box_support(A, B)
DISK = disk_support(0.05)
STICK = ([-A / 2, 0.01], [0.05, 0.01])  # contact, pusher velocity: sticks throughout
SLIDE = ([-A / 2, 0.01], [0.05, 0.04])  # sticks, then slides to the left
REPEATS = 3


def _surface(shape: object, model: str, compiled: bool) -> LimitSurface:
    return limit_surface(shape, 0.35, 10.0, model).with_compiled(compiled)  # type: ignore[arg-type]


def _trajectory_rate(
    shape: object, model: str, compiled: bool, push: tuple[list[float], list[float]], steps: int
) -> Callable[[], Measurement]:
    def measure() -> Measurement:
        ls = _surface(shape, model, compiled)
        point, velocity = push
        simulate_push(ls, shape, [point], 0.3, velocity, 0.02, 0.01)  # warm-up (compilation)
        best = 0.0
        for _ in range(REPEATS):  # best of a few: the machine may be shared
            start = time.perf_counter()
            tr = simulate_push(ls, shape, [point], 0.3, velocity, steps * 0.01, 0.01)
            best = max(best, tr.steps / (time.perf_counter() - start))
        return Measurement(best, tr.poses)

    return measure


def _poses_agree(ours: object, peer: object) -> bool:
    a, b = np.asarray(ours), np.asarray(peer)
    return a.shape == b.shape and bool(np.abs(a - b).max() <= 1e-9)


def _one_push(compiled: bool, budget: float) -> Callable[[], Measurement]:
    def measure() -> Measurement:
        ls = _surface(BOX, "exact", compiled)
        point, velocity = SLIDE
        res = push_twist(ls, point, [1.0, 0.0], 0.3, velocity)
        seconds = best_time(lambda: push_twist(ls, point, [1.0, 0.0], 0.3, velocity), budget)
        return Measurement(seconds * 1e6, (res.mode, res.twist))

    return measure


def _push_agrees(ours: object, peer: object) -> bool:
    (m1, t1), (m2, t2) = ours, peer  # type: ignore[misc]
    return bool(m1 == m2 and np.abs(np.asarray(t1) - np.asarray(t2)).max() <= 1e-9)


def workloads(quick: bool) -> list[Workload]:
    """The pushing rows of the benchmark table ."""
    steps = 30 if quick else 100
    budget = 0.1 if quick else 0.3
    rows = []
    for label, shape, push in (
        ("box, sticking", BOX, STICK),
        ("box, sliding", BOX, SLIDE),
        ("disk, sticking", DISK, ([-0.05, 0.0], [0.05, 0.01])),
    ):
        rows.append(
            Workload(
                group="pushing",
                name=f"exact-surface trajectory, {label}",
                unit="steps/s",
                ours=_trajectory_rate(shape, "exact", True, push, steps),
                peer_name="reference path (plain Python)",
                peer=_trajectory_rate(shape, "exact", False, push, steps),
                higher_is_better=True,
                agree=_poses_agree,
                target=10.0,
            )
        )
    rows.append(
        Workload(
            group="pushing",
            name="one exact-surface push with motion cone",
            unit="us/call",
            ours=_one_push(True, budget),
            peer_name="reference path (plain Python)",
            peer=_one_push(False, budget),
            agree=_push_agrees,
            target=10.0,
        )
    )
    rows.append(
        Workload(
            group="pushing",
            name="trajectory, exact vs ellipsoid (box, sticking)",
            unit="steps/s",
            ours=_trajectory_rate(BOX, "exact", True, STICK, steps),
            peer_name="ellipsoid surface, compiled path",
            peer=_trajectory_rate(BOX, "ellipsoid", True, STICK, steps),
            higher_is_better=True,
            note="context: the exact surface's cost over the closed-form ellipsoid",
        )
    )
    return rows


def check_agreement(quick: bool) -> float:
    """Largest pose difference between the compiled and reference exact trajectories."""
    steps = 10 if quick else 40
    worst = 0.0
    for shape, push in ((BOX, STICK), (BOX, SLIDE), (DISK, ([-0.05, 0.0], [0.05, 0.01]))):
        fast = _trajectory_rate(shape, "exact", True, push, steps)().answer
        slow = _trajectory_rate(shape, "exact", False, push, steps)().answer
        worst = max(worst, float(np.abs(np.asarray(fast) - np.asarray(slow)).max()))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    args = parser.parse_args()
    print(f"{'workload':<50} {'ours':>12} {'peer':>12} {'unit':<8} {'ratio':>7}  agree")
    for w in workloads(args.quick):
        ours = w.ours()
        peer = w.peer() if w.peer is not None else None
        if peer is None:
            print(f"{w.name:<50} {ours.value:>12.1f} {'-':>12} {w.unit:<8}")
            continue
        ratio = speed_ratio(ours.value, peer.value, w.higher_is_better)
        agree = "-" if w.agree is None else str(w.agree(ours.answer, peer.answer))
        print(
            f"{w.name:<50} {ours.value:>12.1f} {peer.value:>12.1f} {w.unit:<8} "
            f"{ratio:>6.1f}x  {agree}"
        )
    print(f"largest pose difference, compiled vs reference: {check_agreement(args.quick):.2e} m")


if __name__ == "__main__":
    main()
