"""Contacts, contact frames and contact Jacobians (notes §2.1, errata §2.1).

Independent references used here:
* the planar frame convention of the project brief: columns ``(n, t)`` with
  ``t = z x n = (-n_y, n_x)``;
* the wrench of a force ``F`` applied at ``p`` about ``c``: ``(F, (p - c) x F)`` (Murray, Li &
  Sastry 1994, §5.2), and the velocity of the material point at ``p`` of a body with twist
  ``(v, omega)`` about ``c``: ``v + omega x (p - c)`` (ibid., §2.3).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import Contact, ContactModel, InputError
from contactmech.contact import contact_frame, planar_jacobian

FINITE = st.floats(-5.0, 5.0, allow_nan=False, allow_infinity=False)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"point": [np.nan, 0.0], "normal": [1.0, 0.0]}, "point"),
        ({"point": [0.0, np.inf], "normal": [1.0, 0.0]}, "point"),
        ({"point": [0.0, 0.0], "normal": [np.nan, 1.0]}, "normal"),
        ({"point": [0.0, 0.0, 0.0], "normal": [-np.inf, 0.0, 1.0]}, "normal"),
        ({"point": [0.0, 0.0], "normal": [0.0, 0.0]}, "normal"),
        ({"point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1e-14]}, "normal"),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "mu": -0.1}, "mu"),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "mu": np.nan}, "mu"),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "mu": np.inf}, "mu"),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "mu": "lots"}, "mu"),
        ({"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0]}, "normal"),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0, 0.0]}, "normal"),
        ({"point": [0.0, 0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0, 0.0]}, "point"),
        ({"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0], "model": "soft"}, "torsion"),
        (
            {"point": [0.0, 0.0], "normal": [1.0, 0.0], "model": "soft", "torsion": 0.1},
            "model",
        ),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "model": "sticky"}, "model"),
        (
            {"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0], "tangent": [2.0, 0.0, 0.0]},
            "tangent",
        ),
        ({"point": [0.0, 0.0], "normal": [1.0, 0.0], "tangent": [0.0, 1.0]}, "tangent"),
    ],
)
def test_invalid_contacts_raise_input_error_naming_the_field(kwargs, field):
    with pytest.raises(InputError) as info:
        Contact(where="grasp 'g', contact 3", **kwargs)
    assert info.value.field == field
    text = str(info.value)
    assert f"field '{field}'" in text
    assert text.startswith("grasp 'g', contact 3: ")


def test_input_error_is_a_value_error():
    with pytest.raises(ValueError):
        Contact(point=[0.0, 0.0], normal=[0.0, 0.0])


def test_model_accepts_enum_and_names():
    c1 = Contact([0, 0, 0], [0, 0, 1], mu=0.5, model=ContactModel.SOFT, torsion=0.1)
    c2 = Contact([0, 0, 0], [0, 0, 1], mu=0.5, model="SOFT", torsion=0.1)
    assert c1.model is ContactModel.SOFT and c2.model is ContactModel.SOFT
    assert Contact([0, 0], [1, 0]).model is ContactModel.HARD


@pytest.mark.parametrize(
    ("normal", "expected", "length"),
    [
        ([3.0, 4.0], [0.6, 0.8], 5.0),
        ([0.0, -2.0, 0.0], [0.0, -1.0, 0.0], 2.0),
        ([1e-6, 0.0], [1.0, 0.0], 1e-6),
    ],
)
def test_normals_are_normalised(normal, expected, length):
    c = Contact(point=np.zeros(len(normal)), normal=normal, mu=0.3)
    np.testing.assert_allclose(c.normal, expected, atol=1e-15)
    assert c.normal_length == pytest.approx(length)


def test_contact_arrays_are_read_only():
    c = Contact([1.0, 2.0], [0.0, 1.0], mu=0.2)
    with pytest.raises(ValueError):
        c.point[0] = 5.0


# --------------------------------------------------------------------------- frames


@given(st.floats(0.0, 2 * np.pi))
def test_planar_frame_is_n_then_z_cross_n(angle):
    n = np.array([np.cos(angle), np.sin(angle)])
    frame = contact_frame(n)
    np.testing.assert_allclose(frame[:, 0], n, atol=1e-15)
    np.testing.assert_allclose(frame[:, 1], [-n[1], n[0]], atol=1e-15)
    assert np.linalg.det(frame) == pytest.approx(1.0)


@settings(max_examples=100)
@given(st.tuples(FINITE, FINITE, FINITE).filter(lambda v: np.linalg.norm(v) > 1e-3))
def test_spatial_frame_is_right_handed_and_orthonormal(v):
    c = Contact(point=[0.0, 0.0, 0.0], normal=list(v), mu=0.5)
    frame = c.frame()
    np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(frame[:, 0], unit(np.array(v)), atol=1e-12)


def test_spatial_tangent_given_by_the_contact_is_projected_and_used():
    c = Contact([0, 0, 0], [0, 0, 1], mu=0.5, tangent=[1.0, 1.0, 5.0])
    frame = c.frame()
    np.testing.assert_allclose(frame[:, 1], [2**-0.5, 2**-0.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(frame[:, 2], [-(2**-0.5), 2**-0.5, 0.0], atol=1e-15)


# --------------------------------------------------------------------------- Jacobians


@pytest.mark.parametrize(
    ("point", "normal", "model", "shape"),
    [
        ([0, 0], [1, 0], "hard", (3, 2)),
        ([0, 0], [1, 0], "frictionless", (3, 1)),
        ([0, 0, 0], [1, 0, 0], "hard", (6, 3)),
        ([0, 0, 0], [1, 0, 0], "soft", (6, 4)),
        ([0, 0, 0], [1, 0, 0], "frictionless", (6, 1)),
    ],
)
def test_jacobian_shapes(point, normal, model, shape):
    c = Contact(point, normal, mu=0.5, model=model, torsion=0.1 if model == "soft" else 0.0)
    assert c.jacobian().shape == shape
    assert c.num_components == shape[1]


def test_planar_jacobian_by_hand():
    """p = (1, 2), n = (0, -1), c = (0, 0): t = (1, 0); r x n = -1, r x t = -2."""
    expected = np.array([[0.0, 1.0], [-1.0, 0.0], [-1.0, -2.0]])
    np.testing.assert_allclose(
        planar_jacobian(np.array([1.0, 2.0]), np.array([0, -1.0]), np.zeros(2)), expected
    )
    c = Contact([2.0, 3.0], [0, -1], mu=0.5)
    np.testing.assert_allclose(c.jacobian(center=[1.0, 1.0]), expected)


def test_spatial_jacobian_by_hand():
    """p = (0, 0, 1), n = (0, 0, -1). Tangent rule: t1 = n x e_x = (0, -1, 0),
    t2 = n x t1 = (-1, 0, 0). Moments r x a with r = (0, 0, 1): (0,0,0), (1,0,0), (0,-1,0);
    the soft column is (0, n)."""
    c = Contact([0, 0, 1], [0, 0, -1], mu=0.5, model="soft", torsion=0.1)
    expected = np.array(
        [
            [0, 0, -1, 0],
            [0, -1, 0, 0],
            [-1, 0, 0, 0],
            [0, 1, 0, 0],
            [0, 0, -1, 0],
            [0, 0, 0, -1],
        ],
        dtype=float,
    )
    np.testing.assert_allclose(c.jacobian(), expected, atol=1e-15)
    hard = Contact([0, 0, 1], [0, 0, -1], mu=0.5)
    np.testing.assert_allclose(hard.jacobian(), expected[:, :3], atol=1e-15)
    ice = Contact([0, 0, 1], [0, 0, -1], model="frictionless")
    np.testing.assert_allclose(ice.jacobian(), expected[:, :1], atol=1e-15)


@st.composite
def contacts_forces_twists(draw):
    dim = draw(st.sampled_from([2, 3]))
    models = ["frictionless", "hard"] + (["soft"] if dim == 3 else [])
    model = draw(st.sampled_from(models))
    point = np.array(draw(st.lists(FINITE, min_size=dim, max_size=dim)))
    normal = np.array(draw(st.lists(FINITE, min_size=dim, max_size=dim)))
    if np.linalg.norm(normal) < 1e-2:
        normal = np.eye(dim)[0]
    center = np.array(draw(st.lists(FINITE, min_size=dim, max_size=dim)))
    c = Contact(point, normal, mu=0.5, model=model, torsion=0.2 if model == "soft" else 0.0)
    f = np.array(draw(st.lists(FINITE, min_size=c.num_components, max_size=c.num_components)))
    w_dim = 3 if dim == 2 else 6
    v = np.array(draw(st.lists(FINITE, min_size=w_dim, max_size=w_dim)))
    return c, center, f, v


def independent_wrench(c: Contact, center: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(F, r x F) with F = frame-columns weighted by the force components, plus torsion."""
    r = c.point - center
    frame = c.frame()
    k = min(len(f), c.dim)
    force = frame[:, :k] @ f[:k]
    if c.dim == 2:
        return np.array([force[0], force[1], r[0] * force[1] - r[1] * force[0]])
    moment = np.cross(r, force)
    if c.model is ContactModel.SOFT:
        moment = moment + f[3] * c.normal
    return np.concatenate([force, moment])


def independent_contact_velocity(c: Contact, center: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Velocity v + omega x r of the material point, in the contact frame (+ spin about n)."""
    r = c.point - center
    if c.dim == 2:
        vel = v[:2] + v[2] * np.array([-r[1], r[0]])
        comps = c.frame().T @ vel
        return comps[: c.num_components]
    vel = v[:3] + np.cross(v[3:], r)
    comps = c.frame().T @ vel
    if c.model is ContactModel.FRICTIONLESS:
        return comps[:1]
    if c.model is ContactModel.HARD:
        return comps
    return np.append(comps, v[3:] @ c.normal)


@settings(max_examples=150)
@given(contacts_forces_twists())
def test_jacobian_maps_force_to_wrench(data):
    c, center, f, _ = data
    np.testing.assert_allclose(c.jacobian(center) @ f, independent_wrench(c, center, f), atol=1e-11)


@settings(max_examples=150)
@given(contacts_forces_twists())
def test_jacobian_transpose_is_material_point_velocity(data):
    c, center, _, v = data
    np.testing.assert_allclose(
        c.contact_velocity(v, center), independent_contact_velocity(c, center, v), atol=1e-11
    )


@settings(max_examples=150)
@given(contacts_forces_twists())
def test_power_duality(data):
    """w . v = f_c . v_c with w and v_c computed independently of each other."""
    c, center, f, v = data
    w = independent_wrench(c, center, f)
    v_c = c.contact_velocity(v, center)
    assert float(w @ v) == pytest.approx(
        float(f @ v_c), abs=1e-9 * (1 + np.abs(w).sum() * np.abs(v).sum())
    )


def test_moved_contact_rotates_tangent_and_keeps_parameters():
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    c = Contact([1, 0, 0], [-1, 0, 0], mu=0.4, model="soft", torsion=0.3, where="x")
    m = c.moved(rot, [0.0, 0.0, 2.0])
    np.testing.assert_allclose(m.point, [0, 1, 2], atol=1e-15)
    np.testing.assert_allclose(m.normal, [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(m.frame(), rot @ c.frame(), atol=1e-15)
    assert (m.mu, m.torsion, m.model, m.where) == (0.4, 0.3, ContactModel.SOFT, "x")


def test_moved_planar_contact():
    theta = 0.7
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    c = Contact([1, 2], [0, 1], mu=0.4)
    m = c.moved(rot, [3.0, -1.0])
    np.testing.assert_allclose(m.point, rot @ [1, 2] + [3, -1], atol=1e-14)
    np.testing.assert_allclose(m.frame(), rot @ c.frame(), atol=1e-14)
