"""``contactmech grasp FILE [--json] [--plot DIR]`` and ``contactmech demo``.

Grasp files live in tests/data/grasps/. Bad input must give exit status 2 and exactly one
line on stderr naming the grasp, the contact index and the field -- never a traceback.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from contactmech import load_grasps

DATA = Path(__file__).resolve().parents[1] / "data" / "grasps"
ISSUE_KEYS = {
    "name",
    "dimension",
    "num_contacts",
    "rank_G",
    "rank_Gn",
    "form_closure",
    "force_closure",
    "force_closure_exact",
    "antipodal",
}


def test_json_of_the_issue_example(run_cli):
    """tests/data/grasps/pinch.yaml (notes Fig. 2.12): the pinch. Values derived in
    tests/grasp/test_closure.py; rank(G_n) = 1 (both normal wrenches are (+-1, 0, 0); 2 is
    impossible for a pinch)."""
    status, out, err = run_cli("grasp", DATA / "pinch.yaml", "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert list(data) == ["status", "success", "grasps"] and len(data["grasps"]) == 1
    assert data["status"] == "solved" and data["success"] is True
    g = data["grasps"][0]
    assert ISSUE_KEYS <= set(g)
    assert {"closed", "d_star"} <= set(g["form_closure"])
    assert {"closed", "d_star", "method"} <= set(g["force_closure"])
    assert "closed" in g["force_closure_exact"]
    assert g["name"] == "pinch" and g["dimension"] == 2 and g["num_contacts"] == 2
    assert g["rank_G"] == 3 and g["rank_Gn"] == 1
    assert g["form_closure"] == {**g["form_closure"], "closed": False, "d_star": 0.0}
    assert g["force_closure"]["closed"] is True and g["force_closure"]["method"] == "lp"
    assert g["force_closure"]["d_star"] == pytest.approx(0.5, abs=1e-9)
    assert g["force_closure_exact"]["closed"] is True
    assert g["antipodal"] is True


def test_json_file_works_like_yaml(run_cli):
    _, from_yaml, _ = run_cli("grasp", DATA / "pinch.yaml", "--json")
    status, from_json, err = run_cli("grasp", DATA / "pinch.json", "--json")
    assert status == 0 and err == ""
    assert json.loads(from_json) == json.loads(from_yaml)


def test_several_grasps_json(run_cli):
    status, out, _ = run_cli("grasp", DATA / "several.yml", "--json")
    assert status == 0
    grasps = {g["name"]: g for g in json.loads(out)["grasps"]}
    assert list(grasps) == ["mr-12.7", "disk three", "sphere-hard", "sphere-soft"]
    mr = grasps["mr-12.7"]
    assert mr["form_closure"]["closed"] is True and mr["rank_Gn"] == 3
    assert mr["form_closure"]["d_star"] == pytest.approx(2 / 3, abs=1e-9)
    assert mr["antipodal"] is None  # four contacts
    disk = grasps["disk three"]
    assert disk["antipodal"] is None and disk["force_closure"]["closed"] is True
    assert disk["form_closure"]["method"] == "rank" and disk["form_closure"]["d_star"] == 0.0
    hard = grasps["sphere-hard"]
    assert hard["dimension"] == 3 and hard["rank_G"] == 5 and hard["antipodal"] is True
    # the rank test decided: d_star is 0
    assert hard["force_closure"] == {
        **hard["force_closure"],
        "closed": False,
        "d_star": 0.0,
        "method": "rank",
    }
    assert hard["force_closure_exact"]["closed"] is False
    soft = grasps["sphere-soft"]
    assert soft["rank_G"] == 6 and soft["force_closure"]["closed"] is True
    assert soft["force_closure_exact"]["closed"] is True
    assert soft["force_closure_exact"]["method"] == "socp"


def test_text_table(run_cli):
    status, out, err = run_cli("grasp", DATA / "several.yml")
    assert status == 0 and err == ""
    lines = out.strip().splitlines()
    assert len(lines) == 2 + 4  # header, rule, one row per grasp
    assert "grasp" in lines[0] and "antipodal" in lines[0]
    row = next(line for line in lines if line.startswith("sphere-hard"))
    assert "3D" in row and " 5 " in row


def test_plot_writes_one_png_per_grasp(run_cli, tmp_path):
    status, out, err = run_cli("grasp", DATA / "several.yml", "--plot", tmp_path / "figs")
    assert status == 0 and err == ""
    pngs = sorted((tmp_path / "figs").glob("*.png"))
    assert len(pngs) == 4
    for p in pngs:
        head = p.read_bytes()[:8]
        assert head == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
    assert "wrote 4 figure(s)" in out


def test_plot_file_names_do_not_collide(run_cli, tmp_path):
    status, _, _ = run_cli("grasp", DATA / "clashing_names.yaml", "--plot", tmp_path)
    assert status == 0
    assert len(list(tmp_path.glob("*.png"))) == 2


BAD = [
    # file, substrings that must appear on the one stderr line
    ("bad_nan.yaml", ["g-nan", "contact 1", "'point'"]),
    ("bad_inf.yaml", ["g-inf", "contact 1", "'normal'"]),
    ("bad_nan.json", ["g-json", "contact 1", "'mu'"]),
    ("bad_zero_normal.yaml", ["g-zero", "contact 1", "'normal'"]),
    ("bad_negative_mu.yaml", ["g-mu", "contact 1", "'mu'"]),
    ("bad_mixed_dims.yaml", ["g-mixed", "contact 1", "'point'"]),
    ("bad_point_normal_dims.yaml", ["g-dims", "contact 1", "'normal'"]),
    ("bad_unknown_model.yaml", ["g-model", "contact 1", "'model'", "sticky"]),
    ("bad_unknown_key.yaml", ["g-key", "contact 1", "'friction'", "unknown key"]),
    ("bad_missing_mu.yaml", ["g-nomu", "contact 1", "'mu'", "required"]),
    ("bad_soft_without_torsion.yaml", ["g-soft", "contact 1", "'torsion'"]),
    # torsion means nothing on a hard contact
    ("bad_torsion_on_hard.yaml", ["g-torsion", "contact 1", "'torsion'", "hard"]),
    ("bad_contacts_not_list.yaml", ["g-notlist", "'contacts'", "list"]),
    ("bad_malformed.yaml", ["bad_malformed.yaml", "malformed YAML", "line"]),
    ("does_not_exist.yaml", ["does_not_exist.yaml", "no such file"]),
]


@pytest.mark.parametrize(("name", "needles"), BAD, ids=[b[0] for b in BAD])
@pytest.mark.parametrize("as_json", [False, True])
def test_bad_input_one_line_exit_2(run_cli, name, needles, as_json):
    args = ["grasp", DATA / name] + (["--json"] if as_json else [])
    status, out, err = run_cli(*args)
    assert status == 2
    assert out == ""
    assert err.endswith("\n") and len(err.splitlines()) == 1, err
    assert "Traceback" not in err and "internal error" not in err
    assert err.startswith("contactmech grasp: error: ")
    for needle in needles:
        assert needle in err, (needle, err)


def test_unknown_file_type(run_cli, tmp_path):
    path = tmp_path / "grasp.txt"
    path.write_text("grasps: []\n")
    status, _, err = run_cli("grasp", path)
    assert status == 2 and "unknown file type" in err and len(err.splitlines()) == 1


def test_grasp_level_unknown_key_names_the_grasp(run_cli):
    status, _, err = run_cli("grasp", DATA / "bad_grasp_key.yaml")
    assert status == 2 and "'colour'" in err
    assert "g-colour" in err


def test_two_contacts_at_one_point_are_analysed(run_cli):
    status, out, err = run_cli("grasp", DATA / "corner.yaml", "--json")
    assert status == 0, err
    g = json.loads(out)["grasps"][0]
    assert g["antipodal"] is False and g["force_closure"]["closed"] is False


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        (
            "grasps:\n  - {name: a, contacts: [{point: [0, 0], normal: [1, 0], mu: 1}]}\n"
            "  - {name: a, contacts: [{point: [0, 0], normal: [1, 0], mu: 1}]}\n",
            ["'name'", "two grasps"],
        ),
        ("other: 1\n", ["'other'", "unknown key"]),
        ("{}\n", ["'grasps'", "required"]),
        ("grasps: []\n", ["'grasps'"]),
        ("- 1\n- 2\n", ["top level"]),
        ("grasps:\n  - {name: g-entry, contacts: [[0, 0]]}\n", ["g-entry", "contact 0"]),
        (
            "grasps:\n  - {name: g-str, contacts: [{point: abc, normal: [1, 0], mu: 1}]}\n",
            ["g-str", "contact 0", "'point'"],
        ),
        (
            "grasps:\n  - {name: g-edges, friction_edges: 2, contacts: "
            "[{point: [0, 0], normal: [1, 0], mu: 1}]}\n",
            ["g-edges", "'friction_edges'"],
        ),
        (
            "grasps:\n  - {name: g-center, center: [0, 0, 0], contacts: "
            "[{point: [0, 0], normal: [1, 0], mu: 1}]}\n",
            ["g-center", "'center'"],
        ),
    ],
)
def test_more_bad_documents(run_cli, tmp_path, text, needles):
    path = tmp_path / "doc.yaml"
    path.write_text(text)
    status, _, err = run_cli("grasp", path, "--json")
    assert status == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    for needle in needles:
        assert needle in err, (needle, err)


def test_error_stays_on_one_line_with_a_newline_in_the_name(run_cli, tmp_path):
    path = tmp_path / "nl.yaml"
    path.write_text(
        'grasps:\n  - name: "two\\nlines"\n    contacts:\n'
        "      - {point: [0, 0], normal: [0, 0], mu: 0.5}\n"
    )
    status, _, err = run_cli("grasp", path)
    assert status == 2 and "'normal'" in err
    assert len(err.splitlines()) == 1, err


def test_json_and_plot_together_keep_stdout_pure_json(run_cli, tmp_path):
    status, out, _ = run_cli("grasp", DATA / "pinch.yaml", "--json", "--plot", tmp_path)
    assert status == 0
    assert json.loads(out)["grasps"][0]["name"] == "pinch"
    assert [p.name for p in tmp_path.glob("*.png")] == ["grasp_pinch.png"]


def test_figure_layout():
    """Planar: contacts panel + 3-D wrench-space panel; spatial: three 3-D panels. Axes
    carry labels (with units) and the verdicts are in the title."""
    from contactmech.cli._common import use_agg_backend

    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech import analyze_grasp
    from contactmech.viz.grasp import plot_grasp

    planar, spatial = load_grasps(DATA / "pinch.yaml")[0], load_grasps(DATA / "several.yml")[3]
    for grasp, n_axes in ((planar, 2), (spatial, 3)):
        fig = plot_grasp(grasp, analyze_grasp(grasp))
        try:
            axes = fig.get_axes()
            assert len(axes) == n_axes
            assert all(ax.get_xlabel() and ax.get_ylabel() for ax in axes)
            assert hasattr(axes[-1], "get_zlabel") and axes[-1].get_zlabel()
            assert "force closure: yes" in fig._suptitle.get_text()
        finally:
            plt.close(fig)


def test_soft_elliptic_contacts_from_a_file(run_cli, tmp_path):
    """The elliptic soft finger is one more model name in grasp files (contactmech.cone_models)."""
    path = tmp_path / "elliptic.yaml"
    path.write_text(
        "grasps:\n"
        "  - name: e\n"
        "    contacts:\n"
        "      - {point: [-1, 0, 0], normal: [1, 0, 0], mu: 0.5, model: soft_elliptic,"
        " torsion: 0.05}\n"
        "      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.5, model: soft_elliptic,"
        " torsion: 0.05}\n"
    )
    status, out, err = run_cli("grasp", path, "--json", "--plot", tmp_path)
    assert status == 0, err
    g = json.loads(out)["grasps"][0]
    assert g["rank_G"] == 6 and g["force_closure"]["closed"] is True
    assert g["force_closure_exact"]["d_star"] == pytest.approx(1.0, abs=1e-6)
    assert len(list(tmp_path.glob("*.png"))) == 1
