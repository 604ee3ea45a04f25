"""``contactmech learn-grasp DATASET.parquet --out MODEL``: learn robust force closure.

Reads a parallel-jaw grasp dataset (``contactmech grasp-dataset``), labels every grasp with
robust force closure and trains a classifier on its local geometry
(:mod:`contactmech.grasp.learned`), holding out ``--holdout-objects`` (object names; default
the last quarter of the table's objects) to report ROC AUC and accuracy on objects it never
saw, next to the ROC AUC of the nominal Ferrari-Canny ε and the majority-label accuracy.
Writes the model with joblib to ``--out`` (rank with it: ``plan-grasp --metric
learned:MODEL``; a joblib file is a pickle: load only models you trust). ``--json`` prints
the summary as JSON. Exit 1, writing nothing, when the training rows have one label only.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from contactmech.cli._common import dump_json, ensure_parent, warn_user
from contactmech.errors import InputError, MissingExtraError

__all__ = ["COMMAND", "register", "run"]

#: The command name (the module's name has an underscore).
COMMAND = "learn-grasp"


def register(subparsers: Any) -> None:
    from contactmech.grasp.learned import LABEL_SAMPLES

    parser = subparsers.add_parser(
        COMMAND,
        help="train a classifier of robust force closure on a grasp dataset",
        description="Label a parallel-jaw grasp dataset (Parquet, from grasp-dataset) with "
        "robust force closure, train a classifier on the grasps' local geometry and report "
        "ROC AUC and accuracy on held-out objects. Needs scikit-learn (the 'envs' extra) and "
        "pyarrow (the 'datasets' extra).",
    )
    parser.add_argument("dataset", metavar="DATASET", help="grasp dataset (.parquet)")
    parser.add_argument("--out", metavar="MODEL", required=True, help="model file to write")
    parser.add_argument(
        "--holdout-objects",
        metavar="NAME",
        nargs="+",
        default=None,
        help="objects to evaluate on (default: the last quarter of the table's objects)",
    )
    parser.add_argument(
        "--samples",
        type=int,
        default=LABEL_SAMPLES,
        help=f"perturbed copies per grasp of the label (default {LABEL_SAMPLES})",
    )
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.set_defaults(run=run)


def read_dataset(path: str) -> Any:
    """The Parquet table at ``path`` (a missing file or pyarrow is an error)."""
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise MissingExtraError("pyarrow", "datasets", "reading grasp datasets") from None
    p = Path(path)
    if not p.is_file():
        raise InputError("dataset", str(p), "no such file")
    try:
        return pq.read_table(p)
    except Exception as exc:  # pyarrow's errors for a file that is not Parquet
        raise InputError("dataset", str(p), f"is not a Parquet table ({exc})") from None


def run(args: argparse.Namespace) -> int:
    from contactmech.grasp.learned import table_arrays, train_grasp_model

    out = ensure_parent(args.out)
    arrays = table_arrays(read_dataset(args.dataset))
    result = train_grasp_model(arrays, args.holdout_objects, args.samples, args.seed)
    summary = result.to_dict()
    if result.model is None:
        if args.json:
            dump_json(summary)
        warn_user(COMMAND, result.message)
        return 1
    result.model.save(out)
    summary["out"] = str(out)
    if args.json:
        dump_json(summary)
        return 0

    def auc(x: float | None) -> str:
        return "undefined (one label)" if x is None else f"{x:.3f}"

    print(
        f"{result.message}; robust force closure in {result.positive_rate[0]:.0%} (train), "
        f"{result.positive_rate[1]:.0%} (held out)\n"
        f"held-out ROC AUC {auc(result.roc_auc)} (nominal Ferrari-Canny: "
        f"{auc(result.ferrari_canny_auc)}), accuracy {result.accuracy:.3f} "
        f"(majority label: {result.majority:.3f})\nwrote {out}"
    )
    return 0
