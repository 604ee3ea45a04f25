"""Contact-implicit trajectory optimisation (Posa, Cantu and Tedrake, IJRR 2014).

Closed forms derived in :mod:`contactmech.planning.trajopt` (least ∫u² for a rest-to-rest
move of the point mass of notes §2.4.1 with Coulomb friction).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.constants import STANDARD_GRAVITY
from contactmech.errors import InputError, MissingExtraError
from contactmech.planning import (
    PointMassProblem,
    PushProblem,
    TrajoptStatus,
    contact_implicit_trajopt,
    trajopt_point_mass,
    trajopt_push_box,
)
from contactmech.planning.complementarity import EPSILONS
from contactmech.planning.trajopt_models import complementarity_violation
from contactmech.planning.trajopt_replay import replay_push

G = STANDARD_GRAVITY


@pytest.fixture(scope="module")
def point_mass():
    """plan_trajopt_point_mass.yaml (docs/errata.md): m = 1, mu = 0.3, 0 -> 1 m in 2 s, |u| <= 10 N,
    40 intervals."""
    return trajopt_point_mass()


@pytest.fixture(scope="module")
def push():
    """plan_trajopt_push.yaml: 0.2 m, 1 kg box, mu = 0.4, pushed 0 -> 0.3 m from 0.1 m away."""
    return trajopt_push_box()


def test_point_mass_solution_is_rechecked(point_mass):
    r = point_mass
    assert r.status is TrajoptStatus.SOLVED and r.success
    assert r.dynamics_residual < 1e-6 and r.complementarity < 1e-6
    assert r.epsilons[-1] == pytest.approx(EPSILONS[-1])
    x, v = r.states[:, 0], r.states[:, 2]
    assert x[0] == pytest.approx(0, abs=1e-9) and x[-1] == pytest.approx(1, abs=1e-9)
    assert v[0] == pytest.approx(0, abs=1e-9) and v[-1] == pytest.approx(0, abs=1e-9)
    assert np.all(np.abs(r.inputs) <= 10 + 1e-9)


def test_point_mass_sticks_slides_sticks_at_the_closed_form_cost(point_mass):
    """T = 2 s is longer than tau* = sqrt(6 dx / (mu g)) = 1.428 s: the optimum sticks, slides
    for tau*, sticks; its cost (4/3)(mu m g)^2 tau* is below sliding the whole 2 s."""
    r = point_mass
    mu, h = 0.3, 2.0 / 40
    tau = math.sqrt(6.0 / (mu * G))
    best = 4.0 / 3.0 * (mu * G) ** 2 * tau
    always_sliding = (mu * G) ** 2 * 2.0 + 12.0 / 2.0**3
    assert best < always_sliding - 2.0
    assert r.objective == pytest.approx(best, rel=5e-3)
    moving = np.flatnonzero(r.states[1:, 2] > 1e-6)  # intervals ending with v > 0
    window = (moving[-1] - moving[0] + 2) * h  # the sliding window, knots where v > 0
    assert window == pytest.approx(tau, abs=2 * h)
    assert np.all(np.diff(moving) == 1)  # one window: splitting the move costs more
    stuck = np.setdiff1d(np.arange(40), np.concatenate([moving, moving + 1]))
    assert len(stuck) >= 8  # (T - tau*) / h = 11.4 intervals at rest ...
    assert np.allclose(r.inputs[stuck, 0], 0.0, atol=1e-5)  # ... and no force there
    assert r.schedule.all()  # the ground always carries the weight
    inside = r.inputs[moving[1:-1], 0]  # well inside the window: u = mu m g + m a
    t = (moving[1:-1] - moving[0] + 0.5) * h
    assert np.allclose(inside, mu * G + 6.0 * (tau - 2 * t) / tau**3, atol=0.12)
    problem = PointMassProblem()
    assert problem.sliding_time == pytest.approx(tau) and problem.optimal_cost == pytest.approx(
        best
    )
    start = r.times[moving[0]]
    mid = r.times[:-1] + h / 2
    assert np.allclose(r.inputs[:, 0], problem.reference_input(mid, start), atol=0.15)
    # the window ends where u reaches 0: 6 dx / tau*^2 = mu g
    assert problem.reference_input(np.array([start + tau - 1e-9]), start)[0] == pytest.approx(
        0.0, abs=1e-6
    )


def test_point_mass_always_sliding_matches_the_discrete_closed_form():
    """T = 1.2 s < tau*: the mass slides the whole time. Discrete optimum (implicit Euler,
    v_k = 6 dx k (N - k) / (h (N^3 - N))): u_k = mu m g + 6 m dx (N - 2k - 1) / (h^2 (N^3 - N)),
    and the continuous u(t) = mu m g + 6 m dx (T - 2t) / T^3 at the interval midpoints."""
    n, tt, mu, m = 40, 1.2, 0.3, 2.0
    r = trajopt_point_mass(duration=tt, knots=n, mass=m, force_limit=30.0)
    assert r.success
    h = tt / n
    k = np.arange(n)
    exact = mu * m * G + 6 * m * (n - 2 * k - 1) / (h**2 * (n**3 - n))
    assert np.allclose(r.inputs[:, 0], exact, atol=1e-5)
    problem = PointMassProblem(duration=tt, knots=n, mass=m)
    continuous = problem.reference_input((k + 0.5) * h)
    # the discrete acceleration part is the continuous one times N^2 / (N^2 - 1)
    bound = 6 * m / tt**2 / (n * n - 1) + 1e-5
    assert np.max(np.abs(r.inputs[:, 0] - continuous)) <= bound
    assert r.objective == pytest.approx(h * float(np.sum(exact**2)), rel=1e-7)


def test_push_makes_and_breaks_contact_and_leaves_the_box_at_rest(push):
    r = push
    assert r.status is TrajoptStatus.SOLVED, r.message
    assert r.dynamics_residual < 1e-6 and r.complementarity < 1e-6
    box_x, box_v, finger = r.states[:, 0], r.states[:, 2], r.states[:, 4]
    assert box_x[0] == pytest.approx(0, abs=1e-9)
    assert box_x[-1] == pytest.approx(0.3, abs=1e-8) and box_v[-1] == pytest.approx(0, abs=1e-8)
    assert finger[0] == pytest.approx(-0.21, abs=1e-12)
    contact = r.schedule[:, 0]
    assert not contact[0] and contact.any() and not contact[-1]
    assert r.contact_changes(0) >= 2  # made, then broken
    gap = box_x - 0.1 - 0.01 - finger
    assert np.all(gap >= -1e-9)  # never inside the box
    assert gap[-1] >= 0.02 - 1e-9  # released
    first = int(np.argmax(contact))
    assert np.allclose(box_x[: first + 1], 0.0, atol=1e-7)  # box still until touched
    assert np.all(r.forces[:, 0] >= -1e-12)  # the finger only pushes


def test_push_friction_obeys_coulomb(push):
    r = push
    fn, ft = r.forces[:, 1], r.forces[:, 2]
    assert np.allclose(fn, 1.0 * G, rtol=1e-6)  # the table carries the weight
    assert np.all(np.abs(ft) <= 0.4 * fn + 1e-6)
    sliding = r.states[1:, 2] > 1e-4
    assert np.allclose(ft[sliding], -0.4 * fn[sliding], rtol=1e-4)


def test_complementarity_violation_detects_each_failure():
    ok = (np.array([0.0, 2.0]), np.array([3.0, 0.0]))
    assert complementarity_violation([ok]) == 0.0
    assert complementarity_violation([(np.array([-1e-3]), np.array([0.0]))]) == 1e-3
    assert complementarity_violation([(np.array([0.0]), np.array([-2e-3]))]) == 2e-3
    assert complementarity_violation([(np.array([1e-2]), np.array([1e-2]))]) == 1e-4


def test_unreachable_goal_is_a_status_not_an_answer():
    """Force limit below the friction offset mu m g: the mass cannot move at all."""
    r = trajopt_point_mass(force_limit=2.0, knots=10)
    assert r.status in (TrajoptStatus.INFEASIBLE, TrajoptStatus.FAILED)
    assert not r.success and math.isnan(r.objective)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mu": -0.1}, "mu"),
        ({"mass": 0.0}, "mass"),
        ({"duration": float("nan")}, "duration"),
        ({"knots": 1}, "knots"),
        ({"goal": float("inf")}, "goal"),
        ({"force_limit": -1.0}, "force_limit"),
    ],
)
def test_point_mass_bad_input(kwargs, field):
    with pytest.raises(InputError) as exc:
        PointMassProblem(**kwargs)
    assert exc.value.field == field


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"finger_radius": 0.2}, "finger_radius"),
        ({"box_size": 0.0}, "box_size"),
        ({"speed_limit": 0.01}, "speed_limit"),
        ({"release_gap": -1.0}, "release_gap"),
    ],
)
def test_push_bad_input(kwargs, field):
    with pytest.raises(InputError) as exc:
        PushProblem(**kwargs)
    assert exc.value.field == field


def test_bad_schedule_and_problem():
    with pytest.raises(InputError, match="decreasing"):
        contact_implicit_trajopt(PointMassProblem(knots=4), epsilons=[1e-3, 1e-2])
    with pytest.raises(InputError, match="epsilons"):
        contact_implicit_trajopt(PointMassProblem(knots=4), epsilons=[0.0])
    with pytest.raises(InputError, match="problem"):
        contact_implicit_trajopt("push")  # type: ignore[arg-type]


def test_to_dict_has_the_plan_fields(push):
    d = push.to_dict()
    for key in ("problem", "status", "success", "message", "objective", "solve_time"):
        assert key in d
    for key in ("poses", "forces", "wrenches", "inputs"):
        assert isinstance(d[key], list)
    assert d["problem"] == "trajopt" and d["model"] == "push_box"
    assert np.asarray(d["poses"]).shape == (51, 2, 3)


def test_push_box_keyword_api():
    r = trajopt_push_box(knots=20, goal=0.1, duration=1.0)
    assert r.success and r.states[-1, 0] == pytest.approx(0.1, abs=1e-8)


def test_planned_push_replays_in_the_simulator(push):
    """The planned finger path, replayed as a kinematic circle in the
    Stewart-Trinkle simulator (box on a static floor), leaves the box within 5 mm of the
    planned final pose; at the plan's own step the two solve the same equations."""
    problem = PushProblem()
    scene, traj = replay_push(problem, push)
    assert traj.lcp_failures == 0
    assert scene.timestep == pytest.approx(problem.h)
    final = traj.poses[-1, 0]
    assert np.abs(final - push.poses[-1, 0]).max() < 1e-6  # well inside 5 mm
    assert np.abs(traj.poses[:, 0] - push.poses[:, 0]).max() < 1e-6  # the whole way
    assert np.allclose(traj.poses[:, 1, 0], push.poses[:, 1, 0], atol=1e-12)  # finger on path
    assert traj.twists[-1, 0] == pytest.approx([0, 0, 0], abs=1e-9)  # at rest


def test_finer_replay_differs_by_the_plans_integration_error(push):
    """At h/2 the slide after release is integrated better: the box goes about v h / 2
    further (v its speed when released, h the plan's interval), here ~5 mm."""
    problem = PushProblem()
    _, traj = replay_push(problem, push, timestep=problem.h / 2)
    last = int(np.flatnonzero(push.schedule[:, 0])[-1])
    release_speed = push.states[last + 1, 2]
    shift = traj.poses[-1, 0, 0] - push.poses[-1, 0, 0]
    assert 0 < shift <= release_speed * problem.h / 2 + 1e-3
    with pytest.raises(InputError, match="push_box"):
        replay_push(problem, trajopt_point_mass(knots=10))


@settings(max_examples=4, deadline=None)
@given(
    st.floats(0.1, 0.8),
    st.floats(0.3, 1.5),
    st.sampled_from([-1.0, 1.0]),
    st.floats(0.6, 2.5),
    st.floats(0.5, 3.0),
)
def test_point_mass_optimum_is_the_closed_form(mu, distance, sign, factor, mass):
    """For any mu, Δx, m and T = factor tau* (force limit not binding) the optimiser's cost
    is the closed form: (4/3)(mu m g)² tau* when T > tau*, the always-sliding cost when
    T <= tau*, to the grid's discretisation error, with the answer re-checked."""
    n = 24
    duration = factor * math.sqrt(6 * distance / (mu * G))
    problem = PointMassProblem(
        mu=mu, goal=sign * distance, duration=duration, mass=mass, knots=n, force_limit=500.0
    )
    assert problem.sliding_time >= 8 * problem.h  # the window is resolved by the grid
    r = contact_implicit_trajopt(problem)
    assert r.success, r.message
    assert r.dynamics_residual < 1e-6 and r.complementarity < 1e-6
    assert r.states[-1, 0] == pytest.approx(sign * distance, abs=1e-8)
    assert r.objective == pytest.approx(problem.optimal_cost, rel=1e-2)
    assert np.all(sign * r.states[:, 2] >= -1e-7)  # it never moves backwards


def test_casadi_is_imported_only_when_solving(monkeypatch):
    """The base install imports without the planning extra; a solve without CasADi says
    which extra to install."""
    import subprocess
    import sys

    code = (
        "import sys, contactmech, contactmech.planning, contactmech.files.plan_file, "
        "contactmech.cli.plan; print('casadi' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
    monkeypatch.setitem(sys.modules, "casadi", None)  # import casadi now raises ImportError
    with pytest.raises(MissingExtraError, match=r"contactmech\[planning\]"):
        trajopt_point_mass(knots=4)


@settings(max_examples=3, deadline=None)
@given(
    st.floats(0.05, 0.5),
    st.floats(0.0, 0.3),
    st.floats(0.1, 0.9),
    st.floats(0.3, 3.0),
    st.floats(1.5, 3.0),
)
def test_push_obeys_coulomb_and_contact_for_any_box(goal, gap, mu, mass, duration):
    """For any push: the box is still until touched, never moves backwards, and when free
    it slows by exactly mu g per unit time (Coulomb, notes §2.4.1); it ends at rest at the
    goal, the finger released."""
    problem = PushProblem(
        goal=goal, start_gap=gap, mu=mu, box_mass=mass, duration=duration, knots=30
    )
    r = contact_implicit_trajopt(problem)
    assert r.success, r.message
    x, v, finger = r.states[:, 0], r.states[:, 2], r.states[:, 4]
    assert x[-1] == pytest.approx(goal, abs=1e-7) and v[-1] == pytest.approx(0, abs=1e-7)
    touching = r.schedule[:, 0]
    first = int(np.argmax(touching))
    assert touching.any() and not touching[-1]
    assert np.allclose(x[: first + 1], 0.0, atol=1e-7)
    assert np.all(v >= -1e-7)
    free = ~touching & (v[1:] > 1e-4)
    assert np.allclose(np.diff(v)[free], -mu * G * problem.h, atol=1e-5)
    assert problem.gap(x[-1], finger[-1]) >= problem.release_gap - 1e-9
