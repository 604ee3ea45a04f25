"""The cone-model table (contactmech.cone_models) and the elliptic soft finger it makes easy to add.

References: the elliptic soft-finger cone ``f_t^2 / mu^2 + tau_n^2 / torsion^2 <= f_n^2``
(Howe & Cutkosky 1996; the soft-finger model of Prattichizzo & Trinkle, "Grasping", Springer
Handbook of Robotics);
the linear soft cone of the notes, which it contains (the diamond ``|x| + |y| <= 1`` lies in
the disc ``x^2 + y^2 <= 1``).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from contactmech import Contact, ContactModel, InputError, cone_facets, cone_generators, in_cone
from contactmech.cone_models import CONE_MODELS, ConeModel, ConicBlock, cone_model
from contactmech.contact import force_components

M = ContactModel
E = M.SOFT_ELLIPTIC
MU = st.floats(0.05, 3.0)
TORSION = st.floats(0.01, 2.0)


def test_every_model_has_one_row():
    assert set(CONE_MODELS) == set(ContactModel)
    for model, spec in CONE_MODELS.items():
        assert isinstance(spec, ConeModel) and spec.model is model
        assert cone_model(model.value) is spec
    assert [force_components(m, 3) for m in ContactModel] == [1, 3, 4, 4]
    assert force_components(M.HARD, 2) == 2


def test_elliptic_contact_is_spatial_and_needs_torsion():
    c = Contact([0, 0, 1], [0, 0, -1], mu=0.5, model="soft_elliptic", torsion=0.1)
    assert c.model is E and c.num_components == 4 and c.jacobian().shape == (6, 4)
    with pytest.raises(InputError) as info:
        Contact([0, 1], [0, -1], mu=0.5, model="soft_elliptic", torsion=0.1)
    assert info.value.field == "model"
    with pytest.raises(InputError) as info:
        Contact([0, 0, 1], [0, 0, -1], mu=0.5, model="soft_elliptic")
    assert info.value.field == "torsion"


@pytest.mark.parametrize("model", ["hard", "frictionless"])
@pytest.mark.parametrize("dim", [2, 3])
def test_torsion_on_a_contact_without_torsional_friction_is_rejected(model, dim):
    """Torsion only means something for a soft contact."""
    with pytest.raises(InputError) as info:
        Contact(np.zeros(dim), np.eye(dim)[0], mu=0.5, model=model, torsion=0.05, where="c 1")
    assert info.value.field == "torsion"
    assert "soft" in str(info.value) and str(info.value).startswith("c 1: ")
    assert Contact(np.zeros(dim), np.eye(dim)[0], mu=0.5, model=model, torsion=0.0).torsion == 0


@pytest.mark.parametrize("value", [1e151, -1e200, 1e308])
def test_magnitudes_beyond_the_accepted_range_are_input_errors(value):
    """Positions beyond validation.MAX_MAGNITUDE are refused at input."""
    with pytest.raises(InputError) as info:
        Contact([value, 0.0], [1.0, 0.0], mu=0.5)
    assert info.value.field == "point"
    with pytest.raises(InputError) as info:
        Contact([0.0, 0.0], [1.0, 0.0], mu=value)
    assert info.value.field == "mu"


def ellipse_member(f: np.ndarray, mu: float, torsion: float) -> bool:
    """The definition, written out."""
    return bool(f[0] >= 0 and (f[1] ** 2 + f[2] ** 2) / mu**2 + f[3] ** 2 / torsion**2 <= f[0] ** 2)


@settings(max_examples=200)
@given(st.lists(st.floats(-3, 3), min_size=4, max_size=4), MU, TORSION)
def test_elliptic_membership_is_the_definition(values, mu, torsion):
    f = np.array(values)
    rho = np.hypot(np.hypot(f[1], f[2]) / mu, f[3] / torsion)
    assume(abs(rho - f[0]) > 1e-6 and abs(f[0]) > 1e-6)
    assert in_cone(f, E, mu, torsion) == ellipse_member(f, mu, torsion)


@settings(max_examples=60)
@given(MU, TORSION, st.integers(3, 20))
def test_elliptic_generators_are_inscribed(mu, torsion, edges):
    """Every generator is on the exact cone (in it, 1% beyond it outside); their number is
    2 + edges (m - 1) with m = max(2, ceil(edges / 2)); facets hold every generator."""
    S = cone_generators(E, mu, torsion, edges=edges)
    m = max(2, -(-edges // 2))
    assert S.shape == (4, 2 + edges * (m - 1))
    assert np.all(S[0] == 1.0)
    np.testing.assert_allclose(np.hypot(np.hypot(S[1], S[2]) / mu, S[3] / torsion), 1.0)
    for s in S.T:
        assert in_cone(s, E, mu, torsion)
        out = s.copy()
        out[1:] *= 1.01
        assert not in_cone(out, E, mu, torsion)
    F = cone_facets(E, mu, torsion, edges=edges)
    np.testing.assert_allclose(np.linalg.norm(F, axis=1), 1.0)
    assert (F @ S).min() >= -1e-11


@settings(max_examples=40)
@given(MU, TORSION, st.integers(3, 12), st.integers(0, 2**32 - 1))
def test_elliptic_polyhedral_cone_is_inside_the_exact_cone_and_contains_the_soft_one(
    mu, torsion, edges, seed
):
    """Nonnegative combinations of generators are in the exact cone; the linear soft cone
    (a subset of the elliptic one) is in it too; with 3 or 4 edges the polyhedral cones of
    the two models coincide (same generators)."""
    rng = np.random.default_rng(seed)
    S = cone_generators(E, mu, torsion, edges=edges)
    for p in rng.exponential(size=(20, S.shape[1])):
        assert in_cone(S @ p, E, mu, torsion)
    soft = cone_generators(M.SOFT, mu, torsion, edges=edges)
    for s in soft.T:
        assert in_cone(s, E, mu, torsion)
    if edges <= 4:
        np.testing.assert_allclose(np.sort(S, axis=1), np.sort(soft, axis=1), atol=1e-15)


@pytest.mark.parametrize("edges", [4, 6, 8, 16])
def test_doubling_edges_nests_the_elliptic_approximations(edges):
    """Doubling ``edges`` keeps every generator, so each approximation contains the last,
    and the inner radius of the cross-section grows toward the ellipsoid's (1 in units of
    the semi-axes): 1 - r shrinks at least by half per doubling once edges >= 8."""
    mu, torsion = 0.7, 0.2
    small = cone_generators(E, mu, torsion, edges=edges)
    big_facets = cone_facets(E, mu, torsion, edges=2 * edges)
    assert (big_facets @ small).min() >= -1e-11

    def inner_radius(n: int) -> float:
        """Smallest distance from the axis to a facet of the section f_n = 1, after the
        section is mapped to the unit ball (diag(1/mu, 1/mu, 1/torsion))."""
        F = cone_facets(E, 1.0, 1.0, edges=n)
        return float(np.min(F[:, 0] / np.linalg.norm(F[:, 1:], axis=1)))

    r1, r2 = inner_radius(edges), inner_radius(2 * edges)
    assert 0 < r1 < r2 < 1
    if edges >= 8:
        assert 1 - r2 <= 0.5 * (1 - r1)


def _in_conic_block(block: ConicBlock, z: np.ndarray, tol: float = 1e-12) -> bool:
    ok = np.all(np.abs(block.zero @ z) <= tol) and np.all(block.nonneg @ z >= -tol)
    for soc in block.socs:
        v = soc @ z
        ok = ok and v[0] >= np.linalg.norm(v[1:]) - tol
    return bool(ok)


@settings(max_examples=200)
@given(
    st.lists(st.floats(-3, 3), min_size=4, max_size=4),
    st.sampled_from([0.0, 0.05, 0.5, 2.0]),
    st.sampled_from([0.0, 0.05, 0.5, 2.0]),
    st.sampled_from([(M.FRICTIONLESS, 2), (M.FRICTIONLESS, 3), (M.HARD, 2), (M.HARD, 3), (E, 3)]),
)
def test_conic_blocks_describe_the_exact_cones(values, mu, torsion, md):
    """For models without auxiliary variables, ``z`` satisfies the block iff it is in the
    cone (same boundary margin assumed away)."""
    model, dim = md
    spec = cone_model(model)
    k = spec.components(dim)
    f = np.array(values[:k])
    block = spec.conic_block(mu, torsion, dim)
    assert block.aux == 0
    strict = spec.contains(f, mu, torsion, 1e-6) == spec.contains(f, mu, torsion, -1e-6)
    assume(strict)
    assert _in_conic_block(block, f) == spec.contains(f, mu, torsion, 0.0)


@settings(max_examples=100)
@given(st.lists(st.floats(-3, 3), min_size=4, max_size=4), MU, TORSION)
def test_soft_conic_block_with_its_auxiliary_variable(values, mu, torsion):
    """The linear soft cone's block has one auxiliary ``u`` (the share of the normal force
    for tangential friction): some ``u`` on a fine grid satisfies it iff ``f`` is in the cone."""
    f = np.array(values)
    spec = cone_model(M.SOFT)
    margin = f[0] - np.hypot(f[1], f[2]) / mu - abs(f[3]) / torsion
    assume(abs(margin) > 1e-2 and f[0] > 1e-2)
    block = spec.conic_block(mu, torsion, 3)
    u = np.linspace(0.0, max(f[0], 0.0), 2001)
    z = np.vstack([np.repeat(f[:, None], u.size, axis=1), u[None, :]])  # (5, grid)
    ok = np.all(block.nonneg @ z >= -1e-12, axis=0) & np.all(
        np.abs(block.zero @ z) <= 1e-12, axis=0
    )
    for soc in block.socs:
        v = soc @ z
        ok &= v[0] >= np.linalg.norm(v[1:], axis=0) - 1e-12
    assert bool(ok.any()) == spec.contains(f, mu, torsion, 0.0)


def test_the_model_object_answers_what_the_batch_paths_and_counts_ask(monkeypatch):
    """Nothing outside cone_models.py branches on the model: the generator count is the
    object's (checked against the generators it builds), the batch paths take exactly the
    models with a ``batch_code`` (the codes the compiled kernel reads), and a model with no
    row is refused by name instead of being counted as elliptic."""
    from contactmech import friction
    from contactmech.cone_models import batch_models
    from contactmech.grasp import batch_kernels
    from contactmech.grasp.batch import force_closure_batch

    for model, spec in CONE_MODELS.items():
        dims = (3,) if spec.spatial_only else (2, 3)
        for dim in dims:
            gens = cone_generators(model, 0.5, 0.1 if spec.torsional else 0.0, dim, 8)
            assert (
                spec.generator_count(dim, 8)
                == gens.shape[1]
                == friction.generator_count(model, dim, 8)
            )
    kernel_codes = {M.FRICTIONLESS: batch_kernels.FRICTIONLESS, M.HARD: batch_kernels.HARD}
    kernel_codes[M.SOFT] = batch_kernels.SOFT
    assert {m: CONE_MODELS[m].batch_code for m in batch_models()} == kernel_codes
    p = np.array([[[1.0, 0, 0], [-1, 0, 0]]])
    with pytest.raises(InputError, match="the batch path supports frictionless, hard, soft"):
        force_closure_batch(p, -p, mu=0.5, model=E, torsion=0.1)
    monkeypatch.setattr(
        "contactmech.cone_models.CONE_MODELS", {m: s for m, s in CONE_MODELS.items() if m is not E}
    )
    with pytest.raises(InputError, match=r"model.*no cone model.*soft_elliptic"):
        friction.generator_count(E, 3, 8)
