"""``contactmech plan-grasp OBJECT``: JSON contract, determinism, bad input."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import contactmech.cli as cli
from contactmech.files.object_file import load_object

BOX = str(resources.files("contactmech") / "examples" / "object_box.yaml")
L_SHAPE = str(resources.files("contactmech") / "examples" / "object_l_shape.yaml")


def test_json_has_the_issue_keys_and_valid_grasps(run_cli):
    status, out, err = run_cli("plan-grasp", L_SHAPE, "--max-width", "0.02", "--json", "--top", "4")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert {"object", "gripper", "grasps"} <= set(data)
    assert data["object"]["shape"] == "polygon" and data["gripper"]["type"] == "parallel-jaw"
    obj = load_object(L_SHAPE)
    assert [g["rank"] for g in data["grasps"]] == [1, 2, 3, 4]
    eps = [g["quality"]["ferrari_canny"] for g in data["grasps"]]
    assert eps == sorted(eps, reverse=True)
    for g in data["grasps"]:
        assert set(g) == {"rank", "contacts", "width", "quality", "force_closure", "antipodal"}
        assert set(g["quality"]) == {"ferrari_canny", "min_singular", "d_star"}
        assert g["force_closure"] is True and g["antipodal"] is True and g["width"] <= 0.02
        pts = np.array([c["point"] for c in g["contacts"]])
        nrm = np.array([c["normal"] for c in g["contacts"]])
        assert np.all(obj.boundary_distance(pts) < 1e-12)
        assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)


def test_same_seed_gives_byte_identical_output(run_cli):
    args = ("plan-grasp", BOX, "--gripper", "points", "--contacts", "3", "--json")
    first = run_cli(*args, "--seed", "11")[1]
    second = run_cli(*args, "--seed", "11")[1]
    other = run_cli(*args, "--seed", "12")[1]
    assert first == second and first != other


@pytest.mark.parametrize("metric", ["ferrari_canny", "min_singular", "d_star"])
def test_table_and_metrics(run_cli, metric):
    status, out, _ = run_cli("plan-grasp", BOX, "--metric", metric, "--samples", "200")
    assert status == 0 and f"ranked by {metric}" in out and "\n1 " in out


def test_plot_is_written(run_cli, tmp_path):
    target = tmp_path / "sub" / "plan.png"
    status, out, _ = run_cli("plan-grasp", BOX, "--plot", target, "--samples", "200")
    assert status == 0 and target.stat().st_size > 1000 and str(target) in out


def test_no_closure_is_reported_not_an_error(run_cli, tmp_path):
    disk = tmp_path / "disk.yaml"
    disk.write_text("shape: disk\nradius: 0.05\n")
    status, out, _ = run_cli("plan-grasp", disk, "--gripper", "points", "--mu", "0")
    assert status == 0 and "no grasp in force closure" in out


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--mu", "-1"], "mu"),
        (["--mu", "nan"], "mu"),
        (["--max-width", "0"], "max_width"),
        (["--top", "0"], "top"),
        (["--samples", "0"], "samples"),
        (["--contacts", "3"], "--contacts"),
        (["--gripper", "points", "--max-width", "1"], "max_width"),
    ],
)
def test_bad_flags_one_line_exit_2(run_cli, extra, needle):
    status, out, err = run_cli("plan-grasp", BOX, *extra)
    assert status == 2 and out == "" and len(err.splitlines()) == 1 and needle in err


def test_bad_files_one_line_exit_2(run_cli, tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("shape: polygon\nvertices: [[0, 0], [1, 1], [1, 0], [0, 1]]\n")
    for path in (bad, tmp_path / "missing.yaml"):
        status, _, err = run_cli("plan-grasp", path)
        assert status == 2 and len(err.splitlines()) == 1 and "plan-grasp" in err


def test_unknown_choice_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["plan-grasp", BOX, "--metric", "volume"])
    assert stop.value.code == 2 and len(capsys.readouterr().err.splitlines()) == 1


def test_demo_report_plans_the_box_and_l_shape(demo_run):
    """The report's synthesis section: the best box pinch approaches the centred pinch's
    closed form mu / sqrt(mu^2 + 2) (tests/grasp/test_synthesis.py derives it), and every
    L-shape grasp is a 1 cm wall."""
    numbers = demo_run.summary["report"]["synthesis"]
    best, exact = numbers["box_best_epsilon"], numbers["box_closed_form_epsilon"]
    assert exact * 0.97 < best <= exact + 1e-12
    ell = numbers["plans"][1]
    assert ell["object"]["name"] == "l_shape"
    assert all(abs(g["width"] - 0.01) < 1e-3 for g in ell["grasps"])
    assert (demo_run.folder / "synthesis_box.png").is_file()


def test_cylinder_json_and_3d_plot(run_cli, tmp_path):
    cyl = str(resources.files("contactmech") / "examples" / "object_cylinder.yaml")
    target = tmp_path / "can.png"
    status, out, _ = run_cli(
        "plan-grasp", cyl, "--samples", "100", "--top", "2", "--json", "--plot", target
    )
    data = json.loads(out)
    assert status == 0 and target.is_file() and data["object"]["shape"] == "cylinder"
    assert all(len(c["point"]) == 3 for g in data["grasps"] for c in g["contacts"])


def test_mug_and_open_mesh_files(run_cli, tmp_path):
    trimesh = pytest.importorskip("trimesh")
    from contactmech.grasp.mesh import mug_mesh

    mug = str(resources.files("contactmech") / "examples" / "object_mug.yaml")
    status, out, err = run_cli("plan-grasp", mug, "--samples", "80", "--top", "1", "--json")
    assert status == 0 and err == "" and json.loads(out)["object"]["shape"] == "mesh"
    m = mug_mesh()
    path = tmp_path / "open.stl"
    trimesh.Trimesh(m.vertices, m.faces[:-4]).export(path)
    status, out, err = run_cli("plan-grasp", path, "--samples", "50", "--top", "1")
    assert status == 0 and len(err.splitlines()) == 1 and "not watertight" in err


def test_simulate_lifts_the_best_grasps_and_reports_them(run_cli, tmp_path):
    ball = tmp_path / "ball.yaml"
    ball.write_text("shape: sphere\nradius: 0.03\n")
    args = ("plan-grasp", ball, "--gripper", "points", "--samples", "100", "--top", "2")
    status, out, err = run_cli(*args, "--simulate", "--simulate-top", "1", "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert data["status"] == "solved" and data["success"] is True
    lifted = data["grasps"][0]["simulation"]
    assert {"status", "success", "message", "held", "lift", "slip", "squeeze"} <= set(lifted)
    # three point fingers squeezing twice the least force that holds: lifted 2 m/s^2 for 0.25 s
    assert lifted["status"] == "held" and lifted["held"] is True and lifted["success"] is True
    assert lifted["lift"] == pytest.approx(0.5 * 2.0 * 0.25 * 0.251, rel=1e-6)
    assert lifted["slip"] < 1e-9
    assert "simulation" not in data["grasps"][1]  # only the best --simulate-top


def test_simulate_gives_planar_grasps_a_status_and_a_table_row(run_cli):
    status, out, err = run_cli("plan-grasp", BOX, "--samples", "100", "--top", "2", "--simulate")
    assert status == 0 and err == ""
    table = out.split("lift (3-D step")[1].splitlines()
    assert "held" in table[1] and "slip (mm)" in table[1]
    assert [row.split()[-1] for row in table[2:]] == ["unsupported", "unsupported"]


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--simulate", "--simulate-top", "0"], "--simulate-top"),
        (["--simulate-top", "2"], "needs --simulate"),
        (["--simulate", "--object-mass", "0"], "--object-mass"),
        (["--simulate", "--squeeze", "-1"], "--squeeze"),
    ],
)
def test_bad_simulate_flags_one_line_exit_2(run_cli, extra, needle):
    status, out, err = run_cli("plan-grasp", BOX, *extra)
    assert status == 2 and out == "" and len(err.splitlines()) == 1 and needle in err


def test_simulate_on_an_unknown_object_is_one_line_exit_2(run_cli, tmp_path):
    status, out, err = run_cli("plan-grasp", tmp_path / "nothing.yaml", "--simulate")
    assert status == 2 and out == "" and len(err.splitlines()) == 1 and "no such file" in err
