"""Family-of-modes MPC of pushing and its closed loop (control/push_mpc.py, push_loop.py).

References: Hogan & Rodriguez, *Feedback control of the pusher-slider system* (WAFR 2016): their
controller defaults (N = 35, h = 0.03 s, Q, Q_N, R, the 9 cm 1.053 kg square, μ_g = 0.35,
μ_p = 0.3) and the targets this project holds it to (from a 15° heading error on a straight
line, position error < 3 mm and heading error < 2° after 10 s; figure-eight RMS
< 5 mm over one loop), with the exact limit surface (contactmech.pushing.simulate_push) as the
plant. Each QP is also re-solved here from an independent dense formulation with Clarabel.
"""

from __future__ import annotations

import math

import clarabel
import numpy as np
import pytest
from contactmech.control.push_loop import TrackingStatus, track_push
from contactmech.control.push_mpc import (
    MODES,
    FamilyOfModesMPC,
    MPCSettings,
    MPCStatus,
    wrap_angle,
)
from contactmech.control.push_reference import Figure8Reference, LineReference, SampledReference
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import sparse

from contactmech.errors import InputError
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import PusherSliderMode, pusher_slider

BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 1.053 * 9.81)
EXACT = limit_surface(BOX, 0.35, 1.053 * 9.81, "exact")
MODEL = pusher_slider(LS, BOX, "left", 0.3)


def _dense_qp(mpc, t, state, mode):
    """The QP of ``mode`` written out step by step (dense), solved with Clarabel.

    Returns the optimal ``(ũ_0, cost)`` with OSQP's cost convention (no constant term).
    """
    s, n, h, model = mpc.settings, mpc.settings.horizon, mpc.settings.dt, mpc.model
    xs, us = mpc.reference.at(t + h * np.arange(n + 1))
    x0 = np.asarray(state, float) - xs[0]
    x0[2] = wrap_angle(x0[2])
    nz = 6 * n

    def ucol(k):
        return 6 * k

    def xcol(k):
        return 6 * (k - 1) + 2

    eq_rows, eq_rhs, le_rows, le_rhs = [], [], [], []
    for k in range(n):
        m_k = mode if k == 0 else PusherSliderMode.STICKING
        a, b = model.linearize(xs[k], us[k], m_k)
        _, b_st = model.linearize(xs[k], us[k], "sticking")
        for i in range(4):
            row = np.zeros(nz)
            row[xcol(k + 1) + i] = 1.0
            row[ucol(k) : ucol(k) + 2] = -h * b[i]
            rhs = h * ((b - b_st) @ us[k])[i]
            if k == 0:
                rhs += ((np.eye(4) + h * a) @ x0)[i]
            else:
                row[xcol(k) : xcol(k) + 4] -= np.eye(4)[i] + h * a[i]
            eq_rows.append(row)
            eq_rhs.append(rhs)
        gu, gd, dgu, dgd = model.cone_slopes(np.array([xs[k, 3]]))
        cones = {"up": (gu[0], dgu[0]), "down": (gd[0], dgd[0])}
        for side, sign in (("up", 1.0), ("down", -1.0)):  # sign (v_t - γ v_n) <= 0 sticking
            g, dg = cones[side]
            row = np.zeros(nz)
            row[ucol(k)], row[ucol(k) + 1] = -g, 1.0
            const = us[k, 1] - g * us[k, 0]
            if k > 0:
                row[xcol(k) + 3] = -dg * us[k, 0]
            else:
                const -= dg * us[k, 0] * x0[3]
            if k == 0 and m_k is not PusherSliderMode.STICKING:
                wanted = "up" if m_k is PusherSliderMode.SLIDING_UP else "down"
                if side != wanted:
                    continue
                sign = -sign  # the sliding side of the cone
            le_rows.append(sign * row)
            le_rhs.append(-sign * const)
        for i, (lo, hi) in enumerate(((0.0, s.v_max), (-s.v_max, s.v_max))):
            row = np.zeros(nz)
            row[ucol(k) + i] = 1.0
            le_rows += [row, -row]
            le_rhs += [hi - us[k, i], -(lo - us[k, i])]
        row = np.zeros(nz)
        row[xcol(k + 1) + 3] = 1.0
        le_rows += [row, -row]
        le_rhs += [mpc.p_bounds[1] - xs[k + 1, 3], -(mpc.p_bounds[0] - xs[k + 1, 3])]
    weights = np.zeros(nz)
    q = np.zeros(nz)
    for k in range(n):
        weights[ucol(k) : ucol(k) + 2] = s.R[:2]
        weights[xcol(k + 1) : xcol(k + 1) + 4] = s.Q if k + 1 < n else s.Q_N
    slip = s.R[2] / h**2  # R_p ((p_1 - p_0) / h)^2
    weights[xcol(1) + 3] += slip
    q[xcol(1) + 3] = -2.0 * slip * x0[3]
    a_mat = sparse.csc_matrix(np.vstack(eq_rows + le_rows))
    b_vec = np.array(eq_rhs + le_rhs)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(
        sparse.csc_matrix(np.diag(2.0 * weights)),
        q,
        a_mat,
        b_vec,
        [clarabel.ZeroConeT(len(eq_rows)), clarabel.NonnegativeConeT(len(le_rows))],
        settings,
    )
    sol = solver.solve()
    assert str(sol.status) == "Solved"
    return np.array(sol.x[:2]), float(sol.obj_val)


@pytest.mark.parametrize("offset", [[0, 0, 0.2618, 0], [0.004, -0.006, -0.05, 0.01]])
def test_each_qp_matches_an_independent_dense_solve(offset):
    ref = LineReference(MODEL, 0.05, 0.0)
    mpc = FamilyOfModesMPC(MODEL, ref, MPCSettings(horizon=12))
    state = ref.at([0.6])[0][0] + offset
    step = mpc.control(0.6, state)
    assert step.status is MPCStatus.SOLVED and step.residual <= step.tolerance
    u_nom = ref.at([0.6])[1][0]
    for j, mode in enumerate(MODES):
        du, cost = _dense_qp(mpc, 0.6, state, mode)
        assert step.costs[j] == pytest.approx(cost, rel=2e-3, abs=1e-7)
        if mode is step.mode:
            np.testing.assert_allclose(step.u, u_nom + du, atol=2e-4)


def test_on_the_reference_the_nominal_input_sticks():
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    mpc = FamilyOfModesMPC(MODEL, ref)
    x, u = ref.at([1.0])
    step = mpc.control(1.0, x[0])
    assert step.mode is PusherSliderMode.STICKING
    np.testing.assert_allclose(step.u, u[0], atol=1e-5)
    np.testing.assert_allclose(step.predicted, ref.at(1.0 + 0.03 * np.arange(36))[0], atol=1e-6)


def test_reference_is_a_sticking_motion_of_the_model():
    """ẋ* = f_stick(x*, u*) along the figure-eight (central differences of the reference)."""
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    t = np.array([1.0, 7.3, 20.0, 33.0])
    h = 1e-5
    rate = (ref.at(t + h)[0] - ref.at(t - h)[0]) / (2 * h)
    x, u = ref.at(t)
    np.testing.assert_allclose(MODEL.dynamics(x, u, "sticking"), rate, atol=1e-7)
    assert ref.period == pytest.approx(4 * math.pi * 0.15 / 0.05)
    # periodic and continuous through the crossing of the two circles
    np.testing.assert_allclose(ref.at([0.0])[0], ref.at([ref.period])[0], atol=1e-12)
    np.testing.assert_allclose(
        ref.at([ref.period / 2 - 1e-6])[0], ref.at([ref.period / 2 + 1e-6])[0], atol=1e-6
    )
    up, down = MODEL.cone(0.0)
    assert np.all((u[:, 1] < up * u[:, 0]) & (u[:, 1] > down * u[:, 0]))


def test_line_converges_from_15_degrees_on_the_exact_plant():
    ref = LineReference(MODEL, 0.05, 0.0)
    run = track_push(MODEL, EXACT, BOX, ref, duration=10.0, initial_offset=[0, 0, 0.2618, 0])
    assert run.status is TrackingStatus.COMPLETED and run.fallbacks == 0
    assert run.times[-1] == pytest.approx(10.0)
    assert run.tracking.final_position_error < 3e-3
    assert run.tracking.final_angle_error < math.radians(2.0)
    assert "sliding_up" in run.modes or "sliding_down" in run.modes  # it uses the family
    out = run.to_dict()
    assert set(out) == {
        "times",
        "states",
        "reference",
        "inputs",
        "modes",
        "solve_time",
        "tracking",
        "status",
        "success",
        "message",
    }
    assert len(out["states"]) == len(out["times"]) == len(out["inputs"]) + 1


def test_figure_eight_rms_under_5mm_over_one_loop_on_the_exact_plant():
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    run = track_push(MODEL, EXACT, BOX, ref, duration=ref.period)
    assert run.status is TrackingStatus.COMPLETED and run.fallbacks == 0
    assert run.tracking.rms_position < 5e-3
    assert run.tracking.final_position_error < 1e-2


def test_ellipsoid_plant_on_the_reference_stays_on_it():
    """No model mismatch: the loop reproduces the reference (the plant is simulate_push)."""
    ref = Figure8Reference(MODEL, 0.15, 0.05)
    run = track_push(MODEL, LS, BOX, ref, duration=1.5)
    assert run.tracking.rms_position < 1e-5
    assert set(run.modes) == {"sticking"}


def test_noise_is_seeded_and_sampled_reference_holds_the_end():
    ref = LineReference(MODEL, 0.05, 0.0)
    kw = {"duration": 0.6, "noise": [1e-3, 1e-3, 0.01], "seed": 3}
    a = track_push(MODEL, LS, BOX, ref, **kw)
    b = track_push(MODEL, LS, BOX, ref, **kw)
    np.testing.assert_array_equal(a.states, b.states)
    assert not np.array_equal(a.states, track_push(MODEL, LS, BOX, ref, duration=0.6).states)
    x, u = ref.at(np.arange(5) * 0.5)
    plan = SampledReference(np.arange(5) * 0.5, x, u[:-1])
    xs, us = plan.at([1.25, 9.0])
    np.testing.assert_allclose(xs[0], ref.at([1.25])[0][0], atol=1e-12)
    np.testing.assert_allclose(xs[1], x[-1])
    np.testing.assert_array_equal(us[1], [0.0, 0.0])


def test_bad_settings_and_offsets_are_input_errors():
    with pytest.raises(InputError, match="horizon"):
        MPCSettings(horizon=0)
    with pytest.raises(InputError, match="Q"):
        MPCSettings(Q=[1, 2, 3])
    with pytest.raises(InputError, match="R"):
        MPCSettings(R=[0.0, 1.0, 0.0])
    with pytest.raises(InputError, match="dt"):
        MPCSettings(dt=math.nan)
    with pytest.raises(InputError, match="method"):
        MPCSettings(method="pid")
    ref = LineReference(MODEL, 0.05, 0.0)
    with pytest.raises(InputError, match="initial_offset"):
        track_push(MODEL, LS, BOX, ref, duration=1.0, initial_offset=[0, 0, 0, 0.05])
    with pytest.raises(InputError, match="noise"):
        track_push(MODEL, LS, BOX, ref, duration=1.0, noise=[-1.0, 0, 0])
    with pytest.raises(InputError, match="speed"):
        LineReference(MODEL, 0.0, 0.0)


def test_closed_loop_is_invariant_under_the_reference_heading():
    """Equal x and y weights: rotating the line and the start rotates the whole run."""
    runs = []
    for heading in (0.0, 1.0, -2.5):
        c, s = math.cos(heading), math.sin(heading)
        offset = [0.002 * c + 0.001 * s, 0.002 * s - 0.001 * c, 0.2, 0.003]  # R(heading) (2, -1)
        ref = LineReference(MODEL, 0.05, heading)
        runs.append(track_push(MODEL, EXACT, BOX, ref, duration=1.0, initial_offset=offset))
    errors = [np.hypot(*(r.states[:, :2] - r.reference[:, :2]).T) for r in runs]
    for other, run in zip(errors[1:], runs[1:]):
        np.testing.assert_allclose(other, errors[0], atol=1e-9)
        np.testing.assert_allclose(run.states[:, 3], runs[0].states[:, 3], atol=1e-9)
        assert run.modes == runs[0].modes


@given(
    radius=st.floats(0.08, 1.0),
    speed=st.floats(0.01, 0.1),
    heading=st.floats(-3.0, 3.0),
    face=st.sampled_from(["left", "right", "top", "bottom"]),
    t=st.floats(0.0, 60.0),
)
@settings(max_examples=30, deadline=None)
def test_references_are_sticking_motions_on_every_face(radius, speed, heading, face, t):
    model = pusher_slider(LS, BOX, face, 0.3)
    for ref in (
        Figure8Reference(model, radius, speed, heading),
        LineReference(model, speed, heading),
    ):
        h = 1e-6
        rate = (ref.at([t + h])[0] - ref.at([t - h])[0]) / (2 * h)
        x, u = ref.at([t])
        if isinstance(ref, Figure8Reference) and min(t % ref.period, -t % ref.period) < 1e-5:
            continue  # the curvature jumps where the circles meet
        if isinstance(ref, Figure8Reference) and abs(t % ref.period - ref.period / 2) < 1e-5:
            continue
        np.testing.assert_allclose(model.dynamics(x[0], u[0], "sticking"), rate[0], atol=1e-6)
    np.testing.assert_allclose(ref.at([0.0])[0][0], [0.0, 0.0, ref.at([0.0])[0][0][2], 0.0])


def test_a_turning_plan_is_tracked_on_the_exact_plant():
    """plan_push on the left face, then tracked: the planner's output as reference."""
    from contactmech.contact import Contact
    from contactmech.planning import plan_push
    from contactmech.pushing import PushSetup

    setup = PushSetup(BOX, EXACT, (Contact([-0.045, 0.0], [1.0, 0.0], mu=0.3),), velocity=[0.05, 0])
    plan = plan_push(setup, [0, 0, 0], [0.3, 0.1, 0.5], faces=["left"], dt=0.03)
    assert plan.success
    ref = SampledReference(plan.times, plan.states, plan.inputs)
    run = track_push(MODEL, EXACT, BOX, ref, duration=float(plan.times[-1]))
    assert run.status is TrackingStatus.COMPLETED and run.fallbacks == 0
    assert run.tracking.rms_position < 5e-3
    assert run.tracking.final_position_error < 5e-3
    assert run.tracking.final_angle_error < math.radians(3.0)
