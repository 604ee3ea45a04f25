"""The grasp-file reader ``load_grasps`` (docs/file-formats.md, grasp files).

The ``grasp`` command is tested in tests/cli/test_grasp_cli.py.
"""

from __future__ import annotations

from pathlib import Path

from contactmech import Grasp, force_closure, load_grasps

DATA = Path(__file__).resolve().parents[1] / "data" / "grasps"


def test_load_grasps_normalises_and_defaults():
    grasps = load_grasps(DATA / "several.yml")
    hard = grasps[2]
    assert hard.contacts[0].normal.tolist() == [1.0, 0.0, 0.0]
    assert hard.contacts[0].normal_length == 2.0
    assert hard.friction_edges == 8 and hard.center.tolist() == [0.0, 0.0, 0.0]
    soft = grasps[3]
    assert soft.friction_edges == 4
    assert soft.contacts[0].frame()[:, 1].tolist() == [0.0, 1.0, 0.0]


def test_grasp_file_name():
    g = load_grasps_text(
        "grasps:\n  - name: e\n    contacts:\n"
        "      - {point: [-1, 0, 0], normal: [1, 0, 0], mu: 0.5, model: soft_elliptic,"
        " torsion: 0.05}\n"
        "      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.5, model: soft_elliptic,"
        " torsion: 0.05}\n"
    )
    assert [c.model.value for c in g.contacts] == ["soft_elliptic"] * 2
    assert force_closure(g).closed and force_closure(g, exact=True).closed


def load_grasps_text(text: str) -> Grasp:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "g.yaml"
        path.write_text(text)
        return load_grasps(path)[0]
