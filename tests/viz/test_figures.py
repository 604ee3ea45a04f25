"""Figures that tell the truth: what the grasp, simulation and push figures draw.

Reference values: the example grasps' verdicts (tests/grasp/test_closure.py); the hull
margin of a square is its inradius; GIF sizes follow from figure size times dpi.
"""

from __future__ import annotations

from importlib import resources

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from contactmech.files.grasp_file import load_grasps
from contactmech.grasp.closure import force_closure
from contactmech.viz.grasp import (
    label_offsets,
    origin_margin,
    plot_grasp,
    scaled_generators,
)


@pytest.fixture(scope="module")
def grasps():
    source = resources.files("contactmech") / "examples" / "grasps.yaml"
    with resources.as_file(source) as path:
        return {g.name: g for g in load_grasps(path)}


def test_margin_sign_agrees_with_force_closure(grasps):
    """Origin strictly inside the generators' hull <=> force closure (every example)."""
    for g in grasps.values():
        assert origin_margin(scaled_generators(g)).inside == force_closure(g).closed, g.name
    assert origin_margin(scaled_generators(grasps["disk-chord-below"])).margin < 0
    flat = origin_margin(scaled_generators(grasps["sphere-hard-antipodal"]))
    assert (flat.inside, flat.rank, flat.dim) == (False, 5, 6)


@settings(max_examples=40, deadline=None)
@given(
    st.floats(0.1, 10.0),
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_margin_is_positively_homogeneous_and_sees_a_shift(scale, shift):
    """margin(s P) = s margin(P); shifting the cube [-1, 1]^3 by more than 1 along an axis
    puts the origin outside."""
    cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    assert origin_margin(cube).margin == pytest.approx(1.0)
    assert origin_margin(scale * cube).margin == pytest.approx(scale)
    moved = cube + np.array(shift)
    assert origin_margin(moved).margin == pytest.approx(1.0 - np.abs(shift).max(), abs=1e-9)


def _faces(fig):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    return [c for ax in fig.axes for c in ax.collections if isinstance(c, Poly3DCollection)]


def test_hull_drawn_is_of_the_generators_alone(grasps):
    """No face of a drawn hull has the origin as a vertex (the old figure added it)."""
    for name in ("sphere-tripod", "pinch", "disk-chord-below"):
        fig = plot_grasp(grasps[name])
        assert _faces(fig), name
        for coll in _faces(fig):
            for face in np.asarray(coll._faces).reshape(-1, 3):
                assert np.linalg.norm(face) > 1e-9, name
        plt.close(fig)


def test_torsion_is_drawn_at_its_size(grasps):
    """Soft fingers with torsion 0.05 m on a unit sphere: the torque panel's rays end at
    |tau| / L <= mu-sized lever torques, not rescaled to length 1."""
    g = grasps["sphere-soft-antipodal"]
    gens = scaled_generators(g)
    fig = plot_grasp(g)
    torque_ax = fig.axes[2]
    ends = np.array([np.asarray(line.get_data_3d())[:, 1] for line in torque_ax.get_lines()])
    want = np.abs(gens[:, 3:]).max(axis=1)
    np.testing.assert_allclose(np.sort(np.abs(ends).max(axis=1)), np.sort(want))
    assert np.abs(ends).max() < 0.6  # mu = 0.5 lever torques and 0.05 torsion, L = 1
    assert "L = 1 m" in torque_ax.get_title()
    plt.close(fig)


def test_labels_of_coinciding_contacts_are_offset(grasps):
    g = grasps["modern-robotics-12.7"]  # C2 and C3 at (0, 1), C1 and C4 at (2, 0)
    assert label_offsets(g.points) == [0, 0, 1, 1]
    fig = plot_grasp(g)
    texts = {t.get_text(): t for t in fig.axes[0].texts if t.get_text().startswith("C")}
    offsets = {k: t.xyann for k, t in texts.items()}
    assert offsets["C2"] != offsets["C3"] and offsets["C1"] != offsets["C4"]
    plt.close(fig)


def test_no_contact_hull_is_drawn(grasps):
    fig = plot_grasp(grasps["modern-robotics-12.7"])
    labels = [p.get_label() for p in fig.axes[0].patches]
    assert "hull of contacts" not in labels
    plt.close(fig)


def test_simulation_panels_and_gif(tmp_path):
    from contactmech.dynamics.simulate import simulate
    from contactmech.files.scene_file import load_scene
    from contactmech.viz.animate import animate_scene
    from contactmech.viz.trajectory_panels import plot_trajectory_panels

    source = resources.files("contactmech") / "examples" / "scene_slide_bounce.yaml"
    with resources.as_file(source) as path:
        scene = load_scene(path)
    traj = simulate(scene, 0.4)
    fig = plot_trajectory_panels(scene, traj, tmp_path / "sim.png")
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["y (m)", "height y (m)", "speed |v| (m/s)", "energy (J)", "contacts"]
    ball = scene.names.index("ball")
    height = fig.axes[1].get_lines()[ball].get_ydata()
    np.testing.assert_allclose(height, traj.poses[:, ball, 1])
    frames = animate_scene(scene, traj, tmp_path / "sim.gif", fps=20)
    assert frames == 9  # 0.4 s at 20 frames per second, both ends
    with Image.open(tmp_path / "sim.gif") as gif:
        assert gif.n_frames == frames and gif.size == (480, 360)


def test_push_animation_is_wide_enough(tmp_path):
    from contactmech.files.push_file import load_push
    from contactmech.pushing.report import analyze_push
    from contactmech.viz.pushing import animate_push

    source = resources.files("contactmech") / "examples" / "push_line.yaml"
    with resources.as_file(source) as path:
        setup = load_push(path).setup
    report = analyze_push(setup)
    assert report.trajectory is not None
    animate_push(setup.slider, report.trajectory, tmp_path / "push.gif")
    with Image.open(tmp_path / "push.gif") as gif:
        assert gif.size == (480, 420)
