"""Every size a user gives grasp synthesis is capped before any work (the issue's
``--contacts 100000``: a 146 TiB allocation; ``--samples 10**8``: no end).

Source: the caps and the memory estimate of :mod:`contactmech.grasp.synthesis`
(:data:`MAX_SAMPLES`, :data:`MAX_CONTACTS`, :func:`grasp_memory`) and
:data:`contactmech.grasp.dataset.MAX_GRASPS_PER_OBJECT`.
"""

from __future__ import annotations

import importlib.resources

import numpy as np
import pytest

import contactmech.cli as cli
import contactmech.grasp.synthesis as synthesis
from contactmech.errors import InputError
from contactmech.grasp.objects import box_object
from contactmech.grasp.synthesis import (
    MAX_CONTACTS,
    MAX_SAMPLES,
    check_grasp_sizes,
    grasp_memory,
    plan_grasps,
)

BOX = importlib.resources.files("contactmech") / "examples" / "object_box.yaml"


@pytest.fixture
def no_sampling(monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("sampling started before the sizes were checked")

    monkeypatch.setattr(synthesis, "sample_point_grasps", never)
    monkeypatch.setattr(synthesis, "sample_antipodal_grasps", never)


def test_caps_are_checked_before_sampling(no_sampling):
    box = box_object(0.1, 0.06)
    with pytest.raises(InputError, match="samples"):
        plan_grasps(box, samples=MAX_SAMPLES + 1)
    with pytest.raises(InputError, match="contacts"):
        plan_grasps(box, gripper="points", contacts=100_000)
    check_grasp_sizes(MAX_SAMPLES, MAX_CONTACTS, 2)  # the caps themselves fit the memory


def test_the_memory_estimate_grows_with_every_size():
    """samples × contacts × (edges + 2) generators × wrench dimension × 8 bytes × 4 copies."""
    assert grasp_memory(1000, 3, 3) == 1000 * 3 * 10 * 6 * 8 * 4
    assert grasp_memory(2000, 3, 3) == 2 * grasp_memory(1000, 3, 3)
    assert grasp_memory(1000, 3, 2) == grasp_memory(1000, 3, 3) // 2
    with pytest.raises(InputError, match="GiB"):
        check_grasp_sizes(MAX_SAMPLES, MAX_CONTACTS, 3)


def test_point_grasp_widths_are_the_widest_pair():
    plan = plan_grasps(box_object(0.1, 0.06), gripper="points", contacts=4, samples=50, top=3)
    for g in plan.grasps:
        d = np.linalg.norm(g.points[:, None, :] - g.points[None, :, :], axis=2)
        assert g.width == pytest.approx(d.max(), rel=1e-12)


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["plan-grasp", BOX, "--gripper", "points", "--contacts", "100000"], "--contacts"),
        (["plan-grasp", BOX, "--samples", "100000000"], "--samples"),
        (["grasp-dataset", BOX, "--grasps-per-object", "100000000"], "--grasps-per-object"),
    ],
)
def test_the_cli_names_the_flag_and_stops_at_once(capsys, tmp_path, no_sampling, args, flag):
    extra = ["--out", str(tmp_path / "d.parquet")] if args[0] == "grasp-dataset" else []
    status = cli.main([str(a) for a in args] + extra)
    out, err = capsys.readouterr()
    assert status == 2 and out == "" and len(err.splitlines()) == 1
    assert f"field '{flag}'" in err and "must be <=" in err
