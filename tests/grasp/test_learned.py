"""The learned grasp quality (grasp/learned.py) and its commands (learn-grasp, plan-grasp
--metric learned:MODEL).

Features against closed forms (a pinch across a box; a normal tilted by β from the closing
line is the fraction β / atan μ of the friction angle, Nguyen 1988); labels against robust
force closure (Weisz & Allen 2012: a pinch well inside the cones holds under every
perturbation, one at the cone's edge does not; robust implies nominal force closure); a
model trained on five polygons predicts held-out ones better than the majority label; the
model file round-trips; the commands' output and errors.
"""

from __future__ import annotations

import json
import math

import joblib
import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.grasp.dataset import grasp_dataset
from contactmech.grasp.learned import (
    FEATURES,
    LearnStatus,
    grasp_features,
    load_grasp_model,
    robust_closure_labels,
    table_arrays,
    train_grasp_model,
)
from contactmech.grasp.objects import box_object, polygon_object

pq = pytest.importorskip("pyarrow.parquet")

HEXAGON = [[0.03 * math.cos(k * math.pi / 3), 0.03 * math.sin(k * math.pi / 3)] for k in range(6)]
PENTAGON = [
    [0.03 * math.cos(k * 2 * math.pi / 5), 0.03 * math.sin(k * 2 * math.pi / 5)] for k in range(5)
]


def objects() -> list:
    return [
        box_object(0.1, 0.06, name="box"),
        polygon_object(HEXAGON, name="hexagon"),
        polygon_object([[0, 0], [0.06, 0], [0.01, 0.05]], name="triangle"),
        polygon_object(
            [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]], name="l"
        ),
        box_object(0.07, 0.03, name="wide"),
        polygon_object(PENTAGON, name="pentagon"),
    ]


@pytest.fixture(scope="module")
def table():
    return grasp_dataset(
        objects(),
        grasps_per_object=50,
        seed=1,
        max_width=0.09,
        scheduler="synchronous",
        progress=False,
    )


def pinch(beta: float) -> tuple[np.ndarray, np.ndarray]:
    """Contacts across a 10 cm box, the first normal tilted by ``beta`` from the line."""
    p = np.array([[[-0.05, 0.0], [0.05, 0.0]]])
    n = np.array([[[math.cos(beta), math.sin(beta)], [-1.0, 0.0]]])
    return p, n


def test_features_of_a_pinch_in_closed_form() -> None:
    p, n = pinch(0.2)
    f = dict(zip(FEATURES, grasp_features(p, n, 0.5, np.array([0.05]))[0]))
    cone = math.atan(0.5)
    assert f["cone_fraction_max"] == pytest.approx(0.2 / cone, rel=1e-12)
    assert f["cone_fraction_min"] == pytest.approx(0.0, abs=1e-7)
    assert f["cos_normals"] == pytest.approx(-math.cos(0.2), rel=1e-12)
    assert f["width_over_length"] == pytest.approx(2.0) and f["mu"] == 0.5
    assert f["cone_margin"] == pytest.approx(cone - 0.2, rel=1e-12)
    # invariant to the frame: the same grasp turned and moved has the same features
    c, s = math.cos(1.1), math.sin(1.1)
    r = np.array([[c, -s], [s, c]])
    moved = grasp_features(p @ r.T + [0.3, -0.2], n @ r.T, 0.5, np.array([0.05]))
    np.testing.assert_allclose(moved, grasp_features(p, n, 0.5, np.array([0.05])), atol=1e-12)


def test_labels_are_robust_force_closure() -> None:
    cone = math.atan(0.5)
    deep, edge, out = (pinch(b) for b in (0.0, cone - 0.01, cone + 0.05))
    points = np.concatenate([deep[0], edge[0], out[0]])
    normals = np.concatenate([deep[1], edge[1], out[1]])
    labels = robust_closure_labels(points, normals, 0.5, np.full(3, 0.05), samples=20)
    # inside by 0.46 rad = 9 sigma: always; 0.01 rad inside: half the copies leave the cone
    assert labels.tolist() == [True, False, False]


def test_robust_implies_nominal_closure_on_a_dataset(table) -> None:
    arrays = table_arrays(table)
    labels = robust_closure_labels(
        arrays["points"], arrays["normals"], arrays["mu"], arrays["length"], dim=arrays["dim"]
    )
    closed = np.asarray(table.column("force_closure").to_pylist())
    assert 0 < labels.sum() < closed.sum() and not np.any(labels & ~closed)


def test_trained_model_beats_the_majority_on_held_out_objects(table, tmp_path) -> None:
    arrays = table_arrays(table)
    result = train_grasp_model(arrays, ["wide", "pentagon"])
    assert result.success and result.rows == (200, 100)
    assert result.holdout_objects == ("wide", "pentagon")
    assert result.roc_auc is not None and result.roc_auc > 0.9
    assert result.accuracy > result.majority + 0.1
    path = result.model.save(tmp_path / "m.joblib")
    again = load_grasp_model(path)
    test = np.isin(arrays["object"], ["wide"])
    args = (
        arrays["points"][test],
        arrays["normals"][test],
        arrays["mu"][test],
        arrays["length"][test],
    )
    np.testing.assert_array_equal(again.score(*args), result.model.score(*args))


def test_one_label_and_bad_files(table, tmp_path) -> None:
    p, n = pinch(0.0)
    arrays = {
        "object": np.array(["a", "b"], dtype=object),
        "dim": np.array([2, 2]),
        "points": np.concatenate([p, p]),
        "normals": np.concatenate([n, n]),
        "mu": np.full(2, 0.5),
        "length": np.full(2, 0.05),
        "ferrari_canny": np.ones(2),
    }
    result = train_grasp_model(arrays, ["b"])
    assert result.status is LearnStatus.ONE_CLASS and not result.success and result.model is None
    with pytest.raises(InputError) as err:
        train_grasp_model(table_arrays(table), ["mug"])
    assert err.value.field == "holdout_objects"
    joblib.dump({"format": "something else"}, tmp_path / "x.joblib")
    with pytest.raises(InputError, match="is not a contactmech-learned-grasp-1 file"):
        load_grasp_model(tmp_path / "x.joblib")
    (tmp_path / "junk").write_text("not a pickle")
    with pytest.raises(InputError) as err:
        load_grasp_model(tmp_path / "junk")
    assert err.value.field == "model"


def test_learn_grasp_then_plan_grasp_ranks_by_the_model(table, run_cli, tmp_path) -> None:
    data, model = tmp_path / "d.parquet", tmp_path / "m.joblib"
    pq.write_table(table, data)
    status, out, err = run_cli("learn-grasp", data, "--out", model, "--json")
    assert status == 0 and err == ""
    summary = json.loads(out)
    assert summary["holdout_objects"] == ["pentagon"] and summary["out"] == str(model)
    assert summary["rows"] == {"train": 250, "holdout": 50} and summary["features"] == list(
        FEATURES
    )
    obj = tmp_path / "wide.yaml"
    obj.write_text("name: wide\nshape: box\nsize: [0.07, 0.03]\n")
    args = ("plan-grasp", obj, "--metric", f"learned:{model}", "--top", "4", "--samples", "200")
    status, out, err = run_cli(*args, "--json")
    assert status == 0 and err == ""
    plan = json.loads(out)
    scores = [g["quality"]["learned"] for g in plan["grasps"]]
    assert len(scores) == 4 and scores == sorted(scores, reverse=True)
    assert plan["gripper"]["metric"] == f"learned:{model}"
    status, out, _ = run_cli(*args)
    assert status == 0 and "learned" in out.splitlines()[1]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--holdout-objects", "mug"), "'holdout_objects'"),
        (("--samples", "0"), "'samples'"),
    ],
)
def test_learn_grasp_errors_are_one_line(table, run_cli, tmp_path, args, needle) -> None:
    data = tmp_path / "d.parquet"
    pq.write_table(table.slice(0, 100), data)
    status, out, err = run_cli("learn-grasp", data, "--out", tmp_path / "m", *args)
    assert status == 2 and out == "" and len(err.splitlines()) == 1 and needle in err, err
    status, _, err = run_cli("learn-grasp", tmp_path / "none.parquet", "--out", tmp_path / "m")
    assert status == 2 and "'dataset'" in err
    obj = tmp_path / "box.yaml"
    obj.write_text("name: b\nshape: box\nsize: [0.07, 0.03]\n")
    status, _, err = run_cli("plan-grasp", obj, "--metric", "learned:x", "--robust")
    assert status == 2 and "'--robust'" in err
