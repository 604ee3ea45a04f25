"""``contactmech grasp-dataset OBJECTS... --out TABLE``: summary, table, errors."""

from __future__ import annotations

import json
from importlib import resources

import pytest

import contactmech.cli as cli

pq = pytest.importorskip("pyarrow.parquet")
pytest.importorskip("distributed")

EXAMPLES = resources.files("contactmech") / "examples"
BOX, L_SHAPE = (str(EXAMPLES / f"object_{n}.yaml") for n in ("box", "l_shape"))
SYNC = ("--scheduler", "synchronous", "--grasps-per-object", "6", "--chunk-size", "4")


def test_writes_the_table_and_a_summary(run_cli, tmp_path):
    out = tmp_path / "sub" / "t.parquet"
    status, text, err = run_cli("grasp-dataset", BOX, L_SHAPE, "--out", out, *SYNC)
    assert status == 0 and err == ""
    assert text.startswith(f"wrote {out}: 12 grasps of 2 objects (") and "grasps/s" in text
    table = pq.read_table(out)
    assert (
        table.num_rows == 12 and table.column("object").to_pylist() == ["box"] * 6 + ["l_shape"] * 6
    )
    meta = json.loads(table.schema.metadata[b"contactmech"])
    assert meta["seed"] == 0 and meta["chunk_size"] == 4 and meta["gripper"] == "parallel-jaw"


def test_json_summary_and_byte_identical_files(run_cli, tmp_path):
    a, b, c = (tmp_path / f"{n}.parquet" for n in "abc")
    status, text, err = run_cli("grasp-dataset", BOX, "--out", a, *SYNC, "--json", "--seed", "3")
    assert status == 0 and err == ""
    summary = json.loads(text)
    assert summary["rows"] == 6 and summary["objects"] == 1 and summary["out"] == str(a)
    assert 0 <= summary["force_closure"] <= 6 and summary["grasps_per_second"] > 0
    run_cli("grasp-dataset", BOX, "--out", b, *SYNC, "--json", "--seed", "3")
    run_cli("grasp-dataset", BOX, "--out", c, *SYNC, "--json", "--seed", "4")
    assert a.read_bytes() == b.read_bytes() != c.read_bytes()


def test_points_gripper_options(run_cli, tmp_path):
    out = tmp_path / "p.parquet"
    args = ("--gripper", "points", "--contacts", "4", "--mu", "0.3")
    status, _, _ = run_cli("grasp-dataset", BOX, "--out", out, *SYNC, *args)
    table = pq.read_table(out)
    assert status == 0 and {len(p) for p in table.column("points").to_pylist()} == {4}
    assert set(table.column("mu").to_pylist()) == {0.3}


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (("--workers", "2", "--scheduler", "tcp://127.0.0.1:9"), "'--workers'"),
        (("--grasps-per-object", "0"), "'--grasps-per-object'"),
        (("--mu", "-1", "--scheduler", "synchronous"), "'--mu'"),
        (("--max-width", "nan", "--scheduler", "synchronous"), "'--max-width'"),
        (("--gripper", "points", "--max-width", "0.1"), "'--max-width'"),
        (("--workers", "0"), "'--workers'"),
    ],
)
def test_bad_values_are_one_line_and_exit_2(run_cli, tmp_path, extra, needle):
    status, out, err = run_cli("grasp-dataset", BOX, "--out", tmp_path / "t.parquet", *extra)
    assert status == 2 and out == "" and len(err.splitlines()) == 1, err
    assert err.startswith("contactmech grasp-dataset: error: ") and needle in err, err


def test_bad_files_are_one_line_and_exit_2(run_cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("shape: box\nsize: [0.1, 0.06]\ncolour: red\n")
    for path in (tmp_path / "missing.yaml", bad):
        status, _, err = run_cli("grasp-dataset", path, "--out", tmp_path / "t.parquet", *SYNC)
        assert status == 2 and len(err.splitlines()) == 1, err
    status, _, err = run_cli("grasp-dataset", BOX, "--out", tmp_path, *SYNC)  # a folder
    assert status == 2 and "is a directory" in err


def test_out_is_required():
    with pytest.raises(SystemExit) as stop:
        cli.main(["grasp-dataset", BOX])
    assert stop.value.code == 2


def test_plot_writes_a_png(run_cli, tmp_path):
    out, png = tmp_path / "t.parquet", tmp_path / "fig" / "d.png"
    status, text, err = run_cli("grasp-dataset", BOX, L_SHAPE, "--out", out, *SYNC, "--plot", png)
    assert status == 0 and err == "" and text.splitlines()[-1] == f"wrote {png}"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
