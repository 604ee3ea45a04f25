"""Push planning (Hogan and Rodriguez, WAFR 2016): closed forms, turns, face switches, obstacles,
invariants.

The slider is Hogan & Rodriguez's (2016): a 0.09 m square of 1.053 kg, μ_ground = 0.35,
μ_pusher = 0.3, uniform pressure. Every plan is replayed by the planner in the push
simulator with the exact limit surface; the goal tolerance is 5 mm and 3° (push_plan.yaml).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from contactmech.planning.push_connect import se2_poses
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.constants import STANDARD_GRAVITY
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.planning import (
    CircleObstacle,
    PolygonObstacle,
    PushPlanStatus,
    plan_push,
)
from contactmech.planning.obstacles import footprint, footprints_collide
from contactmech.pushing import (
    PushMode,
    PushSetup,
    box_support,
    disk_support,
    limit_surface,
    motion_cone,
    push_twist,
)

BOX = box_support(0.09, 0.09)
MU_P = 0.3
POS_TOL, ANG_TOL = 0.005, math.radians(3.0)


def setup_for(model: str = "ellipsoid", shape=BOX) -> PushSetup:
    ls = limit_surface(shape, 0.35, 1.053 * STANDARD_GRAVITY, model)
    contact = Contact([-0.045, 0.0], [1.0, 0.0], mu=MU_P)
    return PushSetup(shape, ls, (contact,), velocity=[0.05, 0.0])


SETUP = setup_for()


def assert_reached(plan) -> None:
    assert plan.status is PushPlanStatus.SOLVED and plan.success, plan.message
    assert plan.reached
    pos, ang = plan.final_error
    assert pos <= POS_TOL and ang <= ANG_TOL
    # the result's replayed pose is the one the error is measured from
    assert math.hypot(*(plan.replayed[:2] - plan.goal[:2])) == pytest.approx(pos, abs=1e-15)


def test_straight_push_is_one_push_along_the_face_normal() -> None:
    """Closed form: a goal along a face normal is one straight push at the face centre,
    ``v = (speed, 0)`` for ``d / speed`` seconds, with zero rotation throughout."""
    for goal, face in (([0.2, 0, 0], "left"), ([0, -0.15, 0], "top"), ([-0.1, 0, 0], "right")):
        plan = plan_push(SETUP, [0, 0, 0], goal, dt=0.1)
        assert_reached(plan)
        assert len(plan.segments) == 1 and set(plan.faces) == {face}
        distance = math.hypot(goal[0], goal[1])
        assert plan.times[-1] == pytest.approx(distance / 0.05, rel=1e-12)
        np.testing.assert_allclose(plan.states[:, 2], 0.0, atol=1e-12)
        np.testing.assert_allclose(plan.states[:, 3], 0.0, atol=1e-15)  # p_y: the face centre
        np.testing.assert_allclose(plan.inputs, [[0.05, 0.0]] * len(plan.inputs), atol=1e-15)
        assert plan.cost == pytest.approx(distance, rel=1e-12)


def test_straight_push_from_a_turned_start() -> None:
    th = 0.7
    start = np.array([0.1, -0.2, th])
    goal = start + np.array([0.12 * math.cos(th), 0.12 * math.sin(th), 0.0])
    plan = plan_push(SETUP, start, goal)
    assert_reached(plan)
    assert [s.primitive.label for s in plan.segments] == ["left:straight"]
    np.testing.assert_allclose(plan.states[:, 2], th, atol=1e-12)


def test_goal_needing_a_turn() -> None:
    goal = [0.3, 0.1, math.pi / 2]
    plan = plan_push(SETUP, [0, 0, 0], goal)
    assert_reached(plan)
    assert any(s.primitive.kind in ("ccw", "cw") for s in plan.segments)
    assert plan.states[-1, 2] == pytest.approx(math.pi / 2, abs=1e-9)
    assert plan.plan_error[0] < 1e-9 and plan.plan_error[1] < 1e-9


def test_goal_needing_a_face_switch() -> None:
    """A sideways step back-left without turning: two straight pushes on two faces (0.2 m
    of pushing) beat any single-face (car-like) path, which must turn out and back."""
    goal = [-0.1, 0.1, 0.0]
    plan = plan_push(SETUP, [0, 0, 0], goal)
    assert_reached(plan)
    assert len(set(plan.faces)) >= 2
    one_face = plan_push(SETUP, [0, 0, 0], goal, faces=["right"])
    assert_reached(one_face)
    assert set(one_face.faces) == {"right"}
    assert one_face.cost > plan.cost


def test_faces_restricts_the_plan_to_one_face() -> None:
    plan = plan_push(SETUP, [0, 0, 0], [0.25, -0.1, -0.5], faces="left")
    assert_reached(plan)
    assert set(plan.faces) == {"left"}


def test_obstacle_forces_a_detour_that_keeps_clear() -> None:
    obstacle = CircleObstacle([0.2, 0.0], 0.05)
    free = plan_push(SETUP, [0, 0, 0], [0.4, 0, 0])
    assert len(free.segments) == 1  # straight through, without the obstacle
    plan = plan_push(SETUP, [0, 0, 0], [0.4, 0, 0], obstacles=[obstacle])
    assert_reached(plan)
    assert len(plan.segments) > 1
    assert np.max(np.abs(plan.states[:, 1])) > 0.05 + 0.045  # went around it
    # the path, resampled densely, never touches the disc (clearance 0)
    dense = np.concatenate(
        [
            se2_poses(q, s.primitive.twist, np.linspace(0, s.duration, 400))
            for q, s in zip(_segment_starts(plan), plan.segments)
        ]
    )
    assert not footprints_collide(footprint(BOX.vertices, dense), [obstacle], 0.0).any()
    assert not footprints_collide(footprint(BOX.vertices, plan.replay_poses), [obstacle], 0.0).any()


def test_polygon_obstacle_detour() -> None:
    wall = PolygonObstacle([[0.18, -0.06], [0.24, -0.06], [0.24, 0.06], [0.18, 0.06]])
    plan = plan_push(SETUP, [0, 0, 0], [0.4, 0, 0], obstacles=[wall])
    assert_reached(plan)
    assert not footprints_collide(footprint(BOX.vertices, plan.replay_poses), [wall], 0.0).any()


def _segment_starts(plan) -> list[np.ndarray]:
    starts, q = [], plan.start
    for seg in plan.segments:
        starts.append(q)
        q = se2_poses(q, seg.primitive.twist, np.array([seg.duration]))[0]
    return starts


def test_unreachable_goal_inside_an_obstacle_is_a_status() -> None:
    plan = plan_push(SETUP, [0, 0, 0], [0.3, 0, 0], obstacles=[CircleObstacle([0.3, 0.0], 0.02)])
    assert plan.status is PushPlanStatus.GOAL_IN_COLLISION and not plan.success
    assert not plan.reached and plan.segments == () and plan.faces == ()
    assert plan.states.shape == (1, 4) and plan.inputs.shape == (0, 2)
    assert plan.final_error[0] == pytest.approx(0.3)
    start = plan_push(SETUP, [0, 0, 0], [0.3, 0, 0], obstacles=[CircleObstacle([0.0, 0.0], 0.01)])
    assert start.status is PushPlanStatus.START_IN_COLLISION


def test_walled_in_goal_is_not_found() -> None:
    """A goal inside a closed ring of walls: the search gives up with a status."""
    walls = [
        PolygonObstacle([[0.2, -0.2], [0.6, -0.2], [0.6, -0.15], [0.2, -0.15]]),
        PolygonObstacle([[0.2, 0.15], [0.6, 0.15], [0.6, 0.2], [0.2, 0.2]]),
        PolygonObstacle([[0.2, -0.2], [0.25, -0.2], [0.25, 0.2], [0.2, 0.2]]),
        PolygonObstacle([[0.55, -0.2], [0.6, -0.2], [0.6, 0.2], [0.55, 0.2]]),
    ]
    plan = plan_push(SETUP, [0, 0, 0], [0.4, 0, 0], obstacles=walls, max_iterations=8)
    assert plan.status is PushPlanStatus.NOT_FOUND and not plan.success
    assert plan.iterations == 8 and "8 search expansions" in plan.message


def test_every_push_is_inside_its_motion_cone_and_sticks() -> None:
    """Re-check each push with contactmech.pushing: the pusher velocity lies strictly inside the
    motion cone of its contact (Mason 1986), and push_twist says sticking with the planned twist."""
    plan = plan_push(
        SETUP, [0, 0, 0], [0.3, 0.15, 2.0], obstacles=[CircleObstacle([0.15, 0.05], 0.03)]
    )
    assert_reached(plan)
    ls = SETUP.limit_surface.with_model("exact")
    for seg in plan.segments:
        prim = seg.primitive
        cone = motion_cone(ls, prim.point, prim.face.normal, MU_P).velocities
        n, t = prim.face.normal, prim.face.tangent
        ang = math.atan2(prim.velocity @ t, prim.velocity @ n)
        left = math.atan2(cone[0] @ t, cone[0] @ n)
        right = math.atan2(cone[1] @ t, cone[1] @ n)
        assert right < ang < left
        res = push_twist(ls, prim.point, n, MU_P, prim.velocity)
        assert res.mode is PushMode.STICKING and res.success
        omega = res.twist[2]
        assert omega == pytest.approx(prim.twist[2], abs=1e-9)


def test_inputs_and_states_agree_through_the_push_model() -> None:
    """Each interval's input (v_n, v_t) at the state's p_y, put through push_twist,
    carries state i to state i + 1 (the reference the MPC tracks is consistent)."""
    plan = plan_push(SETUP, [0.05, 0, 0.3], [0.3, 0.2, 1.2], dt=0.2)
    assert_reached(plan)
    ls = SETUP.limit_surface.with_model("exact")
    faces = {s.primitive.face.name: s.primitive.face for s in plan.segments}
    for i in range(len(plan.inputs)):
        face = faces[plan.faces[i]]
        point = face.point(plan.states[i, 3])
        vp = plan.inputs[i, 0] * face.normal + plan.inputs[i, 1] * face.tangent
        twist = push_twist(ls, point, face.normal, MU_P, vp).twist
        origin = np.array(
            [twist[0] + twist[2] * ls.center[1], twist[1] - twist[2] * ls.center[0], twist[2]]
        )
        h = plan.times[i + 1] - plan.times[i]
        nxt = se2_poses(plan.states[i, :3], origin, np.array([h]))[0]
        np.testing.assert_allclose(nxt, plan.states[i + 1, :3], atol=1e-9)


def test_plan_is_deterministic() -> None:
    args = ([0, 0, 0], [0.4, 0.05, 0.5])
    kw = {"obstacles": [CircleObstacle([0.2, 0.0], 0.05)]}
    a, b = plan_push(SETUP, *args, **kw), plan_push(SETUP, *args, **kw)
    assert a.faces == b.faces
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.inputs, b.inputs)


def _moved(pose, angle, shift):
    c, s = math.cos(angle), math.sin(angle)
    return np.array(
        [
            c * pose[0] - s * pose[1] + shift[0],
            s * pose[0] + c * pose[1] + shift[1],
            pose[2] + angle,
        ]
    )


@settings(max_examples=5)
@given(
    angle=st.floats(-math.pi, math.pi),
    sx=st.floats(-1.0, 1.0),
    sy=st.floats(-1.0, 1.0),
)
def test_rigid_motion_moves_the_plan(angle: float, sx: float, sy: float) -> None:
    start, goal = np.array([0.0, 0.0, 0.2]), np.array([0.35, 0.05, -0.4])
    obstacle = CircleObstacle([0.18, 0.04], 0.04)
    base = plan_push(SETUP, start, goal, obstacles=[obstacle])
    assert_reached(base)
    c, s = math.cos(angle), math.sin(angle)
    moved_obstacle = CircleObstacle(np.array([[c, -s], [s, c]]) @ obstacle.center + [sx, sy], 0.04)
    moved = plan_push(
        SETUP,
        _moved(start, angle, (sx, sy)),
        _moved(goal, angle, (sx, sy)),
        obstacles=[moved_obstacle],
    )
    assert moved.faces == base.faces
    expected = np.array([_moved(q, angle, (sx, sy)) for q in base.states[:, :3]])
    np.testing.assert_allclose(moved.states[:, :3], expected, atol=1e-9)
    np.testing.assert_allclose(moved.states[:, 3], base.states[:, 3], atol=1e-12)
    np.testing.assert_allclose(moved.inputs, base.inputs, atol=1e-12)
    assert moved.reached


def test_exact_planning_replays_to_rounding_and_the_ellipsoid_is_checked() -> None:
    goal = [0.3, 0.1, math.pi / 2]
    exact = plan_push(SETUP, [0, 0, 0], goal)
    assert exact.final_error[0] < 1e-9  # planned with the surface the replay uses
    ellipsoid = plan_push(SETUP, [0, 0, 0], goal, model="ellipsoid")
    # planned with the ellipsoid, replayed with the exact surface: the status reports it
    pos, ang = ellipsoid.final_error
    assert ellipsoid.reached == (pos <= POS_TOL and ang <= ANG_TOL)
    assert (ellipsoid.status is PushPlanStatus.SOLVED) == ellipsoid.reached
    assert pos > 1e-6  # the models differ: the replay is not a copy of the plan


def test_same_start_and_goal_is_an_empty_plan() -> None:
    plan = plan_push(SETUP, [0.1, 0.2, 0.3], [0.1, 0.2, 0.3])
    assert plan.success and plan.reached and plan.segments == ()
    assert plan.states.shape == (1, 4)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"faces": ["front"]}, "faces"),
        ({"faces": []}, "faces"),
        ({"speed": 0.0}, "speed"),
        ({"dt": math.nan}, "dt"),
        ({"clearance": -1.0}, "clearance"),
        ({"tolerance": (0.0, 0.1)}, "tolerance"),
        ({"obstacles": [(0.1, 0.2)]}, "obstacles"),
        ({"turn_fraction": 1.5}, "turn_fraction"),
        ({"switch_cost": -1.0}, "switch_cost"),
    ],
)
def test_bad_arguments_name_the_field(kwargs, field) -> None:
    with pytest.raises(InputError) as err:
        plan_push(SETUP, [0, 0, 0], [0.1, 0, 0], **kwargs)
    assert err.value.field == field


def test_bad_poses_and_shapes() -> None:
    with pytest.raises(InputError, match="start"):
        plan_push(SETUP, [0, math.nan, 0], [0.1, 0, 0])
    with pytest.raises(InputError, match="goal"):
        plan_push(SETUP, [0, 0, 0], [0.1, 0])
    disk = disk_support(0.05)
    ls = limit_surface(disk, 0.35, 10.0)
    setup = PushSetup(disk, ls, (Contact([-0.05, 0.0], [1.0, 0.0], mu=0.3),), velocity=[0.05, 0])
    with pytest.raises(InputError, match="polygonal"):
        plan_push(setup, [0, 0, 0], [0.1, 0, 0])
    with pytest.raises(InputError, match="radius"):
        CircleObstacle([0, 0], 0.0)
    with pytest.raises(InputError, match="vertices"):
        PolygonObstacle([[0, 0], [1, 1]])


TRAPEZOID = np.array([[-0.05, -0.04], [0.05, -0.04], [0.03, 0.04], [-0.04, 0.04]])


@settings(max_examples=8)
@given(
    x=st.floats(-0.3, 0.3),
    y=st.floats(-0.3, 0.3),
    th=st.floats(-math.pi, math.pi),
)
def test_one_face_reaches_every_goal_of_the_free_plane(x: float, y: float, th: float) -> None:
    """Dubins (1957): a car of bounded curvature reaches every pose of the free plane, and
    so does a slider pushed on one face (Lynch & Mason 1996) — here a trapezoid, whose
    faces are not symmetric about its centre of friction."""
    from contactmech.pushing import polygon_support

    trap = polygon_support(TRAPEZOID)
    ls = limit_surface(trap, 0.35, 10.0, "exact")
    setup = PushSetup(trap, ls, (Contact([-0.045, 0.0], [1.0, 0.0], mu=MU_P),), velocity=[0.05, 0])
    plan = plan_push(setup, [0, 0, 0], [x, y, th], faces="left")
    assert_reached(plan)
    assert set(plan.faces) <= {"left"} and len(plan.segments) <= 3
    assert plan.final_error[0] < 1e-9 and plan.final_error[1] < 1e-9


def test_too_many_samples_are_refused_up_front() -> None:
    with pytest.raises(InputError) as err:
        plan_push(SETUP, [0, 0, 0], [10.0, 0, 0], dt=0.001)  # >= 200 s of pushing, 2e5 samples
    assert err.value.field == "goal"
    with pytest.raises(InputError) as err:  # a 0.2 m push checked every 1e-12 m
        plan_push(
            SETUP,
            [0, 0, 0],
            [0.4, 0, 0],
            obstacles=[CircleObstacle([0.2, 0.3], 0.05)],
            clearance=1e-12,
        )
    assert err.value.field == "clearance"


def test_goal_on_a_turning_circle_is_one_turn() -> None:
    """Closed form: a goal reached by holding one turn for 3 s (an exact arc about its centre
    of rotation) is planned as that single push, 3 s long."""
    from contactmech.planning.push_primitives import push_primitives, slider_faces

    ls = SETUP.limit_surface.with_model("exact")
    turn = next(p for p in push_primitives(ls, slider_faces(BOX), MU_P, 0.05) if p.kind == "ccw")
    goal = se2_poses(np.zeros(3), turn.twist, np.array([3.0]))[0]
    plan = plan_push(SETUP, [0, 0, 0], goal)
    assert_reached(plan)
    assert [s.primitive.label for s in plan.segments] == [turn.label]
    assert plan.segments[0].duration == pytest.approx(3.0, rel=1e-9)
    assert plan.states[-1, 2] == pytest.approx(3.0 * turn.omega, rel=1e-9)


def test_shortcut_merges_a_path_into_cheaper_connections() -> None:
    """Four short straight pushes and a detour out and back become one straight push (the
    search's path shortened, module docstring step 3), which keeps clear of obstacles."""
    from contactmech.planning.push_connect import Segment, end_pose
    from contactmech.planning.push_primitives import push_primitives, slider_faces
    from contactmech.planning.push_search import Sweeper, shortcut

    prims = push_primitives(SETUP.limit_surface, slider_faces(BOX), MU_P, 0.05)
    by = {p.label: p for p in prims}
    path = (
        Segment(by["left:straight"], 1.0),
        Segment(by["bottom:straight"], 1.0),
        Segment(by["left:straight"], 4.0),
        Segment(by["top:straight"], 1.0),
    )
    goal = end_pose(np.zeros(3), path)
    free = Sweeper(BOX.vertices, (), 0.001)
    short = shortcut(path, goal, prims, free, 0.05, 0.03, 12)
    assert [(s.primitive.label, round(s.duration, 9)) for s in short] == [("left:straight", 5.0)]
    # with an obstacle on the straight line the detour stays (no cheaper free connection)
    wall = Sweeper(BOX.vertices, (CircleObstacle([0.15, -0.04], 0.015),), 0.001)
    assert wall.free(np.zeros(3), path) and not wall.free(np.zeros(3), short)
    kept = shortcut(path, goal, prims, wall, 0.05, 0.03, 12)
    assert wall.free(np.zeros(3), kept) and len(kept) > 1
    assert end_pose(np.zeros(3), kept) == pytest.approx(goal, abs=1e-12)
