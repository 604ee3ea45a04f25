"""Penetration recovery without energy and the fidelity it must keep
(tests/dynamics/test_compiled_step.py).

The velocity rows of a penetrating contact get no Baumgarte push (``b = 0``); penetration is
removed by position post-stabilisation (Cline and Pai, ICRA 2003; dynamics.stabilization),
which moves poses and leaves velocities alone. Energy bound used here, per step ``k``::

    E_(k+1) - E_k <= C_k - h sum_i m_i g . dv_i + h^2 |g|^2 sum_i m_i / 2 + 1e-9

where ``C_k = -sum_i m_i g . dp_i`` is the potential energy the correction added
(``Trajectory.correction_energy``) and ``dv_i`` the change of body ``i``'s linear velocity.
Derivation (scenes without applied loads): ``v* = v + h g`` (linear part), ``v+`` after the
contact impulses, ``q+ = q + h v+ + dq``; with ``K`` the kinetic energy,
``K(v*) - K(v) = h sum m g . v + h^2 |g|^2 sum m / 2`` and the potential energy changes by
``-h sum m g . v+ + C``, so exactly::

    E_(k+1) - E_k - C_k = [K(v+) - K(v*)] - h sum_i m_i g . dv_i + h^2 |g|^2 sum_i m_i / 2.

The energy guard of dynamics.stewart_trinkle keeps ``K(v+) <= K(v*)`` (up to ``1e-12 (1 + K)``
J), which gives the bound; it holds with equality in free flight (``dv = h g``: the
loss ``m |g|^2 h^2 / 2``). The former allowance ``h |g| sum m_i |dv_i|`` (from "``h |g| |p|``,
an impulse ``p`` lifts the body during its step", taking ``|p| = m |dv|``) dropped the gravity
part of the impulse, ``p = m dv - h m g``: it lacks up to ``h^2 |g|^2 sum m / 2`` where a
velocity change points straight up. Counterexample (hypothesis, reproduced exactly in
:func:`test_restitution_bounce_lifting_a_resting_box`): a circle (``m_c``, ``e = 1``) inside
a box (``m_b``) resting on the floor falls ``h`` and rebounds at ``u = h |g|`` on step 1,
dragging the box (its penetrating contact has ``b = 0``) from ``v* = -h g`` to ``+h |g|``;
``K(v+) - K(v*) = -3 m_c h^2 |g|^2 / 2 <= 0``, so the simulator keeps its documented guard,
and ``E_2 - E_1 - C_1 = h^2 |g|^2 (m_c + 3 m_b / 2)``, above the former allowance
``h^2 |g|^2 (2 m_c + m_b)`` when ``m_b > 2 m_c``. The test's allowance was wrong, not the
simulator. Without the guard the same circle thrown down at 0.5 m/s lifts the box at 0.6 m/s
(``K(v+) > K(v*)``) and breaks the bound by 0.16 J (checked below).

The correction of a step lifts no body by more than the deepest penetration ``d_k`` at its
start (it removes the fraction beta = 0.2 of each predicted penetration; a chain of ``n``
bodies adds up at most ``n beta`` of it), so ``C_k <= |g| d_k sum_i m_i``; from an initial
overlap of depth ``d`` alone the total is the lift ``m |g| d`` (checked exactly below).
Penetrations that arise during a run come from the first-order rotation of a spinning corner
(``r (omega h)^2 / 2``, 0.3 mm for a box spinning at 7 rad/s at h = 10 ms) and are
recovered the same way.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics import stewart_trinkle
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.contact_law import ENERGY_SLACK, energy_grew
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate

FLOOR = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.5)


def quiet(scene: Scene, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OverlapWarning)
        return simulate(scene, **kw)


def energy_allowance(scene: Scene, traj: Trajectory) -> np.ndarray:
    """Per step ``C_k - h sum_i m_i g . dv_i + h^2 |g|^2 sum_i m_i / 2`` (module docstring)."""
    masses = np.array([b.mass for b in scene.bodies])
    g = np.asarray(scene.gravity, dtype=float)
    h = scene.timestep
    dv = np.diff(traj.twists[:, :, :2], axis=0)
    lift = -h * (dv @ g) @ masses
    return traj.correction_energy + lift + 0.5 * h * h * float(g @ g) * masses.sum()


def circle_in_box(velocity: float = 0.0) -> Scene:
    """The hypothesis counterexample: a circle (e = 1) inside a box resting on the floor
    (``mu = 0`` for both, the floor's 0.5), optionally thrown down at ``velocity``."""
    circle = Body(
        "b0",
        Shape.circle(0.046875),
        0.25,
        position=[0.0, 0.0625],
        velocity=[0.0, velocity],
        mu=0.0,
        restitution=1.0,
    )
    box = Body("b1", Shape.box(0.25, 0.25), 1.0, position=[0.0, 0.125], mu=0.0)
    return Scene((circle, box), (FLOOR,), timestep=0.01, duration=0.6)


def test_box_started_inside_the_floor_does_not_jump() -> None:
    """A regression: a 0.1 m box 1 cm into the floor reached y = 0.245 m at 2 m/s under a
    velocity-level Baumgarte term. Now it rises to rest (y = 0.05) and never moves faster
    than rounding; its energy gain is exactly the lift m g d = 0.0981 J."""
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.04])
    with pytest.warns(OverlapWarning, match=r"'box' and static 0 by 0.01 m"):
        traj = simulate(Scene((box,), (FLOOR,), timestep=0.001, duration=1.0))
    assert traj.poses[:, 0, 1].max() <= 0.05 + 1e-12
    assert traj.poses[-1, 0, 1] == pytest.approx(0.05, abs=1e-9)
    assert np.abs(traj.twists[:, 0]).max() < 1e-12
    assert traj.energy.max() <= traj.energy[0] + 1.0 * G * 0.01 + 1e-9
    assert traj.correction_energy.sum() == pytest.approx(G * 0.01, rel=1e-6)
    assert "'box' and static 0 by 0.01 m" in traj.messages[0]
    assert traj.initial_overlaps == (("box", "static 0", pytest.approx(0.01)),)


def test_coincident_boxes_separate_without_flying_apart() -> None:
    """A regression: two boxes created at the same place flew apart at 20 m/s. Now the upper
    one is lifted by its height (0.1 m) at the position level and both stay at rest."""
    a = Body("a", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.05])
    b = Body("b", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.05])
    with pytest.warns(OverlapWarning, match=r"'a' and 'b' by 0.1 m"):
        traj = simulate(Scene((a, b), (FLOOR,), timestep=0.001, duration=1.0))
    assert np.abs(traj.twists[:, :, :2]).max() < 1e-6
    assert sorted(traj.poses[-1, :, 1]) == pytest.approx([0.05, 0.15], abs=1e-9)
    assert traj.lcp_failures == 0
    assert traj.energy.max() <= traj.energy[0] + 2.0 * G * 0.1 + 1e-9


def test_no_overlap_no_warning() -> None:
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.05])
    with warnings.catch_warnings():
        warnings.simplefilter("error", OverlapWarning)
        traj = simulate(Scene((box,), (FLOOR,), timestep=0.01, duration=0.1))
    assert traj.messages == () and traj.initial_overlaps == ()
    assert np.all(traj.correction_energy == 0.0)


@st.composite
def overlapping_drops(draw: st.DrawFn) -> Scene:
    """1-3 boxes or circles placed so that they may overlap each other and the floor."""
    bodies = []
    for i in range(draw(st.integers(1, 3))):
        if draw(st.booleans()):
            shape = Shape.circle(draw(st.floats(0.03, 0.1)))
        else:
            shape = Shape.box(draw(st.floats(0.05, 0.3)), draw(st.floats(0.05, 0.3)))
        bodies.append(
            Body(
                f"b{i}",
                shape,
                draw(st.floats(0.2, 3.0)),
                position=[draw(st.floats(-0.1, 0.1)), draw(st.floats(0.0, 0.3))],
                angle=draw(st.floats(-3, 3)),
                velocity=[draw(st.floats(-1, 1)), draw(st.floats(-1, 1))],
                mu=draw(st.floats(0, 1)),
                restitution=draw(st.sampled_from([0.0, 0.5, 1.0])),
            )
        )
    return Scene(tuple(bodies), (FLOOR,), timestep=0.01, duration=0.6)


@settings(max_examples=20, deadline=None)
@given(overlapping_drops())
@example(circle_in_box())
def test_energy_bounded_from_overlapping_starts(scene: Scene) -> None:
    """The module docstring's bound, on every step, from overlapping starts."""
    traj = quiet(scene)
    masses = np.array([b.mass for b in scene.bodies])
    assert np.all(np.diff(traj.energy) <= energy_allowance(scene, traj) + 1e-9)
    assert np.all(traj.correction_energy <= G * masses.sum() * traj.penetration + 1e-12)
    assert np.all(np.abs(traj.twists[:, :, :2]) < 10.0)  # nothing is launched
    assert traj.lcp_failures == 0


@pytest.mark.parametrize("engine", ["reference", "compiled"])
def test_restitution_bounce_lifting_a_resting_box(engine: str) -> None:
    """The counterexample in closed form (module docstring), h g = 0.0981 m/s: on step 1 the
    circle rebounds at +h g and carries the box up at +h g; the energy rise minus the
    correction is h^2 g^2 (m_c + 3 m_b / 2) = 0.016842 J, above the former allowance
    h^2 g^2 (2 m_c + m_b) = 0.014435 J and within the bound h^2 g^2 (5 m_c + 3 m_b) / 2."""
    scene = circle_in_box()
    traj = quiet(scene, engine=engine)
    hg, m_c, m_b = scene.timestep * G, 0.25, 1.0
    assert traj.twists[2, :, 1] == pytest.approx([hg, hg], rel=1e-12)
    rise = traj.energy[2] - traj.energy[1] - traj.correction_energy[1]
    assert rise == pytest.approx(hg**2 * (m_c + 1.5 * m_b), rel=1e-9)
    assert rise > hg**2 * (2 * m_c + m_b) + 1e-3
    assert energy_allowance(scene, traj)[1] - traj.correction_energy[1] == pytest.approx(
        hg**2 * (2.5 * m_c + 1.5 * m_b), rel=1e-9
    )


def test_the_bound_fails_without_the_energy_guard(monkeypatch: pytest.MonkeyPatch) -> None:
    """The bound is what the energy guard provides: the circle thrown down at 0.5 m/s would
    lift the box at 0.6 m/s (K(v+) > K(v*)); the guard re-solves it with e = 0 (both stop)."""
    scene = circle_in_box(-0.5)
    traj = quiet(scene, engine="reference")
    assert np.all(np.diff(traj.energy) <= energy_allowance(scene, traj) + 1e-9)
    assert np.abs(traj.twists[2:, :, :2]).max() < 1e-12
    monkeypatch.setattr(stewart_trinkle, "ENERGY_SLACK", math.inf)
    unguarded = quiet(scene, engine="reference")
    assert unguarded.twists[2, 1, 1] > 0.5
    assert (np.diff(unguarded.energy) - energy_allowance(scene, unguarded)).max() > 0.1


@pytest.mark.parametrize("engine", ["reference", "compiled"])
@pytest.mark.parametrize("factor", [1e-6, 1e6])
def test_the_energy_guard_fires_at_every_mass(engine: str, factor: float) -> None:
    """Scaling every mass by ``a`` scales every kinetic energy by ``a`` and changes no
    velocity (the equations of motion are homogeneous in the masses), so the guard must fire
    as at unit mass: both bodies stop. Its former absolute ``+ 1e-12`` J slack let the
    circle lift the box once the energies (0.03 a J) fell to its size."""
    base = circle_in_box(-0.5)
    scene = dataclasses.replace(
        base, bodies=tuple(dataclasses.replace(b, mass=b.mass * factor) for b in base.bodies)
    )
    traj = quiet(scene, engine=engine)
    assert traj.status.success and traj.lcp_failures == 0
    assert np.abs(traj.twists[2:, :, :2]).max() < 1e-12
    assert np.all(np.diff(traj.energy) <= energy_allowance(scene, traj) + 1e-9 * factor)


def test_the_energy_guard_is_relative() -> None:
    """The test itself at energies far below 1 J (a 1e-20 kg body at 1 m/s)."""
    assert energy_grew(3e-20, 1e-20, ENERGY_SLACK)
    assert not energy_grew(1e-20 * (1 + 0.5 * ENERGY_SLACK), 1e-20, ENERGY_SLACK)
    assert not energy_grew(0.0, 0.0, ENERGY_SLACK)


def test_resting_stack_of_ten_neither_sinks_nor_drifts() -> None:
    """Fidelity: ten 0.2 m boxes (mu = 0.5) stacked on the floor for 10 s sink
    <= 1e-6 m and drift <= 1e-9 m (pymunk drifts 0.3 mm in 2 s). Run here at h = 10 ms
    (1,000 steps of the pure-Python step); benchmarks/soak_simulate.py runs h = 1 ms."""
    bodies = tuple(
        Body(f"b{i}", Shape.box(0.2, 0.2), 1.0, position=[0.0, 0.1 + 0.2 * i], mu=0.5)
        for i in range(10)
    )
    traj = simulate(Scene(bodies, (FLOOR,), timestep=0.01, duration=10.0))
    sink = (traj.poses[0, :, 1] - traj.poses[:, :, 1]).max()
    drift = np.abs(traj.poses[:, :, 0] - traj.poses[0, :, 0]).max()
    assert sink <= 1e-6 and drift <= 1e-9
    assert traj.lcp_failures == 0


def test_block_on_incline_tan_04_mu_05_sticks() -> None:
    """Fidelity: tan(theta) = 0.4 < mu = 0.5, h = 1 ms, 2 s: moves < 1e-9 m (MuJoCo
    creeps 7 mm, PyBullet 0.14 mm in the same test)."""
    theta, mu = math.atan(0.4), 0.5
    normal = [-math.sin(theta), math.cos(theta)]
    incline = StaticGeometry.halfplane([0.0, 0.0], normal, mu=mu)
    block = Body(
        "block", Shape.box(0.2, 0.1), 1.0, position=0.05 * np.array(normal), angle=theta, mu=mu
    )
    traj = simulate(Scene((block,), (incline,), timestep=0.001, duration=2.0))
    assert np.abs(traj.poses[:, 0] - traj.poses[0, 0]).max() < 1e-9
    assert traj.lcp_failures == 0
