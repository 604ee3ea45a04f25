"""Push files (files/push_file.py): the schema of docs/file-formats.md, the shipped examples, bad
input.

Every bad value is an InputError naming its field; unreadable files are FileFormatErrors.
Documents are built from push_square.yaml with one change each.
"""

from __future__ import annotations

import copy
import importlib.resources
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from contactmech.errors import ContactMechError, FileFormatError, InputError
from contactmech.files.push_file import load_push, parse_push
from contactmech.pushing.limit_surface import LimitSurfaceModel
from contactmech.pushing.support import SupportKind
from contactmech.pushing.trajectory import PusherFrame

EXAMPLES = importlib.resources.files("contactmech") / "examples"
SQUARE_C = 0.09 * (math.sqrt(2) + math.log(1 + math.sqrt(2))) / 6


def example(name: str) -> dict:
    return yaml.safe_load((EXAMPLES / name).read_text())


def changed(*path: str, value=None, delete: bool = False) -> dict:
    """push_square.yaml with data[path] = value (or deleted)."""
    doc = copy.deepcopy(example("push_square.yaml"))
    cur = doc
    for key in path[:-1]:
        cur = cur[key]
    if delete:
        del cur[path[-1]]
    else:
        cur[path[-1]] = value
    return doc


def test_square_example_loads_with_the_issue_numbers():
    """push_square.yaml: f_max = μ m g = 0.35 · 1.053 · 9.81, c = 0.3825978582 a (Lynch et al.
    1992), τ_max = f_max c; the contact on the left face gets the inward normal (1, 0)."""
    with importlib.resources.as_file(EXAMPLES / "push_square.yaml") as path:
        p = load_push(path)
    assert p.shape_type == "box" and p.mass == 1.053 and p.mu_ground == 0.35
    assert p.ls.model is LimitSurfaceModel.ELLIPSOID
    assert p.ls.f_max == pytest.approx(0.35 * 1.053 * 9.81, rel=1e-15)
    assert p.ls.c == pytest.approx(SQUARE_C, rel=1e-12)
    assert p.ls.tau_max == pytest.approx(0.35 * 1.053 * 9.81 * SQUARE_C, rel=1e-12)
    assert (round(p.ls.f_max, 4), round(p.ls.tau_max, 5), round(p.ls.c, 6)) == (
        3.6155,
        0.12449,
        0.034434,
    )
    assert p.mu_pusher == 0.3
    assert p.contacts == pytest.approx(np.array([[-0.045, 0.02]]), abs=1e-16)
    assert p.normals.tolist() == [[1.0, 0.0]]
    assert p.velocity.tolist() == [0.05, 0.0] and p.frame is PusherFrame.WORLD
    assert p.duration == 2.0 and p.timestep == 0.01


def test_line_and_disk_examples_load():
    line = parse_push(example("push_line.yaml"))
    assert line.contacts == pytest.approx(np.array([[-0.045, -0.02], [-0.045, 0.02]]), abs=1e-16)
    assert line.normals.tolist() == [[1.0, 0.0], [1.0, 0.0]]
    disk = parse_push(example("push_disk.yaml"))
    assert disk.shape_type == "circle" and disk.ls.model is LimitSurfaceModel.EXACT
    assert disk.ls.c == pytest.approx(2 / 3 * 0.05, rel=1e-12)  # c = 2R/3
    assert disk.duration is None and disk.timestep == 0.01
    assert disk.normals[0] == pytest.approx([1.0, 0.0])


def test_polygon_slider_contact_is_snapped_with_its_normal():
    """A non-convex polygon in the slider frame; a contact 5e-5 m off the notch floor is
    snapped onto it, with the normal into the material (0, -1)."""
    doc = changed("slider", "shape", value={"type": "polygon", "vertices": U_VERTICES})
    doc["pusher"]["contacts"] = [[0.045, 0.03005]]
    p = parse_push(doc)
    assert p.shape.kind is SupportKind.POLYGON
    assert p.contacts[0] == pytest.approx([0.045, 0.03], abs=1e-15)
    assert p.normals[0] == pytest.approx([0.0, -1.0])


U_VERTICES = [[0, 0], [0.1, 0], [0.1, 0.08], [0.07, 0.08], [0.07, 0.03], [0.03, 0.03]]
U_VERTICES += [[0.03, 0.08], [0, 0.08]]


def test_weighted_support_points():
    """pressure: {points, weights}: the support is the weighted points (normalised weights),
    the centre of friction their weighted mean, c = Σ w_i |x_i - centre|."""
    pts = [[0.0, 0.0], [0.02, 0.0], [0.0, 0.02]]
    doc = changed("slider", "pressure", value={"points": pts, "weights": [1, 1, 2]})
    p = parse_push(doc)
    assert p.ls.region.kind is SupportKind.POINTS
    w = np.array([0.25, 0.25, 0.5])
    center = w @ np.array(pts)
    assert p.ls.center == pytest.approx(center, abs=1e-15)
    assert p.ls.c == pytest.approx(float(w @ np.linalg.norm(np.array(pts) - center, axis=1)))
    assert p.shape.kind is SupportKind.POLYGON  # the outline still carries the contacts
    # equal weights by default
    doc = changed("slider", "pressure", value={"points": pts})
    assert parse_push(doc).ls.center == pytest.approx(np.mean(pts, axis=0), abs=1e-15)


def test_frame_and_exact_model_keys():
    doc = changed("pusher", "frame", value="slider")
    doc["limit_surface"] = "exact"
    p = parse_push(doc)
    assert p.frame is PusherFrame.SLIDER and p.ls.model is LimitSurfaceModel.EXACT


NAN = float("nan")
BAD = [
    # (path, value, field named)
    (("slider", "mass"), -1.0, "mass"),
    (("slider", "mass"), 0.0, "mass"),
    (("slider", "mass"), NAN, "mass"),
    (("slider", "mass"), float("inf"), "mass"),
    (("slider", "mass"), "heavy", "mass"),
    (("slider", "mass"), True, "mass"),
    (("slider", "mu_ground"), -0.35, "mu_ground"),
    (("pusher", "mu"), -0.3, "mu"),
    (("pusher", "mu"), NAN, "mu"),
    (("pusher", "velocity"), [NAN, 0.0], "velocity"),
    (("pusher", "velocity"), [0.05], "velocity"),
    (("pusher", "contacts"), [[NAN, 0.02]], "contacts"),
    (("pusher", "contacts"), [[-0.03, 0.02]], "contacts"),  # inside, 1.5 cm from the face
    (("pusher", "contacts"), [[-0.06, 0.02]], "contacts"),  # outside
    (("pusher", "contacts"), [[-0.045, 0.045]], "contacts"),  # a corner
    (("pusher", "contacts"), [[-0.04502, 0.04498]], "contacts"),  # within 1e-4 of the corner
    (("pusher", "contacts"), [], "contacts"),
    (("pusher", "contacts"), [[-0.045, 0], [-0.045, 0.01], [-0.045, 0.02]], "contacts"),
    (("pusher", "contacts"), [[-0.045, 0.01], [-0.045, 0.01]], "contacts"),
    (("pusher", "contacts"), [-0.045, 0.02], "contacts"),  # not a list of points
    (("pusher", "frame"), "robot", "frame"),
    (("slider", "shape"), {"type": "star", "size": [1, 1]}, "type"),
    (("slider", "shape"), {"size": [1, 1]}, "type"),
    (("slider", "shape"), "box", "shape"),
    (("slider", "shape"), {"type": "box", "size": [0.09, -0.09]}, "size"),
    (("slider", "shape"), {"type": "circle", "radius": -0.05}, "radius"),
    (
        ("slider", "shape"),
        {"type": "polygon", "vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]},
        "vertices",
    ),
    (("slider", "shape"), {"type": "polygon", "vertices": [[0, 0], [1, 0]]}, "vertices"),
    (("limit_surface",), "quadratic", "limit_surface"),
    (("slider", "pressure"), "gaussian", "pressure"),
    (("slider", "pressure"), {"points": [[0, 0], [0.1, 0]]}, "points"),  # outside the box
    (("slider", "pressure"), {"points": [[0, 0], [0.01, 0]], "weights": [1, -2]}, "weights"),
    (("slider", "pressure"), {"points": [[0, 0], [0.01, 0]], "weights": [0, 0]}, "weights"),
    (("slider", "pressure"), {"points": [[0, 0]], "weights": [1, 2]}, "weights"),
    (("duration",), -1.0, "duration"),
    (("duration",), NAN, "duration"),
    (("timestep",), 0.0, "timestep"),
    (("timestep",), 1e-9, "timestep"),  # 2e9 steps
    (("slider",), None, "slider"),
]
UNKNOWN = [  # unknown keys at every level
    (("colour",), "top"),
    (("slider", "colour"), "slider"),
    (("slider", "shape", "colour"), "shape"),
    (("pusher", "speed"), "pusher"),
]


@pytest.mark.parametrize(
    ("path", "value", "field"), BAD, ids=[f"{b[2]}-{i}" for i, b in enumerate(BAD)]
)
def test_bad_values_name_their_field(path, value, field):
    with pytest.raises(InputError) as info:
        parse_push(changed(*path, value=value), "f.yaml")
    assert info.value.field == field, str(info.value)
    assert f"'{field}'" in str(info.value) and "f.yaml" in str(info.value)


def test_corner_contact_message():
    with pytest.raises(InputError, match="corner"):
        parse_push(changed("pusher", "contacts", value=[[0.045, -0.045]]))


@pytest.mark.parametrize(("path", "where"), UNKNOWN)
def test_unknown_keys_anywhere(path, where):
    with pytest.raises(InputError, match="unknown key") as info:
        parse_push(changed(*path, value=1))
    assert info.value.field == path[-1]


def test_unknown_key_in_pressure():
    doc = changed("slider", "pressure", value={"points": [[0, 0]], "extra": 1})
    with pytest.raises(InputError, match="unknown key") as info:
        parse_push(doc)
    assert info.value.field == "extra"


REQUIRED = [("slider",), ("pusher",), ("slider", "shape"), ("slider", "mass")]
REQUIRED += [
    ("slider", "mu_ground"),
    ("pusher", "mu"),
    ("pusher", "contacts"),
    ("pusher", "velocity"),
]


@pytest.mark.parametrize("path", REQUIRED)
def test_missing_required_keys(path):
    with pytest.raises(InputError, match="required") as info:
        parse_push(changed(*path, delete=True))
    assert info.value.field == path[-1]


def test_unreadable_files(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("slider: {shape: [unclosed\n")
    with pytest.raises(FileFormatError, match="malformed YAML"):
        load_push(bad)
    with pytest.raises(FileFormatError, match="no such file"):
        load_push(tmp_path / "missing.yaml")
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n")
    with pytest.raises(FileFormatError, match="top level"):
        load_push(listed)
    assert issubclass(FileFormatError, ContactMechError)


def test_json_push_file_with_nan(tmp_path: Path):
    """JSON files load like YAML; a NaN literal is an InputError naming the field."""
    doc = example("push_square.yaml")
    path = tmp_path / "square.json"
    path.write_text(json.dumps(doc))
    assert load_push(path).ls.f_max == pytest.approx(0.35 * 1.053 * 9.81)
    path.write_text(json.dumps(doc).replace("0.35", "NaN"))
    with pytest.raises(InputError) as info:
        load_push(path)
    assert info.value.field == "mu_ground"


# Moved from test_edge_cases.py (edge cases found in review).


def test_a_contact_on_a_vertex_in_the_middle_of_an_edge_gets_the_edge_normal():
    doc = {
        "slider": {
            "shape": {"type": "polygon", "vertices": [[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1]]},
            "mass": 1.0,
            "mu_ground": 0.35,
        },
        "pusher": {"mu": 0.3, "contacts": [[0.5, 0.0]], "velocity": [0.0, 0.05]},
    }
    assert parse_push(doc).normals.tolist() == [[0.0, 1.0]]


def _square_doc(**slider):
    base = {"shape": {"type": "box", "size": [0.09, 0.09]}, "mass": 1.0, "mu_ground": 0.35}
    return {
        "slider": {**base, **slider},
        "pusher": {"mu": 0.3, "contacts": [[-0.045, 0.0]], "velocity": [0.05, 0.0]},
    }


@pytest.mark.parametrize(
    ("slider", "field"),
    [
        ({"mass": 1e-300}, "mass"),
        ({"pressure": {"points": [[0.0, 0.0]]}}, "pressure"),
        ({"shape": {"type": "box", "size": [1e-200, 1e-200]}}, "size"),
    ],
)
def test_degenerate_sliders_name_the_field_and_the_section(slider, field):
    with pytest.raises(InputError) as err:
        parse_push(_square_doc(**slider), source="f.yaml")
    assert err.value.field == field
    assert str(err.value).startswith("f.yaml: slider")


def test_a_timestep_typo_is_refused_before_it_runs():
    doc = {**_square_doc(), "duration": 1.0, "timestep": 1e-6}
    with pytest.raises(InputError) as err:
        parse_push(doc)
    assert err.value.field == "timestep"
