"""Clouds from depth images, normals, voxels and depth files, checked against constructions."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from contactmech.errors import FileFormatError, InputError
from contactmech.perception import (
    Camera,
    depth_to_points,
    estimate_normals,
    read_depth,
    render_depth,
    voxel_downsample,
    write_depth_png,
)


def test_depth_to_points_lies_on_the_rendered_plane():
    """Back-projecting the rendering of the table z = 0 seen from 0.8 m gives points on it,
    with normals +z (facing the camera; Hoppe et al. 1992's local planes)."""
    cam = Camera.look_at([0.3, -0.2, 0.8], [0, 0, 0], width=80, height=60, fx=70.0)
    table = trimesh.Trimesh(
        [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]], [[0, 1, 2], [0, 2, 3]]
    )
    d = render_depth(table, cam)
    p = depth_to_points(d, cam)
    assert len(p) == 80 * 60 and np.abs(p[:, 2]).max() < 1e-12
    n = estimate_normals(p, k=8, viewpoint=cam.center)
    assert np.allclose(n, [0, 0, 1], atol=1e-9)


def test_voxel_centroids_and_normals():
    rng = np.random.default_rng(0)
    p = rng.random((500, 3))
    (down,) = voxel_downsample(p, 0.5)
    assert len(down) == 8  # the unit cube in eight 0.5 m cells
    cells = np.floor(p / 0.5).astype(int)
    key = cells @ [4, 2, 1]
    want = np.array([p[key == k].mean(axis=0) for k in np.unique(key)])
    assert np.allclose(np.sort(down, axis=0), np.sort(want, axis=0))
    _, normals = voxel_downsample(p, 0.5, normals=np.tile([0, 0, 2.0], (500, 1)))
    assert np.allclose(normals, [0, 0, 1])


def test_depth_files_round_trip(tmp_path):
    """16-bit PNG in millimetres (the TUM RGB-D / Kinect convention) and .npy in metres."""
    depth = np.array([[0.0, 1.2344], [0.5, 65.535]])
    read = read_depth(write_depth_png(tmp_path / "d.png", depth))
    assert read.tolist() == [[0.0, 1.234], [0.5, 65.535]]
    np.save(tmp_path / "d.npy", depth)
    assert np.array_equal(read_depth(tmp_path / "d.npy"), depth)
    with pytest.raises(InputError, match="depth"):
        write_depth_png(tmp_path / "big.png", [[70.0]])
    np.save(tmp_path / "bad.npy", np.array([[np.nan]]))
    with pytest.raises(InputError, match="depth"):
        read_depth(tmp_path / "bad.npy")
    (tmp_path / "x.png").write_bytes(b"not a png")
    with pytest.raises(FileFormatError):
        read_depth(tmp_path / "x.png")
    with pytest.raises(FileFormatError):
        read_depth(tmp_path / "d.tiff")
