"""Compound bodies in space and the shipped mug (dynamics/spatial_mug.py,
SpatialShape.compound): mass properties against independent integrals, and the mug dropped
on a table coming to rest upright.

Sources: the compound's volume, centre of mass and inertia must equal trimesh's polyhedral
mass integrals (Mirtich, Fast and Accurate Computation of Polyhedral Mass Properties, 1996)
of the whole non-convex mug mesh (contactmech.grasp.mesh.mug_mesh), since the convex pieces
tile it exactly; two unit cubes side by side are a 1 x 1 x 2 box (I / m = diag(b² + c²,
a² + c², a² + b²) / 12). At rest on its floor the mug's centre of mass lies at its own
height above the floor, and the floor is level.
"""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
import trimesh

from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_mug import mug_shape
from contactmech.files.scene_file import load_scene
from contactmech.files.spatial_scene_file import spatial_scene_from_dict
from contactmech.grasp.mesh import mug_mesh
from contactmech.spatial import quaternion_to_matrix


def test_the_mug_pieces_have_the_mass_properties_of_the_mug_mesh() -> None:
    mesh = mug_mesh()
    solid = trimesh.Trimesh(mesh.vertices, mesh.faces)
    mug = mug_shape()
    assert len(mug.parts) == 49
    assert mug.volume == pytest.approx(float(solid.volume), rel=1e-12)
    np.testing.assert_allclose(mug.offset, solid.center_mass, atol=1e-15)
    np.testing.assert_allclose(mug.inertia_tensor, solid.moment_inertia / solid.mass, atol=1e-15)


def test_the_mug_with_a_handle_has_the_mass_properties_of_its_grasp_mesh() -> None:
    # the handle's struts are sunk 2 mm into the wall in both: the same shells, the same sums
    mesh = mug_mesh(handle=True)
    solid = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    mug = (
        spatial_scene_from_dict(
            {
                "dimension": 3,
                "bodies": [
                    {
                        "name": "mug",
                        "shape": {"type": "mug", "handle": True},
                        "mass": 0.3,
                        "position": [0, 0, 0.1],
                    }
                ],
            }
        )
        .bodies[0]
        .shape
    )
    assert len(mug.parts) == 52 and mug.offset[0] > 0.004  # the handle on +x
    assert mug.volume == pytest.approx(float(solid.volume), rel=1e-12)
    np.testing.assert_allclose(mug.offset, solid.center_mass, atol=1e-15)
    np.testing.assert_allclose(mug.inertia_tensor, solid.moment_inertia / solid.mass, atol=1e-15)


def test_a_compound_of_two_cubes_is_a_long_box_in_a_scene_file() -> None:
    cube = {"type": "box", "size": [0.1, 0.1, 0.1]}
    scene = spatial_scene_from_dict(
        {
            "dimension": 3,
            "bodies": [
                {
                    "name": "pair",
                    "mass": 2.0,
                    "position": [0, 0, 0.1],
                    "shape": {
                        "type": "compound",
                        "parts": [
                            {"shape": cube, "position": [0, 0, 0.05]},
                            {"shape": cube, "position": [0, 0, -0.05], "orientation": [0, 0, 0, 1]},
                        ],
                    },
                }
            ],
        }
    )
    a, b, c = 0.1, 0.1, 0.2
    expected = 2.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) / 12
    np.testing.assert_allclose(scene.bodies[0].inertia, expected, atol=1e-15)


def test_the_shipped_mug_dropped_tilted_comes_to_rest_upright_on_the_table() -> None:
    with resources.as_file(
        resources.files("contactmech") / "examples" / "scene3d_mug_drop.yaml"
    ) as path:
        scene = load_scene(path)
    traj = simulate(scene)
    mug = scene.bodies[0].shape
    assert traj.lcp_failures == 0
    assert traj.poses[-1, 0, 2] == pytest.approx(mug.offset[2], abs=1e-6)  # floor on the table
    assert quaternion_to_matrix(traj.poses[-1, 0, 3:])[2, 2] > 1 - 1e-9  # upright
    assert np.abs(traj.twists[-1, 0]).max() < 1e-6
    assert traj.contact_counts[-1] == 4  # the floor's face manifold
