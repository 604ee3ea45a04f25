"""The report section of touch, estimation and identification: its figures are written and
its numbers meet the targets it prints (the checks of the estimation tests, on one run)."""

from __future__ import annotations

from pathlib import Path

from contactmech.report.estimation import estimation_section
from contactmech.report.page import ReportContext


def test_estimation_section(tmp_path: Path) -> None:
    section = estimation_section(ReportContext(tmp_path, {}))
    for figure in section.figures:
        assert (tmp_path / figure.file).stat().st_size > 0
    n = section.numbers
    assert n["track_rmse"] <= 0.5 * n["vision_rmse"] and n["dropout_max_error"] < 0.005
    assert abs(n["mu"] - 0.3) <= 3 * n["mu_std_error"] + 1e-3
    assert abs(n["poly4_tau_ratio"] / 0.3826 - 1) < 0.01 and n["inertia_consistent"]
    assert n["articulation"] == "revolute" and n["articulation_axis_error_deg"] < 1.0
    # Coulomb: the floor's force on a sliding box is on its cone's edge, f_t = mu f_n
    assert abs(n["sensed_friction_ratio"] - 0.4) < 0.004
    assert n["touch_error_m"] < 0.003 and n["touch_error_deg"] < 3.0 and n["touch_min_ess"] > 0.1
