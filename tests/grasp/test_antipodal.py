"""Antipodal test for two contacts (notes §2.2.4; Nguyen 1988: two planar hard fingers are
force closure iff the segment between them lies strictly inside both friction cones)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import Contact, Grasp, InputError, analyze_grasp, force_closure, is_antipodal
from contactmech.grasp.antipodal import antipodal_margin
from contactmech.spatial import rot2


def chord_pair(gamma: float, mu1: float, mu2: float | None = None, model="hard"):
    """Contacts at (-1, 0) and (1, 0); normals tilted by gamma from the chord (x axis)."""
    mu2 = mu1 if mu2 is None else mu2
    c1 = Contact([-1, 0], [np.cos(gamma), np.sin(gamma)], mu=mu1, model=model)
    c2 = Contact([1, 0], [-np.cos(gamma), np.sin(gamma)], mu=mu2, model=model)
    return c1, c2


@pytest.mark.parametrize("gamma", [0.1, 0.3, 0.7, 1.2])
def test_threshold_is_tan_gamma(gamma):
    """The chord makes the angle gamma with each normal: antipodal iff mu > tan(gamma).
    Margin mu cos(gamma) - sin(gamma)."""
    t = np.tan(gamma)
    assert is_antipodal(*chord_pair(gamma, t + 1e-3))
    assert not is_antipodal(*chord_pair(gamma, t - 1e-3))
    assert antipodal_margin(*chord_pair(gamma, 0.5)) == pytest.approx(
        0.5 * np.cos(gamma) - np.sin(gamma)
    )


def test_each_contact_uses_its_own_cone():
    gamma = 0.3
    t = np.tan(gamma)
    assert not is_antipodal(*chord_pair(gamma, t + 0.1, t - 0.01))
    assert not is_antipodal(*chord_pair(gamma, t - 0.01, t + 0.1))
    assert is_antipodal(*chord_pair(gamma, t + 0.1, t + 0.01))


def test_normals_pointing_away_from_the_chord_are_not_antipodal():
    """Normals point into the object: fingers on the outside of a bar pointing outwards."""
    c1 = Contact([-1, 0], [-1, 0], mu=5.0)
    c2 = Contact([1, 0], [1, 0], mu=5.0)
    assert not is_antipodal(c1, c2)
    assert antipodal_margin(c1, c2) <= -1.0


def test_spatial_and_order():
    c1 = Contact([0, 0, -1], [0, 0.2, 1], mu=0.3)
    c2 = Contact([0, 0, 1], [0, 0, -1], mu=0.3)
    # angle at contact 1: atan(0.2) < atan(0.3); at contact 2: 0
    assert is_antipodal(c1, c2) and is_antipodal(c2, c1)
    c1 = Contact([0, 0, -1], [0, 0.31, 1], mu=0.3)
    assert not is_antipodal(c1, c2)


def test_frictionless_pairs_are_never_antipodal():
    """Notes §2.2.4: a frictionless cone is a ray with no interior, so no segment lies
    strictly inside it, even along both normals (this pair used to count as antipodal; it
    has rank(G) = 2 and is not force closure)."""
    ice = [
        Contact([-1, 0], [1, 0], model="frictionless"),
        Contact([1, 0], [-1, 0], model="frictionless"),
    ]
    assert not is_antipodal(*ice)
    assert not force_closure(Grasp(ice)).closed
    assert antipodal_margin(*ice) == pytest.approx(0.0)
    tilted = Contact([1, 0], [-1, 1e-3], model="frictionless")
    assert not is_antipodal(ice[0], tilted)


@pytest.mark.parametrize("model", ["hard", "frictionless"])
def test_pinch_with_frictionless_second_contact_is_not_antipodal(model):
    """Notes §2.2.4: (-1, 0) with normal (1, 0), mu = 1, and (1, 0) with normal (-1, 0),
    mu = 0 (or frictionless): force closure is False (rank G = 2), so antipodal must be
    False too; the report's rank_G is the rank the test used."""
    c1 = Contact([-1, 0], [1, 0], mu=1.0)
    c2 = Contact([1, 0], [-1, 0], mu=0.0, model=model)
    assert not is_antipodal(c1, c2) and not is_antipodal(c2, c1)
    report = analyze_grasp(Grasp([c1, c2]))
    assert not report.force_closure.closed and not report.force_closure_exact.closed
    assert report.force_closure.rank == 2 and report.rank_G == 2
    assert "rank(G) = 2" in report.force_closure.message
    assert report.antipodal is False


@settings(max_examples=150, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.sampled_from([0.0, 1e-12, 0.05, 0.3, 1.0, 3.0]),
    st.sampled_from([0.0, 0.05, 0.3, 1.0, 3.0]),
    st.floats(-6.0, 6.0),
)
def test_antipodal_implies_force_closure_for_two_planar_contacts(seed, mu1, mu2, log_scale):
    """Nguyen (1988): two planar frictional contacts whose segment lies strictly inside both
    cones are force closure; with a frictionless cone (mu = 0) the pair is neither. At any
    unit of length (positions scaled by 10^log_scale)."""
    rng = np.random.default_rng(seed)
    p1, p2 = rng.normal(size=2), rng.normal(size=2)
    u = (p2 - p1) / np.linalg.norm(p2 - p1)
    n1 = rot2(rng.uniform(-1.0, 1.0)) @ u
    n2 = rot2(rng.uniform(-1.0, 1.0)) @ -u
    s = 10.0**log_scale
    c1, c2 = Contact(p1 * s, n1, mu=mu1), Contact(p2 * s, n2, mu=mu2)
    anti = is_antipodal(c1, c2)
    assume(not anti or antipodal_margin(c1, c2) > 1e-6)  # away from the cone boundary
    if anti:
        assert mu1 > 0 and mu2 > 0
        g = Grasp([c1, c2], center=rng.normal(size=2) * s)
        assert force_closure(g).closed
        assert force_closure(g, exact=True).closed


def test_mixed_frictionless_pair_keeps_the_frictional_cone_strict():
    """Along the frictionless normal at contact 1 but on the boundary of contact 2's cone
    (mu = 0.5, chord at atan(0.5) from its normal): not strictly inside, so not antipodal,
    as for two frictional contacts on the boundary."""
    a = np.arctan(0.5)
    c1 = Contact([0, 0], [1, 0], model="frictionless")
    c2 = Contact([1, 0], [-np.cos(a), np.sin(a)], mu=0.5)
    assert not is_antipodal(Contact([0, 0], [1, 0], mu=0.5), c2)  # boundary: not strict
    assert not is_antipodal(c1, c2)


def test_coincident_points_are_not_antipodal_and_mixed_dimensions_raise():
    """Two contacts at one point (Modern Robotics Ex. 12.7 has such pairs) have no segment
    between them: not antipodal, margin -inf, and no error (the grasp is valid)."""
    c1, c2 = Contact([1, 1], [1, 0], mu=0.5), Contact([1, 1], [-1, 0], mu=0.5)
    assert is_antipodal(c1, c2) is False
    assert antipodal_margin(c1, c2) == -np.inf
    with pytest.raises(InputError):
        is_antipodal(Contact([1, 1], [1, 0], mu=0.5), Contact([1, 1, 0], [-1, 0, 0], mu=0.5))
