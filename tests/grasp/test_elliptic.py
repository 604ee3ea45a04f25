"""Closure with the elliptic soft finger ``f_t^2 / mu^2 + tau_n^2 / torsion^2 <= f_n^2``.

Textbook cases: two antipodal soft fingers on a sphere are force closure and two hard ones
are not (rank 5; Murray, Li & Sastry 1994, §5.4, Example 5.6 for soft fingers); with the
chord at angle ``g`` to both normals the squeeze needs ``tan g`` of tangential force per unit
normal force, so the exact margin is ``d* = 1 - tan(g) / mu`` (total normal force 2, no
torsion needed) and the inscribed approximation with an equatorial ring of ``n`` edges,
turned so that the chord falls midway between two edges, closes iff
``tan g < mu cos(pi / n)`` (as the hard and linear soft pyramids). The elliptic cone
contains the linear soft cone, so it closes whatever the linear one closes, with a larger
exact ``d*``; the polyhedral approximations are nested when ``edges`` doubles, so the verdicts
are monotone in ``edges`` and reach the exact one.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import Contact, Grasp, force_closure
from contactmech.cone_models import cone_model

SEEDS = st.integers(0, 2**32 - 1)


def chord_grasp(tan_gamma: float, mu: float, edges: int, model: str = "soft_elliptic") -> Grasp:
    """Two fingers on the unit sphere at (+-cos g, sin g, 0), the chord along x, each first
    tangent turned by pi / edges from the chord's tangential direction."""
    g = np.arctan(tan_gamma)
    contacts = []
    for sign in (1.0, -1.0):
        p = np.array([sign * np.cos(g), np.sin(g), 0.0])
        n = -p
        u = np.array([-sign, 0.0, 0.0])
        ut = u - (u @ n) * n
        ut = ut / np.linalg.norm(ut) if np.linalg.norm(ut) > 1e-9 else np.array([0.0, 1.0, 0.0])
        a = np.pi / edges
        t1 = np.cos(a) * ut - np.sin(a) * np.cross(n, ut)
        torsion = 0.05 if cone_model(model).torsional else 0.0
        contacts.append(Contact(p, n, mu=mu, model=model, torsion=torsion, tangent=t1))
    return Grasp(contacts, friction_edges=edges)


@pytest.mark.parametrize("exact", [False, True])
def test_antipodal_elliptic_fingers_on_a_sphere_are_force_closure(exact):
    soft = force_closure(chord_grasp(0.0, 0.5, 8), exact=exact)
    hard = force_closure(chord_grasp(0.0, 0.5, 8, model="hard"), exact=exact)
    assert soft.closed and soft.rank == 6
    assert not hard.closed and hard.rank == 5
    if exact:
        assert soft.d_star == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("tan_gamma", [0.0, 0.1, 0.25, 0.4])
def test_exact_margin_is_one_minus_tan_gamma_over_mu(tan_gamma):
    mu = 0.5
    for model in ("soft_elliptic", "soft"):
        r = force_closure(chord_grasp(tan_gamma, mu, 8, model), exact=True)
        assert r.closed and r.method == "socp"
        assert r.d_star == pytest.approx(1.0 - tan_gamma / mu, abs=1e-6)


@pytest.mark.parametrize("edges", [4, 8, 16])
def test_polyhedral_threshold_is_mu_cos_pi_over_edges(edges):
    mu = 0.5
    lp_thr = mu * np.cos(np.pi / edges)
    cases = [(lp_thr - 1e-3, True, True), (lp_thr + 1e-3, False, True), (mu + 1e-3, False, False)]
    for tan_gamma, lp_closed, exact_closed in cases:
        g = chord_grasp(tan_gamma, mu, edges)
        assert force_closure(g).closed is lp_closed, tan_gamma
        assert force_closure(g, exact=True).closed is exact_closed, tan_gamma


def random_soft_grasp(rng: np.random.Generator, n: int, model: str) -> Grasp:
    """``n`` contacts spread around the unit sphere (antipodal pair or equilateral triple,
    randomly turned and perturbed), normals roughly inward: about half are closed."""
    base = np.array([[np.cos(a), np.sin(a), 0.0] for a in 2 * np.pi * np.arange(n) / n])
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    contacts = []
    for b in base @ q.T:
        p = b + 0.3 * rng.normal(size=3)
        p /= np.linalg.norm(p)
        contacts.append(
            Contact(
                p,
                -p + 0.3 * rng.normal(size=3),
                mu=float(rng.uniform(0.05, 0.8)),
                model=model,
                torsion=float(rng.uniform(0.01, 0.5)),
                tangent=rng.normal(size=3),
            )
        )
    return Grasp(contacts)


def as_model(g: Grasp, model: str) -> Grasp:
    return g.with_contacts(
        [
            Contact(c.point, c.normal, mu=c.mu, model=model, torsion=c.torsion, tangent=c.tangent)
            for c in g.contacts
        ]
    )


@settings(max_examples=25, deadline=None)
@given(SEEDS, st.integers(2, 3))
def test_elliptic_closes_whatever_the_linear_soft_cone_closes(seed, n):
    """K_soft is inside K_elliptic: every internal force of one is one of the other, so the
    exact d* can only grow."""
    g = random_soft_grasp(np.random.default_rng(seed), n, "soft")
    linear = force_closure(g, exact=True)
    elliptic = force_closure(as_model(g, "soft_elliptic"), exact=True)
    assert elliptic.d_star >= linear.d_star - 1e-6
    if linear.closed and linear.d_star > 1e-6:
        assert elliptic.closed


@settings(max_examples=25, deadline=None)
@given(SEEDS, st.integers(2, 3))
def test_verdicts_are_monotone_in_edges_toward_the_exact_answer(seed, n):
    """Doubling edges nests the inscribed cones, so closed at n edges implies closed at 2n,
    which implies closed exactly. Conversely, when the exact margin d* exceeds N (1 - r_n),
    with r_n the inner radius of the n-edge approximation (in units of the semi-axes), every
    contact force of the exact answer lies strictly inside the n-edge cone: closed at n."""
    g = random_soft_grasp(np.random.default_rng(seed), n, "soft_elliptic")
    exact = force_closure(g, exact=True)
    verdicts = [force_closure(g, edges=e).closed for e in (4, 8, 16)]
    assert verdicts == sorted(verdicts)  # False ... False True ... True
    if verdicts[-1]:
        assert exact.closed
    if not exact.closed:
        assert not any(verdicts)
    from contactmech import cone_facets

    F = cone_facets(cone_model("soft_elliptic").model, 1.0, 1.0, edges=16)
    r16 = float(np.min(F[:, 0] / np.linalg.norm(F[:, 1:], axis=1)))
    assume(exact.d_star != 0.0)
    if exact.d_star > 1.01 * n * (1 - r16):
        assert verdicts[-1]


def mixed_grasp(rng: np.random.Generator, n: int) -> Grasp:
    """Contacts of every spatial model, spread as in random_soft_grasp."""
    g = random_soft_grasp(rng, n, "soft_elliptic")
    models = rng.choice(["frictionless", "hard", "soft", "soft_elliptic"], size=n)
    return g.with_contacts(
        [
            Contact(
                c.point,
                c.normal,
                mu=c.mu,
                model=str(m),
                torsion=c.torsion if cone_model(str(m)).torsional else 0.0,
                tangent=c.tangent,
            )
            for c, m in zip(g.contacts, models)
        ]
    )


@settings(max_examples=30, deadline=None)
@given(SEEDS, st.integers(2, 4))
def test_inscribed_cones_never_close_what_the_exact_cones_do_not(seed, n):
    """Every polyhedral cone is inscribed in its exact cone, for every model."""
    g = mixed_grasp(np.random.default_rng(seed), n)
    lp, exact = force_closure(g), force_closure(g, exact=True)
    assert lp.rank == exact.rank
    if lp.closed and lp.d_star > 1e-6:
        assert exact.closed


@settings(max_examples=20, deadline=None)
@given(SEEDS, st.integers(2, 3), st.booleans())
def test_elliptic_verdicts_are_invariant_under_rigid_motion(seed, n, exact):
    """Moving the whole grasp (tangents included, so the polyhedral cones move with it)
    changes no verdict and no d*."""
    rng = np.random.default_rng(seed)
    g = random_soft_grasp(rng, n, "soft_elliptic")
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    shift = rng.normal(size=3)
    assert g.center is not None
    moved = g.with_contacts([c.moved(q, shift) for c in g.contacts], center=q @ g.center + shift)
    a, b = force_closure(g, exact=exact), force_closure(moved, exact=exact)
    assume(a.d_star == 0.0 or a.d_star > 1e-6)
    assert (a.closed, a.rank) == (b.closed, b.rank)
    assert b.d_star == pytest.approx(a.d_star, abs=1e-6 if exact else 1e-8)
