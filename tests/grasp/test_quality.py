"""Grasp quality metrics (Ferrari and Canny 1992): Ferrari-Canny epsilon, singular values, batch
path.

Reference values are closed forms derived in each test's docstring (the square of
four frictionless contacts is re-derived there; the disk value eps = mu holds only for small enough
mu, see ``test_disk_closed_form``). Invariants (L_inf >= L1, monotonicity, rigid motion, batch =
per grasp) are hypothesis properties.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech import Contact, Grasp, InputError, Tolerances
from contactmech.contact import ContactModel
from contactmech.grasp.batch import _generator_templates
from contactmech.grasp.quality import (
    QualityStatus,
    ferrari_canny,
    ferrari_canny_from_wrenches,
    grasp_quality,
    isotropy,
    min_singular_value,
    primitive_wrenches,
    wrench_ellipsoid_volume,
)
from contactmech.grasp.quality_batch import BATCH_QUALITY_STATUSES, ferrari_canny_batch
from contactmech.grasp.quality_kernels import batch_wrenches, planar_l1_kernel, planar_wrenches
from contactmech.spatial import rot2

SEEDS = st.integers(0, 2**32 - 1)
TIGHT = 1e-10


def square(lam_points: float = 1.0) -> Grasp:
    """Four frictionless contacts on [-1, 1]^2, normals inward."""
    pts = [(1, 0.5), (-1, -0.5), (0.5, 1), (-0.5, -1)]
    nrm = [(-1, 0), (1, 0), (0, -1), (0, 1)]
    return Grasp([Contact(p, n, model="frictionless") for p, n in zip(pts, nrm)])


def disk(n: int, mu: float, radius: float = 1.0) -> Grasp:
    angles = 2 * np.pi * np.arange(n) / n
    pts = radius * np.column_stack([np.cos(angles), np.sin(angles)])
    return Grasp([Contact(p, -p, mu=mu) for p in pts])


def random_grasp(rng: np.random.Generator, dim: int, n: int, model: str = "hard") -> Grasp:
    contacts = []
    for _ in range(n):
        p = rng.normal(size=dim)
        p /= np.linalg.norm(p)
        torsion = float(rng.uniform(0.02, 0.3)) if model == "soft" else 0.0
        contacts.append(
            Contact(
                p,
                -p + 0.5 * rng.normal(size=dim),
                mu=float(rng.uniform(0.1, 1.0)),
                model=model,
                torsion=torsion,
            )
        )
    return Grasp(contacts, center=0.2 * rng.normal(size=dim))


def arrays(grasps: list[Grasp]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    pts = np.array([g.points for g in grasps])
    nrm = np.array([g.normals for g in grasps])
    mu = np.array([[c.mu for c in g.contacts] for g in grasps])
    cen = np.array([g.center for g in grasps])
    return pts, nrm, mu, cen


# --- closed forms ---------------------------------------------------------------------------


@pytest.mark.parametrize("lam", [0.25, 1.0, 2.0, 7.0])
def test_square_closed_form(lam: float) -> None:
    """Re-derived by hand: the wrenches are w1,2 = (-+1, 0, h), w3,4 = (0, -+1, -h),
    h = lam / 2, a tetrahedron. The facet through w1, w2, w3 has normal
    (w2 - w1) x (w3 - w1) = (0, 4h, -2), offset -2h: distance h / sqrt(1 + 4h^2); the four
    facets are equivalent by symmetry. So the expected value is right."""
    h = 0.5 * lam
    r = ferrari_canny(square(), torque_scale=lam)
    assert r.status is QualityStatus.INSIDE
    assert r.epsilon == pytest.approx(h / math.sqrt(1 + 4 * h * h), rel=TIGHT)
    assert len(r.facet_wrenches) == 3 and r.residual < 1e-12
    assert float(r.facet_normal @ r.facet_normal) == pytest.approx(1.0)
    assert np.allclose(r.wrenches[list(r.facet_wrenches)] @ r.facet_normal, r.epsilon)


@pytest.mark.parametrize("lam", [0.25, 1.0, 2.0, 7.0])
def test_square_linf_closed_form(lam: float) -> None:
    """Own derivation: with one segment [0, w_i] per contact the L_inf GWS is the zonotope
    sum_i [0, w_i]; its facet normals are +-(w_i x w_j) and its support is
    h(u) = sum_i max(0, u . w_i). Pairs (1, 2), (3, 4) give u = e_y, e_x with h = 1; the four
    mixed pairs give u = (+-h, +-h, 1) / sqrt(1 + 2h^2) with h(u) = 2h / sqrt(1 + 2h^2). So
    eps_inf = min(1, 2h / sqrt(1 + 2h^2))."""
    h = 0.5 * lam
    r = ferrari_canny(square(), norm="Linf", torque_scale=lam)
    assert r.epsilon == pytest.approx(min(1.0, 2 * h / math.sqrt(1 + 2 * h * h)), rel=TIGHT)


def disk_epsilon(n: int, mu: float) -> float:
    """Own derivation of eps_L1 for N equally spaced hard contacts on the unit disk, lam = 1.

    Edge n + s mu t at angle theta has force of length r = sqrt(1 + mu^2) at angle
    theta + pi - s atan(mu) and torque s mu. The GWS is the hull of two regular N-gons of
    circumradius r at heights +-mu, rotated by beta = 2 atan(mu) mod 2 pi / N. Top and bottom
    facets are at distance mu. A side triangle (two top vertices at angles +-pi/N, the
    bottom vertex between them at gamma = beta - pi/N) has outward normal
    (2 mu, 0, r (cos gamma - cos(pi/N))), so its distance is
    mu r (cos(pi/N) + cos gamma) / sqrt(4 mu^2 + r^2 (cos gamma - cos(pi/N))^2)
    (the bottom triangles are mirror images). eps = mu exactly when that is >= mu, i.e.
    (1 + mu^2) cos(pi/N) cos(gamma) >= mu^2 -- always when mu <= cot(pi/N), never for
    large mu: the often quoted "eps = mu for N >= 3" holds only below that threshold.
    """
    r = math.sqrt(1 + mu * mu)
    beta = math.fmod(2 * math.atan(mu), 2 * math.pi / n)
    gamma = beta - math.pi / n
    c, g = math.cos(math.pi / n), math.cos(gamma)
    side = mu * r * (c + g) / math.sqrt(4 * mu * mu + r * r * (g - c) ** 2)
    return min(mu, side)


@pytest.mark.parametrize("n", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("mu", [0.1, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0])
def test_disk_closed_form(n: int, mu: float) -> None:
    """The disk: eps = mu when (1 + mu^2) cos(pi/N) cos(gamma) >= mu^2 (see
    :func:`disk_epsilon`), the side-facet distance otherwise (e.g. N = 3, mu = 1: 0.9351)."""
    r = ferrari_canny(disk(n, mu))
    assert r.torque_scale == 1.0
    assert r.epsilon == pytest.approx(disk_epsilon(n, mu), rel=1e-9)
    if mu <= 1.0 / math.tan(math.pi / n):
        assert r.epsilon == pytest.approx(mu, rel=1e-9)
    forced = ferrari_canny(disk(n, mu), edge_normalization="force")  # every edge / r
    assert forced.epsilon == pytest.approx(r.epsilon / math.sqrt(1 + mu * mu), rel=1e-9)


def test_disk_counterexample_to_the_issue() -> None:
    """N = 3, mu = 1: beta = pi/2, gamma = pi/6, (1 + 1) cos(pi/3) cos(pi/6) = 0.866 < 1, so
    eps = sqrt(2) (1/2 + sqrt(3)/2) / sqrt(4 + 2 (sqrt(3)/2 - 1/2)^2) = 0.93514 < mu."""
    s3 = math.sqrt(3.0)
    expected = math.sqrt(2) * (0.5 + s3 / 2) / math.sqrt(4 + 2 * (s3 / 2 - 0.5) ** 2)
    assert ferrari_canny(disk(3, 1.0)).epsilon == pytest.approx(expected, rel=1e-12)
    assert expected < 0.94


def test_from_wrenches_closed_forms() -> None:
    """+-e_i in R^w: the cross-polytope, facets x . (+-1, ..., +-1) = 1, eps = 1 / sqrt(w);
    the cube {+-1}^3: eps = 1."""
    for w in (3, 6):
        eye = np.eye(w)
        r = ferrari_canny_from_wrenches(np.vstack([eye, -eye]))
        assert r.epsilon == pytest.approx(1 / math.sqrt(w), rel=TIGHT)
        assert r.wrench_contacts is None and r.norm == "L1"
    cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    assert ferrari_canny_from_wrenches(cube).epsilon == pytest.approx(1.0, rel=TIGHT)


def test_primitive_wrenches_of_the_registry() -> None:
    """Hard spatial: edges n + mu (cos, sin) t from the registry; 'force' makes |f| = 1; a
    soft contact adds (1, 0, 0, +-torsion) whose moment torsion * n survives 'force'."""
    c = Contact([0, 0, 1], [0, 0, -1], mu=0.5, model="soft", torsion=0.1)
    g = Grasp([c])
    W, owner, lam = primitive_wrenches(g, edges=4, torque_scale=1.0)
    assert W.shape == (6, 6) and owner.tolist() == [0] * 6 and lam == 1.0
    assert np.allclose(W[:4, 2], -1.0) and np.allclose(np.linalg.norm(W[:4, :2], axis=1), 0.5)
    assert np.allclose(W[4:, :3], [[0, 0, -1], [0, 0, -1]])
    assert np.allclose(W[4:, 5], [-0.1, 0.1])
    Wf, _, _ = primitive_wrenches(g, edges=4, torque_scale=1.0, edge_normalization="force")
    assert np.allclose(np.linalg.norm(Wf[:, :3], axis=1), 1.0)
    assert np.allclose(Wf[4:, 5], [-0.1, 0.1])


# --- singular-value metrics -----------------------------------------------------------------


def test_singular_value_metrics() -> None:
    """Planar pinch at (+-1, 0), lam = 1: D G (D G)^T = 2 I, so sigma = sqrt 2 (three times),
    isotropy 1, volume (4 pi / 3) 2^(3/2). Torque scale 2 makes the torque row's sigma 2 sqrt 2."""
    pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    assert min_singular_value(pinch) == pytest.approx(math.sqrt(2))
    assert isotropy(pinch) == pytest.approx(1.0)
    assert wrench_ellipsoid_volume(pinch) == pytest.approx(4 * math.pi / 3 * 2**1.5)
    assert isotropy(pinch, torque_scale=2.0) == pytest.approx(0.5)
    one = Grasp([Contact([0, 0, 1], [0, 0, -1], mu=0.5)])  # 3 columns < 6 rows
    assert min_singular_value(one) == 0.0 and wrench_ellipsoid_volume(one) == 0.0
    assert isotropy(one) == 0.0


def test_grasp_quality_collects_everything() -> None:
    g = disk(4, 0.4)
    q = grasp_quality(g)
    assert q.epsilon == q.ferrari_canny.epsilon == pytest.approx(0.4)
    assert q.force_closure and q.d_star > 0
    assert q.isotropy == pytest.approx(isotropy(g))
    d = q.to_dict()
    assert d["ferrari_canny"] == q.epsilon and d["ferrari_canny_status"] == "inside"
    assert d["min_singular"] == q.min_singular_value


# --- degenerate grasps ----------------------------------------------------------------------


def test_degenerate_grasps_give_zero_with_a_status() -> None:
    same = Grasp([Contact([1, 0, 0], [-1, 0, 0], mu=0.5) for _ in range(4)])
    r = ferrari_canny(same)
    assert (r.epsilon, r.status) == (0.0, QualityStatus.RANK_DEFICIENT) and "span" in r.message
    two = Grasp([Contact([-1, 0], [1, 0]), Contact([1, 0], [-1, 0])], name="frictionless?")
    two = two.with_contacts(
        [Contact(c.point, c.normal, model="frictionless") for c in two.contacts]
    )
    assert ferrari_canny(two).status is QualityStatus.RANK_DEFICIENT
    assert ferrari_canny(two, norm="Linf").status is QualityStatus.RANK_DEFICIENT
    flat = ferrari_canny_from_wrenches([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert flat.status is QualityStatus.FLAT and flat.epsilon == 0.0
    # a pinch on one side: full rank, origin outside
    lopsided = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 1.5], [-1, 0], mu=0.5)])
    r = ferrari_canny(lopsided)
    assert r.status is QualityStatus.ORIGIN_OUTSIDE and r.epsilon == 0.0
    assert r.facet_normal is not None


def test_qhull_error_is_a_status() -> None:
    """Wrenches in a plane to 1e-17 pass a (silly) rank tolerance of 1e-30 and reach Qhull,
    which raises 'initial simplex is flat': the result is FLAT, not an exception."""
    rng = np.random.default_rng(1)
    W = np.column_stack([rng.normal(size=(8, 2)), 1e-17 * rng.normal(size=8)])
    W = W - W.mean(axis=0)
    r = ferrari_canny_from_wrenches(W, tolerances=Tolerances(rank=1e-30))
    assert r.status is QualityStatus.FLAT and "Qhull" in r.message and r.epsilon == 0.0


def test_bad_input_raises_input_error() -> None:
    g = disk(3, 0.5)
    for kwargs, field in [
        ({"norm": "L2"}, "norm"),
        ({"edge_normalization": "unit"}, "edge_normalization"),
        ({"torque_scale": -1.0}, "torque_scale"),
        ({"torque_scale": float("nan")}, "torque_scale"),
        ({"edges": 2}, "edges"),
    ]:
        with pytest.raises(InputError, match=field):
            ferrari_canny(g, **kwargs)
    for bad in ([[1, 2]], [[np.nan, 0, 0]], np.zeros((2, 3)), np.ones((2, 4))):
        with pytest.raises(InputError, match="wrenches"):
            ferrari_canny_from_wrenches(bad)
    pts, nrm, mu, _ = arrays([g])
    with pytest.raises(InputError, match="model"):
        ferrari_canny_batch(pts, nrm, mu, model="soft_elliptic")
    with pytest.raises(InputError, match="model"):
        ferrari_canny_batch(pts, nrm, mu, model="soft", torsion=0.1)
    with pytest.raises(InputError, match="torsion"):
        ferrari_canny_batch(pts, nrm, mu, torsion=0.1)
    with pytest.raises(InputError, match="mu"):
        ferrari_canny_batch(pts, nrm, -mu)
    with pytest.raises(InputError, match="normals"):
        ferrari_canny_batch(pts, 0 * nrm, mu)


# --- invariants -----------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.sampled_from([(2, 3), (2, 4), (2, 5), (3, 3)]))
def test_linf_at_least_l1(seed: int, shape: tuple[int, int]) -> None:
    """W_1 is inside W_inf (each conv({0} U W_i) holds 0, so the sum holds every w_ij).
    Spatial Linf hulls are costly (thousands of 6-D facets), hence 3 contacts x 3 edges."""
    g = random_grasp(np.random.default_rng(seed), *shape)
    one, inf = ferrari_canny(g, edges=3), ferrari_canny(g, norm="Linf", edges=3)
    assert inf.epsilon >= one.epsilon - 1e-12
    assert inf.residual < 1e-8 and one.residual < 1e-8


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.integers(2, 3), st.floats(1.0, 3.0))
def test_monotone_in_mu_and_edges(seed: int, dim: int, factor: float) -> None:
    """With unit normal components, n + mu t is a convex combination of n +- mu' t for
    mu' >= mu, so the GWS grows with mu; doubling the edges keeps every edge of the ring,
    so it grows with the edges (an arbitrary increase, e.g. 3 -> 4, is not nested)."""
    rng = np.random.default_rng(seed)
    g = random_grasp(rng, dim, 3 if dim == 2 else 4)
    more = g.with_contacts([Contact(c.point, c.normal, mu=c.mu * factor) for c in g.contacts])
    for norm in ("L1", "Linf") if dim == 2 else ("L1",):
        a, b = ferrari_canny(g, norm, edges=4), ferrari_canny(more, norm, edges=4)
        assert b.epsilon >= a.epsilon - 1e-12
    if dim == 3:
        assert ferrari_canny(g, edges=8).epsilon >= ferrari_canny(g, edges=4).epsilon - 1e-12


@settings(max_examples=40, deadline=None)
@given(SEEDS, st.integers(2, 3), st.sampled_from(["hard", "soft", "frictionless"]))
def test_rigid_motion_invariance(seed: int, dim: int, model: str) -> None:
    """Moving contacts, tangents and centre by x -> R x + p rotates every wrench by
    diag(R, R) (planar: R and 1), an isometry, so eps is unchanged (lam = 1/L is too)."""
    if model == "soft" and dim == 2:
        model = "hard"
    rng = np.random.default_rng(seed)
    n = 4 if dim == 2 else (7 if model == "frictionless" else 5)  # enough to close often
    g = random_grasp(rng, dim, n, model)
    if dim == 2:
        R = rot2(float(rng.uniform(-np.pi, np.pi)))
    else:
        q, r = np.linalg.qr(rng.normal(size=(3, 3)))
        R = q @ np.diag(np.sign(np.diag(r)))
        R[:, 0] *= np.sign(np.linalg.det(R))
    p = rng.normal(size=dim)
    moved = Grasp([c.moved(R, p) for c in g.contacts], center=R @ g.center + p)
    for norm in ("L1", "Linf") if dim == 2 else ("L1",):
        a, b = ferrari_canny(g, norm, edges=4), ferrari_canny(moved, norm, edges=4)
        assert a.status is b.status
        assert b.epsilon == pytest.approx(a.epsilon, rel=1e-8, abs=1e-12)


# --- batch ----------------------------------------------------------------------------------


def batch_matches(grasps: list[Grasp], model: str = "hard", **kw: object) -> None:
    pts, nrm, mu, cen = arrays(grasps)
    torsion = None
    if model == "soft":
        torsion = np.array([[c.torsion for c in g.contacts] for g in grasps])
    r = ferrari_canny_batch(pts, nrm, mu, model=model, center=cen, torsion=torsion, **kw)
    for b, g in enumerate(grasps):
        one = ferrari_canny(g, **kw)  # type: ignore[arg-type]
        assert BATCH_QUALITY_STATUSES[int(r.status[b])] is one.status, b
        assert r.epsilon[b] == pytest.approx(one.epsilon, rel=1e-9, abs=1e-12), b
        assert r.torque_scale[b] == pytest.approx(one.torque_scale)


@settings(max_examples=15, deadline=None)
@given(SEEDS, st.integers(2, 6), st.sampled_from(["normal", "force"]))
def test_planar_batch_equals_per_grasp(seed: int, n: int, normalization: str) -> None:
    """The compiled closed form (the planar L1 kernel) against the Qhull path, grasp by grasp."""
    rng = np.random.default_rng(seed)
    grasps = [random_grasp(rng, 2, n) for _ in range(20)]
    batch_matches(grasps, edge_normalization=normalization)
    batch_matches(grasps, norm="Linf")
    fl = [
        g.with_contacts([Contact(c.point, c.normal, model="frictionless") for c in g.contacts])
        for g in grasps
    ]
    batch_matches(fl, model="frictionless")


@settings(max_examples=5, deadline=None)
@given(SEEDS, st.sampled_from(["hard", "soft"]))
def test_spatial_batch_equals_per_grasp(seed: int, model: str) -> None:
    rng = np.random.default_rng(seed)
    grasps = [random_grasp(rng, 3, 4, model) for _ in range(6)]
    batch_matches(grasps, model=model, edges=6)


def test_kernel_degenerate_cases_match_the_reference() -> None:
    """Every status the kernel can give, on the one shape it is compiled for, (b, K, 3)."""
    sets = [
        np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]]),
        np.array([[1, 0, 0], [2, 0, 0], [-3, 0, 0], [4, 0, 0], [5, 0, 0], [6, 0, 0.0]]),
        np.array([[1, 0, 0], [0, 1, 0], [-1, -1, 0], [2, 1, 0], [1, 3, 0], [0, 0, 0.0]]),
        np.array([[1, 0, 1], [0, 1, 1], [-1, -1, 1], [2, 1, 1], [1, 3, 1], [0, 0, 1.0]]),
        np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [2, 1, 1], [1, 2, 3.0]]),
        np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, -1, -1], [0, 0, 0], [0, 0, 0.0]]),
    ]
    W = np.array(sets)
    eps, status = np.zeros(len(sets)), np.zeros(len(sets), dtype=np.int8)
    normal = np.zeros((len(sets), 3))
    planar_l1_kernel(W, 1e-9, 1e-9, eps, status, normal)
    for i, s in enumerate(sets):
        ref = ferrari_canny_from_wrenches(s[np.any(s != 0, axis=1) | (np.arange(6) == 0)])
        assert BATCH_QUALITY_STATUSES[int(status[i])] is ref.status, i
        assert eps[i] == pytest.approx(ref.epsilon, rel=1e-12, abs=1e-15), i
    assert [BATCH_QUALITY_STATUSES[int(s)].value for s in status] == [
        "inside",
        "rank_deficient",
        "rank_deficient",
        "flat_wrench_set",
        "origin_outside",
        "inside",
    ]


def test_batch_degenerate_grasps() -> None:
    pts = np.array([[[1.0, 0], [1, 0], [1, 0]], [[-1, 0], [1, 0], [0, 1]]])
    nrm = np.array([[[-1.0, 0], [-1, 0], [-1, 0]], [[1, 0], [-1, 0], [0, -1]]])
    r = ferrari_canny_batch(pts, nrm, 0.5)
    assert [s.value for s in r.statuses()] == ["rank_deficient", "inside"]
    assert r.epsilon[0] == 0.0 and len(r) == 2
    assert r.method.tolist() == [0, 0]
    assert ferrari_canny_batch(pts, nrm, 0.5, norm="Linf").method.tolist() == [1, 1]


@pytest.mark.parametrize("model", ["hard", "frictionless"])
@pytest.mark.parametrize("force", [False, True])
def test_compiled_planar_wrenches_match_numpy(model: str, force: bool) -> None:
    """The compiled planar builder against the numpy one (itself checked against the
    per-grasp ``primitive_wrenches`` through the batch tests), on its one shape (b, N, 2)."""
    rng = np.random.default_rng(7)
    p = rng.normal(size=(5, 4, 2))
    q = rng.normal(size=(5, 4, 2))
    q /= np.linalg.norm(q, axis=2, keepdims=True)
    mu = rng.uniform(0, 1, size=(5, 4)) * (model == "hard")
    c, lam = rng.normal(size=(5, 2)), rng.uniform(0.5, 2, size=5)
    kind = ContactModel(model)
    gens = _generator_templates(kind, 2, 8)
    ref = batch_wrenches(p, q, mu, np.zeros_like(mu), c, lam, gens, kind, force)
    out = np.empty_like(ref)
    planar_wrenches(p, q, mu, c, lam, model == "hard", force, out)
    assert np.allclose(out, ref, rtol=0, atol=1e-14)


def test_soft_contacts_add_torsion() -> None:
    """Three soft fingers on a sphere's equator: their generators contain the hard ring, so
    eps_soft >= eps_hard; the elliptic model's rings (8 edges: polar angles pi/4, pi/2,
    3 pi/4) contain the linear soft generators, so eps_elliptic >= eps_soft (nested hulls)."""
    angles = 2 * np.pi * np.arange(3) / 3
    pts = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)])

    def grasp(model: str) -> Grasp:
        torsion = 0.2 if model != "hard" else 0.0
        return Grasp([Contact(p, -p, mu=0.5, model=model, torsion=torsion) for p in pts])

    hard, soft, ell = (ferrari_canny(grasp(m)) for m in ("hard", "soft", "soft_elliptic"))
    assert hard.status is soft.status is ell.status is QualityStatus.INSIDE
    assert soft.epsilon >= hard.epsilon - 1e-12 and ell.epsilon >= soft.epsilon - 1e-12
    assert soft.epsilon > hard.epsilon  # torsion about the normals helps some direction
