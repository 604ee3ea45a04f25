"""Contact dynamics on the shared degenerate inputs (tests/conftest.py): zero-size shapes,
coincident bodies, frictionless sliding.

Fixtures: tests/conftest.py. Zero-size shapes are an InputError naming the field; bodies
placed on top of each other give one overlap warning, finite states and no LCP failure; a
box sliding on frictionless ground keeps its speed exactly (Coulomb with μ = 0 has no
tangential impulse), while μ = 0.5 decelerates it by μ g.
"""

from __future__ import annotations

import numpy as np
import pytest

from contactmech import InputError, OverlapWarning, Scene, simulate
from contactmech.constants import STANDARD_GRAVITY
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry


def test_zero_size_box_names_size(zero_size_box) -> None:
    with pytest.raises(InputError) as info:
        Shape.box(*zero_size_box, where="body 'b'")
    assert info.value.field == "size" and "body 'b'" in str(info.value)


def test_zero_area_polygon_names_vertices(zero_area_polygon) -> None:
    for make in (Shape.polygon, StaticGeometry.polygon):
        with pytest.raises(InputError) as info:
            make(zero_area_polygon)
        assert info.value.field == "vertices"


@pytest.mark.parametrize("radius", [0.0, -1.0])
def test_zero_radius_circle_names_radius(radius: float) -> None:
    with pytest.raises(InputError) as info:
        Shape.circle(radius)
    assert info.value.field == "radius"


def test_zero_normal_half_plane_names_normal() -> None:
    with pytest.raises(InputError) as info:
        StaticGeometry.halfplane([0, 0], [0, 0])
    assert info.value.field == "normal"


def ground(mu: float) -> StaticGeometry:
    return StaticGeometry.halfplane([0, 0], [0, 1], mu=mu)


@pytest.mark.parametrize(
    ("shape", "height", "depth"),
    [(Shape.circle(0.1), 0.1, 0.2), (Shape.box(0.1, 0.1), 0.05, 0.1)],
    ids=["circles", "boxes"],
)
def test_coincident_bodies_are_pushed_apart_without_failures(shape, height, depth) -> None:
    """Two equal bodies at one place on the ground: the overlap (a full diameter or side) is
    reported once, the solver never fails, states stay finite and the bodies separate."""
    a = Body("a", shape, 1.0, position=(0.0, height))
    b = Body("b", shape, 1.0, position=(0.0, height))
    scene = Scene([a, b], [ground(0.5)], timestep=0.01, duration=0.1)
    with pytest.warns(OverlapWarning) as record:
        traj = simulate(scene)
    assert len(record) == 1
    assert traj.initial_overlaps == (("a", "b", pytest.approx(depth)),)
    assert traj.lcp_failures == 0 and traj.failed_steps == 0
    assert np.isfinite(traj.poses).all() and np.isfinite(traj.twists).all()
    gap = np.linalg.norm(traj.poses[-1, 0, :2] - traj.poses[-1, 1, :2])
    assert gap > 0.5 * depth  # started at 0


@pytest.mark.parametrize(("mu", "decel"), [(0.0, 0.0), (0.5, 0.5 * STANDARD_GRAVITY)])
def test_sliding_box_decelerates_by_mu_g(mu: float, decel: float) -> None:
    """A 0.2 x 0.1 box at 1 m/s on the ground, 20 steps of 0.01 s: v = 1 - μ g t."""
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=(0, 0.05), velocity=(1.0, 0.0), mu=mu)
    traj = simulate(Scene([box], [ground(mu)], timestep=0.01, duration=0.2))
    assert traj.lcp_failures == 0
    assert traj.twists[-1, 0, 0] == pytest.approx(1.0 - decel * 0.2, abs=1e-12)
    assert abs(traj.twists[-1, 0, 1]) < 1e-12 and abs(traj.twists[-1, 0, 2]) < 1e-12
    assert traj.poses[-1, 0, 1] == pytest.approx(0.05, abs=1e-9)  # neither sinks nor hops


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("velocity", [4e8, 0.0]),
        ("angular_velocity", 4e9),  # 0.11 m bounding radius: a corner at 4.5e8 m/s
        ("force", [4e11, 0.0]),  # 1 kg, h = 1 ms: 4e8 m/s gained in one step
        ("torque", 4e10),  # I = m (w² + h²) / 12: a corner gains 1.1e9 m/s per step
    ],
)
def test_faster_than_light_is_an_input_error(key: str, value: object) -> None:
    """Rigid-body mechanics ends at the speed of light (constants.SPEED_OF_LIGHT)."""
    body = Body(name="b", shape=Shape.box(0.2, 0.1), mass=1.0, **{key: value})
    with pytest.raises(InputError) as info:
        Scene([body], timestep=1e-3)
    assert info.value.field == key and "light" in str(info.value)
    slow = Body(name="b", shape=Shape.box(0.2, 0.1), mass=1.0, velocity=[2.9e8, 0.0])
    Scene([slow], timestep=1e-3)  # just below the limit: accepted


def test_sizes_beyond_float_resolution_are_an_input_error() -> None:
    from contactmech.dynamics.simulate import MAX_SIZE_RATIO

    small = Body(name="pebble", shape=Shape.circle(1e-3), mass=1.0)
    ok = Body(name="rock", shape=Shape.circle(1e-3 * MAX_SIZE_RATIO), mass=1.0, position=[0, 1e10])
    Scene([small, ok])
    huge = Body(name="planet", shape=Shape.circle(1e-3 * MAX_SIZE_RATIO * 4), mass=1.0)
    with pytest.raises(InputError, match="pebble") as info:
        Scene([small, huge])
    assert info.value.field == "shape" and info.value.where == "body 'planet'"
