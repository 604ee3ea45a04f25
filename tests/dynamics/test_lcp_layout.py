"""One layout of the Stewart–Trinkle velocity LCP for the Python and the compiled island.

The matrix is the one of notes §2.4.2 (with the errata's sign of the ``E`` block): a test
oracle below builds it with ``np.block`` straight from that formula, and both the Python
island solve (``velocity_lcp.friction_lcp``, dense products) and the compiled step
(``island_kernels.assemble_kernel``, sums over shared bodies) must give it.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.dynamics.island_kernels import assemble_kernel
from contactmech.dynamics.velocity_lcp import friction_lcp


def _random_island(seed: int, bodies: int, contacts: int):
    rng = np.random.default_rng(seed)
    jac = rng.normal(size=(contacts, 12))
    slot = np.empty((contacts, 2), dtype=np.int64)
    for c in range(contacts):
        a = int(rng.integers(bodies))
        b = int(rng.integers(-1, bodies))
        slot[c] = (a, -1 if b == a else b)
    jac[slot[:, 1] < 0, 6:] = 0.0
    w = rng.uniform(0.1, 2.0, size=(bodies, 3))
    v_star = rng.normal(size=(bodies, 3))
    bias = rng.normal(size=contacts)
    mu = rng.uniform(0.0, 1.0, size=contacts)
    return jac, slot, w, v_star, bias, mu


def _dense_rows(jac, slot, bodies):
    k = jac.shape[0]
    jn = np.zeros((k, 3 * bodies))
    jt = np.zeros((k, 3 * bodies))
    for c in range(k):
        for e in range(2):
            s = slot[c, e]
            if s >= 0:
                jn[c, 3 * s : 3 * s + 3] += jac[c, 6 * e : 6 * e + 3]
                jt[c, 3 * s : 3 * s + 3] += jac[c, 6 * e + 3 : 6 * e + 6]
    return jn, jt


def _oracle(w_diag, v_star, jn, jd, bias, mu):
    """The LCP written as the notes write it, block by block."""
    k, d = jd.shape[0], jd.shape[1]
    dr = jd.reshape(k * d, -1)
    W = np.diag(w_diag)
    E = np.kron(np.eye(k), np.ones((d, 1)))
    A = np.block(
        [
            [jn @ W @ jn.T, jn @ W @ dr.T, np.zeros((k, k))],
            [dr @ W @ jn.T, dr @ W @ dr.T, E],
            [np.diag(mu), -E.T, np.zeros((k, k))],
        ]
    )
    q = np.concatenate([jn @ v_star + bias, dr @ v_star, np.zeros(k)])
    return A, q


@settings(max_examples=25, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31), bodies=st.integers(1, 4), contacts=st.integers(1, 6))
def test_python_and_compiled_islands_lay_out_the_notes_lcp(seed, bodies, contacts):
    jac, slot, w, v_star, bias, mu = _random_island(seed, bodies, contacts)
    jn, jt = _dense_rows(jac, slot, bodies)
    jd = np.stack([jt, -jt], axis=1)
    w_diag = w.reshape(-1)
    a_ref, q_ref = _oracle(w_diag, v_star.reshape(-1), jn, jd, bias, mu)

    a_py, q_py = friction_lcp(w_diag, v_star.reshape(-1), jn, jd, bias, mu)
    n = 4 * contacts
    a_c = np.full((n, n), np.nan)
    q_c = np.full(n, np.nan)
    assemble_kernel(jac, slot, w, v_star, bias, mu, a_c, q_c)

    scale = max(1.0, float(np.abs(a_ref).max()))
    for a, q in ((a_py, q_py), (a_c, q_c)):
        np.testing.assert_allclose(a, a_ref, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(q, q_ref, rtol=0, atol=1e-13 * max(1.0, np.abs(q_ref).max()))
    # the structural entries are exact in both: E, -E^T, diag(mu) and the zero blocks
    f = 3 * contacts
    for a in (a_py, a_c):
        assert np.array_equal(a[f:, :contacts], np.diag(mu))
        assert np.array_equal(a[contacts:f, f:], a_ref[contacts:f, f:])
        assert np.array_equal(a[f:, contacts:f], a_ref[f:, contacts:f])
        assert not np.any(a[:contacts, f:]) and not np.any(a[f:, f:])
