"""Grasp objects (notes §2.2.4): boundary sampling, inward normals, first-exit ray casting."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.grasp.objects import box_object, disk_object, polygon_object

L_SHAPE = [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]]
OBJECTS = {
    "box": box_object(0.1, 0.06),
    "l_shape": polygon_object(L_SHAPE, "l_shape"),
    "clockwise": polygon_object([[0, 0], [0, 1], [2, 1], [2, 0]]),
    "disk": disk_object(0.04, (0.3, -0.1)),
}


def _inside(obj, points):
    """Ray-casting point-in-polygon (even-odd), or the disk test."""
    if obj.kind == "disk":
        return np.linalg.norm(points - obj.center, axis=1) < obj.radius
    v, w = obj.vertices, np.roll(obj.vertices, -1, axis=0)
    x, y = points[:, 0:1], points[:, 1:2]
    crosses = ((v[:, 1] > y) != (w[:, 1] > y)) & (
        x < v[:, 0] + (y - v[:, 1]) * (w[:, 0] - v[:, 0]) / (w[:, 1] - v[:, 1] + 1e-300)
    )
    return crosses.sum(axis=1) % 2 == 1


@pytest.mark.parametrize("name", OBJECTS)
def test_samples_lie_on_the_boundary_with_unit_inward_normals(name):
    obj = OBJECTS[name]
    points, normals = obj.sample_boundary(2000, np.random.default_rng(5))
    assert np.all(obj.boundary_distance(points) < 1e-12)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-14)
    # a small step along the normal enters the object, against it leaves
    step = 1e-6 * obj.size
    corner = _near_corner(obj, points, 10 * step)
    assert np.all(_inside(obj, points + step * normals)[~corner])
    assert not np.any(_inside(obj, points - step * normals)[~corner])


def _near_corner(obj, points, r):
    if obj.kind == "disk":
        return np.zeros(len(points), dtype=bool)
    d = np.linalg.norm(points[:, None, :] - obj.vertices[None], axis=2)
    return d.min(axis=1) < r


@pytest.mark.parametrize("name", ["box", "l_shape"])
def test_sampling_is_uniform_by_length(name):
    """The share of samples on each edge is its share of the perimeter (within 4 sigma)."""
    obj = OBJECTS[name]
    n = 40_000
    points, _ = obj.sample_boundary(n, np.random.default_rng(0))
    a, e = obj.vertices, obj.edges
    rel = points[:, None, :] - a[None]
    on_edge = np.abs(rel[..., 0] * e[:, 1] - rel[..., 1] * e[:, 0]) / obj.edge_lengths < 1e-12
    counts = on_edge.argmax(axis=1)
    share = np.bincount(counts, minlength=len(e)) / n
    expected = obj.edge_lengths / obj.perimeter
    assert np.all(np.abs(share - expected) < 4 * np.sqrt(expected * (1 - expected) / n))


def test_ccw_storage_and_polygon_properties():
    clockwise = OBJECTS["clockwise"]
    assert clockwise.area == pytest.approx(2.0)
    assert np.allclose(clockwise.centroid, [1.0, 0.5])
    box = OBJECTS["box"]
    assert box.perimeter == pytest.approx(0.32)
    # inward normals of the box's edges: bottom +y, right -x, top -y, left +x
    assert np.allclose(box.inward_normals, [[0, 1], [-1, 0], [0, -1], [1, 0]])


def test_box_ray_along_the_normal_exits_on_the_opposite_face():
    box = OBJECTS["box"]
    hit, normal, ok = box.first_exit([[0.01, -0.03]], [[0.0, 1.0]])
    assert ok.all() and np.allclose(hit, [[0.01, 0.03]]) and np.allclose(normal, [[0, -1]])


def test_l_shape_thin_wall_ray_exits_at_the_near_wall():
    """From the bottom of the horizontal leg at x = 0.005 (under the vertical leg) a vertical
    ray runs up the whole 8 cm leg; at x = 0.05 it must stop at the 1 cm wall (y = 0.01), not
    at the farthest boundary point of the L on that line."""
    obj = OBJECTS["l_shape"]
    hit, normal, ok = obj.first_exit([[0.05, 0.0], [0.005, 0.0]], [[0.0, 1.0], [0.0, 1.0]])
    assert ok.all()
    assert np.allclose(hit, [[0.05, 0.01], [0.005, 0.08]])
    assert np.allclose(normal, [[0, -1], [0, -1]])
    # a slanted ray from the outer left face crosses the vertical leg only: exit x = 0.01
    hit, _, ok = obj.first_exit([[0.0, 0.05]], [[1.0, 0.2]])
    assert ok.all() and hit[0, 0] == pytest.approx(0.01) and hit[0, 1] == pytest.approx(0.052)


def test_corner_hits_are_refused():
    box = box_object(2.0, 2.0)
    _, _, ok = box.first_exit([[-1.0, 0.0]], [[1.0, 1.0]])  # to the corner (0, 1)? no: (1, 2)
    assert ok.all()
    _, _, ok = box.first_exit([[-1.0, -0.5]], [[2.0, 1.5]])  # exactly to the corner (1, 1)
    assert not ok.any()


def test_disk_chord_closed_form():
    """A chord leaving (r cos a, r sin a) at angle b off the inward normal has length
    2 r cos b (inscribed-angle geometry)."""
    disk = disk_object(2.0)
    a, b = 0.7, 0.3
    o = 2.0 * np.array([[math.cos(a), math.sin(a)]])
    n = -o / 2.0
    d = np.array(
        [
            [
                math.cos(b) * n[0, 0] - math.sin(b) * n[0, 1],
                math.sin(b) * n[0, 0] + math.cos(b) * n[0, 1],
            ]
        ]
    )
    hit, normal, ok = disk.first_exit(o, d)
    assert ok.all()
    assert np.linalg.norm(hit - o) == pytest.approx(4.0 * math.cos(b))
    assert disk.boundary_distance(hit)[0] < 1e-12
    assert np.allclose(normal, -hit / 2.0)


@pytest.mark.parametrize(
    "vertices, needle",
    [
        ([[0, 0], [1, 0]], "at least 3"),
        ([[0, 0], [1, 0], [2, 0]], "no area"),
        ([[0, 0], [1, 0], [1, 0], [0, 1]], "repeated"),
        ([[0, 0], [1, 1], [1, 0], [0, 1]], "cross"),
        ([[0, 0], [1, float("nan")], [0, 1]], "finite"),
    ],
)
def test_bad_polygons_are_input_errors(vertices, needle):
    with pytest.raises(InputError, match=needle):
        polygon_object(vertices)


def test_bad_sizes_are_input_errors():
    with pytest.raises(InputError, match="radius"):
        disk_object(0.0)
    with pytest.raises(InputError, match="width"):
        box_object(-1.0, 1.0)
