"""Triangle meshes: the generated mug, trimesh files, thin walls, warnings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.grasp.mesh import load_mesh, mesh_solid, mug_mesh
from contactmech.grasp.synthesis import plan_grasps, sample_antipodal_grasps

trimesh = pytest.importorskip("trimesh")

R, H, W, N = 0.04, 0.1, 0.005, 48


def _faceted_volume() -> float:
    """A regular N-gon of circumradius r has area (N/2) r^2 sin(2 pi/N): the mug is the outer
    prism minus the inner cavity, both with that cross-section."""
    k = N / 2 * math.sin(2 * math.pi / N)
    return k * (R * R * H - (R - W) ** 2 * (H - W))


def test_mug_is_closed_and_has_the_faceted_volume():
    mug = mug_mesh(R, H, W, N)
    assert mug.watertight
    a, b, c = (mug.vertices[mug.faces[:, i]] for i in range(3))
    volume = (a * np.cross(b, c)).sum() / 6.0
    assert volume == pytest.approx(_faceted_volume(), rel=1e-12)
    assert np.allclose(mug.centroid[:2], 0.0, atol=1e-15)
    assert trimesh.Trimesh(mug.vertices, mug.faces).is_watertight


def test_samples_lie_on_faces_with_their_inward_normals():
    mug = mug_mesh()
    p, n = mug.sample_boundary(400, np.random.default_rng(0))
    a = mug.vertices[mug.faces[:, 0]]
    fn = mug.inward_normals
    same = np.abs(n @ fn.T - 1.0) < 1e-12  # (400, F): faces with this normal
    plane = np.abs(((p[:, None, :] - a[None]) * fn[None]).sum(axis=2))
    assert np.all(np.where(same, plane, np.inf).min(axis=1) < 1e-12)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    # inward: the outer wall's normals point to the axis, the base's up
    side = np.abs(n[:, 2]) < 1e-9
    outer = side & (np.linalg.norm(p[:, :2], axis=1) > R - W / 2)
    assert np.all((p[outer, :2] * n[outer, :2]).sum(axis=1) < 0)
    base = np.abs(p[:, 2]) < 1e-15
    assert np.all(n[base, 2] == 1.0)


def test_jaws_on_the_outer_wall_close_through_the_wall_only():
    """mu -> 0, rays from the outer wall above the floor along the normal: the first exit is
    the inner wall, at the distance between parallel facets w cos(pi / N) (a little more near
    a seam, where the ray reaches the next inner facet), never across the cup. Below the floor
    (z < w) the ray crosses the solid base: 2 R cos(pi / N)."""
    mug = mug_mesh(R, H, W, N)
    p, n, w = sample_antipodal_grasps(mug, 1500, 1e-12, None, np.random.default_rng(1))
    side = (np.abs(n[:, 0, 2]) < 1e-9) & (np.linalg.norm(p[:, 0, :2], axis=1) > R - W / 2)
    wall = side & (p[:, 0, 2] > W)
    assert wall.sum() > 300
    facets = W * math.cos(math.pi / N)
    assert np.all(w[wall] >= facets - 1e-12) and np.all(w[wall] < 1.02 * W)
    assert np.median(w[wall]) == pytest.approx(facets, rel=1e-9)
    floor = side & (p[:, 0, 2] < W)
    assert floor.any() and np.allclose(w[floor], 2 * R * math.cos(math.pi / N), rtol=1e-9)


def test_stl_round_trip_and_open_mesh_warning(tmp_path):
    mug = mug_mesh()
    path = tmp_path / "mug.stl"
    trimesh.Trimesh(mug.vertices, mug.faces).export(path)
    loaded = load_mesh(path)
    assert loaded.watertight and len(loaded.faces) == len(mug.faces)
    open_path = tmp_path / "open.stl"
    trimesh.Trimesh(mug.vertices, mug.faces[:-4]).export(open_path)
    with pytest.warns(UserWarning, match="not watertight"):
        holed = load_mesh(open_path)
    assert not holed.watertight
    plan = plan_grasps(holed, mu=0.5, samples=60, top=1)  # still works
    assert plan.grasps and plan.grasps[0].force_closure


def test_bad_meshes_are_input_errors():
    with pytest.raises(InputError, match="faces"):
        mesh_solid(np.zeros((3, 3)), [[0, 1, 5]])
    with pytest.raises(InputError, match="faces"):
        mesh_solid(np.zeros((3, 3)), [[0, 1, 2]])  # zero area
    with pytest.raises(InputError, match="wall"):
        mug_mesh(radius=0.01, wall=0.02)
