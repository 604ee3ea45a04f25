"""Planned grasps lifted in the 3-D step (:mod:`contactmech.dynamics.grasp_lift`).

Closed form (Coulomb friction on two opposed faces; Mason, *Mechanics of Robotic
Manipulation*, §6, as in ``test_spatial_grasp.py``): a box of mass m squeezed with force F on
two opposite faces and lifted with acceleration a is held iff 2 mu F >= m (g + a). The least
squeeze of the finger model is that threshold, and the simulated lift agrees within 2 % on
both sides. The least squeeze is checked as what it claims to be (every contact force inside
its exact cone at s*, some outside just below), and grasps the 3-D step cannot take get a
status, not an exception. The shipped mug (a non-convex mesh made by mug_mesh) lifts as the
compound of its convex pieces; a grasp that holds rises with the fingers as one rigid group,
``a h^2 n (n + 1) / 2`` after ``n`` semi-implicit Euler steps.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics.grasp_lift import (
    LiftStatus,
    grasp_forces,
    least_squeeze,
    lift_shape,
    simulate_lift,
)
from contactmech.grasp.mesh import mesh_solid, mug_mesh
from contactmech.grasp.objects import box_object
from contactmech.grasp.solids import box_solid
from contactmech.grasp.synthesis import PlannedGrasp, plan_grasps

MU, MASS, ACCEL = 0.5, 0.2, 2.0
BOX = box_solid([0.06, 0.05, 0.04])
FACES = (np.array([[-0.03, 0.0, 0.0], [0.03, 0.0, 0.0]]), np.array([[1.0, 0, 0], [-1, 0, 0]]))


def _grasp(points: np.ndarray, normals: np.ndarray) -> PlannedGrasp:
    return PlannedGrasp(1, points, normals, 0.06, {}, True, True)


def test_the_least_squeeze_of_two_opposed_fingers_is_the_closed_form() -> None:
    s = least_squeeze(*FACES, MU, np.zeros(3), [0.0, 0.0, MASS * (G + ACCEL)])
    assert s == pytest.approx(MASS * (G + ACCEL) / (2 * MU), rel=1e-8)


@pytest.mark.parametrize("ratio", [1.02, 0.98])
def test_a_box_lifts_iff_two_mu_f_covers_its_weight_and_lift(ratio: float) -> None:
    threshold = MASS * (G + ACCEL) / (2 * MU)
    r = simulate_lift(
        BOX,
        _grasp(*FACES),
        MU,
        mass=MASS,
        squeeze=ratio * threshold,
        acceleration=ACCEL,
        duration=0.05,
        slip_tolerance=1e-6,
    )
    assert r.success and r.iterations == 50 and r.residual < 1e-6
    rise = 0.5 * ACCEL * 0.05 * 0.051  # semi-implicit Euler: a h^2 n (n + 1) / 2, m
    if ratio > 1:
        assert r.status is LiftStatus.HELD and r.held and r.slip < 1e-9
        assert r.lift == pytest.approx(rise, rel=1e-6)
        assert r.hand_lift == pytest.approx(rise, rel=1e-6)
    else:  # the box lags by (g + a)(1 - ratio), the unloaded fingers gain m/(2 m_f) of it
        assert r.status is LiftStatus.SLIPPED and not r.held
        relative = (G + ACCEL) * (1 - ratio) * (1 + MASS / (2 * 0.02))
        assert r.slip == pytest.approx(0.5 * relative * 0.05 * 0.051, rel=1e-3)


@settings(max_examples=20, deadline=None)
@given(
    st.floats(0.2, 1.0),
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    st.floats(-0.6, 0.6),
)
def test_the_least_squeeze_is_the_edge_of_the_cones(mu, load, angle) -> None:
    # three contacts on a unit sphere's equator (normals to its centre), one turned by angle
    turns = np.array([0.0, 2.1 + angle, 4.2])
    points = np.column_stack([np.cos(turns), np.sin(turns), np.zeros(3)])
    normals = -points
    s = least_squeeze(points, normals, mu, np.zeros(3), load)
    assert np.isfinite(s)

    def margins(scale: float) -> np.ndarray:
        f = grasp_forces(points, normals, mu, np.zeros(3), load, scale)
        fn = np.einsum("kd,kd->k", f, normals)
        return mu * fn - np.linalg.norm(f - fn[:, None] * normals, axis=1)

    assert margins(s).min() >= -1e-9 * (1 + s)
    if s > 1e-6:
        assert margins(0.99 * s).min() < 0


def test_objects_the_step_cannot_take_get_a_status_not_an_error() -> None:
    planar = _grasp(np.array([[-0.05, 0.0], [0.05, 0.0]]), np.array([[1.0, 0], [-1, 0]]))
    flat = simulate_lift(box_object(0.1, 0.06), planar, MU)
    mug = mug_mesh()
    cup = simulate_lift(mesh_solid(mug.vertices, mug.faces, "cup"), _grasp(*FACES), MU)
    for r in (flat, cup):
        assert r.status is LiftStatus.UNSUPPORTED and not r.success and not r.held
        assert r.to_dict()["lift"] is None
    assert "planar" in flat.message and "not convex" in cup.message


def test_the_best_planned_grasp_of_the_mug_lifts_it_as_its_convex_pieces() -> None:
    # the planner's parallel jaw pinches the 5 mm wall: a pad flat on an outer facet, and on
    # the concave inner wall (where a flat pad would start inside the mug) a point finger,
    # the pad passing the torsion about the chord alone. A held grasp rises with the fingers
    # as one group: a h^2 n (n + 1) / 2 after n steps.
    mug = mug_mesh()
    shape, reason = lift_shape(mug)
    assert reason == "" and shape is not None and len(shape.parts) == 49
    best = plan_grasps(mug, samples=200, top=1).grasps[0]
    steps = 50
    r = simulate_lift(mug, best, MU, duration=steps * 1e-3)
    assert r.status is LiftStatus.HELD and r.held and r.success and r.iterations == steps
    assert r.residual <= 1e-5 * 1e-5  # certified to the sweeps' target
    rise = 0.5 * ACCEL * 1e-6 * steps * (steps + 1)
    assert r.lift == pytest.approx(rise, rel=1e-6)
    assert r.hand_lift == pytest.approx(rise, rel=1e-6)
    assert r.slip < 1e-9
