"""Depth rendering: exact depths by construction, the z-buffer, noise models."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from contactmech.errors import InputError
from contactmech.perception import Camera, DepthNoise, render, render_depth


def test_plane_at_one_metre_renders_to_exactly_one():
    """Issue §4: a plane at z = 1 m in the camera frame renders to 1 m exactly, every pixel
    (1/z interpolated from equal vertex depths is exact)."""
    cam = Camera(300.0, 300.0, 159.5, 119.5, 320, 240)  # identity pose: looks along +z
    plane = trimesh.Trimesh(
        [[-5, -5, 1.0], [5, -5, 1.0], [5, 5, 1.0], [-5, 5, 1.0]], [[0, 1, 2], [0, 2, 3]]
    )
    d = render_depth(plane, cam)
    assert np.all(d == 1.0)


def test_tilted_plane_depth_is_exact_along_each_ray():
    """A plane z = 1 + 0.5 x (camera frame): along the ray (x', y', 1) the depth is
    z = 1 / (1 - 0.5 x') exactly (the ray meets the plane there)."""
    cam = Camera(100.0, 100.0, 31.5, 23.5, 64, 48)
    v = np.array([[-3, -3, -0.5], [3, -3, 2.5], [3, 3, 2.5], [-3, 3, -0.5]], float)
    d = render_depth(trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]]), cam)
    u = (np.arange(64) - 31.5) / 100.0
    want = 1.0 / (1.0 - 0.5 * u)
    assert np.abs(d - want[None, :]).max() < 1e-12


def test_zbuffer_nearest_wins_and_labels():
    cam = Camera.look_at([0, 0, 2], [0, 0, 0], up=[0, 1, 0], width=40, height=30, fx=40.0)
    far = trimesh.creation.box([4.0, 4.0, 0.1])
    near = trimesh.creation.box([0.2, 0.2, 0.2])
    frame = render([far, (near, np.eye(4))], cam)
    assert frame.depth[15, 20] == pytest.approx(1.9)
    assert frame.object_index[15, 20] == 1 and frame.object_index[0, 0] == 0
    assert frame.cos_incidence[15, 20] == pytest.approx(1.0, abs=1e-3)


def test_nothing_seen_is_zero_and_behind_is_clipped():
    cam = Camera.look_at([0, 0, 2], [0, 0, 0], up=[0, 1, 0], width=8, height=6, fx=8.0)
    behind = trimesh.creation.box([0.5, 0.5, 0.5])
    behind.apply_translation([0, 0, 4])
    assert not render_depth(behind, cam).any()
    # a floor that passes under the camera and behind it: clipped, no crash, all seen
    floor = trimesh.Trimesh(
        [[-9, -9, 0], [9, -9, 0], [9, 9, 0], [-9, 9, 0]], [[0, 1, 2], [0, 2, 3]]
    )
    side = Camera.look_at([0, 0, 0.5], [1, 0, 0.3], width=16, height=12, fx=10.0)
    d = render_depth(floor, side)
    assert (d[-1] > 0).all() and np.isfinite(d).all()


def test_noise_models():
    """σ(z) = k z²: the sample std of a plane at 2 m matches k·4 within 5 %; quantisation to
    1 mm; dropout removes about the given fraction; all reproducible from the seed."""
    cam = Camera(200.0, 200.0, 99.5, 99.5, 200, 200)
    plane = trimesh.Trimesh(
        [[-9, -9, 2.0], [9, -9, 2.0], [9, 9, 2.0], [-9, 9, 2.0]], [[0, 1, 2], [0, 2, 3]]
    )
    d = render_depth(plane, cam, DepthNoise(gaussian=0.002), seed=1)
    assert d.std() == pytest.approx(0.008, rel=0.05)
    q = render_depth(plane, cam, DepthNoise(gaussian=0.002, quantum=0.001), seed=1)
    assert np.allclose(q * 1000, np.rint(q * 1000))
    gone = render_depth(plane, cam, DepthNoise(dropout=0.3), seed=2)
    assert (gone == 0).mean() == pytest.approx(0.3, abs=0.02)
    again = render_depth(plane, cam, DepthNoise(dropout=0.3), seed=2)
    assert np.array_equal(gone, again)


def test_grazing_and_edge_dropout():
    cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=60, height=40, fx=50.0)
    box = trimesh.creation.box([0.3, 0.3, 0.3])
    box.apply_transform(trimesh.transformations.rotation_matrix(math.radians(80), [1, 0, 0]))
    clean = render(box, cam)
    grazing = render_depth(box, cam, DepthNoise(grazing_angle=math.radians(60)))
    steep = (clean.depth > 0) & (clean.cos_incidence < math.cos(math.radians(60)))
    assert steep.any() and not grazing[steep].any()
    edges = render_depth(box, cam, DepthNoise(edge_jump=0.01, edge_dropout=1.0))
    border = (clean.depth > 0) & (np.roll(clean.depth, 1, axis=1) == 0)
    assert border.any() and not edges[border].any()


def test_bad_objects():
    cam = Camera(1.0, 1.0, 0.0, 0.0, 2, 2)
    with pytest.raises(InputError, match="objects"):
        render([], cam)
    with pytest.raises(InputError, match="objects"):
        render(["box"], cam)
    with pytest.raises(InputError, match="grazing_angle"):
        DepthNoise(grazing_angle=2.0)
