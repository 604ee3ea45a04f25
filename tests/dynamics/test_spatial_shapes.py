"""Every shape on static solids in the 3-D step (spatial_step with spatial_convex): bodies
dropped on a static box and a static convex mesh come to rest where geometry puts them.

Closed forms: a capsule of radius r lying on a face rests with its axis at height r above
it; a cylinder of length L standing on its cap rests with its centre L / 2 above the face
(statics: the weight is carried by the contacts, no motion remains).
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.spatial import quaternion_to_matrix

TABLE = SpatialStatic.solid(SpatialShape.box([0.6, 0.6, 0.1]), [0, 0, -0.05], mu=0.6)


def _rest(body: SpatialBody, static: SpatialStatic, seconds: float):
    scene = SpatialScene((body,), (static,), timestep=2e-3, duration=seconds)
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    return traj


def test_a_capsule_dropped_on_a_static_box_comes_to_rest_lying_on_it() -> None:
    rod = SpatialBody(
        "rod",
        SpatialShape.capsule(0.02, 0.2),
        0.3,
        position=[0, 0, 0.06],
        orientation=[0.75, 0.1, 0.65, 0.0],
        mu=0.6,
    )
    traj = _rest(rod, TABLE, 0.35)
    assert traj.poses[-1, 0, 2] == pytest.approx(0.02, abs=1e-6)
    axis = quaternion_to_matrix(traj.poses[-1, 0, 3:])[:, 2]
    assert abs(axis[2]) < 1e-6  # lying flat: both end spheres carry it
    assert np.abs(traj.twists[-1, 0]).max() < 1e-3
    assert traj.contact_counts[-1] == 2


def test_a_cylinder_dropped_on_a_static_mesh_rests_standing_on_its_cap() -> None:
    angles = np.linspace(0, 2 * np.pi, 9)[:-1]
    octagon = [[0.3 * np.cos(a), 0.3 * np.sin(a), z] for a in angles for z in (-0.1, 0.0)]
    slab = SpatialStatic.solid(SpatialShape.mesh(octagon), [0.0, 0.0, 0.0], mu=0.6)
    assert slab.point[2] == pytest.approx(-0.05)  # the mesh's centre of mass
    can = SpatialBody(
        "can",
        SpatialShape.cylinder(0.03, 0.1),
        0.3,
        position=[0.05, 0, 0.052],
        orientation=[0.999, 0.03, 0.02, 0.0],
        mu=0.6,
    )
    traj = _rest(can, slab, 0.25)
    assert traj.poses[-1, 0, 2] == pytest.approx(0.05, abs=1e-6)
    assert quaternion_to_matrix(traj.poses[-1, 0, 3:])[2, 2] > 1 - 1e-9
    assert np.abs(traj.twists[-1, 0]).max() < 1e-3
    assert traj.contact_counts[-1] == 4
