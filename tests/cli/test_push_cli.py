"""``contactmech push FILE [--json] [--plot FILE.png] [--animate FILE.gif]``.

The JSON contract of docs/file-formats.md and the example's numbers, figures, and bad input: exit
status 2 with exactly one line on stderr naming the field, never a traceback.
"""

from __future__ import annotations

import copy
import importlib.resources
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import contactmech.cli as cli

EXAMPLES = importlib.resources.files("contactmech") / "examples"
ISSUE_KEYS = {"limit_surface", "mode", "twist", "motion_cone", "trajectory"}
SQUARE_C = 0.09 * (math.sqrt(2) + math.log(1 + math.sqrt(2))) / 6  # Lynch et al. 1992


def _available(name: str) -> bool:
    return importlib.util.find_spec(f"contactmech.cli.{name}") is not None


@pytest.fixture
def run_cli(monkeypatch, run_cli):
    """The shared ``run_cli`` (tests/conftest.py) with the available subcommands only."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", tuple(n for n in cli.SUBCOMMANDS if _available(n)))
    return run_cli


@pytest.fixture
def example_file():
    """Path of a shipped example (as a real file)."""
    stack = []

    def get(name: str) -> Path:
        ctx = importlib.resources.as_file(EXAMPLES / name)
        stack.append(ctx)
        return ctx.__enter__()

    yield get
    for ctx in stack:
        ctx.__exit__(None, None, None)


def _square_doc() -> dict:
    return yaml.safe_load((EXAMPLES / "push_square.yaml").read_text())


def _write(tmp_path: Path, doc: dict, name: str = "push.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return path


def lsm_sticking(c, r, vp):
    """Lynch, Salisbury & Mason (1992) sticking twist at the centre of friction."""
    x, y = r
    den = c * c + x * x + y * y
    vx = ((c * c + x * x) * vp[0] + x * y * vp[1]) / den
    vy = (x * y * vp[0] + (c * c + y * y) * vp[1]) / den
    return [vx, vy, (x * vy - y * vx) / (c * c)]


def test_json_of_the_issue_example(run_cli, example_file):
    """push_square.yaml: f_max = 0.35·1.053·9.81 = 3.6155 N, τ_max = 0.12449 N m,
    c = 0.034434 m; sticking, with the closed-form twist; the motion cone edges are the
    contact velocities of the ellipsoid edge twists ∝ (f_x, f_y, (x f_y - y f_x)/c²)."""
    status, out, err = run_cli("push", example_file("push_square.yaml"), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert ISSUE_KEYS <= set(data)
    ls = data["limit_surface"]
    assert {"f_max", "tau_max", "c"} <= set(ls)
    assert ls["f_max"] == pytest.approx(3.6155, abs=5e-5)
    assert ls["tau_max"] == pytest.approx(0.12449, abs=5e-6)
    assert ls["c"] == pytest.approx(0.034434, abs=5e-7)
    assert data["mode"] == "sticking"
    r = np.array([-0.045, 0.02])
    assert data["twist"] == pytest.approx(lsm_sticking(SQUARE_C, r, [0.05, 0.0]), rel=1e-10)
    cone = np.array(data["motion_cone"])
    assert cone.shape == (2, 2)
    for row, side in zip(cone, (1.0, -1.0)):  # left edge n + μ t, then right edge
        f = np.array([1.0, side * 0.3])
        tw = np.array([f[0], f[1], (r[0] * f[1] - r[1] * f[0]) / SQUARE_C**2])
        vc = np.array([tw[0] - tw[2] * r[1], tw[1] + tw[2] * r[0]])
        assert row == pytest.approx(vc / np.linalg.norm(vc), abs=1e-12)
    rows = np.array(data["trajectory"])
    assert rows.shape == (201, 4)  # [t, x, y, θ], 2 s in steps of 0.01
    assert rows[0].tolist() == [0.0, 0.0, 0.0, 0.0]
    assert rows[:, 0] == pytest.approx(0.01 * np.arange(201), abs=1e-12)
    # first step: exp of the closed-form twist for 0.01 s (θ = ω h)
    assert rows[1, 3] == pytest.approx(0.01 * data["twist"][2], rel=1e-12)
    assert np.all(np.diff(rows[:, 3]) < 0)  # turning clockwise


def test_two_contacts_give_stable(run_cli, example_file):
    """push_line.yaml: tan β = 0.2 < min(μ, d/l) = 0.3 → stable, the slider translates with
    the pusher; the stable directions are |β| <= atan 0.3."""
    status, out, err = run_cli("push", example_file("push_line.yaml"), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert ISSUE_KEYS <= set(data)
    assert data["stable"] is True and data["mode"] == "sticking"
    assert data["twist"] == pytest.approx([0.05, 0.01, 0.0], abs=1e-15)
    [interval] = data["stable_velocities"]["translation_direction_intervals"]
    assert interval == pytest.approx([-math.atan(0.3), math.atan(0.3)], abs=2e-7)
    # the motion cone of a flat pusher: the stable translations, edges (left, right)
    edge = 1.0 / math.sqrt(1.0 + 0.3**2)
    np.testing.assert_allclose(
        data["motion_cone"], [[edge, 0.3 * edge], [edge, -0.3 * edge]], atol=2e-7
    )
    assert np.array(data["motion_cone_twists"]).shape == (4, 3)
    rows = np.array(data["trajectory"])
    assert rows[-1] == pytest.approx([2.0, 0.1, 0.02, 0.0], abs=1e-12)


def test_no_duration_gives_an_empty_trajectory(run_cli, example_file):
    """push_disk.yaml (exact surface, no duration): the normal push through the centre with a
    tangential part sticks; no trajectory."""
    status, out, _ = run_cli("push", example_file("push_disk.yaml"), "--json")
    assert status == 0
    data = json.loads(out)
    assert data["trajectory"] == [] and data["mode"] == "sticking"
    assert data["limit_surface"]["c"] == pytest.approx(2 / 3 * 0.05, rel=1e-12)
    assert data["twist"][0] == pytest.approx(0.04, rel=1e-12)  # v_cx = v_x at (-R, 0)


def test_text_output(run_cli, example_file):
    status, out, err = run_cli("push", example_file("push_square.yaml"))
    assert status == 0 and err == ""
    assert "f_max = 3.6155 N" in out and "c = 0.034434 m" in out and "mode=sticking" in out


def test_plot_writes_two_pngs(run_cli, example_file, tmp_path):
    status, out, err = run_cli(
        "push", example_file("push_square.yaml"), "--json", "--plot", tmp_path / "figs" / "out.png"
    )
    assert status == 0 and err == ""
    data = json.loads(out)  # stdout stays pure JSON
    for name in ("out.png", "out_limit_surface.png"):
        path = tmp_path / "figs" / name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000
        assert str(path) in data["figures"]


def test_animate_writes_a_gif(run_cli, tmp_path):
    doc = _square_doc()
    doc["duration"], doc["timestep"] = 0.2, 0.02
    status, _, err = run_cli("push", _write(tmp_path, doc), "--animate", tmp_path / "a.gif")
    assert status == 0, err
    assert (tmp_path / "a.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")


def test_animate_needs_a_duration(run_cli, example_file, tmp_path):
    status, _, err = run_cli(
        "push", example_file("push_disk.yaml"), "--animate", tmp_path / "a.gif"
    )
    assert status == 2 and len(err.splitlines()) == 1 and "'duration'" in err
    assert not (tmp_path / "a.gif").exists()


def _bad(path: tuple[str, ...], value) -> dict:
    doc = copy.deepcopy(_square_doc())
    cur = doc
    for key in path[:-1]:
        cur = cur[key]
    cur[path[-1]] = value
    return doc


BAD_DOCS = [
    # (id, document, substrings of the stderr line)
    ("negative-mass", _bad(("slider", "mass"), -1.0), ["'mass'", "slider"]),
    ("negative-mu", _bad(("pusher", "mu"), -0.3), ["'mu'", "pusher"]),
    ("negative-mu-ground", _bad(("slider", "mu_ground"), -0.1), ["'mu_ground'"]),
    ("off-boundary", _bad(("pusher", "contacts"), [[-0.03, 0.02]]), ["'contacts'", "boundary"]),
    ("corner", _bad(("pusher", "contacts"), [[-0.045, -0.045]]), ["'contacts'", "corner"]),
    ("unknown-shape", _bad(("slider", "shape"), {"type": "star"}), ["'type'", "star"]),
    ("unknown-key", _bad(("pusher", "speed"), 1.0), ["'speed'", "unknown key"]),
    ("unknown-top-key", _bad(("colour",), "red"), ["'colour'", "unknown key"]),
    ("unknown-model", _bad(("limit_surface",), "round"), ["'limit_surface'"]),
    ("three-contacts", _bad(("pusher", "contacts"), [[-0.045, 0]] * 3), ["'contacts'"]),
]


@pytest.mark.parametrize(("name", "doc", "needles"), BAD_DOCS, ids=[b[0] for b in BAD_DOCS])
@pytest.mark.parametrize("as_json", [False, True])
def test_bad_input_one_line_exit_2(run_cli, tmp_path, name, doc, needles, as_json):
    path = _write(tmp_path, doc, f"{name}.yaml")
    status, out, err = run_cli("push", path, *(["--json"] if as_json else []))
    _one_error_line(status, out, err, [f"{name}.yaml", *needles])


def _one_error_line(status, out, err, needles):
    assert status == 2
    assert out == ""
    assert err.endswith("\n") and len(err.splitlines()) == 1, err
    assert "Traceback" not in err and "internal error" not in err
    assert err.startswith("contactmech push: error: ")
    for needle in needles:
        assert needle in err, (needle, err)


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        ("slider: {shape: [unclosed\n", ["malformed YAML", "line"]),
        (
            "slider: {shape: {type: box, size: [0.09, 0.09]}, mass: .nan, mu_ground: 0.35}\n"
            "pusher: {mu: 0.3, contacts: [[-0.045, 0.0]], velocity: [0.05, 0.0]}\n",
            ["'mass'", "finite"],
        ),
        (
            "slider: {shape: {type: box, size: [0.09, 0.09]}, mass: 1, mu_ground: 0.35}\n"
            "pusher: {mu: 0.3, contacts: [[-0.045, .nan]], velocity: [0.05, 0.0]}\n",
            ["'contacts'", "finite"],
        ),
        ("- 1\n", ["top level"]),
        ("pusher: {}\n", ["'slider'", "required"]),
    ],
    ids=["malformed", "nan-mass", "nan-contact", "not-a-mapping", "missing-slider"],
)
def test_bad_text_one_line_exit_2(run_cli, tmp_path, text, needles):
    path = tmp_path / "doc.yaml"
    path.write_text(text)
    status, out, err = run_cli("push", path, "--json")
    _one_error_line(status, out, err, needles)


def test_missing_file(run_cli, tmp_path):
    status, out, err = run_cli("push", tmp_path / "nope.yaml", "--json")
    _one_error_line(status, out, err, ["nope.yaml", "no such file"])


def test_json_file_nan(run_cli, tmp_path):
    doc = _square_doc()
    path = tmp_path / "push.json"
    path.write_text(json.dumps(doc).replace("1.053", "NaN"))
    status, out, err = run_cli("push", path, "--json")
    _one_error_line(status, out, err, ["'mass'"])


def test_two_contact_plot_and_animation(run_cli, tmp_path):
    """The flat pusher (push_line.yaml, shortened) draws and animates too."""
    doc = yaml.safe_load((EXAMPLES / "push_line.yaml").read_text())
    doc["duration"], doc["timestep"] = 0.1, 0.02
    path = _write(tmp_path, doc)
    status, _, err = run_cli(
        "push", path, "--plot", tmp_path / "line.png", "--animate", tmp_path / "line.gif"
    )
    assert status == 0, err
    assert (tmp_path / "line.png").is_file() and (tmp_path / "line_limit_surface.png").is_file()
    assert (tmp_path / "line.gif").read_bytes()[:3] == b"GIF"


def test_slider_frame_file_gives_the_closed_form_arc(run_cli, tmp_path):
    """frame: slider and a sticking push: the JSON trajectory ends at exp(T ξ) of the
    closed-form twist (body twist at the centre of friction = the frame origin here):
    θ = ω T and (x, y) = V(ωT) (v_x, v_y) T with V = [[sin φ, cos φ - 1], [1 - cos φ, sin φ]]/φ."""
    doc = _square_doc()
    doc["pusher"]["frame"] = "slider"
    status, out, err = run_cli("push", _write(tmp_path, doc), "--json")
    assert status == 0, err
    data = json.loads(out)
    vx, vy, w = lsm_sticking(SQUARE_C, [-0.045, 0.02], [0.05, 0.0])
    phi = 2.0 * w
    x = (math.sin(phi) * vx + (math.cos(phi) - 1) * vy) * 2.0 / phi
    y = ((1 - math.cos(phi)) * vx + math.sin(phi) * vy) * 2.0 / phi
    assert data["trajectory"][-1] == pytest.approx([2.0, x, y, phi], abs=1e-9)
    assert data["trajectory_status"] == "completed"


def test_demo_section_summary(demo_run):
    """The pushing section's summary (push_summary, in the session's demo run of
    tests/cli/conftest.py) has one entry per shipped push file, under "push"."""
    summary = demo_run.summary["push"]
    assert set(summary) == {"push_disk.yaml", "push_line.yaml", "push_square.yaml"}
    square = summary["push_square.yaml"]
    assert square["limit_surface"]["c"] == pytest.approx(SQUARE_C, rel=1e-12)
    assert square["mode"] == "sticking" and summary["push_line.yaml"]["stable"] is True
    assert square["figures"] == ["push_square.png", "push_square_limit_surface.png"]
    for entry in summary.values():
        assert all((demo_run.folder / f).is_file() for f in entry["figures"])
    assert "push_square.yaml" in demo_run.stdout


def _force_doc(force) -> dict:
    """push_disk.yaml with the velocity replaced by a pusher force."""
    doc = yaml.safe_load((EXAMPLES / "push_disk.yaml").read_text())
    del doc["pusher"]["velocity"]
    doc["pusher"]["force"] = force
    return doc


def test_force_control_reports_twist_and_mode(run_cli, tmp_path):
    """A 3 N force through the disk's centre (μ m g = 0.4 · 0.5 · 9.81 = 1.962 N): it sticks
    and the disk translates, unit twist (1, 0, 0), load factor 3 / 1.962 (symmetry)."""
    status, out, err = run_cli("push", _write(tmp_path, _force_doc([3.0, 0.0])), "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert data["mode"] == "sticking" and data["moves"] is True
    assert data["twist"] == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    assert data["load_factor"] == pytest.approx(3.0 / (0.4 * 0.5 * 9.81), rel=1e-9)
    assert data["applied_force"] == data["contact_force"] == [3.0, 0.0]
    assert np.array(data["motion_cone"]).shape == (2, 2) and data["trajectory"] == []


def test_force_control_text_and_plot(run_cli, tmp_path):
    path = _write(tmp_path, _force_doc([2.0, 1.5]))  # outside the cone (μ = 0.5): slides
    status, out, err = run_cli("push", path, "--plot", tmp_path / "f.png")
    assert status == 0, err
    assert "mode=sliding_left" in out and "force control" in out
    assert (tmp_path / "f.png").is_file() and (tmp_path / "f_limit_surface.png").is_file()


@pytest.mark.parametrize(
    ("extra", "needle"),
    [({"velocity": [0.04, 0.0]}, "'velocity'"), ({"force": [1.0]}, "'force'")],
)
def test_bad_force_files_exit_2(run_cli, tmp_path, extra, needle):
    doc = _force_doc([3.0, 0.0])
    doc["pusher"].update(extra)
    status, out, err = run_cli("push", _write(tmp_path, doc), "--json")
    _one_error_line(status, out, err, [needle])
