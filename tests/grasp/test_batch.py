"""Batched closure: the same verdicts and ``d*`` as contactmech.grasp.closure, grasp by grasp.

The reference is contactmech.grasp.closure itself: ``force_closure(Grasp(...))`` /
``form_closure(...)``, which solve LP2 / LP1 with HiGHS. The batch solves them with a compiled dense
simplex, so any disagreement beyond the LP tolerance is a defect. Verdicts are compared on every
grasp whose ``d*`` is not within ``NEAR`` of the threshold; ``d*`` on every grasp.

Also: the compiled kernel against its interpreted reference (``py_func``) on every input
shape it is compiled for, chunking, input errors naming the array and index, the progress
bar, and hypothesis properties (permutation of contacts, rigid motion, scale, monotonicity
in mu).
"""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import contactmech as cm
from contactmech.grasp import batch as batch_module
from contactmech.grasp import batch_kernels

D_TOL = 1e-9  # |d*_batch - d*_HiGHS|: HiGHS runs with 1e-10 feasibility tolerances
NEAR = 1e-6  # d* in (0, NEAR) may legitimately flip between two LP solvers
SEEDS = st.integers(0, 2**32 - 1)


def random_arrays(rng, batch, n, dim, spread=0.6, mu=(0.05, 1.2)):
    """Contacts on the unit circle/sphere, normals roughly inward (about half closed)."""
    p = rng.normal(size=(batch, n, dim))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    normals = -p + spread * rng.normal(size=(batch, n, dim))
    return p, normals, rng.uniform(*mu, size=(batch, n)), rng.uniform(0.02, 0.3, size=(batch, n))


def reference(
    points, normals, mu, model="hard", torsion=None, edges=8, test="force", tolerances=None
):
    """contactmech.grasp.closure, one grasp at a time: arrays closed, d_star, rank, status codes."""
    out = []
    for b in range(points.shape[0]):
        contacts = [
            cm.Contact(
                points[b, i],
                normals[b, i],
                mu=float(mu[b, i]),
                model=model,
                torsion=0.0 if torsion is None else float(torsion[b, i]),
            )
            for i in range(points.shape[1])
        ]
        grasp = cm.Grasp(contacts, friction_edges=edges)
        tol = cm.DEFAULT_TOLERANCES if tolerances is None else tolerances
        r = cm.force_closure(grasp, tolerances=tol) if test == "force" else cm.form_closure(grasp)
        out.append((r.closed, r.d_star, r.rank, cm.BATCH_STATUSES.index(r.status)))
    closed, d, rank, status = (np.array(col) for col in zip(*out))
    return closed, d, rank, status


def assert_same(result, ref, min_closed=0.0):
    """Verdict, status and rank equal away from the threshold; d* equal everywhere."""
    closed, d, rank, status = ref
    np.testing.assert_allclose(result.d_star, d, rtol=0, atol=D_TOL)
    clear = ~((d > 1e-11) & (d < NEAR))
    assert clear.mean() > 0.95  # the comparison below covers (almost) every grasp
    np.testing.assert_array_equal(result.closed[clear], closed[clear])
    np.testing.assert_array_equal(result.status[clear], status[clear])
    np.testing.assert_array_equal(result.rank, rank)
    assert closed.mean() >= min_closed


@pytest.mark.parametrize(
    ("dim", "n", "model", "batch"),
    [(2, 3, "hard", 700), (2, 4, "frictionless", 300), (3, 4, "hard", 600), (3, 4, "soft", 500)],
)
def test_force_closure_agrees_with_the_single_grasp_test(dim, n, model, batch):
    """Random grasps: ``force_closure_batch`` equals ``force_closure`` grasp by grasp."""
    rng = np.random.default_rng(7 + dim + n)
    p, nrm, mu, tor = random_arrays(rng, batch, n, dim)
    torsion = tor if model == "soft" else None
    result = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    assert_same(result, reference(p, nrm, mu, model, torsion), min_closed=0.1)
    assert result.test == "force" and result.required_rank == (3 if dim == 2 else 6)
    assert not result.d_star.flags.writeable


@pytest.mark.parametrize(("dim", "n", "batch"), [(2, 4, 400), (3, 7, 200), (3, 12, 200)])
def test_form_closure_agrees_with_the_single_grasp_test(dim, n, batch):
    rng = np.random.default_rng(11 * dim + n)
    p, nrm, mu, _ = random_arrays(rng, batch, n, dim, spread=0.3)
    result = cm.form_closure_batch(p, nrm)
    assert_same(result, reference(p, nrm, mu, test="form"), min_closed=0.005)
    assert result.test == "form"


def degenerate_arrays(rng, dim, batch=40, n=4):
    """Families of degenerate grasps: each block of ``batch`` rows is one family."""
    blocks = []
    p, nrm, mu, tor = random_arrays(rng, batch, n, dim)
    same = p.copy()
    same[:] = p[:, :1, :]  # all contacts at one point
    blocks.append((same, nrm, mu, tor))
    pair = p.copy()
    pair[:, 1] = pair[:, 0]  # two coincident contacts
    blocks.append((pair, nrm, mu, tor))
    twins = p.copy()
    twin_normals = nrm.copy()
    twins[:, 1], twin_normals[:, 1] = twins[:, 0], twin_normals[:, 0]  # a duplicated contact
    blocks.append((twins, twin_normals, mu, tor))
    parallel = np.repeat(nrm[:, :1, :], n, axis=1)  # every normal the same
    blocks.append((p, parallel, mu, tor))
    antiparallel = np.repeat(nrm[:, :1, :], n, axis=1)
    antiparallel[:, 1::2] *= -1.0  # opposite normals, arbitrary points
    blocks.append((p, antiparallel, mu, tor))
    blocks.append((p, nrm, np.zeros_like(mu), tor))  # mu = 0
    some_zero = np.where(rng.random(mu.shape) < 0.5, 0.0, mu)
    blocks.append((p, nrm, some_zero, tor))
    blocks.append((p, nrm, np.full_like(mu, 1e-10), tor))  # below tolerances.friction
    line = np.zeros_like(p)  # points on the x axis, normals through it: rank-deficient G
    line[..., 0] = rng.uniform(-1, 1, size=(batch, n))
    through = np.zeros_like(p)
    through[..., 1:] = -rng.normal(size=(batch, n, dim - 1))
    blocks.append((line, through, mu, tor))
    blocks.append((np.zeros_like(p), nrm, mu, tor))  # every contact at the origin
    return tuple(np.concatenate(parts) for parts in zip(*blocks))


@pytest.mark.parametrize(
    ("dim", "model"), [(2, "hard"), (2, "frictionless"), (3, "hard"), (3, "soft")]
)
def test_degenerate_grasps_agree_with_the_single_grasp_tests(dim, model):
    """Coincident contacts, parallel normals, mu = 0, rank-deficient G: same status."""
    rng = np.random.default_rng(3 + dim)
    p, nrm, mu, tor = degenerate_arrays(rng, dim)
    torsion = tor if model == "soft" else None
    result = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    ref = reference(p, nrm, mu, model, torsion)
    assert_same(result, ref)
    assert (ref[3] == 1).sum() >= 40  # the families do produce rank-deficient grasps
    if dim == 3 and model == "soft":
        form = cm.form_closure_batch(p, nrm)
        assert_same(form, reference(p, nrm, mu, test="form"))


@pytest.mark.parametrize(("dim", "model"), [(2, "hard"), (3, "hard"), (3, "soft")])
def test_lattice_grasps_agree_with_the_single_grasp_tests(dim, model):
    """Points on the integer lattice, axis-aligned normals, mu in {0, 0.5, 1, 1e3}: highly
    degenerate LPs (many ties in every ratio test), the case that makes a simplex cycle."""
    rng = np.random.default_rng(dim)
    batch, n = 120, int(rng.integers(3, 7))
    axes = np.vstack([np.eye(dim), -np.eye(dim)])
    p = rng.integers(-1, 2, size=(batch, n, dim)).astype(float)
    nrm = axes[rng.integers(0, 2 * dim, size=(batch, n))]
    mu = rng.choice([0.0, 0.5, 1.0, 1e3], size=(batch, n))
    torsion = rng.choice([0.5, 1.0, 1e-12], size=(batch, n)) if model == "soft" else None
    result = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    assert_same(result, reference(p, nrm, mu, model, torsion), min_closed=0.02)


def test_unverified_simplex_answers_fall_back_to_the_single_grasp_test():
    """Cones a million times wider than long (mu = 1e6, above the default friction_cap, so
    the cap is raised) defeat the simplex's re-check on some grasps; those get closure's
    answer (method "lp"), so every verdict still matches."""
    rng = np.random.default_rng(0)
    p, nrm, _, _ = random_arrays(rng, 50, 4, 3, spread=0.5)
    mu = np.full((50, 4), 1e6)
    wide = cm.Tolerances(friction_cap=1e6)
    result = cm.force_closure_batch(p, nrm, mu, tolerances=wide)
    methods = [cm.BATCH_METHODS[k] for k in result.method]
    assert "lp" in methods and "simplex" in methods
    ref = reference(p, nrm, mu, tolerances=wide)
    solved = ref[3] != cm.BATCH_STATUSES.index(cm.ClosureStatus.SOLVER_FAILED)
    np.testing.assert_array_equal(result.closed[solved], ref[0][solved])
    np.testing.assert_allclose(result.d_star[solved], ref[1][solved], rtol=0, atol=D_TOL)


def test_pinch_closed_form():
    """Two opposed hard fingers, mu = 0.5: d* = 0.5 (generator weights 0.5 each, total N = 2;
    the value contactmech.grasp.closure documents); tilt the line of the fingers beyond atan(mu) and
    it opens."""
    points = np.array([[[-1.0, 0.0], [1.0, 0.0]], [[-1.0, 0.0], [1.0, 1.5]]])
    normals = np.array([[[1.0, 0.0], [-1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]]])
    r = cm.force_closure_batch(points, normals, 0.5)
    assert r.closed.tolist() == [True, False]
    assert r.d_star[0] == pytest.approx(0.5, abs=1e-12)
    assert r.statuses() == [cm.ClosureStatus.CLOSED, cm.ClosureStatus.NO_INTERNAL_FORCE]
    assert r.counts()[cm.ClosureStatus.CLOSED] == 1 and len(r) == 2


def test_status_codes_map_to_closure_status():
    assert [s.value for s in cm.BATCH_STATUSES] == [
        "closed",
        "rank_deficient",
        "no_internal_force",
        "solver_failed",
    ]
    assert cm.BATCH_STATUSES[batch_kernels.CLOSED] is cm.ClosureStatus.CLOSED
    assert cm.BATCH_STATUSES[batch_kernels.RANK_DEFICIENT] is cm.ClosureStatus.RANK_DEFICIENT
    assert cm.BATCH_STATUSES[batch_kernels.NO_INTERNAL_FORCE] is cm.ClosureStatus.NO_INTERNAL_FORCE
    assert cm.BATCH_STATUSES[batch_kernels.SOLVER_FAILED] is cm.ClosureStatus.SOLVER_FAILED


# --- compiled kernel vs its interpreted reference ------------------------------------------


@pytest.fixture
def interpreted(monkeypatch):
    """Run the kernel and every helper it calls in the interpreter (``py_func``)."""
    for name in ("_singular_values", "_pivot", "_max_min_weight", "_wrench_column"):
        monkeypatch.setattr(batch_kernels, name, getattr(batch_kernels, name).py_func)
    monkeypatch.setattr(batch_kernels, "closure_kernel", batch_kernels.closure_kernel.py_func)


@pytest.mark.parametrize(
    ("dim", "n", "model"),
    [
        (2, 3, "hard"),
        (2, 4, "frictionless"),
        (3, 4, "hard"),
        (3, 3, "soft"),
        (3, 7, "frictionless"),
    ],
)
def test_compiled_kernel_equals_reference_path(dim, n, model, request):
    rng = np.random.default_rng(dim * 10 + n)
    p, nrm, mu, tor = random_arrays(rng, 25, n, dim)
    p[:3] = 0.0  # degenerate rows too
    mu[3:6] = 0.0
    torsion = tor if model == "soft" else None
    compiled = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    request.getfixturevalue("interpreted")
    slow = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    np.testing.assert_array_equal(compiled.status, slow.status)
    np.testing.assert_array_equal(compiled.rank, slow.rank)
    np.testing.assert_array_equal(compiled.iterations, slow.iterations)
    np.testing.assert_allclose(compiled.d_star, slow.d_star, rtol=0, atol=1e-13)
    assert 0 < compiled.closed.sum() or model == "frictionless"


def test_singular_values_match_numpy():
    """The Jacobi singular values against LAPACK's, including rank-deficient matrices."""
    rng = np.random.default_rng(5)
    for rows, cols, rank in ((3, 6, 3), (6, 12, 6), (6, 16, 4), (6, 3, 3), (3, 8, 1)):
        a = rng.normal(size=(rows, rank)) @ rng.normal(size=(rank, cols))
        out = np.zeros(rows)
        batch_kernels._singular_values(a.copy(), rows, cols, out)
        expected = np.linalg.svd(a, compute_uv=False)
        got = np.sort(out)[::-1][: expected.size]
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * expected[0])


# --- chunking, input errors, progress ------------------------------------------------------


def test_chunks_do_not_change_answers(monkeypatch):
    rng = np.random.default_rng(2)
    p, nrm, mu, _ = random_arrays(rng, 50, 4, 3)
    whole = cm.force_closure_batch(p, nrm, mu)
    monkeypatch.setattr(batch_module, "CHUNK", 7)
    chunked = cm.force_closure_batch(p, nrm, mu, progress=False)
    for field in ("closed", "d_star", "rank", "status", "iterations"):
        np.testing.assert_array_equal(getattr(whole, field), getattr(chunked, field))


def test_empty_batch_and_float32_input():
    empty = cm.force_closure_batch(np.zeros((0, 3, 2)), np.ones((0, 3, 2)), 0.5)
    assert len(empty) == 0 and empty.counts()[cm.ClosureStatus.CLOSED] == 0
    rng = np.random.default_rng(4)
    p, nrm, mu, _ = random_arrays(rng, 20, 3, 2)
    as32 = cm.force_closure_batch(p.astype(np.float32), nrm.astype(np.float32), mu)
    ref = cm.force_closure_batch(p.astype(np.float32).astype(float), nrm.astype(np.float32), mu)
    np.testing.assert_array_equal(as32.d_star, ref.d_star)


def test_read_only_and_strided_input_use_the_one_compiled_signature():
    rng = np.random.default_rng(6)
    p, nrm, mu, _ = random_arrays(rng, 20, 3, 3)
    ref = cm.force_closure_batch(p, nrm, mu)
    for arr in (p, nrm, mu):
        arr.setflags(write=False)
    frozen = cm.force_closure_batch(p, nrm, mu)
    strided = cm.force_closure_batch(
        np.asfortranarray(p), np.asfortranarray(nrm), np.asfortranarray(mu)
    )
    np.testing.assert_array_equal(frozen.d_star, ref.d_star)
    np.testing.assert_array_equal(strided.d_star, ref.d_star)
    assert len(batch_kernels.closure_kernel.signatures) == 1


def good(batch=20, n=3, dim=3):
    p, nrm, mu, tor = random_arrays(np.random.default_rng(0), batch, n, dim)
    return p, nrm, mu, tor


@pytest.mark.parametrize("chunk", [16384, 5])
@pytest.mark.parametrize(
    ("change", "field", "reason"),
    [
        (lambda p, n, mu: n.__setitem__((12, 1), 0.0), "normals[12, 1]", "nonzero"),
        (lambda p, n, mu: p.__setitem__((13, 2, 0), np.nan), "points[13, 2]", "finite"),
        (lambda p, n, mu: p.__setitem__((3, 0, 1), 1e200), "points[3, 0]", "magnitude"),
        (lambda p, n, mu: n.__setitem__((9, 0, 2), np.inf), "normals[9, 0]", "finite"),
        (lambda p, n, mu: mu.__setitem__((17, 2), -0.1), "mu[17, 2]", ">= 0"),
        (lambda p, n, mu: mu.__setitem__((6, 1), np.nan), "mu[6, 1]", "finite"),
    ],
)
def test_bad_values_name_array_and_first_index(monkeypatch, chunk, change, field, reason):
    monkeypatch.setattr(batch_module, "CHUNK", chunk)
    p, nrm, mu, _ = good()
    change(p, nrm, mu)
    with pytest.raises(cm.InputError, match=reason) as info:
        cm.force_closure_batch(p, nrm, mu)
    assert info.value.field == field


def test_first_bad_index_is_reported():
    p, nrm, _, _ = good()
    nrm[15, 2] = 0.0
    nrm[12, 1] = 0.0
    with pytest.raises(cm.InputError) as info:
        cm.form_closure_batch(p, nrm)
    assert info.value.field == "normals[12, 1]"


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"points": np.zeros((4, 3))}, "points"),
        ({"points": np.zeros((4, 3, 4))}, "points"),
        ({"points": np.zeros((4, 0, 3))}, "points"),
        ({"normals": np.ones((4, 2, 3))}, "normals"),
        ({"points": [["a"]]}, "points"),
        ({"mu": np.ones((4, 2))}, "mu"),
        ({"mu": -1.0}, "mu"),
        ({"mu": None}, "mu"),
        ({"mu": True}, "mu"),
        ({"model": "sticky"}, "model"),
        ({"torsion": 0.1}, "torsion"),
        ({"model": "soft"}, "torsion"),
        ({"model": "soft", "torsion": 0.0}, "torsion"),
        ({"model": "soft", "torsion": np.zeros((4, 3))}, "torsion[0, 0]"),
        ({"edges": 2}, "edges"),
        ({"edges": 4.5}, "edges"),
        ({"center": [0.0, 0.0]}, "center"),
        ({"center": np.zeros((3, 3))}, "center"),
        ({"center": np.array([[0.0, 0, 0]] * 3 + [[0, np.nan, 0]])}, "center[3]"),
    ],
)
def test_bad_arguments_raise_input_error(kwargs, field):
    p, nrm, mu, _ = good(batch=4)
    args = {"points": p, "normals": nrm, "mu": mu, **kwargs}
    with pytest.raises(cm.InputError) as info:
        cm.force_closure_batch(**args)
    assert info.value.field == field


def test_soft_contacts_are_spatial_only():
    p, nrm, mu, tor = good(dim=2)
    with pytest.raises(cm.InputError, match="spatial"):
        cm.force_closure_batch(p, nrm, mu, model="soft", torsion=tor)


def test_models_without_a_batch_kernel_are_input_errors():
    p, nrm, mu, tor = good()
    with pytest.raises(cm.InputError, match="soft_elliptic"):
        cm.force_closure_batch(p, nrm, mu, model="soft_elliptic", torsion=tor)


def test_model_enum_and_center_accepted():
    p, nrm, mu, _ = good()
    by_name = cm.force_closure_batch(p, nrm, mu, model="hard")
    by_enum = cm.force_closure_batch(
        p, nrm, mu, model=cm.ContactModel.HARD, center=np.ones((20, 3))
    )
    np.testing.assert_array_equal(by_name.d_star, by_enum.d_star)


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize(
    ("progress", "show_after", "shown"),
    [(True, 1.0, True), (False, 0.0, False), (None, 0.0, True), (None, 1e9, False)],
)
def test_progress_bar(monkeypatch, progress, show_after, shown):
    terminal = FakeTerminal()
    monkeypatch.setattr("sys.stderr", terminal)
    monkeypatch.setattr(batch_module, "CHUNK", 4)
    monkeypatch.setattr(batch_module, "_SHOW_AFTER", show_after)
    p, nrm, mu, _ = good()
    cm.force_closure_batch(p, nrm, mu, progress=progress)
    assert ("force closure [" in terminal.getvalue()) is shown


def test_no_progress_bar_off_a_terminal(monkeypatch, capsys):
    monkeypatch.setattr(batch_module, "_SHOW_AFTER", 0.0)
    monkeypatch.setattr(batch_module, "CHUNK", 4)
    p, nrm, mu, _ = good()
    cm.force_closure_batch(p, nrm, mu, progress=True)
    assert capsys.readouterr().err == ""


# --- properties ----------------------------------------------------------------------------


def rotation(rng, dim):
    q, r = np.linalg.qr(rng.normal(size=(dim, dim)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def signed_permutation(rng):
    """A rotation that maps coordinate axes to coordinate axes (keeps the cones' tangents)."""
    q = np.eye(3)[rng.permutation(3)] * rng.choice([-1.0, 1.0], size=3)
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def same_verdicts(a, b):
    clear = (a.d_star > NEAR) | (a.d_star == 0.0)
    np.testing.assert_array_equal(a.closed[clear], b.closed[clear])
    np.testing.assert_allclose(a.d_star, b.d_star, rtol=0, atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS, dim=st.sampled_from([2, 3]), model=st.sampled_from(["hard", "soft", "fr"]))
def test_permuting_contacts_changes_nothing(seed, dim, model):
    rng = np.random.default_rng(seed)
    model = {"fr": "frictionless", "soft": "soft" if dim == 3 else "hard"}.get(model, model)
    p, nrm, mu, tor = random_arrays(rng, 30, 4, dim)
    torsion = tor if model == "soft" else None
    order = rng.permutation(4)
    a = cm.force_closure_batch(p, nrm, mu, model=model, torsion=torsion)
    b = cm.force_closure_batch(
        p[:, order],
        nrm[:, order],
        mu[:, order],
        model=model,
        torsion=None if torsion is None else torsion[:, order],
    )
    same_verdicts(a, b)
    np.testing.assert_array_equal(a.rank, b.rank)


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS, dim=st.sampled_from([2, 3]))
def test_rigid_motion_changes_nothing(seed, dim):
    """Planar cones are exact, so any rotation; spatial polyhedral cones are attached to the
    deterministic tangents, so rotations that permute the axes (and any for frictionless)."""
    rng = np.random.default_rng(seed)
    p, nrm, mu, _ = random_arrays(rng, 30, 4, dim)
    rot = rotation(rng, dim) if dim == 2 else signed_permutation(rng)
    shift = 5.0 * rng.normal(size=dim)
    moved_p, moved_n = p @ rot.T + shift, nrm @ rot.T
    same_verdicts(cm.force_closure_batch(p, nrm, mu), cm.force_closure_batch(moved_p, moved_n, mu))
    any_rot = rotation(rng, dim)
    same_verdicts(
        cm.form_closure_batch(p, nrm), cm.form_closure_batch(p @ any_rot.T + shift, nrm @ any_rot.T)
    )


@settings(max_examples=20, deadline=None)
@given(seed=SEEDS, scale=st.sampled_from([1e-9, 1e-3, 1e3, 1e9]))
def test_unit_of_length_changes_nothing(seed, scale):
    """Scale-free: the same grasps at scales 1e-9 ... 1e9 give identical verdicts and d*."""
    rng = np.random.default_rng(seed)
    p, nrm, mu, tor = random_arrays(rng, 30, 4, 3)
    a = cm.force_closure_batch(p, nrm, mu, model="soft", torsion=tor)
    b = cm.force_closure_batch(scale * p, nrm, mu, model="soft", torsion=scale * tor)
    np.testing.assert_array_equal(a.status, b.status)
    np.testing.assert_allclose(a.d_star, b.d_star, rtol=0, atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS, dim=st.sampled_from([2, 3]), factor=st.floats(1.0, 3.0))
def test_more_friction_never_opens_a_grasp(seed, dim, factor):
    rng = np.random.default_rng(seed)
    p, nrm, mu, _ = random_arrays(rng, 40, 3, dim, mu=(0.0, 0.8))
    low = cm.force_closure_batch(p, nrm, mu)
    high = cm.force_closure_batch(p, nrm, mu * factor + 0.01)
    clear = low.d_star > NEAR
    assert np.all(high.closed[clear & low.closed])
    assert np.all(high.rank >= low.rank)
