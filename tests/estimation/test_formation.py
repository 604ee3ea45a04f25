"""Contact formation from wrench ranks: truth from the formation's own contact geometry
(the table of contactmech.estimation.formation: Mason, Mechanics of Robotic Manipulation §5)."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import ContactFormation, contact_formation
from contactmech.spatial import spatial_tangents

KINDS = [k for k in ContactFormation if k is not ContactFormation.UNKNOWN]


def _samples(kind: ContactFormation, rng: np.random.Generator, n: int = 30) -> np.ndarray:
    normal = rng.normal(size=3)
    normal /= np.linalg.norm(normal)
    t1, t2 = spatial_tangents(normal)
    p0 = rng.uniform(-0.05, 0.05, size=3)
    s = rng.uniform(-0.02, 0.02, size=(n, 2))
    if kind.value.startswith("point") or kind is ContactFormation.SOFT_POINT:
        points = np.tile(p0, (n, 1))
    elif kind.value.startswith("line"):
        points = p0 + s[:, :1] * t1
    else:
        points = p0 + s[:, :1] * t1 + s[:, 1:] * t2
    lam = rng.uniform(1.0, 5.0, size=(n, 1))
    if kind.value.endswith("frictionless"):
        forces = lam * normal
    else:
        tang = rng.uniform(-0.5, 0.5, size=(n, 2))
        forces = lam * (normal + tang[:, :1] * t1 + tang[:, 1:] * t2)
    torques = np.cross(points, forces)
    if kind is ContactFormation.SOFT_POINT:
        torques += lam * rng.uniform(-0.01, 0.01, size=(n, 1)) * normal
    return np.hstack([forces, torques])


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.value)
def test_noiseless_formations(kind: ContactFormation) -> None:
    res = contact_formation(_samples(kind, np.random.default_rng(5)))
    assert res.kind is kind and res.success
    assert res.margin > 2


def test_at_least_99_percent_right_with_noise_well_below_the_margin() -> None:
    """0.1 % wrench noise (relative to the largest sample), 100 trials per formation."""
    rng = np.random.default_rng(6)
    right = total = 0
    for kind in KINDS:
        for _ in range(100):
            w = _samples(kind, rng)
            scale = np.abs(w).max(axis=0, keepdims=True)
            w = w + 1e-3 * scale * rng.normal(size=w.shape)
            right += contact_formation(w).kind is kind
            total += 1
    assert right / total >= 0.99, right / total


def test_degenerate_and_bad_samples() -> None:
    assert contact_formation(np.zeros((3, 6))).status.value == "degenerate"
    assert contact_formation(np.zeros((8, 6))).status.value == "degenerate"
    with pytest.raises(InputError, match="wrenches"):
        contact_formation(np.zeros((8, 5)))
    with pytest.raises(InputError, match="tolerance"):
        contact_formation(np.ones((8, 6)), tolerance=0.0)
