"""Quasi-dynamic pivoting (docs/errata.md, pivoting): acceptance, closed forms, limits and
invariants.

The closed forms are derived here by hand, independently of the library's contact maps:
a unit square (a = b = 1) about its lower-left corner, whose lever arm from the centre is
``r = R(θ) (−1/2, −1/2)``; the table's frame is ``n = (0, 1)``, ``t = z × n = (−1, 0)``, so a
table force ``(λ_n, λ_t)`` is ``F = (−λ_t, λ_n)`` with torque ``r_x F_y − r_y F_x``.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import Contact
from contactmech.errors import InputError
from contactmech.grasp import Grasp
from contactmech.planning import (
    PivotStatus,
    PivotVariant,
    plan_pivot,
    replay_pivot,
    static_balance,
)

G = 10.0
SQUARE = [1.0, 1.0]


def wrench_plan(**kw):
    args = {"steps": 12, "time_step": 0.1, "gravity": G, "mu": 0.5}
    args.update(kw)
    return plan_pivot(SQUARE, 1.0, args.pop("goal_angle", math.pi / 4), **args)


def finger_plan(**kw):
    args = {
        "steps": 12,
        "time_step": 0.1,
        "gravity": G,
        "mu": 0.5,
        "variant": "finger",
        "finger_point": [0.5, 0.3],
        "finger_mu": 0.5,
    }
    args.update(kw)
    return plan_pivot(SQUARE, 1.0, args.pop("goal_angle", math.pi / 4), **args)


def table_map(theta: float) -> np.ndarray:
    """By hand: the table force's wrench about the centre, ``(3, 2)`` over ``(λ_n, λ_t)``."""
    c, s = math.cos(theta), math.sin(theta)
    rx, ry = 0.5 * (-c + s), 0.5 * (-s - c)  # R(θ) (−1/2, −1/2)
    # F = λ_n (0, 1) + λ_t (−1, 0); torque = r_x F_y − r_y F_x = r_x λ_n + r_y λ_t
    return np.array([[0.0, -1.0], [1.0, 0.0], [rx, ry]])


def centre(theta: float, corner=(0.0, 0.0)) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array(corner) + 0.5 * np.array([c - s, s + c])  # c − R(θ)(−1/2, −1/2)


def check_cones(result) -> None:
    """Re-check every force against its own cone, from the arrays alone (to 1e-9 of the
    problem's own size: its largest force or wrench entry)."""
    mus = [result.setup.mu] + ([result.setup.finger_mu] if result.forces.shape[1] == 2 else [])
    scale = max(float(np.abs(result.forces).max()), float(np.abs(result.wrenches).max()))
    for c, mu in enumerate(mus):
        fn, ft = result.forces[:, c, 0], result.forces[:, c, 1]
        assert np.all(fn >= -1e-9 * scale)
        assert np.all(np.abs(ft) <= mu * fn + 1e-9 * scale)


@pytest.mark.parametrize("make", [wrench_plan, finger_plan], ids=["wrench", "finger"])
def test_acceptance(make) -> None:
    r = make()
    assert r.status is PivotStatus.SOLVED and r.success
    assert r.poses.shape == (13, 3) and r.times.shape == (13,)
    # the corner stays put (recomputed from the poses), the goal is reached
    corners = np.array(
        [
            q[:2]
            + np.array([[math.cos(q[2]), -math.sin(q[2])], [math.sin(q[2]), math.cos(q[2])]])
            @ [-0.5, -0.5]
            for q in r.poses
        ]
    )
    assert np.abs(corners).max() <= 1e-6 and r.corner_drift <= 1e-6
    assert r.poses[0, 2] == 0.0 and r.poses[-1, 2] == pytest.approx(math.pi / 4, abs=1e-15)
    check_cones(r)
    assert r.cone_margin >= -1e-9 * float(np.abs(r.forces).max())
    # the dynamics, by hand: M Δq / h² = w + J_tableᵀ λ + [finger] − g
    M = np.diag([1.0, 1.0, 1.0 / 6.0])
    for t in range(12):
        lhs = M @ (r.poses[t + 1] - r.poses[t]) / 0.01 + [0.0, G, 0.0]
        rhs = table_map(r.poses[t, 2]) @ r.forces[t, 0] + r.wrenches[t]
        assert np.abs(lhs - rhs).max() <= 1e-9 * np.abs(lhs).max()
    # replaying the robot's inputs (the table reacting) reproduces the poses and forces
    replay = replay_pivot(r.setup, r.inputs)
    assert np.abs(replay.poses - r.poses).max() <= 1e-9
    assert np.abs(replay.table_forces - r.forces[:, 0]).max() <= 1e-7
    assert replay.residual <= 1e-12


def test_replay_can_tell_a_wrong_input() -> None:
    r = wrench_plan()
    inputs = r.inputs.copy()
    inputs[3, 2] += 0.1  # 0.1 N m more torque at step 3
    replay = replay_pivot(r.setup, inputs)
    assert np.abs(replay.poses[:4] - r.poses[:4]).max() <= 1e-9
    assert np.abs(replay.poses[4:, 2] - r.poses[4:, 2]).max() > 1e-4


def test_finger_wrench_is_the_finger_force_about_the_centre() -> None:
    r = finger_plan()
    for t in (0, 6, 11):
        th = r.poses[t, 2]
        rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        n, tt = rot @ [-1.0, 0.0], rot @ [0.0, -1.0]  # right face, inward normal; z × n
        F = r.forces[t, 1, 0] * n + r.forces[t, 1, 1] * tt
        arm = rot @ [0.5, 0.3]
        expect = [F[0], F[1], arm[0] * F[1] - arm[1] * F[0]]
        assert r.wrenches[t] == pytest.approx(expect, abs=1e-12)


def unconstrained_step(theta: float, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``min ½|w|² + ½|λ|²`` s.t. ``w + Jᵀλ = b``: ``(J Jᵀ + I) λ = J b``, ``w = b − Jᵀλ``."""
    jt = table_map(theta)
    lam = np.linalg.solve(jt.T @ jt + np.eye(2), jt.T @ b)
    return lam, b - jt @ lam


@pytest.mark.parametrize("start", [0.0, math.pi / 4])
def test_first_step_closed_form_with_inertia(start: float) -> None:
    """First step from θ = 0 and from the balance angle 45°, with its inertial term."""
    goal = start + math.pi / 8
    r = wrench_plan(start_angle=start, goal_angle=goal, steps=5, mu=1.0)
    dq = np.append(centre(start + math.pi / 40) - centre(start), math.pi / 40)
    b = np.diag([1.0, 1.0, 1.0 / 6.0]) @ dq / 0.01 + [0.0, G, 0.0]
    lam, w = unconstrained_step(start, b)
    assert abs(lam[1]) < lam[0]  # inside the cone mu = 1: the closed form applies
    assert r.forces[0, 0] == pytest.approx(lam, abs=1e-8)
    assert r.wrenches[0] == pytest.approx(w, abs=1e-8)


def test_static_limit_at_zero_and_at_the_balance_angle() -> None:
    """Zero acceleration: θ = 0 needs λ = m g (0.45, −0.05), w = m g (−0.05, 0.55, 0.2);
    45° (centre over the corner) needs λ = (m g / 2, 0), w = (0, m g / 2, 0)."""
    lam0, w0 = unconstrained_step(0.0, np.array([0.0, G, 0.0]))
    assert lam0 == pytest.approx([4.5, -0.5], abs=1e-12)
    assert w0 == pytest.approx([-0.5, 5.5, 2.0], abs=1e-12)
    lam45, w45 = unconstrained_step(math.pi / 4, np.array([0.0, G, 0.0]))
    assert lam45 == pytest.approx([5.0, 0.0], abs=1e-12)
    assert w45 == pytest.approx([0.0, 5.0, 0.0], abs=1e-12)
    # slow plans (h = 1 s, Δθ → 0) converge to them at both ends, error ∝ Δθ
    errors = []
    for steps in (10, 100, 1000):
        up = wrench_plan(time_step=1.0, steps=steps, start_angle=0.0, goal_angle=math.pi / 4)
        down = wrench_plan(time_step=1.0, steps=steps, start_angle=math.pi / 4, goal_angle=0.0)
        errors.append(
            max(
                np.abs(up.wrenches[0] - w0).max(),
                np.abs(up.forces[0, 0] - lam0).max(),
                np.abs(down.wrenches[0] - w45).max(),
                np.abs(down.forces[0, 0] - lam45).max(),
            )
        )
    assert errors[0] > 1e-2 and errors[2] < 1e-3
    assert errors[1] == pytest.approx(errors[0] / 10, rel=0.1)
    assert errors[2] == pytest.approx(errors[1] / 10, rel=0.1)


@pytest.mark.parametrize("make", [wrench_plan, finger_plan], ids=["wrench", "finger"])
def test_each_step_is_a_static_balance(make) -> None:
    """Step t is §1's static balance at q_t against −(g + M Δq / h²)."""
    r = make()
    s = r.setup
    assert r.success
    for t in (0, 5, 11):
        q = r.poses[t]
        b = s.mass_matrix @ (r.poses[t + 1] - q) / s.time_step**2 + s.gravity_wrench
        rot = np.array([[math.cos(q[2]), -math.sin(q[2])], [math.sin(q[2]), math.cos(q[2])]])
        contacts = [Contact(rot @ [-0.5, -0.5], [0.0, 1.0], mu=s.mu)]
        if s.variant is PivotVariant.FINGER:
            contacts.append(Contact(rot @ [0.5, 0.3], rot @ [-1.0, 0.0], mu=s.finger_mu))
        # the finger variant has no robot wrench: a heavy Q_w drives the balance's to 0
        heavy = s.variant is PivotVariant.FINGER
        bal = static_balance(
            Grasp(contacts, center=[0.0, 0.0]), -b, Q_w=1e6 * np.eye(3) if heavy else None
        )
        assert bal.success
        tol = 1e-3 if heavy else 1e-6
        assert bal.forces == pytest.approx(r.forces[t], abs=tol)
        if not heavy:
            assert bal.wrench == pytest.approx(r.wrenches[t], abs=1e-6)


def frictionless_finger_threshold(steps: int = 12) -> float:
    """With μ_finger = 0 each step has one solution (3 equations, 3 unknowns): the table's
    friction must be at least max |λ_t| / λ_n over the steps."""
    worst = 0.0
    M = np.diag([1.0, 1.0, 1.0 / 6.0])
    thetas = np.linspace(0.0, math.pi / 4, steps + 1)
    for t in range(steps):
        th = thetas[t]
        dq = np.append(centre(thetas[t + 1]) - centre(th), thetas[t + 1] - th)
        b = M @ dq / 0.01 + [0.0, G, 0.0]
        rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        n = rot @ [-1.0, 0.0]
        arm = rot @ [0.5, 0.3]
        finger = [n[0], n[1], arm[0] * n[1] - arm[1] * n[0]]
        A = np.column_stack([table_map(th), finger])
        lam_n, lam_t, f_n = np.linalg.solve(A, b)
        assert lam_n > 0 and f_n > 0
        worst = max(worst, abs(lam_t) / lam_n)
    return worst


def test_frictionless_finger_needs_the_closed_form_table_friction() -> None:
    mu_star = frictionless_finger_threshold()
    assert 0.05 < mu_star < 2.0
    above = finger_plan(finger_mu=0.0, mu=mu_star * (1 + 1e-4))
    below = finger_plan(finger_mu=0.0, mu=mu_star * (1 - 1e-4))
    assert above.status is PivotStatus.SOLVED
    assert below.status is PivotStatus.INFEASIBLE and not below.success
    assert "friction" in below.message and math.isnan(below.objective)


def test_finger_plans_are_monotone_in_mu() -> None:
    """More friction (finger or table) enlarges the feasible set: the least cost never rises,
    and a plan once feasible stays feasible."""
    mus = [0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6]
    for key in ("finger_mu", "mu"):
        other = {"mu": 0.15} if key == "finger_mu" else {"finger_mu": 0.1}
        results = [finger_plan(**{key: m}, **other) for m in mus]
        feasible = [r.success for r in results]
        assert feasible == sorted(feasible), key  # False ... False True ... True
        assert not feasible[0] and feasible[-1], key
        costs = [r.objective for r in results if r.success]
        assert all(b <= a * (1 + 1e-9) for a, b in itertools.pairwise(costs)), key


@settings(max_examples=25, deadline=None)
@given(
    st.floats(-100.0, 100.0, allow_nan=False),
    st.floats(-100.0, 100.0, allow_nan=False),
    st.sampled_from(["wrench", "finger"]),
)
def test_rigid_translation_changes_nothing(dx: float, dy: float, variant: str) -> None:
    make = wrench_plan if variant == "wrench" else finger_plan
    base, moved = make(), make(corner=[dx, dy])
    assert moved.success and base.success
    assert moved.poses[:, :2] - [dx, dy] == pytest.approx(base.poses[:, :2], abs=1e-9)
    assert moved.poses[:, 2] == pytest.approx(base.poses[:, 2], abs=1e-15)
    scale = float(np.abs(base.forces).max())
    assert np.abs(moved.forces - base.forces).max() <= 1e-7 * scale
    assert np.abs(moved.wrenches - base.wrenches).max() <= 1e-7 * scale
    assert moved.objective == pytest.approx(base.objective, rel=1e-7)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"size": [1.0, float("nan")]}, "size"),
        ({"size": [0.0, 1.0]}, "size"),
        ({"mass": -1.0}, "mass"),
        ({"goal_angle": 2.0}, "goal_angle"),
        ({"goal_angle": 0.0}, "goal_angle"),
        ({"mu": -0.1}, "mu"),
        ({"steps": 0}, "steps"),
        ({"time_step": float("inf")}, "time_step"),
        ({"inertia": 0.0}, "inertia"),
        ({"variant": "push"}, "variant"),
        ({"Q_w": [[1.0, 2.0], [2.0, 1.0]]}, "Q_w"),
        ({"Q_f": -np.eye(2)}, "Q_f"),
        ({"finger_point": [0.5, 0.0]}, "finger_point"),
        ({"variant": "finger"}, "finger_point"),
        ({"variant": "finger", "finger_point": [0.2, 0.1]}, "finger_point"),
        ({"variant": "finger", "finger_point": [0.5, 0.5]}, "finger_point"),
        ({"variant": "finger", "finger_point": [0.5, 0.0], "Q_w": 1.0}, "Q_w"),
        ({"variant": "finger", "finger_point": [0.5, 0.0], "finger_mu": -1.0}, "finger_mu"),
    ],
)
def test_bad_input_names_the_field(kwargs: dict, field: str) -> None:
    args = {"size": SQUARE, "mass": 1.0, "goal_angle": 0.5}
    args.update(kwargs)
    with pytest.raises(InputError, match=field):
        plan_pivot(args.pop("size"), args.pop("mass"), args.pop("goal_angle"), **args)


@settings(max_examples=30, deadline=None)
@given(
    st.floats(0.05, 2.0),
    st.floats(0.05, 2.0),
    st.floats(0.1, 10.0),
    st.floats(0.0, math.pi / 2),
    st.floats(0.0, math.pi / 2),
    st.integers(1, 15),
    st.floats(0.01, 0.1),  # an open-loop replay amplifies errors by ~1 + h² m g ℓ / I_c a step
    st.floats(0.0, 1.5),
    st.one_of(
        st.none(), st.tuples(st.sampled_from(["right", "top", "left"]), st.floats(-0.9, 0.9))
    ),
)
def test_every_plan_replays_and_keeps_its_cones(
    a: float,
    b: float,
    mass: float,
    start: float,
    goal: float,
    steps: int,
    h: float,
    mu: float,
    finger: tuple[str, float] | None,
) -> None:
    if abs(goal - start) < 1e-3:
        goal = start + 0.1 if start < 1.0 else start - 0.1
    kw: dict = {}
    if finger is not None:
        face, u = finger
        point = {
            "right": [a / 2, u * b / 2],
            "top": [u * a / 2, b / 2],
            "left": [-a / 2, u * b / 2],
        }
        kw = {"variant": "finger", "finger_point": point[face], "finger_mu": 0.8}
    r = plan_pivot([a, b], mass, goal, start_angle=start, steps=steps, time_step=h, mu=mu, **kw)
    if finger is None:
        assert r.success  # a free wrench can always do it
    if not r.success:
        assert r.status is PivotStatus.INFEASIBLE
        return
    check_cones(r)
    assert r.corner_drift <= 1e-12 * max(a, b)
    assert r.poses[-1, 2] == pytest.approx(goal, abs=1e-15)
    replay = replay_pivot(r.setup, r.inputs)
    assert np.abs(replay.poses - r.poses).max() <= 1e-9 * max(1.0, a, b)


def test_replay_reports_a_step_it_cannot_take() -> None:
    """A torque so large that no rotation within ±π of the current angle matches it."""
    r = wrench_plan()
    inputs = r.inputs.copy()
    inputs[2, 2] = 1e6
    replay = replay_pivot(r.setup, inputs)
    assert replay.residual == math.inf and replay.iterations == 3
    assert np.array_equal(replay.poses[3:], np.repeat(replay.poses[2:3], 10, axis=0))
