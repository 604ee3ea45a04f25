"""Pushing on the shared degenerate inputs (tests/conftest.py): zero-area supports, μ = 0 pushers,
coincident pusher points.

Fixtures: tests/conftest.py. A support without area or extent is an InputError naming the
field (``size``, ``vertices``, ``radius``, ``support``); a frictionless pusher gives a defined
mode whose contact force has no tangential part; two coincident pusher points act as one.
Slider: the 9 cm square of push_square.yaml (``μ_ground = 0.35``, 1.053 kg).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech import InputError
from contactmech.constants import STANDARD_GRAVITY
from contactmech.pushing import (
    PushMode,
    SolveStatus,
    box_support,
    disk_support,
    limit_surface,
    limit_surface_wrench,
    motion_cone,
    point_support,
    polygon_support,
    push_twist,
    stable_pushing,
    stable_translation_range,
)

SQUARE = limit_surface(box_support(0.09, 0.09), 0.35, 1.053 * STANDARD_GRAVITY)
BACK = -0.045  # x of the square's back face; pushers push +x into it


def test_zero_size_box_names_size(zero_size_box) -> None:
    with pytest.raises(InputError) as info:
        box_support(*zero_size_box)
    assert info.value.field == "size"


def test_zero_area_polygon_names_vertices(zero_area_polygon) -> None:
    with pytest.raises(InputError) as info:
        polygon_support(zero_area_polygon)
    message = str(info.value)
    assert info.value.field == "vertices" and ("zero area" in message or "sliver" in message)


def test_zero_radius_disk_names_radius() -> None:
    with pytest.raises(InputError) as info:
        disk_support(0.0)
    assert info.value.field == "radius"


@pytest.mark.parametrize("points", [[[0.0, 0.0]], [[0.1, 0.2], [0.1, 0.2]]])
def test_support_points_without_extent_have_no_limit_surface(points) -> None:
    """One point, or coincident points: c = 0, no moment to resist rotation."""
    region = point_support(points)
    assert region.size == 0.0
    with pytest.raises(InputError) as info:
        limit_surface(region, 0.35, 10.0)
    assert info.value.field == "support"


def test_frictionless_pusher_at_the_centre_line_translates_the_slider(frictionless_pinch):
    """μ = 0 pushing +x through the centre: pure translation, force along the normal."""
    point, normal = [BACK, 0.0], frictionless_pinch.normals[0]
    r = push_twist(SQUARE, point, normal, frictionless_pinch.mu, [0.05, 0.0])
    assert r.status is SolveStatus.SOLVED
    np.testing.assert_allclose(r.twist, [0.05, 0.0, 0.0], atol=1e-12)
    assert r.force[1] == 0.0 and r.force[0] > 0.0 and r.friction_ratio == 0.0


def test_frictionless_pusher_off_centre_slides_and_pushes_along_the_normal(frictionless_pinch):
    """μ = 0 at y = 0.02: the force is normal (+x), its torque -0.02 f turns the slider
    clockwise, and the pusher slides along the face (mode sliding, slip along ±y only)."""
    r = push_twist(SQUARE, [BACK, 0.02], frictionless_pinch.normals[0], 0.0, [0.05, 0.0])
    assert r.status is SolveStatus.SOLVED
    assert r.mode in (PushMode.SLIDING_LEFT, PushMode.SLIDING_RIGHT)
    assert r.force[1] == 0.0 and r.force[0] > 0.0 and r.friction_ratio == 0.0
    assert r.twist[2] < 0.0 and r.slip[0] == 0.0 and abs(r.slip[1]) > 1e-3
    # The slider's wrench is the pusher force and its moment about the centre.
    w = limit_surface_wrench(SQUARE, r.twist)
    np.testing.assert_allclose(w, [r.force[0], 0.0, -0.02 * r.force[0]], rtol=1e-9, atol=1e-12)


def test_frictionless_motion_cone_is_one_ray(frictionless_pinch) -> None:
    cone = motion_cone(SQUARE, [BACK, 0.02], frictionless_pinch.normals[0], 0.0)
    assert cone.status is SolveStatus.SOLVED
    np.testing.assert_allclose(cone.twists[0], cone.twists[1], atol=0)
    np.testing.assert_allclose(cone.forces, [[1.0, 0.0], [1.0, 0.0]], atol=0)


@pytest.mark.parametrize("mu", [None, -0.1, math.nan, math.inf])
def test_bad_pusher_friction_names_mu(mu) -> None:
    with pytest.raises(InputError) as info:
        push_twist(SQUARE, [BACK, 0.0], [1.0, 0.0], mu, [0.05, 0.0])
    assert info.value.field == "mu"


def test_frictionless_line_pusher_is_stable_only_straight_ahead(frictionless_pinch) -> None:
    """Two points at y = ±0.02 on the back face, μ = 0 (Lynch & Mason 1996): translating
    along the normal needs no friction (stable); any sideways component does (unstable)."""
    pts, nrm = [[BACK, -0.02], [BACK, 0.02]], [frictionless_pinch.normals[0]] * 2
    straight = stable_pushing(SQUARE, pts, nrm, 0.0, [0.05, 0.0, 0.0])
    assert straight.stable is True and straight.mode == "sticking"
    slanted = stable_pushing(SQUARE, pts, nrm, 0.0, [0.05, 0.02, 0.0])
    assert slanted.stable is False and slanted.status is SolveStatus.SOLVED
    [(lo, hi)] = stable_translation_range(SQUARE, pts, nrm, 0.0).intervals
    assert lo <= 0.0 <= hi and hi - lo <= 1e-7  # the set is the single direction 0


def test_coincident_pusher_points_act_as_one_point(coincident_contacts) -> None:
    """A zero-length line pusher at the centre line: straight ahead is stable, any turn is
    not, and the stable translations shrink to the single direction 0 (μ = 0.5 or not: a
    force through (-0.045, 0) along β has torque -0.045 sin β about the centre)."""
    pts = coincident_contacts.points + np.array([BACK, 0.0])
    nrm = [coincident_contacts.normals[0]] * 2
    assert stable_pushing(SQUARE, pts, nrm, 0.5, [0.05, 0.0, 0.0]).stable is True
    turning = stable_pushing(SQUARE, pts, nrm, 0.5, [0.05, 0.0, 0.3])
    assert turning.stable is False and turning.status is SolveStatus.SOLVED
    [(lo, hi)] = stable_translation_range(SQUARE, pts, nrm, 0.5).intervals
    assert lo <= 0.0 <= hi and hi - lo <= 1e-7
