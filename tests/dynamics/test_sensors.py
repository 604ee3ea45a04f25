"""Force/torque and tactile sensors in the planar simulator (contactmech.dynamics.sensors),
checked against Newton's laws: a resting body's contact impulse over a step is ``m g h``
(statics), a free body's contact impulse is its momentum change ``m Δv`` and ``I Δω``
(impulse–momentum), the pusher feels the negative of what it gives (Newton's third law), and
an arm's link reads the static force its joint torques predict (``τ = J_pᵀ f``, as
tests/dynamics/test_robots.py)."""

from __future__ import annotations

import numpy as np
import pytest
from contactmech.control.joint_pd import JointPD
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.cli import main
from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.controller import RobotState
from contactmech.dynamics.robot_step import Robot
from contactmech.dynamics.sensors import ForceTorqueSensor, TactileSensor
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.errors import InputError
from contactmech.kinematics import PlanarFinger, joint_torques

FLOOR = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
G = 9.81


def _resting(sensors, h: float = 0.01, steps: int = 20) -> Scene:
    box = Body("box", Shape.box(0.2, 0.1), mass=2.0, position=[0, 0.05], angle=0.0)
    return Scene([box], [FLOOR], timestep=h, duration=h * steps, sensors=sensors)


@pytest.mark.parametrize("engine", ["reference", "compiled"])
def test_a_resting_box_reads_its_weight_exactly(engine: str) -> None:
    """Statics: the floor's impulse per step is m g h, so F = m g, no moment about the
    centroid; the bottom tactile row sums to m g, shared between the two corner cells."""
    ft = ForceTorqueSensor("ft", "box", frame="body")
    row = TactileSensor("skin", "box", taxels=4, spacing=0.05, origin=[0, -0.05])
    traj = simulate(_resting([ft, row]), engine=engine)
    np.testing.assert_allclose(traj.sensors["ft"], [[0.0, 2.0 * G, 0.0]] * 20, atol=1e-9)
    skin = traj.sensors["skin"]
    assert skin.shape == (20, 4)
    np.testing.assert_allclose(skin.sum(axis=1), 2.0 * G, rtol=1e-12)
    np.testing.assert_allclose(skin[:, [0, 3]], G, rtol=1e-9)  # symmetric corners
    np.testing.assert_allclose(skin[:, 1:3], 0.0, atol=1e-12)


def test_both_engines_read_the_same_on_a_tumbling_box() -> None:
    """One implementation: the compiled step's contacts and impulses give the reference
    step's readings (to rounding), noise included (same seeds)."""
    box = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.2], angle=0.4,
               velocity=[0.5, 0.0], angular_velocity=2.0)  # fmt: skip
    sensors = [ForceTorqueSensor("ft", "box", noise=[0.1, 0.01], seed=3),
               TactileSensor("skin", "box", taxels=5, spacing=0.04, origin=[0, -0.05])]  # fmt: skip
    scene = Scene([box], [FLOOR], timestep=0.002, duration=0.4, sensors=sensors)
    ref, comp = simulate(scene, engine="reference"), simulate(scene, engine="compiled")
    for name in ("ft", "skin"):
        np.testing.assert_allclose(comp.sensors[name], ref.sensors[name], atol=1e-6)
    assert np.abs(ref.sensors["skin"]).max() > 1.0  # it did land on the instrumented face


def test_a_pushed_box_reads_the_pusher_impulse_and_the_pusher_its_negative() -> None:
    """No gravity, no floor: the box's only contact is the pusher's, so its reading is
    m Δv / h and I Δω / h (impulse–momentum), and the kinematic pusher reads the negative
    force (third law) with the moment of that force about its own centre."""
    box = Body("box", Shape.box(0.1, 0.1), mass=0.7, position=[0.06, 0.01])
    pusher = Body("pusher", Shape.circle(0.01), 1.0, kinematic=True,
                  path=[[0, 0.0, 0.0, 0.0], [1, 0.3, 0.0, 0.0]])  # fmt: skip
    sensors = [ForceTorqueSensor("box_ft", "box"), ForceTorqueSensor("tool", "pusher")]
    h = 0.005
    scene = Scene([box, pusher], [], timestep=h, duration=0.2, gravity=[0, 0],
                  sensors=sensors)  # fmt: skip
    traj = simulate(scene)
    dv = np.diff(traj.twists[:, 0], axis=0)
    inertia = scene.bodies[0].inertia
    np.testing.assert_allclose(traj.sensors["box_ft"][:, :2], 0.7 * dv[:, :2] / h, atol=1e-9)
    np.testing.assert_allclose(traj.sensors["box_ft"][:, 2], inertia * dv[:, 2] / h, atol=1e-9)
    assert traj.sensors["box_ft"][:, 0].max() > 1.0  # it was pushed
    np.testing.assert_allclose(traj.sensors["tool"][:, :2], -traj.sensors["box_ft"][:, :2],
                               atol=1e-12)  # fmt: skip


class _Recording(JointPD):
    """Gravity compensation plus a static torque that keeps what the arm's sensors read."""

    def __init__(self, arm: PlanarArm, tau0: np.ndarray) -> None:
        super().__init__(arm, np.array([0.0, -G]), kp=0.0, kd=0.0, feedforward=tau0)
        self.seen: list[dict[str, np.ndarray]] = []

    def __call__(self, state: RobotState) -> np.ndarray:
        self.seen.append(dict(state.sensors))
        return super().__call__(state)


def test_an_arm_link_reads_the_floor_force_its_torques_predict() -> None:
    """The arm of tests/dynamics/test_robots.py pressing f = (2, -10) N on the floor with its
    capsule's end: link 1 reads the floor's force -f (world) and its moment about the link's
    centre, r x (-f) with r = (0, -(l2/2 + r)); a tactile row along the link puts the whole
    normal force (10 N) in its end cell; the controller sees the last step's readings."""
    r, l1, l2 = 0.025, 0.8, 0.6
    links = (Link(l1, 1.0, width=2 * r), Link(l2, 0.5, width=2 * r))
    arm = PlanarArm("arm", links=links, base=[0.0, l2 + r], q0=[0.0, -np.pi / 2])
    finger = PlanarFinger(lengths=[l1, l2 + r], base=[0.0, l2 + r])
    f = np.array([2.0, -10.0])
    ctrl = _Recording(arm, joint_torques([finger], [arm.q0], f[None, :]))
    sensors = [ForceTorqueSensor("wrist", "arm.link1"),
               TactileSensor("pad", "arm.link1", taxels=4, spacing=(l2 / 2 + r) / 2)]  # fmt: skip
    scene = Scene((), (FLOOR,), robots=[Robot(arm, ctrl)], timestep=1e-3, duration=0.02,
                  sensors=sensors)  # fmt: skip
    traj = simulate(scene)
    arm_ = (l2 / 2 + r) * np.array([0.0, -1.0])
    moment = arm_[0] * -f[1] - arm_[1] * -f[0]
    np.testing.assert_allclose(traj.sensors["wrist"], [[*-f, moment]] * 20, atol=1e-9)
    np.testing.assert_allclose(traj.sensors["wrist"][:, :2], traj.robots["arm"].link_forces[:, 1],
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(traj.sensors["pad"], [[0, 0, 0, 10.0]] * 20, atol=1e-9)
    assert ctrl.seen[0] == {} and np.allclose(ctrl.seen[5]["wrist"], traj.sensors["wrist"][4])


def test_noise_is_seeded_reproducible_and_of_the_stated_size() -> None:
    sensors = [ForceTorqueSensor("ft", "box", noise=[0.5, 0.05], seed=7)]
    a = simulate(_resting(sensors, steps=300)).sensors["ft"]
    b = simulate(_resting(sensors, steps=300)).sensors["ft"]
    other = [ForceTorqueSensor("ft", "box", noise=[0.5, 0.05], seed=8)]
    c = simulate(_resting(other, steps=300)).sensors["ft"]
    assert np.array_equal(a, b) and not np.allclose(a, c)
    err = a - [0.0, 2.0 * G, 0.0]
    # the sample std of 300 Gaussian draws is within 15 % of sigma (about 3.7 standard errors)
    np.testing.assert_allclose(err.std(axis=0), [0.5, 0.5, 0.05], rtol=0.15)
    assert np.all(np.abs(err.mean(axis=0)) < 4 * np.array([0.5, 0.5, 0.05]) / np.sqrt(300))


@settings(max_examples=30, deadline=None)
@given(
    u=st.floats(-3.0, 3.0),
    lateral=st.floats(-0.05, 0.05),
    force=st.floats(0.0, 100.0),
    angle=st.floats(-3.0, 3.0),
)
def test_tactile_cells_sum_to_the_covered_normal_force_and_peak_under_it(
    u: float, lateral: float, force: float, angle: float
) -> None:
    """The tent rule: a contact within the row gives all its normal force to the cells, at
    least half of it to the cell nearest under it; one beyond the row gives none."""
    row = TactileSensor("t", "b", taxels=5, spacing=0.01, origin=[0.01, 0.02])
    pose = np.array([0.3, -0.2, angle])
    c, s = np.cos(angle), np.sin(angle)
    local = np.array([0.01 + 0.01 * u, 0.02 + lateral])
    point = pose[:2] + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])
    cells = row.read(np.zeros((1, 2)), np.array([force]), point[None], pose)
    cell = u + 2.0  # position in cell units from the first centre
    if -0.5 <= cell <= 4.5:
        assert cells.sum() == pytest.approx(force, rel=1e-12, abs=1e-12)
        nearest = int(np.clip(np.round(cell), 0, 4))
        assert cells[nearest] >= 0.5 * force - 1e-9
    elif abs(cell + 0.5) > 1e-9 and abs(cell - 4.5) > 1e-9:
        assert not cells.any()


def test_bad_sensors_are_input_errors() -> None:
    with pytest.raises(InputError, match="target"):
        _resting([ForceTorqueSensor("ft", "crate")])
    with pytest.raises(InputError, match="unique"):
        _resting([ForceTorqueSensor("ft", "box"), ForceTorqueSensor("ft", "box")])
    with pytest.raises(InputError, match="frame"):
        ForceTorqueSensor("ft", "box", frame="camera")
    with pytest.raises(InputError, match="taxels"):
        TactileSensor("t", "box", taxels=0, spacing=0.01)


_SCENE = """timestep: 0.01
duration: 0.05
static: [{type: halfplane, point: [0, 0], normal: [0, 1]}]
bodies:
  - {name: box, shape: {type: box, size: [0.2, 0.1]}, mass: 2.0, position: [0, 0.05]}
sensors:
"""


@pytest.mark.parametrize(
    ("entry", "field"),
    [
        ("{type: force_torque, body: box, colour: red}", "colour"),
        ("{type: force_torque, body: crate}", "target"),
        ("{type: tactile, body: box, taxels: 3}", "spacing"),
        ("{type: sonar, body: box}", "type"),
        ("{type: force_torque, body: box, link: arm.link0}", "link"),
    ],
)
def test_bad_sensor_entries_are_one_line_and_exit_2(tmp_path, capsys, entry: str, field: str
                                                    ) -> None:  # fmt: skip
    path = tmp_path / "scene.yaml"
    path.write_text(_SCENE + f"  - {entry}\n")
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"'{field}'" in err and "scene.yaml" in err


def test_simulate_json_and_csv_carry_the_readings(tmp_path, capsys) -> None:
    path = tmp_path / "scene.yaml"
    tactile = "{type: tactile, body: box, taxels: 2, spacing: 0.1, origin: [0, -0.05]}"
    path.write_text(_SCENE + f"  - {{type: force_torque, body: box, name: ft}}\n  - {tactile}\n")
    csv = tmp_path / "run.csv"
    assert main(["simulate", str(path), "--json", "--csv", str(csv)]) == 0
    import json

    report = json.loads(capsys.readouterr().out)["sensors"]
    assert report["ft"]["final"] == pytest.approx([0.0, 2.0 * G, 0.0], abs=1e-9)
    assert report["box_tactile"]["columns"] == ["box_tactile.p1", "box_tactile.p2"]
    lines = csv.read_text().splitlines()
    header = lines[0].split(",")
    assert header[-5:] == ["ft.fx", "ft.fy", "ft.tau", "box_tactile.p1", "box_tactile.p2"]
    assert lines[1].split(",")[-5:] == ["nan"] * 5 and len(lines) == 7
    assert float(lines[-1].split(",")[-4]) == pytest.approx(2.0 * G)


_SLIDE = """timestep: 0.002
duration: 0.4
static: [{type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.4}]
bodies:
  - {name: box, shape: {type: box, size: [0.2, 0.1]}, mass: 2.0, position: [0, 0.05],
     velocity: [0.5, 0], force: [10, 0], mu: 0.4}
sensors:
  - {type: force_torque, body: box, name: ft, noise: [0.196, 0.0], seed: 2}
"""


def test_simulate_csv_feeds_identify_the_table_friction(tmp_path, capsys) -> None:
    """A box driven across the floor slides all along (10 N > mu m g = 7.8 N): its F/T
    sensor (1 % of m g noise) in simulate --csv gives identify mu within 1 % and 3 standard
    errors (Coulomb's law f_t = mu f_n while sliding)."""
    (tmp_path / "slide.yaml").write_text(_SLIDE)
    assert main(["simulate", str(tmp_path / "slide.yaml"), "--csv", str(tmp_path / "s.csv")]) == 0
    (tmp_path / "id.yaml").write_text("problem: friction\ndata: s.csv\nsensor: ft\nslider: box\n")
    capsys.readouterr()
    assert main(["identify", str(tmp_path / "id.yaml"), "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["success"] and out["samples"] == 200  # row 0 (no reading yet) skipped
    assert abs(out["mu"] - 0.4) <= min(0.004, 3 * out["std_error"])
    (tmp_path / "bad.yaml").write_text("problem: friction\ndata: s.csv\nslider: box\n")
    assert main(["identify", str(tmp_path / "bad.yaml")]) == 2
    assert "'slider'" in capsys.readouterr().err
