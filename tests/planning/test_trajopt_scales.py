"""The trajopt re-check is relative to the problem's own magnitudes (:class:`Scales`).

Sources: dimensional analysis of the Stewart–Trinkle transcription (Posa, Cantu & Tedrake,
IJRR 2014, eqs. 7-12; :mod:`contactmech.planning.trajopt_models`): scaling every mass by
``a`` and every length (and ``g``) by ``b`` maps a solution to a solution with positions and
velocities times ``b`` and forces times ``a b``, so a re-check that certifies physics must give
the same numbers. An absolute one does not: it passed a 1e-8 kg box floating above the table.
The optimiser is posed in the same scales, so the scaled problem's answer is the scaled answer.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech.planning.complementarity import ComplementarityNLP, solve_continuation
from contactmech.planning.trajopt import (
    TrajoptStatus,
    contact_implicit_trajopt,
    trajopt_point_mass,
)
from contactmech.planning.trajopt_models import PointMassProblem, PushBoxProblem

#: Which unit each variable of the two problems carries, in ``nlp.split`` order.
POINT_MASS_UNITS = ("L", "L", "L", "L", "F", "F", "F", "L", "F")  # x y v vy cn b1 b2 gamma u
PUSH_BOX_UNITS = ("L", "L", "L", "L", "F", "F", "F", "L", "L", "L", "F")  # ... xf u lam


def _solved(problem):
    nlp = ComplementarityNLP()
    problem.build(nlp)
    run = solve_continuation(nlp)
    assert run.success
    return nlp.split(run.x)


POINT_MASS = PointMassProblem(duration=1.0, knots=10)
PUSH_BOX = PushBoxProblem(knots=12)
ANSWERS = {}


def _answer(problem):
    if problem.name not in ANSWERS:
        ANSWERS[problem.name] = _solved(problem)
    return ANSWERS[problem.name]


def _scaled(problem, a: float, b: float):
    if isinstance(problem, PointMassProblem):
        return dataclasses.replace(
            problem,
            mass=a * problem.mass,
            start=b * problem.start,
            goal=b * problem.goal,
            force_limit=a * b * problem.force_limit,
            gravity=b * problem.gravity,
        ), POINT_MASS_UNITS
    lengths = ("box_size", "finger_radius", "start_gap", "goal", "release_gap", "speed_limit")
    changes = {k: b * getattr(problem, k) for k in lengths}
    return dataclasses.replace(
        problem, box_mass=a * problem.box_mass, gravity=b * problem.gravity, **changes
    ), PUSH_BOX_UNITS


exponents = st.sampled_from([-100, -30, -6, 0, 6, 30, 100])


@pytest.mark.parametrize("problem", [POINT_MASS, PUSH_BOX], ids=lambda p: p.name)
@given(mass_exp=exponents, length_exp=exponents)
@settings(max_examples=12, deadline=None)
def test_the_recheck_is_the_same_at_every_scale(problem, mass_exp, length_exp):
    assume(abs(mass_exp + length_exp) <= 100)  # forces a b within what validation accepts
    a, b = 10.0**mass_exp, 10.0**length_exp
    base = problem.solution(_answer(problem))
    scaled, units = _scaled(problem, a, b)
    values = [v * (b if u == "L" else a * b) for v, u in zip(_answer(problem), units, strict=True)]
    sol = scaled.solution(values)
    assert sol.dynamics_residual == pytest.approx(base.dynamics_residual, rel=1e-6, abs=1e-15)
    assert sol.complementarity == pytest.approx(base.complementarity, rel=1e-6, abs=1e-15)
    assert max(base.dynamics_residual, base.complementarity) < 1e-6


def test_a_floating_box_fails_the_recheck_whatever_its_mass():
    """The solved push with the box lifted 3 cm: its table force ``c_n`` is ``m g`` small."""
    values = [v.copy() for v in _answer(PUSH_BOX)]
    for mass in (1.0, 1e-8):
        problem = dataclasses.replace(PUSH_BOX, box_mass=mass)
        lifted = [v * (mass if u == "F" else 1.0) for v, u in zip(values, PUSH_BOX_UNITS)]
        lifted[1] = lifted[1] + 0.03  # y: 3 cm above the table at every knot
        sol = problem.solution(lifted)
        assert sol.complementarity > 1e-3  # y c_n / (L F): the table pushes a floating box


def test_the_issue_cases_solve_to_the_unit_answer():
    """mass 1e-140 (with the default 10 N limit: a bound, not a magnitude) and push_box with
    box_mass 1e-8: before the program was posed in its scales they came out "inaccurate"
    (the box 3 cm in the air); now solved, states and objective as at 1 kg."""
    base = trajopt_point_mass(duration=1.0, knots=10)
    tiny = trajopt_point_mass(duration=1.0, knots=10, mass=1e-140)
    assert base.status is tiny.status is TrajoptStatus.SOLVED
    np.testing.assert_allclose(tiny.states, base.states, atol=1e-6)
    assert tiny.objective / 1e-280 == pytest.approx(base.objective, rel=1e-6)
    push = contact_implicit_trajopt(PUSH_BOX)
    light = contact_implicit_trajopt(dataclasses.replace(PUSH_BOX, box_mass=1e-8))
    assert push.status is light.status is TrajoptStatus.SOLVED
    np.testing.assert_allclose(light.states, push.states, atol=1e-6)
    assert float(np.abs(light.states[:, 1]).max()) < 1e-6  # on the table, not floating
    np.testing.assert_allclose(light.forces / 1e-8, push.forces, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("problem", [POINT_MASS, PUSH_BOX], ids=lambda p: p.name)
@given(mass_exp=exponents, length_exp=exponents)
@settings(max_examples=4, deadline=None)
def test_the_optimiser_gives_the_same_relative_answer_at_every_scale(problem, mass_exp, length_exp):
    """The dimensional analysis of the module docstring applied to the optimiser itself:
    the scaled problem is the same program, so its answer is the unit answer times the
    factors (positions and velocities b, forces a b, cost (a b)^2 or b^2), with the same
    status."""
    assume(abs(mass_exp + length_exp) <= 100)
    a, b = 10.0**mass_exp, 10.0**length_exp
    base = contact_implicit_trajopt(problem)
    scaled, _ = _scaled(problem, a, b)
    r = contact_implicit_trajopt(scaled)
    assert r.status is base.status is TrajoptStatus.SOLVED
    np.testing.assert_allclose(r.states / b, base.states, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(r.forces / (a * b), base.forces, rtol=1e-5, atol=1e-5)
    cost = (a * b) ** 2 if isinstance(problem, PointMassProblem) else b**2
    assert r.objective / cost == pytest.approx(base.objective, rel=1e-6)
    assert r.schedule.tolist() == base.schedule.tolist()
