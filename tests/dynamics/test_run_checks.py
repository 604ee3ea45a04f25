"""A run that did not do what was asked says so: the PD gain bound at the controller period and
the run checks (divergence, deep penetration, a kinematic body off its path).

Sources: the held-torque discretisation of ``q_dd = -k q`` under semi-implicit Euler and Jury's
stability test (derived in :mod:`contactmech.control.arm.stability`); at ``p = 1``, ``k_d = 0`` the
map is ``z² - (2 - k h²) z + 1``, whose roots leave the unit circle exactly when
``k h² > 4`` (the symplectic Euler bound ``ω h < 2``, e.g. Hairer, Lubich & Wanner,
*Geometric Numerical Integration*, §I.1); the criteria of :mod:`contactmech.dynamics.run_checks`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from contactmech.control.arm.joint_pd import JointPD
from contactmech.control.arm.stability import check_gains, stability_margin
from contactmech.dynamics.arm import Link, PlanarArm
from contactmech.dynamics.robot_step import Robot
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.dynamics.stewart_trinkle import StepStatus
from contactmech.errors import InputError
from contactmech.files.scene_file import scene_from_dict

H = 0.01
ARM = PlanarArm("arm", links=(Link(1.0, 1.0),), q0=[0.1])
INERTIA = float(ARM.mass_matrix(ARM.q0)[0, 0])  # about the joint: m (l² + w²)/12 + m (l/2)²


def _scene_doc(kp: float, kd: float, period: int = 1) -> dict:
    return {
        "timestep": H,
        "duration": 0.6,
        "gravity": [0.0, 0.0],
        "robots": [
            {
                "name": "arm",
                "links": [{"length": 1.0, "mass": 1.0}],
                "joint_angles": [0.1],
                "controller": {
                    "type": "joint_pd",
                    "kp": kp,
                    "kd": kd,
                    "target": [0.0],
                    "period": period,
                },
            }
        ],
    }


def _run(kp: float, kd: float = 0.0, steps: int = 60):
    pd = JointPD(ARM, np.zeros(2), kp=kp, kd=kd, target=[0.0])
    scene = Scene((), robots=[Robot(ARM, pd)], timestep=H, duration=steps * H, gravity=(0, 0))
    return simulate(scene)


def test_the_bound_is_where_the_undamped_loop_starts_to_diverge():
    """k h² = 3.8 oscillates with bounded amplitude; 4.2 grows by 1.56 per step."""
    below, above = 3.8 * INERTIA / H**2, 4.2 * INERTIA / H**2
    assert stability_margin(below / INERTIA, 0.0, H, 1) == pytest.approx(0.95)
    scene_from_dict(_scene_doc(below, 0.0))  # accepted
    with pytest.raises(InputError, match="kp") as info:
        scene_from_dict(_scene_doc(above, 0.0))
    assert "robot 'arm', controller" in str(info.value) and "< 4" in str(info.value)
    stable = _run(below)
    assert np.abs(stable.robots["arm"].q).max() < 1.0  # |q| stays of the order of q0 = 0.1
    assert stable.success
    unstable = _run(above)
    assert unstable.status is StepStatus.DIVERGED and not unstable.success
    assert "diverged" in unstable.message


def test_the_period_enters_the_bound():
    """Held over p steps: 2 d T + k T² / p < 4 with T = p h (the issue's kp = kd = 1e9 at 10 ms)."""
    scene_from_dict(_scene_doc(10.0, 2.0, period=5))
    with pytest.raises(InputError, match="kd"):  # 2 d T = 6 at T = 50 ms: the hold lags
        scene_from_dict(_scene_doc(100.0, 20.0, period=5))
    k = 0.9 * 4.0 * 5 / (5 * H) ** 2 * INERTIA  # margin 0.9 with kd = 0 at p = 5
    scene_from_dict(_scene_doc(k, 0.0, period=5))
    with pytest.raises(InputError, match="kp"):
        scene_from_dict(_scene_doc(k / 0.9 * 1.1, 0.0, period=5))
    with pytest.raises(InputError, match="kd"):
        scene_from_dict(_scene_doc(0.0, 2.1 * INERTIA / H))  # 2 d h > 4 alone
    with pytest.raises(InputError, match="unstable at the controller period"):
        scene_from_dict(_scene_doc(1e9, 1e9))


def test_controllers_without_rates_are_not_checked():
    class Opaque:
        period = 1

    check_gains(Opaque(), H)
    check_gains(None, H)


def test_a_penetration_of_half_a_link_radius_fails_the_run():
    traj = _run(10.0, 2.0, steps=5)
    assert traj.success
    scene = Scene((), robots=[Robot(ARM)], timestep=H)
    from contactmech.dynamics.run_checks import run_verdicts

    radius = ARM.links[0].width / 2
    assert run_verdicts(scene, dataclasses.replace(traj, max_penetration=0.4 * radius)) == ()
    verdicts = run_verdicts(scene, dataclasses.replace(traj, max_penetration=2 * radius))
    assert [v[0] for v in verdicts] == [StepStatus.PENETRATED]
    assert "thinnest link's radius" in verdicts[0][1]


PRESS = {
    "timestep": 0.01,
    "duration": 0.3,
    "static": [{"type": "halfplane", "point": [0, 0], "normal": [0, 1]}],
    "bodies": [
        {
            "name": "box",
            "shape": {"type": "box", "size": [0.2, 0.2]},
            "mass": 1.0,
            "position": [0, 0.1],
        },
        {
            "name": "press",
            "shape": {"type": "circle", "radius": 0.05},
            "kinematic": True,
            "path": [[0, 0, 0.25, 0], [1, 0, 0.05, 0]],
        },
    ],
}


def test_a_kinematic_body_pressing_a_box_into_the_floor_fails_the_run():
    """Nothing can give way (the floor is static, the press prescribed): the LCP fails, the
    island is stopped, and the press ends off its path."""
    traj = simulate(scene_from_dict(PRESS))
    assert traj.status is StepStatus.OFF_PATH and not traj.success
    assert "'press' could not follow its path" in traj.message
    free = dict(PRESS, bodies=[PRESS["bodies"][1]])  # nothing in the way: it follows
    assert simulate(scene_from_dict(free)).success


@pytest.mark.parametrize("key", ["velocity", "angular_velocity", "force", "torque"])
def test_motion_keys_on_a_kinematic_body_without_a_path_are_errors(key):
    body = {
        "name": "k",
        "shape": {"type": "circle", "radius": 0.05},
        "kinematic": True,
        "position": [0, 1],
        key: [1.0, 0.0] if key in ("velocity", "force") else 1.0,
    }
    with pytest.raises(InputError, match=f"field '{key}': has no effect") as info:
        scene_from_dict({"bodies": [body]}, where="s.yaml")
    assert "s.yaml: body 'k'" in str(info.value)


def test_rotation_faster_than_half_a_turn_per_step_is_divergence():
    from contactmech.dynamics.bodies import Body, Shape

    wheel = Body(
        "w", Shape.circle(0.1), mass=1.0, position=[0, 1], angular_velocity=1.1 * math.pi / H
    )
    traj = simulate(Scene((wheel,), timestep=H, duration=0.05, gravity=(0, 0)))
    assert traj.status is StepStatus.DIVERGED


@pytest.mark.parametrize("mass", [1e-100, 1e100])
def test_the_off_path_verdict_is_the_same_at_every_mass(mass):
    """Nothing in the press's failure depends on the box's mass (the floor and the press
    give way to no force), and the criterion is a fraction of the press's radius: the same
    verdict at 1e-100 and 1e100 kg as at 1 kg, and no spurious failure of the box alone
    resting on the floor (the LCP is solved in a mass unit: contact_law.nondimensionalise)."""
    box = dict(PRESS["bodies"][0], mass=mass)
    traj = simulate(scene_from_dict(dict(PRESS, bodies=[box, PRESS["bodies"][1]])))
    assert traj.status is StepStatus.OFF_PATH and not traj.success
    resting = simulate(scene_from_dict(dict(PRESS, bodies=[box])))
    assert resting.success and resting.lcp_failures == 0
    assert np.abs(resting.poses[:, 0, :2] - resting.poses[0, 0, :2]).max() < 1e-9
