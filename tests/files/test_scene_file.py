"""The scene-file reader ``load_scene`` (docs/file-formats.md, scene files).

The ``simulate`` command is tested in tests/cli/test_simulate_cli.py.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from contactmech.dynamics.bodies import ShapeType
from contactmech.files.scene_file import load_scene

DATA = Path(__file__).resolve().parents[1] / "data" / "scenes"
GOOD = (DATA / "good.yaml").read_text()


def write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_load_scene_reads_every_field(tmp_path: Path) -> None:
    scene = load_scene(write(tmp_path, GOOD))
    assert scene.timestep == 0.01 and scene.duration == 0.2 and scene.gravity == (0.0, -9.81)
    box, tri = scene.bodies
    assert box.shape.type is ShapeType.BOX and box.velocity.tolist() == [1.0, 0.0]
    assert tri.shape.type is ShapeType.POLYGON and tri.mu == 0.5  # default
    assert scene.static[0].type is ShapeType.HALFPLANE


def test_shipped_examples_load() -> None:
    folder = resources.files("contactmech") / "examples"
    names = [p.name for p in folder.iterdir() if p.name.startswith("scene_")]
    assert len(names) >= 3
    for name in names:
        with resources.as_file(folder / name) as path:
            scene = load_scene(path)
            assert scene.bodies or scene.robots
