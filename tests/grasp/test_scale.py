"""Verdicts do not depend on the unit of length.

Scaling every length of a grasp (points, reference point, torsion) by ``s`` is a change of
unit: a wrench ``(f, tau)`` becomes ``(f, s tau)``, an invertible map of wrench space, so
ranks, closure verdicts and ``d*`` (a dimensionless generator weight) must not change. The
closure tests normalise positions by the grasp's characteristic length about the contact
centroid before any rank test or program, which makes this hold from 1e-12 m to 1e9 m (and
up to the input limit validation.MAX_MAGNITUDE = 1e150).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import Contact, Grasp, analyze_grasp, force_closure, form_closure
from contactmech.cone_models import cone_model

SEEDS = st.integers(0, 2**32 - 1)
SCALES = st.one_of(st.floats(-9.0, 9.0), st.sampled_from([-12.0, -9.0, 9.0]))
CLEAR = 1e-6


def random_grasp(rng: np.random.Generator, dim: int, n: int) -> Grasp:
    models = ["hard", "hard", "frictionless"] + (["soft", "soft_elliptic"] if dim == 3 else [])
    contacts = []
    for _ in range(n):
        p = rng.normal(size=dim)
        p /= np.linalg.norm(p)
        model = str(rng.choice(models))
        contacts.append(
            Contact(
                p,
                -p + 0.5 * rng.normal(size=dim),
                mu=float(rng.uniform(0.05, 1.2)),
                model=model,
                torsion=float(rng.uniform(0.02, 0.3)) if cone_model(model).torsional else 0.0,
                tangent=rng.normal(size=3) if dim == 3 else None,
            )
        )
    return Grasp(contacts, center=0.3 * rng.normal(size=dim))


def scaled(g: Grasp, s: float) -> Grasp:
    assert g.center is not None
    return g.with_contacts(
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


@settings(max_examples=60, deadline=None)
@given(SEEDS, st.integers(2, 5), st.sampled_from([2, 3]), SCALES, st.booleans())
def test_same_verdicts_and_d_star_at_every_scale(seed, n, dim, log_scale, exact):
    g = random_grasp(np.random.default_rng(seed), dim, n)
    h = scaled(g, 10.0**log_scale)
    a, b = force_closure(g, exact=exact), force_closure(h, exact=exact)
    assume(a.d_star == 0.0 or a.d_star > CLEAR)
    assert (a.closed, a.rank, a.status) == (b.closed, b.rank, b.status)
    assert b.d_star == pytest.approx(a.d_star, abs=1e-6 if exact else 1e-8)
    fa, fb = form_closure(g), form_closure(h)
    assert (fa.closed, fa.rank) == (fb.closed, fb.rank)
    assert fb.d_star == pytest.approx(fa.d_star, abs=1e-8)


@pytest.mark.parametrize("scale", [1e-12, 1e-9, 1.0, 1e9, 1e100, 1e149])
@pytest.mark.parametrize("dim", [2, 3])
def test_pinch_at_any_scale(scale, dim):
    """A regression: a pinch at +-1e-12 m flipped to 'not in force closure'. Planar
    hard pinch with mu = 0.5: closed, d* = 0.5 (LP) and 1 (exact, the squeeze with no
    tangential force). Spatial: soft fingers, closed; hard ones rank 5."""
    x = np.eye(dim)[0]
    if dim == 2:
        g = Grasp([Contact(-scale * x, x, mu=0.5), Contact(scale * x, -x, mu=0.5)])
    else:
        g = Grasp(
            [
                Contact(-scale * x, x, mu=0.5, model="soft", torsion=0.05 * scale),
                Contact(scale * x, -x, mu=0.5, model="soft", torsion=0.05 * scale),
            ]
        )
    r = analyze_grasp(g)
    assert r.force_closure.closed and r.force_closure_exact.closed
    assert r.rank_G == r.force_closure.rank == (3 if dim == 2 else 6)
    assert r.antipodal is True
    if dim == 2:
        assert r.force_closure.d_star == pytest.approx(0.5, abs=1e-9)
    assert r.force_closure_exact.d_star == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("scale", [1e-12, 1.0, 1e9])
def test_frictionless_second_contact_rank_is_the_rank_used(scale):
    """A regression: rank_G said 3 while the verdict said rank(G) = 2."""
    g = Grasp([Contact([-scale, 0], [1, 0], mu=1.0), Contact([scale, 0], [-1, 0], mu=0.0)])
    r = analyze_grasp(g)
    assert r.rank_G == r.force_closure.rank == 2
    assert f"rank(G) = {r.rank_G}" in r.force_closure.message
    assert not r.force_closure.closed and r.antipodal is False
