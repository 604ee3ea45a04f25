"""A key written twice in one mapping is an error in every reader, naming the key and both lines.

Source: YAML 1.2 §3.2.1.1 ("the content of a mapping node is an unordered set of key/value
node pairs, with the restriction that each of the keys is unique") and RFC 8259 §4 ("the
names within an object SHOULD be unique"); PyYAML and json keep the last silently, so
``mass: 1`` then ``mass: 100`` ran with 100.
"""

from __future__ import annotations

import importlib.resources
import json

import pytest

import contactmech.cli as cli
from contactmech.errors import FileFormatError
from contactmech.schema import read_document

EXAMPLES = importlib.resources.files("contactmech") / "examples"

#: One shipped file per command that reads YAML: every reader goes through read_document.
COMMANDS = [
    ("simulate", "scene_incline.yaml"),
    ("push", "push_square.yaml"),
    ("push-mpc", "push_mpc_line.yaml"),
    ("plan", "plan_trajopt_point_mass.yaml"),
    ("plan", "plan_balance.yaml"),
    ("plan-push", "push_plan.yaml"),
    ("plan-grasp", "object_box.yaml"),
    ("grasp", "grasps.yaml"),
    ("dmp", "dmp_reach.yaml"),
]


def _with_duplicate(tmp_path, name):
    lines = (EXAMPLES / name).read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if line and line[0].isalpha())
    key = lines[first].split(":")[0]
    path = tmp_path / name
    path.write_text("\n".join([*lines, lines[first]]) + "\n")
    return path, key, first + 1, len(lines) + 1


@pytest.mark.parametrize(("command", "name"), COMMANDS)
def test_every_command_refuses_a_duplicate_key_with_both_lines(tmp_path, capsys, command, name):
    path, key, first, second = _with_duplicate(tmp_path, name)
    if name == "dmp_reach.yaml":  # its demonstration is beside it
        (tmp_path / "dmp_demonstration.csv").write_text(
            (EXAMPLES / "dmp_demonstration.csv").read_text()
        )
    status = cli.main([command, str(path)])
    out, err = capsys.readouterr()
    assert status == 2 and out == "" and len(err.splitlines()) == 1, err
    assert f"duplicate key '{key}' at lines {first} and {second}" in err and str(path) in err


def test_nested_duplicates_and_json(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("bodies:\n  - name: a\n    mass: 1\n    mass: 100\n")
    with pytest.raises(FileFormatError, match="duplicate key 'mass' at lines 3 and 4"):
        read_document(path)
    path = tmp_path / "s.json"
    path.write_text('{"bodies": [{"mass": 1, "mass": 100}]}')
    with pytest.raises(FileFormatError, match="duplicate key 'mass'"):
        read_document(path)
    path.write_text(json.dumps({"a": {"mass": 1}, "b": {"mass": 2}}))  # one per mapping: fine
    assert read_document(path)["b"] == {"mass": 2}


def test_a_merged_key_may_be_overridden(tmp_path):
    """``<<: *anchor`` then the key: YAML's merge key, an override on purpose."""
    path = tmp_path / "m.yaml"
    path.write_text("base: &b {x: 1, y: 2}\nc:\n  <<: *b\n  x: 3\n")
    assert read_document(path)["c"] == {"x": 3, "y": 2}
