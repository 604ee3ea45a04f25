"""Two flat fingers squeezing a box in the 3-D step: held iff 2 mu F >= m (g + a).

Closed form (Coulomb friction on two opposed faces, e.g. Mason, *Mechanics of Robotic
Manipulation*, §6; the notes' grasp chapter): a box of mass m squeezed with force F on two
opposite faces by fingers that lift with acceleration a is held iff the friction capacity
2 mu F covers m (g + a); below it the box slides down relative to the fingers with
acceleration g + a - 2 mu F / m (here a = 0: the fingers carry their own weight and half
the box's, so a held grasp is static). The friction pyramid has an edge along the slip
direction (t1 of the x normals is +-z), so its threshold is exactly mu.
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape
from contactmech.dynamics.spatial_simulate import SpatialScene

G, MU, MASS, FINGER = 9.81, 0.5, 0.2, 0.1


def _squeeze(force: float, seconds: float = 0.2):
    support = (FINGER + MASS / 2) * G  # each finger carries itself and half the box
    box = SpatialBody("box", SpatialShape.box([0.06, 0.06, 0.06]), MASS, mu=MU)
    pad = SpatialShape.box([0.02, 0.06, 0.06])
    left = SpatialBody(
        "left", pad, FINGER, position=[-0.04, 0, 0], mu=MU, force=[force, 0, support]
    )
    right = SpatialBody(
        "right", pad, FINGER, position=[0.04, 0, 0], mu=MU, force=[-force, 0, support]
    )
    return simulate(SpatialScene((box, left, right), (), timestep=1e-3, duration=seconds))


@pytest.mark.parametrize("ratio", [1.02, 0.98])
def test_the_box_is_held_iff_two_mu_f_covers_its_weight(ratio: float) -> None:
    threshold = MASS * G / (2 * MU)
    traj = _squeeze(ratio * threshold)
    assert traj.lcp_failures == 0
    assert traj.contact_counts.min() == 8  # a face manifold on each side
    slip = traj.poses[:, 0, 2] - traj.poses[:, 1, 2]  # box height relative to a finger
    if ratio > 1:
        assert np.abs(slip).max() < 1e-12
        assert np.abs(traj.twists[-1]).max() < 1e-12
    else:
        fall = np.polyfit(traj.times, traj.poses[:, 0, 2], 2)[0] * 2
        assert fall == pytest.approx(-(G - 2 * MU * ratio * threshold / MASS), rel=1e-6)
        assert slip[-1] < -1e-3
