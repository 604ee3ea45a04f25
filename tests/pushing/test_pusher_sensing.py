"""The pusher's force/torque sensor in quasi-static pushing (contactmech.pushing.pusher_sensing):
a straight centred push reads -μ m g (the limit surface at pure translation, Goyal, Ruina &
Papadopoulos 1991); a point pusher feels no moment about its own contact point (a point
force has none); the reading stays in the pusher's Coulomb cone and on its edge while the
pusher slides (Mason 1986's motion cone); and ``push --csv`` feeds ``identify``, which
recovers the pusher's μ from the sliding steps."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from contactmech.cli import main
from contactmech.constants import STANDARD_GRAVITY

MASS, MU_GROUND, MU_PUSHER = 1.053, 0.35, 0.3


def _push_file(tmp_path, velocity, contact=(-0.045, 0.0), sensors=None, h=0.02) -> str:
    doc = {
        "slider": {"shape": {"type": "box", "size": [0.09, 0.09]}, "mass": MASS,
                   "mu_ground": MU_GROUND},
        "pusher": {"mu": MU_PUSHER, "contacts": [list(contact)], "velocity": list(velocity),
                   "frame": "slider"},
        "duration": 0.4,
        "timestep": h,
        "sensors": sensors if sensors is not None else [
            {"type": "force_torque", "name": "ft", "frame": "body"}],
    }  # fmt: skip
    path = tmp_path / "push.yaml"
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def _sensors(capsys, argv) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)["sensors"]


def test_a_straight_centred_push_reads_minus_mu_m_g(tmp_path, capsys) -> None:
    path = _push_file(tmp_path, [0.05, 0.0])
    ft = np.array(_sensors(capsys, ["push", path, "--json"])["ft"]["readings"])
    assert ft.shape == (20, 3)
    np.testing.assert_allclose(ft, [[-MU_GROUND * MASS * STANDARD_GRAVITY, 0.0, 0.0]] * 20,
                               atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("velocity", [[0.05, 0.01], [0.03, 0.05], [0.04, -0.06]])
def test_a_point_pusher_feels_no_moment_and_stays_in_its_cone(tmp_path, capsys, velocity) -> None:
    path = _push_file(tmp_path, velocity, contact=(-0.045, 0.015))
    ft = np.array(_sensors(capsys, ["push", path, "--json"])["ft"]["readings"])
    np.testing.assert_allclose(ft[:, 2], 0.0, atol=1e-12)
    fn, ft_ = -ft[:, 0], ft[:, 1]  # body frame: the face normal into the slider is +x
    assert np.all(fn > 0)
    assert np.all(np.abs(ft_) <= MU_PUSHER * fn * (1 + 1e-9))
    sliding = abs(velocity[1] / velocity[0]) > 1.0  # outside this contact's motion cone
    if sliding:
        np.testing.assert_allclose(np.abs(ft_), MU_PUSHER * fn, rtol=1e-6)


def test_push_csv_feeds_identify_the_pusher_friction(tmp_path, capsys) -> None:
    """200 sliding steps with 1 % force noise (σ = 0.036 N on a 3.6 N push): μ within 1 %
    and 3 standard errors (the issue's check for pusher logs)."""
    sensors = [{"type": "force_torque", "name": "ft", "noise": [0.036, 0.0], "seed": 4}]
    path = _push_file(tmp_path, [0.03, 0.05], sensors=sensors, h=0.002)
    csv = tmp_path / "push.csv"
    assert main(["push", path, "--csv", str(csv)]) == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:9] == ["t", "x", "y", "theta", "force_x", "force_y", "normal_x", "normal_y",
                          "slip_speed"] and header[9:] == ["ft.fx", "ft.fy", "ft.tau"]  # fmt: skip
    (tmp_path / "id.yaml").write_text("problem: friction\ndata: push.csv\n")
    capsys.readouterr()
    assert main(["identify", str(tmp_path / "id.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["samples"] == 200
    assert abs(out["mu"] - MU_PUSHER) <= min(0.01 * MU_PUSHER, 3 * out["std_error"] + 1e-12)


def test_push_mpc_reads_the_pusher_on_the_plant(tmp_path, capsys) -> None:
    doc = {
        "slider": {"shape": {"type": "box", "size": [0.09, 0.09]}, "mass": MASS,
                   "mu_ground": MU_GROUND},
        "pusher": {"mu": MU_PUSHER, "face": "left"},
        "reference": {"type": "line", "speed": 0.05, "heading": 0.0},
        "initial_offset": [0.0, 0.0, 0.1, 0.0],
        "mpc": {"horizon": 10, "dt": 0.05},
        "duration": 0.5,
        "sensors": [{"type": "force_torque", "frame": "body"}],
    }  # fmt: skip
    path = tmp_path / "mpc.yaml"
    path.write_text(yaml.safe_dump(doc))
    assert main(["push-mpc", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ft = np.array(out["sensors"]["pusher_force_torque"]["readings"])
    assert ft.shape == (len(out["inputs"]), 3)
    moving = np.hypot(*np.array(out["inputs"]).T) > 0
    fn, ft_ = -ft[moving, 0], ft[moving, 1]
    assert np.all(fn > 0) and np.all(np.abs(ft_) <= MU_PUSHER * fn * (1 + 1e-9))
    np.testing.assert_allclose(ft[:, 2], 0.0, atol=1e-12)


@pytest.mark.parametrize(
    ("entry", "field"),
    [
        ({"type": "tactile", "taxels": 3, "spacing": 0.01}, "type"),
        ({"type": "force_torque", "body": "slider"}, "body"),
        ({"type": "force_torque", "colour": "red"}, "colour"),
    ],
)
def test_bad_pusher_sensors_are_one_line_and_exit_2(tmp_path, capsys, entry, field) -> None:
    path = _push_file(tmp_path, [0.05, 0.0], sensors=[entry])
    assert main(["push", path]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"'{field}'" in err
