"""The compiled Lemke (``lemke_warm_kernel``) against the pure-numpy reference ``lemke_kernel``.

The compiled kernel keeps only the nonbasic columns of the tableau but performs, pivot for
pivot, the reference's arithmetic (see :mod:`contactmech.lcp.lemke_kernels`), so the two must
take the same path: the same status code, the same number of pivots and the same ``z``. They
are compared on many random problems of every kind Lemke's method meets: P-matrices (unique
solution, Cottle-Pang-Stone 1992 Thm. 3.3.7), singular PSD matrices, degenerate integer
problems (ties in the ratio test, where the lexicographic rule decides), Murty's exponential
family, and problems ending on a ray. Warm starts, the ``basis`` of results, the compiled
certificate and ``solve``'s fast input path are tested here as well.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from contactmech import lcp
from contactmech.errors import InputError
from contactmech.lcp import LCPStatus
from contactmech.lcp.certificate import certificate_kernel, projection_error, residuals
from contactmech.lcp.lemke_kernels import lemke_warm_kernel, warm_start
from contactmech.lcp.result import CODE_RAY, CODE_SOLVED, LCPAlgorithm, LCPResult, new_result

DATA = Path(__file__).resolve().parent.parent / "data" / "lcp"
NO_GUESS = np.zeros(0, dtype=np.bool_)

Problem = tuple[np.ndarray, np.ndarray]


def p_matrix(rng: np.random.Generator, n: int) -> Problem:
    B = rng.normal(size=(n, n))
    return np.diag(rng.uniform(0.1, 2.0, n)) + B - B.T, rng.normal(size=n)


def psd(rng: np.random.Generator, n: int) -> Problem:
    A = rng.normal(size=(n, max(1, n // 2)))  # rank n/2: singular PSD
    return A @ A.T, rng.normal(size=n)


def degenerate(rng: np.random.Generator, n: int) -> Problem:
    # small integers: many exact ties in the ratio test
    return rng.integers(-2, 3, (n, n)).astype(float), rng.integers(-2, 2, n).astype(float)


def ray(rng: np.random.Generator, n: int) -> Problem:
    # M = -(A A^T) - I: w = M z + q <= q for z >= 0, so q with a negative entry is infeasible
    A = rng.normal(size=(n, n))
    return -(A @ A.T) - np.eye(n), rng.normal(size=n) - 1.0


def general(rng: np.random.Generator, n: int) -> Problem:
    return rng.normal(size=(n, n)), rng.normal(size=n)


KINDS: dict[str, Callable[[np.random.Generator, int], Problem]] = {
    "p_matrix": p_matrix,
    "psd": psd,
    "degenerate": degenerate,
    "ray": ray,
    "general": general,
}


def compare(M: np.ndarray, q: np.ndarray, d: np.ndarray | None = None, limit: int = 10_000) -> int:
    """Assert compiled == reference on ``LCP(M, q)``; return the code."""
    n = q.shape[0]
    d = np.ones(n) if d is None else d
    z_ref, code_ref, piv_ref = lcp.lemke_kernel(M, q, d, limit)
    z, code, pivots, basis = lemke_warm_kernel(M, q, d, limit, np.zeros(n, dtype=np.bool_))
    assert (code, pivots) == (code_ref, piv_ref)
    scale = max(1.0, float(np.abs(z_ref).max())) if n else 1.0
    np.testing.assert_allclose(z, z_ref, rtol=0.0, atol=1e-12 * scale)
    assert basis.dtype == np.bool_ and basis.shape == (n,)
    assert not np.any(z[~basis])  # nonbasic z are zero
    return int(code)


@pytest.mark.parametrize("kind", list(KINDS))
def test_compiled_takes_the_reference_path(kind: str) -> None:
    rng = np.random.default_rng(list(KINDS).index(kind))
    codes = []
    for trial in range(150):
        n = 1 + trial % 24
        codes.append(compare(*KINDS[kind](rng, n)))
    if kind == "p_matrix":
        assert set(codes) == {CODE_SOLVED}
    if kind == "ray":
        assert codes.count(CODE_RAY) > 100  # the infeasible ones end on a ray


def test_compiled_on_murty_needs_two_to_the_n_pivots() -> None:
    for n in range(1, 11):
        p = lcp.murty_problem(n)
        assert compare(p.M, p.q) == CODE_SOLVED
        assert lemke_warm_kernel(p.M, p.q, np.ones(n), 10_000, np.zeros(n, np.bool_))[2] == 2**n


def test_compiled_on_the_pivot_limit_and_covering_vectors() -> None:
    p = lcp.murty_problem(6)
    compare(p.M, p.q, limit=10)
    compare(p.M, p.q, d=np.array([1e3, 1e3, 1e3, 1e3, 1e3, 1.0]))
    rng = np.random.default_rng(11)
    for _ in range(30):
        M, q = degenerate(rng, 8)
        compare(M, q, d=rng.uniform(0.1, 1.0, 8))


@pytest.mark.parametrize("path", sorted(DATA.glob("*.dat")), ids=lambda p: p.stem)
def test_compiled_on_the_siconos_files(path: Path) -> None:
    p = lcp.read_siconos(path)
    compare(np.ascontiguousarray(p.M), np.ascontiguousarray(p.q))


@st.composite
def problems(draw: st.DrawFn) -> Problem:
    n = draw(st.integers(1, 7))
    small = st.integers(-3, 3).map(float)
    real = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)
    elements = draw(st.sampled_from([small, real]))
    M = draw(hnp.arrays(np.float64, (n, n), elements=elements))
    q = draw(hnp.arrays(np.float64, (n,), elements=elements))
    return M, q


@settings(max_examples=300, deadline=None)
@given(problem=problems())
def test_every_compiled_answer_is_complementary(problem: Problem) -> None:
    # Whatever M: a "solved" answer satisfies z >= 0, w >= 0, z.w = 0 (to rounding), and the
    # compiled kernel agrees with the reference on the code, the pivots and z.
    M, q = problem
    code = compare(M, q)
    z = lemke_warm_kernel(M, q, np.ones(q.shape[0]), 10_000, np.zeros(q.shape[0], np.bool_))[0]
    if code == CODE_SOLVED:
        _, rho = lcp.lcp_residual(M, q, z)
        assert rho <= 1e-9
        r = lcp.solve(M, q, "lemke")
        assert r.success and r.iterations == lcp.lemke_kernel(M, q, np.ones(len(q)), 10_000)[2]


@settings(max_examples=100, deadline=None)
@given(problem=problems(), z=hnp.arrays(np.float64, 7, elements=st.floats(-5.0, 5.0)))
def test_compiled_certificate_equals_the_reference(problem: Problem, z: np.ndarray) -> None:
    M, q = problem
    z = z[: q.shape[0]].copy()
    w = np.empty_like(q)
    r, rho, proj = certificate_kernel(M, q, z, w)
    np.testing.assert_allclose(w, M @ z + q, rtol=1e-14, atol=1e-13)
    r_ref, rho_ref = residuals(M, q, z, M @ z + q)
    assert r == pytest.approx(r_ref, rel=1e-12, abs=1e-12)
    assert rho == pytest.approx(rho_ref, rel=1e-12, abs=1e-12)
    assert proj == pytest.approx(projection_error(q, z, M @ z + q), rel=1e-12, abs=1e-12)


# ---------------------------------------------------------------- warm start and basis


def test_warm_start_from_the_answer_takes_no_pivot() -> None:
    rng = np.random.default_rng(3)
    for n in (1, 4, 12, 30):
        M, q = p_matrix(rng, n)
        q[0] = -1.0  # not trivially z = 0
        first = lcp.solve(M, q)
        again = lcp.solve(M, q, basis=first.basis)
        assert again.success and again.iterations == 0
        assert "warm start" in again.message
        np.testing.assert_allclose(again.z, first.z, atol=1e-10 * max(1.0, np.abs(first.z).max()))
        np.testing.assert_array_equal(again.basis, first.basis)


def test_wrong_warm_basis_falls_back_to_pivoting() -> None:
    # M2 = [[2, 1], [1, 2]], q = (-5, -6): the answer has both z basic. The guess {z_0}
    # gives z_0 = 2.5, w_1 = -3.5 < 0: rejected, Lemke runs (3 pivots) and says so.
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-5.0, -6.0])
    r = lcp.solve(M, q, "lemke", basis=np.array([True, False]))
    assert r.success and r.iterations == 3 and "after the given basis failed" in r.message
    np.testing.assert_allclose(r.z, [4 / 3, 7 / 3])
    # all False is no guess at all: the plain message
    r = lcp.solve(M, q, "lemke", basis=np.zeros(2, dtype=bool))
    assert r.message == "Lemke's method (covering vector e) solved the LCP (3 pivots)"


def test_singular_warm_basis_is_skipped() -> None:
    M = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    q = np.array([-1.0, -1.0, -1.0])
    z = np.empty(3)
    assert not warm_start(M, q, np.array([True, True, False]), z)  # M_BB singular
    r = lcp.solve(M, q, basis=np.array([True, True, True]))
    assert r.success and r.iterations > 0
    assert lcp.lcp_residual(M, q, np.asarray(r.z))[1] <= 1e-12


def test_warm_start_check_is_tight() -> None:
    # z_B from the basis {z_0} is 1, and w_1 = -1e-6: a tiny violation is still a rejection.
    M = np.eye(2)
    q = np.array([-1.0, -1e-6])
    z = np.empty(2)
    assert not warm_start(M, q, np.array([True, False]), z)
    assert warm_start(M, np.array([-1.0, 0.0]), np.array([True, False]), z)
    np.testing.assert_array_equal(z, [1.0, 0.0])


def test_basis_of_other_methods_is_the_support_of_z() -> None:
    M = np.diag([1.0, 2.0, 3.0])
    q = np.array([-1.0, 1.0, -3.0])
    for method in ("pgs", "enumerate", "lemke", "auto"):
        r = lcp.solve(M, q, method)
        np.testing.assert_array_equal(r.basis, [True, False, True])
        assert not r.basis.flags.writeable
    trivial = lcp.solve(M, np.ones(3))
    assert trivial.method == "trivial" and not trivial.basis.any()
    assert lcp.solve(M, q).as_dict()["basis"] == [True, False, True]


@pytest.mark.parametrize(
    ("basis", "method", "reason"),
    [
        (np.array([1, 0]), "lemke", "boolean array"),
        (np.array([True, False, True]), "auto", "shape (2,)"),
        ([[True, False]], "auto", "shape (2,)"),
        ("yes", "lemke", "boolean array"),
        (np.array([True, False]), "pgs", "warm start of methods lemke and auto"),
        (np.array([True, False]), "enumerate", "warm start of methods lemke and auto"),
    ],
)
def test_bad_basis_raises_input_error(basis: object, method: str, reason: str) -> None:
    with pytest.raises(InputError) as info:
        lcp.solve([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0], method, basis=basis)
    assert info.value.field == "basis" and reason in str(info.value)


def test_list_and_read_only_basis_are_accepted() -> None:
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-5.0, -6.0])
    first = lcp.solve(M, q)
    assert not first.basis.flags.writeable
    for basis in (first.basis, first.basis.tolist()):
        assert lcp.solve(M, q, basis=basis).iterations == 0


# ---------------------------------------------------------------- the fast input path


def test_fast_and_slow_input_paths_agree() -> None:
    rng = np.random.default_rng(9)
    M, q = p_matrix(rng, 6)
    ref = lcp.solve(M, q)
    read_only_M, read_only_q = M.copy(), q.copy()
    read_only_M.setflags(write=False)
    read_only_q.setflags(write=False)
    for args in (
        (M.tolist(), q.tolist()),
        (np.asfortranarray(M), q),
        (read_only_M, read_only_q),
        (np.repeat(M, 2, axis=1)[:, ::2], np.repeat(q, 2)[::2]),  # strided views
    ):
        r = lcp.solve(*args)
        assert r.success and r.iterations == ref.iterations
        np.testing.assert_array_equal(r.z, ref.z)
    assert M.flags.writeable and q.flags.writeable  # the caller's arrays are left alone


@pytest.mark.parametrize("method", ["lemke", "auto", "pgs", "enumerate"])
def test_non_finite_arrays_are_refused_on_the_fast_path(method: str) -> None:
    M = np.eye(2)
    q = -np.ones(2)
    bad_M = M.copy()
    bad_M[1, 0] = np.nan
    bad_q = q.copy()
    bad_q[0] = -np.inf
    for args, field in (((bad_M, q), "M"), ((M, bad_q), "q")):
        with pytest.raises(InputError) as info:
            lcp.solve(*args, method)
        assert info.value.field == field and "finite" in str(info.value)


def test_new_result_equals_the_dataclass_constructor() -> None:
    z = np.array([1.0, 0.0])
    w = np.array([0.0, 2.0])
    basis = np.array([True, False])
    fields = {
        "z": z,
        "w": w,
        "status": LCPStatus.SOLVED,
        "message": "m",
        "iterations": 3,
        "residual": 0.0,
        "relative_residual": 0.0,
        "projection_error": 0.0,
        "tolerance": 1e-9,
        "method": LCPAlgorithm.LEMKE,
        "basis": basis,
    }
    fast = new_result(*fields.values())
    slow = LCPResult(**fields)
    assert type(fast) is LCPResult and vars(fast).keys() == vars(slow).keys()
    assert fast.as_dict() == slow.as_dict()
    with pytest.raises(AttributeError):
        fast.success = False  # type: ignore[misc]


@numba.njit(cache=True)  # cached like the library's kernels: compiling it costs about 4 s
def _solve_inside_compiled_code(M: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, int, int]:
    n = q.shape[0]
    _, code, pivots, basis = lemke_warm_kernel(M, q, np.ones(n), 100, np.zeros(n, np.bool_))
    z2, code2, pivots2, _ = lemke_warm_kernel(M, q, np.ones(n), 100, basis)
    return z2, code + code2, pivots + 10 * pivots2


def test_lemke_compiled_is_callable_from_compiled_code() -> None:
    # the simulator calls it from its compiled time-stepping loop, warm-starting each step
    z, code, pivots = _solve_inside_compiled_code(
        np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0])
    )
    assert code == 0 and pivots == 3  # 3 pivots, then 0 from the warm start
    np.testing.assert_allclose(z, [4 / 3, 7 / 3])
