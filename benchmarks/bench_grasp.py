"""Batched force closure vs a plain HiGHS loop on LP2: ``python -m benchmarks.bench_grasp``.

The target: ``force_closure_batch`` at least 100x the throughput of a Python loop
that calls ``scipy.optimize.linprog`` (HiGHS) on LP2 for each grasp, for planar 3-contact
grasps and spatial 4-contact grasps with 8-edge cones, on the same random grasps in the same
run.

The peer is given every advantage: its LP data (the same generator-form LP2 that
``force_closure`` solves, on part 1's normalised matrices) and its rank test are built
before the clock starts, so only the ``linprog`` calls are timed. Our side is timed end to
end: input checks, chunking, normalisation, rank test, LP and re-check. Verdicts of both
must agree on every grasp whose ``d*`` is not within 1e-6 of zero.

``python -m benchmarks.bench_grasp [--quick]`` prints the table; the one runner of
``benchmarks/`` collects the same rows through :func:`workloads`.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

import contactmech as cm
from benchmarks.timing import best_time
from benchmarks.workload import Measurement, Workload, speed_ratio
from contactmech.grasp.matrix import analysis_matrices, matrix_rank

__all__ = ["GraspSet", "main", "random_grasps", "workloads"]

_HIGHS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}
NEAR = 1e-6


@dataclass(frozen=True)
class GraspSet:
    """Random hard-contact grasps as batch arrays ``(B, N, d)`` and ``(B, N)``."""

    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray
    edges: int = 8


def random_grasps(rng: np.random.Generator, batch: int, n: int, dim: int) -> GraspSet:
    """Contacts on the unit circle/sphere, normals roughly inward, mu in [0.2, 0.8]."""
    p = rng.normal(size=(batch, n, dim))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    normals = -p + 0.5 * rng.normal(size=p.shape)
    return GraspSet(p, normals, rng.uniform(0.2, 0.8, size=(batch, n)))


def lp2_data(gs: GraspSet, b: int) -> tuple[np.ndarray, bool]:
    """LP2's generator wrenches ``W`` of grasp ``b`` (as ``force_closure`` builds them) and
    whether the rank test passes."""
    contacts = [
        cm.Contact(gs.points[b, i], gs.normals[b, i], mu=float(gs.mu[b, i]))
        for i in range(gs.points.shape[1])
    ]
    grasp = cm.Grasp(contacts, friction_edges=gs.edges)
    am = analysis_matrices(grasp)
    dim = grasp.dim
    blocks, start = [], 0
    for i, c in enumerate(contacts):
        gens = cm.cone_generators(c.model, float(am.mu[i]), 0.0, dim, gs.edges)
        k = c.num_components
        blocks.append(am.G[:, start : start + k] @ gens)
        start += k
    full = matrix_rank(am.G[:, am.transmitted], cm.DEFAULT_TOLERANCES.rank) == grasp.wrench_dim
    return np.hstack(blocks), full


def highs_lp2(W: np.ndarray, total: float) -> float:
    """``max d  s.t.  W p = 0, p >= d 1, 1^T p <= total, p >= 0`` with HiGHS: ``d*``."""
    w, m = W.shape
    c = np.zeros(m + 1)
    c[-1] = -1.0
    a_ub = np.vstack([np.hstack([-np.eye(m), np.ones((m, 1))]), np.append(np.ones(m), 0.0)])
    b_ub = np.append(np.zeros(m), total)
    a_eq = np.hstack([W, np.zeros((w, 1))])
    res = linprog(
        c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=np.zeros(w), bounds=(0, None), options=_HIGHS
    )
    return float(res.x[-1]) if res.status == 0 else 0.0


def _agree(ours: object, peer: object) -> bool:
    closed, _ = ours  # type: ignore[misc]
    peer_closed, peer_d = peer  # type: ignore[misc]
    n = len(peer_closed)
    clear = ~((peer_d > 1e-11) & (peer_d < NEAR))
    return bool(np.array_equal(np.asarray(closed[:n])[clear], peer_closed[clear]))


def _rows(name: str, dim: int, n: int, ours_count: int, peer_count: int) -> Workload:
    rng = np.random.default_rng(dim * 100 + n)
    gs = random_grasps(rng, ours_count, n, dim)

    def ours() -> Measurement:
        def call() -> cm.BatchClosureResult:
            return cm.force_closure_batch(
                gs.points, gs.normals, gs.mu, edges=gs.edges, progress=False
            )

        call()  # compile (or load the cache) outside the clock
        per = best_time(call, budget=1.0, repeat=3) / ours_count
        result = call()
        return Measurement(1e6 * per, (result.closed[:peer_count], result.d_star[:peer_count]))

    def peer() -> Measurement:
        data = [lp2_data(gs, b) for b in range(peer_count)]
        total = float(n)
        start = time.perf_counter()
        d = np.array([highs_lp2(W, total) for W, _ in data])
        per = (time.perf_counter() - start) / peer_count
        full = np.array([ok for _, ok in data])
        return Measurement(1e6 * per, (full & (d > cm.DEFAULT_TOLERANCES.closure), d))

    return Workload(
        group="grasp",
        name=name,
        unit="us/grasp",
        ours=ours,
        peer_name="scipy linprog (HiGHS) loop on LP2",
        peer=peer,
        agree=_agree,
        target=100.0,
        note=f"force_closure_batch on {ours_count} grasps; HiGHS on the first {peer_count}",
    )


def workloads(quick: bool) -> list[Workload]:
    """The two rows of the target: planar 3 contacts, spatial 4 contacts x 8 edges."""
    ours_count = 20_000 if quick else 200_000
    peer_count = 150 if quick else 1000
    return [
        _rows("force closure, planar 3 contacts", 2, 3, ours_count, peer_count),
        _rows("force closure, spatial 4 contacts x 8 edges", 3, 4, ours_count, peer_count),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer grasps")
    args = parser.parse_args()
    header = ("workload", "contactmech", "peer (HiGHS loop)", "ratio", "target", "agree")
    rows = [header]
    for wl in workloads(args.quick):
        ours, peer = wl.ours(), wl.peer() if wl.peer else None
        assert peer is not None and wl.agree is not None
        ratio = speed_ratio(ours.value, peer.value, wl.higher_is_better)
        rows.append(
            (
                wl.name,
                f"{ours.value:.2f} {wl.unit}",
                f"{peer.value:.1f} {wl.unit}",
                f"{ratio:.0f}x",
                f">= {wl.target:g}x",
                "yes" if wl.agree(ours.answer, peer.answer) else "NO",
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    for j, r in enumerate(rows):
        print("  ".join(cell.ljust(w) for cell, w in zip(r, widths)).rstrip())
        if j == 0:
            print("  ".join("-" * w for w in widths))


if __name__ == "__main__":
    main()
