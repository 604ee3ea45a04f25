"""``contactmech grasp-dataset OBJECTS... --out TABLE.parquet``: a table of scored grasps.

Samples ``--grasps-per-object`` grasps of every object (grasp-object files or mesh files) and
scores them with :func:`contactmech.grasp.dataset.grasp_dataset`, on a local Dask cluster of
``--workers`` processes (default: the number of cores, at most one per chunk), on an existing
cluster (``--scheduler ADDRESS``) or in this process (``--scheduler synchronous``), and writes
one Parquet table. The same seed gives the same table whatever the workers. Prints a summary
(rows, objects, grasps per second); ``--json`` prints it as JSON; ``--plot FILE`` draws the
fraction in force closure and the spread of epsilon per object
(:func:`contactmech.viz.dataset.plot_grasp_dataset`). A progress bar of objects
done is shown on stderr when it is a terminal and ``--json`` is not given.
"""

from __future__ import annotations

import argparse
import time
import warnings
from typing import Any

from contactmech.cli._common import dump_json, ensure_parent, flag_names, use_agg_backend, warn_user
from contactmech.errors import InputError
from contactmech.grasp.synthesis import GRIPPERS

__all__ = ["COMMAND", "register", "run"]

#: The command name (the module's name has an underscore).
COMMAND = "grasp-dataset"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        COMMAND,
        help="sample and score grasps of many objects with Dask into one Parquet table",
        description="Sample and score grasps of many objects (grasp-object or mesh files) "
        "on a local Dask cluster, an existing one or in-process, and write one Parquet table "
        "with a row per grasp. Needs the 'datasets' extra (dask[distributed], pyarrow).",
    )
    parser.add_argument("objects", metavar="OBJECTS", nargs="+", help="object or mesh files")
    parser.add_argument("--out", metavar="TABLE", required=True, help="Parquet file to write")
    parser.add_argument(
        "--grasps-per-object",
        type=int,
        default=100,
        help="grasps per object (default 100, at most 1,000,000)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes (default: the number of cores, at most one per chunk)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="a running Dask scheduler (tcp://host:8786), or 'synchronous' (in-process)",
    )
    parser.add_argument("--seed", type=int, default=0, help="master random seed (default 0)")
    parser.add_argument("--gripper", choices=GRIPPERS, default="parallel-jaw")
    parser.add_argument(
        "--contacts", type=int, default=None, help="contacts per grasp (points gripper; default 3)"
    )
    parser.add_argument("--mu", type=float, default=0.5, help="finger friction (default 0.5)")
    parser.add_argument(
        "--max-width", type=float, default=None, help="parallel-jaw opening (default: no limit)"
    )
    parser.add_argument(
        "--chunk-size", type=int, default=None, help="grasps per Dask task (default 100)"
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--plot", metavar="FILE", help="draw force closure and quality per object into FILE (PNG)"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from contactmech.grasp.dataset import DEFAULT_CHUNK_SIZE, grasp_dataset

    if args.workers is not None and args.scheduler is not None:
        raise InputError("--workers", args.workers, "cannot be combined with --scheduler")
    out = ensure_parent(args.out)
    plot = None if args.plot is None else ensure_parent(args.plot)
    start = time.perf_counter()
    with (
        warnings.catch_warnings(record=True) as caught,
        flag_names(
            "grasps_per_object", "chunk_size", "contacts", "mu", "max_width", "workers", "seed"
        ),
    ):
        warnings.simplefilter("always", UserWarning)
        table = grasp_dataset(
            args.objects,
            grasps_per_object=args.grasps_per_object,
            gripper=args.gripper,
            contacts=args.contacts,
            mu=args.mu,
            max_width=args.max_width,
            seed=args.seed,
            scheduler=args.scheduler,
            workers=args.workers,
            chunk_size=DEFAULT_CHUNK_SIZE if args.chunk_size is None else args.chunk_size,
            progress=not args.json,
            out=out,
        )
    seconds = time.perf_counter() - start
    for w in caught:  # e.g. a mesh that is not watertight: one line each
        if issubclass(w.category, UserWarning) and w.filename.find("distributed") < 0:
            warn_user(COMMAND, str(w.message))
    rows = table.num_rows
    closed = sum(table.column("force_closure").to_pylist())
    summary = {
        "status": "completed",  # the table was written; a failure is an error (exit 1 or 2)
        "success": True,
        "out": str(out),
        "rows": rows,
        "objects": len(args.objects),
        "force_closure": closed,
        "seconds": seconds,
        "grasps_per_second": rows / seconds if seconds > 0 else None,
    }
    if plot is not None:
        use_agg_backend()
        from contactmech.viz.dataset import plot_grasp_dataset

        plot_grasp_dataset(table).savefig(plot, dpi=110)
        summary["plot"] = str(plot)
    if args.json:
        dump_json(summary)
    else:
        rate = summary["grasps_per_second"]
        print(
            f"wrote {out}: {rows} grasps of {len(args.objects)} objects "
            f"({closed} in force closure) in {seconds:.2f} s"
            + (f", {rate:.0f} grasps/s" if rate is not None else "")
        )
        if plot is not None:
            print(f"wrote {plot}")
    return 0
