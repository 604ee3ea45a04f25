"""Every Siconos LCP test problem gives its expected answer or the expected failure.

Files: copies in ``tests/data/lcp`` of Siconos ``numerics/src/LCP/test/data/*.dat``
(Apache-2.0, INRIA); expected answers in ``tests/data/lcp/README.md`` (computed by
enumeration) and re-checked here against ``w = M z + q``. Problems with several solutions
are checked by the property that characterises their solution set.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from contactmech import lcp
from contactmech.lcp import LCPResult, LCPStatus

DATA = Path(__file__).resolve().parent.parent / "data" / "lcp"
SHARED = Path("/work/shared/reference/lcp/siconos")


def exact(expected: list[float], atol: float = 1e-9) -> Callable[[LCPResult], None]:
    def check(r: LCPResult) -> None:
        assert r.success, r.message
        np.testing.assert_allclose(r.z, expected, rtol=1e-7, atol=atol)

    return check


def continuum_cps1(r: LCPResult) -> None:  # CPS Remark 4.1.14: z1 + z2 = 1
    assert r.success and r.z.sum() == pytest.approx(1.0, abs=1e-12) and r.z.min() >= 0.0


def ray_cps5(r: LCPResult) -> None:  # CPS Example 4.4.16: z = (t, 1 + t), t >= 0
    assert r.success and r.z[1] - r.z[0] == pytest.approx(1.0, abs=1e-12) and r.z[0] >= 0


def bimatrix_cps3(r: LCPResult) -> None:  # CPS Example 4.4.23: three solutions
    solutions = [[0, 1 / 15, 0, 1 / 15], [0.1, 0, 0.1, 0], [1 / 90, 2 / 45, 1 / 90, 2 / 45]]
    assert r.success
    assert min(np.abs(r.z - np.array(s)).max() for s in solutions) < 1e-12


def no_solution(r: LCPResult) -> None:
    assert not r.success and r.status is not LCPStatus.SOLVED
    assert np.isfinite(r.z).all()


def enum_fails(r: LCPResult) -> None:
    expected = [6.4e-5, 4e-6, 0, 8e-5, 1.6e-5, 5.2e-5, 1.73e-4, 1.7e-5, 0]
    assert r.success
    np.testing.assert_allclose(r.z, expected, atol=1.5e-6)  # README gives 2 digits


def mmc(r: LCPResult) -> None:
    assert r.success
    assert r.z[0] == pytest.approx(1.491388e-4, rel=1e-6)
    assert int(np.sum(r.z > 1e-12)) == 22


def solved(r: LCPResult) -> None:  # tobenna: no closed form; the certificate is the test
    assert r.success and r.relative_residual <= r.tolerance


CASES: dict[str, Callable[[LCPResult], None]] = {
    "lcp_deudeu": exact([4 / 3, 7 / 3]),
    "lcp_ortiz": exact([2 / 3, 0, 1 / 3, 0]),
    "lcp_trivial": exact([1 / i for i in range(1, 10)]),
    "lcp_exp_murty": exact([0, 0, 0, 0, 0, 1]),
    "lcp_exp_murty2": exact([0, 0, 0, 0, 0, 64]),
    "lcp_CPS_1": continuum_cps1,
    "lcp_CPS_2": exact([0, 1, 3]),
    "lcp_CPS_3": bimatrix_cps3,
    "lcp_CPS_4": exact([2, 2, 2, 92]),
    "lcp_CPS_4bis": exact([3, 3, 0, 83]),
    "lcp_CPS_5": ray_cps5,
    "lcp_Pang_isolated_sol": exact([1, 0, 0]),
    "lcp_Pang_isolated_sol_perturbed": no_solution,
    "lcp_inf_sol_perturbed": exact([1, 0, 1e-4], atol=1e-12),
    "lcp_enum_fails": enum_fails,
    "lcp_mmc": mmc,
    "lcp_tobenna": solved,
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_auto_gives_expected_answer(name: str) -> None:
    p = lcp.read_siconos(DATA / f"{name}.dat")
    CASES[name](lcp.solve(p.M, p.q, "auto"))


@pytest.mark.parametrize("name", sorted(CASES))
def test_lemke_gives_expected_answer_or_ray(name: str) -> None:
    p = lcp.read_siconos(DATA / f"{name}.dat")
    r = lcp.solve(p.M, p.q, "lemke")
    if name in ("lcp_CPS_3", "lcp_Pang_isolated_sol_perturbed"):
        # CPS 2009 Ex. 4.4.23: Lemke with covering vector e ends on a ray; Pang: no solution.
        assert r.status is LCPStatus.RAY_TERMINATION and not r.success
        assert np.isfinite(r.z).all()
    else:
        CASES[name](r)


@pytest.mark.parametrize("name", sorted(n for n in CASES if n not in ("lcp_mmc", "lcp_tobenna")))
def test_enumeration_gives_expected_answer(name: str) -> None:
    p = lcp.read_siconos(DATA / f"{name}.dat")
    r = lcp.solve(p.M, p.q, "enumerate")
    CASES[name](r)
    if name == "lcp_Pang_isolated_sol_perturbed":
        assert r.status is LCPStatus.NO_SOLUTION_FOUND and r.iterations == 8


def test_pgs_on_symmetric_positive_definite_mmc() -> None:
    p = lcp.read_siconos(DATA / "lcp_mmc.dat")
    assert np.allclose(p.M, p.M.T) and np.linalg.eigvalsh(p.M).min() > 0  # as the README says
    r = lcp.solve(p.M, p.q, "pgs", tol=1e-12)
    mmc(r)


def test_auto_reports_what_it_tried() -> None:
    p = lcp.read_siconos(DATA / "lcp_CPS_3.dat")
    r = lcp.solve(p.M, p.q)
    assert r.method == "enumerate"
    assert "secondary ray" in r.message and "enumeration solved" in r.message
    p = lcp.read_siconos(DATA / "lcp_Pang_isolated_sol_perturbed.dat")
    r = lcp.solve(p.M, p.q)
    assert r.status is LCPStatus.NO_SOLUTION_FOUND and not r.success


def test_every_shared_file_is_covered_and_copied() -> None:
    if not SHARED.is_dir():
        pytest.skip("shared reference folder not present")
    for path in sorted(SHARED.glob("*.dat")):
        assert path.stem in CASES, f"no expected answer for {path.name}"
        assert (DATA / path.name).read_bytes() == path.read_bytes()
