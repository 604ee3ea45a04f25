"""``contactmech demo``: the main job runs every section and writes a complete report.

Expected values come from the section tests: grasps (tests/grasp/test_closure.py), pushing
(push_square.yaml: f_max = μ m g = 0.35 · 1.053 · 9.81, c = 0.3825978582 a for a square of
side a = 0.09), the slide-and-bounce scene (a box sliding from v0 stops after v0²/(2 μ g))
and Murty's example (2^n Lemke pivots).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from contactmech import cli
from contactmech.cli import demo as demo_module
from contactmech.report import SECTIONS, ReportContext, Section, write_report


@pytest.fixture(scope="module")
def demo(demo_run):
    """The session's demo run (tests/cli/conftest.py) as (status, stdout, stderr, folder,
    summary)."""
    r = demo_run
    return r.status, r.stdout, r.stderr, r.folder, r.summary


def test_demo_runs_every_section(demo):
    status, out, err, _, summary = demo
    assert status == 0, err
    assert set(summary) == {"grasp", "push", "simulate", "lcp", "plan", "plan_push", "report"}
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


# ----------------------------------------------------------------------------- the report


def test_demo_prints_the_report_path_last(demo):
    _, out, _, folder, _ = demo
    last = out.strip().splitlines()[-1]
    assert last == f"Report: {folder / 'index.html'}"
    assert (folder / "index.html").is_file()


def test_report_has_one_section_per_capability(demo):
    _, _, _, folder, summary = demo
    page = (folder / "index.html").read_text(encoding="utf-8")
    keys = [
        *("contacts", "grasp", "pushing", "lcp", "dynamics", "scale", "spatial", "robots"),
        "batch",
        *("quality", "synthesis", "planning", "pivot", "trajopt_point_mass", "trajopt_push"),
        *("push_planning", "push_mpc", "dmp", "control", "estimation", "perception"),
        "learning",
        "task_planning",
    ]
    assert list(summary["report"]) == keys
    for key in keys:
        assert f'<section id="{key}">' in page
    # each names the notes; quality, planning, pivot, dmp, control, estimation, perception,
    # learning, task planning and the two trajopt sections do not name §2.
    assert page.count('<p class="notes">Notes: §2.') == len(keys) - 11
    assert '<p class="notes">Notes: course outline, part 1' in page  # quality: outline only
    assert '<p class="notes">Notes: Planning Through Contact' in page
    assert '<p class="notes">Notes: course outline, part 4' in page  # DMPs: outline only
    assert '<p class="notes">Notes: course outline, part 4: Controls' in page  # control too
    assert "<script" not in page and "http://" not in page and "https://" not in page


def test_report_links_only_figures_it_wrote(demo):
    _, _, _, folder, _ = demo
    page = (folder / "index.html").read_text(encoding="utf-8")
    sources = set(re.findall(r'<img src="([^"]+)"', page))
    written = {p.name for p in folder.iterdir() if p.suffix in (".png", ".gif")}
    assert sources == written
    assert "simulation.gif" in sources and "push_square.gif" in sources


def test_report_numbers_match_closed_forms(demo):
    """The page's numbers, from summary.json: closed forms named in each section."""
    summary = demo[4]
    report = summary["report"]
    assert report["contacts"]["inscribed_ratio"] == pytest.approx(math.cos(math.pi / 6))
    assert report["contacts"]["spatial_frame_det"] == pytest.approx(1.0)
    lp3 = report["grasp"]["lp3"]
    assert [c["closed"] for c in lp3] == [True, False]  # tests/grasp/test_closure.py
    assert lp3[1]["lp3_d_star"] == pytest.approx(1.0, abs=1e-8)
    assert report["grasp"]["mu_threshold_disk_chord"] == pytest.approx(0.2679491924)
    margins = report["grasp"]["hull_margins"]
    assert margins["disk-chord-above"] > 0 > margins["disk-chord-below"]
    assert margins["sphere-hard-antipodal"] is None  # rank 5: a flat hull
    assert report["pushing"]["sliding"]["mode"].startswith("sliding")
    assert report["lcp"]["no_solution"] == {"status": "no_solution_found", "success": False}
    assert report["lcp"]["murty_exact_2n"] is True
    dyn = report["dynamics"]
    assert dyn["box_slide"]["simulated"] == pytest.approx(dyn["box_slide"]["predicted"], abs=2e-3)
    # e^(2k) h0 with h0 = 0.5 m, e = 0.6 (the scene's description); the time step adds a little
    assert dyn["ball_apexes"]["predicted"] == pytest.approx([0.18, 0.0648, 0.023328])
    for got, want in zip(dyn["ball_apexes"]["simulated"], dyn["ball_apexes"]["predicted"]):
        assert got == pytest.approx(want, abs=3e-3)
    assert dyn["incline_stick_displacement"] < 1e-6
    slide = dyn["incline_slide_acceleration"]
    g, th, mu = 9.81, math.radians(20.0), math.sqrt(0.2 * 0.5)
    assert slide["predicted"] == pytest.approx(g * (math.sin(th) - mu * math.cos(th)), rel=1e-6)
    assert slide["simulated"] == pytest.approx(slide["predicted"], rel=0.02)
    assert dyn["stack_drift"] < 1e-6
    spatial = report["spatial"]  # planned can grasps, twice their least squeeze: all hold
    assert spatial["planned_lifts_held"] == spatial["planned_lifts"] == 2
    mug = spatial["mug_lift"]  # its best planned grasp holds: a h^2 n (n + 1) / 2, as the fingers
    assert mug["status"] == "held" and mug["slip"] < 1e-9
    assert mug["lift"] == pytest.approx(spatial["mug_lift_rise_closed_form"], rel=1e-6)
    batch = report["batch"]
    assert batch["fractions"]["2"][0] == 0.0 and batch["fractions"]["3"][0] == 0.0
    sigma = 0.5 / math.sqrt(batch["batch"])
    for got, mu_ in zip(batch["fractions"]["2"], batch["mus"]):
        assert got == pytest.approx(2 * math.atan(mu_) / math.pi, abs=5 * sigma)
    assert batch["grasps_per_second"] > 0
    quality = report["quality"]  # closed forms derived in tests/grasp/test_quality.py
    assert quality["square_epsilon"] == pytest.approx(0.5 / math.sqrt(2.0), rel=1e-12)
    assert quality["disk_epsilon_error_below_cot"] < 1e-12  # ε = μ for μ <= cot(π/3)
    assert quality["disk_mu_0.3"]["isotropy"] == pytest.approx(1.0)


def test_report_control_section_matches_the_control_scenes(demo):
    """The control scenes (tests/control/test_control_scenes.py has the same checks)."""
    _, _, _, folder, summary = demo
    control = summary["report"]["control"]
    imp = control["impedance"]  # K (x_d - x_w) = 100 N/m x 5 cm = 5 N within 1 %
    assert imp["expected"] == pytest.approx(5.0, rel=1e-9)
    assert imp["force"] == pytest.approx(5.0, rel=1e-2)
    hybrid = control["hybrid"]  # f_d within 1 % at steady state, at the target, mu = 0.3
    assert hybrid["steady_force_error"] < 1e-2
    assert hybrid["final_y"] == pytest.approx(hybrid["target_y"], abs=1e-3)
    assert hybrid["sliding_friction_ratio"] == pytest.approx(0.3, rel=1e-3)
    schedule = control["schedule"]  # the switch at the controller call after first contact
    assert schedule["modes"] == ["approach", "press", "release"]
    h = 0.01  # the scene's timestep
    assert schedule["switch_times"][0] == pytest.approx(schedule["first_contact"] + h, abs=1e-9)
    wipe = control["dmp_wipe"]
    assert wipe["target_normal_force"] == pytest.approx(5.0, rel=1e-6)
    assert wipe["mean_normal_force"] == pytest.approx(5.0, rel=0.01)
    assert wipe["max_normal_force_error"] < 0.05  # DMP hybrid wipe: within 5 % of f_d
    assert wipe["max_tracking_error"] < 3e-3  # along the DMP path within a few mm
    assert wipe["in_contact_fraction"] == 1.0
    assert control["jacobian_transpose_tau"] == pytest.approx([-10.0, -10.0])
    page = (folder / "index.html").read_text(encoding="utf-8")
    for name in ("impedance_wall", "hybrid_wall", "mode_schedule", "dmp_wipe"):
        assert (folder / f"scene_{name}.png").is_file() and f"scene_{name}.png" in page


def test_sections_list_is_extensible(tmp_path):
    """A later part adds a section by appending one builder; the page shows it, escaped."""

    def extra(ctx: ReportContext) -> Section:
        return Section("extra", "Extra <section>", "§2.9", (f"out = {ctx.out.name}",))

    page, numbers = write_report(ReportContext(tmp_path, {}), [extra])
    html = page.read_text(encoding="utf-8")
    assert "Extra &lt;section&gt;" in html and f"out = {tmp_path.name}" in html
    assert set(numbers) == {"extra"} and numbers["extra"]["seconds"] >= 0
    assert extra not in SECTIONS


def test_open_without_a_browser_is_not_an_error(monkeypatch, tmp_path, capsys):
    import webbrowser

    def none(*args, **kwargs):
        raise webbrowser.Error("could not locate runnable browser")

    monkeypatch.setattr(webbrowser, "get", none)
    assert demo_module.open_in_browser(tmp_path / "index.html") is False
    assert "no web browser found" in capsys.readouterr().err


def test_open_uses_the_default_browser(monkeypatch, tmp_path):
    import webbrowser

    opened = []
    monkeypatch.setattr(webbrowser, "get", lambda *a: object())
    monkeypatch.setattr(webbrowser, "open", lambda url: opened.append(url) or True)
    assert demo_module.open_in_browser(tmp_path / "index.html") is True
    assert opened == [(tmp_path / "index.html").resolve().as_uri()]


def test_demo_accepts_open(monkeypatch):
    args = cli.build_parser().parse_args(["demo", "--out", "x", "--open"])
    assert args.open is True and args.out == "x"


def test_demo_planning_section(demo):
    """The notes' balancing example, as in tests/planning/test_balance.py (closed form)."""
    _, _, _, folder, summary = demo
    plan = summary["plan"]
    assert plan["status"] == "solved"
    assert plan["objective"] == pytest.approx(26.32842333, abs=1e-7)
    assert (folder / plan["figure"]).is_file()


def test_demo_push_planning_section(demo):
    """The shipped push plan (tests/planning/test_push_plan.py): reached, replayed to rounding."""
    _, _, _, folder, summary = demo
    plan = summary["plan_push"]
    assert plan["status"] == "solved" and plan["reached"] is True
    assert plan["final_error"][0] < 1e-9 and plan["final_error"][1] < 1e-9
    assert len(plan["faces"]) >= 2  # the detour switches faces
    assert (folder / plan["figure"]).is_file()


def test_demo_pivot_section(demo):
    """The shipped pivot plans (tests/planning/test_pivot.py checks the model by hand)."""
    _, _, _, folder, summary = demo
    pivot = summary["report"]["pivot"]
    for name in ("plan_pivot.yaml", "plan_pivot_finger.yaml"):
        plan = pivot[name]
        assert plan["status"] == "solved"
        assert plan["final_angle"] == pytest.approx(math.pi / 4, abs=1e-15)
        assert plan["corner_drift"] <= 1e-6 and plan["replay_error"] <= 1e-9
        assert plan["cone_margin"] >= -1e-9
    assert (folder / "plan_pivot.png").is_file() and (folder / "plan_pivot.gif").is_file()
    assert (folder / "plan_pivot_finger.png").is_file()


def test_demo_trajopt_sections(demo):
    """The two trajopt examples: the closed form of tests/planning/test_trajopt.py, the replay."""
    _, _, _, folder, summary = demo
    a = summary["report"]["trajopt_point_mass"]
    assert a["objective"] == pytest.approx(a["closed_form"], rel=5e-3)
    assert a["dynamics_residual"] < 1e-6 and a["complementarity"] < 1e-6
    b = summary["report"]["trajopt_push"]
    assert b["final_box_x"] == pytest.approx(0.3, abs=1e-8) and b["replay_error"] < 5e-3
    assert b["contact_changes"] >= 2
    for name in ("plan_trajopt_point_mass", "plan_trajopt_push"):
        assert (folder / f"{name}.png").is_file() and (folder / f"{name}.gif").is_file()


def test_demo_push_mpc_section(demo):
    """The tracked figure-eight over the demo's shortened duration."""
    _, _, _, folder, summary = demo
    mpc = summary["report"]["push_mpc"]
    assert mpc["duration"] < 10.0
    assert mpc["tracking"]["rms_position"] < 5e-3
    assert set(mpc["modes"]) <= {"sticking", "sliding_up", "sliding_down"}
    assert (folder / "push_mpc_figure8.png").is_file()


def test_trajopt_sections_without_casadi_say_how_to_install_it(monkeypatch, tmp_path):
    """`pip install . && contactmech demo` has no planning extra: the sections say so."""
    from contactmech.report import trajopt
    from contactmech.report.page import ReportContext

    monkeypatch.setattr(trajopt, "casadi_available", lambda: False)
    monkeypatch.setattr(trajopt, "trajopt_plans", None)  # would fail if called
    ctx = ReportContext(out=tmp_path, summary={})
    for build, key in (
        (trajopt.trajopt_point_mass_section, "trajopt_point_mass"),
        (trajopt.trajopt_push_section, "trajopt_push"),
    ):
        section = build(ctx)
        assert section.key == key and section.figures == ()
        assert "pip install 'contactmech[planning]'" in section.paragraphs[0]
        assert section.numbers == {"skipped": "needs contactmech[planning]"}


def test_demo_learning_section(demo):
    """Each environment's expert succeeds on its seeded episodes; the learned grasp quality
    ranks the held-out object's grasps better than chance."""
    _, _, _, folder, summary = demo
    learning = summary["report"]["learning"]
    for name in ("PlanarGrasp-v0", "PushToPose-v0", "ArmPush-v0"):
        assert learning["environments"][name]["expert_success"] == 1.0
    assert learning["environments"]["PlanarGrasp-v0"]["random_success"] <= 0.3
    grasp = learning["learned_grasp"]
    assert grasp["status"] == "trained" and grasp["roc_auc"] > 0.7
    assert grasp["accuracy"] > grasp["majority_accuracy"]
    assert (folder / "learning.png").is_file()


def test_demo_task_planning_section(demo):
    """The wide box needs a push and ends in force closure; under ±2 cm, ±15° the push-grasp
    captures >= 99 % of the seeded poses and the direct grasp its closed-form fraction
    (3.5 binomial standard errors)."""
    _, _, _, folder, summary = demo
    task = summary["report"]["task_planning"]
    assert task["wide_box"]["strategy"] == "push_then_grasp" and task["wide_box"]["force_closure"]
    cap = task["push_grasp"]
    assert cap["strategy"] == "push_grasp" and cap["push_grasp_rate"] >= 0.99
    assert abs(cap["direct_rate"] - cap["predicted_direct"]) <= 3.5 * cap["standard_error"]
    assert (folder / "plan_task_wide_box.png").is_file()


def test_learning_section_without_the_envs_extra_says_how_to_install_it(monkeypatch, tmp_path):
    """`pip install . && contactmech demo` has no envs extra: the section says so."""
    from contactmech.report import learning
    from contactmech.report.page import ReportContext

    monkeypatch.setattr(learning, "envs_available", lambda: False)
    monkeypatch.setattr(learning, "_episodes", None)  # would fail if called
    section = learning.learning_section(ReportContext(out=tmp_path, summary={}))
    assert section.key == "learning" and section.figures == ()
    assert "pip install 'contactmech[envs]'" in section.paragraphs[0]
