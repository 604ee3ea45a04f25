"""Grasp-object files (docs/file-formats.md): the shipped examples load; bad files name the
field."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from contactmech.errors import ContactMechError, InputError
from contactmech.files.object_file import load_object, parse_object


def _example(name: str) -> Path:
    return Path(str(resources.files("contactmech") / "examples" / name))


def test_shipped_box_and_l_shape():
    box = load_object(_example("object_box.yaml"))
    assert box.kind == "polygon" and box.name == "box"
    assert box.area == pytest.approx(0.1 * 0.06) and np.allclose(box.centroid, 0.0)
    ell = load_object(_example("object_l_shape.yaml"))
    # two 1 cm legs: 0.1 x 0.01 plus 0.01 x 0.07
    assert ell.area == pytest.approx(0.1 * 0.01 + 0.01 * 0.07)


def test_disk_and_defaults(tmp_path):
    path = tmp_path / "d.yaml"
    path.write_text("shape: disk\nradius: 0.04\n")
    disk = load_object(path)
    assert disk.kind == "disk" and disk.radius == 0.04 and disk.name == "disk"
    assert np.array_equal(disk.center, [0.0, 0.0])


def test_json_polygon_clockwise_is_reoriented(tmp_path):
    path = tmp_path / "p.json"
    path.write_text('{"shape": "polygon", "vertices": [[0, 0], [0, 1], [1, 1], [1, 0]]}')
    poly = load_object(path)
    assert poly.area == pytest.approx(1.0)


@pytest.mark.parametrize(
    "data, field",
    [
        ({"shape": "cube"}, "shape"),
        ({"radius": 1.0}, "shape"),
        ({"shape": "disk"}, "radius"),
        ({"shape": "disk", "radius": -1.0}, "radius"),
        ({"shape": "disk", "radius": 1.0, "size": [1, 1]}, "size"),
        ({"shape": "box", "size": [1.0]}, "size"),
        ({"shape": "box", "size": [1.0, 0.0]}, "size"),
        ({"shape": "polygon"}, "vertices"),
        ({"shape": "polygon", "vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]}, "vertices"),
        ({"shape": "polygon", "vertices": [[0, 0], [1, "a"], [0, 1]]}, "vertices"),
        ({"shape": "disk", "radius": 1.0, "colour": "red"}, "colour"),
        ({"shape": "disk", "radius": 1.0, "name": 3}, "name"),
        ([1, 2], "(entry)"),
    ],
)
def test_bad_documents_name_the_field(data, field):
    with pytest.raises(InputError) as err:
        parse_object(data)
    assert err.value.field == field


def test_missing_file_is_a_contactmech_error(tmp_path):
    with pytest.raises(ContactMechError):
        load_object(tmp_path / "nope.yaml")


def test_solids(tmp_path):
    cyl = load_object(_example("object_cylinder.yaml"))
    assert cyl.kind == "cylinder" and cyl.dim == 3 and cyl.height == 0.12
    assert parse_object({"shape": "box", "size": [1, 2, 3]}).dim == 3
    assert parse_object({"shape": "sphere", "radius": 0.5}).kind == "sphere"
    with pytest.raises(InputError) as err:
        parse_object({"shape": "sphere", "radius": 0.5, "height": 1.0})
    assert err.value.field == "height"
