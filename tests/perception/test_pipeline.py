"""The whole pipeline on a rendered table scene whose poses are known by construction, and the
``perceive`` command's input checking."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.files.perceive_file import load_scene, parse_scene
from contactmech.perception.cloud_grasps import clear_of_plane
from contactmech.perception.pipeline import perceive

from .conftest import EXAMPLES

SCENE = EXAMPLES / "perceive_table.yaml"
#: Rotationally symmetric objects: judged by ADD-S (Hinterstoisser et al. 2012).
SYMMETRIC = {"can", "box"}


@pytest.fixture(scope="module")
def small_scene(tmp_path_factory):
    """The shipped scene at a quarter of the pixels (320 x 240, same field of view)."""
    folder = tmp_path_factory.mktemp("scene")
    for name in ("object_l_shape.yaml", "object_cylinder.yaml", "object_box.yaml"):
        shutil.copy(EXAMPLES / name, folder / name)
    text = SCENE.read_text().replace("fx: 525", "fx: 262.5")
    text = text.replace("width: 640", "width: 320").replace("height: 480", "height: 240")
    (folder / "scene.yaml").write_text(text)
    return folder / "scene.yaml"


def test_pipeline_recovers_every_pose_and_grasps_hold(small_scene):
    """Three objects on a table with 1.5 mm (at 1 m) sensor noise: every pose within 5 mm and
    3 deg (ADD-S within 5 mm for the symmetric can and box), and the best grasp of each,
    planned on the estimate, is in force closure on the true object."""
    out = perceive(load_scene(small_scene), grasp=True)
    assert out.table is not None and out.table.success
    assert [o.name for o in out.objects] == ["l_shape", "can", "box"]
    for o in out.objects:
        assert o.result.success, o.result.message
        e = o.errors
        assert e is not None
        if o.name in SYMMETRIC:
            assert e["adds"] < 0.005
        else:
            assert e["translation"] < 0.005 and math.degrees(e["rotation"]) < 3
        assert o.grasps and o.grasps[0].true_force_closure is True
        # the planner respects the table: no finger goes through its plane
        side = 1.0 if out.table.normal[2] > 0 else -1.0
        points = np.stack([g.points for g in o.grasps])
        assert clear_of_plane(points, side * out.table.normal, side * out.table.offset).all()


class Done:
    def __init__(self, code: int, out: str, err: str) -> None:
        self.returncode, self.stdout, self.stderr = code, out, err


@pytest.fixture
def run_cli(run_cli):
    """``contactmech perceive ARGS`` through the shared ``run_cli`` (tests/conftest.py), as
    a :class:`Done`."""

    def run(*args: str) -> Done:
        return Done(*run_cli("perceive", *args))

    return run


@pytest.fixture(scope="module")
def tiny_scene(tmp_path_factory):
    """The L-shape alone on the table, 160 x 120 pixels: the command's fast case."""
    folder = tmp_path_factory.mktemp("tiny")
    shutil.copy(EXAMPLES / "object_l_shape.yaml", folder / "object_l_shape.yaml")
    (folder / "scene.yaml").write_text(
        "camera: {fx: 131.25, width: 160, height: 120, position: [0.3, 0.0, 0.35],"
        " look_at: [0.0, 0.0, 0.0]}\n"
        "table: {size: [0.6, 0.6]}\n"
        "objects:\n"
        "  - {file: object_l_shape.yaml, thickness: 0.03, position: [-0.03, -0.04, 0.015]}\n"
        "seed: 0\n"
    )
    return folder / "scene.yaml"


def test_cli_json_and_bad_files(tiny_scene, tmp_path, run_cli):
    """--json has the fields the command documents; bad files (an unknown key, NaN
    intrinsics, a camera that sees none of the objects) give one line and exit 2."""
    done = run_cli(str(tiny_scene), "--json")
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["clusters"] and len(doc["objects"]) == 1
    first = doc["objects"][0]
    for key in ("position", "orientation", "rmse", "fitness", "status", "success", "errors"):
        assert key in first
    assert first["success"] and first["errors"]["translation"] < 0.005
    # grasps without a model: the L-shape seen from above offers no antipodal pair in its
    # cloud (no two opposite faces in view), and none is claimed
    free = run_cli(str(tiny_scene), "--json", "--grasp", "model-free")
    assert free.returncode == 0, free.stderr
    assert "grasps" not in json.loads(free.stdout)["objects"][0]
    text = tiny_scene.read_text()
    cases = {
        "unknown.yaml": text.replace("seed: 0", "seed: 0\ncolour: red"),
        "nan.yaml": text.replace("fx: 131.25", "fx: .nan"),
        "blind.yaml": text.replace("look_at: [0.0, 0.0, 0.0]", "look_at: [1.0, 0.0, 0.35]"),
    }
    shutil.copy(tiny_scene.parent / "object_l_shape.yaml", tmp_path / "object_l_shape.yaml")
    for name, body in cases.items():
        (tmp_path / name).write_text(body)
        bad = run_cli(str(tmp_path / name))
        assert bad.returncode == 2, (name, bad.stdout, bad.stderr)
        assert len(bad.stderr.strip().splitlines()) == 1 and "Traceback" not in bad.stderr
    assert "sees none" in bad.stderr
    with pytest.raises(SystemExit) as stop:  # an unknown mode is a usage error
        run_cli(str(tiny_scene), "--grasp", "nonsense")
    assert stop.value.code == 2


def test_scene_reader_names_the_field():
    base = {"camera": {"fx": 100, "position": [1, 0, 1], "look_at": [0, 0, 0]}}
    with pytest.raises(InputError, match="objects"):
        parse_scene(base | {"objects": []})
    with pytest.raises(InputError, match="position"):
        parse_scene(base | {"objects": [{"shape": "sphere", "radius": 0.05}]})
    with pytest.raises(InputError, match="pose"):
        cam = {"fx": 100, "pose": [[1, 0, 0, 0]] * 4}
        parse_scene({"camera": cam, "objects": [{"shape": "sphere", "radius": 0.05}]})
