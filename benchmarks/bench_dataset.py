"""Grasp datasets on 1 and 2 Dask workers: ``python -m benchmarks.bench_dataset [--quick]``.

Grasps per second of :func:`contactmech.grasp.dataset.grasp_dataset` on the four
shipped objects (box, L-shape, can, mug; parallel jaw, mu = 0.5), on a local cluster of two
single-threaded worker processes against one, and one worker against Dask's synchronous
scheduler in this process (the cost of shipping chunks to a worker). The clusters are started
and warmed up (imports, numba caches) before the clock (their start-up, about 1-2 s, is not a
rate); each side is the best of two runs. The answers agree when the tables are equal
(``pyarrow.Table.equals``): the table does not depend on the workers.
"""

from __future__ import annotations

import logging
import time
from importlib import resources
from typing import Any

from benchmarks.workload import Measurement, PeerMissing, Workload, standalone_main

__all__ = ["main", "workloads"]

OBJECTS = ("box", "l_shape", "cylinder", "mug")


def _paths() -> list[str]:
    root = resources.files("contactmech") / "examples"
    return [str(root / f"object_{name}.yaml") for name in OBJECTS]


def _rate(grasps: int, scheduler: str, chunk: int) -> Measurement:
    from contactmech.grasp.dataset import grasp_dataset

    best, table = float("inf"), None
    for _ in range(2):
        start = time.perf_counter()
        table = grasp_dataset(
            _paths(),
            grasps_per_object=grasps,
            chunk_size=chunk,
            seed=0,
            scheduler=scheduler,
            progress=False,
        )
        best = min(best, time.perf_counter() - start)
    assert table is not None
    return Measurement(table.num_rows / best, table)


def _on_cluster(workers: int, grasps: int, chunk: int) -> Measurement:
    try:
        import distributed
    except ImportError:
        raise PeerMissing("distributed") from None
    from contactmech.grasp.dataset import _local_cluster

    cluster = _local_cluster(distributed, workers)
    try:
        logging.getLogger("distributed").setLevel(logging.ERROR)
        _rate(4 * workers, cluster.scheduler_address, 2)  # warm-up: imports, numba caches
        return _rate(grasps, cluster.scheduler_address, chunk)
    finally:
        cluster.close()


def _agree(a: object, b: object) -> bool:
    return bool(a is not None and b is not None and a.equals(b))  # type: ignore[attr-defined]


def workloads(quick: bool) -> list[Workload]:
    """2 workers against 1, and 1 worker against the synchronous scheduler."""
    grasps = 200 if quick else 1000
    chunk = 50
    note = f"{len(OBJECTS)} shipped objects x {grasps} grasps, chunks of {chunk}"

    def one() -> Measurement:
        return _on_cluster(1, grasps, chunk)

    def two() -> Measurement:
        return _on_cluster(2, grasps, chunk)

    def synchronous() -> Measurement:
        _rate(4, "synchronous", 2)  # warm-up, as the workers'
        return _rate(grasps, "synchronous", chunk)

    rows: list[dict[str, Any]] = [
        dict(name="grasp-dataset, 2 workers vs 1", ours=two, peer_name="1 worker", peer=one),
        dict(
            name="grasp-dataset, 1 worker vs in-process",
            ours=one,
            peer_name="synchronous scheduler",
            peer=synchronous,
        ),
    ]
    return [
        Workload(
            group="dataset",
            unit="grasps/s",
            higher_is_better=True,
            agree=_agree,
            note=note,
            **row,
        )
        for row in rows
    ]


def main() -> None:
    standalone_main(__doc__, workloads, "fewer grasps", value_digits=0, ratio_digits=2)


if __name__ == "__main__":
    main()
