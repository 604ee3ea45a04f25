"""``contactmech demo``: the main job runs every section and writes a complete report.

Expected values come from the section tests: grasps (tests/grasp/test_closure.py), pushing
(issue 4's example: f_max = μ m g = 0.35 · 1.053 · 9.81, c = 0.3825978582 a for a square of
side a = 0.09), the slide-and-bounce scene (a box sliding from v0 stops after v0²/(2 μ g))
and Murty's example (2^n Lemke pivots).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path

import pytest

from contactmech import cli
from contactmech.cli.demo import DEMO_SECTIONS


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """Run the demo once; return (status, stdout, stderr, folder, summary)."""
    folder = tmp_path_factory.mktemp("demo")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.main(["demo", "--out", str(folder)])
    summary = json.loads((folder / "summary.json").read_text())
    return status, out.getvalue(), err.getvalue(), folder, summary


def test_demo_runs_every_section(demo):
    status, out, err, _, summary = demo
    assert status == 0, err
    assert set(summary) == {name for name, _ in DEMO_SECTIONS}
    assert "pinch" in out and "push_square.yaml" in out and "Murty" in out
    assert "Traceback" not in err


def check_grasp_summary(summary: dict, folder: Path) -> None:
    """The grasp part of the demo on the shipped examples (values from test_closure.py)."""
    by_name = {g["name"]: g for g in summary["grasps"]}
    assert len(summary["figures"]) == len(by_name)
    for fig in summary["figures"]:
        assert (folder / fig).is_file()
    assert by_name["pinch"]["force_closure"]["closed"] is True
    assert by_name["modern-robotics-12.7"]["form_closure"]["closed"] is True
    assert by_name["disk-chord-above"]["force_closure"]["closed"] is True
    assert by_name["disk-chord-below"]["force_closure"]["closed"] is False
    assert by_name["sphere-hard-antipodal"]["rank_G"] == 5
    assert by_name["sphere-hard-antipodal"]["force_closure"]["closed"] is False
    assert by_name["sphere-soft-antipodal"]["force_closure"]["closed"] is True
    assert by_name["cube-seven-frictionless"]["form_closure"]["closed"] is True


def test_demo_grasp_section(demo):
    _, _, _, folder, summary = demo
    check_grasp_summary(summary["grasp"], folder)


def test_demo_push_section(demo):
    _, _, _, folder, summary = demo
    square = summary["push"]["push_square.yaml"]
    ls = square["limit_surface"]
    assert ls["f_max"] == pytest.approx(0.35 * 1.053 * 9.81, rel=1e-12)
    assert ls["c"] == pytest.approx(0.3825978582 * 0.09, rel=1e-9)
    assert ls["tau_max"] == pytest.approx(ls["f_max"] * ls["c"], rel=1e-12)
    assert square["mode"] == "sticking"
    assert summary["push"]["push_line.yaml"]["stable"] is True
    for fig in square["figures"]:
        assert (folder / fig).is_file()
    assert len(square["figures"]) == 2


def test_demo_simulate_section(demo):
    _, _, _, folder, summary = demo
    sim = summary["simulate"]
    # the box slides from v0 = 1.4 m/s with mu = 0.4; semi-implicit Euler with h = 0.002 s
    # moves it h * sum_k (v0 - k mu g h) over the n = floor(v0 / (mu g h)) steps before it
    # stops, i.e. v0^2 / (2 mu g) - v0 h / 2 + O(h^2)
    v0, mu, g, h = 1.4, 0.4, 9.81, 0.002
    n = math.floor(v0 / (mu * g * h))
    distance = h * (n * v0 - mu * g * h * n * (n + 1) / 2)
    box = next(b for b in sim["bodies"] if b["name"] == "box")
    assert box["position"][0] == pytest.approx(distance, abs=1e-9)
    assert abs(box["velocity"][0]) <= 1e-15  # stopped (to rounding: 1.3e-18 compiled, 0 ref)
    assert sim["lcp_failures"] == 0
    assert sim["max_penetration"] < 1e-6
    for fig in sim["figures"]:
        assert (folder / fig).is_file()


def test_demo_lcp_section(demo):
    _, _, _, folder, summary = demo
    lcp = summary["lcp"]
    assert lcp["murty_pivots"] == {str(n): 2**n for n in range(1, 11)}
    assert all(p["status"] == "solved" for p in lcp["problems"])
    assert (folder / lcp["figure"]).is_file()
    assert math.isfinite(lcp["problems"][0]["residual"])
