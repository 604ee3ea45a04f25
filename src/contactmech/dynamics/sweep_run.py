"""``simulate_many``: one scene run many times over a sweep (:mod:`.sweep`) on Dask, one
Parquet row per run.

Each run is a task (:func:`run_row`): the scene with the run's parameters
(:func:`~.sweep.apply_parameters`), simulated, summarised. The schedulers are those of
:mod:`contactmech.parallel` (a local cluster of ``workers`` processes, the synchronous
scheduler, or the address of a running scheduler). Rows are written in run order, in row
groups of :data:`ROW_GROUP` runs as soon as a group is complete (the file grows while the
sweep runs), so the table, and every column of it except ``run_time``, is the same bit for
bit whatever the number of workers or the order in which runs finish. A run that fails
(an invalid parameter, an exception in the step) is a row with ``status = "error"`` and
its ``error`` text, not a crash. Progress (runs done) goes to stderr on a terminal.

Columns (:data:`FIXED_COLUMNS` after ``run``, then one per varied key, named by the key):
``run`` (int), ``status`` (``ok``; ``lcp_failed`` when a step's LCP failed or missed the
tolerance; ``error``), ``error`` (text or null), ``steps``, ``final_poses`` and
``final_twists`` (one list per body, in the scene's order: ``(B, 3)`` each in the plane, ``x,
y, theta`` and ``v_x, v_y, omega``; in a 3-D scene ``(B, 7)`` poses ``x, y, z, qw, qx, qy,
qz`` and ``(B, 6)`` twists ``v, omega`` in the world frame; null on error),
``max_penetration`` (m), ``lcp_failures``, ``lcp_failed_steps``, ``max_residual``
(the largest ``Trajectory.lcp_residuals``, NaN without), ``steps_over_tolerance``,
``nsgs_steps`` (steps NSGS answered), ``run_time`` (s, wall clock of the run). The schema
metadata ``contactmech`` holds the body names, the scene's ``dimension``, the sweep and the
seed (JSON). Planar and 3-D scenes take the same path: the scene rebuilds itself per run
(``replaced``) and :func:`~contactmech.dynamics.simulate.simulate` runs either.
"""

from __future__ import annotations

import io
import json
import math
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.dynamics.simulate import Scene, simulate
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.sweep import (
    SweepSpec,
    apply_parameters,
    check_keys_against,
    run_parameters,
    sweep_spec,
)
from contactmech.errors import InputError
from contactmech.parallel import check_scheduler, require, run_tasks
from contactmech.progress import Progress

__all__ = ["FIXED_COLUMNS", "ROW_GROUP", "run_row", "simulate_many"]

#: Runs per Parquet row group (rows are written in run order, one complete group at a time).
ROW_GROUP = 64
#: The columns every table has, in order, before the varied keys.
FIXED_COLUMNS = (
    "run",
    "status",
    "error",
    "steps",
    "final_poses",
    "final_twists",
    "max_penetration",
    "lcp_failures",
    "lcp_failed_steps",
    "max_residual",
    "steps_over_tolerance",
    "nsgs_steps",
    "run_time",
)
_PURPOSE = "simulation sweeps"


def run_row(scene: Scene | SpatialScene, run: int, params: dict[str, Any]) -> dict[str, Any]:
    """Simulate run ``run`` of a sweep (``scene`` with ``params``) and summarise it as a row
    (the columns of the module docstring). Any exception becomes an ``error`` row."""
    t0 = time.perf_counter()
    row: dict[str, Any] = {"run": run, **params}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # overlaps are in the messages; no worker output
            traj = simulate(apply_parameters(scene, params))
    except Exception as exc:  # a failing run is a row, whatever failed
        row.update(status="error", error=f"{type(exc).__name__}: {exc}")
        row["run_time"] = time.perf_counter() - t0
        return row
    failed = traj.lcp_failures > 0 or traj.steps_over_tolerance > 0
    row.update(
        status="lcp_failed" if failed else "ok",
        error=None,
        steps=traj.steps,
        final_poses=traj.poses[-1].tolist(),
        final_twists=traj.twists[-1].tolist(),
        max_penetration=float(traj.max_penetration),
        lcp_failures=int(traj.lcp_failures),
        lcp_failed_steps=int(traj.failed_steps),
        max_residual=float(traj.residual),
        steps_over_tolerance=traj.steps_over_tolerance,
        nsgs_steps=int(np.count_nonzero(traj.lcp_methods == "nsgs")),
        run_time=time.perf_counter() - t0,
    )
    return row


def _schema(pa: Any, spec: SweepSpec, names: list[str], seed: int, dimension: int) -> Any:
    nested = pa.list_(pa.list_(pa.float64()))
    fields = [
        ("run", pa.int64()),
        ("status", pa.string()),
        ("error", pa.string()),
        ("steps", pa.int64()),
        ("final_poses", nested),
        ("final_twists", nested),
        ("max_penetration", pa.float64()),
        ("lcp_failures", pa.int64()),
        ("lcp_failed_steps", pa.int64()),
        ("max_residual", pa.float64()),
        ("steps_over_tolerance", pa.int64()),
        ("nsgs_steps", pa.int64()),
        ("run_time", pa.float64()),
    ]
    for key, values in spec.grid:
        vector = isinstance(values[0], tuple)
        fields.append((key, pa.list_(pa.float64()) if vector else pa.float64()))
    fields += [(key, pa.float64()) for key, _, _ in spec.draws]
    meta = {
        "bodies": names,
        "dimension": dimension,
        "seed": seed,
        "samples": spec.samples,
        "grid": [[k, list(v)] for k, v in spec.grid],
        "draws": [[k, d, list(p)] for k, d, p in spec.draws],
    }
    return pa.schema(fields, metadata={"contactmech": json.dumps(meta)})


def _batch(pa: Any, schema: Any, rows: list[dict[str, Any]]) -> Any:
    cols = {}
    for f in schema:
        values = [r.get(f.name) for r in rows]
        if pa.types.is_integer(f.type):
            values = [0 if v is None else v for v in values]
        elif pa.types.is_floating(f.type):
            values = [math.nan if v is None else v for v in values]
        elif pa.types.is_list(f.type) and not pa.types.is_list(f.type.value_type):
            values = [None if v is None else list(v) for v in values]
        cols[f.name] = pa.array(values, type=f.type)
    return pa.RecordBatch.from_pydict(cols, schema=schema)


def simulate_many(
    scene: Scene | SpatialScene,
    sweep: Any,
    workers: int | None = None,
    scheduler: str | None = None,
    seed: int = 0,
    *,
    out: str | Path | None = None,
    progress: bool = True,
) -> Any:
    """Run ``scene`` once per run of ``sweep`` (a mapping, :func:`~.sweep.sweep_spec`, or a
    :class:`~.sweep.SweepSpec`) and return the ``pyarrow.Table`` of the runs (module
    docstring), also streamed to ``out`` (Parquet) when given. ``seed``: the master seed
    unless the sweep names one. ``workers``/``scheduler``: :mod:`contactmech.parallel`.

    >>> from contactmech.dynamics import Body, Shape, StaticGeometry
    >>> box = Body("box", Shape.box(0.2, 0.1), 1.0, [0, 0.05], velocity=[1, 0])
    >>> floor = StaticGeometry.halfplane([0, 0], [0, 1])
    >>> t = simulate_many(Scene((box,), (floor,), timestep=0.01, duration=0.05),
    ...                   {"vary": {"box.mu": [0.2, 0.5]}}, scheduler="synchronous")
    >>> t.column("box.mu").to_pylist(), t.column("status").to_pylist()
    ([0.2, 0.5], ['ok', 'ok'])
    """
    if not isinstance(scene, Scene | SpatialScene):
        raise InputError("scene", scene, "must be a Scene or a SpatialScene")
    spec = sweep if isinstance(sweep, SweepSpec) else sweep_spec(sweep, seed)
    check_keys_against(scene, spec)
    count = check_scheduler(scheduler, workers)
    pa = require("pyarrow", _PURPOSE)
    pq = require("pyarrow.parquet", _PURPOSE)
    require("dask", _PURPOSE)
    schema = _schema(pa, spec, [b.name for b in scene.bodies], spec.seed, scene.dimension)
    args = [(r, run_parameters(spec, r)) for r in range(spec.runs)]
    writer = pq.ParquetWriter(str(out), schema) if out is not None else None
    batches: list[Any] = []
    pending: dict[int, dict[str, Any]] = {}
    next_run = 0

    def flush() -> None:
        nonlocal next_run
        while next_run < spec.runs:
            stop = min(next_run + ROW_GROUP, spec.runs)
            if not all(r in pending for r in range(next_run, stop)):
                return
            batch = _batch(pa, schema, [pending.pop(r) for r in range(next_run, stop)])
            batches.append(batch)
            if writer is not None:
                writer.write_batch(batch)
            next_run = stop

    quiet = None if progress else io.StringIO()
    try:
        with Progress(spec.runs, "simulate --sweep", stream=quiet) as bar:

            def done(i: int, row: dict[str, Any]) -> None:
                pending[i] = row
                bar.update()
                flush()

            run_tasks(run_row, args, done, scheduler, count, shared=(scene,))
    finally:
        if writer is not None:
            writer.close()
    return pa.Table.from_batches(batches, schema=schema)
