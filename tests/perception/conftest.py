"""Shared objects of the perception tests: the shipped L-shape extruded 3 cm, a camera."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from contactmech.files.object_file import load_object
from contactmech.perception import Camera, object_mesh
from contactmech.perception.icp import pose_model

EXAMPLES = Path(__file__).resolve().parents[2] / "src" / "contactmech" / "examples"


def rigid(R: np.ndarray, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


@pytest.fixture(scope="session")
def ell():
    return object_mesh(load_object(EXAMPLES / "object_l_shape.yaml"), thickness=0.03)


@pytest.fixture(scope="session")
def ell_model(ell):
    return pose_model(ell, seed=0)


@pytest.fixture(scope="session")
def camera():
    return Camera.look_at([0.5, 0.0, 0.45], [0.0, 0.0, 0.0])
