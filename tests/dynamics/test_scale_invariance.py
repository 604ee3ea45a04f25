"""The planar simulator gives the same motion at every mass scale.

First principles: the equations of motion of rigid bodies with Coulomb friction and Newton
restitution are homogeneous of degree one in the masses (``M dv = h f_e + J^T c``, gravity
``f_e = M g``, friction ``|c_t| <= mu c_n``, restitution ``v_n+ = -e v_n-``): scaling every
mass by ``a`` scales every impulse by ``a`` and changes no velocity, so the trajectory is the
same, only its energies and impulses scale by ``a``. The island LCP is solved in the mass
unit of :func:`contactmech.dynamics.contact_law.nondimensionalise`; before it, a 1e-12 kg
circle in its box ended in ``lcp_failed``, as did the same scene at 1e100 kg, and a 1e-9 kg
box of a sliding scene failed to slide (its Delassus entries, 1e9, were far from the
friction rows' 1).

Lengths too: scaling every length by ``L`` (shapes, positions, velocities, gravity, and the
two settings that are lengths or speeds, ``contact_distance`` and ``restitution_threshold``,
whose defaults are for metre-sized scenes), times fixed, scales the trajectory by ``L``.
Before, a ``2e-7 x 1e-7`` m box was refused as "zero area" (the test was absolute below 1 m);
a fixed 1 nm contact slop made the 1e-9-scaled box stop 5 % short, and the LCP certificates'
floors of 1 m/s made the 1e-12-scaled one stop 9 % short, both reported as solved (now the
slop is a fraction of the contact distance and the island LCP is solved in a speed unit that
follows it: :func:`~contactmech.dynamics.contact_law.speed_unit`). From 1e-60 to 1e8 the
motion is the same; above, the scene is faster than light and refused; far below, the
moment of inertia underflows float64 and the body is refused, naming its shape.

The sliding box also has a closed form: it stops after ``v0^2 / (2 mu g)`` whatever its mass
(Coulomb's law; the scene ``scene_slide_bounce.yaml`` shows the same figure).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics.bodies import Body, Shape, ShapeType, StaticGeometry
from contactmech.dynamics.contact_law import nondimensionalise
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate
from contactmech.errors import InputError

FLOOR = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.5)
V0 = 1.0


def sliding_box() -> Scene:
    """A box launched at ``V0`` along a floor (``mu = 0.5``) beside a ball dropped on it
    (``e = 0.6``): sliding, sticking, an impact with the energy guard, at 10 ms steps."""
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.05], velocity=[V0, 0.0])
    ball = Body("ball", Shape.circle(0.05), 0.2, position=[0.6, 0.2], mu=0.5, restitution=0.6)
    return Scene((box, ball), (FLOOR,), timestep=0.01, duration=0.3)


def circle_in_box() -> Scene:
    """A bouncy circle (``e = 1``) thrown down inside a box resting on the floor: the scene
    that ended in ``lcp_failed`` at 1e-12 and 1e100 kg."""
    circle = Body(
        "b0",
        Shape.circle(0.046875),
        0.25,
        position=[0.0, 0.0625],
        velocity=[0.0, -0.5],
        mu=0.0,
        restitution=1.0,
    )
    box = Body("b1", Shape.box(0.25, 0.25), 1.0, position=[0.0, 0.125], mu=0.0)
    return Scene((circle, box), (FLOOR,), timestep=0.01, duration=0.2)


SCENES = {"sliding_box": sliding_box(), "circle_in_box": circle_in_box()}


def with_masses(scene: Scene, factor: float) -> Scene:
    bodies = tuple(dataclasses.replace(b, mass=b.mass * factor) for b in scene.bodies)
    return dataclasses.replace(scene, bodies=bodies)


def run(scene: Scene, engine: str) -> Trajectory:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OverlapWarning)
        return simulate(scene, engine=engine)


REFERENCE = {
    (name, engine): run(scene, engine)
    for name, scene in SCENES.items()
    for engine in ("reference", "compiled")
}


@pytest.mark.parametrize("engine", ["reference", "compiled"])
@pytest.mark.parametrize("name", sorted(SCENES))
@settings(max_examples=4, deadline=None, database=None)
@given(exponent=st.integers(-100, 100))
@example(exponent=-100)
@example(exponent=-12)
@example(exponent=100)
def test_same_motion_at_every_mass(name: str, engine: str, exponent: int) -> None:
    base = REFERENCE[(name, engine)]
    traj = run(with_masses(SCENES[name], 10.0**exponent), engine)
    assert traj.status == base.status and traj.status.success
    assert traj.lcp_failures == 0
    np.testing.assert_array_equal(traj.lcp_methods, base.lcp_methods)
    np.testing.assert_allclose(traj.poses, base.poses, rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(traj.twists, base.twists, rtol=0.0, atol=1e-9)
    np.testing.assert_allclose(traj.energy, base.energy * 10.0**exponent, rtol=1e-9)


def with_lengths(scene: Scene, scale: float) -> Scene:
    def shape(b: Body) -> Shape:
        if b.shape.type is ShapeType.CIRCLE:
            return Shape.circle(b.shape.radius * scale)
        return Shape.polygon(b.shape.vertices * scale)

    bodies = tuple(
        dataclasses.replace(
            b,
            shape=shape(b),
            position=np.asarray(b.position) * scale,
            velocity=np.asarray(b.velocity) * scale,
        )
        for b in scene.bodies
    )
    s = scene.settings
    return Scene(
        bodies,
        (FLOOR,),
        timestep=scene.timestep,
        duration=scene.duration,
        gravity=tuple(np.asarray(s.gravity) * scale),
        contact_distance=s.contact_distance * scale,
        restitution_threshold=s.restitution_threshold * scale,
    )


@pytest.mark.parametrize("engine", ["reference", "compiled"])
@settings(max_examples=3, deadline=None, database=None)
@given(exponent=st.integers(-60, 8))
@example(exponent=-60)
@example(exponent=-12)
@example(exponent=8)
def test_same_motion_at_every_length(engine: str, exponent: int) -> None:
    base = REFERENCE[("sliding_box", engine)]
    scale = 10.0**exponent
    traj = run(with_lengths(SCENES["sliding_box"], scale), engine)
    assert traj.status == base.status and traj.status.success
    np.testing.assert_array_equal(traj.lcp_methods, base.lcp_methods)
    np.testing.assert_allclose(traj.poses[..., :2] / scale, base.poses[..., :2], atol=1e-9)
    np.testing.assert_allclose(traj.poses[..., 2], base.poses[..., 2], atol=1e-9)
    np.testing.assert_allclose(traj.twists[..., 2], base.twists[..., 2], atol=1e-9)


def test_a_shape_whose_inertia_underflows_is_refused_by_name() -> None:
    with pytest.raises(InputError, match=r"body 'box': field 'shape'.*moment of inertia"):
        with_lengths(SCENES["sliding_box"], 1e-100)


@pytest.mark.parametrize("engine", ["reference", "compiled"])
def test_power_of_two_masses_give_identical_motion(engine: str) -> None:
    """The mass unit is a power of two, so masses scaled by ``2^j`` give bit-identical
    velocities (every product with a power of two is exact)."""
    base = REFERENCE[("sliding_box", engine)]
    traj = run(with_masses(SCENES["sliding_box"], 2.0**-70), engine)
    np.testing.assert_array_equal(traj.twists, base.twists)


@pytest.mark.parametrize("factor", [1e-9, 1.0, 1e9])
def test_box_stops_after_the_coulomb_distance(factor: float) -> None:
    """``v0^2 / (2 mu g)`` = 0.102 m at every mass (the box is alone: no ball)."""
    scene = with_masses(SCENES["sliding_box"], factor)
    scene = dataclasses.replace(scene, bodies=scene.bodies[:1], duration=0.4)
    traj = run(scene, "compiled")
    assert abs(traj.twists[-1, 0, 0]) < 1e-12
    travelled = traj.poses[-1, 0, 0] - traj.poses[0, 0, 0]
    assert travelled == pytest.approx(V0**2 / (2 * 0.5 * G), abs=V0 * scene.timestep)


def test_nondimensionalise_scales_only_the_impulse_block() -> None:
    """The friction rows (``E``, ``mu``, ``-Eᵀ``) keep their entries; the Delassus block
    ends with its largest diagonal entry in ``[1/2, 1)``; a zero block is left alone."""
    rng = np.random.default_rng(3)
    j = rng.normal(size=(2, 3))
    a = np.zeros((4, 4))
    a[:2, :2] = 1e-30 * j @ j.T
    a[:2, 2:] = 1.0
    a[2:, :2] = [[0.5, -1.0], [-1.0, 0.5]]
    before = a.copy()
    unit = nondimensionalise(a, 2)
    assert 0.5 <= np.diag(a[:2, :2]).max() < 1.0
    np.testing.assert_array_equal(a[:2, :2], before[:2, :2] * unit)
    np.testing.assert_array_equal(a[2:], before[2:])
    np.testing.assert_array_equal(a[:2, 2:], before[:2, 2:])
    assert nondimensionalise(np.zeros((3, 3)), 2) == 1.0


def test_nsgs_islands_are_the_same_at_every_mass() -> None:
    """A pile of 30 circles in a trough is one island of more than
    :data:`contactmech.lcp.policy.NSGS_MIN_CONTACTS` contacts, answered by NSGS, whose
    residual is relative to the impulse and velocity scales (:func:`.nsgs.natural_residual`):
    the same motion at 1e-100 and 1e100 kg."""
    walls = (
        FLOOR,
        StaticGeometry.halfplane([-0.05, 0.0], [1.0, 0.0], mu=0.5),
        StaticGeometry.halfplane([0.55, 0.0], [-1.0, 0.0], mu=0.5),
    )
    circles = tuple(
        Body(f"c{i}", Shape.circle(0.05), 1.0, position=[0.1 * (i % 6), 0.05 + 0.1 * (i // 6)])
        for i in range(30)
    )
    pile = Scene(circles, walls, timestep=0.01, duration=0.1)
    base = run(pile, "compiled")
    assert set(base.lcp_methods) == {"nsgs"}
    for factor in (1e-100, 1e100):
        traj = run(with_masses(pile, factor), "compiled")
        assert traj.status == base.status and traj.status.success
        np.testing.assert_allclose(traj.poses, base.poses, rtol=0.0, atol=1e-12)
