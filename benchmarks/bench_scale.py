"""Large contact islands, side by side with pymunk 7: hex-packed piles of circles at rest.

Piles of 100 (10 rows of 10), 400 (20 x 20) and 1,000 (25 rows of 40) circles (r = 0.05 m,
0.1 kg, mu = 0.5) in a box (floor and two walls), h = 1 ms, pymunk with 10 iterations (the
shared scene peer, ``benchmarks.peers.pymunk_engine.PymunkSceneSim``): the
steps per second of each engine from the same state (one island of about 2.8 contacts per
circle: NSGS answers it, ``contactmech.dynamics.nsgs``); the largest displacement of any
circle after 1 s (the "drift" rows: contactmech's target is 1e-6 m); and the memory
tracemalloc sees during one step of the 1,000-circle pile (Python-level allocations: the
compiled kernel's own buffers are numpy arrays made by numba and are not all traced).
"""

from __future__ import annotations

import math
import time
import tracemalloc
from typing import Any

import numpy as np

from benchmarks.bench_simulate import circle_pile, steps_per_second
from benchmarks.peers.pymunk_engine import ITERATIONS, PymunkSceneSim
from benchmarks.workload import FidelityCheck, Measurement, Workload
from contactmech.dynamics import Scene, simulate

__all__ = ["PILES", "fidelity", "pile", "workloads"]

#: Pile sizes as ``(rows, circles per row)``.
PILES = {100: (10, 10), 400: (20, 20), 1000: (25, 40)}
R = 0.05


#: NSGS sweeps allowed per step: the first step starts cold (no previous impulses) and a
#: pile of 1,000 needs thousands of sweeps there; later steps need one or two.
MAX_SWEEPS = 20000


def pile(n: int) -> Scene:
    """The hex pile of ``n`` circles at rest (:func:`~benchmarks.bench_simulate.circle_pile`)
    with :data:`MAX_SWEEPS`."""
    rows, per_row = PILES[n]
    base = circle_pile(rows, per_row, R)
    return Scene(base.bodies, base.static, timestep=base.timestep, lcp_max_iterations=MAX_SWEEPS)


def _run(scene: Scene, steps: int) -> tuple[float, Any]:
    t0 = time.perf_counter()
    traj = simulate(scene, duration=steps * scene.timestep)
    return time.perf_counter() - t0, traj


def _agree(a: object, b: object) -> bool:
    """Both engines keep the pile standing: every circle within 1 mm of the other's."""
    return bool(np.abs(np.asarray(a)[:, :2] - np.asarray(b)[:, :2]).max() <= 1e-3)


def _ours(n: int, budget: float) -> Measurement:
    """Steps per second of one ``simulate`` call after its first step: a run of ``N`` steps
    less a run of 1 (the cold first step, warm-started from nothing, and the set-up), with
    ``N`` grown until the difference fills ``budget``."""
    scene = pile(n)
    once, traj = _run(scene, 1)  # compiles on a fresh cache; the answer
    once, _ = _run(scene, 1)
    steps = 10
    while True:
        elapsed, _ = _run(scene, steps)
        if elapsed - once >= budget or steps >= 10**5:
            break
        steps = max(2 * steps, round(steps * budget / max(elapsed - once, 1e-3)))
    return Measurement((steps - 1) / max(elapsed - once, 1e-9), traj.poses[-1])


def _peer(n: int, budget: float) -> Measurement:
    return steps_per_second(PymunkSceneSim(pile(n)), budget, 1, first=1)


def workloads(quick: bool) -> list[Workload]:
    """Steps per second on the three piles, contactmech against pymunk in the same run."""
    budget = 1.0 if quick else 4.0
    return [
        Workload(
            group="scale",
            name=f"simulate, hex pile of {n:,} circles at rest",
            unit="steps/s",
            ours=lambda n=n: _ours(n, budget),
            peer_name=f"pymunk ({ITERATIONS} iterations)",
            peer=lambda n=n: _peer(n, budget),
            higher_is_better=True,
            agree=_agree,
            target=0.5 if n < 1000 else 0.25,
            note="hex piles: r = 0.05 m, 0.1 kg, mu = 0.5, h = 1 ms, one island solved by "
            "NSGS (warm-started from the previous step's impulses)",
        )
        for n in PILES
    ]


def _drift(engine: str, n: int, steps: int) -> dict[str, float]:
    scene = pile(n)
    start = np.array([b.pose for b in scene.bodies])
    if engine == "contactmech":
        _, traj = _run(scene, steps)
        end = traj.poses[-1]
        extra = {
            f"pile of {n:,}, largest step residual": float(traj.residual),
            f"pile of {n:,}, steps over the tolerance": float(traj.steps_over_tolerance),
        }
    else:
        sim = PymunkSceneSim(scene)
        sim.run(steps)
        end = sim.poses()
        extra = {  # contactmech's own certificate: pymunk has none
            f"pile of {n:,}, largest step residual": math.nan,
            f"pile of {n:,}, steps over the tolerance": math.nan,
        }
    moved = np.hypot(*(end[:, :2] - start[:, :2]).T).max()
    return {f"pile of {n:,}, largest displacement [m]": float(moved), **extra}


def step_memory(n: int = 1000) -> dict[str, float]:
    """Peak tracemalloc bytes (MB) of one ``simulate`` step of the ``n``-circle pile."""
    scene = pile(n)
    simulate(scene, duration=scene.timestep)  # compile and warm up outside the trace
    tracemalloc.start()
    t0 = time.perf_counter()
    simulate(scene, duration=scene.timestep)
    elapsed = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"circles": n, "tracemalloc peak [MB]": peak / 1e6, "step [s]": elapsed}


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Displacements after 1 s (0.1 s quick) of every pile, both engines."""
    steps = 100 if quick else 1000
    label = f"{steps * 1e-3:g} s"
    return [
        FidelityCheck(
            f"hex pile of {n:,} circles at rest, {label}",
            engine,
            lambda engine=engine, n=n: _drift(engine, n, steps),
            group="scale",
        )
        for n in PILES
        for engine in ("contactmech", "pymunk")
    ]


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short timing budgets, 0.1 s drift")
    parser.add_argument("--memory", action="store_true", help="only the tracemalloc figures")
    args = parser.parse_args()
    if args.memory:
        for n in PILES:
            print(step_memory(n))
    else:
        for wl in workloads(args.quick):
            ours, peer = wl.ours(), wl.peer()  # type: ignore[misc]
            print(
                f"{wl.name}: {ours.value:.1f} vs {peer.value:.1f} steps/s, "
                f"{ours.value / peer.value:.3g}x, agree {_agree(ours.answer, peer.answer)}"
            )
