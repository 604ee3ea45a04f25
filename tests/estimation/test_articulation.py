"""Articulation from noisy pose trajectories of our own door, drawer, rigid and free parts
(truth known by construction; models of Sturm, Stachniss & Burgard 2011)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from contactmech.errors import InputError
from contactmech.estimation import EstimateStatus, JointKind, infer_articulation

NOISE = {"position_noise": 0.002, "angle_noise": np.radians(0.3)}  # what _poses adds


def _poses(rot: Rotation, p: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Poses (T, 7) with 2 mm position noise and 0.3° orientation noise."""
    noisy = Rotation.from_rotvec(np.radians(0.3) * rng.normal(size=(len(p), 3))) * rot
    q = noisy.as_quat()[:, [3, 0, 1, 2]]
    return np.column_stack([p + 0.002 * rng.normal(size=p.shape), q])


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(abs(a @ b), -1.0, 1.0))))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_door_is_revolute_with_its_hinge_axis_and_point(seed: int) -> None:
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    hinge = np.array([1.0, 2.0, 0.5])
    theta = np.linspace(0.0, np.radians(80.0), 60)
    rot = Rotation.from_rotvec(theta[:, None] * axis)
    offset = np.cross(axis, rng.normal(size=3))
    offset *= 0.8 / np.linalg.norm(offset)  # the handle 0.8 m from the hinge
    fit = infer_articulation(_poses(rot, hinge + rot.apply(offset), rng), **NOISE)
    assert fit.success and fit.kind is JointKind.REVOLUTE
    assert _angle_deg(fit.axis, axis) < 1.0
    assert fit.axis @ axis > 0  # oriented along the opening
    gap = fit.point - hinge
    assert np.linalg.norm(gap - (gap @ axis) * axis) < 0.01  # on the hinge line
    assert fit.motion == pytest.approx(np.radians(80.0), abs=np.radians(1.0))


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_drawer_is_prismatic_with_its_axis(seed: int) -> None:
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    s = np.linspace(0.0, 0.35, 60)
    rot = Rotation.from_rotvec(np.tile(rng.normal(size=3), (60, 1)))
    fit = infer_articulation(
        _poses(rot, np.array([0.2, 0.1, 0.7]) + s[:, None] * axis, rng), **NOISE
    )
    assert fit.success and fit.kind is JointKind.PRISMATIC
    assert _angle_deg(fit.axis, axis) < 1.0 and fit.axis @ axis > 0
    assert fit.motion == pytest.approx(0.35, abs=0.01)
    assert np.all(np.isnan(fit.point))


def test_rigid_and_free_parts() -> None:
    rng = np.random.default_rng(6)
    rot = Rotation.from_rotvec(np.tile([0.1, 0.2, 0.3], (40, 1)))
    rigid = infer_articulation(_poses(rot, np.tile([0.5, 0.0, 0.2], (40, 1)), rng))
    assert rigid.kind is JointKind.RIGID and rigid.success
    tumbling = Rotation.from_rotvec(np.cumsum(0.1 * rng.normal(size=(40, 3)), axis=0))
    wander = np.cumsum(0.02 * rng.normal(size=(40, 3)), axis=0)
    free = infer_articulation(_poses(tumbling, wander, rng))
    assert free.kind is JointKind.FREE and np.all(np.isnan(free.axis))
    assert free.fits["revolute"] > free.tolerance


def test_few_poses_and_bad_input() -> None:
    assert infer_articulation(np.tile([0, 0, 0, 1, 0, 0, 0.0], (2, 1))).status is (
        EstimateStatus.DEGENERATE
    )
    with pytest.raises(InputError, match="poses"):
        infer_articulation(np.zeros((5, 7)))
    with pytest.raises(InputError, match="poses"):
        infer_articulation(np.zeros((5, 6)))
