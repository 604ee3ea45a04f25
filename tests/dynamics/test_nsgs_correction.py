"""The position correction of NSGS islands (``nsgs.correct_positions``) and its slop.

Closed forms: one circle on the floor with inverse mass ``W`` and normal row ``J_n = (0, 1,
0)``: the correction LCP ``J_n W J_nᵀ p + beta min(phi', 0) >= 0 ⊥ p >= 0`` has ``p = -beta
phi' / (J_n W J_nᵀ)`` and moves the circle up by ``W J_nᵀ p = beta |phi'|`` (Cline and Pai
2003, as ``stabilization``'s module docstring); an overlap within the contact slop (1 nm,
Box2D's linear slop, Catto 2005) is touching and is not corrected.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics import Body, Scene, Shape, StaticGeometry
from contactmech.dynamics.contact_law import CONTACT_SLOP
from contactmech.dynamics.nsgs import correct_positions
from contactmech.dynamics.simulate_kernels import run_packed
from contactmech.dynamics.step_kernels import S_PIVOTS

H = 0.001
BETA = 0.2


def _circle_on_floor() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    jac = np.zeros((1, 12))
    jac[0, :6] = [0.0, 1.0, 0.0, 1.0, 0.0, 0.0]  # rows (n, t) of a circle on the floor
    return jac, np.array([[0, -1]]), np.array([[10.0, 10.0, 4000.0]])  # 0.1 kg, r = 0.05


@given(depth=st.floats(2.0, 1e6))
@settings(max_examples=30, deadline=None)
def test_a_penetration_beyond_the_slop_is_corrected_by_its_closed_form(depth: float) -> None:
    jac, slot, w = _circle_on_floor()
    phi = np.array([-depth * CONTACT_SLOP])
    dq = np.zeros((1, 3))
    ok, _, m = correct_positions(jac, slot, w, np.zeros((1, 3)), np.zeros((1, 3)), phi, H, BETA,
                                 1e-5, 1000, dq, CONTACT_SLOP)  # fmt: skip
    assert ok and m == 1
    assert dq[0, 1] == pytest.approx(BETA * depth * CONTACT_SLOP, rel=1e-5)
    assert dq[0, 0] == 0.0 and dq[0, 2] == 0.0


@pytest.mark.parametrize("depth", [0.0, 0.5, 1.0])
def test_an_overlap_within_the_slop_is_touching(depth: float) -> None:
    jac, slot, w = _circle_on_floor()
    dq = np.ones((1, 3))
    ok, sweeps, m = correct_positions(jac, slot, w, np.zeros((1, 3)), np.zeros((1, 3)),
                                      np.array([-depth * CONTACT_SLOP]), H, BETA, 1e-5, 1000,
                                      dq, CONTACT_SLOP)  # fmt: skip
    assert ok and sweeps == 0 and m == 0 and np.all(dq == 0.0)


def _pile(rows: int, per_row: int, r: float = 0.05, mu: float = 0.5) -> Scene:
    width = (2 * per_row + 1) * r
    walls = (
        StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=mu),
        StaticGeometry.halfplane([0.0, 0.0], [1.0, 0.0], mu=mu),
        StaticGeometry.halfplane([width, 0.0], [-1.0, 0.0], mu=mu),
    )
    bodies = tuple(
        Body(f"c{row}_{k}", Shape.circle(r), 0.1,
             position=[r * (1 + row % 2) + 2 * r * k, r + math.sqrt(3) * r * row], mu=mu)
        for row in range(rows)
        for k in range(per_row)
    )  # fmt: skip
    return Scene(bodies, walls, timestep=H, lcp_max_iterations=20000)


def test_a_pile_at_rest_does_not_correct_the_overlaps_its_tolerance_leaves() -> None:
    """A hex pile of 400 circles at rest (one NSGS island of 1,161 contacts), 40 steps: the
    overlaps of ``~tol V h`` (1e-10 m) a certified step leaves stay within the slop, so the
    warm steps cost about one sweep each (measured: 1.3 with the correction's sweeps; 89
    when every such overlap was corrected), every step is within the tolerance, no contact
    overlaps beyond the slop and no circle moves more than its rows' slops (20 nm; the
    piles' target is 1e-6 m after 1 s, ``benchmarks/bench_scale.py``)."""
    scene = _pile(20, 20)
    _, st1 = run_packed(scene, duration=H)
    traj, st = run_packed(scene, duration=40 * H)
    assert traj.success and traj.steps_over_tolerance == 0
    assert set(traj.lcp_methods.tolist()) == {"nsgs"}
    warm = (st[S_PIVOTS] - st1[S_PIVOTS]) / (traj.steps - 1)
    assert warm <= 10.0
    assert traj.max_penetration <= 2 * CONTACT_SLOP
    assert np.abs(traj.poses[-1, :, :2] - traj.poses[0, :, :2]).max() <= 20 * CONTACT_SLOP
