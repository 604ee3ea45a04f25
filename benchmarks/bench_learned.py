"""The learned grasp quality against the analytic metrics: speed and ranking.

A model (:mod:`contactmech.grasp.learned`) is trained on the parallel-jaw grasps of four
polygons (box, hexagon, triangle, L) and evaluated on two held-out ones (a wide box, a
pentagon), grasps sampled with ``grasp_dataset`` (seed 1, μ = 0.5, opening 9 cm).

Speed (``workloads``, group ``learned``): grasps scored per second by the model (features and
``predict_proba``, one thread) against the analytic L1 Ferrari-Canny ε of the same grasps
(``ferrari_canny_batch``, the compiled planar path), both from points and normals; they
"agree" when the model's and ε's best grasp are both robust (the label).

Ranking (``fidelity``, group ``learned``): the held-out ROC AUC of each score for the label,
robust force closure (all of 20 perturbed copies in closure): the model, ε, σ_min and the
force-closure LP's margin ``d*``. ``--quick`` samples fewer grasps.
"""

from __future__ import annotations

import math
import time
from functools import cache
from typing import Any

import numpy as np

from benchmarks.workload import FidelityCheck, Measurement, Workload

__all__ = ["fidelity", "workloads"]

HELD_OUT = ("wide", "pentagon")


def _objects() -> list[Any]:
    from contactmech.grasp.objects import box_object, polygon_object

    def regular(k: int, name: str) -> Any:
        pts = [
            [0.03 * math.cos(2 * math.pi * i / k), 0.03 * math.sin(2 * math.pi * i / k)]
            for i in range(k)
        ]
        return polygon_object(pts, name=name)

    return [
        box_object(0.1, 0.06, name="box"),
        regular(6, "hexagon"),
        polygon_object([[0, 0], [0.06, 0], [0.01, 0.05]], name="triangle"),
        polygon_object(
            [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]], name="l"
        ),
        box_object(0.07, 0.03, name="wide"),
        regular(5, "pentagon"),
    ]


@cache
def _study(quick: bool) -> dict[str, Any]:
    from contactmech.grasp.dataset import grasp_dataset
    from contactmech.grasp.learned import robust_closure_labels, table_arrays, train_grasp_model

    table = grasp_dataset(
        _objects(),
        grasps_per_object=60 if quick else 300,
        seed=1,
        max_width=0.09,
        scheduler="synchronous",
        progress=False,
    )
    arrays = table_arrays(table)
    result = train_grasp_model(arrays, HELD_OUT)
    test = np.isin(arrays["object"], HELD_OUT)
    held = {k: v[test] for k, v in arrays.items()}
    labels = robust_closure_labels(
        held["points"], held["normals"], held["mu"], held["length"], dim=held["dim"]
    )
    columns = {
        c: np.asarray(table.column(c).to_numpy(), dtype=float)[test]
        for c in ("ferrari_canny", "min_singular", "d_star")
    }
    return {"result": result, "held": held, "labels": labels, "columns": columns}


def _learned(quick: bool):  # type: ignore[no-untyped-def]
    def measure() -> Measurement:
        s = _study(quick)
        h = s["held"]
        p, n = h["points"][:, :, :2], h["normals"][:, :, :2]
        start = time.perf_counter()
        score = s["result"].model.score(p, n, h["mu"], h["length"])
        rate = len(score) / (time.perf_counter() - start)
        return Measurement(rate, bool(s["labels"][int(np.argmax(score))]))

    return measure


def _epsilon(quick: bool):  # type: ignore[no-untyped-def]
    def measure() -> Measurement:
        from contactmech.grasp.quality_batch import ferrari_canny_batch

        s = _study(quick)
        h = s["held"]
        p, n = h["points"][:, :, :2], h["normals"][:, :, :2]
        centre = p.reshape(-1, 2).mean(axis=0)
        start = time.perf_counter()
        eps = ferrari_canny_batch(p, n, 0.5, center=centre).epsilon
        rate = len(eps) / (time.perf_counter() - start)
        return Measurement(rate, bool(s["labels"][int(np.argmax(eps))]))

    return measure


def workloads(quick: bool) -> list[Workload]:
    """Grasps scored per second: the learned model against Ferrari-Canny ε."""
    return [
        Workload(
            group="learned",
            name="score held-out grasps: learned model vs L1 Ferrari-Canny",
            unit="grasps/s",
            ours=_learned(quick),
            peer_name="ferrari_canny_batch (analytic)",
            peer=_epsilon(quick),
            higher_is_better=True,
            agree=lambda a, b: bool(a) and bool(b),
            note="agree: both scores' best grasp is in robust force closure",
        )
    ]


def _auc(quick: bool, which: str):  # type: ignore[no-untyped-def]
    def measure() -> dict[str, float]:
        from sklearn.metrics import roc_auc_score

        s = _study(quick)
        if which == "learned":
            return {"held-out ROC AUC (robust closure)": float(s["result"].roc_auc)}
        score = s["columns"][which]
        return {"held-out ROC AUC (robust closure)": float(roc_auc_score(s["labels"], score))}

    return measure


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Held-out ROC AUC of each score for robust force closure."""
    scenario = "grasps of a wide box and a pentagon (held out)"
    return [
        FidelityCheck(scenario, "learned model", _auc(quick, "learned"), group="learned"),
        FidelityCheck(scenario, "Ferrari-Canny eps", _auc(quick, "ferrari_canny"), group="learned"),
        FidelityCheck(scenario, "sigma_min", _auc(quick, "min_singular"), group="learned"),
        FidelityCheck(scenario, "d* (closure LP)", _auc(quick, "d_star"), group="learned"),
    ]
