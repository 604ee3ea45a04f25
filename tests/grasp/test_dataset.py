"""Grasp datasets: one table whatever the scheduler, seeded by chunk, and every
metric column equal to the per-grasp function (contactmech.grasp.quality) on the same contacts."""

from __future__ import annotations

import subprocess
import sys
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pa = pytest.importorskip("pyarrow")
pytest.importorskip("distributed")

from contactmech import Contact  # noqa: E402
from contactmech.cone_models import ContactModel  # noqa: E402
from contactmech.errors import InputError  # noqa: E402
from contactmech.files.object_file import load_object  # noqa: E402
from contactmech.grasp import dataset as ds  # noqa: E402
from contactmech.grasp.antipodal import is_antipodal  # noqa: E402
from contactmech.grasp.closure import force_closure  # noqa: E402
from contactmech.grasp.model import Grasp  # noqa: E402
from contactmech.grasp.objects import box_object, disk_object  # noqa: E402
from contactmech.grasp.quality import (  # noqa: E402
    ferrari_canny,
    isotropy,
    min_singular_value,
    wrench_ellipsoid_volume,
)
from contactmech.grasp.synthesis import PAD_RADIUS, PAD_TORSION  # noqa: E402

EXAMPLES = resources.files("contactmech") / "examples"
BOX, CAN, MUG = (str(EXAMPLES / f"object_{n}.yaml") for n in ("box", "cylinder", "mug"))
KW = dict(grasps_per_object=12, chunk_size=5, seed=7, progress=False)


def sync(objects=(BOX, CAN), **kw):
    return ds.grasp_dataset(list(objects), scheduler="synchronous", **{**KW, **kw})


@pytest.fixture(scope="module")
def table():
    return sync()


def test_a_two_worker_local_cluster_gives_the_synchronous_table(table):
    # 2 objects x 3 chunks on 2 worker processes that finish in any order
    cluster = ds.grasp_dataset([BOX, CAN], workers=2, **KW)
    assert cluster.equals(table) and table.num_rows == 24


def test_an_existing_cluster_by_address_gives_the_same_table(table):
    pytest.importorskip("distributed")
    from contactmech.parallel import local_cluster

    cluster = local_cluster(1)
    try:
        other = ds.grasp_dataset([BOX, CAN], scheduler=cluster.scheduler_address, **KW)
    finally:
        cluster.close()
    assert other.equals(table)


def test_same_seed_same_table_other_seed_other_table(table):
    assert sync().equals(table)
    other = sync(seed=8)
    assert other.num_rows == table.num_rows and not other.equals(table)
    assert other.column("points").to_pylist() != table.column("points").to_pylist()


def test_columns_order_and_shapes(table):
    assert tuple(table.column_names) == ds.COLUMNS
    rows = table.to_pylist()
    keys = [(r["object_index"], r["chunk"], r["grasp"]) for r in rows]
    assert keys == sorted(keys)
    assert [r["grasp"] for r in rows] == list(range(12)) * 2
    assert [r["chunk"] for r in rows[:12]] == [0] * 5 + [1] * 5 + [2] * 2
    assert {r["object"] for r in rows} == {"box", "can"}
    for r in rows:
        d = 2 if r["object"] == "box" else 3
        assert np.shape(r["points"]) == np.shape(r["normals"]) == (2, d)
        gap = np.linalg.norm(np.subtract(r["points"][1], r["points"][0]))
        assert r["width"] == pytest.approx(gap, rel=1e-12)
        assert r["gripper"] == "parallel-jaw" and r["seed"] == 7 and r["mu"] == 0.5


def test_each_chunk_is_its_own_seeded_task(table):
    # chunk (1, 2) alone, seeded by SeedSequence(7, spawn_key=(1, 2)), is the table's rows
    spec = ds._spec("parallel-jaw", None, 0.5, None, 7, 5)
    rows = ds.chunk_rows(load_object(CAN), 1, 2, 2, spec)
    part = table.slice(22)  # rows 22, 23: object 1, chunk 2
    assert part.column("chunk").to_pylist() == [2, 2]
    assert np.array_equal(np.array(part.column("points").to_pylist()), rows["points"])
    assert part.column("ferrari_canny").to_pylist() == rows["ferrari_canny"].tolist()
    assert ds.chunk_seed(7, 1, 2).spawn_key == (1, 2)


def _grasp(row, obj, soft: bool) -> Grasp:
    model = ContactModel.SOFT if soft else ContactModel.HARD
    torsion = PAD_TORSION * row["mu"] * PAD_RADIUS if soft else 0.0
    contacts = [
        Contact(p, n, mu=row["mu"], model=model, torsion=torsion)
        for p, n in zip(row["points"], row["normals"])
    ]
    return Grasp(contacts, center=obj.centroid)


@pytest.mark.parametrize(
    ("path", "gripper"),
    [(BOX, "parallel-jaw"), (MUG, "parallel-jaw"), (BOX, "points"), (CAN, "points")],
)
def test_metric_columns_equal_the_per_grasp_functions(path, gripper):
    table = sync([path], gripper=gripper, grasps_per_object=4, chunk_size=4)
    obj = load_object(path)
    soft = obj.dim == 3 and gripper == "parallel-jaw"
    for row in table.to_pylist():
        g = _grasp(row, obj, soft)
        fc, closure = ferrari_canny(g), force_closure(g)
        assert row["ferrari_canny"] == pytest.approx(fc.epsilon, rel=1e-9, abs=1e-12)
        assert row["ferrari_canny_status"] == fc.status.value
        assert row["torque_scale"] == pytest.approx(fc.torque_scale, rel=1e-12)
        assert row["min_singular"] == pytest.approx(min_singular_value(g), rel=1e-9, abs=1e-12)
        assert row["isotropy"] == pytest.approx(isotropy(g), rel=1e-9, abs=1e-12)
        vol = wrench_ellipsoid_volume(g)
        assert row["wrench_ellipsoid_volume"] == pytest.approx(vol, rel=1e-9, abs=1e-12)
        assert row["force_closure"] == closure.closed
        assert row["d_star"] == pytest.approx(closure.d_star, rel=1e-6, abs=1e-9)
        if gripper == "points":
            assert row["antipodal"] is None and len(row["points"]) == 3
        else:
            assert row["antipodal"] == is_antipodal(*g.contacts)


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**32), size=st.integers(1, 7), width=st.floats(0.065, 0.2))
def test_rows_per_object_widths_and_antipodal_implies_closure(seed, size, width):
    # box 0.1 x 0.06: every ray finds an exit, so each object gets all its grasps
    table = ds.grasp_dataset(
        [box_object(0.1, 0.06)],
        grasps_per_object=9,
        chunk_size=size,
        seed=seed,
        max_width=width,
        scheduler="synchronous",
        progress=False,
    )
    rows = table.to_pylist()
    assert [r["grasp"] for r in rows] == list(range(9))
    assert all(r["width"] <= width for r in rows)
    assert all(r["force_closure"] for r in rows if r["antipodal"])


def test_a_jaw_too_narrow_for_the_object_gives_no_rows():
    # on a disk of radius R every chord inside the cone (angle <= atan mu) is at least
    # 2 R cos(atan 0.5) = 0.0716 long
    table = sync([disk_object(0.04)], max_width=0.07)
    assert table.num_rows == 0 and tuple(table.column_names) == ds.COLUMNS


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        (dict(objects=[]), "objects"),
        (dict(objects=BOX), "objects"),
        (dict(objects=[42]), "objects[0]"),
        (dict(grasps_per_object=0), "grasps_per_object"),
        (dict(mu=-1.0), "mu"),
        (dict(mu=float("nan")), "mu"),
        (dict(gripper="tongs"), "gripper"),
        (dict(contacts=3), "contacts"),
        (dict(gripper="points", max_width=0.1), "max_width"),
        (dict(max_width=0.0), "max_width"),
        (dict(chunk_size=0), "chunk_size"),
        (dict(seed=-1), "seed"),
        (dict(workers=0), "workers"),
        (dict(workers=2, scheduler="synchronous"), "workers"),
        (dict(scheduler=""), "scheduler"),
    ],
)
def test_bad_input_names_the_field(kwargs, field):
    args = {"objects": [BOX], "progress": False, **kwargs}
    with pytest.raises(InputError) as err:
        ds.grasp_dataset(**args)
    assert err.value.field == field


def test_an_unreachable_scheduler_is_an_input_error(monkeypatch):
    import contactmech.parallel

    # the module that connects reads its own name (patching the re-export in ds waited 10 s)
    monkeypatch.setattr(contactmech.parallel, "CONNECT_TIMEOUT", 0.5)
    with pytest.raises(InputError, match="no Dask scheduler"):
        ds.grasp_dataset([BOX], scheduler="tcp://127.0.0.1:9", progress=False)


@pytest.mark.parametrize("module", ["pyarrow", "dask"])
def test_a_missing_extra_is_named(monkeypatch, module):
    monkeypatch.setitem(sys.modules, module, None)  # import raises ImportError
    with pytest.raises(ds.MissingExtraError, match=r"contactmech\[datasets\]"):
        sync([BOX])


def test_the_base_install_imports_without_the_extra():
    code = (
        "import sys\n"
        "for m in ('dask', 'distributed', 'pyarrow'): sys.modules[m] = None\n"
        "import contactmech, contactmech.grasp.dataset, contactmech.cli\n"
        "contactmech.cli.build_parser()\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, env=_env())


def _env() -> dict[str, str]:
    import os

    import contactmech

    root = os.path.dirname(os.path.dirname(contactmech.__file__))
    return {**os.environ, "PYTHONPATH": os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])}


def test_the_progress_bar_counts_objects_done(monkeypatch):
    counts: list[int] = []

    class Bar(ds.Progress):
        def update(self, n: int = 1) -> None:
            super().update(n)
            counts.append(self.count)

    monkeypatch.setattr(ds, "Progress", Bar)
    sync([BOX, BOX, CAN])  # 3 chunks each: the bar moves once per object
    assert counts == [1, 2, 3]


def test_a_worker_error_comes_back_as_one_contactmech_error(monkeypatch):
    def bad(*args):
        raise InputError("normals", [0, 0], "must be nonzero", "sampler")

    monkeypatch.setattr(ds, "chunk_rows", bad)
    with pytest.raises(ds.ContactMechError, match=r"object 0, chunk 0: sampler: field 'normals'"):
        sync([BOX])

    def noisy(*args):
        return {"x": np.log(np.zeros(1))}  # divide by zero: a RuntimeWarning

    monkeypatch.setattr(ds, "chunk_rows", noisy)
    with pytest.raises(RuntimeWarning):
        sync([BOX])
