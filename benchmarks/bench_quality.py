"""Batched Ferrari-Canny epsilon vs a per-grasp Qhull loop: ``python -m benchmarks.bench_quality``.

The L1 epsilon of planar grasps computed without Qhull (the compiled facet
enumeration of :mod:`contactmech.grasp.quality_kernels`) against a Python loop calling
``scipy.spatial.ConvexHull`` on each grasp's primitive wrenches, on the same random grasps in
the same run. The peer is given its wrenches prebuilt (by our own builder) before the clock
starts; only ``ConvexHull`` and the nearest facet are timed (best of three, as ours). Ours
is timed end to end (input checks, wrench construction, degenerate cases, epsilon). A
spatial row (both sides through Qhull) shows what the batch path costs where it has no
closed form. Answers agree when every epsilon matches to 1e-9 (relative to the largest
epsilon).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

import contactmech as cm
from benchmarks.bench_grasp import random_grasps
from benchmarks.timing import best_time
from benchmarks.workload import Measurement, Workload, standalone_main
from contactmech.grasp.quality import primitive_wrenches

__all__ = ["main", "qhull_epsilon", "workloads"]


def qhull_epsilon(W: np.ndarray) -> float:
    """The textbook loop body: hull of the wrenches, smallest facet offset, 0 if outside."""
    try:
        hull = ConvexHull(W)
    except QhullError:
        return 0.0
    return max(0.0, float(-hull.equations[:, -1].max()))


def _row(name: str, dim: int, n: int, ours_count: int, peer_count: int) -> Workload:
    rng = np.random.default_rng(1000 + dim * 10 + n)
    gs = random_grasps(rng, ours_count, n, dim)

    def ours() -> Measurement:
        def call() -> cm.BatchQualityResult:
            return cm.ferrari_canny_batch(gs.points, gs.normals, gs.mu, edges=gs.edges)

        call()  # compile (or load the cache) outside the clock
        per = best_time(call, budget=1.0, repeat=3) / ours_count
        return Measurement(1e6 * per, np.array(call().epsilon[:peer_count]))

    def peer() -> Measurement:
        wrenches = []
        for b in range(peer_count):
            contacts = [
                cm.Contact(gs.points[b, i], gs.normals[b, i], mu=float(gs.mu[b, i]))
                for i in range(n)
            ]
            wrenches.append(primitive_wrenches(cm.Grasp(contacts), edges=gs.edges)[0])

        def loop() -> np.ndarray:
            return np.array([qhull_epsilon(W) for W in wrenches])

        per = best_time(loop, budget=1.0, repeat=3) / peer_count
        return Measurement(1e6 * per, loop())

    def agree(a: object, b: object) -> bool:
        ours_eps, peer_eps = np.asarray(a), np.asarray(b)
        scale = 1e-9 * max(1.0, float(np.abs(peer_eps).max()))
        return bool(np.all(np.abs(ours_eps - peer_eps) <= scale))

    return Workload(
        group="quality",
        name=name,
        unit="us/grasp",
        ours=ours,
        peer_name="scipy ConvexHull loop",
        peer=peer,
        agree=agree,
        note=f"ferrari_canny_batch on {ours_count} grasps; ConvexHull on the first {peer_count}",
    )


def workloads(quick: bool) -> list[Workload]:
    """Planar L1 epsilon for 3 and 4 hard contacts, and spatial 4 contacts x 8 edges."""
    ours = 20_000 if quick else 100_000
    peer = 1000 if quick else 5000
    return [
        _row("Ferrari-Canny L1, planar 3 contacts", 2, 3, ours, peer),
        _row("Ferrari-Canny L1, planar 4 contacts", 2, 4, ours, peer),
        _row("Ferrari-Canny L1, spatial 4 contacts x 8 edges", 3, 4, peer // 5, peer // 5),
    ]


def main() -> None:
    standalone_main(__doc__, workloads, "fewer grasps")


if __name__ == "__main__":
    main()
