"""Static balance: the notes' worked example in closed form, and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import Contact
from contactmech.errors import InputError
from contactmech.grasp import Grasp
from contactmech.grasp.matrix import grasp_matrix
from contactmech.planning import BalanceMethod, BalanceStatus, static_balance

THETA = math.pi / 6
MU = 0.3


def notes_example(mu: float = MU, theta: float = THETA) -> tuple[Grasp, np.ndarray]:
    """The notes' example: a unit square on its corner r = -(1/2)(1, 1), weight m g = 10."""
    c, s = math.cos(theta), math.sin(theta)
    # R(theta) = [[c, s], [-s, c]] maps the contact frame (tangent x, normal y) into the
    # object frame: the normal is R's second column (s, c).
    grasp = Grasp([Contact([-0.5, -0.5], [s, c], mu=mu)])
    return grasp, -10.0 * np.array([c, s, 0.0])


def closed_form(mu: float = MU, theta: float = THETA) -> dict[str, float]:
    """The worked example solved by hand (KKT), with ``r × f`` torques.

    Eliminating ``w = -(G f + w_ext)`` leaves ``min ½|G f + w_ext|² + ½|f|²`` over the cone
    ``|f_t| <= mu f_n`` of the single contact. Write ``n = (s, c)``, ``t = (c, -s)`` (the
    notes' tangent, R's first column), ``w_ext = -10 (c, s, 0)``. Then ``n · (c, s) =
    sin 2θ``, ``t · (c, s) = cos 2θ``, and about the center ``r × n = (s - c) / 2``,
    ``r × t = (s + c) / 2``.

    Unconstrained, ``(GᵀG + I) f = -Gᵀ w_ext`` gives ``f = (4.397, 2.25)``: ``|f_t| / f_n =
    0.51 > mu``, outside the cone. So the cone's edge ``f = α (1, mu)`` is active (the
    other edge gives a larger value). Along it ``d = (1, mu)``, ``G d = (n + mu t, τ_d)``
    with ``τ_d = ((s - c) + mu (s + c)) / 2``, and ``½|α G d + w_ext|² + ½ α² |d|²`` is least
    at ``α = -(G d · w_ext) / D = 10 (sin 2θ + mu cos 2θ) / D``, ``D = 2 (1 + mu²) + τ_d²``.
    Its value is ``½ |w_ext|² - ½ (G d · w_ext)² / D = 50 - 50 (sin 2θ + mu cos 2θ)² / D``.
    KKT: the multiplier of the edge, ``-(d⊥ · ∇)`` with ``d⊥`` the inward normal
    ``(mu, -1)``, is positive (checked in the test), so this is the optimum.
    At θ = 30°, mu = 0.3: ``f = (4.65964268, 1.39789280)`` in the notes' frame (our tangent
    is ``-t``: ``f_t = -1.39789280``), ``w = (5.11982202, 1.66357747, -0.10200474)``,
    objective 26.32842333.
    """
    c, s = math.cos(theta), math.sin(theta)
    tau_d = ((s - c) + mu * (s + c)) / 2.0
    D = 2.0 * (1.0 + mu * mu) + tau_d**2
    proj = math.sin(2 * theta) + mu * math.cos(2 * theta)
    alpha = 10.0 * proj / D
    f_n, f_t = alpha, mu * alpha
    force = f_n * np.array([s, c]) + f_t * np.array([c, -s])
    torque = -0.5 * force[1] + 0.5 * force[0]
    w = -(np.array([force[0], force[1], torque]) - 10.0 * np.array([c, s, 0.0]))
    return {
        "f_n": f_n,
        "f_t": f_t,
        "w_x": float(w[0]),
        "w_y": float(w[1]),
        "w_tau": float(w[2]),
        "objective": 50.0 - 50.0 * proj**2 / D,
    }


def test_notes_example_matches_the_closed_form() -> None:
    grasp, ext = notes_example()
    r = static_balance(grasp, ext)
    want = closed_form()
    assert r.success and r.status is BalanceStatus.SOLVED
    assert r.method is BalanceMethod.QP
    assert r.forces.shape == (1, 2)
    assert r.forces[0, 0] == pytest.approx(want["f_n"], abs=1e-8)
    assert r.forces[0, 1] == pytest.approx(-want["f_t"], abs=1e-8)  # our tangent is -t
    assert r.wrench == pytest.approx([want["w_x"], want["w_y"], want["w_tau"]], abs=1e-8)
    assert r.objective == pytest.approx(want["objective"], abs=1e-8)
    # the hand-computed numbers (so a change in closed_form cannot hide)
    assert want["objective"] == pytest.approx(26.32842333, abs=1e-8)
    assert r.wrench == pytest.approx([5.11982202, 1.66357747, -0.10200474], abs=1e-8)
    assert r.residual < 1e-9


def test_notes_example_kkt_edge_is_active() -> None:
    """The unconstrained optimum leaves the cone, and the edge's multiplier is positive."""
    grasp, ext = notes_example()
    G = grasp_matrix(grasp)
    free = np.linalg.solve(G.T @ G + np.eye(2), -G.T @ ext)
    assert abs(free[1]) > MU * free[0]
    r = static_balance(grasp, ext)
    f = r.force_vector
    grad = (G.T @ G + np.eye(2)) @ f + G.T @ ext  # gradient of the reduced objective
    edge = np.array([1.0, -MU]) / math.hypot(1.0, MU)  # the active edge: f_t = -mu f_n
    inward = np.array([MU, 1.0])  # mu f_n + f_t >= 0
    assert grad @ edge == pytest.approx(0.0, abs=1e-7)  # stationary along the edge
    lam = (grad @ inward) / (inward @ inward)
    assert grad == pytest.approx(lam * inward, abs=1e-7) and lam > 0  # ∇F = λ ∇g, λ > 0


def test_spatial_embedding_gives_the_same_answer() -> None:
    """The planar example in the plane z = 0 of space: an SOCP with the same optimum."""
    c, s = math.cos(THETA), math.sin(THETA)
    grasp = Grasp([Contact([-0.5, -0.5, 0.0], [s, c, 0.0], mu=MU)])
    ext = -10.0 * np.array([c, s, 0.0, 0.0, 0.0, 0.0])
    r = static_balance(grasp, ext)
    want = closed_form()
    assert r.success and r.method is BalanceMethod.SOCP
    assert r.objective == pytest.approx(want["objective"], abs=1e-7)
    assert r.wrench[[0, 1, 5]] == pytest.approx([want["w_x"], want["w_y"], want["w_tau"]], abs=1e-6)
    assert np.linalg.norm(r.forces[0, 1:]) == pytest.approx(want["f_t"], abs=1e-6)


def test_resting_block_needs_no_wrench() -> None:
    """Two table contacts under the center of mass carry the weight: w -> 0 only if Q_w
    dominates; with Q_f = 0 the robot does nothing at all."""
    grasp = Grasp([Contact([-1, -1], [0, 1], mu=0.5), Contact([1, -1], [0, 1], mu=0.5)])
    r = static_balance(grasp, [0.0, -10.0, 0.0], Q_f=np.zeros((4, 4)))
    assert r.success
    assert r.wrench == pytest.approx(np.zeros(3), abs=1e-6)
    assert r.forces[:, 0] == pytest.approx([5.0, 5.0], abs=1e-6)


def test_zero_and_huge_external_wrenches() -> None:
    """Nothing to balance gives exactly nothing; the answer scales with w_ext (the program
    is homogeneous), also at magnitudes Clarabel could not take unscaled."""
    grasp, ext = notes_example()
    zero = static_balance(grasp, np.zeros(3))
    assert zero.success and zero.objective == 0.0 and not zero.wrench.any()
    base = static_balance(grasp, ext)
    for factor in (1e-120, 1e120):
        r = static_balance(grasp, factor * ext)
        assert r.success, r.message
        assert r.wrench / factor == pytest.approx(base.wrench, rel=1e-7, abs=1e-7)
        assert r.objective / factor**2 == pytest.approx(base.objective, rel=1e-7)


def test_weights_shift_the_load() -> None:
    """A costly robot wrench makes the contacts carry more (Q_w = 100 I)."""
    grasp, ext = notes_example()
    light = static_balance(grasp, ext)
    heavy = static_balance(grasp, ext, Q_w=100 * np.eye(3))
    assert heavy.success
    assert np.linalg.norm(heavy.wrench) < np.linalg.norm(light.wrench)
    assert heavy.forces[0, 0] > light.forces[0, 0]


def test_mixed_models_pad_forces() -> None:
    grasp = Grasp(
        [
            Contact([0, 0, -1], [0, 0, 1], mu=0.5, model="soft", torsion=0.01),
            Contact([1, 0, -1], [0, 0, 1], model="frictionless"),
        ]
    )
    r = static_balance(grasp, [0, 0, -10, 0, 0, 0])
    assert r.success and r.forces.shape == (2, 4)
    assert r.forces[1, 1:] == pytest.approx(np.zeros(3))
    assert r.force_vector.shape == (5,)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"external_wrench": [0.0, float("nan"), 0.0]}, "external_wrench"),
        ({"external_wrench": [0.0, 1.0]}, "external_wrench"),
        ({"external_wrench": [0.0, -1.0, 0.0], "Q_w": np.eye(2)}, "Q_w"),
        ({"external_wrench": [0.0, -1.0, 0.0], "Q_w": -np.eye(3)}, "Q_w"),
        ({"external_wrench": [0.0, -1.0, 0.0], "Q_f": [[1.0, 2.0], [0.0, 1.0]]}, "Q_f"),
    ],
)
def test_bad_input_names_the_field(kwargs: dict, field: str) -> None:
    grasp, _ = notes_example()
    with pytest.raises(InputError, match=field):
        static_balance(grasp, **kwargs)


def test_result_is_frozen_and_keyword_only() -> None:
    grasp, ext = notes_example()
    r = static_balance(grasp, ext)
    with pytest.raises(AttributeError):
        r.objective = 0.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        type(r)(r.forces)  # type: ignore[call-arg]
    assert r.iterations > 0 and r.tolerance > 0 and "solved" == r.to_dict()["status"]


# -- properties ------------------------------------------------------------------------

coord = st.floats(-2.0, 2.0, allow_nan=False)
angle = st.floats(0.0, 2 * math.pi, allow_nan=False)
mus = st.floats(0.0, 1.5, allow_nan=False)


@st.composite
def planar_problems(draw: st.DrawFn) -> tuple[Grasp, np.ndarray]:
    n = draw(st.integers(1, 3))
    contacts = []
    for _ in range(n):
        a = draw(angle)
        contacts.append(
            Contact([draw(coord), draw(coord)], [math.cos(a), math.sin(a)], mu=draw(mus))
        )
    ext = np.array([draw(st.floats(-20, 20)), draw(st.floats(-20, 20)), draw(st.floats(-5, 5))])
    return Grasp(contacts, center=[draw(coord), draw(coord)]), ext


@st.composite
def spatial_problems(draw: st.DrawFn) -> tuple[Grasp, np.ndarray]:
    n = draw(st.integers(1, 3))
    contacts = []
    for _ in range(n):
        normal = np.array([draw(coord), draw(coord), draw(coord)])
        if np.linalg.norm(normal) < 0.1:
            normal = np.array([0.0, 0.0, 1.0])
        contacts.append(Contact([draw(coord) for _ in range(3)], normal, mu=draw(mus)))
    ext = np.array([draw(st.floats(-20, 20)) for _ in range(3)] + [draw(coord) for _ in range(3)])
    return Grasp(contacts), ext


@settings(max_examples=40)
@given(st.one_of(planar_problems(), spatial_problems()))
def test_every_solution_is_in_equilibrium_inside_the_cones(
    problem: tuple[Grasp, np.ndarray],
) -> None:
    grasp, ext = problem
    r = static_balance(grasp, ext)
    assert r.success, r.message
    G = grasp_matrix(grasp)
    assert np.abs(G @ r.force_vector + r.wrench + ext).max() <= 1e-6 * max(1.0, np.abs(ext).max())
    for c, f in zip(grasp.contacts, r.forces, strict=True):
        assert f[0] >= -1e-7
        assert np.linalg.norm(f[1:]) <= c.mu * f[0] + 1e-6
    # never worse than the trivial answer f = 0, w = -w_ext
    assert r.objective <= 0.5 * ext @ ext + 1e-7


@settings(max_examples=25)
@given(planar_problems(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_objective_does_not_increase_with_mu(
    problem: tuple[Grasp, np.ndarray], mu_a: float, mu_b: float
) -> None:
    grasp, ext = problem
    lo, hi = sorted((mu_a, mu_b))
    values = []
    for mu in (lo, hi):
        contacts = [Contact(c.point, c.normal, mu=mu) for c in grasp.contacts]
        r = static_balance(grasp.with_contacts(contacts), ext)
        assert r.success, r.message
        values.append(r.objective)
    assert values[1] <= values[0] + 1e-7 * max(1.0, values[0])


@settings(max_examples=25)
@given(st.one_of(planar_problems(), spatial_problems()), angle, angle, coord, coord, coord)
def test_rigid_motion_of_the_whole_problem_changes_nothing(
    problem: tuple[Grasp, np.ndarray], a: float, b: float, px: float, py: float, pz: float
) -> None:
    """Move contacts, center and external wrench by one rigid motion: the same contact
    forces (contact frames move along), the wrench rotated, the same objective."""
    grasp, ext = problem
    if grasp.dim == 2:
        R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        p = np.array([px, py])
        ext_moved = np.concatenate([R @ ext[:2], ext[2:]])
        rotate = lambda w: np.concatenate([R @ w[:2], w[2:]])  # noqa: E731
    else:
        Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        Rx = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
        R = Rz @ Rx
        p = np.array([px, py, pz])
        ext_moved = np.concatenate([R @ ext[:3], R @ ext[3:]])
        rotate = lambda w: np.concatenate([R @ w[:3], R @ w[3:]])  # noqa: E731
    assert grasp.center is not None
    moved = grasp.with_contacts(
        [c.moved(R, p) for c in grasp.contacts], center=R @ grasp.center + p
    )
    r0 = static_balance(grasp, ext)
    r1 = static_balance(moved, ext_moved)
    assert r0.success and r1.success
    scale = max(1.0, r0.objective)
    assert r1.objective == pytest.approx(r0.objective, abs=1e-6 * scale)
    assert r1.wrench == pytest.approx(rotate(r0.wrench), abs=1e-4 * math.sqrt(scale))
    # the program is strictly convex (Q_f = Q_w = I): the same forces in the moved frames
    assert r1.forces == pytest.approx(r0.forces, abs=1e-4 * math.sqrt(scale))
