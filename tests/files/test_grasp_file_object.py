"""Grasp files with an ``object`` (normals from its surface) and ``fingers`` (LP3, notes §2.2.3).

A file without normals must give the verdicts of the same file with the normals written out
(the closed forms of tests/grasp/test_surface.py); the LP3 numbers of the finger pair are
derived in tests/grasp/test_fingers.py.
"""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import trimesh
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import contactmech.cli as cli
from contactmech.errors import InputError
from contactmech.files.grasp_file import entries_from_data, load_grasp_file, load_grasps
from contactmech.grasp.mesh import mug_mesh
from contactmech.grasp.report import analyze_grasp

EXAMPLES = resources.files("contactmech") / "examples"


def _write(tmp_path: Path, data: dict, name: str = "g.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _example(name: str) -> dict:
    return yaml.safe_load((EXAMPLES / name).read_text())


#: The inward normals of examples/grasp_object.yaml, by hand.
HAND_NORMALS = {
    "box-pinch": [[1, 0], [-1, 0]],
    "disk-tripod": [[-1, 0], [0.5, -math.sqrt(3) / 2], [0.5, math.sqrt(3) / 2]],
    "l-foot-pinch": [[0, 1], [0, -1], [-1, 1]],  # the third is given in the file
    "can-pinch": [[-1, 0, 0], [1, 0, 0]],
}


def test_shipped_object_example_normals_and_centres():
    entries = {e.grasp.name: e for e in load_grasp_file(EXAMPLES / "grasp_object.yaml")}
    assert set(entries) == set(HAND_NORMALS)
    for name, normals in HAND_NORMALS.items():
        unit = np.array(normals, dtype=float)
        unit /= np.linalg.norm(unit, axis=1, keepdims=True)
        assert np.allclose(entries[name].grasp.normals, unit, atol=1e-12), name
        assert np.allclose(entries[name].grasp.center, entries[name].object.centroid)
    assert entries["disk-tripod"].grasp.center.tolist() == [0.1, 0.0]


def test_a_file_without_normals_gives_the_verdicts_of_one_with_them(tmp_path):
    data = _example("grasp_object.yaml")
    explicit = json.loads(json.dumps(data))
    for g in explicit["grasps"]:
        for c, n in zip(g["contacts"], HAND_NORMALS[g["name"]]):
            c["normal"] = n
        del g["object"]  # no object at all: the centre must then be given
        g["center"] = load_grasp_file(EXAMPLES / "grasp_object.yaml")[0].grasp.center.tolist()
    implicit = load_grasps(EXAMPLES / "grasp_object.yaml")
    for g, e in zip(explicit["grasps"], implicit):
        g["center"] = e.center.tolist()
    written = load_grasps(_write(tmp_path, explicit))
    for a, b in zip(implicit, written):
        ra, rb = analyze_grasp(a), analyze_grasp(b)
        assert ra.force_closure.closed == rb.force_closure.closed
        assert ra.force_closure.d_star == pytest.approx(rb.force_closure.d_star, abs=1e-12)
        assert ra.form_closure.closed == rb.form_closure.closed
        assert ra.rank_G == rb.rank_G and ra.antipodal == rb.antipodal


def test_object_as_a_path_a_mesh_and_at_the_top_level(tmp_path):
    mug = mug_mesh()
    trimesh.Trimesh(mug.vertices, mug.faces).export(tmp_path / "cup.stl")
    (tmp_path / "box.yaml").write_text("shape: box\nsize: [0.1, 0.06]\n")
    a, r = math.pi / 48, 0.04 * math.cos(math.pi / 48)
    side = [r * math.cos(a), r * math.sin(a), 0.05]
    data = {
        "object": "box.yaml",  # shared by grasps that name none
        "grasps": [
            {"name": "shared", "contacts": [{"point": [0.05, 0.0], "mu": 0.5}]},
            {
                "name": "cup",
                "object": {"shape": "mesh", "path": "cup.stl"},
                "contacts": [{"point": side, "mu": 0.5}],
            },
            {"name": "cup-file", "object": "cup.stl", "contacts": [{"point": side, "mu": 0.5}]},
        ],
    }
    shared, cup, cup_file = load_grasp_file(_write(tmp_path, data))
    assert shared.object.kind == "polygon" and shared.grasp.normals.tolist() == [[-1.0, 0.0]]
    expected = [-math.cos(a), -math.sin(a), 0.0]
    for e in (cup, cup_file):
        assert e.object.kind == "mesh"
        assert np.allclose(e.grasp.normals[0], expected, atol=1e-9)


def _bad(tmp_path, grasp: dict, match: str) -> None:
    path = _write(tmp_path, {"grasps": [{"name": "g", **grasp}]})
    with pytest.raises(InputError, match=match):
        load_grasp_file(path)


BOX = {"shape": "box", "size": [0.1, 0.06]}
PINCH = [{"point": [-0.05, 0.0], "mu": 0.5}, {"point": [0.05, 0.0], "mu": 0.5}]


def test_bad_objects_and_contacts(tmp_path):
    far = [{"point": [-0.05, 0.0], "mu": 0.5}, {"point": [0.06, 0.0], "mu": 0.5}]
    _bad(tmp_path, {"object": BOX, "contacts": far}, r"contact 1: field 'point': is 0.01 off")
    corner = [{"point": [-0.05, 0.03], "mu": 0.5}]
    _bad(tmp_path, {"object": BOX, "contacts": corner}, r"contact 0: field 'normal': is ambig")
    _bad(tmp_path, {"contacts": [{"point": [0, 0], "mu": 0.5}]}, "'normal': is required")
    _bad(tmp_path, {"object": {**BOX, "colour": 1}, "contacts": PINCH}, "colour")
    _bad(tmp_path, {"object": BOX, "contacts": [{"point": [0, 0, 0], "mu": 1}]}, "point")
    _bad(tmp_path, {"object": 3, "contacts": PINCH}, "object")
    _bad(tmp_path, {"object": BOX, "contacts": PINCH, "palm": 1}, "unknown key")


FINGER = {"base": [-0.1, 0.0], "lengths": [0.05], "angles": [0.0], "contact": 0}


def test_bad_fingers(tmp_path):
    grasp = {"object": BOX, "contacts": PINCH}
    short = {**FINGER, "lengths": [0.04]}
    _bad(tmp_path, {**grasp, "fingers": [short]}, r"finger finger0: field 'angles'.*0.01 from")
    _bad(tmp_path, {**grasp, "fingers": [{**FINGER, "knuckles": 2}]}, "knuckles")
    _bad(tmp_path, {**grasp, "fingers": [{**FINGER, "contact": 5}]}, "contact index 0..1")
    _bad(tmp_path, {**grasp, "fingers": [FINGER, FINGER]}, "touched by finger 0")
    _bad(tmp_path, {**grasp, "fingers": [{**FINGER, "angles": [0, 1]}]}, "one angle per link")
    _bad(tmp_path, {**grasp, "fingers": [{**FINGER, "lengths": [-1]}]}, "lengths")
    _bad(tmp_path, {**grasp, "fingers": [{**FINGER, "contact": True}]}, "integer")
    _bad(tmp_path, {**grasp, "fingers": []}, "non-empty list")
    spatial = {
        "contacts": [{"point": [-1, 0, 0], "normal": [1, 0, 0], "mu": 0.5}],
        "fingers": [FINGER],
    }
    _bad(tmp_path, spatial, "planar")


@pytest.mark.parametrize(
    ("grasp", "needle"),
    [
        ({"object": BOX, "contacts": [{"point": [0.2, 0.0], "mu": 0.5}]}, "off the surface"),
        ({"object": BOX, "contacts": [{"point": [0.05, 0.03], "mu": 0.5}]}, "ambiguous"),
        ({"object": BOX, "contacts": PINCH, "fingers": [{**FINGER, "angles": [1]}]}, "fingertip"),
        ({"object": {"shape": "cone"}, "contacts": PINCH}, "shape"),
        ({"object": BOX, "contacts": PINCH, "fingers": [{**FINGER, "joint": 1}]}, "unknown key"),
        ({"object": BOX, "contacts": [{"point": [0.05, 0], "mu": 0.5, "nrm": 1}]}, "unknown"),
    ],
)
def test_cli_bad_values_one_line_exit_2(tmp_path, capsys, grasp, needle):
    path = _write(tmp_path, {"grasps": [{"name": "g", **grasp}]})
    status = cli.main(["grasp", str(path)])
    out, err = capsys.readouterr()
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err


def test_cli_json_fingers_and_object(capsys):
    status = cli.main(["grasp", str(EXAMPLES / "grasp_fingers.yaml"), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert status == 0
    two, rods = data["grasps"]
    assert two["object"]["shape"] == "polygon"
    assert two["fingers"]["closed"] is True and two["fingers"]["lp3_d_star"] == 0.0
    torques = [f["joint_torques"] for f in two["fingers"]["fingers"]]
    assert np.allclose(torques, [[-1.0, 0.0], [1.0, 0.0]], atol=1e-12)
    assert rods["fingers"]["closed"] is False
    assert rods["fingers"]["status"] == "structural_internal_force"
    assert rods["fingers"]["lp3_d_star"] == pytest.approx(1.0, abs=1e-9)
    assert [f["name"] for f in rods["fingers"]["fingers"]] == ["left", "right"]


def test_cli_text_and_plot(tmp_path, capsys):
    status = cli.main(["grasp", str(EXAMPLES / "grasp_fingers.yaml"), "--plot", str(tmp_path)])
    out = capsys.readouterr().out
    assert status == 0
    assert "pinch-rods: LP3 with 2 finger(s): d* = 1, closed: no" in out
    assert "left on contact 0: joint torques (-1, 0)" in out
    status = cli.main(["grasp", str(EXAMPLES / "grasp_object.yaml"), "--plot", str(tmp_path)])
    assert status == 0 and "wrote 4 figure(s)" in capsys.readouterr().out
    assert len(list(tmp_path.glob("*.png"))) == 6


@settings(max_examples=30)
@given(
    st.lists(st.floats(0.05, 0.95), min_size=2, max_size=4),
    st.lists(st.integers(0, 3), min_size=4, max_size=4),
    st.sampled_from([0.0, 0.05, 0.3, 0.5, 1.0]),
)
def test_property_omitted_normals_give_the_verdict_of_written_ones(ts, edges, mu):
    """Points on random edges of a box (not at vertices): the file without normals and the
    file with the closed-form normals ``(-e_y, e_x) / |e|`` agree on every verdict."""
    from contactmech.grasp.objects import box_object

    box = box_object(0.1, 0.06)
    contacts, explicit = [], []
    for t, k in zip(ts, edges):
        a, e = box.vertices[k], box.edges[k]
        point = (a + t * e).tolist()
        normal = (np.array([-e[1], e[0]]) / np.linalg.norm(e)).tolist()
        contacts.append({"point": point, "mu": mu})
        explicit.append({"point": point, "normal": normal, "mu": mu})
    with_object = {"grasps": [{"name": "a", "object": BOX, "contacts": contacts}]}
    written = {"grasps": [{"name": "a", "center": [0.0, 0.0], "contacts": explicit}]}
    (a,) = entries_from_data(with_object)
    (b,) = entries_from_data(written)
    assert np.allclose(a.grasp.normals, b.grasp.normals, atol=1e-12)
    ra, rb = analyze_grasp(a.grasp), analyze_grasp(b.grasp)
    assert ra.force_closure.closed == rb.force_closure.closed
    assert ra.form_closure.closed == rb.form_closure.closed
    assert ra.rank_G == rb.rank_G
