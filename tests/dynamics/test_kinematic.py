"""Kinematic scene bodies: prescribed motion, infinite mass (notes §2.4.2).

Closed forms: a box pushed at constant speed moves with the pusher; released at speed v it
slides v^2 / (2 mu g) (Coulomb, notes §2.4.1), less v h / 2 under semi-implicit Euler
(see contactmech.dynamics.simulate's doctest).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import contactmech.cli as cli
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.kinematic import path_pose, validate_path
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.errors import InputError
from contactmech.files.scene_file import scene_from_dict

G = 9.81
FLOOR = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.4)


def _push_scene(speed: float, until: float, duration: float, h: float = 0.005) -> Scene:
    """A 0.2 m, 1 kg box on the floor (mu 0.4), a frictionless circle moving at ``speed``
    along its mid-height from 0.05 m behind its face for ``until`` seconds, then stopping."""
    box = Body("box", Shape.box(0.2, 0.2), 1.0, position=[0.0, 0.1], mu=0.4)
    start = -0.1 - 0.01 - 0.05
    path = [[0, start, 0.1, 0], [until, start + speed * until, 0.1, 0]]
    finger = Body("finger", Shape.circle(0.01), 1.0, mu=0.0, kinematic=True, path=path)
    return Scene((box, finger), (FLOOR,), timestep=h, duration=duration)


def test_kinematic_pusher_moves_the_box_at_its_speed():
    traj = simulate(_push_scene(0.2, until=2.0, duration=1.0))
    assert traj.lcp_failures == 0
    t = traj.times
    finger = traj.poses[:, 1]
    expected = np.array([path_pose(_push_scene(0.2, 2.0, 1.0).bodies[1].path, s) for s in t])
    assert np.allclose(finger, expected, atol=1e-12)  # exactly on its path
    pushing = t > 0.3  # contact at t = 0.25 s
    assert np.allclose(traj.twists[pushing, 0, 0], 0.2, atol=1e-9)  # box moves with it
    assert np.allclose(traj.poses[pushing, 0, 1], 0.1, atol=1e-6)  # stays on the floor
    assert np.allclose(traj.poses[pushing, 0, 2], 0.0, atol=1e-6)  # does not turn
    assert traj.poses[-1, 0, 0] == pytest.approx(0.2 * (1.0 - 0.25), abs=0.002)


def test_released_box_slides_the_coulomb_distance():
    """Pushed at 0.5 m/s, released at t = 0.6 s: slides v^2/(2 mu g) - v h/2 further."""
    v, h = 0.5, 0.005
    scene = _push_scene(v, until=0.6, duration=1.0, h=h)
    traj = simulate(scene)
    touch = 0.05 / v
    at_release = v * (0.6 - touch)
    slide = v * v / (2 * 0.4 * G) - v * h / 2
    assert traj.twists[-1, 0, 0] == pytest.approx(0.0, abs=1e-12)
    assert traj.poses[-1, 0, 0] == pytest.approx(at_release + slide, abs=2 * v * h)
    # it slid: the box kept moving after the pusher stopped
    assert traj.poses[-1, 0, 0] > traj.poses[-1, 1, 0] + 0.11 + 0.02


def test_kinematic_body_ignores_a_heavy_body_landing_on_it():
    """A fixed kinematic platform (no floor under it, gravity on) and a 1000 kg box dropped
    onto it: the platform does not move at all; the box comes to rest on top."""
    platform = Body("platform", Shape.box(1.0, 0.1), 1.0, position=[0, 0], kinematic=True)
    heavy = Body("heavy", Shape.box(0.2, 0.2), 1000.0, position=[0.1, 0.3], mu=0.5)
    traj = simulate(Scene((platform, heavy), (), timestep=0.005, duration=1.0))
    assert traj.lcp_failures == 0
    assert np.all(traj.poses[:, 0] == 0.0) and np.all(traj.twists[:, 0] == 0.0)
    assert traj.poses[-1, 1, 1] == pytest.approx(0.05 + 0.1, abs=1e-4)
    assert traj.twists[-1, 1] == pytest.approx([0, 0, 0], abs=1e-9)


def test_kinematic_body_passes_through_static_geometry():
    """Prescribed motion is not resolved against the floor (nothing could push it)."""
    path = [[0, 0, 0.5, 0], [1, 0, -0.5, 0]]
    sweep = Body("sweep", Shape.circle(0.1), 1.0, kinematic=True, path=path)
    traj = simulate(Scene((sweep,), (FLOOR,), timestep=0.01, duration=1.0))
    assert traj.lcp_failures == 0 and traj.poses[-1, 0, 1] == pytest.approx(-0.5)
    assert np.all(traj.contact_counts == 0) and np.all(traj.energy == 0.0)


def test_rotating_kinematic_paddle_pushes_with_its_contact_velocity():
    """A paddle turning about its centre: the LCP sees the rotation's point velocity."""
    path = [[0, 0, 0.3, 0], [1, 0, 0.3, 2.0]]
    paddle = Body("paddle", Shape.box(0.6, 0.02), 1.0, kinematic=True, path=path)
    ball = Body("ball", Shape.circle(0.02), 0.1, position=[0.2, 0.33], mu=0.0)
    traj = simulate(Scene((paddle, ball), (), timestep=0.002, duration=0.05, gravity=[0, 0]))
    assert traj.lcp_failures == 0
    assert traj.poses[-1, 0, 2] == pytest.approx(0.1)
    speed = traj.twists[-1, 1, :2]  # tip speed omega r = 2 * 0.2 = 0.4 m/s, away from it
    assert np.hypot(*speed) == pytest.approx(0.4, rel=0.05)


def test_compiled_engine_refuses_kinematic_bodies_and_auto_routes_them():
    scene = _push_scene(0.2, until=1.0, duration=0.05)
    with pytest.raises(InputError, match="kinematic bodies"):
        simulate(scene, engine="compiled")
    auto = simulate(scene, engine="auto")
    reference = simulate(scene, engine="reference")
    assert np.array_equal(auto.poses, reference.poses)


@given(
    st.lists(st.floats(0.01, 1.0), min_size=1, max_size=5),
    st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6),
    st.floats(0.0, 1.0),
)
def test_path_pose_interpolates_linearly_and_holds_its_ends(steps, coords, s):
    times = np.concatenate([[0.0], np.cumsum(steps)])
    rows = [[t, *coords[i % 2 * 3 : i % 2 * 3 + 3]] for i, t in enumerate(times)]
    path = validate_path(rows)
    for row in rows:
        assert np.allclose(path_pose(path, row[0]), row[1:])
    a, b = path[0], path[1]
    t = a[0] + s * (b[0] - a[0])
    assert np.allclose(path_pose(path, t), a[1:] + s * (b[1:] - a[1:]), atol=1e-12)
    assert np.allclose(path_pose(path, times[-1] + 5.0), rows[-1][1:])
    assert np.allclose(path_pose(path, -1.0), rows[0][1:])


def test_body_with_a_path_starts_on_it():
    body = Body("f", Shape.circle(0.1), 1.0, kinematic=True, path=[[0, 1, 2, 0], [2, 3, 2, 1]])
    assert body.pose.tolist() == [1.0, 2.0, 0.0]
    assert body.twist.tolist() == [1.0, 0.0, 0.5]
    with pytest.raises(InputError, match="needs kinematic"):
        Body("f", Shape.circle(0.1), 1.0, path=[[0, 1, 2, 0], [2, 3, 2, 1]])


SCENE = """
timestep: 0.01
duration: 0.1
static: [{type: halfplane, point: [0, 0], normal: [0, 1]}]
bodies:
  - {name: box, shape: {type: box, size: [0.2, 0.2]}, mass: 1, position: [0, 0.1]}
  - name: finger
    shape: {type: circle, radius: 0.01}
    kinematic: true
    path: PATH
"""


def _write(tmp_path: Path, path: str) -> Path:
    file = tmp_path / "scene.yaml"
    file.write_text(SCENE.replace("PATH", path))
    return file


def test_scene_file_reads_a_kinematic_body(tmp_path: Path):
    import yaml

    data = yaml.safe_load(SCENE.replace("PATH", "[[0, -0.2, 0.1, 0], [1, 0, 0.1, 0]]"))
    scene = scene_from_dict(data, "scene.yaml")
    finger = scene.bodies[1]
    assert finger.kinematic and finger.path.shape == (2, 4)
    assert finger.pose.tolist() == pytest.approx([-0.2, 0.1, 0.0])
    data["bodies"][1]["position"] = [0, 0]
    with pytest.raises(InputError, match="set by the path"):
        scene_from_dict(data, "scene.yaml")


def test_a_kinematic_pose_equal_to_the_path_start_is_accepted():
    """The path's first row is the pose at t = 0 (docs/file-formats.md, scene files): a
    ``position``/``angle`` equal to it is redundant, not an error; a different one names both
    the given and the path's value; a velocity stays the path's alone."""
    import yaml

    data = yaml.safe_load(SCENE.replace("PATH", "[[0, -0.2, 0.1, 0.3], [1, 0, 0.1, 0.3]]"))
    finger = data["bodies"][1]
    finger.update(position=[-0.2, 0.1], angle=0.3)
    assert scene_from_dict(data, "s.yaml").bodies[1].pose.tolist() == pytest.approx(
        [-0.2, 0.1, 0.3]
    )
    finger["position"] = [-0.2, 0.2]
    with pytest.raises(InputError, match=r"'position'.*\[-0.2, 0.1\].*\[-0.2, 0.2\]"):
        scene_from_dict(data, "s.yaml")
    finger.update(position=[-0.2, 0.1], angle=0.0)
    with pytest.raises(InputError, match=r"'angle'.*0.3.*got 0.0"):
        scene_from_dict(data, "s.yaml")
    del finger["angle"]
    finger["velocity"] = [0.2, 0.0]
    with pytest.raises(InputError, match=r"velocity.*set by the path"):
        scene_from_dict(data, "s.yaml")


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("[[0, 0, 0.1, 0], [0, 1, 0.1, 0]]", "strictly increasing"),
        ("[[1, 0, 0.1, 0], [0, 1, 0.1, 0]]", "strictly increasing"),
        ("[[0, 0, 0.1, 0], [1, .nan, 0.1, 0]]", "must be finite"),
        ("[[0, 0, 0.1, 0]]", "at least 2 rows"),
        ("[[0, 0, 0.1], [1, 0, 0.1]]", "rows [t, x, y, theta]"),
        ("oops", "rows [t, x, y, theta]"),
    ],
)
def test_bad_paths_give_one_line_and_exit_2(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    path: str,
    message: str,
):
    monkeypatch.setattr(cli, "SUBCOMMANDS", ("simulate",))
    assert cli.main(["simulate", str(_write(tmp_path, path))]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "body 'finger'" in err
    assert "field 'path'" in err and "scene.yaml" in err


def test_kinematic_body_follows_its_path_in_a_scene_with_robots():
    """Scenes with arms run the robot step (robot_step), which reads paths at each step's
    start time as the body step does: the kinematic pusher is on its path, and pushes the box
    exactly as without the (far away) arm."""
    from contactmech.dynamics.arm import Link, PlanarArm
    from contactmech.dynamics.robot_step import Robot

    plain = _push_scene(0.2, until=0.4, duration=0.6)  # stops at 0.4 s: the path has a kink
    arm = PlanarArm("arm", links=(Link(0.3, 1.0),), base=[5.0, 1.0], q0=[-np.pi / 2])
    with_arm = Scene(
        plain.bodies, plain.static, timestep=plain.timestep, duration=0.6, robots=[Robot(arm)]
    )
    a, b = simulate(plain, engine="reference"), simulate(with_arm)
    expected = np.array([path_pose(plain.bodies[1].path, s) for s in b.times])
    assert np.allclose(b.poses[:, 1], expected, atol=1e-12)
    assert np.allclose(b.poses[:, 0], a.poses[:, 0], atol=1e-9)
