"""Convex meshes in the 3-D step (spatial_bodies.SpatialShape.mesh): mass properties against
closed forms, the refusal of non-convex meshes, and a dropped prism coming to rest flat.

Closed forms: a solid box of sides (a, b, c) has I / m = diag(b² + c², a² + c², a² + b²) / 12;
a regular tetrahedron's centre of mass is the mean of its vertices.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.errors import InputError
from contactmech.files.scene_file import load_scene
from contactmech.spatial import quaternion_to_matrix


def test_a_box_given_as_vertices_has_the_box_inertia_about_its_centre() -> None:
    corners = np.array([[x, y, z] for x in (0, 0.1) for y in (0, 0.2) for z in (0, 0.3)])
    mesh = SpatialShape.mesh(corners + np.array([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(mesh.offset, [1.05, 2.1, 3.15], atol=1e-12)
    np.testing.assert_allclose(
        mesh.inertia_tensor, np.diag(SpatialShape.box([0.1, 0.2, 0.3]).inertia_per_mass), atol=1e-12
    )


def test_a_tetrahedron_is_centred_on_the_mean_of_its_vertices() -> None:
    tet = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) + np.array([0.0, 0.0, 5.0])
    mesh = SpatialShape.mesh(tet)
    np.testing.assert_allclose(mesh.offset, tet.mean(axis=0), atol=1e-12)
    np.testing.assert_allclose(mesh.vertices.mean(axis=0), 0.0, atol=1e-12)


def test_a_non_convex_mesh_is_refused_unless_its_hull_is_asked_for() -> None:
    # an L of two overlapping boxes (no boolean engine needed to build it)
    a = trimesh.creation.box([0.2, 0.05, 0.05])
    b = trimesh.creation.box([0.05, 0.2, 0.05])
    b.apply_translation([0.075, 0.075, 0.0])
    joined = trimesh.util.concatenate([a, b])
    with pytest.raises(InputError, match="not convex"):
        SpatialShape.mesh(joined.vertices, joined.faces)
    hull = SpatialShape.mesh(joined.vertices, joined.faces, hull=True)
    assert hull.bounding_radius > 0.1


def test_flat_point_sets_are_refused() -> None:
    with pytest.raises(InputError, match="vertices"):
        SpatialShape.mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])


def test_a_tilted_hexagonal_prism_dropped_on_a_table_rests_flat() -> None:
    angles = np.linspace(0, 2 * np.pi, 7)[:-1]
    prism = [[0.05 * np.cos(a), 0.05 * np.sin(a), z] for a in angles for z in (-0.02, 0.02)]
    body = SpatialBody(
        "prism", SpatialShape.mesh(prism), 0.5, position=[0, 0, 0.1], orientation=[0.9, 0.3, 0.2, 0]
    )
    traj = simulate(SpatialScene((body,), (SpatialStatic.plane(),), timestep=1e-3, duration=1.5))
    assert traj.lcp_failures == 0
    assert traj.poses[-1, 0, 2] == pytest.approx(0.02, abs=1e-6)  # on a hexagonal face
    assert abs(quaternion_to_matrix(traj.poses[-1, 0, 3:])[2, 2]) > 1 - 1e-9
    assert np.abs(traj.twists[-1]).max() < 1e-6


def test_a_mesh_file_reads_into_a_scene(tmp_path) -> None:
    trimesh.creation.icosphere(subdivisions=1, radius=0.05).export(tmp_path / "ball.stl")
    scene_file = tmp_path / "scene.yaml"
    scene_file.write_text(
        "dimension: 3\nstatic: [{type: plane}]\nbodies:\n"
        f"  - {{name: ball, shape: {{type: mesh, file: {tmp_path / 'ball.stl'}}}, mass: 1,"
        " position: [0, 0, 0.05]}\n"
    )
    scene = load_scene(scene_file)
    assert scene.bodies[0].shape.vertices.shape == (42, 3)
