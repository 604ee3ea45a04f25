"""Closure, antipodality and batch closure on the shared degenerate grasps (tests/conftest.py).

Fixtures: tests/conftest.py. Every degenerate grasp ends with a status that says why it is
not closed (rank, or no internal force), never a wrong ``True``; the single-grasp tests and
the batch agree grasp by grasp; the textbook pinch and tripod stay closed. (There is no
grasp-quality measure in the library yet, so none is tested here.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech import (
    ClosureStatus,
    force_closure,
    force_closure_batch,
    form_closure,
    form_closure_batch,
    is_antipodal,
)
from contactmech.grasp.antipodal import antipodal_margin

# name -> (force-closure status, rank of G); from the geometry, see tests/conftest.py.
EXPECTED = {
    "coincident_contacts": (ClosureStatus.RANK_DEFICIENT, 2),
    "parallel_normals": (ClosureStatus.NO_INTERNAL_FORCE, 3),
    "frictionless_pinch": (ClosureStatus.RANK_DEFICIENT, 1),
    "frictionless_tripod": (ClosureStatus.RANK_DEFICIENT, 2),
    "planar_pinch": (ClosureStatus.CLOSED, 3),
    "spatial_tripod": (ClosureStatus.CLOSED, 6),
}


@pytest.fixture(params=sorted(EXPECTED))
def contact_set(request: pytest.FixtureRequest):
    return request.getfixturevalue(request.param)


@pytest.mark.parametrize("exact", [False, True])
def test_force_closure_says_why(contact_set, exact: bool) -> None:
    status, rank = EXPECTED[contact_set.name]
    r = force_closure(contact_set.grasp(), exact=exact)
    assert r.status is status and r.closed is (status is ClosureStatus.CLOSED), r.message
    assert math.isfinite(r.d_star) and r.message
    if status is ClosureStatus.RANK_DEFICIENT:
        assert f"rank(G) = {rank} <" in r.message


def test_textbook_margins(planar_pinch, spatial_tripod) -> None:
    """LP2's optimum d* (grasp/closure.py): 0.5 for the pinch, 0.125 for the tripod."""
    assert force_closure(planar_pinch.grasp()).d_star == pytest.approx(0.5)
    assert force_closure(spatial_tripod.grasp()).d_star == pytest.approx(0.125)


def test_form_closure_is_never_claimed(contact_set) -> None:
    """Two or three contacts cannot form-close: form closure needs d + 1 = 4 (planar) or
    7 (spatial) frictionless contacts (Modern Robotics §12.1.7)."""
    r = form_closure(contact_set.grasp())
    assert r.closed is False and r.status is ClosureStatus.RANK_DEFICIENT


def test_batch_agrees_with_the_single_tests(
    coincident_contacts, parallel_normals, frictionless_pinch, planar_pinch
) -> None:
    sets = [planar_pinch, coincident_contacts, frictionless_pinch]
    points = np.stack([s.points for s in sets])
    normals = np.stack([s.normals for s in sets])
    mu = np.array([[s.mu] * 2 for s in sets])
    force = force_closure_batch(points, normals, mu)
    assert force.closed.tolist() == [True, False, False]
    assert force.statuses() == [EXPECTED[s.name][0] for s in sets]
    assert force.rank.tolist() == [3, 2, 1]
    assert not form_closure_batch(points, normals).closed.any()
    # Three contacts: the parallel set alone.
    one = force_closure_batch(parallel_normals.points[None], parallel_normals.normals[None], 0.5)
    assert one.statuses() == [ClosureStatus.NO_INTERNAL_FORCE] and not one.closed[0]


def test_coincident_contacts_are_not_antipodal(coincident_contacts) -> None:
    """No line joins two contacts at one point: the margin is -inf, never a True."""
    a, b = coincident_contacts.contacts()
    assert is_antipodal(a, b) is False
    assert antipodal_margin(a, b) == -math.inf


def test_parallel_normals_are_not_antipodal(parallel_normals) -> None:
    a, _, c = parallel_normals.contacts()
    assert is_antipodal(a, c) is False and antipodal_margin(a, c) < 0


def test_frictionless_pinch_sits_on_the_boundary(frictionless_pinch, planar_pinch) -> None:
    """μ = 0 on the joining line: margin exactly 0, which does not count (strict test);
    the same pair with μ = 0.5 has margin μ = 0.5."""
    a, b = frictionless_pinch.contacts()
    assert antipodal_margin(a, b) == 0.0 and is_antipodal(a, b) is False
    assert antipodal_margin(*planar_pinch.contacts()) == pytest.approx(0.5)
    assert is_antipodal(*planar_pinch.contacts()) is True
