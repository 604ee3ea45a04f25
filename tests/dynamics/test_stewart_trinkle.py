"""The Stewart–Trinkle LCP and step (notes §2.4.2; errata §2.4; Stewart & Trinkle, IJNME 39,
1996: the point mass on the ground, whose matrix is derived by hand in
tests/lcp/test_lcp_methods.py)."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.detection import ContactSet
from contactmech.dynamics.point_mass import ContactMode
from contactmech.dynamics.stewart_trinkle import (
    StepSettings,
    apply_impulses,
    contact_bias,
    contact_islands,
    contact_rows,
    lcp_matrices,
    step,
)
from contactmech.lcp import solve

# Reference (shared/reference/README.md, "Contact dynamics"): point mass m = 1 on the ground,
# h = 0.01, g = 9.81, mu = 0.5, no restitution, friction directions +x, -x,
# z = (c_n, beta_1, beta_2, lambda).
REF_M = np.array([[1, 0, 0, 0], [0, 1, -1, 1], [0, -1, 1, 1], [0.5, -1, -1, 0]], dtype=float)
REF_Q = np.array([-0.0981, 1, -1, 0])
REF_Z = np.array([0.0981, 0, 0.04905, 0.95095])
H, G, MU = 0.01, 9.81, 0.5


def point_mass_lcp(vx: float) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...]]:
    """The point mass as 2 dof (x, y), normal row (0, 1), tangent row +x."""
    inv_mass = np.ones(2)
    v_star = np.array([vx, 0.0]) + H * np.array([0.0, -G])
    jn, jt = np.array([[0.0, 1.0]]), np.array([[1.0, 0.0]])
    a, q = lcp_matrices(inv_mass, v_star, jn, jt, np.zeros(1), np.array([MU]))
    return a, q, (inv_mass, v_star, jn, jt)


def test_reference_sliding_step_exact() -> None:
    """Sliding at v = (1, 0): the README's M, q and z; v+ = 0.95095 (deceleration mu g)."""
    a, q, (w, vs, jn, jt) = point_mass_lcp(1.0)
    assert a == pytest.approx(REF_M, abs=0) and q == pytest.approx(REF_Q, abs=1e-15)
    result = solve(a, q, method="auto")
    assert result.success
    assert result.z == pytest.approx(REF_Z, abs=1e-12)
    v, impulses = apply_impulses(w, vs, jn, jt, result.z)
    assert v == pytest.approx([0.95095, 0.0], abs=1e-12)
    assert impulses[0] == pytest.approx([0.0981, -0.04905], abs=1e-12)


def test_reference_sticking_step() -> None:
    """At v = (0.01, 0) the step sticks: v+ = 0, net friction impulse -0.01 (beta not unique)."""
    a, q, (w, vs, jn, jt) = point_mass_lcp(0.01)
    result = solve(a, q, method="auto")
    assert result.success
    v, impulses = apply_impulses(w, vs, jn, jt, result.z)
    assert v == pytest.approx([0.0, 0.0], abs=1e-12)
    assert impulses[0] == pytest.approx([0.0981, -0.01], abs=1e-12)


def test_reference_through_the_full_step() -> None:
    """The same case through bodies, detection and planar_jacobian (tangent t = (-1, 0))."""
    ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=MU)
    puck = Body("p", Shape.circle(0.01), 1.0, position=[0, 0.01], velocity=[1, 0], mu=MU)
    r = step(
        [puck], [ground], StepSettings(H, (0.0, -G)), np.array([puck.pose]), np.array([puck.twist])
    )
    # A small disk: the friction impulse mu c_n = 0.04905 also spins it up, to
    # omega = -r mu c_n / I = -9.81 rad/s (I = m r^2 / 2); its contact point still slides
    # (0.95095 - 0.01 * 9.81 > 0), so the centre decelerates exactly like the point mass.
    cn, ft = r.impulses[0]
    assert cn == pytest.approx(0.0981, abs=1e-12)
    assert ft == pytest.approx(0.04905, abs=1e-12)  # along t = (-1, 0), i.e. backwards
    assert r.twists[0, 0] == pytest.approx(0.95095, abs=1e-12)
    assert r.twists[0, 2] == pytest.approx(-9.81, abs=1e-9)
    assert r.twists[0, 1] == pytest.approx(0.0, abs=1e-12)
    assert r.poses[0] == pytest.approx(puck.pose + H * r.twists[0])  # semi-implicit update
    assert r.lcp_failures == 0 and r.modes == (ContactMode.SLIDING,)


def test_contact_rows_are_planar_jacobians_of_both_bodies() -> None:
    """J_n v is the relative normal velocity (a minus b) at the contact point."""
    cs = ContactSet(
        np.array([0]),
        np.array([1]),
        np.array([-1]),
        np.array([[0.0, 1.0]]),
        np.array([[0.0, 1.0]]),
        np.zeros(1),
        np.array([0.5]),
        np.zeros(1),
    )
    poses = np.array([[0.0, 2.0, 0.0], [1.0, 0.0, 0.0]])
    jn, jt = contact_rows(cs, poses, np.array([0, 1]), 6)
    va, vb = np.array([1.0, -1.0, 0.5]), np.array([0.0, 1.0, 2.0])
    point = np.array([0.0, 1.0])
    vel_a = va[:2] + va[2] * np.array([-(point - poses[0, :2])[1], (point - poses[0, :2])[0]])
    vel_b = vb[:2] + vb[2] * np.array([-(point - poses[1, :2])[1], (point - poses[1, :2])[0]])
    rel = vel_a - vel_b
    v = np.concatenate([va, vb])
    assert float(jn[0] @ v) == pytest.approx(rel @ [0.0, 1.0])
    assert float(jt[0] @ v) == pytest.approx(rel @ [-1.0, 0.0])


def test_bias_rules() -> None:
    """Gap phi/h; a penetration gets b = 0 (docs/errata.md §2.4.2: no velocity push out of it; it
    was the Baumgarte -0.2 phi / h = -0.02 before); restitution only at impacts, -e u also
    inside a penetration."""
    h = 0.01
    phi = np.array([0.002, -0.001, 0.0, 0.0, 0.05, -0.001])
    vn = np.array([-1.0, 0.0, -2.0, -0.01, -2.0, -2.0])
    e = np.array([0.0, 0.5, 0.5, 0.5, 0.5, 0.5])
    b = contact_bias(phi, vn, e, h, threshold=0.05)
    assert b == pytest.approx([0.2, 0.0, -1.0, 0.0, 5.0, -1.0])
    # (slow approach 0.01 < threshold: no restitution; far gap 0.05 > u h: not an impact yet)


def test_islands_split_unrelated_bodies() -> None:
    """Bodies touching only the ground are separate islands; touching bodies share one."""
    cs = ContactSet(
        np.array([0, 1, 2, 2]),
        np.array([-1, -1, 1, -1]),
        np.zeros(4, int),
        np.zeros((4, 2)),
        np.tile([0.0, 1.0], (4, 1)),
        np.zeros(4),
        np.ones(4),
        np.zeros(4),
    )
    islands = contact_islands(4, cs)
    members = sorted(sorted(i.bodies.tolist()) for i in islands)
    assert members == [[0], [1, 2]]
    assert sorted(len(i.contacts) for i in islands) == [1, 3]


def test_failed_lcp_is_counted_reported_and_stops_the_island() -> None:
    """A solver failure is never ignored: counted, with a message, and the safe fallback
    (the island's bodies stop: no energy or penetration is added). The failing solver is
    injected as the scene's ``lcp_method`` (a callable ``(M, q) -> LCPResult``)."""
    import types

    from contactmech.dynamics.simulate import Scene, simulate
    from contactmech.lcp import LCPStatus

    def failing(a, q):
        return types.SimpleNamespace(
            success=False,
            status=LCPStatus.RAY_TERMINATION,
            message="no blocking variable",
            iterations=3,
        )

    ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=MU)
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05], velocity=[1, 0])
    free = Body("free", Shape.circle(0.1), 1.0, position=[5, 5])
    traj = simulate(Scene((box, free), (ground,), timestep=H, duration=0.05, lcp_method=failing))
    assert traj.lcp_failures == 5
    assert "ray_termination: no blocking variable" in traj.messages[0]
    assert np.all(traj.twists[1:, 0] == 0.0)  # the contact island is stopped
    assert traj.twists[-1, 1, 1] == pytest.approx(-G * 0.05)  # the free body is unaffected


@pytest.mark.parametrize(
    "method, reason",
    [("lemkee", "must be one of"), ("pgs", "symmetric"), (3, "must be one of")],
)
def test_lcp_method_is_checked_when_the_scene_is_built(method, reason: str) -> None:
    """A misspelt method, or PGS (which needs a symmetric matrix; the
    Stewart-Trinkle matrix is not), is refused by Scene, not at the first contact step."""
    from contactmech.dynamics.simulate import Scene
    from contactmech.errors import InputError

    box = Body("box", Shape.box(0.2, 0.1), 1.0)
    with pytest.raises(InputError, match=f"lcp_method.*{reason}"):
        Scene((box,), lcp_method=method)


def test_scene_holds_its_step_settings() -> None:
    """The scene's keywords fill one StepSettings; its fields read through the scene."""
    from contactmech.dynamics.simulate import Scene
    from contactmech.lcp import LCPMethod

    box = Body("box", Shape.box(0.2, 0.1), 1.0)
    scene = Scene((box,), timestep=0.01, gravity=(0, -1), lcp_method="lemke")
    assert scene.settings == StepSettings(0.01, (0.0, -1.0), lcp_method=LCPMethod.LEMKE)
    assert scene.timestep == 0.01 and scene.gravity == (0.0, -1.0)
    same = Scene((box,), duration=2.0, settings=scene.settings)
    assert same.settings is scene.settings and same.duration == 2.0


def test_warm_start_keeps_the_answer_and_saves_pivots() -> None:
    """Each island's LCP starts from the previous step's basis (keyed by its contacts):
    the trajectory is the cold one (to 1e-12) and the pivots drop."""
    ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=MU)
    bodies = [
        Body(f"b{i}", Shape.box(0.2, 0.2), 1.0, position=[0.0, 0.1 + 0.2 * i]) for i in range(3)
    ] + [Body("slider", Shape.box(0.2, 0.1), 1.0, position=[1.0, 0.05], velocity=[1.0, 0.0])]
    settings = StepSettings(H, (0.0, -G))
    poses = np.array([b.pose for b in bodies])
    twists = np.array([b.twist for b in bodies])
    cold = (poses, twists)
    warm = (poses, twists)
    bases: dict = {}
    pivots = {"cold": 0, "warm": 0}
    for _ in range(20):
        c = step(bodies, [ground], settings, *cold)
        w = step(bodies, [ground], settings, *warm, warm_start=bases)
        bases = dict(w.bases)
        pivots["cold"] += c.lcp_iterations
        pivots["warm"] += w.lcp_iterations
        cold, warm = (c.poses, c.twists), (w.poses, w.twists)
        assert w.poses == pytest.approx(c.poses, abs=1e-12)
        assert w.twists == pytest.approx(c.twists, abs=1e-12)
    assert len(bases) == 2  # the stack and the slider
    assert pivots["warm"] < pivots["cold"] / 2


def test_contact_rows_equal_planar_jacobian_columns() -> None:
    """The vectorised rows are exactly planar_jacobian's columns for both bodies
    (J(p, n, c_a) for body a, J(p, -n, c_b) for body b), on random contacts."""
    from contactmech.contact import planar_jacobian

    rng = np.random.default_rng(7)
    k, n_bodies = 12, 4
    angle = rng.uniform(-np.pi, np.pi, k)
    a = rng.integers(0, n_bodies, k)
    b = np.where(rng.random(k) < 0.5, -1, (a + 1 + rng.integers(0, n_bodies - 1, k)) % n_bodies)
    cs = ContactSet(
        a,
        b,
        np.where(b < 0, 0, -1),
        rng.normal(size=(k, 2)),
        np.column_stack([np.cos(angle), np.sin(angle)]),
        np.zeros(k),
        np.ones(k),
        np.zeros(k),
    )
    poses = rng.normal(size=(n_bodies, 3))
    slots = np.array([2, 0, 3, 1])
    jn, jt = contact_rows(cs, poses, slots, 3 * n_bodies)
    for c in range(k):
        expect_n, expect_t = np.zeros(3 * n_bodies), np.zeros(3 * n_bodies)
        for body, normal in ((a[c], cs.normal[c]), (b[c], -cs.normal[c])):
            if body >= 0:
                j = planar_jacobian(cs.point[c], normal, poses[body, :2])
                expect_n[3 * slots[body] : 3 * slots[body] + 3] = j[:, 0]
                expect_t[3 * slots[body] : 3 * slots[body] + 3] = j[:, 1]
        assert np.array_equal(jn[c], expect_n) and np.array_equal(jt[c], expect_t)
