"""Force closure against the 3-D step: a grasp certified with margin holds under a disturbance
wrench in its wrench space; one it rejects drops, whatever the fingers press with.

Definition (Murray, Li & Sastry 1994, §5.4; the notes' §2.2.3): a grasp is in force closure
iff ``G`` has full rank and some internal force lies strictly inside the friction cones; then
every wrench is balanced by contact forces in the cones, the internal force scaled up. Closed
form of the case: three point contacts on a sphere at latitude ``beta`` north, 120° apart,
normals to the centre, are tilted ``beta`` below the horizontal, so they squeeze internally
iff their cones reach the horizontal, ``atan(mu) > beta``: at ``beta = 30°`` force closure
iff ``mu > tan 30° = 0.577``. Below it no contact force in the cones has an upward
component, so nothing carries the weight: the ball drops.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.contact import Contact
from contactmech.dynamics.grasp_lift import contact_slip, grasp_forces, least_squeeze, lift_scene
from contactmech.dynamics.simulate import simulate
from contactmech.dynamics.spatial_bodies import SpatialShape
from contactmech.grasp.closure import ClosureStatus, force_closure
from contactmech.grasp.model import Grasp

RADIUS, MASS, BETA = 0.03, 0.1, math.radians(30.0)
TURNS = np.radians([0.0, 120.0, 240.0])
POINTS = RADIUS * np.column_stack(
    [math.cos(BETA) * np.cos(TURNS), math.cos(BETA) * np.sin(TURNS), np.full(3, math.sin(BETA))]
)
NORMALS = -POINTS / RADIUS
#: The disturbance on the ball: a sideways push and a twist (N, N m), with its weight.
PUSH = np.array([0.2, -0.1, 0.0, 0.002, -0.001, 0.003])
LOAD = np.concatenate([[0.0, 0.0, MASS * G], np.zeros(3)]) - PUSH  # what the contacts carry


def _closure(mu: float):
    return force_closure(Grasp(tuple(Contact(p, n, mu=mu) for p, n in zip(POINTS, NORMALS))))


def _slip(mu: float, forces: np.ndarray) -> float:
    scene = lift_scene(
        SpatialShape.sphere(RADIUS),
        MASS,
        POINTS,
        NORMALS,
        forces,
        mu,
        "points",
        finger_mass=0.05,
        wrench=PUSH,
        duration=0.1,
    )
    traj = simulate(scene)
    assert traj.lcp_failures == 0
    return contact_slip(traj.poses, POINTS)


def test_the_certified_grasp_holds_under_a_disturbance_in_its_wrench_space() -> None:
    mu = 0.7  # atan(0.7) = 35° > 30°
    closure = _closure(mu)
    assert closure.closed and closure.d_star > 10 * closure.tolerance  # with margin
    need = least_squeeze(POINTS, NORMALS, mu, np.zeros(3), LOAD)
    assert np.isfinite(need)  # the push is balanced by forces in the cones
    forces = grasp_forces(POINTS, NORMALS, mu, np.zeros(3), LOAD, 2 * need)
    assert _slip(mu, forces) < 1e-9


@pytest.mark.parametrize("squeeze", [1.0, 4.0])
def test_the_rejected_grasp_drops_whatever_the_squeeze(squeeze: float) -> None:
    mu = 0.5  # atan(0.5) = 26.6° < 30°
    closure = _closure(mu)
    assert not closure.closed and closure.status is ClosureStatus.NO_INTERNAL_FORCE
    assert least_squeeze(POINTS, NORMALS, mu, np.zeros(3), LOAD) == math.inf
    # the forces that held it at mu = 0.7, scaled: friction 0.5 cannot carry them
    need = least_squeeze(POINTS, NORMALS, 0.7, np.zeros(3), LOAD)
    forces = grasp_forces(POINTS, NORMALS, 0.7, np.zeros(3), LOAD, squeeze * 2 * need)
    assert _slip(mu, forces) > 1e-3  # 0.1 s: it left the fingers


def test_the_closure_threshold_is_tan_beta() -> None:
    assert _closure(math.tan(BETA) * 1.05).closed
    assert not _closure(math.tan(BETA) * 0.95).closed
