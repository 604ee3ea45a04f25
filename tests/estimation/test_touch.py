"""Touch-only localisation of a known triangle at an unknown pose; truth by construction
(our own rays against the true pose). Koval, Pollard & Srinivasa (IJRR 2015): a plain
particle filter starves when contact is certain, the manifold particle filter does not."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.errors import InputError
from contactmech.estimation import EstimateStatus
from contactmech.estimation.touch import (
    Touch,
    _to_object,
    localize_by_touch,
    polygon_sdf,
    probe_contact,
)

TRIANGLE = np.array([[-0.04, -0.03], [0.06, -0.03], [-0.04, 0.05]])
PRIOR_STD = np.array([0.02, 0.02, np.radians(15.0)])
#: six probes from around the table, aimed at the prior mean
ANGLES = np.radians([0.0, 100.0, 200.0, 290.0, 45.0, 160.0])


def _touches(truth: np.ndarray, rng: np.random.Generator) -> list[Touch]:
    out = []
    for angle in ANGLES:
        d = -np.array([np.cos(angle), np.sin(angle)])
        start = -0.2 * d + rng.uniform(-0.01, 0.01, 2)
        contact = probe_contact(TRIANGLE, truth, start, d)
        noise = 5e-4 * rng.normal(size=2)
        if contact is not None:  # a probe that misses the object gives no touch
            out.append(Touch(start, d, contact + noise))
    return out


@pytest.mark.parametrize("seed", [0, 1, 2, 9, 10])
def test_six_touches_localise_within_3_mm_and_3_degrees_with_ess_above_10_percent(
    seed: int,
) -> None:
    rng = np.random.default_rng(seed)
    truth = PRIOR_STD * rng.normal(size=3)
    touches = _touches(truth, rng)
    assert len(touches) == 6  # every probe hit (with misses, fewer touches decide less)
    res = localize_by_touch(TRIANGLE, touches, np.zeros(3), PRIOR_STD, seed=seed)
    assert res.success
    assert np.linalg.norm(res.pose[:2] - truth[:2]) < 0.003
    assert abs(np.degrees(res.pose[2] - truth[2])) < 3.0
    assert np.all(res.ess > 0.10)


def test_a_plain_particle_filter_starves_on_the_same_touch() -> None:
    """Weights Π exp(-sdf²/2σ²) of three touches on 400 prior particles: the mass on a few."""
    rng = np.random.default_rng(0)
    truth = PRIOR_STD * rng.normal(size=3)
    touches = _touches(truth, rng)[:3]
    x = PRIOR_STD * np.random.default_rng(0).normal(size=(400, 3))
    contacts = np.array([t.contact for t in touches])
    sdf = polygon_sdf(TRIANGLE, _to_object(x, contacts))
    log_w = -0.5 * np.sum((sdf / 5e-4) ** 2, axis=1)
    w = np.exp(log_w - log_w.max())
    plain = 1.0 / np.sum((w / w.sum()) ** 2) / 400
    manifold = localize_by_touch(TRIANGLE, touches, np.zeros(3), PRIOR_STD).ess
    assert plain < 0.01 and np.all(manifold > 0.10), (plain, manifold)


def test_bad_input() -> None:
    with pytest.raises(InputError, match="touches"):
        localize_by_touch(TRIANGLE, [], np.zeros(3), PRIOR_STD)
    far = Touch(np.array([1.0, 1.0]), np.array([1.0, 0.0]), np.array([2.0, 1.0]))
    res = localize_by_touch(TRIANGLE, [far], np.zeros(3), PRIOR_STD)  # 2 m from the prior
    assert res.status is EstimateStatus.INCONSISTENT and not res.success


def test_probe_contact_is_on_the_boundary_and_first_along_the_ray() -> None:
    """The exact ray-edge intersection: zero signed distance, free path before it."""
    pose = np.array([0.01, -0.02, 0.4])
    for angle in np.linspace(0.0, 2 * np.pi, 12, endpoint=False):
        d = -np.array([np.cos(angle), np.sin(angle)])
        c = probe_contact(TRIANGLE, pose, -0.2 * d, d)
        assert c is not None
        before = c - np.linspace(1e-4, 0.1, 50)[:, None] * d
        assert abs(polygon_sdf(TRIANGLE, _to_object(pose[None], c[None]))[0, 0]) < 1e-12
        assert np.all(polygon_sdf(TRIANGLE, _to_object(pose[None], before))[0] > 0)
    assert probe_contact(TRIANGLE, pose, [1.0, 1.0], [1.0, 0.0]) is None
