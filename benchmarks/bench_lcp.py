"""``lcp.solve`` against quantecon's ``lcp_lemke`` in the same run, as ratios.

Run with ``PYTHONPATH=src:. python -m benchmarks.bench_lcp [--quick]``; the runner of
``benchmarks`` imports :func:`workloads`.

Rows:

1. random non-symmetric P-matrix problems (positive diagonal plus a skew part, so the
   solution is unique), n = 8, 20, 40, 80, several problems per size, and their geometric
   mean;
2. the Stewart-Trinkle LCPs of resting stacks of k = 1, 5, 10, 20 boxes (0.2 m, 1 kg,
   mu = 0.5, h = 1 ms, on a half-plane; n = 8k), built with contactmech's own dynamics
   assembly, and their geometric mean;
3. agreement: random 32-variable Stewart-Trinkle problems (the builder of
   ``tests/lcp/test_lcp_stewart_trinkle.py``), counted solved by each side (certificate of
   :mod:`contactmech.lcp.certificate`, relative residual <= 1e-9), including the seed on
   which quantecon ray-terminates.

Both sides are timed per call on the same arrays: ``lcp.solve(M, q)`` (method ``auto``:
validation, compiled Lemke and the certificate re-check included) and
``quantecon.optimize.lcp_lemke(M, q)`` (no validation, no re-check). The clock is the CPU
time of the calling thread (both sides are single-threaded), so other processes on a loaded
machine count for neither; the two are timed in alternation, several rounds, best round each.
Answers agree when both are certified solutions and, for P-matrices, equal.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import time
from collections.abc import Callable
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

from benchmarks.workload import Measurement, PeerMissing, Workload, speed_ratio
from contactmech import lcp
from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.detection import detect_contacts
from contactmech.dynamics.stewart_trinkle import (
    contact_bias,
    contact_rows,
    external_wrenches,
    lcp_matrices,
)
from contactmech.tolerances import DEFAULT_TOLERANCES

Problem = tuple[np.ndarray, np.ndarray]
CERTIFIED = 1e-9
P_SIZES = (8, 20, 40, 80)
STACKS = (1, 5, 10, 20)


def p_matrix_problem(n: int, rng: np.random.Generator) -> Problem:
    """Positive diagonal plus skew part: a non-symmetric P-matrix (unique solution)."""
    B = rng.normal(size=(n, n))
    return np.diag(rng.uniform(0.5, 2.0, n)) + 0.5 * (B - B.T), rng.normal(size=n)


def resting_stack_lcp(k: int, size: float = 0.2, mu: float = 0.5, h: float = 1e-3) -> Problem:
    """The Stewart-Trinkle LCP ``(8k, 8k)`` of ``k`` boxes of side ``size`` stacked at rest.

    Built as one step of ``dynamics.step`` builds it: gravity in ``v*``, contacts found by
    ``detect_contacts`` (two per interface), rows by ``contact_rows``, bias by
    ``contact_bias``, matrices by ``lcp_matrices``.
    """
    bodies = [
        Body(f"box{i}", Shape.box(size, size), 1.0, position=[0.0, size * (i + 0.5)], mu=mu)
        for i in range(k)
    ]
    ground = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=mu)
    poses = np.array([b.pose for b in bodies])
    twists = np.zeros((k, 3))
    inv_mass = np.array([[1 / b.mass, 1 / b.mass, 1 / b.inertia] for b in bodies])
    gravity = np.array([0.0, -STANDARD_GRAVITY])
    v_star = twists + h * inv_mass * external_wrenches(bodies, poses, gravity)
    contacts = detect_contacts(
        bodies, [ground], poses, np.zeros(k), DEFAULT_TOLERANCES.contact_distance
    )
    jn, jt = contact_rows(contacts, poses, np.arange(k), 3 * k)
    bias = contact_bias(contacts.phi, jn @ twists.ravel(), contacts.restitution, h)
    return lcp_matrices(inv_mass.ravel(), v_star.ravel(), jn, jt, bias, contacts.mu)


@cache
def _st_test_module() -> ModuleType:
    """``tests/lcp/test_lcp_stewart_trinkle.py`` (it imports no test framework)."""
    path = Path(__file__).resolve().parent.parent / "tests/lcp/test_lcp_stewart_trinkle.py"
    spec = importlib.util.spec_from_file_location("_lcp_st_problems", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _quantecon() -> Callable[[np.ndarray, np.ndarray], object]:
    try:
        from quantecon.optimize import lcp_lemke  # type: ignore[import-untyped]
    except ImportError as exc:
        raise PeerMissing("quantecon is not installed (pip install '.[bench]')") from exc
    return lcp_lemke  # type: ignore[no-any-return]


def _certified(M: np.ndarray, q: np.ndarray, z: np.ndarray, success: bool) -> bool:
    return bool(success) and lcp.lcp_residual(M, q, np.asarray(z, dtype=float))[1] <= CERTIFIED


def _loop_time(fn: Callable[[], object], number: int) -> float:
    """CPU seconds per call of this thread (other processes on a loaded machine do not
    count; both sides are single-threaded numba code)."""
    start = time.thread_time()
    for _ in range(number):
        fn()
    return (time.thread_time() - start) / number


def _interleaved(ours: Callable[[], object], peer: Callable[[], object] | None, budget: float):  # type: ignore[no-untyped-def]
    """Best per-call time of each, timed in alternating rounds of about ``budget / 10`` s."""
    ours()
    if peer is not None:
        peer()
    start = time.perf_counter()
    ours()
    number = max(1, int(budget / 20 / max(time.perf_counter() - start, 1e-7)))
    best_ours = best_peer = math.inf
    for _ in range(5):
        best_ours = min(best_ours, _loop_time(ours, number))
        if peer is not None:
            best_peer = min(best_peer, _loop_time(peer, number))
    return best_ours, best_peer


@cache
def _measure(kind: str, size: int, quick: bool) -> tuple[float, float, object, object]:
    """``(ours s/call, peer s/call or nan, our answer, peer answer)`` over a problem set."""
    if kind == "p":
        rng = np.random.default_rng(size)
        problems = [p_matrix_problem(size, rng) for _ in range(3 if quick else 10)]
    else:
        problems = [resting_stack_lcp(size)]
    try:
        peer_solve = _quantecon()
    except PeerMissing:
        peer_solve = None

    def ours() -> list[object]:
        return [lcp.solve(M, q) for M, q in problems]

    def peer() -> list[object]:
        assert peer_solve is not None
        return [peer_solve(M, q) for M, q in problems]

    t_ours, t_peer = _interleaved(ours, peer if peer_solve else None, 0.3 if quick else 1.5)
    count = len(problems)
    our_answer = [(M, q, r.z, r.success) for (M, q), r in zip(problems, ours(), strict=True)]
    peer_answer = None
    if peer_solve is not None:
        peer_answer = [
            (M, q, r.z, r.success)  # type: ignore[attr-defined]
            for (M, q), r in zip(problems, peer(), strict=True)
        ]
    return t_ours / count, t_peer / count, our_answer, peer_answer


def _agree_unique(a: object, b: object) -> bool:
    """Both certified and equal (P-matrix: the solution is unique)."""
    for (M, q, z1, ok1), (_, _, z2, ok2) in zip(a, b, strict=True):  # type: ignore[call-overload]
        if not (_certified(M, q, z1, ok1) and _certified(M, q, z2, ok2)):
            return False
        if not np.allclose(z1, z2, atol=1e-8 * max(1.0, float(np.abs(z1).max()))):
            return False
    return True


def _agree_certified(a: object, b: object) -> bool:
    """Both answers are certified solutions (a resting stack's impulses are not unique)."""
    return all(
        _certified(M, q, z1, ok1) and _certified(M, q, z2, ok2)
        for (M, q, z1, ok1), (_, _, z2, ok2) in zip(a, b, strict=True)  # type: ignore[call-overload]
    )


def _side(kind: str, size: int, quick: bool, peer: bool) -> Callable[[], Measurement]:
    def run() -> Measurement:
        if peer:
            _quantecon()  # raises PeerMissing
        t_ours, t_peer, a, b = _measure(kind, size, quick)
        return Measurement(1e6 * (t_peer if peer else t_ours), b if peer else a)

    return run


def _geomean_side(kind: str, sizes: tuple[int, ...], quick: bool, peer: bool):  # type: ignore[no-untyped-def]
    def run() -> Measurement:
        if peer:
            _quantecon()
        times = [_measure(kind, s, quick)[1 if peer else 0] for s in sizes]
        return Measurement(1e6 * math.exp(sum(math.log(t) for t in times) / len(times)))

    return run


def _solved_counts(quick: bool) -> tuple[int, int, int]:
    module = _st_test_module()
    seeds = list(range(60 if quick else 300))
    if module.QUANTECON_FAILS_SEED not in seeds:
        seeds.append(module.QUANTECON_FAILS_SEED)
    ours = peer = 0
    peer_solve = _quantecon()
    peer_fails_seed = False
    for seed in seeds:
        M, q = module.random_stewart_trinkle_lcp(seed)
        r = lcp.solve(M, q)
        ours += _certified(M, q, r.z, r.success)
        p = peer_solve(M, q)
        ok = _certified(M, q, p.z, p.success)  # type: ignore[attr-defined]
        peer += ok
        if seed == module.QUANTECON_FAILS_SEED:
            peer_fails_seed = not ok
    return ours, peer, int(peer_fails_seed)


def workloads(quick: bool) -> list[Workload]:
    """The LCP rows of the benchmark table (see the module docstring)."""
    rows: list[Workload] = []
    for n in P_SIZES:
        rows.append(
            Workload(
                group="lcp",
                name=f"solve, random P-matrix n = {n}",
                unit="us/call",
                ours=_side("p", n, quick, False),
                peer_name="quantecon lcp_lemke",
                peer=_side("p", n, quick, True),
                agree=_agree_unique,
            )
        )
    rows.append(
        Workload(
            group="lcp",
            name="solve, random P-matrix, geometric mean n = 8..80",
            unit="us/call",
            ours=_geomean_side("p", P_SIZES, quick, False),
            peer_name="quantecon lcp_lemke",
            peer=_geomean_side("p", P_SIZES, quick, True),
            target=1.0,
        )
    )
    for k in STACKS:
        rows.append(
            Workload(
                group="lcp",
                name=f"solve, Stewart-Trinkle resting stack k = {k} (n = {8 * k})",
                unit="us/call",
                ours=_side("stack", k, quick, False),
                peer_name="quantecon lcp_lemke",
                peer=_side("stack", k, quick, True),
                agree=_agree_certified,
            )
        )
    rows.append(
        Workload(
            group="lcp",
            name="solve, resting stacks, geometric mean k = 1..20",
            unit="us/call",
            ours=_geomean_side("stack", STACKS, quick, False),
            peer_name="quantecon lcp_lemke",
            peer=_geomean_side("stack", STACKS, quick, True),
            target=1.0,
        )
    )

    @cache
    def counts() -> tuple[int, int, int]:
        return _solved_counts(quick)

    def peer_count() -> Measurement:
        _, peer, fails = counts()
        return Measurement(float(peer), fails)

    rows.append(
        Workload(
            group="lcp",
            name="random 32-variable Stewart-Trinkle LCPs solved (certified)",
            unit="problems",
            ours=lambda: Measurement(float(counts()[0])),
            peer_name="quantecon lcp_lemke",
            peer=peer_count,
            higher_is_better=True,
            note="includes the seed of tests/lcp/test_lcp_stewart_trinkle.py that quantecon fails",
        )
    )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else "")
    parser.add_argument("--quick", action="store_true", help="fewer problems, shorter timing")
    args = parser.parse_args()
    print(f"{'workload':58s} {'ours':>10s} {'quantecon':>10s} {'ratio':>7s}  agree")
    for w in workloads(args.quick):
        ours = w.ours()
        try:
            peer = w.peer() if w.peer is not None else None
        except PeerMissing as missing:
            print(f"{w.name:58s} {ours.value:10.2f} {'-':>10s} {'-':>7s}  ({missing})")
            continue
        if peer is None:
            print(f"{w.name:58s} {ours.value:10.2f}")
            continue
        ratio = speed_ratio(ours.value, peer.value, w.higher_is_better)
        agree = "" if w.agree is None else ("yes" if w.agree(ours.answer, peer.answer) else "NO")
        print(f"{w.name:58s} {ours.value:10.2f} {peer.value:10.2f} {ratio:7.2f}  {agree}")
    print("(us/call per solve; ratio = contactmech's speed over quantecon's, > 1: faster)")


if __name__ == "__main__":
    main()
