"""The compiled step: same trajectories as the reference step, same fidelity.

Agreement: the shipped example scenes, drops of every shape pair, penetrating starts (the
position post-stabilisation) and restitution (the energy guard) run through both steps and
agree to 1e-9 on poses and twists, with the same contact counts, failures, penetrations and
correction energies. Fidelity, with the closed forms of test_validation.py: the block on an
incline sticks (tan theta = 0.4 < mu = 0.5: no motion at all) and slides (tan theta = 0.6:
semi-implicit Euler gives ``x_n = a h^2 n (n + 1) / 2`` with ``a = g (sin - mu cos)``);
ten stacked boxes stay put for 10 s; a ball's apexes follow ``e^(2k) H`` (Newton's law).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from contactmech.constants import STANDARD_GRAVITY as G
from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate
from contactmech.dynamics.simulate_kernels import (
    is_packable,
    run_packed,
    simulate_packed,
)
from contactmech.dynamics.step_kernels import P_TOL, S_WARM
from contactmech.errors import InputError
from contactmech.files.scene_file import load_scene

EXAMPLES = sorted(
    p  # scenes with robot arms run on the reference step only (tests/dynamics/test_robots.py)
    for p in (Path(__file__).parents[2] / "src/contactmech/examples").glob("scene_*.yaml")
    if "\nrobots:" not in p.read_text()
    # the 200-body bin: its 2 s drop takes minutes on the reference step, and its islands are
    # solved to the LCP tolerance, not to 1e-9 (its first 24 bodies differ by 4e-8 m/s between
    # the steps within 0.1 s); tests/dynamics/test_soak.py checks its certified drop
    and p.stem != "scene_bin_200"
)
HEXAGON = [[0.06, 0], [0.03, 0.052], [-0.03, 0.052], [-0.06, 0], [-0.03, -0.052], [0.03, -0.052]]
FLOOR = StaticGeometry.halfplane([0.0, 0.0], [0.0, 1.0], mu=0.5)


def both(scene: Scene) -> tuple[Trajectory, Trajectory]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OverlapWarning)
        return simulate_packed(scene), simulate(scene, engine="reference")


def assert_agree(fast: Trajectory, ref: Trajectory, tol: float = 1e-9) -> None:
    np.testing.assert_allclose(fast.poses, ref.poses, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.twists, ref.twists, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.energy, ref.energy, rtol=0, atol=tol)
    np.testing.assert_array_equal(fast.contact_counts, ref.contact_counts)
    np.testing.assert_allclose(fast.penetration, ref.penetration, rtol=0, atol=tol)
    np.testing.assert_allclose(fast.correction_energy, ref.correction_energy, rtol=0, atol=tol)
    assert fast.max_penetration == pytest.approx(ref.max_penetration, abs=tol)
    assert (fast.steps, fast.lcp_failures, fast.failed_steps) == (
        ref.steps,
        ref.lcp_failures,
        ref.failed_steps,
    )
    assert fast.max_lcp_size == ref.max_lcp_size
    assert fast.initial_overlaps == ref.initial_overlaps
    assert fast.names == ref.names


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_scenes_agree_with_the_reference(path: Path) -> None:
    """Incline (box and rolling disk), slide and bounce, stack with a falling hexagon on a
    static triangle: the compiled trajectory is the reference's to 1e-9."""
    fast, ref = both(load_scene(path))
    assert_agree(fast, ref)
    assert fast.messages == ref.messages


def drop(shapes: list[Shape], seed: int, restitution: float = 0.0, mu: float = -1.0) -> Scene:
    """Bodies dropped, tumbling, on the floor and a static ramp (``mu < 0``: random mu)."""
    rng = np.random.default_rng(seed)
    bodies = tuple(
        Body(
            f"b{i}",
            shape,
            float(rng.uniform(0.3, 2.0)),
            position=[0.25 * i + rng.uniform(-0.03, 0.03), 0.15 + 0.22 * i],
            angle=float(rng.uniform(-3, 3)),
            velocity=[float(rng.uniform(-0.5, 0.5)), 0.0],
            angular_velocity=float(rng.uniform(-2, 2)),
            mu=float(rng.choice([0.3, 0.8])) if mu < 0 else mu,
            restitution=restitution,
        )
        for i, shape in enumerate(shapes)
    )
    ramp = StaticGeometry.polygon([[0.3, 0.0], [0.9, 0.0], [0.9, 0.12]], mu=0.6)
    return Scene(bodies, (FLOOR, ramp), timestep=0.005, duration=0.6)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize(
    "shapes",
    [
        [Shape.circle(0.06), Shape.circle(0.05), Shape.circle(0.08)],
        [Shape.box(0.2, 0.1), Shape.circle(0.05), Shape.box(0.1, 0.15)],
        [Shape.polygon(HEXAGON), Shape.box(0.15, 0.1), Shape.polygon(HEXAGON)],
    ],
    ids=["circles", "boxes-circles", "polygons"],
)
def test_drops_agree_with_the_reference(shapes: list[Shape], seed: int) -> None:
    """Tumbling drops onto the floor and a static ramp, bodies landing on each other."""
    fast, ref = both(drop(shapes, seed))
    assert_agree(fast, ref)


@pytest.mark.parametrize("seed", range(3))
def test_frictionless_drops_agree_with_the_reference(seed: int) -> None:
    """mu = 0: the friction rows of the LCP are degenerate (``beta = 0`` is forced through
    ``w_lambda = -beta_+ - beta_-``), and the reference's Lemke answers carry errors of about
    1e-11 N s there (well inside its certificate, 1e-9 relative), which a light body turns
    into 1e-9 rad/s; so these agree to 1e-7."""
    shapes = [Shape.box(0.2, 0.1), Shape.circle(0.05), Shape.box(0.1, 0.15)]
    fast, ref = both(drop(shapes, seed, mu=0.0))
    assert_agree(fast, ref, tol=1e-7)


@pytest.mark.parametrize("seed", range(3))
def test_bouncy_drops_agree_with_the_reference(seed: int) -> None:
    """Restitution 0.7 with friction: impacts and the energy guard take the same branch."""
    fast, ref = both(
        drop([Shape.box(0.2, 0.1), Shape.circle(0.05), Shape.box(0.1, 0.1)], seed, 0.7)
    )
    assert_agree(fast, ref)


def test_penetrating_starts_agree_with_the_reference() -> None:
    """Bodies created inside the floor and inside each other: the post-stabilisation LCP
    lifts them identically (correction energy included) and warns the same way."""
    bodies = (
        Body("sunk", Shape.box(0.2, 0.1), 1.0, position=[0.0, 0.04], angle=0.1),
        Body("on top", Shape.box(0.2, 0.1), 1.0, position=[0.02, 0.12]),
        Body("ball", Shape.circle(0.05), 0.5, position=[0.5, 0.03]),
        Body("twin", Shape.circle(0.05), 0.5, position=[0.56, 0.04]),
    )
    scene = Scene(bodies, (FLOOR,), timestep=0.002, duration=0.5)
    with pytest.warns(OverlapWarning):
        fast = simulate_packed(scene)
    fast, ref = both(scene)
    assert ref.correction_energy.sum() > 0.01  # the correction really ran
    assert_agree(fast, ref)
    assert fast.messages == ref.messages


def test_chunked_runs_equal_one_call() -> None:
    """Running in chunks (for a progress callback) carries the warm start across chunks."""
    scene = load_scene(EXAMPLES[-1])
    whole = simulate_packed(scene)
    seen: list[int] = []
    parts = simulate_packed(scene, on_step=seen.append, chunk=37)
    np.testing.assert_array_equal(parts.poses, whole.poses)
    np.testing.assert_array_equal(parts.twists, whole.twists)
    assert seen == list(range(whole.steps))


def incline(tan_theta: float, duration: float) -> Scene:
    theta = math.atan(tan_theta)
    normal = [-math.sin(theta), math.cos(theta)]
    block = Body(
        "block",
        Shape.box(0.2, 0.1),
        1.0,
        position=[0.05 * normal[0], 0.05 * normal[1]],
        angle=theta,
        mu=0.5,
    )
    ground = StaticGeometry.halfplane([0, 0], normal, mu=0.5)
    return Scene((block,), (ground,), timestep=0.001, duration=duration)


def test_simulate_dispatches_on_the_engine() -> None:
    """``simulate`` runs the compiled step by default, the reference on request or when the
    scene's LCP method is not ``auto``; a bad engine is an InputError naming it."""
    scene = load_scene(EXAMPLES[0])
    auto = simulate(scene, 0.1)
    np.testing.assert_array_equal(auto.poses, simulate_packed(scene, 0.1).poses)
    lemke = Scene(scene.bodies, scene.static, timestep=scene.timestep, lcp_method="lemke")
    assert not is_packable(lemke)
    np.testing.assert_array_equal(
        simulate(lemke, 0.1).poses, simulate(lemke, 0.1, engine="reference").poses
    )
    with pytest.raises(InputError, match="engine"):
        simulate(scene, 0.1, engine="fast")
    with pytest.raises(InputError, match="engine"):
        simulate(lemke, 0.1, engine="compiled")


def test_incline_sticks() -> None:
    """tan theta = 0.4 < mu = 0.5: static friction holds; < 1e-9 m in 2 s (MuJoCo's incline
    test)."""
    traj = simulate_packed(incline(0.4, 2.0))
    assert np.abs(traj.poses[:, 0] - traj.poses[0, 0]).max() < 1e-9
    assert traj.lcp_failures == 0


def test_incline_slides_as_the_closed_form() -> None:
    """tan theta = 0.6 > mu = 0.5: ``a = g (sin - mu cos)``; the discrete distance
    ``a h^2 n (n + 1) / 2`` within 0.1 % after 1 s, flat (no tipping)."""
    scene = incline(0.6, 1.0)
    traj = simulate_packed(scene)
    theta = math.atan(0.6)
    a = G * (math.sin(theta) - 0.5 * math.cos(theta))
    n, h = traj.steps, scene.timestep
    moved = np.linalg.norm(traj.poses[-1, 0, :2] - traj.poses[0, 0, :2])
    assert moved == pytest.approx(a * h * h * n * (n + 1) / 2, rel=1e-3)
    assert abs(traj.poses[-1, 0, 2] - theta) < 1e-9


def test_ten_box_stack_neither_drifts_nor_sinks_in_ten_seconds() -> None:
    """Ten 0.2 m boxes, mu = 0.5, h = 1 ms, 10 s: drift <= 1e-9 m, sink <= 1e-6 m."""
    boxes = tuple(
        Body(f"b{i}", Shape.box(0.2, 0.2), 1.0, position=[0.0, 0.1 + 0.2 * i], mu=0.5)
        for i in range(10)
    )
    traj, stats = run_packed(Scene(boxes, (FLOOR,), timestep=0.001, duration=10.0))
    drift = np.abs(traj.poses[:, :, ::2] - traj.poses[0, :, ::2]).max()  # x and theta
    sink = (traj.poses[0, :, 1] - traj.poses[:, :, 1]).max()
    assert drift <= 1e-9 and sink <= 1e-6
    assert traj.lcp_failures == 0
    assert stats[S_WARM] >= traj.steps - 10  # warm starts: all but the first few steps


def test_bounce_apexes_follow_e_to_the_2k() -> None:
    """A ball dropped from H with e = 0.5 rebounds to e^(2k) H (within the step's travel)."""
    e, height, r, h = 0.5, 1.0, 0.05, 0.001
    ball = Body("ball", Shape.circle(r), 1.0, position=[0, height + r], restitution=e)
    traj = simulate_packed(Scene((ball,), (FLOOR,), timestep=h, duration=1.6))
    vy = traj.twists[:, 0, 1]
    bounce = np.flatnonzero((vy[:-1] < 0) & (vy[1:] > 0))
    assert len(bounce) >= 4
    np.testing.assert_allclose(vy[bounce + 1] / -vy[bounce], e, rtol=1e-12)
    for k in range(1, 4):
        apex = traj.poses[bounce[k - 1] + 1 : bounce[k] + 1, 0, 1].max() - r
        expected = height * e ** (2 * k)
        assert abs(apex - expected) <= (1 + e) * (-vy[bounce[k - 1]]) * h + k * G * h * h


def test_failed_lcps_are_counted_and_stop_the_island(monkeypatch) -> None:
    """A failing solve (here: a certificate tolerance no answer can meet) is counted, its
    message kept, and the island's bodies stop for the step, as in the reference step;
    the body without contacts flies on."""
    import contactmech.dynamics.simulate_kernels as cs

    params = cs._params

    def failing(scene: Scene) -> np.ndarray:
        p = params(scene)
        p[P_TOL] = -1.0
        return p

    monkeypatch.setattr(cs, "_params", failing)
    box = Body("box", Shape.box(0.2, 0.1), 1.0, position=[0, 0.05], velocity=[1, 0])
    free = Body("free", Shape.circle(0.1), 1.0, position=[5, 5])
    traj = simulate_packed(Scene((box, free), (FLOOR,), timestep=0.01, duration=0.05))
    assert traj.lcp_failures == 5 and traj.failed_steps == 5
    assert traj.messages[0].startswith("t = 0.01 s: LCP of 8 unknowns failed (failed_check")
    assert traj.messages[0].endswith("island stopped")
    assert np.all(traj.twists[1:, 0] == 0.0)
    assert traj.twists[-1, 1, 1] == pytest.approx(-G * 0.05)


def test_empty_and_zero_length_runs() -> None:
    """No steps: the reference's one-sample trajectory; no bodies: steps of nothing."""
    scene = load_scene(EXAMPLES[0])
    assert_agree(simulate_packed(scene, 0.0), simulate(scene, 0.0, engine="reference"))
    empty = simulate_packed(Scene((), (FLOOR,), duration=0.01))
    assert empty.poses.shape == (11, 0, 3) and empty.lcp_failures == 0
