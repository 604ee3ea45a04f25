"""The compiled pieces of ICP's global search against closed forms: the centroid of the model
samples a sensor sees (:func:`~contactmech.perception.icp_kernels.visible_centres_kernel`)
and the point-to-point start's early stop."""

from __future__ import annotations

import math

import numpy as np
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.grasp.mesh import mug_mesh
from contactmech.perception.icp import NORMAL_AGREEMENT, pose_model
from contactmech.perception.icp_kernels import (
    CONVERGED,
    RAN,
    TOO_FEW,
    coarse_icp_kernel,
    visible_centres_kernel,
)

BOX = pose_model(trimesh.creation.box([0.1, 0.06, 0.04]), samples=20_000, seed=0)
CELL = 0.03 * BOX.extent


def _centres(m, towards):
    d = np.atleast_2d(np.asarray(towards, dtype=float))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return visible_centres_kernel(d, m.points, m.normals, m.centroid, 0.03 * m.extent)


def test_the_cup_seen_side_on_hides_its_inner_wall():
    """A cup (radius r = 4 cm, no handle) seen along +x: the sensor sees the near half of its
    outer wall, the inner wall's far half (facing the sensor) hidden behind it; one sample per
    pixel-like cell weighs the wall by projected area, so the centroid is at the mean of
    sqrt(r² - y²) over y in [-r, r], x = pi r / 4, and half way up. The samples that merely
    face the sensor would put it near the axis (x = 4 mm)."""
    cup = pose_model(mug_mesh(), seed=0)
    (c,) = _centres(cup, [1.0, 0.0, 0.0])
    assert abs(c[0] - math.pi * 0.04 / 4) < 1.5e-3
    assert abs(c[1]) < 1e-3 and abs(c[2] - 0.05) < 2e-3
    facing = cup.points[cup.normals @ [1.0, 0.0, 0.0] > 0].mean(axis=0)
    assert facing[0] < 0.01  # what the convex assumption gave


@settings(max_examples=20, deadline=None)
@given(
    st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1).filter(lambda z: abs(z) > 0.05)
)  # fmt: skip
def test_a_convex_box_shows_every_facing_face(x, y, z):
    """A box hides nothing from any direction d: the visible centroid is that of its facing
    faces weighted by projected area, Σ (n·d) A c / Σ (n·d) A over faces with n·d > 0, to
    about a cell (the grid's edge cells)."""
    d = np.array([x, y, z]) / np.linalg.norm([x, y, z])
    (c,) = _centres(BOX, d)
    half = np.array([0.05, 0.03, 0.02])
    area = np.array([0.06 * 0.04, 0.1 * 0.04, 0.1 * 0.06])
    total, weight = np.zeros(3), 0.0
    for axis in range(3):
        n = np.zeros(3)
        n[axis] = np.sign(d[axis])
        w = abs(d[axis]) * area[axis]
        total += w * n * half
        weight += w
    assert np.linalg.norm(c - total / weight) < CELL


def test_no_facing_sample_keeps_the_centre():
    """A model whose every normal points away from the direction: the centre it was given."""
    m = BOX
    down = m.normals[:, 2] < -0.9
    out = visible_centres_kernel(
        np.array([[0.0, 0.0, 1.0]]), m.points[down], m.normals[down], m.centroid, CELL
    )
    assert np.allclose(out[0], m.centroid)


def test_point_to_point_start_stops_when_it_settles():
    """From the true pose every update is small (the grid's pairs are within a cell): with a
    tolerance above that the start stops after one step, ``CONVERGED``; with none it takes
    all its steps, ``RAN``, and stays within a cell; too few points, ``TOO_FEW``."""
    sub = np.ascontiguousarray(BOX.points[::50])
    args = (BOX.points, BOX.normals, BOX.grid, BOX.grid_origin, BOX.grid_cell, 0.05, 0.05, 20)

    def run(points, tol):
        R, t = np.eye(3)[None].copy(), np.zeros((1, 3))
        out = coarse_icp_kernel(
            points, points, False, True, NORMAL_AGREEMENT, R, t, *args, tol, tol * 0.1, 6
        )
        return R[0], t[0], int(out[2][0]), int(out[3][0])

    R, t, taken, ended = run(sub, 0.05)
    assert (taken, ended) == (1, CONVERGED)
    R, t, taken, ended = run(sub, 0.0)
    assert (taken, ended) == (20, RAN)
    assert np.linalg.norm(t) < BOX.grid_cell and np.linalg.norm(R - np.eye(3)) < 0.05
    assert run(sub[:4], 0.05)[2:] == (0, TOO_FEW)
