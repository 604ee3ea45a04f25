"""Verdicts do not depend on the unit of length.

Scaling every length of a grasp (points, reference point, torsion) by ``s`` is a change of
unit: a wrench ``(f, tau)`` becomes ``(f, s tau)``, an invertible map of wrench space, so
ranks, closure verdicts and ``d*`` (a dimensionless generator weight) must not change. The
closure tests normalise positions by the grasp's characteristic length about the contact
centroid before any rank test or program, which makes this hold from 1e-100 m to 1e100 m (and
up to the input limit validation.MAX_MAGNITUDE = 1e150), on the single and the batch paths,
and in synthesis. Friction coefficients above Tolerances.friction_cap are decided as the cap.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import (
    DEFAULT_TOLERANCES,
    ClosureStatus,
    Contact,
    Grasp,
    analyze_grasp,
    force_closure,
    form_closure,
)
from contactmech.cone_models import cone_model
from contactmech.grasp.batch import force_closure_batch
from contactmech.grasp.objects import box_object
from contactmech.grasp.quality_batch import ferrari_canny_batch
from contactmech.grasp.solids import sphere_solid
from contactmech.grasp.synthesis import PAD_RADIUS, plan_grasps, sample_point_grasps

SEEDS = st.integers(0, 2**32 - 1)
SCALES = st.one_of(st.floats(-9.0, 9.0), st.sampled_from([-100.0, -12.0, -9.0, 9.0, 100.0]))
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


# ---- every friction coefficient and size that validation accepts ------------------------
# Source of the expected values: monotonicity of the cones (cone(mu1) is inside cone(mu2)
# for mu1 < mu2, inscribed pyramids included) and Tolerances.friction_cap: above the cap
# (1e4, within 1e-4 rad of the half-space) every mu is decided as the cap.

CAP = DEFAULT_TOLERANCES.friction_cap
HUGE_MU = st.floats(np.log10(CAP), 150.0)


def with_mu(g: Grasp, mu: float) -> Grasp:
    return g.with_contacts(
        [
            Contact(c.point, c.normal, mu=mu, model=c.model, torsion=c.torsion, tangent=c.tangent)
            for c in g.contacts
        ]
    )


@settings(max_examples=30, deadline=None)
@given(SEEDS, st.integers(2, 4), st.sampled_from([2, 3]), HUGE_MU, st.booleans())
def test_any_mu_above_the_cap_is_decided_as_the_cap(seed, n, dim, log_mu, exact):
    """A regression: mu = 1e20 (accepted up to 1e150) gave "no internal force" for grasps
    that close at mu = 0.5 ... 1e10."""
    g = random_grasp(np.random.default_rng(seed), dim, n)
    a = force_closure(with_mu(g, CAP), exact=exact)
    b = force_closure(with_mu(g, 10.0**log_mu), exact=exact)
    assert (a.closed, a.rank, a.status) == (b.closed, b.rank, b.status)
    assert b.d_star == pytest.approx(a.d_star, abs=1e-12)
    assert np.isfinite(b.residual)


@pytest.mark.parametrize("dim", [2, 3])
def test_closure_only_grows_with_mu_up_to_1e150(dim):
    """Monotone cones: a grasp closed at mu is closed at every larger mu; the batch kernel
    and the single test agree at every mu (box / sphere with three hard points)."""
    obj = box_object(0.1, 0.06) if dim == 2 else sphere_solid(0.03)
    p, nrm = sample_point_grasps(obj, 150, 3, np.random.default_rng(3))
    before = np.zeros(len(p), dtype=bool)
    for mu in (0.5, 10.0, 1e3, 1e4, 1e10, 1e20, 1e150):
        r = force_closure_batch(p, nrm, mu)
        assert not (before & ~r.closed).any()
        assert r.counts()[ClosureStatus.SOLVER_FAILED] == 0
        single = [
            force_closure(Grasp([Contact(p[b, i], nrm[b, i], mu=mu) for i in range(3)])).closed
            for b in range(0, len(p), 15)
        ]
        assert single == r.closed[::15].tolist()
        before = r.closed
    assert before.mean() > 0.9  # nearly every three-point grasp closes with a half-space cone


SIZES = st.sampled_from([-100.0, -60.0, -6.0, 6.0, 60.0, 100.0])


@settings(max_examples=20, deadline=None)
@given(SEEDS, st.integers(2, 4), st.sampled_from(["hard", "soft"]), SIZES, HUGE_MU)
def test_batch_and_quality_verdicts_at_1e100_and_any_mu(seed, n, model, log_scale, log_mu):
    """The batch kernels (closure and the Ferrari-Canny metric) under every length times
    1e+-6 ... 1e+-100 (torsion a length too) and mu from 0.5 to 1e150."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(8, n, 3))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    nrm = -p + 0.4 * rng.normal(size=p.shape)
    torsion = 0.05 if model == "soft" else None
    s = 10.0**log_scale
    for mu in (0.5, 10.0**log_mu):
        a = force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
        b = force_closure_batch(p * s, nrm, mu, model=model, torsion=torsion and torsion * s)
        assert a.closed.tolist() == b.closed.tolist()
        assert a.status.tolist() == b.status.tolist()
        # d* is an LP optimum; at mu = 1e4 the cone's edges differ by 1e4 in size, so the
        # solver's answers agree to its tolerance relative to that conditioning (seed 2718612,
        # soft, 1e-100: 2.5e-7 relative)
        np.testing.assert_allclose(b.d_star, a.d_star, rtol=1e-6, atol=1e-8)
        qa = ferrari_canny_batch(p, nrm, mu, model=model, torsion=torsion)
        qb = ferrari_canny_batch(p * s, nrm, mu, model=model, torsion=torsion and torsion * s)
        assert qa.status.tolist() == qb.status.tolist()
        np.testing.assert_allclose(qb.epsilon, qa.epsilon, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("radius", [1e-140, 1e100])
def test_synthesis_on_a_sphere_at_any_size(radius):
    """A regression: a sphere of radius 1e-140 gave 0 of 1,000 parallel-jaw grasps in force
    closure where 0.03 gave 892 (the 5 mm pads' torsion, 1e137 object sizes, broke the rank
    test). The same problem at another size (pads scaled with the sphere) plans the same
    grasps; unscaled 5 mm pads on a tiny sphere close at least as many."""
    ref = plan_grasps(sphere_solid(0.03), samples=120, seed=2)
    s = radius / 0.03
    plan = plan_grasps(sphere_solid(radius), samples=120, seed=2, pad_radius=PAD_RADIUS * s)
    assert (plan.candidates, plan.closed) == (ref.candidates, ref.closed)
    assert ref.closed > 90
    for a, b in zip(ref.grasps, plan.grasps):
        np.testing.assert_allclose(b.points, a.points * s, rtol=1e-9)
        assert b.quality["d_star"] == pytest.approx(a.quality["d_star"], abs=1e-8)
    if radius < 0.03:
        assert plan_grasps(sphere_solid(radius), samples=120, seed=2).closed >= ref.closed
