"""Errors name the file and the key as the file writes it (docs/file-formats.md: bad input is
one line naming the file and the field), also for checks that run after reading: the
simulator's speed guard (c = 299,792,458 m/s, CODATA) on a kinematic body's path."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

FLOOR = {"type": "halfplane", "point": [0, 0], "normal": [0, 1], "mu": 0.5}


def _kinematic(path: list[list[float]]) -> dict[str, object]:
    body = {"name": "finger", "kinematic": True, "shape": {"type": "circle", "radius": 0.05}}
    return {
        "timestep": 0.01,
        "duration": 0.02,
        "static": [FLOOR],
        "bodies": [{**body, "path": path}],
    }


CASES = [
    # a row 1e140 m from the one before it, 0.01 s later: faster than light into row 1
    ("fast_row.yaml", _kinematic([[0, 0, 0.5, 0], [0.01, 1e140, 0.5, 0]]), "'path[1]'"),
    # the turn of row 1 moves the rim faster than light: the twist the guard sees is the path's
    ("fast_turn.yaml", _kinematic([[0, 0, 0.5, 0], [0.01, 0, 0.5, 1e140]]), "'path'"),
    (
        "spatial_row.yaml",
        {
            "dimension": 3,
            "timestep": 0.01,
            "duration": 0.02,
            "bodies": [
                {
                    "name": "finger",
                    "kinematic": True,
                    "shape": {"type": "sphere", "radius": 0.05},
                    "path": [[0, 0, 0, 0.5, 1, 0, 0, 0], [0.01, 0, 1e140, 0.5, 1, 0, 0, 0]],
                }
            ],
        },
        "'path[1]'",
    ),
]


@pytest.mark.parametrize(("name", "doc", "key"), CASES, ids=[c[0] for c in CASES])
def test_message_names_file_and_key(
    run_cli, tmp_path: Path, name: str, doc: object, key: str
) -> None:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    status, _, err = run_cli("simulate", path)
    assert status == 2, err
    assert len(err.splitlines()) == 1
    assert name in err and key in err and "'velocity'" not in err, err
