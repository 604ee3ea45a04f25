"""NSGS for large contact islands (``contactmech.dynamics.nsgs``) and the compiled step's use.

Sources: the per-contact Coulomb law of Acary and Brogliato, *Numerical Methods for
Nonsmooth Dynamical Systems* §13.6 (the cases derived by hand below); the Stewart–Trinkle
LCP of ``stewart_trinkle.lcp_matrices`` (notes §2.4.2 and errata) solved by Lemke's method
(``lcp.solve``) as the reference answer of the same islands; closed forms of a circle on a
floor (``c_n = m (g h - v_n)``, ``f_t = -mu c_n`` when it slides, ``-m v_t`` when it sticks).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics import Body, Scene, Shape, StaticGeometry, simulate
from contactmech.dynamics.delassus import delassus_blocks
from contactmech.dynamics.detection import detect_contacts
from contactmech.dynamics.nsgs import (
    IslandMethod,
    local_coulomb,
    natural_residual,
    solve_nsgs,
    sparse_rows,
    stewart_trinkle_variables,
)
from contactmech.dynamics.simulate_kernels import run_packed
from contactmech.dynamics.stewart_trinkle import contact_bias, contact_rows, lcp_matrices
from contactmech.lcp import solve
from contactmech.lcp.policy import NSGS_MIN_CONTACTS

MU = 0.5
H = 0.001


def test_local_coulomb_cases_by_hand() -> None:
    # unit Delassus block: sticking r = -u0 inside the cone, else the cone's edge
    assert local_coulomb(1.0, 0.0, 1.0, 0.1, 0.3, MU) == (0.0, 0.0)  # separating
    assert local_coulomb(1.0, 0.0, 1.0, -0.2, 0.05, MU) == pytest.approx((0.2, -0.05))
    # sliding right at 1 m/s: f_t = -mu c_n, c_n = -u_n / g_nn
    assert local_coulomb(2.0, 0.0, 4.0, -0.2, 1.0, MU) == pytest.approx((0.1, -0.05))


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.1, 10.0),
    st.floats(-0.9, 0.9),
    st.floats(0.1, 10.0),
    st.floats(-1.0, 1.0),
    st.floats(-1.0, 1.0),
    st.floats(0.0, 2.0),
)
def test_local_coulomb_satisfies_the_contact_law(
    a: float, rho: float, b: float, un: float, ut: float, mu: float
) -> None:
    """Property: with u = u0 + G r, the answer is in the cone, complementary in the normal
    direction, sticks without slip or slides against the slip on the cone's edge."""
    g_nt = rho * math.sqrt(a * b)  # |rho| < 1: G symmetric positive definite
    cn, ft = local_coulomb(a, g_nt, b, un, ut, mu)
    vn = un + a * cn + g_nt * ft
    vt = ut + g_nt * cn + b * ft
    scale = 1e-9 * (1.0 + abs(un) + abs(ut))
    assert cn >= 0.0 and vn >= -scale and abs(cn * vn) <= scale * (1 + cn)
    assert abs(ft) <= mu * cn * (1 + 1e-12) + 1e-15
    if abs(vt) > scale:
        assert ft == pytest.approx(-math.copysign(mu * cn, vt), abs=scale)


def test_sticking_on_the_cone_edge_is_not_lost_to_rounding() -> None:
    """Hypothesis found it: with ``g_nt = mu g_tt`` the sliding impulse leaves no slip and
    the sticking one lies on the cone's edge; rounding put the sticking impulse a hair
    outside the cone and the slip a hair negative, and the frictionless fallback answered
    with ``f_t = 0`` while the contact slid at 1.6 mm/s."""
    a = rho = b = mu = 0.1015625
    un, ut = -0.016022419131981547, -6.01508011318092e-46
    g_nt = rho * math.sqrt(a * b)
    cn, ft = local_coulomb(a, g_nt, b, un, ut, mu)
    assert cn == pytest.approx(-un / (a - mu * g_nt), rel=1e-12)
    assert ft == pytest.approx(-mu * cn, rel=1e-12)
    assert abs(ut + g_nt * cn + b * ft) < 1e-15  # no slip: sticking on the edge


def _island(bodies: tuple[Body, ...], statics: tuple[StaticGeometry, ...]) -> dict:
    """The compiled step's island data of ``bodies`` at rest under gravity (one step)."""
    poses = np.array([b.pose for b in bodies])
    twists = np.array([b.twist for b in bodies])
    cs = detect_contacts(bodies, statics, poses, np.full(len(bodies), 1e-4), 1e-4)
    jac, slot = sparse_rows(cs, poses, np.arange(len(bodies)))
    w = np.array([[1 / b.mass, 1 / b.mass, 1 / b.inertia] for b in bodies])
    vs = twists.copy()
    vs[:, 1] -= 9.81 * H
    jn, jt = contact_rows(cs, poses, np.arange(len(bodies)), 3 * len(bodies))
    bias = contact_bias(cs.phi, jn @ twists.ravel(), cs.restitution, H)
    return dict(jac=jac, slot=slot, w=w, vs=vs, bias=bias, mu=cs.mu, jn=jn, jt=jt)


def _lemke(d: dict) -> np.ndarray:
    a, q = lcp_matrices(d["w"].ravel(), d["vs"].ravel(), d["jn"], d["jt"], d["bias"], d["mu"])
    res = solve(a, q)
    assert res.success
    k = len(d["mu"])
    return np.column_stack([res.z[:k], res.z[k : 3 * k : 2] - res.z[k + 1 : 3 * k : 2]])


def _column(n: int, vx: float = 0.0) -> tuple[tuple[Body, ...], tuple[StaticGeometry, ...]]:
    bodies = tuple(
        Body(f"c{i}", Shape.circle(0.05), 0.1, [0.0, 0.05 + 0.1 * i], velocity=[vx, 0], mu=MU)
        for i in range(n)
    )
    return bodies, (StaticGeometry.halfplane([0, 0], [0, 1], mu=MU),)


@pytest.mark.parametrize("vx", [0.0, 0.001, 1.0])
def test_nsgs_matches_lemke_on_a_column_of_circles(vx: float) -> None:
    """A column of circles (each contact determinate): NSGS and Lemke give the same
    impulses; at rest c_n = m g h times the circles above, sliding f_t = -mu c_n."""
    d = _island(*_column(4, vx))
    res = solve_nsgs(d["jac"], d["slot"], d["w"], d["vs"], d["bias"], d["mu"], tolerance=1e-12)
    assert res.success and res.method is IslandMethod.NSGS
    ref = _lemke(d)
    scale = np.abs(ref).max()
    np.testing.assert_allclose(res.impulses, ref, atol=1e-9 * scale)
    floor = np.argmin(d["slot"][:, 1] >= 0)  # the floor contact (static side)
    assert res.impulses[floor, 0] >= 4 * 0.1 * 9.81 * H * (1 - 1e-9)


def _pocket(seed: int) -> tuple[tuple[Body, ...], tuple[StaticGeometry, ...]]:
    """Two circles on the floor and one in their pocket, with random small velocities."""
    rng = np.random.default_rng(seed)
    r = 0.05
    pos = [[r, r], [3 * r, r], [2 * r, r + math.sqrt(3) * r]]
    bodies = tuple(
        Body(f"c{i}", Shape.circle(r), 0.1, p, velocity=rng.uniform(-0.05, 0.05, 2), mu=MU)
        for i, p in enumerate(pos)
    )
    return bodies, (StaticGeometry.halfplane([0, 0], [0, 1], mu=MU),)


@pytest.mark.parametrize("seed", range(6))
def test_nsgs_answer_solves_the_stewart_trinkle_lcp(seed: int) -> None:
    """The NSGS impulses, written as LCP unknowns, satisfy the same LCP Lemke solves:
    complementarity min(z, Az + q) ~ 0 relative to the scales; both residuals small."""
    d = _island(*_pocket(seed))
    res = solve_nsgs(d["jac"], d["slot"], d["w"], d["vs"], d["bias"], d["mu"], tolerance=1e-10)
    assert res.success, res.message
    a, q = lcp_matrices(d["w"].ravel(), d["vs"].ravel(), d["jn"], d["jt"], d["bias"], d["mu"])
    z = stewart_trinkle_variables(d["jac"], d["slot"], res.impulses, res.twists)
    natural = np.abs(np.minimum(z, a @ z + q)).max()
    assert natural <= 1e-8 * max(1.0, np.abs(q).max())
    # Lemke's answer has the same (tiny) measured residual
    ref = _lemke(d)
    g = np.empty((len(ref), 3))
    delassus_blocks(d["jac"], d["slot"], d["w"], g)
    v = np.empty_like(d["vs"])
    rho = natural_residual(d["jac"], d["slot"], d["w"], d["vs"], d["bias"], d["mu"], ref, g, v)
    assert rho <= 1e-9
    assert np.abs(res.twists - v).max() <= 1e-7 * max(1e-3, np.abs(d["vs"]).max())


def test_iteration_cap_reports_failure() -> None:
    """One sweep cannot settle a cold 3-circle pocket: the result says so (never success)."""
    d = _island(*_pocket(0))
    res = solve_nsgs(
        d["jac"], d["slot"], d["w"], d["vs"], d["bias"], d["mu"], tolerance=1e-12, max_sweeps=1
    )
    assert not res.success and res.residual > res.tolerance and "did not reach" in res.message


def hex_pile(rows: int, per_row: int, r: float = 0.05) -> Scene:
    """Circles hex-packed at rest in a box (as benchmarks/bench_simulate.circle_pile)."""
    width = (2 * per_row + 1) * r
    walls = (
        StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=MU),
        StaticGeometry.halfplane([0.0, 0.0], [1.0, 0.0], mu=MU),
        StaticGeometry.halfplane([width, 0.0], [-1.0, 0.0], mu=MU),
    )
    bodies = tuple(
        Body(
            f"c{row}_{k}",
            Shape.circle(r),
            0.1,
            position=[r * (1 + row % 2) + 2 * r * k, r + math.sqrt(3) * r * row],
            mu=MU,
        )
        for row in range(rows)
        for k in range(per_row)
    )
    return Scene(bodies, walls, timestep=H)


def test_hex_pile_of_50_circles_stays_at_rest() -> None:
    """50 circles hex-packed at rest (one island of ~130 contacts, above the NSGS size):
    NSGS answers every step within the tolerance and no circle moves 1e-6 m in 0.1 s
    (pymunk moves them ~1e-4 m: benchmarks/bench_scale.py)."""
    scene = hex_pile(5, 10)
    traj, _ = run_packed(scene, duration=0.1)
    assert traj.contact_counts.max() >= NSGS_MIN_CONTACTS
    assert set(traj.lcp_methods.tolist()) == {"nsgs"}
    assert traj.lcp_failures == 0 and traj.steps_over_tolerance == 0
    assert np.all(traj.lcp_residuals <= scene.settings.lcp_tolerance)
    moved = np.abs(traj.poses[:, :, :2] - traj.poses[0, :, :2]).max()
    assert moved <= 1e-6
    summary = traj.lcp_summary()
    assert summary["methods"] == {"nsgs": traj.steps}
    assert summary["max_residual"] <= summary["tolerance"]


@pytest.mark.parametrize("seed", [0, 1])
def test_gaps_the_tolerance_leaves_do_not_stall_nsgs(seed: int) -> None:
    """A pile of 100 circles (281 contacts on 300 degrees of freedom) with the gaps and
    overlaps of +-2e-10 m a step certified to 1e-5 leaves (``tol V h``): within the contact
    slop they are touching and NSGS converges in the default sweeps. With each gap closing at
    its own phi / h the sweeps stalled near 5e-5 (measured), and the benchmark's pile of 100
    circles failed after a restart (the next test)."""
    scene = hex_pile(10, 10)
    rng = np.random.default_rng(seed)
    jitter = rng.uniform(-2e-10, 2e-10, (len(scene.bodies), 2))
    bodies = tuple(replace(b, position=b.position + j) for b, j in zip(scene.bodies, jitter))
    d = _island(bodies, scene.static)
    res = solve_nsgs(d["jac"], d["slot"], d["w"], d["vs"], d["bias"], d["mu"], tolerance=1e-5)
    assert res.success, res.message
    a, q = lcp_matrices(d["w"].ravel(), d["vs"].ravel(), d["jn"], d["jt"], d["bias"], d["mu"])
    z = stewart_trinkle_variables(d["jac"], d["slot"], res.impulses, res.twists)
    assert np.abs(np.minimum(z, a @ z + q)).max() <= 1e-5 * np.abs(q).max()


def test_a_restart_from_a_compressed_pile_stays_within_tolerance() -> None:
    """Regression (the benchmark's "pile of 100 circles", which restarts ``simulate`` from
    the last state, so NSGS starts cold): 12 steps, then 30 steps from there. Every step is
    answered by NSGS within the tolerance, no LCP fails (before the contact slop, step 19 of
    the restart missed and the cold Lemke finisher failed after 29,004 pivots)."""
    scene = hex_pile(10, 10)
    first, _ = run_packed(scene, duration=0.012)
    bodies = tuple(
        replace(b, position=p[:2], angle=p[2], velocity=v[:2], angular_velocity=v[2])
        for b, p, v in zip(scene.bodies, first.poses[-1], first.twists[-1])
    )
    traj, _ = run_packed(Scene(bodies, scene.static, timestep=H), duration=0.03)
    assert first.lcp_failures == 0 and traj.lcp_failures == 0
    assert set(traj.lcp_methods.tolist()) == {"nsgs"}
    assert traj.steps_over_tolerance == 0 and traj.success


def test_small_islands_keep_lemke_and_record_residuals() -> None:
    """A stack of 3 circles is below the NSGS size: Lemke answers, residuals at rounding."""
    bodies, statics = _column(3)
    traj, _ = run_packed(Scene(bodies, statics, timestep=H), duration=0.02)
    assert set(traj.lcp_methods.tolist()) == {"lemke"}
    assert traj.lcp_residuals.max() <= 1e-9


def test_the_reference_step_records_the_same_residual_measure() -> None:
    """engine="reference" records per step the natural-map residual and the method, as the
    compiled step does: a box sliding to rest on the floor (Lemke's answers, residuals at
    rounding), trivial where it is airborne (no impulse) and the same methods per step."""
    box = Body("b", Shape.box(0.2, 0.1), 1.0, [0.0, 0.06], velocity=[0.5, 0.0], mu=MU)
    scene = Scene((box,), (StaticGeometry.halfplane([0, 0], [0, 1], mu=MU),), timestep=0.01)
    ref = simulate(scene, duration=0.15, engine="reference")
    fast = simulate(scene, duration=0.15, engine="compiled")
    assert ref.lcp_residuals.shape == (ref.steps,) and ref.lcp_residuals.max() <= 1e-12
    assert ref.lcp_methods.tolist() == fast.lcp_methods.tolist()
    assert ref.lcp_methods[0] == "trivial" and ref.lcp_methods[-1] == "lemke"
    np.testing.assert_allclose(ref.lcp_residuals, fast.lcp_residuals, atol=1e-12)
    assert ref.lcp_summary()["max_residual"] <= ref.lcp_tolerance


def test_a_missed_tolerance_is_finished_by_lemke() -> None:
    """One sweep cannot settle a cold pile of 50 circles: the dense table (Lemke) finishes
    the island, the step is certified and says which method answered."""
    scene = hex_pile(5, 10)
    tight = Scene(scene.bodies, scene.static, timestep=H, lcp_max_iterations=1)
    traj, _ = run_packed(tight, duration=0.003)
    assert traj.lcp_methods[0] == "lemke"
    assert traj.success and traj.steps_over_tolerance == 0


def test_a_missed_tolerance_without_finisher_is_a_failure(monkeypatch) -> None:
    """Without the dense finisher (as for islands beyond ``DENSE_MAX_CONTACTS``), a step NSGS
    could not bring to the tolerance is a failure: counted, named, never success."""
    import contactmech.dynamics.simulate_kernels as cs

    monkeypatch.setattr(cs, "DENSE_MAX_CONTACTS", 0)
    scene = hex_pile(5, 10)
    tight = Scene(scene.bodies, scene.static, timestep=H, lcp_max_iterations=1)
    traj, _ = run_packed(tight, duration=0.003)
    assert traj.lcp_methods[0] == "nsgs" and traj.lcp_residuals[0] > traj.lcp_tolerance
    assert not traj.success and traj.lcp_failures >= 1 and traj.steps_over_tolerance >= 1
    assert "NSGS" in traj.failure_messages[0] and "missed the tolerance" in traj.message
