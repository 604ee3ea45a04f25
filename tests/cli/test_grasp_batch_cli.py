"""``contactmech grasp --batch FILE.npz [--out VERDICTS.npz]``.

The verdicts must be those of ``force_closure_batch`` on the same arrays (itself checked
against contactmech.grasp.closure in tests/grasp/test_batch.py); bad arrays are one line on stderr
and exit 2, naming the array and the first bad index.
"""

from __future__ import annotations

import numpy as np
import pytest

import contactmech as cm


def arrays(batch=200, n=3, dim=2, seed=0):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(batch, n, dim))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    return {
        "points": p,
        "normals": -p + 0.6 * rng.normal(size=p.shape),
        "mu": rng.uniform(0.1, 1.0, size=(batch, n)),
    }


def write(tmp_path, name="grasps.npz", **data):
    path = tmp_path / name
    np.savez(path, **data)
    return path


def test_summary_counts_every_status(tmp_path, run_cli):
    data = arrays()
    data["points"][:5] = 0.0  # five rank-deficient grasps (all contacts at one point)
    status, out, err = run_cli("grasp", "--batch", write(tmp_path, **data))
    assert status == 0 and err == ""
    expected = cm.force_closure_batch(data["points"], data["normals"], data["mu"])
    closed = int(expected.closed.sum())
    lines = out.splitlines()
    assert lines[0] == f"200 grasps: {closed} closed, {200 - closed} not closed"
    counts = dict(line.split() for line in lines[1:])
    assert counts == {s.value: str(n) for s, n in expected.counts().items()}
    assert counts["rank_deficient"] == "5" and 0 < closed < 195


def test_out_writes_the_four_arrays(tmp_path, run_cli):
    data = arrays(dim=3, n=4)
    out_path = tmp_path / "sub" / "verdicts.npz"
    status, out, err = run_cli("grasp", "--batch", write(tmp_path, **data), "--out", out_path)
    assert status == 0 and err == "" and "200 verdicts" in out
    expected = cm.force_closure_batch(data["points"], data["normals"], data["mu"])
    with np.load(out_path) as saved:
        assert sorted(saved.files) == ["closed", "d_star", "rank", "status"]
        assert saved["closed"].dtype == bool and saved["status"].dtype == np.int8
        for name in saved.files:
            np.testing.assert_array_equal(saved[name], getattr(expected, name))


def test_soft_model_torsion_and_center(tmp_path, run_cli):
    data = arrays(dim=3, n=3)
    torsion = np.full((200, 3), 0.05)
    path = write(tmp_path, **data, torsion=torsion, center=np.ones(3), model=np.array("soft"))
    out_path = tmp_path / "v.npz"
    assert run_cli("grasp", "--batch", path, "--out", out_path)[0] == 0
    expected = cm.force_closure_batch(
        data["points"], data["normals"], data["mu"], model="soft", torsion=torsion
    )
    with np.load(out_path) as saved:
        np.testing.assert_array_equal(saved["d_star"], expected.d_star)


def test_frictionless_needs_no_mu(tmp_path, run_cli):
    data = arrays(n=4)
    del data["mu"]
    status, out, _ = run_cli(
        "grasp", "--batch", write(tmp_path, **data, model=np.array("frictionless"))
    )
    expected = cm.form_closure_batch(data["points"], data["normals"])
    assert status == 0 and out.startswith(f"200 grasps: {int(expected.closed.sum())} closed")


def corrupt(name, index, value):
    def change(data):
        data[name][index] = value

    return change


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (corrupt("normals", (12, 1), 0.0), "'normals[12, 1]': must be nonzero"),
        (corrupt("points", (3, 1, 0), np.nan), "'points[3, 1]': must be finite"),
        (corrupt("points", (7, 0, 1), np.inf), "'points[7, 0]': must be finite"),
        (corrupt("mu", (5, 2), -0.5), "'mu[5, 2]': must be >= 0"),
        (lambda d: d.update(mu=np.ones(4)), "'mu'"),
        (lambda d: d.update(points=d["points"][:, :2]), "'normals'"),
        (lambda d: d.update(points=np.zeros((3, 3))), "'points'"),
        (lambda d: d.update(frog=np.ones(2)), "unknown array(s) 'frog'"),
        (lambda d: d.pop("points"), "array 'points' is missing"),
        (lambda d: d.pop("mu"), "array 'mu' is missing"),
        (lambda d: d.update(model=np.array("sticky")), "unknown contact model"),
        (lambda d: d.update(model=np.array([1.0])), "'model'"),
        (lambda d: d.update(torsion=np.array(0.1)), "'torsion': is for soft contacts only"),
        (lambda d: d.update(center=np.zeros(5)), "'center'"),
    ],
)
def test_bad_arrays_are_one_line_and_exit_2(tmp_path, run_cli, change, expected):
    data = arrays()
    change(data)
    path = write(tmp_path, **data)
    status, out, err = run_cli("grasp", "--batch", path)
    assert status == 2 and out == ""
    assert len(err.splitlines()) == 1 and expected in err and str(path) in err


@pytest.mark.parametrize("kind", ["npy", "text", "missing"])
def test_unreadable_files_exit_2(tmp_path, run_cli, kind):
    path = tmp_path / "grasps.npz"
    if kind == "npy":
        with path.open("wb") as f:
            np.save(f, np.ones(3))
    elif kind == "text":
        path.write_text("points: [1, 2]\n")
    status, _, err = run_cli("grasp", "--batch", path)
    assert status == 2 and len(err.splitlines()) == 1 and str(path) in err


def test_out_that_cannot_be_written_exits_2(tmp_path, run_cli):
    (tmp_path / "taken").mkdir()
    status, _, err = run_cli(
        "grasp", "--batch", write(tmp_path, **arrays()), "--out", tmp_path / "taken"
    )
    assert status == 2 and len(err.splitlines()) == 1 and "cannot write" in err


@pytest.mark.parametrize(
    "extra", [["grasps.yaml"], ["--json"], ["--plot", "figs"]], ids=["file", "json", "plot"]
)
def test_batch_excludes_the_file_options(tmp_path, run_cli, extra):
    status, _, err = run_cli("grasp", "--batch", write(tmp_path, **arrays()), *extra)
    assert status == 2 and "cannot be combined with --batch" in err


def test_out_without_batch_and_no_file_exit_2(run_cli):
    assert run_cli("grasp", "--out", "v.npz", "x.yaml")[0] == 2
    status, _, err = run_cli("grasp")
    assert status == 2 and "--batch" in err
