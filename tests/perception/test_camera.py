"""Cameras: the pinhole model and Brown–Conrady distortion (OpenCV's ``projectPoints``)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.perception import Camera, look_at_pose

quat = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1)


@settings(max_examples=40, deadline=None)
@given(
    quat,
    st.lists(st.floats(-1, 1), min_size=3, max_size=3),
    st.lists(st.floats(-0.05, 0.05), min_size=5, max_size=5),
    st.integers(0, 2**31),
)
def test_project_then_unproject_round_trips(q, t, dist, seed):
    """Round trip to 1e-9, with and without lens distortion, any pose; the points are inside
    the image, where lenses of |k|, |p| <= 0.05 are monotone (so invertible)."""
    from contactmech.spatial import quaternion_to_matrix

    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = quaternion_to_matrix(np.array(q)), t
    rng = np.random.default_rng(seed)
    for distortion in (None, dist):
        cam = Camera(525.0, 520.0, 319.5, 239.5, 640, 480, pose=pose, distortion=distortion)
        z = rng.uniform(0.3, 3.0, 20)
        xy = rng.uniform([-0.6, -0.45], [0.6, 0.45], (20, 2)) * z[:, None]
        local = np.column_stack([xy, z])
        world = local @ pose[:3, :3].T + pose[:3, 3]
        uv = cam.project(world)
        back = cam.unproject(uv, local[:, 2])
        assert np.abs(back - world).max() < 1e-9


def test_pinhole_closed_form_and_behind_camera():
    cam = Camera(500.0, 400.0, 10.0, 20.0, 64, 48)
    uv = cam.project([[0.2, -0.1, 2.0], [0.0, 0.0, -1.0]])
    assert uv[0].tolist() == [10 + 500 * 0.1, 20 - 400 * 0.05]
    assert np.isnan(uv[1]).all()  # behind the camera: no image


def test_distortion_matches_opencv_formula():
    """k1 = 0.1 alone: x'' = x' (1 + k1 r^2) (Brown 1966), tangential p1 terms by hand."""
    cam = Camera(1.0, 1.0, 0.0, 0.0, 10, 10, distortion=[0.1, 0, 0, 0, 0])
    assert cam.project([[0.3, 0.4, 1.0]])[0] == pytest.approx([0.3 * 1.025, 0.4 * 1.025])
    cam = Camera(1.0, 1.0, 0.0, 0.0, 10, 10, distortion=[0, 0, 0.01, 0, 0])
    x, y = 0.3, 0.4
    want = [x + 2 * 0.01 * x * y, y + 0.01 * (0.25 + 2 * y * y)]
    assert cam.project([[x, y, 1.0]])[0] == pytest.approx(want)


def test_look_at_axes():
    """OpenCV axes: z towards the target, y down (against up), x right; right-handed."""
    T = look_at_pose([1, 0, 0], [0, 0, 0], up=[0, 0, 1])
    R = T[:3, :3]
    assert R[:, 2].tolist() == [-1, 0, 0]
    assert R[:, 1].tolist() == [0, 0, -1]
    assert np.linalg.det(R) == pytest.approx(1.0)
    cam = Camera.look_at([1, 0, 0], [0, 0, 0], width=100, height=80, fx=50.0)
    u, v = cam.project([[0, 0, 0.1]])[0]  # above the target: higher in the image (smaller v)
    assert u == pytest.approx(49.5) and v < 39.5


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"fx": float("nan")}, "fx"),
        ({"fx": -1.0}, "fx"),
        ({"width": 0}, "width"),
        ({"pose": np.diag([1.0, 1, -1, 1])}, "pose"),
        ({"distortion": [0, 0, 0]}, "distortion"),
    ],
)
def test_bad_cameras_name_the_field(kwargs, field):
    args = {"fx": 500.0, "fy": 500.0, "cx": 1.0, "cy": 1.0, "width": 4, "height": 4}
    args.update(kwargs)
    with pytest.raises(InputError, match=field):
        Camera(**args)


def test_look_at_degenerate():
    with pytest.raises(InputError, match="look_at"):
        look_at_pose([0, 0, 1], [0, 0, 1])
    with pytest.raises(InputError, match="up"):
        look_at_pose([0, 0, 1], [0, 0, 0], up=[0, 0, 1])
