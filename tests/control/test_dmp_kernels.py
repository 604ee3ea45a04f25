"""The compiled DMP rollout equals RK4 on the tabulated forcing term, and the DMP file's step
bounds use the file's own ``tau``.

Sources: the classical RK4 scheme (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.1) on the
DMP of Ijspeert et al. (Neural Computation 25, 2013, eqs. 2.1-2.3) in phase time, with the
forcing term of :meth:`DMP.forcing` tabulated at the half steps (the plain numpy loop below,
the reference the compiled kernel replaced); its stability bound ``dt <= 2 τ / α_z``
(:meth:`DMP.rollout`).
"""

from __future__ import annotations

import importlib.resources

import numpy as np
import pytest

import contactmech.cli as cli
from contactmech.control.dmp import DMP
from contactmech.errors import InputError
from contactmech.files.dmp_file import parse_dmp

EXAMPLES = importlib.resources.files("contactmech") / "examples"


def _reference_rollout(dmp: DMP, y0, goal, tau: float, dt: float):
    """RK4 in phase time with f tabulated at the half steps (numpy, one step at a time)."""
    n = round(tau / dt)
    h = dt / tau
    f = dmp.forcing(np.exp(-dmp.alpha_x * np.arange(2 * n + 1) * (0.5 * h)), y0, goal)
    az, bz = dmp.alpha_z, dmp.beta_z
    y, z = np.array(y0, float), np.zeros(len(y0))
    ys = [y.copy()]
    for k in range(n):
        f0, f1, f2 = f[2 * k], f[2 * k + 1], f[2 * k + 2]
        k1y, k1z = z, az * (bz * (goal - y) - z) + f0
        k2y, k2z = (
            z + 0.5 * h * k1z,
            az * (bz * (goal - y - 0.5 * h * k1y) - z - 0.5 * h * k1z) + f1,
        )
        k3y, k3z = (
            z + 0.5 * h * k2z,
            az * (bz * (goal - y - 0.5 * h * k2y) - z - 0.5 * h * k2z) + f1,
        )
        k4y, k4z = z + h * k3z, az * (bz * (goal - y - h * k3y) - z - h * k3z) + f2
        y = y + h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y)
        z = z + h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z)
        ys.append(y.copy())
    return np.array(ys)


@pytest.mark.parametrize("n_basis", [5, 30, 400])
def test_the_compiled_rollout_is_rk4_on_the_tabulated_forcing(n_basis):
    t = np.linspace(0.0, 2.0, 201)
    path = np.column_stack([0.5 * t, 0.1 * np.sin(np.pi * t)])
    dmp = DMP(2, n_basis=n_basis).imitate(t, path)
    goal = np.array([1.5, 0.2])
    _, ys, _ = dmp.rollout(path[0], goal, tau=3.0, dt=0.002)
    np.testing.assert_allclose(ys, _reference_rollout(dmp, path[0], goal, 3.0, 0.002), atol=1e-12)


def _doc(**changes):
    doc = {"demonstration": "dmp_demonstration.csv", "goal": [1.5, 0.1]}
    doc.update(changes)
    return doc


def test_the_dt_bound_uses_the_files_tau():
    """tau = 100 s allows dt up to 2·100/25 = 8 s, whatever the 2 s demonstration."""
    with importlib.resources.as_file(EXAMPLES) as base:
        problem = parse_dmp(_doc(tau=100.0, dt=0.2), "d.yaml", base)
        assert (problem.tau, problem.dt) == (100.0, 0.2)
        with pytest.raises(InputError, match=r"d.yaml: field 'dt': must be <= 2 tau / alpha_z = 8"):
            parse_dmp(_doc(tau=100.0, dt=8.5), "d.yaml", base)


def test_a_coarse_dt_for_a_slow_rollout_still_reproduces_the_demonstration(tmp_path, capsys):
    (tmp_path / "dmp_demonstration.csv").write_text(
        (EXAMPLES / "dmp_demonstration.csv").read_text()
    )
    path = tmp_path / "d.yaml"
    path.write_text("demonstration: dmp_demonstration.csv\ntau: 100\ndt: 0.2\n")
    assert cli.main(["dmp", str(path)]) == 0
    out, err = capsys.readouterr()
    assert "imitation error 0.000" in out and err == ""
    path.write_text("demonstration: dmp_demonstration.csv\nn_basis: 150\n")
    assert cli.main(["dmp", str(path)]) == 0
    out, err = capsys.readouterr()
    assert "n_basis 150 is more than half the 201 samples" in err
