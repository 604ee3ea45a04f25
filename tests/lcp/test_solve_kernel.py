"""The compiled island solve (``dynamics.island_kernels.solve_kernel``) against ``lcp.solve``.

Both walk the ``auto`` policy of :mod:`contactmech.lcp.policy` and call the same compiled
kernels (Lemke, PGS, enumeration, the certificate), so on every problem they must end with
the same status and, when solved, the very same ``z``: the Siconos test problems of
``tests/data/lcp`` (see ``test_lcp_siconos.py`` for their sources and expected answers) and
random Stewart-Trinkle LCPs built by our dynamics code (``test_lcp_stewart_trinkle.py``).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from contactmech import lcp
from contactmech.dynamics.island_kernels import CODE_FAILED_CHECK, solve_kernel
from contactmech.lcp import LCPStatus
from contactmech.lcp.policy import (
    AUTO_PLAN,
    AUTO_POLICY,
    PLAN_ALGORITHM,
    Condition,
    Covering,
)
from contactmech.lcp.result import STATUS_OF_CODE, LCPAlgorithm
from contactmech.lcp.solve import _looks_symmetric_psd
from contactmech.tolerances import DEFAULT_TOLERANCES

HERE = Path(__file__).resolve().parent
DATA = HERE.parent / "data" / "lcp"


def _sibling(name: str) -> Any:
    """A sibling test module (the suite imports test files by path, not as a package)."""
    spec = importlib.util.spec_from_file_location(f"_solve_kernel_{name}", HERE / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CASES = _sibling("test_lcp_siconos").CASES
random_stewart_trinkle_lcp = _sibling("test_lcp_stewart_trinkle").random_stewart_trinkle_lcp
TOL = DEFAULT_TOLERANCES.lcp


def _kernel(M: np.ndarray, q: np.ndarray) -> tuple[LCPStatus, np.ndarray, int]:
    n = q.shape[0]
    z = np.zeros(n)
    basis = np.zeros(n, dtype=np.bool_)
    M = np.ascontiguousarray(M, dtype=float)
    q = np.ascontiguousarray(q, dtype=float)
    symmetric = _looks_symmetric_psd(M, TOL)
    code, pivots, _ = solve_kernel(M, q, np.zeros(n, dtype=np.bool_), z, basis, TOL, symmetric)
    status = LCPStatus.FAILED_CHECK if code == CODE_FAILED_CHECK else STATUS_OF_CODE[code]
    return status, z, pivots


def _same_answer(M: np.ndarray, q: np.ndarray) -> None:
    status, z, _ = _kernel(M, q)
    r = lcp.solve(M, q, "auto")
    assert (status is LCPStatus.SOLVED) is r.success, r.message
    if r.success:
        np.testing.assert_array_equal(z, r.z)


@pytest.mark.parametrize("name", sorted(CASES))
def test_siconos_problems_end_as_lcp_solve_auto(name: str) -> None:
    p = lcp.read_siconos(DATA / f"{name}.dat")
    _same_answer(p.M, p.q)


def test_siconos_problems_that_need_the_fallbacks() -> None:
    # CPS 2009 Ex. 4.4.23: Lemke with e ends on a ray, enumeration solves it; Pang's
    # perturbed problem has no solution, which enumeration (the conclusive row) proves; the
    # kernel then reports its first attempt's failure (Lemke's ray), lcp.solve the proof.
    p = lcp.read_siconos(DATA / "lcp_CPS_3.dat")
    status, z, _ = _kernel(p.M, p.q)
    r = lcp.solve(p.M, p.q)
    assert status is LCPStatus.SOLVED and r.method is LCPAlgorithm.ENUMERATE
    CASES["lcp_CPS_3"](r)
    np.testing.assert_array_equal(z, r.z)
    p = lcp.read_siconos(DATA / "lcp_Pang_isolated_sol_perturbed.dat")
    assert _kernel(p.M, p.q)[0] is LCPStatus.RAY_TERMINATION
    assert lcp.solve(p.M, p.q).status is LCPStatus.NO_SOLUTION_FOUND


@pytest.mark.parametrize("seed", range(12))
def test_stewart_trinkle_problems_end_as_lcp_solve_auto(seed: int) -> None:
    M, q = random_stewart_trinkle_lcp(seed, contacts=2 + seed % 6)
    _same_answer(M, q)
    status, _, pivots = _kernel(M, q)
    assert status is LCPStatus.SOLVED and pivots == lcp.solve(M, q).iterations


def test_the_compiled_plan_is_the_policy_table() -> None:
    codes = (LCPAlgorithm.LEMKE, LCPAlgorithm.PGS, LCPAlgorithm.ENUMERATE)
    assert [codes[c] for c in AUTO_PLAN[:, PLAN_ALGORITHM]] == [a.algorithm for a in AUTO_POLICY]
    assert AUTO_POLICY[0].warm and AUTO_POLICY[0].covering is Covering.GIVEN_OR_ONES
    assert [a.conclusive for a in AUTO_POLICY].count(True) == 1
    assert AUTO_POLICY[-1].condition is Condition.SMALL


def test_the_reference_message_lists_the_policy_rows_in_order() -> None:
    p = lcp.read_siconos(DATA / "lcp_CPS_3.dat")
    message = lcp.solve(p.M, p.q).message
    labels = ["covering vector e", "ramp covering vector", "random covering vector"]
    positions = [message.index(label) for label in labels] + [message.index("enumeration")]
    assert positions == sorted(positions)
