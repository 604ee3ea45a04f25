"""Friction identification: logs from our pushing model with known μ.

Truth: a slider translating on the table needs the force ``μ f_n`` (the exact limit surface at
pure translation, Goyal, Ruina & Papadopoulos 1991); a pusher sliding along a face pushes on
the edge of its friction cone (Mason 1986, motion cone). The standard error is that of a
regression line through the origin (Montgomery & Peck §2.10): the 3-s.e. band must hold.
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import EstimateStatus, identify_friction
from contactmech.pushing.limit_surface import limit_surface, limit_surface_wrench
from contactmech.pushing.motion_cone import PushMode, push_twist
from contactmech.pushing.support import box_support

MU_TABLE = 0.35


def _sliding_pushes(rng: np.random.Generator, n: int = 200, model: str = "exact") -> dict:
    """``n`` translational pushes of boxes (four sizes, random masses) in random directions,
    1 % force noise; ``W`` is linear in the normal force, so each box's surface is built once
    at 1 N."""
    sizes = [(0.05, 0.08), (0.09, 0.09), (0.15, 0.06), (0.12, 0.14)]
    surfaces = [limit_surface(box_support(*s), MU_TABLE, 1.0, model) for s in sizes]
    fn, ft = np.empty(n), np.empty((n, 2))
    for k in range(n):
        mass = rng.uniform(0.2, 2.0)
        angle = rng.uniform(0.0, 2 * np.pi)
        unit = limit_surface_wrench(surfaces[k % 4], [np.cos(angle), np.sin(angle), 0.0])
        push = mass * 9.81 * unit
        fn[k] = mass * 9.81 * (1.0 + 0.01 * rng.normal())
        ft[k] = push[:2] * (1.0 + 0.01 * rng.normal(size=2))
    return {"normal_force": fn, "tangential_force": ft}


def test_mu_from_200_noisy_sliding_pushes_within_1_percent_and_3_standard_errors() -> None:
    est = identify_friction(_sliding_pushes(np.random.default_rng(0)))
    assert est.success and est.samples == 200
    assert abs(est.mu - MU_TABLE) <= 0.01 * MU_TABLE
    assert abs(est.mu - MU_TABLE) <= 3 * est.std_error
    assert 0 < est.std_error < 0.01 * MU_TABLE


def test_standard_error_is_calibrated_over_repeated_logs() -> None:
    """The spread of μ̂ over 40 independent logs matches the reported standard error (the
    ellipsoid equals the exact surface at pure translation: Lynch et al. 1992)."""
    rng = np.random.default_rng(1)
    runs = [identify_friction(_sliding_pushes(rng, 50, "ellipsoid")) for _ in range(40)]
    spread = np.std([r.mu for r in runs], ddof=1)
    reported = np.mean([r.std_error for r in runs])
    assert 0.6 < spread / reported < 1.5


def test_pusher_friction_from_the_edges_of_the_motion_cone() -> None:
    """Sliding samples (pusher moving outside the motion cone) give the pusher's μ = 0.3;
    sticking ones (inside) sit strictly inside the cone and are masked by slip_speed."""
    ls = limit_surface(box_support(0.09, 0.09), MU_TABLE, 10.33)
    rng = np.random.default_rng(2)
    forces, slips, modes = [], [], []
    for _ in range(60):
        point = [-0.045, rng.uniform(-0.04, 0.04)]
        res = push_twist(ls, point, [1.0, 0.0], 0.3, [0.05, rng.uniform(-0.15, 0.15)])
        forces.append(res.force)
        slips.append(float(np.hypot(*res.slip)))
        modes.append(res.mode)
    assert PushMode.STICKING in modes and PushMode.SLIDING_LEFT in modes
    log = {"force": forces, "normal": np.tile([1.0, 0.0], (60, 1)), "slip_speed": slips}
    est = identify_friction(log)
    assert est.success and est.samples == sum(m is not PushMode.STICKING for m in modes)
    assert est.mu == pytest.approx(0.3, rel=1e-9)
    mixed = identify_friction({k: v for k, v in log.items() if k != "slip_speed"})
    assert mixed.status is EstimateStatus.INCONSISTENT and not mixed.success


def test_too_few_samples_and_bad_logs() -> None:
    est = identify_friction({"normal_force": [1.0, 0.0], "tangential_force": [0.3, 0.0]})
    assert est.status is EstimateStatus.DEGENERATE and np.isnan(est.mu)
    with pytest.raises(InputError, match="tangential_force"):
        identify_friction({"normal_force": [1.0, 2.0]})
    with pytest.raises(InputError, match="normal"):
        identify_friction({"force": [[1.0, 0.0]], "normal": [[0.0, 0.0]]})
