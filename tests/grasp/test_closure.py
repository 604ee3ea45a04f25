"""Form closure and force closure (notes §2.2.2-2.2.3 with errata §2.2), reference cases.

Every case names its source; closed-form thresholds are derived in the docstrings.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import (
    DEFAULT_TOLERANCES,
    ClosureStatus,
    Contact,
    Grasp,
    InputError,
    PlanarFinger,
    Tolerances,
    force_closure,
    form_closure,
    hand_jacobian,
)
from contactmech.friction import contact_cone_generators
from contactmech.grasp._programs import max_min_weight
from contactmech.grasp.matrix import grasp_matrix, normal_grasp_matrix

# ----------------------------------------------------------------------------- builders


def pinch(mu: float = 0.5, model: str = "hard") -> Grasp:
    return Grasp(
        [
            Contact([-1, 0], [1, 0], mu=mu, model=model),
            Contact([1, 0], [-1, 0], mu=mu, model=model),
        ],
        name="pinch",
    )


def disk(angles, mu, model="hard") -> Grasp:
    """Unit disk, contacts at the given polar angles, normals through the centre."""
    return Grasp(
        [
            Contact([np.cos(a), np.sin(a)], [-np.cos(a), -np.sin(a)], mu=mu, model=model)
            for a in angles
        ]
    )


def sphere_points(points, mu, model="hard", torsion=0.05) -> Grasp:
    """Contacts at ``points`` with normals through the origin; ``torsion`` for soft ones."""
    torsion = torsion if model in ("soft", "soft_elliptic") else 0.0
    return Grasp(
        [Contact(p, -np.asarray(p, float), mu=mu, model=model, torsion=torsion) for p in points]
    )


def modern_robotics_12_7() -> Grasp:
    """Lynch & Park, Modern Robotics, Example 12.7: normal wrench columns (m_z, f_x, f_y)
    (0, -1, 0), (0, 0, -1), (-1, 1, 0), (2, 0, 1) -> contacts reproducing them."""
    return Grasp(
        [
            Contact([2, 0], [-1, 0], model="frictionless"),
            Contact([0, 1], [0, -1], model="frictionless"),
            Contact([0, 1], [1, 0], model="frictionless"),
            Contact([2, 0], [0, 1], model="frictionless"),
        ]
    )


def soft_sphere_chord(
    tan_gamma: float, mu: float, edges: int, tangent_edges: int | None = None, torsion: float = 0.05
) -> Grasp:
    """Two soft fingers on the unit sphere at (+-cos g, sin g, 0): the chord (along x) makes
    the angle g with both normals. Each contact's first tangent is rotated so that the
    chord's tangential direction lies midway between pyramid edges 0 and 1 (angle
    pi / tangent_edges from t1)."""
    g = np.arctan(tan_gamma)
    n_t = tangent_edges or edges
    contacts = []
    for sign in (1.0, -1.0):
        p = np.array([sign * np.cos(g), np.sin(g), 0.0])
        n = -p
        u = np.array([-sign, 0.0, 0.0])  # towards the other contact
        ut = u - (u @ n) * n
        ut /= np.linalg.norm(ut)
        a = np.pi / n_t
        t1 = np.cos(a) * ut - np.sin(a) * np.cross(n, ut)
        contacts.append(Contact(p, n, mu=mu, model="soft", torsion=torsion, tangent=t1))
    return Grasp(contacts, friction_edges=edges)


# ----------------------------------------------------------------------------- form closure


def test_modern_robotics_example_12_7_is_form_closure():
    """Modern Robotics Ex. 12.7: rank 3, F k = 0 with k = (2, 1, 2, 1) > 0: form closure.
    LP1 optimum: the null space is spanned by k, sum f <= 4 -> f = 2k/3, d* = 2/3."""
    r = form_closure(modern_robotics_12_7())
    assert r.closed and r.status is ClosureStatus.CLOSED
    assert r.rank == 3 and r.required_rank == 3
    assert r.method == "lp"
    assert r.d_star == pytest.approx(2.0 / 3.0, abs=1e-9)
    np.testing.assert_allclose(r.forces, np.array([2, 1, 2, 1]) * 2 / 3, atol=1e-8)
    assert r.residual < 1e-9


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_three_planar_frictionless_contacts_never_form_close(seed):
    """Minimum number of frictionless contacts for planar first-order form closure is 4
    (Somov 1897, quoted in notes §2.2.2): G_n is 3 x 3, so a positive null vector would
    need rank < 3."""
    rng = np.random.default_rng(seed)
    contacts = [
        Contact(rng.normal(size=2), rng.normal(size=2), model="frictionless") for _ in range(3)
    ]
    r = form_closure(Grasp(contacts))
    assert not r.closed
    assert r.status in (ClosureStatus.RANK_DEFICIENT, ClosureStatus.NO_INTERNAL_FORCE)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_six_spatial_frictionless_contacts_never_form_close(seed):
    """Minimum number in 3-D is 7 (Somov 1897, quoted in notes §2.2.2)."""
    rng = np.random.default_rng(seed)
    contacts = [
        Contact(rng.normal(size=3), rng.normal(size=3), model="frictionless") for _ in range(6)
    ]
    assert not form_closure(Grasp(contacts)).closed


@pytest.mark.parametrize("n", [3, 4, 5, 8])
def test_no_number_of_frictionless_contacts_form_closes_a_disk(n):
    """Normals through the centre cannot resist a torque about it: rank(G_n) = 2 (every
    normal wrench has zero moment about the centre; notes §2.2.2, rank test).
    LP1 alone would say yes (the normals balance), so the rank test must decide."""
    g = disk(2 * np.pi * np.arange(n) / n + 0.1, mu=0.0, model="frictionless")
    r = form_closure(g)
    assert not r.closed
    assert r.status is ClosureStatus.RANK_DEFICIENT and r.method == "rank"
    assert r.rank == 2 and r.d_star == 0.0
    Gn = normal_grasp_matrix(g)
    assert max_min_weight(Gn, float(n)).d > 0.1  # the LP alone is fooled


@pytest.mark.parametrize("n", [6, 7, 12])
def test_no_number_of_frictionless_contacts_form_closes_a_sphere(n):
    """Normals through the centre have no moment about it: rank(G_n) = 3 on a sphere (the
    disk's argument in 3-D; notes §2.2.2, rank test)."""
    rng = np.random.default_rng(n)
    pts = rng.normal(size=(n, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    g = sphere_points(pts, 0.0, model="frictionless")
    r = form_closure(g)
    assert not r.closed and r.rank == 3 and r.status is ClosureStatus.RANK_DEFICIENT


def cube_seven() -> Grasp:
    """Seven frictionless contacts on the cube [-1, 1]^3 (the shipped example)."""
    data = [
        ([0.5, -1.0, -0.5], [0, 1, 0]),
        ([-0.7, -1.0, 0.2], [0, 1, 0]),
        ([-0.8, -0.3, -1.0], [0, 0, 1]),
        ([-1.0, -0.3, -0.8], [1, 0, 0]),
        ([0.3, 0.5, 1.0], [0, 0, -1]),
        ([0.4, 1.0, 0.4], [0, -1, 0]),
        ([1.0, 0.5, 0.4], [-1, 0, 0]),
    ]
    return Grasp([Contact(p, n, model="frictionless") for p, n in data])


def test_seven_contact_cube_is_form_closure():
    """G_n is 6 x 7 with rank 6; its null vector, checked here by hand, is strictly positive."""
    g = cube_seven()
    Gn = normal_grasp_matrix(g)
    assert np.linalg.matrix_rank(Gn) == 6
    _, _, vt = np.linalg.svd(Gn)
    k = vt[-1] * np.sign(vt[-1][0])
    assert np.all(k > 0.05)
    r = form_closure(g)
    assert r.closed and r.rank == 6 and r.required_rank == 6
    # LP1 with the 1-D null space: f = 7 k / sum(k), d* = min f
    assert r.d_star == pytest.approx(7 * k.min() / k.sum(), rel=1e-7)
    # dropping any contact leaves six: never form closure
    for i in range(7):
        assert not form_closure(g.with_contacts(g.contacts[:i] + g.contacts[i + 1 :])).closed


def square(points_normals) -> Grasp:
    return Grasp([Contact(p, n, model="frictionless") for p, n in points_normals])


def test_square_pinwheel_is_form_closure_and_parallel_offsets_are_not():
    """Square [-1, 1]^2, one contact per side offset by 0.5 (Prattichizzo & Trinkle Fig.
    28.9-style pinwheel): torques (0.5, 0.5, -0.5, -0.5) balance with f = (1, 1, 1, 1):
    d* = 1. Offsetting opposite sides the same way gives rank(G_n) = 2."""
    pinwheel = square(
        [([1, 0.5], [-1, 0]), ([-1, -0.5], [1, 0]), ([-0.5, -1], [0, 1]), ([0.5, 1], [0, -1])]
    )
    r = form_closure(pinwheel)
    assert r.closed and r.d_star == pytest.approx(1.0, abs=1e-9) and r.rank == 3
    mirror = square(
        [([1, -0.5], [-1, 0]), ([-1, 0.5], [1, 0]), ([0.5, -1], [0, 1]), ([-0.5, 1], [0, -1])]
    )
    assert form_closure(mirror).closed
    parallel = square(
        [([1, 0.5], [-1, 0]), ([-1, 0.5], [1, 0]), ([0.5, -1], [0, 1]), ([0.5, 1], [0, -1])]
    )
    r = form_closure(parallel)
    assert not r.closed and r.rank == 2 and r.status is ClosureStatus.RANK_DEFICIENT


def test_form_closure_rank_test_is_rank_three_not_four():
    """Errata §2.2: the rank test is rank(G_n) = 3 (planar) / 6 (spatial); 4/7 are contact
    counts. A 5-contact planar form closure has rank 3 and must pass."""
    five = square(
        [
            ([1, 0.5], [-1, 0]),
            ([-1, -0.5], [1, 0]),
            ([-0.5, -1], [0, 1]),
            ([0.5, 1], [0, -1]),
            ([1, -0.2], [-1, 0]),
        ]
    )
    r = form_closure(five)
    assert r.closed and r.rank == 3 and r.required_rank == 3


def test_form_closure_with_rank_three_but_no_positive_null_vector():
    """Four frictionless contacts on three sides of a square: rank 3 but LP1 gives d* = 0
    (nothing pushes in +x... the left side is empty)."""
    g = square(
        [([1, 0.5], [-1, 0]), ([-0.5, -1], [0, 1]), ([0.5, 1], [0, -1]), ([1, -0.5], [-1, 0])]
    )
    r = form_closure(g)
    assert not r.closed and r.rank == 3
    assert r.status is ClosureStatus.NO_INTERNAL_FORCE and r.method == "lp"
    assert r.d_star == pytest.approx(0.0, abs=1e-9)


# ----------------------------------------------------------------------------- force closure


def test_pinch_force_closure_value():
    """tests/data/grasps/pinch.yaml (notes Fig. 2.12): pinch, mu = 0.5: d* = 0.5. Derivation: the
    only internal force is the squeeze f_n = 1 per contact (sum <= 2); its generator weights are 1/2
    each."""
    r = force_closure(pinch(0.5))
    assert r.closed and r.status is ClosureStatus.CLOSED
    assert r.d_star == pytest.approx(0.5, abs=1e-9)
    assert (r.rank, r.required_rank, r.method) == (3, 3, "lp")
    assert r.tolerance == DEFAULT_TOLERANCES.closure and r.rank_tolerance == DEFAULT_TOLERANCES.rank
    assert "LP2" in r.message
    np.testing.assert_allclose(r.forces, [1, 0, 1, 0], atol=1e-8)
    e = force_closure(pinch(0.5), exact=True)
    assert e.closed and e.method == "socp" and e.tolerance == DEFAULT_TOLERANCES.conic
    # exact d*: largest d with mu (f_n - d) >= |f_t| at f_n = 1, f_t = 0 -> 1
    assert e.d_star == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("exact", [False, True])
def test_frictionless_pinch_written_as_hard_mu_zero_is_not_closed(exact):
    r = force_closure(pinch(0.0), exact=exact)
    assert not r.closed and r.status is ClosureStatus.RANK_DEFICIENT and r.rank == 1


def test_single_contact_is_never_force_closure():
    r = force_closure(Grasp([Contact([0, 0], [1, 0], mu=2.0)]))
    assert not r.closed and r.rank == 2 and r.d_star == 0.0 and r.method == "rank"


@pytest.mark.parametrize("mu", [0.1, 1.0, 10.0])
@pytest.mark.parametrize("exact", [False, True])
def test_antipodal_hard_fingers_on_a_sphere_rank_five(mu, exact):
    """Errata §2.2: two hard fingers at antipodal points of a sphere:
    rank(G) = 5 (spin about the chord is free) -> not force closure for any mu, although
    the LP alone finds a strictly positive internal force."""
    g = sphere_points([[-1, 0, 0], [1, 0, 0]], mu)
    r = force_closure(g, exact=exact)
    assert not r.closed
    assert r.rank == 5 and r.required_rank == 6
    assert r.status is ClosureStatus.RANK_DEFICIENT and r.d_star == 0.0
    W = np.hstack([c.jacobian() @ contact_cone_generators(c) for c in g.contacts])
    assert max_min_weight(W, 2.0).d > 0.05


@pytest.mark.parametrize("exact", [False, True])
def test_antipodal_soft_fingers_on_a_sphere_are_force_closure(exact):
    """With soft fingers the spin about the chord is resisted (notes §2.2.3: two soft fingers
    suffice in 3-D): rank 6, closed."""
    g = sphere_points([[-1, 0, 0], [1, 0, 0]], 0.5, model="soft")
    r = force_closure(g, exact=exact)
    assert r.closed and r.rank == 6


@pytest.mark.parametrize("gamma_deg", [10.0, 15.0, 30.0, 50.0])
def test_disk_two_contacts_threshold_is_tan_gamma(gamma_deg):
    """Unit disk, contacts at 0 and 180 - 2 gamma degrees: the chord makes the angle gamma
    with both normals, force closure iff mu > tan(gamma) (Nguyen 1988; notes §2.2.4).

    The only internal force is along the chord: f_n = 1, f_t = tan(gamma) at both contacts
    (sum f_n <= 2). LP2 weights of the generators (1, +-mu): (1 +- tan(g)/mu) / 2, so
    d* = (1 - tan(g)/mu) / 2; exact SOCP: mu (f_n - d) >= f_t -> d* = 1 - tan(g)/mu.
    """
    g = np.radians(gamma_deg)
    t = np.tan(g)
    angles = [0.0, np.pi - 2 * g]
    above, below = t + 1e-3, t - 1e-3
    r = force_closure(disk(angles, above))
    assert r.closed
    assert r.d_star == pytest.approx((1 - t / above) / 2, abs=1e-9)
    assert 1e-4 < r.d_star < 1e-2
    e = force_closure(disk(angles, above), exact=True)
    assert e.closed and e.d_star == pytest.approx(1 - t / above, abs=1e-7)
    for exact in (False, True):
        r = force_closure(disk(angles, below), exact=exact)
        assert not r.closed and r.status is ClosureStatus.NO_INTERNAL_FORCE
        assert r.rank == 3 and r.d_star < 1e-7


@pytest.mark.parametrize("exact", [False, True])
def test_disk_three_contacts_threshold_cot_psi(exact):
    """Unit disk, contacts A at 0 and B, C at +-psi (psi = 60 deg, all on the right half).

    Derivation: n_i = -(cos th, sin th), t_i = (sin th, -cos th); the torque of contact i is
    -f_t,i, so sum f_t = 0. The problem is symmetric under y -> -y, and the set of internal
    forces strictly inside the cones is convex, so a symmetric one exists if any does:
    f_t,A = 0, f_n,B = f_n,C = f, f_t,B = -f_t,C = s. x-balance: -f_A - 2 f cos psi +
    2 s sin psi = 0, so s / f = (f_A / f + 2 cos psi) / (2 sin psi) > cot psi, and s / f ->
    cot psi as f_A -> 0. Force closure iff mu > cot psi = 1 / sqrt(3).
    """
    psi = np.pi / 3
    thr = 1 / np.tan(psi)
    angles = [0.0, psi, -psi]
    r = force_closure(disk(angles, thr + 1e-3), exact=exact)
    assert r.closed and 1e-5 < r.d_star < 1e-2
    r = force_closure(disk(angles, thr - 1e-3), exact=exact)
    assert not r.closed and r.d_star < 1e-7


def test_disk_three_equidistant_contacts_beat_every_pair():
    """Contacts at 0, +-120 deg: the normals balance, so any mu > 0 gives force closure,
    while each pair alone needs mu > tan 30 deg (chord angle (180 - 120) / 2)."""
    angles = [0.0, 2 * np.pi / 3, -2 * np.pi / 3]
    r = force_closure(disk(angles, 1e-3))
    assert r.closed and r.d_star == pytest.approx(0.5, abs=1e-9)
    assert not force_closure(disk(angles[:2], 0.57)).closed
    assert force_closure(disk(angles[:2], 0.58)).closed
    assert not force_closure(disk(angles, 0.0)).closed  # mu = 0: rank 2


@pytest.mark.parametrize("exact", [False, True])
def test_square_three_contacts_threshold_half_offset(exact):
    """Square [-1, 1]^2: A = (-1, 0) n = (1, 0); B = (b, -1) n = (0, 1); C = (1, c)
    n = (-1, 0), with b = 0.5, c = 0.6.

    Derivation: write the friction at A and C as downward forces u, w, the tangential force
    of B as -h along x, F_C = 1. Balance: F_A = 1 + h, f_B = u + w, torque
    c + b f_B + u - w - h = 0, so w = (f_B (1 + b) + c - h) / 2 with |h| <= mu f_B. Then
    w <= mu needs c + f_B (1 + b - mu) <= 2 mu: for mu < 1 + b force closure needs
    mu > c / 2, and any mu > c / 2 works with f_B -> 0 (u -> -c/2, |u| < mu F_A).
    Threshold c / 2 = 0.3.
    """

    def grasp(mu):
        return Grasp(
            [
                Contact([-1, 0], [1, 0], mu=mu),
                Contact([0.5, -1], [0, 1], mu=mu),
                Contact([1, 0.6], [-1, 0], mu=mu),
            ]
        )

    r = force_closure(grasp(0.301), exact=exact)
    assert r.closed and 1e-5 < r.d_star < 1e-2
    r = force_closure(grasp(0.299), exact=exact)
    assert not r.closed and r.d_star < 1e-7


@pytest.mark.parametrize("edges", [4, 6, 8])
def test_exact_test_between_inscribed_pyramid_and_circular_cone(edges):
    """Two soft fingers on a sphere, chord at angle gamma with the normals, each pyramid
    oriented so that the chord's tangential direction is midway between two edges.

    Internal forces: the squeeze along the chord plus a family (f_z, tau) that only adds
    tangential force orthogonal to the chord's direction and torsion; both cones are
    symmetric under (f_z, tau) -> (-f_z, -tau), so the squeeze alone decides. Exact
    threshold tan(gamma) < mu; the inscribed pyramid reaches mu cos(pi / n_g) in that
    direction, so the LP threshold is tan(gamma) < mu cos(pi / n_g).
    """
    mu = 0.5
    lp_thr = mu * np.cos(np.pi / edges)
    cases = [
        (lp_thr - 1e-3, True, True),
        (lp_thr + 1e-3, False, True),
        (mu - 1e-3, False, True),
        (mu + 1e-3, False, False),
    ]
    for tan_gamma, lp_closed, exact_closed in cases:
        g = soft_sphere_chord(tan_gamma, mu, edges)
        lp = force_closure(g)
        ex = force_closure(g, exact=True)
        assert lp.rank == 6 and ex.rank == 6
        assert lp.closed is lp_closed, tan_gamma
        assert ex.closed is exact_closed, tan_gamma
        assert lp.method == "lp" and ex.method == "socp"
        if exact_closed:
            assert ex.status is ClosureStatus.CLOSED and ex.d_star > 1e-4
        else:
            assert ex.status is ClosureStatus.NO_INTERNAL_FORCE


def test_edges_parameter_overrides_the_grasp_resolution():
    """Pyramids oriented for 8 edges (chord at pi/8 from t1). With edges=16 the chord lies
    on edge 1 (angle 2 pi / 16), so the LP threshold becomes mu itself."""
    mu = 0.5
    g = soft_sphere_chord(mu * np.cos(np.pi / 8) + 1e-3, mu, edges=8)
    assert not force_closure(g).closed
    assert not force_closure(g, edges=8).closed
    assert force_closure(g, edges=16).closed
    g16 = soft_sphere_chord(mu * np.cos(np.pi / 8) + 1e-3, mu, edges=16, tangent_edges=8)
    assert force_closure(g16).closed  # friction_edges of the grasp is the default
    # in the plane the two-edge cones are exact: edges change nothing
    assert force_closure(pinch(), edges=3).d_star == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize("edges", [2, 0, -1, 2.5, True])
def test_bad_edges_raise(edges):
    with pytest.raises(InputError) as info:
        force_closure(soft_sphere_chord(0.1, 0.5, 8), edges=edges)
    assert info.value.field == "edges"


def test_results_are_frozen_dataclasses():
    r = force_closure(pinch())
    with pytest.raises(AttributeError):
        r.closed = False  # type: ignore[misc]


def test_custom_tolerance_is_used_and_reported():
    """The disk at mu = tan(15 deg) + 1e-3 has d* ~ 1.9e-3: a 1e-2 threshold (the errata's
    warning) misclassifies it, and the result says which tolerance decided."""
    g = disk([0.0, np.pi - 2 * np.radians(15)], np.tan(np.radians(15)) + 1e-3)
    r = force_closure(g, tolerances=Tolerances(closure=1e-2))
    assert not r.closed and r.tolerance == 1e-2
    assert r.d_star == pytest.approx(force_closure(g).d_star)


def test_frictionless_cube_exact_and_lp_agree_with_form_closure():
    g = cube_seven()
    lp, ex, fo = force_closure(g), force_closure(g, exact=True), form_closure(g)
    assert lp.closed and ex.closed and fo.closed
    assert lp.d_star == pytest.approx(fo.d_star, abs=1e-9)
    assert ex.d_star == pytest.approx(fo.d_star, abs=1e-6)


def test_spatial_tripod_threshold():
    """Three hard fingers 120 deg apart on the equator of a sphere: the normals balance
    (f_n = 1 each) and friction resists every moment: closed for small mu (rank 6)."""
    pts = [[np.cos(a), np.sin(a), 0.0] for a in (0, 2 * np.pi / 3, 4 * np.pi / 3)]
    for exact in (False, True):
        r = force_closure(sphere_points(pts, 0.05), exact=exact)
        assert r.closed and r.rank == 6
    assert not force_closure(sphere_points(pts, 0.0)).closed


# ----------------------------------------------------------------------------- LP3


def test_lp3_controllable_two_link_fingers_is_force_closure():
    """Pinch held by two two-link fingers (bases (-2, -1) and (2, -1)): the squeeze needs
    joint torques, so N(G) and N(J_f^T) meet only at 0: LP3 d* = 0 -> closed."""
    f1 = PlanarFinger([1.0, 1.0], base=[-2.0, -1.0])
    f2 = PlanarFinger([1.0, 1.0], base=[2.0, -1.0])
    t1, t2 = [np.pi / 2, -np.pi / 2], [np.pi / 2, np.pi / 2]
    np.testing.assert_allclose(f1.tip(t1), [-1, 0], atol=1e-12)
    np.testing.assert_allclose(f2.tip(t2), [1, 0], atol=1e-12)
    r = force_closure(pinch(), finger_jacobians=[f1.torque_map(t1), f2.torque_map(t2)])
    assert r.closed and r.status is ClosureStatus.CLOSED
    assert r.lp3_d_star == pytest.approx(0.0, abs=1e-9)
    assert r.d_star == pytest.approx(0.5, abs=1e-9)
    assert "LP3" in r.message
    # the whole-hand form (n_joints, N d) gives the same verdict
    hand = hand_jacobian([f1, f2], [t1, t2]).T
    r2 = force_closure(pinch(), finger_jacobians=hand)
    assert r2.closed and r2.lp3_d_star == pytest.approx(0.0, abs=1e-9)


def test_lp3_structural_internal_force():
    """Single-joint fingers whose joint axes (-2, 0) and (2, 0) lie on the line between the
    contacts: the squeeze along that line needs no joint torque (tau = l (-s, c) . f = 0
    for f along x at theta = 0, pi), a structural internal force: not closed."""
    f1 = PlanarFinger([1.0], base=[-2.0, 0.0])
    f2 = PlanarFinger([1.0], base=[2.0, 0.0])
    J = [f1.torque_map([0.0]), f2.torque_map([np.pi])]
    r = force_closure(pinch(), finger_jacobians=J)
    assert not r.closed
    assert r.status is ClosureStatus.STRUCTURAL_FORCE and r.method == "lp3"
    assert r.lp3_d_star == pytest.approx(1.0, abs=1e-8)  # f_n = 1 each (sum <= 2)
    assert r.d_star == pytest.approx(0.5, abs=1e-9)  # LP2 still reported
    # the same fingers turned so the links are vertical: the squeeze loads the joints
    g1 = PlanarFinger([1.0], base=[-1.0, -1.0])
    g2 = PlanarFinger([1.0], base=[1.0, -1.0])
    r = force_closure(
        pinch(), finger_jacobians=[g1.torque_map([np.pi / 2]), g2.torque_map([np.pi / 2])]
    )
    assert r.closed and r.lp3_d_star == pytest.approx(0.0, abs=1e-9)


def test_lp3_spatial_soft_fingers():
    """Antipodal soft fingers on a sphere (closed). Finger Jacobians (n_i, 3) act on the
    world force at the contact: with J_f = I the squeeze loads the joints (LP3 d* = 0);
    if the joints only feel y and z forces the squeeze along x is structural (d* = 1).
    (n_i, 6) Jacobians act on force and moment: only the moment rows -> structural too."""
    g = sphere_points([[-1, 0, 0], [1, 0, 0]], 0.5, model="soft")
    r = force_closure(g, finger_jacobians=[np.eye(3), np.eye(3)])
    assert r.closed and r.lp3_d_star == pytest.approx(0.0, abs=1e-9)
    yz = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    r = force_closure(g, finger_jacobians=[yz, yz])
    assert not r.closed and r.status is ClosureStatus.STRUCTURAL_FORCE
    assert r.lp3_d_star == pytest.approx(1.0, abs=1e-8)
    assert force_closure(g, finger_jacobians=[np.eye(6), np.eye(6)]).closed
    moment_only = np.hstack([np.zeros((3, 3)), np.eye(3)])
    r = force_closure(g, finger_jacobians=[moment_only, moment_only])
    assert r.status is ClosureStatus.STRUCTURAL_FORCE


def test_lp3_is_skipped_when_lp2_says_no():
    r = force_closure(pinch(0.0), finger_jacobians=[np.ones((1, 2)), np.ones((1, 2))])
    assert not r.closed and r.status is ClosureStatus.RANK_DEFICIENT and r.lp3_d_star is None


@pytest.mark.parametrize(
    "jac",
    [
        [np.ones((2, 2))],  # one matrix for two contacts
        [np.ones((2, 3)), np.ones((2, 2))],  # wrong column count
        [np.full((2, 2), np.nan), np.ones((2, 2))],
    ],
)
def test_lp3_bad_finger_jacobians(jac):
    with pytest.raises(InputError) as info:
        force_closure(pinch(), finger_jacobians=jac)
    assert info.value.field.startswith("finger_jacobians")


def test_grasp_matrix_of_the_pinch_is_consistent_with_the_lp():
    """Sanity: the LP's forces are an internal force, G f = 0."""
    g = pinch(0.3)
    r = force_closure(g)
    np.testing.assert_allclose(grasp_matrix(g) @ r.forces, 0.0, atol=1e-9)


# ----------------------------------------------------------------------------- known bugs

PINWHEEL = [([1, 0.5], [-1, 0]), ([-1, -0.5], [1, 0]), ([-0.5, -1], [0, 1]), ([0.5, 1], [0, -1])]


def test_exact_test_with_tiny_mu_agrees_with_mu_zero():
    """The square pinwheel is form closure, so hard contacts with any mu >= 0 are force
    closure; the exact d* is 1 (f_n = 1, f_t = 0 at every contact) for mu = 0 and 1e-6,
    and must stay 1 for mu = 1e-20 (SOLVER_FAILED now)."""
    for mu in (0.0, 1e-6):
        g = Grasp([Contact(p, n, mu=mu) for p, n in PINWHEEL])
        assert force_closure(g, exact=True).d_star == pytest.approx(1.0, abs=1e-6)
    g = Grasp([Contact(p, n, mu=1e-20) for p, n in PINWHEEL])
    assert force_closure(g).closed  # the LP is fine
    r = force_closure(g, exact=True)
    assert r.status is ClosureStatus.CLOSED, r.message
    assert r.d_star == pytest.approx(1.0, abs=1e-6)


def test_exact_test_with_tiny_torsion():
    """Antipodal soft fingers on a unit sphere, torsion 1e-8 (above Tolerances.friction
    relative to the size): rank 6, the LP says closed, and the exact test closes with d* = 1
    (the squeeze f_n = 1, f_t = 0, tau = 0 leaves the whole normal force as margin). Torsion
    1e-12 is below the threshold and counts as none: rank 5, not closed."""
    tiny = sphere_points([[-1, 0, 0], [1, 0, 0]], 0.5, model="soft", torsion=1e-12)
    assert force_closure(tiny).status is ClosureStatus.RANK_DEFICIENT
    assert force_closure(tiny, exact=True).rank == 5
    g = sphere_points([[-1, 0, 0], [1, 0, 0]], 0.5, model="soft", torsion=1e-8)
    assert force_closure(g).closed
    r = force_closure(g, exact=True)
    assert r.status is ClosureStatus.CLOSED, r.message
    assert r.d_star == pytest.approx(1.0, abs=1e-6)


def test_lp_with_huge_mu():
    """Pinwheel with mu = 1e9: still force closure with d* = 0.5 (squeeze f_n = 1 split
    evenly between the two generators); now SOLVER_FAILED because |W p| ~ 1e-7 on
    generators of size 1e9 fails the absolute 1e-8 re-check."""
    g = Grasp([Contact(p, n, mu=1e9) for p, n in PINWHEEL])
    r = force_closure(g)
    assert r.status is ClosureStatus.CLOSED, r.message
    assert r.d_star == pytest.approx(0.5, abs=1e-6)


@pytest.mark.parametrize("scale", [1e-9, 1e9])
def test_soft_fingers_rank_test_is_scale_free(scale):
    """Antipodal soft fingers on a sphere of radius s with torsion 0.05 s (torsion is a
    length): closed for s = 1 and must stay closed for every s. After dividing the torque
    rows by L = s, the torsion column (0, n) becomes (0, n / s) while every other column
    is O(1), so rank(G) drops to 5 at s = 1e-9 and 1e9 (relative rank tolerance 1e-9)."""
    g = sphere_points([[-scale, 0, 0], [scale, 0, 0]], 0.5, model="soft", torsion=0.05 * scale)
    r = force_closure(g)
    assert r.rank == 6 and r.closed


@pytest.mark.parametrize("model", ["soft", "soft_elliptic"])
def test_exact_test_with_one_negligible_torsion_among_soft_fingers(model):
    """Antipodal soft fingers on the unit sphere plus a third soft finger whose torsion
    (1e-13) counts as none: its cone is then the hard cone, so the exact d* equals that of
    the same grasp with a hard third finger. The conic program used to leave that contact's
    normal force without its margin (d* = 1.5, SOLVER_FAILED by the re-check)."""

    def grasp(third: Contact) -> Grasp:
        return Grasp(
            [
                Contact([-1, 0, 0], [1, 0, 0], mu=0.5, model="soft", torsion=0.05),
                Contact([1, 0, 0], [-1, 0, 0], mu=0.5, model="soft", torsion=0.05),
                third,
            ]
        )

    hard = force_closure(grasp(Contact([0, 1, 0], [0, -1, 0.3], mu=0.5)), exact=True)
    soft = force_closure(
        grasp(Contact([0, 1, 0], [0, -1, 0.3], mu=0.5, model=model, torsion=1e-13)), exact=True
    )
    assert hard.status is ClosureStatus.CLOSED
    assert soft.status is ClosureStatus.CLOSED, soft.message
    assert soft.d_star == pytest.approx(hard.d_star, abs=1e-6)
