"""Contacts, contact frames and friction cones on the shared degenerate inputs (tests/conftest.py).

Fixtures: tests/conftest.py. A zero or vanishing normal is an InputError naming ``normal``;
coincident contacts and parallel normals give ordinary frames; ``μ = 0`` cones collapse onto
the normal ray (every generator is ``n``, membership is ``f_t = 0, f_n >= 0``).
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech import Contact, ContactModel, InputError, cone_generators, in_cone, wrench_cone


@pytest.mark.parametrize("normal", [[0.0, 0.0], [0.0, 0.0, 0.0], [1e-300, 0.0], [np.nan, 1.0]])
def test_zero_or_invalid_normal_names_the_field(normal) -> None:
    point = [0.0] * len(normal)
    with pytest.raises(InputError) as info:
        Contact(point, normal, mu=0.5)
    assert info.value.field == "normal"


def test_a_tangent_parallel_to_the_normal_names_the_tangent() -> None:
    with pytest.raises(InputError) as info:
        Contact([0, 0, 0], [1, 0, 0], mu=0.5, tangent=[2, 0, 0])
    assert info.value.field == "tangent"


def test_coincident_contacts_have_opposite_frames_and_zero_torque(coincident_contacts) -> None:
    a, b = coincident_contacts.contacts()
    np.testing.assert_allclose(a.frame(), -b.frame(), atol=0)
    for c in (a, b):
        assert np.allclose(c.frame().T @ c.frame(), np.eye(2))
        # At the reference point every contact force has zero moment: the torque row is 0.
        assert np.all(c.jacobian()[2] == 0.0)


def test_parallel_normals_give_one_frame(parallel_normals) -> None:
    frames = [c.frame() for c in parallel_normals.contacts()]
    for f in frames:
        np.testing.assert_array_equal(f, [[1.0, 0.0], [0.0, 1.0]])
    # Torques of the unit normal force about the origin: -y (r x n with n = +x).
    torques = [c.jacobian()[2, 0] for c in parallel_normals.contacts()]
    assert torques == [1.0, 0.0, -1.0]


def test_spatial_tripod_frames_are_right_handed_rotations(spatial_tripod) -> None:
    for c in spatial_tripod.contacts():
        f = c.frame()
        np.testing.assert_allclose(f.T @ f, np.eye(3), atol=1e-15)
        assert np.linalg.det(f) == pytest.approx(1.0)
        np.testing.assert_array_equal(f[:, 0], c.normal)


@pytest.mark.parametrize(("dim", "edges"), [(2, 3), (3, 4), (3, 8)])
def test_frictionless_cone_collapses_onto_the_normal(dim: int, edges: int) -> None:
    gens = cone_generators(ContactModel.HARD, 0.0, dim=dim, edges=edges)
    normal = np.eye(dim)[:, 0]
    np.testing.assert_allclose(gens.T, np.tile(normal, (gens.shape[1], 1)), atol=1e-15)
    assert in_cone(normal, ContactModel.HARD, 0.0)
    tilted = normal.copy()
    tilted[1] = 1e-6
    assert not in_cone(tilted, ContactModel.HARD, 0.0)
    assert not in_cone(-normal, ContactModel.HARD, 0.0)


def test_frictionless_pinch_wrench_cones_are_the_normal_wrenches(frictionless_pinch) -> None:
    for c in frictionless_pinch.contacts():
        cone = wrench_cone(c, edges=3)  # edges >= 3 always (planar cones ignore it)
        expected = np.array([c.normal[0], c.normal[1], 0.0])  # contacts on the x axis
        np.testing.assert_allclose(cone.T, np.tile(expected, (cone.shape[1], 1)), atol=1e-15)


def test_frictionless_soft_finger_keeps_only_its_torsion(frictionless_tripod) -> None:
    """Soft finger, μ = 0, torsion 0.1: the cone is ``{f_t = 0, |τ_n| <= 0.1 f_n}``, spanned
    by ``(1, 0, 0, ±0.1)`` (a generator on the normal itself is redundant but allowed)."""
    gens = np.round(cone_generators(ContactModel.SOFT, 0.0, torsion=0.1, dim=3, edges=4).T, 15)
    assert {(1.0, 0.0, 0.0, 0.1), (1.0, 0.0, 0.0, -0.1)} <= set(map(tuple, gens))
    assert np.all(gens[:, 1:3] == 0.0) and np.all(np.abs(gens[:, 3]) <= 0.1 * gens[:, 0])
    c = Contact(
        frictionless_tripod.points[0],
        frictionless_tripod.normals[0],
        mu=0.0,
        model=ContactModel.SOFT,
        torsion=0.1,
    )
    assert c.num_components == 4


@pytest.mark.parametrize("mu", [-0.1, np.inf, np.nan])
def test_bad_friction_names_mu(planar_pinch, mu: float) -> None:
    with pytest.raises(InputError) as info:
        Contact(planar_pinch.points[0], planar_pinch.normals[0], mu=mu)
    assert info.value.field == "mu"
