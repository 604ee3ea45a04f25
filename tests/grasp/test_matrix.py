"""Grasp matrices G and G_n (notes §2.2.1), computed by hand on small cases."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech import Contact, Grasp, InputError, grasp_matrix, normal_grasp_matrix
from contactmech.grasp.matrix import analysis_matrices, matrix_rank, scale_torque_rows


def test_planar_grasp_matrix_by_hand():
    """Contacts (p, n): ((0, 1), (0, -1)) and ((2, 0), (-1, 0)), reference point (1, 0).

    Contact 1: r = (-1, 1), t = (1, 0): columns (0, -1, r x n = 1) and (1, 0, r x t = -1).
    Contact 2: r = (1, 0), t = (0, -1): columns (-1, 0, 0) and (0, -1, -1).
    """
    g = Grasp(
        [Contact([0, 1], [0, -1], mu=0.5), Contact([2, 0], [-1, 0], mu=0.5)], center=[1.0, 0.0]
    )
    expected = np.array([[0, 1, -1, 0], [-1, 0, 0, -1], [1, -1, 0, -1]], dtype=float)
    np.testing.assert_allclose(grasp_matrix(g), expected, atol=1e-15)
    np.testing.assert_allclose(normal_grasp_matrix(g), expected[:, [0, 2]], atol=1e-15)


def test_mixed_models_stack_their_columns():
    """Frictionless gives 1 column, hard 3, soft 4 (spatial): K = 8."""
    contacts = [
        Contact([1, 0, 0], [-1, 0, 0], model="frictionless"),
        Contact([0, 1, 0], [0, -1, 0], mu=0.3),
        Contact([0, 0, 1], [0, 0, -1], mu=0.3, model="soft", torsion=0.1),
    ]
    g = Grasp(contacts)
    G = grasp_matrix(g)
    assert G.shape == (6, 8)
    np.testing.assert_allclose(G[:, 0], [-1, 0, 0, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(G[:, 1:4], contacts[1].jacobian(), atol=1e-15)
    np.testing.assert_allclose(G[:, 4:], contacts[2].jacobian(), atol=1e-15)
    # the soft torsion column is (0, n)
    np.testing.assert_allclose(G[:, 7], [0, 0, 0, 0, 0, -1], atol=1e-15)
    np.testing.assert_allclose(normal_grasp_matrix(g), G[:, [0, 1, 4]], atol=1e-15)
    assert analysis_matrices(g).transmitted.tolist() == [True] * 8


def test_modern_robotics_12_7_normal_wrenches():
    """Lynch & Park, Modern Robotics, Example 12.7: columns (m_z, f_x,
    f_y) F = [[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]]. Our rows are (f_x, f_y, tau), so
    G_n = F[[1, 2, 0]]; rank 3 and F k = 0 for k = (2, 1, 2, 1)."""
    F = np.array([[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]], dtype=float)
    g = Grasp(
        [
            Contact([2, 0], [-1, 0], model="frictionless"),
            Contact([0, 1], [0, -1], model="frictionless"),
            Contact([0, 1], [1, 0], model="frictionless"),
            Contact([2, 0], [0, 1], model="frictionless"),
        ]
    )
    Gn = normal_grasp_matrix(g)
    np.testing.assert_allclose(Gn, F[[1, 2, 0]], atol=1e-15)
    np.testing.assert_allclose(Gn @ [2, 1, 2, 1], 0.0, atol=1e-15)
    assert np.linalg.matrix_rank(Gn) == 3


def test_zero_friction_tangents_are_not_transmitted():
    g = Grasp(
        [
            Contact([0, 0, 0], [1, 0, 0], mu=0.0, model="soft", torsion=0.1),
            Contact([1, 0, 0], [-1, 0, 0], mu=0.2),
        ]
    )
    assert analysis_matrices(g).transmitted.tolist() == [True, False, False, True, True, True, True]


def test_rank_and_row_scaling_helpers():
    W = np.array([[1.0, 0.0], [0.0, 1.0], [2.0, 4.0]])
    np.testing.assert_allclose(scale_torque_rows(W, 2.0), [[1, 0], [0, 1], [1, 2]])
    assert W[2, 0] == 2.0  # not modified in place
    assert matrix_rank(np.zeros((3, 4)), 1e-9) == 0
    assert matrix_rank(np.array([[1.0, 1.0], [1.0, 1.0 + 1e-12]]), 1e-9) == 1
    assert matrix_rank(np.array([[1.0, 1.0], [1.0, 1.0 + 1e-6]]), 1e-9) == 2


def test_characteristic_length_is_the_farthest_contact():
    g = Grasp(
        [Contact([3, 4], [-1, 0], mu=0.1), Contact([1, 1], [0, 1], mu=0.1)], center=[0.0, 1.0]
    )
    assert g.characteristic_length() == pytest.approx(np.hypot(3, 3))
    alone = Grasp([Contact([1, 1], [0, 1], mu=0.1)], center=[1.0, 1.0])
    assert alone.characteristic_length() == 1.0


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Grasp([]), "contacts"),
        (lambda: Grasp([Contact([0, 0], [1, 0]), "not a contact"]), "contacts[1]"),
        (lambda: Grasp([Contact([0, 0], [1, 0]), Contact([0, 0, 0], [1, 0, 0])]), "point"),
        (lambda: Grasp([Contact([0, 0], [1, 0])], center=[0.0, 0.0, 0.0]), "center"),
        (lambda: Grasp([Contact([0, 0], [1, 0])], center=[0.0, np.nan]), "center"),
        (lambda: Grasp([Contact([0, 0], [1, 0])], friction_edges=2), "friction_edges"),
        (lambda: Grasp([Contact([0, 0], [1, 0])], friction_edges=4.0), "friction_edges"),
    ],
)
def test_grasp_validation(make, field):
    with pytest.raises(InputError) as info:
        make()
    assert info.value.field == field
    assert "grasp" in str(info.value)


def test_grasp_properties():
    g = Grasp(
        [Contact([1, 2, 3], [0, 0, -1], mu=0.1), Contact([0, 0, 0], [0, 0, 1], mu=0.1)], name="g"
    )
    assert (g.dim, g.wrench_dim, g.num_contacts) == (3, 6, 2)
    assert g.points.shape == (2, 3) and g.normals.shape == (2, 3)
    assert g.center is not None and g.center.tolist() == [0.0, 0.0, 0.0]
    h = g.with_contacts(g.contacts[:1], name="h")
    assert h.num_contacts == 1 and h.name == "h" and h.friction_edges == g.friction_edges
