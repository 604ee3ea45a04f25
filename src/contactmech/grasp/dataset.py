"""Grasp datasets (after Dex-Net, Mahler et al. 2017): sample and score grasps of many objects with
Dask into one pyarrow table.

Work is cut into *chunks*: object ``i``'s ``grasps_per_object`` grasps are split into chunks
of ``chunk_size`` (the last one shorter), and chunk ``j`` of object ``i`` draws every random
number from its own generator, seeded by
``numpy.random.SeedSequence(seed, spawn_key=(i, j))`` (the ``(i, j)``-th child of the master
seed, as :meth:`~numpy.random.SeedSequence.spawn` would name it, keyed by the chunk and not
by the worker that runs it). A chunk is a pure function of the object, ``(seed, i, j)`` and
the sampling options, so the table is the same whatever the number of workers, the
scheduler, or the order in which chunks finish; rows are sorted by ``(object_index, chunk,
grasp)``.

Each chunk samples with the samplers of :mod:`contactmech.grasp.synthesis`
(:func:`~contactmech.grasp.synthesis.sample_antipodal_grasps`: a parallel jaw, rays drawn
inside the friction cone, missed rays redrawn until the chunk has its grasps or
:data:`ATTEMPTS` times its size of rays were cast; or
:func:`~contactmech.grasp.synthesis.sample_point_grasps`: ``contacts`` hard points) and scores
every grasp, in force closure or not, with the batch metrics: force closure and ``d_star``
from :func:`~contactmech.grasp.batch.force_closure_batch`, the L1 Ferrari-Canny ``epsilon``
from :func:`~contactmech.grasp.quality_batch.ferrari_canny_batch`, and the singular values of
``D G`` (Li & Sastry 1988) from one batched SVD (:func:`singular_values_batch`), all with the
conventions of :func:`~contactmech.grasp.synthesis.score_grasps`: torques about the object's
centroid, ``lambda = 1 / L``, 8 cone edges, unit normal edge components; on a solid the
parallel jaw's fingers are soft contacts with torsion
``PAD_TORSION * mu * PAD_RADIUS`` (:mod:`~contactmech.grasp.synthesis`).

Execution: the schedulers of :mod:`contactmech.parallel` (``scheduler``: None for a local
cluster of ``workers`` processes, ``"synchronous"``, or a scheduler's address).

The columns are listed in :data:`COLUMNS` (and in ``docs/file-formats.md``). Dask,
distributed and pyarrow are the ``datasets`` extra (``pip install 'contactmech[datasets]'``);
they are imported when a dataset is made, and their absence is a :class:`MissingExtraError`.

>>> from contactmech.grasp.objects import box_object
>>> table = grasp_dataset([box_object(0.1, 0.06)], grasps_per_object=4, seed=1,
...                       scheduler="synchronous", progress=False)
>>> table.num_rows, table.column("grasp").to_pylist()
(4, [0, 1, 2, 3])
"""

from __future__ import annotations

import io
import json
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import ContactMechError, InputError, MissingExtraError
from contactmech.grasp.batch import force_closure_batch
from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.objects import GraspObject
from contactmech.grasp.quality_batch import BATCH_QUALITY_STATUSES, ferrari_canny_batch
from contactmech.grasp.solids import Solid
from contactmech.grasp.synthesis import (
    GRIPPERS,
    antipodal_mask,
    check_grasp_sizes,
    pad_torsion,
    sample_antipodal_grasps,
    sample_point_grasps,
)
from contactmech.parallel import CONNECT_TIMEOUT, EXTRA, check_scheduler, require, run_tasks
from contactmech.progress import Progress
from contactmech.validation import nonnegative_float, positive_float, positive_int

__all__ = [
    "ATTEMPTS",
    "COLUMNS",
    "CONNECT_TIMEOUT",
    "DEFAULT_CHUNK_SIZE",
    "EXTRA",
    "MAX_GRASPS_PER_OBJECT",
    "DatasetSpec",
    "MissingExtraError",
    "chunk_rows",
    "chunk_seed",
    "grasp_dataset",
    "singular_values_batch",
]

#: Grasps per chunk unless ``chunk_size`` says otherwise (a chunk is one Dask task).
DEFAULT_CHUNK_SIZE = 100
#: A parallel-jaw chunk casts at most this many times its size of rays.
ATTEMPTS = 20
#: The table's columns, in order (see ``docs/file-formats.md`` for their meaning).
COLUMNS = (
    "object_index",
    "object",
    "object_path",
    "gripper",
    "seed",
    "chunk",
    "grasp",
    "mu",
    "points",
    "normals",
    "width",
    "force_closure",
    "antipodal",
    "ferrari_canny",
    "ferrari_canny_status",
    "min_singular",
    "isotropy",
    "wrench_ellipsoid_volume",
    "d_star",
    "torque_scale",
)

GraspBody = GraspObject | Solid | MeshSolid
_FLOAT_METRICS = (
    "ferrari_canny",
    "min_singular",
    "isotropy",
    "wrench_ellipsoid_volume",
    "d_star",
    "torque_scale",
)


def _require(module: str) -> Any:
    return require(module, "grasp datasets")


@dataclass(frozen=True)
class DatasetSpec:
    """The sampling options every chunk shares (validated by :func:`grasp_dataset`)."""

    gripper: str
    contacts: int
    mu: float
    max_width: float | None
    seed: int
    chunk_size: int


def chunk_seed(seed: int, object_index: int, chunk: int) -> np.random.SeedSequence:
    """The seed sequence of chunk ``chunk`` of object ``object_index``: the child of
    ``SeedSequence(seed)`` with spawn key ``(object_index, chunk)``."""
    return np.random.SeedSequence(seed, spawn_key=(object_index, chunk))


def singular_values_batch(
    points: Any, normals: Any, center: Any, torsional: bool = False
) -> np.ndarray:
    """Singular values of ``D G`` of ``B`` grasps, descending, ``(B, w)``.

    ``points``, ``normals``: ``(B, K, d)``; ``center``: ``(d,)``. Every contact contributes its
    contact-frame columns ``(f, r x f)`` for ``f`` its normal and tangents (hard contacts; a
    soft one, ``torsional``, adds its torsional moment ``(0, n)``), ``r = p - center``, torque
    rows times ``lambda = 1 / L`` (``L`` the largest ``|r|``), as
    :func:`~contactmech.grasp.quality.min_singular_value`. ``D G (D G)^T`` sums ``f f^T``
    over each contact's tangent plane, so any orthonormal tangent basis gives the same
    singular values; zeros are appended when ``G`` has fewer columns than rows.
    """
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    r = p - np.asarray(center, dtype=float)
    length = np.linalg.norm(r, axis=2).max(axis=1) if p.shape[0] else np.zeros(0)
    lam = 1.0 / np.where(length > 0, length, 1.0)
    if p.shape[2] == 2:
        t = np.stack([-n[..., 1], n[..., 0]], axis=-1)
        cols = [
            np.concatenate([f, (r[..., 0] * f[..., 1] - r[..., 1] * f[..., 0])[..., None]], -1)
            for f in (n, t)
        ]
        w = 3
    else:
        helper = np.eye(3)[np.argmin(np.abs(n), axis=2)]
        t1 = np.cross(n, helper)
        t1 /= np.linalg.norm(t1, axis=2, keepdims=True)
        t2 = np.cross(n, t1)
        cols = [np.concatenate([f, np.cross(r, f)], -1) for f in (n, t1, t2)]
        if torsional:
            cols.append(np.concatenate([np.zeros_like(n), n], -1))
        w = 6
    G = np.concatenate(cols, axis=1)  # (B, columns, w)
    G[..., p.shape[2] :] *= lam[:, None, None]  # the torque rows
    if G.shape[0] == 0:
        return np.zeros((0, w))
    s = np.linalg.svd(G, compute_uv=False)
    if s.shape[1] < w:
        s = np.concatenate([s, np.zeros((s.shape[0], w - s.shape[1]))], axis=1)
    return np.asarray(s)


def _sample(
    obj: GraspBody, spec: DatasetSpec, count: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if spec.gripper == "points":
        p, n = sample_point_grasps(obj, count, spec.contacts, rng)
        diff = p[:, :, None, :] - p[:, None, :, :]
        return p, n, np.linalg.norm(diff, axis=3).max(axis=(1, 2))
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    have, cast = 0, 0
    while have < count and cast < ATTEMPTS * count:
        draw = min(count - have, ATTEMPTS * count - cast)
        p, n, w = sample_antipodal_grasps(obj, draw, spec.mu, spec.max_width, rng)
        cast += draw
        parts.append((p, n, w))
        have += len(w)
    p = np.concatenate([x[0] for x in parts])[:count]
    n = np.concatenate([x[1] for x in parts])[:count]
    return p, n, np.concatenate([x[2] for x in parts])[:count]


def chunk_rows(
    obj: GraspBody, object_index: int, chunk: int, count: int, spec: DatasetSpec
) -> dict[str, np.ndarray]:
    """Sample and score chunk ``chunk`` (``count`` grasps) of object ``object_index``.

    A pure function of its arguments (the unit of work a Dask worker runs). Returns the
    per-grasp columns as arrays: ``points``, ``normals`` ``(M, K, d)``, the rest ``(M,)``,
    ``M <= count`` (fewer only when a parallel jaw's rays keep missing).
    """
    rng = np.random.default_rng(chunk_seed(spec.seed, object_index, chunk))
    p, n, width = _sample(obj, spec, count, rng)
    center = obj.centroid
    torsion = pad_torsion(obj.dim, spec.gripper, spec.mu)
    rows = len(width)
    out: dict[str, np.ndarray] = {"points": p + 0.0, "normals": n + 0.0, "width": width}
    out["grasp"] = chunk * spec.chunk_size + np.arange(rows)
    out["antipodal"] = (
        antipodal_mask(p, n, spec.mu) if spec.contacts == 2 else np.zeros(rows, dtype=bool)
    )
    if rows == 0:  # every ray missed: empty columns of the right types
        out["force_closure"] = np.zeros(0, dtype=bool)
        out["ferrari_canny_status"] = np.zeros(0, dtype=np.int8)
        for key in _FLOAT_METRICS:
            out[key] = np.zeros(0)
        return out
    model = "hard" if torsion is None else "soft"
    closure = force_closure_batch(
        p, n, spec.mu, model=model, torsion=torsion, center=center, progress=False
    )
    quality = ferrari_canny_batch(p, n, spec.mu, model=model, torsion=torsion, center=center)
    s = singular_values_batch(p, n, center, torsional=torsion is not None)
    w = s.shape[1]
    ball = math.pi ** (w / 2) / math.gamma(w / 2 + 1)
    out["force_closure"] = np.asarray(closure.closed, dtype=bool)
    out["d_star"] = np.asarray(closure.d_star, dtype=float)
    out["ferrari_canny"] = np.asarray(quality.epsilon, dtype=float)
    out["ferrari_canny_status"] = np.asarray(quality.status, dtype=np.int8)
    out["torque_scale"] = np.asarray(quality.torque_scale, dtype=float)
    out["min_singular"] = s[:, -1]
    top = s[:, 0]
    out["isotropy"] = np.divide(s[:, -1], top, out=np.zeros(rows), where=top > 0)
    out["wrench_ellipsoid_volume"] = ball * np.prod(s, axis=1)
    return out


def _task(
    bodies: Sequence[GraspBody], object_index: int, chunk: int, count: int, spec: DatasetSpec
) -> dict[str, np.ndarray]:
    """:func:`chunk_rows` as a Dask task: a ``RuntimeWarning`` is an error, as in the CLI's
    own process (no warning reaches a user from a worker), and a
    :class:`~contactmech.errors.ContactMechError` travels back as a plain one (an
    :class:`InputError` cannot be unpickled from its message alone)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            return chunk_rows(bodies[object_index], object_index, chunk, count, spec)
    except ContactMechError as exc:
        raise ContactMechError(f"object {object_index}, chunk {chunk}: {exc}") from None


def _load(item: Any, index: int) -> tuple[GraspBody, str | None]:
    if isinstance(item, (str, Path)):
        from contactmech.grasp.object_spec import load_object

        return load_object(item), str(item)
    if not hasattr(item, "sample_boundary") or not hasattr(item, "centroid"):
        raise InputError(f"objects[{index}]", item, "must be a grasp object or a file path")
    return item, None


def _spec(
    gripper: str,
    contacts: int | None,
    mu: float,
    max_width: float | None,
    seed: int,
    chunk_size: int,
) -> DatasetSpec:
    if gripper not in GRIPPERS:
        raise InputError("gripper", gripper, f"must be one of {', '.join(GRIPPERS)}")
    if gripper == "parallel-jaw":
        if contacts not in (None, 2):
            raise InputError("contacts", contacts, "a parallel-jaw gripper has 2 contacts")
        k = 2
        width = None if max_width is None else positive_float(max_width, "max_width")
    else:
        if max_width is not None:
            raise InputError("max_width", max_width, "is for the parallel-jaw gripper only")
        k = 3 if contacts is None else positive_int(contacts, "contacts")
        width = None
    chunk = positive_int(chunk_size, "chunk_size")
    check_grasp_sizes(chunk, k, 3, field="chunk_size")  # one chunk's memory, before any work
    return DatasetSpec(
        gripper=gripper,
        contacts=k,
        mu=nonnegative_float(mu, "mu"),
        max_width=width,
        seed=positive_int(seed, "seed", low=0),
        chunk_size=chunk,
    )


#: Most grasps per object :func:`grasp_dataset` samples (a typo must not run for days).
MAX_GRASPS_PER_OBJECT = 1_000_000


def grasp_dataset(
    objects: Sequence[Any],
    grasps_per_object: int = 100,
    gripper: str = "parallel-jaw",
    contacts: int | None = None,
    mu: float = 0.5,
    max_width: float | None = None,
    seed: int = 0,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    progress: bool = True,
    out: str | Path | None = None,
) -> Any:
    """Sample and score ``grasps_per_object`` grasps of every object; one ``pyarrow.Table``.

    ``objects``: grasp objects (:mod:`~contactmech.grasp.objects`, solids, meshes) or paths of
    grasp-object or mesh files. ``gripper``: ``"parallel-jaw"`` (``max_width`` its opening,
    default no limit) or ``"points"`` (``contacts`` hard points, default 3); ``mu``: finger
    friction. ``scheduler``, ``workers``: see the module (``workers`` only with the local
    cluster). ``progress``: a bar of objects done on stderr (when it is a terminal). ``out``:
    also write the table there as Parquet. The table (columns :data:`COLUMNS`, one row per
    grasp, sorted by object, chunk and grasp) is a function of the inputs and ``seed`` only.
    """
    if isinstance(objects, (str, Path)) or not isinstance(objects, Sequence) or not objects:
        raise InputError("objects", objects, "must be a non-empty list of objects or paths")
    count = positive_int(grasps_per_object, "grasps_per_object")
    if count > MAX_GRASPS_PER_OBJECT:
        raise InputError(
            "grasps_per_object",
            count,
            f"must be <= {MAX_GRASPS_PER_OBJECT:,} (checked before any work)",
        )
    spec = _spec(gripper, contacts, mu, max_width, seed, chunk_size)
    workers = check_scheduler(scheduler, workers)
    pa = _require("pyarrow")
    _require("dask")
    loaded = [_load(item, i) for i, item in enumerate(objects)]
    bodies = [body for body, _ in loaded]
    plan = [
        (i, j, min(spec.chunk_size, count - j * spec.chunk_size))
        for i in range(len(bodies))
        for j in range(-(-count // spec.chunk_size))
    ]
    quiet = None if progress else io.StringIO()  # not a terminal: the bar stays hidden
    with Progress(len(bodies), "grasp-dataset", stream=quiet) as bar:
        results = _compute(bodies, spec, plan, scheduler, workers, bar)
    table = _table(pa, loaded, spec, plan, results)
    if out is not None:
        _require("pyarrow.parquet").write_table(table, str(out))
    return table


def _compute(
    bodies: list[GraspBody],
    spec: DatasetSpec,
    plan: list[tuple[int, int, int]],
    scheduler: str | None,
    workers: int | None,
    bar: Progress,
) -> dict[tuple[int, int], dict[str, np.ndarray]]:
    left = [sum(1 for i, _, _ in plan if i == k) for k in range(len(bodies))]
    results: dict[tuple[int, int], dict[str, np.ndarray]] = {}

    def done(t: int, rows: dict[str, np.ndarray]) -> None:
        i, j, _ = plan[t]
        results[i, j] = rows
        left[i] -= 1
        if left[i] == 0:
            bar.update()

    tasks = [(i, j, n, spec) for i, j, n in plan]
    run_tasks(_task, tasks, done, scheduler, workers, shared=(bodies,))
    return results


def _nested(pa: Any, arrays: list[np.ndarray]) -> Any:
    """``list<list<double>>`` of rows ``(K, d)`` taken from ``(M, K, d)`` arrays."""
    values, inner, outer = [], [0], [0]
    for a in arrays:
        m, k, d = a.shape
        values.append(a.reshape(-1))
        inner.extend(inner[-1] + d * np.arange(1, m * k + 1))
        outer.extend(outer[-1] + k * np.arange(1, m + 1))
    flat = pa.array(np.concatenate(values) if values else np.zeros(0), type=pa.float64())
    points = pa.ListArray.from_arrays(pa.array(inner, type=pa.int32()), flat)
    return pa.ListArray.from_arrays(pa.array(outer, type=pa.int32()), points)


def _table(
    pa: Any,
    loaded: list[tuple[GraspBody, str | None]],
    spec: DatasetSpec,
    plan: list[tuple[int, int, int]],
    results: dict[tuple[int, int], dict[str, np.ndarray]],
) -> Any:
    parts = [(i, j, results[i, j]) for i, j, _ in sorted(plan)]
    sizes = np.array([len(r["width"]) for _, _, r in parts], dtype=np.int64)

    def col(key: str) -> np.ndarray:
        arrays = [r[key] for _, _, r in parts]
        return np.concatenate(arrays) if arrays else np.zeros(0)

    owner = np.repeat([i for i, _, _ in parts], sizes).astype(np.int32)
    names = [body.name for body, _ in loaded]
    paths = [path for _, path in loaded]
    status = [s.value for s in BATCH_QUALITY_STATUSES]
    rows = int(sizes.sum())
    data = {
        "object_index": pa.array(owner, type=pa.int32()),
        "object": pa.array([names[i] for i in owner], type=pa.string()),
        "object_path": pa.array([paths[i] for i in owner], type=pa.string()),
        "gripper": pa.array([spec.gripper] * rows, type=pa.string()),
        "seed": pa.array(np.full(rows, spec.seed, dtype=np.int64)),
        "chunk": pa.array(np.repeat([j for _, j, _ in parts], sizes).astype(np.int32)),
        "grasp": pa.array(col("grasp").astype(np.int32)),
        "mu": pa.array(np.full(rows, spec.mu)),
        "points": _nested(pa, [r["points"] for _, _, r in parts]),
        "normals": _nested(pa, [r["normals"] for _, _, r in parts]),
        "width": pa.array(col("width").astype(float)),
        "force_closure": pa.array(col("force_closure").astype(bool)),
        "antipodal": pa.array(
            col("antipodal").astype(bool), mask=np.full(rows, spec.contacts != 2)
        ),
        "ferrari_canny": pa.array(col("ferrari_canny").astype(float)),
        "ferrari_canny_status": pa.array(
            [status[int(c)] for c in col("ferrari_canny_status")], type=pa.string()
        ),
    }
    for key in _FLOAT_METRICS[1:]:
        data[key] = pa.array(col(key).astype(float))
    from contactmech import __version__

    meta = {
        "contactmech": __version__,
        "gripper": spec.gripper,
        "contacts": spec.contacts,
        "mu": spec.mu,
        "max_width": spec.max_width,
        "seed": spec.seed,
        "chunk_size": spec.chunk_size,
        "objects": [{"name": n, "path": p} for n, p in zip(names, paths)],
    }
    table = pa.table([data[c] for c in COLUMNS], names=list(COLUMNS))
    return table.replace_schema_metadata({"contactmech": json.dumps(meta)})
