"""Invariants of grasp analysis (notes §2.2), property-based with hypothesis.

* rigid motion of the whole grasp (points, normals, centre, spatial tangents) changes nothing;
* reordering the contacts changes nothing;
* force closure is monotone in mu (polyhedral and exact);
* form closure implies force closure with hard contacts of any mu at the same points;
* scaling every length (points, centre, torsion) changes no verdict and no d*;
* planar two hard fingers with mu > 0: antipodal iff force closure (Nguyen 1988).
"""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import Contact, Grasp, force_closure, form_closure, is_antipodal
from contactmech.grasp.antipodal import antipodal_margin
from contactmech.spatial import rot2

SEEDS = st.integers(0, 2**32 - 1)
# d* values this close to the decision threshold may legitimately flip; skip them
CLEAR = 1e-6


def random_rotation3(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def random_grasp(rng: np.random.Generator, dim: int, n: int, models=("hard",)) -> Grasp:
    """Contacts near a unit object, normals pointing roughly at its centre (so that a good
    share of the grasps is closed), random centre of reference and friction."""
    contacts = []
    for _ in range(n):
        p = rng.normal(size=dim)
        p /= np.linalg.norm(p)
        normal = -p + 0.6 * rng.normal(size=dim)
        model = str(rng.choice(models))
        tangent = None
        if dim == 3:
            tangent = rng.normal(size=3)
        contacts.append(
            Contact(
                p,
                normal,
                mu=float(rng.uniform(0.05, 1.2)),
                model=model,
                torsion=float(rng.uniform(0.02, 0.3)) * (model in ("soft", "soft_elliptic")),
                tangent=tangent,
            )
        )
    return Grasp(
        contacts, center=0.3 * rng.normal(size=dim), friction_edges=int(rng.integers(3, 9))
    )


def verdicts(g: Grasp, exact: bool = False):
    r = force_closure(g, exact=exact)
    return r.closed, r.d_star, r.rank


def assert_same(a, b, dtol):
    closed_a, d_a, rank_a = a
    closed_b, d_b, rank_b = b
    assume(d_a == 0.0 or d_a > CLEAR)
    assert rank_a == rank_b
    assert closed_a == closed_b
    assert abs(d_a - d_b) <= dtol


def moved(g: Grasp, rot: np.ndarray, shift: np.ndarray) -> Grasp:
    assert g.center is not None
    return g.with_contacts([c.moved(rot, shift) for c in g.contacts], center=rot @ g.center + shift)


@settings(max_examples=60, deadline=None)
@given(SEEDS, st.integers(2, 5), st.floats(-np.pi, np.pi))
def test_planar_rigid_motion_invariance(seed, n, theta):
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, 2, n)
    h = moved(g, rot2(theta), rng.uniform(-10, 10, size=2))
    assert_same(verdicts(g), verdicts(h), 1e-8)
    fa, fb = form_closure(g), form_closure(h)
    assert (fa.closed, fa.rank) == (fb.closed, fb.rank)


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.integers(2, 4))
def test_spatial_rigid_motion_invariance(seed, n):
    """Polyhedral cones turn with the moved tangents, so the LP is exactly invariant."""
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, 3, n, models=("hard", "soft"))
    h = moved(g, random_rotation3(rng), rng.uniform(-10, 10, size=3))
    assert_same(verdicts(g), verdicts(h), 1e-8)


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.integers(2, 4), st.sampled_from([2, 3]))
def test_exact_test_rigid_motion_invariance(seed, n, dim):
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, n, models=("hard", "soft") if dim == 3 else ("hard",))
    rot = rot2(rng.uniform(-np.pi, np.pi)) if dim == 2 else random_rotation3(rng)
    h = moved(g, rot, rng.uniform(-10, 10, size=dim))
    assert_same(verdicts(g, exact=True), verdicts(h, exact=True), 1e-6)


@settings(max_examples=50, deadline=None)
@given(SEEDS, st.integers(2, 5), st.sampled_from([2, 3]), st.booleans())
def test_permutation_invariance(seed, n, dim, exact):
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, n, models=("hard", "soft") if dim == 3 else ("hard",))
    h = g.with_contacts([g.contacts[i] for i in rng.permutation(n)])
    assert_same(verdicts(g, exact), verdicts(h, exact), 1e-6 if exact else 1e-8)


@settings(max_examples=50, deadline=None)
@given(SEEDS, st.integers(2, 5), st.sampled_from([2, 3]), st.booleans(), st.floats(1.01, 4.0))
def test_force_closure_is_monotone_in_mu(seed, n, dim, exact, factor):
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, n, models=("hard", "soft") if dim == 3 else ("hard",))
    more = g.with_contacts(
        [
            Contact(
                c.point,
                c.normal,
                mu=c.mu * factor,
                model=c.model,
                torsion=c.torsion,
                tangent=c.tangent,
            )
            for c in g.contacts
        ]
    )
    a = force_closure(g, exact=exact)
    assume(a.d_star == 0.0 or a.d_star > CLEAR)
    if a.closed:
        b = force_closure(more, exact=exact)
        assert b.closed
        if not exact and dim == 2:
            # planar LP: the weights (f_n +- f_t / mu) / 2 only grow with mu
            assert b.d_star >= a.d_star - 1e-9


@settings(max_examples=50, deadline=None)
@given(
    SEEDS, st.integers(0, 3), st.sampled_from([2, 3]), st.one_of(st.just(0.0), st.floats(1e-3, 1.0))
)
def test_form_closure_implies_force_closure(seed, extra, dim, mu):
    """Perturbed textbook form closures (square pinwheel, seven-contact cube) plus random
    extra contacts; then hard contacts with any mu >= 0 at the same points. (mu in (0, 1e-3)
    is left out: tiny positive mu breaks the exact test, see test_closure.py.)"""
    rng = np.random.default_rng(seed)
    if dim == 2:
        base = [
            ([1, 0.5], [-1, 0]),
            ([-1, -0.5], [1, 0]),
            ([-0.5, -1], [0, 1]),
            ([0.5, 1], [0, -1]),
        ]
    else:
        base = [
            ([0.5, -1.0, -0.5], [0, 1, 0]),
            ([-0.7, -1.0, 0.2], [0, 1, 0]),
            ([-0.8, -0.3, -1.0], [0, 0, 1]),
            ([-1.0, -0.3, -0.8], [1, 0, 0]),
            ([0.3, 0.5, 1.0], [0, 0, -1]),
            ([0.4, 1.0, 0.4], [0, -1, 0]),
            ([1.0, 0.5, 0.4], [-1, 0, 0]),
        ]
    pts = [np.array(p, float) + 0.1 * rng.normal(size=dim) for p, _ in base]
    nrm = [np.array(n, float) + 0.15 * rng.normal(size=dim) for _, n in base]
    for _ in range(extra):
        p = rng.normal(size=dim)
        pts.append(p)
        nrm.append(-p + 0.5 * rng.normal(size=dim))
    frictionless = Grasp([Contact(p, n, model="frictionless") for p, n in zip(pts, nrm)])
    fo = form_closure(frictionless)
    assume(fo.closed and fo.d_star > CLEAR)
    hard = frictionless.with_contacts([Contact(p, n, mu=mu) for p, n in zip(pts, nrm)])
    assert force_closure(hard).closed
    assert force_closure(hard, exact=True).closed
    assert force_closure(frictionless).closed


@settings(max_examples=50, deadline=None)
@given(SEEDS, st.integers(2, 5), st.sampled_from([2, 3]), st.floats(-3.0, 3.0), st.booleans())
def test_scaling_all_lengths_changes_nothing(seed, n, dim, log_scale, exact):
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, n, models=("hard", "soft") if dim == 3 else ("hard",))
    s = 10.0**log_scale
    assert g.center is not None
    h = g.with_contacts(
        [
            Contact(
                c.point * s,
                c.normal,
                mu=c.mu,
                model=c.model,
                torsion=c.torsion * s,
                tangent=c.tangent,
            )
            for c in g.contacts
        ],
        center=g.center * s,
    )
    assert_same(verdicts(g, exact), verdicts(h, exact), 1e-6 if exact else 1e-8)
    fa, fb = form_closure(g), form_closure(h)
    assert (fa.closed, fa.rank) == (fb.closed, fb.rank)


@settings(max_examples=100, deadline=None)
@given(SEEDS)
def test_planar_two_hard_fingers_antipodal_iff_force_closure(seed):
    rng = np.random.default_rng(seed)
    p1, p2 = rng.normal(size=2), rng.normal(size=2)
    u = (p2 - p1) / np.linalg.norm(p2 - p1)
    # normals within +-70 degrees of the chord so that both verdicts occur
    n1 = rot2(rng.uniform(-1.2, 1.2)) @ u
    n2 = rot2(rng.uniform(-1.2, 1.2)) @ -u
    c1 = Contact(p1, n1, mu=float(rng.uniform(0.05, 2.0)))
    c2 = Contact(p2, n2, mu=float(rng.uniform(0.05, 2.0)))
    assume(abs(antipodal_margin(c1, c2)) > 1e-6)
    g = Grasp([c1, c2], center=rng.normal(size=2))
    anti = is_antipodal(c1, c2)
    assert force_closure(g).closed == anti
    assert force_closure(g, exact=True).closed == anti


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.integers(2, 5), st.sampled_from([2, 3]), st.booleans(), st.floats(0.0, 2.0))
def test_reference_point_changes_nothing(seed, n, dim, exact, log_distance):
    """Closure is a property of the contacts: the reference point for torques only changes
    coordinates of the wrench space (an invertible map), so verdicts and d* stay."""
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, n, models=("hard", "soft") if dim == 3 else ("hard",))
    direction = rng.normal(size=dim)
    far = g.with_contacts(
        g.contacts, center=direction / np.linalg.norm(direction) * 10.0**log_distance
    )
    assert_same(verdicts(g, exact), verdicts(far, exact), 1e-6 if exact else 1e-8)
