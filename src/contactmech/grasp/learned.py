"""A learned grasp quality: a classifier of robust force closure from a grasp's local geometry.

Trained on the parallel-jaw grasp datasets of :mod:`~contactmech.grasp.dataset` (after
Dex-Net 2.0, Mahler et al. 2017, which learns robust success from grasp data; here from six
geometric features instead of images).

**Label.** Robust force closure: every one of ``samples`` (20) perturbed copies of the grasp
(:func:`~contactmech.grasp.robust.robust_quality`'s perturbations: points by 2 % of ``L``,
normals by 0.05 rad, ``mu`` by 0.05, ``L = 1 / torque_scale``) is in force closure, the
lower 5 % quantile of ``d_star`` being positive (with 20 copies that quantile is their
minimum). Force closure does not depend on the torques' reference point or scale (both are
invertible maps of the wrench space), so the label needs only the table's columns. The
fingers are hard point contacts on polygons and soft ones (torsion ``(2/3) mu 5 mm``, as the
dataset) on solids.

**Features** :data:`FEATURES` of a grasp with contacts ``p_1, p_2``, inward normals ``n_1,
n_2`` and ``u = (p_2 - p_1) / |p_2 - p_1|``: the angles ``α_1 = ∠(n_1, u)``, ``α_2 = ∠(n_2,
-u)`` between each normal and the closing line, as fractions of the friction angle
``atan μ`` (largest, smallest; Nguyen 1988: two contacts are in force closure when the line
lies inside both cones, fraction ``< 1``), the normals' ``n_1 · n_2``, ``μ``, the width over
``L`` and the worse cone margin ``atan μ - max α`` (rad). All are invariant to the object's
frame, and to its scale but for the width.

**Model.** scikit-learn's :class:`~sklearn.ensemble.HistGradientBoostingClassifier` (seeded),
evaluated on held-out *objects* (ROC AUC and accuracy), saved with joblib; fitted and
evaluated on one thread. A joblib file is a
pickle: loading one runs code from it, so load only models you made or trust.

>>> import numpy as np
>>> f = grasp_features(np.array([[[-1.0, 0.0], [1.0, 0.0]]]),
...                    np.array([[[1.0, 0.0], [-1.0, 0.0]]]), 0.5, np.array([1.0]))
>>> dict(zip(FEATURES, f[0].round(3).tolist()))["cos_normals"]
-1.0
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cone_models import ContactModel
from contactmech.contact import Contact
from contactmech.errors import InputError, MissingExtraError
from contactmech.grasp.model import Grasp
from contactmech.grasp.robust import DEFAULT_SIGMA_POSITION, robust_quality
from contactmech.grasp.synthesis import PAD_RADIUS, PAD_TORSION, GraspPlan
from contactmech.result import NOT_APPLICABLE, SolverResult, Status, TextEnum
from contactmech.validation import positive_int

__all__ = [
    "FEATURES",
    "LABEL_SAMPLES",
    "LearnMethod",
    "LearnStatus",
    "LearnedGraspModel",
    "TrainingResult",
    "grasp_features",
    "load_grasp_model",
    "rank_learned",
    "robust_closure_labels",
    "table_arrays",
    "train_grasp_model",
]

#: The feature names, in the columns' order of :func:`grasp_features`.
FEATURES = (
    "cone_fraction_max",
    "cone_fraction_min",
    "cos_normals",
    "mu",
    "width_over_length",
    "cone_margin",
)
#: Perturbed copies per grasp of the label.
LABEL_SAMPLES = 20
#: What a model file holds (the format's version, checked on loading).
FORMAT = "contactmech-learned-grasp-1"


def grasp_features(points: Any, normals: Any, mu: Any, length: Any) -> np.ndarray:
    """The features ``(B, 6)`` (:data:`FEATURES`, module docstring) of ``B`` two-contact
    grasps: ``points``, ``normals`` ``(B, 2, d)``, ``mu`` scalar or ``(B,)``, ``length``
    ``L`` ``(B,)`` (m)."""
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    if p.ndim != 3 or p.shape[1] != 2 or n.shape != p.shape:
        raise InputError("points", list(p.shape), "need (B, 2, d) points and normals")
    mu_b = np.broadcast_to(np.asarray(mu, dtype=float), p.shape[:1])
    d = p[:, 1] - p[:, 0]
    width = np.linalg.norm(d, axis=1)
    u = d / np.maximum(width, 1e-300)[:, None]
    a1 = np.arccos(np.clip(np.einsum("bi,bi->b", n[:, 0], u), -1.0, 1.0))
    a2 = np.arccos(np.clip(-np.einsum("bi,bi->b", n[:, 1], u), -1.0, 1.0))
    cone = np.arctan(mu_b)
    worst, best = np.maximum(a1, a2), np.minimum(a1, a2)
    scale = np.maximum(cone, 1e-3)  # a frictionless grasp: the angles over a milliradian
    return np.column_stack(
        [
            worst / scale,
            best / scale,
            np.einsum("bi,bi->b", n[:, 0], n[:, 1]),
            mu_b,
            width / np.asarray(length, dtype=float),
            cone - worst,
        ]
    )


def robust_closure_labels(
    points: Any,
    normals: Any,
    mu: Any,
    length: Any,
    samples: int = LABEL_SAMPLES,
    seed: int = 0,
    dim: Any = None,
) -> np.ndarray:
    """Robust force closure ``(B,)`` bool of two-contact grasps ``(B, 2, d)`` (module
    docstring): grasp ``b`` is perturbed with seed ``seed + b``; ``dim`` ``(B,)``: each
    grasp's dimension when planar rows are padded to ``d = 3`` (default: ``d``)."""
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    dims = np.broadcast_to(np.asarray(p.shape[2] if dim is None else dim, dtype=int), p.shape[:1])
    mu_b = np.broadcast_to(np.asarray(mu, dtype=float), p.shape[:1])
    lengths = np.broadcast_to(np.asarray(length, dtype=float), p.shape[:1])
    count = positive_int(samples, "samples")
    out = np.zeros(len(p), dtype=bool)
    for b in range(len(p)):
        m, k_dim = float(mu_b[b]), int(dims[b])
        if k_dim == 3:
            kw: dict[str, Any] = {
                "model": ContactModel.SOFT,
                "torsion": PAD_TORSION * m * PAD_RADIUS,
            }
        else:
            kw = {}
        pb, nb = p[b, :, :k_dim], n[b, :, :k_dim]
        contacts = tuple(Contact(pb[k], nb[k], mu=m, **kw) for k in range(2))
        grasp = Grasp(contacts, center=pb.mean(axis=0))
        rq = robust_quality(
            grasp,
            metric="d_star",
            samples=count,
            sigma_position=DEFAULT_SIGMA_POSITION * float(lengths[b]),
            seed=seed + b,
        )
        out[b] = rq.quantile > 0.0
    return out


def table_arrays(table: Any) -> dict[str, np.ndarray]:
    """The columns a model needs from a grasp-dataset table (a ``pyarrow.Table``):
    ``object`` ``(B,)`` str, ``dim`` ``(B,)`` (2 or 3), ``points``, ``normals`` ``(B, 2, 3)``
    (a planar row's ``z`` is 0: the features do not change), ``mu``, ``length`` ``(B,)``,
    ``ferrari_canny`` ``(B,)``. Refuses a table that is not a parallel-jaw
    dataset, naming the column."""
    names = set(table.column_names)
    for col in ("object", "gripper", "points", "normals", "mu", "torque_scale"):
        if col not in names:
            raise InputError("dataset", col, "is a missing column (not a grasp dataset?)")
    grippers = set(table.column("gripper").to_pylist())
    if grippers - {"parallel-jaw"}:
        raise InputError("gripper", sorted(grippers), "a learned quality needs parallel-jaw rows")
    if table.num_rows == 0:
        raise InputError("dataset", 0, "has no rows")
    raw_p, raw_n = table.column("points").to_pylist(), table.column("normals").to_pylist()
    dim = np.array([len(row[0]) for row in raw_p], dtype=int)
    points, normals = np.zeros((len(dim), 2, 3)), np.zeros((len(dim), 2, 3))
    for b, (rp, rn) in enumerate(zip(raw_p, raw_n, strict=True)):
        points[b, :, : dim[b]] = rp
        normals[b, :, : dim[b]] = rn
    return {
        "object": np.array(table.column("object").to_pylist(), dtype=object),
        "dim": dim,
        "points": points,
        "normals": normals,
        "mu": np.asarray(table.column("mu").to_numpy(), dtype=float),
        "length": 1.0 / np.asarray(table.column("torque_scale").to_numpy(), dtype=float),
        "ferrari_canny": np.asarray(table.column("ferrari_canny").to_numpy(), dtype=float),
    }


@dataclass(frozen=True)
class LearnedGraspModel:
    """A trained classifier and how it was made: ``classifier`` (scikit-learn),
    ``features`` (:data:`FEATURES`), ``settings`` (label samples, seed, training and
    held-out objects)."""

    classifier: Any
    features: tuple[str, ...]
    settings: dict[str, Any]

    def score(self, points: Any, normals: Any, mu: Any, length: Any) -> np.ndarray:
        """The predicted probability of robust force closure ``(B,)`` of two-contact grasps
        (arguments as :func:`grasp_features`)."""
        x = grasp_features(points, normals, mu, length)
        if len(x) == 0:
            return np.zeros(0)
        with _one_thread():
            proba = self.classifier.predict_proba(x)
        classes = list(self.classifier.classes_)
        return proba[:, classes.index(True)] if True in classes else np.zeros(len(x))

    def save(self, path: str | Path) -> Path:
        """Write the model with joblib (a pickle; see the module docstring)."""
        joblib = _joblib()
        p = Path(path)
        joblib.dump({"format": FORMAT, "model": self}, p)
        return p


def load_grasp_model(path: str | Path) -> LearnedGraspModel:
    """Read a model written by :meth:`LearnedGraspModel.save`. **Loading a joblib file runs
    code from it**: load only files you trust."""
    joblib = _joblib()
    p = Path(path)
    if not p.is_file():
        raise InputError("model", str(p), "no such file")
    try:
        data = joblib.load(p)
    except Exception as exc:  # any unpickling failure means a bad file
        raise InputError("model", str(p), f"is not a model file ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError("model", str(p), f"is not a {FORMAT} file")
    model = data["model"]
    if not isinstance(model, LearnedGraspModel):
        raise InputError("model", str(p), "holds no LearnedGraspModel")
    return model


class LearnStatus(Status):
    """How training ended: ``TRAINED`` (success: a classifier was fitted and evaluated) or
    ``ONE_CLASS`` (the training rows have one label only: nothing to learn)."""

    __answers__ = frozenset({"TRAINED"})

    TRAINED = "trained"
    ONE_CLASS = "one_class"


class LearnMethod(TextEnum):
    """Gradient-boosted trees on the geometric features."""

    HIST_GRADIENT_BOOSTING = "hist_gradient_boosting"


@dataclass(frozen=True, kw_only=True)
class TrainingResult(SolverResult):
    """``model`` (None unless trained); on the held-out objects' rows: ``roc_auc`` of the
    model's score and of the nominal Ferrari-Canny ε (None when the held-out rows have one
    label only), ``accuracy`` (threshold 0.5) and ``majority`` (always guessing the
    training rows' more common label); ``rows`` (train, test); ``positive_rate`` (train,
    test); ``train_objects``, ``holdout_objects``."""

    model: LearnedGraspModel | None
    roc_auc: float | None
    ferrari_canny_auc: float | None
    accuracy: float
    majority: float
    rows: tuple[int, int]
    positive_rate: tuple[float, float]
    train_objects: tuple[str, ...]
    holdout_objects: tuple[str, ...]
    status: LearnStatus
    message: str
    iterations: int = 0
    method: LearnMethod = LearnMethod.HIST_GRADIENT_BOOSTING
    residual: float = NOT_APPLICABLE
    tolerance: float = NOT_APPLICABLE

    def to_dict(self) -> dict[str, Any]:
        """JSON summary (no model)."""
        return {
            "status": self.status.value,
            "success": self.success,
            "message": self.message,
            "roc_auc": self.roc_auc,
            "ferrari_canny_auc": self.ferrari_canny_auc,
            "accuracy": self.accuracy,
            "majority_accuracy": self.majority,
            "rows": {"train": self.rows[0], "holdout": self.rows[1]},
            "positive_rate": {"train": self.positive_rate[0], "holdout": self.positive_rate[1]},
            "train_objects": list(self.train_objects),
            "holdout_objects": list(self.holdout_objects),
            "features": list(FEATURES),
        }


def train_grasp_model(
    arrays: dict[str, np.ndarray],
    holdout_objects: Sequence[str] | None = None,
    samples: int = LABEL_SAMPLES,
    seed: int = 0,
) -> TrainingResult:
    """Label, train and evaluate (module docstring) on :func:`table_arrays`' ``arrays``.

    ``holdout_objects``: the object names to evaluate on (default: the last quarter of the
    objects in the table's order, at least one); every other object trains."""
    from sklearn.ensemble import HistGradientBoostingClassifier
    from sklearn.metrics import roc_auc_score

    names = list(dict.fromkeys(arrays["object"].tolist()))
    if holdout_objects is None:
        held = names[len(names) - max(1, len(names) // 4) :]
    else:
        held = list(dict.fromkeys(holdout_objects))
        for name in held:
            if name not in names:
                raise InputError("holdout_objects", name, f"is not an object of the table {names}")
    train = [n for n in names if n not in held]
    if not train:
        raise InputError("holdout_objects", held, "leave no object to train on")
    y = robust_closure_labels(
        arrays["points"],
        arrays["normals"],
        arrays["mu"],
        arrays["length"],
        samples,
        seed,
        arrays["dim"],
    )
    x = grasp_features(arrays["points"], arrays["normals"], arrays["mu"], arrays["length"])
    test = np.isin(arrays["object"], held)
    rows = (int((~test).sum()), int(test.sum()))
    rates = (float(y[~test].mean()), float(y[test].mean()))
    common = bool(rates[0] >= 0.5)
    majority = float(np.mean(y[test] == common))
    settings = {"samples": samples, "seed": seed, "train_objects": train, "holdout_objects": held}

    def result(model: LearnedGraspModel | None, status: LearnStatus, **kw: Any) -> TrainingResult:
        return TrainingResult(
            model=model,
            rows=rows,
            positive_rate=rates,
            train_objects=tuple(train),
            holdout_objects=tuple(held),
            majority=majority,
            status=status,
            **kw,
        )

    if len(set(y[~test].tolist())) < 2:
        return result(
            None,
            LearnStatus.ONE_CLASS,
            roc_auc=None,
            ferrari_canny_auc=None,
            accuracy=majority,
            message="the training rows have one label only: nothing to learn",
        )
    clf = HistGradientBoostingClassifier(max_iter=200, learning_rate=0.1, random_state=seed)
    with _one_thread():
        clf.fit(x[~test], y[~test])
    model = LearnedGraspModel(clf, FEATURES, settings)
    p = model.score(
        arrays["points"][test], arrays["normals"][test], arrays["mu"][test], arrays["length"][test]
    )
    both = len(set(y[test].tolist())) == 2
    auc = float(roc_auc_score(y[test], p)) if both else None
    fc_auc = float(roc_auc_score(y[test], arrays["ferrari_canny"][test])) if both else None
    accuracy = float(np.mean((p >= 0.5) == y[test]))
    return result(
        model,
        LearnStatus.TRAINED,
        roc_auc=auc,
        ferrari_canny_auc=fc_auc,
        accuracy=accuracy,
        message=f"trained on {rows[0]} grasps of {len(train)} objects, "
        f"held out {rows[1]} of {len(held)}",
        iterations=int(clf.n_iter_),
    )


def rank_learned(plan: GraspPlan, model: LearnedGraspModel, top: int, name: str) -> GraspPlan:
    """Re-rank ``plan``'s grasps (two contacts) by ``model``'s score, best first, keep
    ``top``; each grasp's ``quality`` gains ``"learned"``; the plan's metric becomes
    ``name``. ``L`` is the largest centroid-to-contact distance, as in the datasets."""
    top = positive_int(top, "top")
    if not plan.grasps:
        return dataclasses.replace(plan, metric=name)
    if len(plan.grasps[0].points) != 2:
        raise InputError("metric", name, "a learned quality ranks two-contact grasps")
    points = np.array([g.points for g in plan.grasps])
    normals = np.array([g.normals for g in plan.grasps])
    centre = np.asarray(plan.object.centroid, dtype=float)
    length = np.linalg.norm(points - centre, axis=2).max(axis=1)
    score = model.score(points, normals, plan.mu, length)
    order = np.argsort(-score, kind="stable")[:top]
    grasps = tuple(
        dataclasses.replace(
            plan.grasps[i],
            rank=r + 1,
            quality={**plan.grasps[i].quality, "learned": float(score[i])},
        )
        for r, i in enumerate(order.tolist())
    )
    return dataclasses.replace(plan, metric=name, grasps=grasps)


def _one_thread() -> Any:
    """scikit-learn's OpenMP threads limited to one: these fits are small, and on a shared
    machine threads waiting for cores cost ten times the fit."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1)


def _joblib() -> Any:
    try:
        import joblib
    except ImportError:  # pragma: no cover - joblib comes with scikit-learn
        raise MissingExtraError("joblib", "envs", "learned grasp models") from None
    return joblib
