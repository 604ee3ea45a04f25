"""Push–grasp task plans (planning/push_grasp): the direct grasp's capture region against its
defining integral and Monte Carlo, the batched point push against the reference push model,
the shipped examples (a push is needed; the replay ends in force closure; the push-grasp
captures the uncertainty region, Dogar & Srinivasa 2010) and the failures."""

from __future__ import annotations

import importlib.resources
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from contactmech.files.push_grasp_file import load_push_grasp, parse_push_grasp
from contactmech.planning.obstacles import footprint
from contactmech.planning.push_grasp.capture import (
    batch_point_push,
    direct_captures,
    sample_poses,
    sweep_captures,
)
from contactmech.planning.push_grasp.gripper import (
    ParallelJawGripper,
    direct_capture_fraction,
    grasp_depth,
)
from contactmech.planning.push_grasp.plan import TaskStrategy, plan_push_grasp, region_samples
from contactmech.planning.push_grasp.study import capture_study
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.motion_cone import push_twist

EXAMPLES = importlib.resources.files("contactmech") / "examples"


def _load(name: str):  # type: ignore[no-untyped-def]
    with importlib.resources.as_file(EXAMPLES / name) as path:
        return load_push_grasp(path)


@pytest.fixture(scope="module")
def push_grasp():  # type: ignore[no-untyped-def]
    problem = _load("plan_task_push_grasp.yaml")
    return problem, plan_push_grasp(problem)


def _quadrature(
    g: ParallelJawGripper, b: float, a: float, bounds: tuple[float, float, float]
) -> float:
    """The defining integral of the capture fraction by the midpoint rule in θ, with the
    exact lengths of the captured e_x and e_y intervals at each θ (gripper module)."""
    dx, dy, big = bounds
    theta = (np.arange(4000) + 0.5) / 4000 * big
    hx = b * np.cos(theta) + a * np.sin(theta)
    hy = a * np.cos(theta) + b * np.sin(theta)
    depth = grasp_depth(g, a)
    fx = np.clip((g.max_opening / 2 - hx) / dx, 0, 1)
    top = min(dy, g.finger_length + a - depth)
    fy = np.clip((top - np.maximum(-dy, hy - depth)) / (2 * dy), 0, 1)
    return float(np.mean(fx * fy))


@pytest.mark.parametrize(
    ("opening", "half", "bounds"),
    [
        (0.1, (0.025, 0.015), (0.02, 0.02, math.radians(15))),  # only the palm clips
        (0.07, (0.025, 0.015), (0.02, 0.02, math.radians(15))),  # fingers clip as well
        (0.06, (0.02, 0.01), (0.01, 0.05, 0.5)),  # every clip switches inside the range
        (0.09, (0.02, 0.01), (0.03, 0.002, 1.2)),  # beyond atan(a/b): h_x turns over
    ],
)
def test_closed_form_is_the_defining_integral(opening, half, bounds) -> None:
    g = ParallelJawGripper(max_opening=opening, finger_width=0.01, finger_length=0.03)
    p = direct_capture_fraction(g, half, bounds)
    assert p == pytest.approx(_quadrature(g, *half, bounds), abs=2e-6)


def test_closed_form_limits() -> None:
    """Θ = 0: the product of the two interval fractions; an opening narrower than the box
    captures nothing; a region inside the tolerance is captured whole."""
    g = ParallelJawGripper(max_opening=0.1, finger_width=0.01, finger_length=0.03)
    # palm window [-ℓ/2, ℓ/2] of a 4 cm range: ℓ / (2 D_y) = 0.75; the fingers never clip
    assert direct_capture_fraction(g, (0.02, 0.03), (0.02, 0.02, 0.0)) == pytest.approx(0.75)
    assert direct_capture_fraction(g, (0.06, 0.01), (0.01, 0.01, 0.1)) == 0.0
    assert direct_capture_fraction(g, (0.02, 0.01), (0.005, 0.005, 0.05)) == pytest.approx(1.0)


@given(
    opening=st.floats(0.05, 0.12),
    wider=st.floats(0.0, 0.03),
    theta=st.floats(0.0, 1.4),
)
def test_capture_is_a_fraction_that_grows_with_the_opening(opening, wider, theta) -> None:
    small = ParallelJawGripper(max_opening=opening, finger_width=0.01, finger_length=0.03)
    big = ParallelJawGripper(max_opening=opening + wider, finger_width=0.01, finger_length=0.03)
    bounds = (0.02, 0.02, theta)
    p, q = (direct_capture_fraction(g, (0.02, 0.012), bounds) for g in (small, big))
    assert 0.0 <= p <= q + 1e-12 <= 1.0 + 1e-12


def test_batched_point_push_is_the_reference_push_on_the_ellipsoid() -> None:
    """batch_point_push against push_twist (motion_cone, Lynch, Salisbury & Mason 1992's
    ellipsoid) on seeded contacts, sticking and sliding both present."""
    ls = limit_surface(box_support(0.05, 0.03), 0.35, 2.0)
    rng = np.random.default_rng(3)
    r, n, vp, ours = [], [], [], []
    modes = set()
    for _ in range(60):
        point = rng.uniform(-0.025, 0.025, 2)
        ang = rng.uniform(-math.pi, math.pi)
        normal = np.array([math.cos(ang), math.sin(ang)])
        push = 0.05 * np.array(
            [math.cos(ang + rng.uniform(-1.2, 1.2)), math.sin(ang + rng.uniform(-1.2, 1.2))]
        )
        if push @ normal <= 0.01:  # the pusher leaves: no push (batch_point_push's domain)
            continue
        ref = push_twist(ls, point, normal, 0.4, push, with_cone=False)
        modes.add(ref.mode.value)
        r.append(point), n.append(normal), vp.append(push), ours.append(ref.twist)
    v, omega = batch_point_push(np.array(r), np.array(n), np.array(vp), 0.4, ls.c)
    np.testing.assert_allclose(np.column_stack([v, omega]), np.array(ours), atol=1e-10)
    assert {"sticking", "sliding_left", "sliding_right"} <= modes


def test_the_wide_box_needs_a_push_and_ends_in_force_closure() -> None:
    """plan_task_wide_box.yaml: the 14 x 6 cm box is 14 cm across the only reachable closing
    direction (8 cm opening), so the plan pushes it; the replayed pushes reach their goal and
    the Stewart–Trinkle closing holds it in force closure."""
    problem = _load("plan_task_wide_box.yaml")
    plan = plan_push_grasp(problem)
    assert plan.strategy is TaskStrategy.PUSH_THEN_GRASP and plan.success
    assert plan.push is not None and plan.push.reached and len(plan.push.segments) >= 1
    replay = plan.replay
    assert replay is not None and replay.force_closure and replay.closure.d_star > 0
    assert replay.trajectory.lcp_failures == 0
    # the jaws close across the 6 cm sides: the box turned a quarter turn (mod a half)
    assert abs(math.remainder(float(replay.final_pose[2]) - math.pi / 2, math.pi)) < 1e-6
    assert 2 * plan.axis.half_size[0] == pytest.approx(0.06)
    contact_normals = np.unique(np.round(replay.normals, 6), axis=0)
    assert len(contact_normals) == 2 and np.allclose(contact_normals.sum(axis=0), 0)
    assert plan.residual <= plan.tolerance


def test_the_push_grasp_captures_the_uncertainty_region(push_grasp) -> None:
    """plan_task_push_grasp.yaml under ±2 cm, ±15°: the push-grasp captures >= 99 % of 1,000
    seeded poses in the quasi-static sweep, the direct grasp's Monte Carlo rate is within
    3.5 binomial standard errors of its closed form, which is below the 99 % asked for."""
    problem, plan = push_grasp
    assert plan.strategy is TaskStrategy.PUSH_GRASP and plan.success
    study = capture_study(problem, plan, samples=1000, seed=7)
    assert study.push_grasp_rate >= 0.99
    assert study.predicted_direct < problem.capture
    assert abs(study.direct_rate - study.predicted_direct) <= 3.5 * study.standard_error


def test_the_palm_squares_the_box_up_before_the_sweep_ends(push_grasp) -> None:
    """Pushed at a corner by the flat palm, the box turns until a face lies on it (Mason's
    rotation sense; Peshkin & Sanderson 1988 bound the push distance this takes): every seeded
    pose is seated within the planned sweep, its face within 1 % of the box's size of flat."""
    problem, plan = push_grasp
    ls = problem.setup.limit_surface
    poses = region_samples(plan.hand_start, np.zeros(3), problem.uncertainty, 200, seed=5)
    result = sweep_captures(problem.gripper, problem.vertices, ls.c, 0.5, poses, plan.sweep)
    assert np.all(np.isfinite(result.seated_at)) and np.all(result.seated_at < plan.sweep)
    assert np.all(
        np.abs(np.remainder(result.poses[:, 2] + np.pi / 4, np.pi / 2) - np.pi / 4) < 0.01
    )
    # the box sits on the palm: its lowest point on y = 0
    feet = footprint(problem.vertices, result.poses)
    assert np.allclose(feet[..., 1].min(axis=1), 0.0, atol=1e-9)


def test_direct_capture_monte_carlo_matches_the_closed_form_when_the_fingers_clip() -> None:
    """A 7 cm opening on the 5 x 3 cm box: the fingers land on part of the region too; the
    footprint test over 2,000 seeded poses agrees with the closed form within 3.5 standard
    errors."""
    g = ParallelJawGripper(max_opening=0.07, finger_width=0.01, finger_length=0.03)
    verts = box_support(0.05, 0.03).vertices
    bounds = np.array([0.02, 0.02, math.radians(15)])
    depth = grasp_depth(g, 0.015)
    poses = sample_poses(np.array([0.0, depth, 0.0]), bounds, 2000, seed=11)
    rate = float(np.mean(direct_captures(g, verts, poses)))
    p = direct_capture_fraction(g, (0.025, 0.015), bounds)
    assert 0.2 < p < 0.8
    assert abs(rate - p) <= 3.5 * math.sqrt(p * (1 - p) / 2000)


def test_an_object_too_wide_for_every_axis_has_no_plan() -> None:
    doc = {
        "problem": "push_grasp",
        "slider": {"shape": {"type": "box", "size": [0.2, 0.15]}, "mass": 1.0, "mu_ground": 0.3},
        "pose": [0, 0, 0],
        "gripper": {"max_opening": 0.08, "finger": [0.01, 0.04], "mu": 0.5},
    }
    plan = plan_push_grasp(parse_push_grasp(doc))
    assert not plan.success and plan.status.value == "not_found"
    assert plan.strategy is TaskStrategy.NONE and "opening 0.08" in plan.message


def test_a_box_against_a_wall_is_pushed_away_before_the_grasp() -> None:
    """5 mm between the box and a wall, 1 cm fingers closing along x only: the finger would
    land on the wall, so the plan pushes the box clear of it first."""
    doc = {
        "problem": "push_grasp",
        "slider": {"shape": {"type": "box", "size": [0.06, 0.04]}, "mass": 0.3, "mu_ground": 0.3},
        "pose": [0, 0, 0],
        "gripper": {"max_opening": 0.08, "finger": [0.01, 0.03], "mu": 0.5, "yaw": [-0.35, 0.35]},
        "obstacles": [
            {
                "type": "polygon",
                "vertices": [[0.035, -0.3], [0.06, -0.3], [0.06, 0.3], [0.035, 0.3]],
            }
        ],
    }
    plan = plan_push_grasp(parse_push_grasp(doc))
    assert plan.strategy is TaskStrategy.PUSH_THEN_GRASP and plan.success
    assert plan.push is not None and plan.push.goal[0] < 0  # away from the wall
    right_finger_outer = plan.hand[0] + plan.opening / 2 + doc["gripper"]["finger"][0]
    assert right_finger_outer < 0.035


def test_moving_the_whole_task_moves_the_plan() -> None:
    """A rigid motion of the object, the yaw range and the obstacle moves the push-grasp with it."""
    base = {
        "problem": "push_grasp",
        "slider": {"shape": {"type": "box", "size": [0.05, 0.03]}, "mass": 0.2, "mu_ground": 0.35},
        "pose": [0.0, 0.0, 0.0],
        "uncertainty": [0.02, 0.02, 0.2618],
        "gripper": {"max_opening": 0.1, "finger": [0.01, 0.03], "mu": 0.5, "yaw": [-0.35, 0.35]},
        "samples": 20,
    }
    turn, shift = 0.7, np.array([0.3, -0.2])
    moved = dict(base, pose=[*shift, turn])
    moved["gripper"] = dict(base["gripper"], yaw=[-0.35 + turn, 0.35 + turn])
    a, b = (plan_push_grasp(parse_push_grasp(d)) for d in (base, moved))
    assert a.strategy is b.strategy is TaskStrategy.PUSH_GRASP
    c, s = math.cos(turn), math.sin(turn)
    expect = shift + np.array([[c, -s], [s, c]]) @ a.hand[:2]
    np.testing.assert_allclose(b.hand[:2], expect, atol=1e-9)
    assert b.hand[2] == pytest.approx(a.hand[2] + turn)
