"""Surface normals of grasp objects (a grasp-file contact may omit its normal:
docs/file-formats.md).

Closed forms: the inward normal of a polygon edge ``a -> b`` (counter-clockwise) is
``(-e_y, e_x) / |e|``; of a circle or sphere ``-(p - c) / r``; of a box face ``x_i = s h_i``
``-s e_i``; of a cylinder's side ``-(cos phi, sin phi, 0)`` and of its caps ``(0, 0, -+1)``;
of the facet of a revolved 48-gon between ``phi_k`` and ``phi_k+1`` the direction of the
mid-angle, ``-(cos phi_m, sin phi_m, 0)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from hypothesis import given
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.grasp.mesh import load_mesh, mesh_solid, mug_mesh
from contactmech.grasp.objects import box_object, disk_object, polygon_object
from contactmech.grasp.solids import box_solid, cylinder_solid, sphere_solid
from contactmech.grasp.surface import SURFACE_TOLERANCE, surface_normals

L_SHAPE = [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]]


def _box_mesh(size):
    m = trimesh.creation.box(extents=size)
    return mesh_solid(m.vertices, m.faces, "box-mesh")


@given(st.floats(0.0, 2 * math.pi), st.floats(0.01, 10.0))
def test_disk_normal_points_to_the_centre(angle, radius):
    c = np.array([0.3, -0.2])
    out = np.array([math.cos(angle), math.sin(angle)])
    s = surface_normals(disk_object(radius, c), [c + radius * out])
    assert np.allclose(s.normals[0], -out, atol=1e-12)
    assert s.distance[0] < 1e-12 * max(1.0, radius) + 1e-15 and not s.ambiguous[0]


@given(st.floats(0.02, 0.98), st.integers(0, 5))
def test_polygon_edge_normals_match_the_closed_form(t, edge):
    poly = polygon_object(L_SHAPE)
    a, e = poly.vertices[edge], poly.edges[edge]
    s = surface_normals(poly, [a + t * e])
    expected = np.array([-e[1], e[0]]) / np.linalg.norm(e)
    assert np.allclose(s.normals[0], expected, atol=1e-12) and not s.ambiguous[0]


def test_polygon_vertices_are_ambiguous_collinear_edges_are_not():
    poly = polygon_object(L_SHAPE)
    s = surface_normals(poly, poly.vertices)  # convex corners and the re-entrant (.01, .01)
    assert s.ambiguous.all() and np.all(s.normals == 0.0)
    collinear = polygon_object([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1]])
    s = surface_normals(collinear, [[1.0, 0.0]])  # the vertex joins two collinear edges
    assert not s.ambiguous[0] and s.normals[0].tolist() == [0.0, 1.0]


def test_off_surface_distance_and_tolerance():
    box = box_object(2.0, 1.0)
    s = surface_normals(box, [[1.3, 0.0], [0.0, 0.1], [1.0 + 1e-5, 0.0]])
    assert np.allclose(s.distance, [0.3, 0.4, 1e-5])
    assert s.tolerance == pytest.approx(SURFACE_TOLERANCE * box.size)
    assert s.on_surface.tolist() == [False, False, True]
    assert s.normals[0].tolist() == [-1.0, 0.0]  # the nearest piece's normal even off it


@pytest.mark.parametrize("solid", [box_solid([0.1, 0.06, 0.04]), _box_mesh([0.1, 0.06, 0.04])])
def test_box_faces_edges_and_corners(solid):
    h = np.array([0.05, 0.03, 0.02])
    faces = [[0.05, 0.01, -0.005], [-0.05, 0.0, 0.0], [0.02, 0.03, 0.01], [0.0, 0.0, -0.02]]
    normals = [[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 0, 1]]
    s = surface_normals(solid, faces)
    assert np.allclose(s.normals, normals, atol=1e-12) and not s.ambiguous.any()
    assert np.all(s.distance < 1e-12)
    s = surface_normals(solid, [[0.05, 0.03, 0.0], h, [0.05, -0.03, -0.02]])
    assert s.ambiguous.all()


def test_a_mesh_face_split_in_two_triangles_has_one_normal_on_its_diagonal():
    mesh = _box_mesh([2.0, 2.0, 2.0])
    # every face of trimesh's box is two triangles; sample points along both diagonals
    t = np.linspace(-0.9, 0.9, 7)
    pts = np.concatenate(
        [np.column_stack([np.ones(7), t, t]), np.column_stack([np.ones(7), t, -t])]
    )
    s = surface_normals(mesh, pts)
    assert not s.ambiguous.any() and np.allclose(s.normals, [-1.0, 0.0, 0.0])


def test_sphere_and_cylinder():
    g = np.random.default_rng(3).standard_normal((20, 3))
    u = g / np.linalg.norm(g, axis=1, keepdims=True)
    s = surface_normals(sphere_solid(0.5), 0.5 * u)
    assert np.allclose(s.normals, -u, atol=1e-12)
    cyl = cylinder_solid(0.03, 0.12)
    phi = np.linspace(0.1, 6.0, 9)
    side = np.column_stack([0.03 * np.cos(phi), 0.03 * np.sin(phi), np.linspace(-0.05, 0.05, 9)])
    s = surface_normals(cyl, side)
    expected = np.column_stack([-np.cos(phi), -np.sin(phi), np.zeros(9)])
    assert np.allclose(s.normals, expected, atol=1e-12) and not s.ambiguous.any()
    s = surface_normals(cyl, [[0.01, 0.0, 0.06], [0.0, -0.02, -0.06], [0.03, 0.0, 0.06]])
    assert s.normals[:2].tolist() == [[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]]
    assert s.ambiguous.tolist() == [False, False, True]  # the rim


def test_mug_facets_match_the_revolved_polygon(tmp_path):
    mug = mug_mesh()  # radius 0.04, height 0.1, wall 0.005, 48 segments
    k = np.arange(0, 48, 7)
    mid = 2 * math.pi * (k + 0.5) / 48
    apothem = 0.04 * math.cos(math.pi / 48)  # the facet's distance from the axis
    pts = np.column_stack([apothem * np.cos(mid), apothem * np.sin(mid), np.full(k.size, 0.05)])
    s = surface_normals(mug, pts)
    expected = np.column_stack([-np.cos(mid), -np.sin(mid), np.zeros(k.size)])
    assert np.allclose(s.normals, expected, atol=1e-9) and not s.ambiguous.any()
    # the inner wall's normal points away from the axis (into the wall material)
    a, r = math.pi / 48, 0.035 * math.cos(math.pi / 48)
    inner = surface_normals(mug, [[r * math.cos(a), r * math.sin(a), 0.05]])
    assert inner.on_surface[0]
    assert np.allclose(inner.normals[0], [math.cos(a), math.sin(a), 0.0], atol=1e-9)
    # a vertical edge between two facets is ambiguous; the floor's fan centre is not
    s = surface_normals(mug, [[0.04, 0.0, 0.05], [0.0, 0.0, 0.0]])
    assert s.ambiguous.tolist() == [True, False] and s.normals[1].tolist() == [0.0, 0.0, 1.0]
    # the same from an STL file read back with trimesh
    path = tmp_path / "mug.stl"
    trimesh.Trimesh(mug.vertices, mug.faces).export(path)
    again = surface_normals(load_mesh(path), pts)
    assert np.allclose(again.normals, expected, atol=1e-9)


def test_bad_points():
    with pytest.raises(InputError, match="points"):
        surface_normals(box_object(1.0, 1.0), [[0.0, 0.0, 0.0]])
    with pytest.raises(InputError, match="points"):
        surface_normals(box_object(1.0, 1.0), [[math.nan, 0.0]])
