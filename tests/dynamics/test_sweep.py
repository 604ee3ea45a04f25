"""Sweeps (``contactmech.dynamics.sweep``) and ``simulate_many`` on Dask (``sweep_run``).

References: the closed form of a box sliding to rest on a floor (``v(t) = v0 - mu g t``,
the deceleration of Coulomb friction, pair mu = sqrt(mu_a mu_b)) for the rows' final
twists, and in 3-D that of a ball sliding without spin (its spin-up, ``5 mu g t / (2 r)``);
numpy's ``SeedSequence`` spawn keys for the draws (a run's draws do not depend on how many
runs there are).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import contactmech as cm
from contactmech.dynamics import Body, Scene, Shape, StaticGeometry
from contactmech.dynamics.spatial_bodies import SpatialBody, SpatialShape, SpatialStatic
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.sweep import (
    apply_parameters,
    check_keys_against,
    run_parameters,
    sweep_spec,
)
from contactmech.dynamics.sweep_run import FIXED_COLUMNS
from contactmech.errors import InputError

pa = pytest.importorskip("pyarrow")
pytest.importorskip("dask")

G = 9.81


def slider() -> Scene:
    box = Body("box", Shape.box(0.2, 0.1), 1.0, [0.0, 0.05], velocity=[1.0, 0.0], mu=0.5)
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
    return Scene((box,), (floor,), timestep=0.01, duration=0.05)


SWEEP = {
    "samples": 2,
    "seed": 5,
    "vary": {
        "box.mu": [0.2, 0.5],
        "box.velocity[0]": {"uniform": [0.8, 1.2]},
    },
}


def test_grid_times_samples_in_run_order() -> None:
    spec = sweep_spec({"samples": 3, "vary": {"a.mu": [1, 2], "a.angle": {"range": [0, 1, 3]}}})
    assert spec.runs == 2 * 3 * 3
    points = [run_parameters(spec, r) for r in range(spec.runs)]
    assert [p["a.mu"] for p in points[::9]] == [1.0, 2.0]  # first key slowest
    assert [p["a.angle"] for p in points[:9:3]] == [0.0, 0.5, 1.0]


def test_a_runs_draws_depend_on_the_run_only() -> None:
    """Run r draws from SeedSequence(seed, spawn_key=(r,)): the same value in a sweep of 4
    or of 40 samples, and the first draw equals numpy's own for that seed sequence."""
    few = sweep_spec({"samples": 4, "seed": 9, "vary": {"a.mu": {"normal": [1, 0.1]}}})
    many = sweep_spec({"samples": 40, "seed": 9, "vary": {"a.mu": {"normal": [1, 0.1]}}})
    assert run_parameters(few, 3) == run_parameters(many, 3)
    expect = np.random.default_rng(np.random.SeedSequence(9, spawn_key=(3,))).normal(1, 0.1)
    assert run_parameters(few, 3)["a.mu"] == expect


@pytest.mark.parametrize(
    "sweep, field",
    [
        ({"vary": {"mu": [1]}}, "vary.mu"),
        ({"vary": {"box.colour": [1]}}, "vary.box.colour"),
        ({"vary": {"box.mu[0]": [1]}}, "vary.box.mu[0]"),
        ({"vary": {"box.mu": []}}, "vary.box.mu"),
        ({"vary": {"box.mu": {"beta": [1, 2]}}}, "vary.box.mu"),
        ({"vary": {"box.mu": {"uniform": [2, 1]}}}, "vary.box.mu"),
        ({"vary": {"box.mu": {"range": [0, 1]}}}, "vary.box.mu"),
        ({"vary": {"box.mu": [1]}, "sample": 3}, "sample"),
        ({"vary": {"box.mu": [1]}, "samples": 0}, "samples"),
        ({"vary": {}}, "vary"),
    ],
)
def test_bad_sweeps_name_the_key(sweep: dict, field: str) -> None:
    with pytest.raises(InputError) as err:
        sweep_spec(sweep)
    assert err.value.field == field


def test_unknown_body_is_refused_before_running() -> None:
    with pytest.raises(InputError, match="not a body"):
        cm.simulate_many(slider(), {"vary": {"ball.mu": [1]}}, scheduler="synchronous")


def test_apply_parameters_sets_components_and_settings() -> None:
    scene = apply_parameters(slider(), {"box.position[1]": 0.06, "timestep": 0.005, "box.mu": 1})
    assert scene.bodies[0].position.tolist() == [0.0, 0.06]
    assert scene.timestep == 0.005 and scene.bodies[0].mu == 1.0 and scene.duration == 0.05


@pytest.fixture(scope="module")
def table():
    return cm.simulate_many(slider(), SWEEP, scheduler="synchronous", progress=False)


def test_rows_are_the_runs_with_the_closed_form(table) -> None:
    assert table.num_rows == 4 and table.column("run").to_pylist() == [0, 1, 2, 3]
    assert tuple(table.column_names[: len(FIXED_COLUMNS)]) == FIXED_COLUMNS
    rows = table.to_pylist()
    for r in rows:
        assert r["status"] == "ok" and r["error"] is None and r["steps"] == 5
        v0, mu = r["box.velocity[0]"], r["box.mu"]
        assert 0.8 <= v0 <= 1.2
        # sliding box: v = v0 - mu g t after 0.05 s (Coulomb friction, the pair's mu the
        # geometric mean of the box's and the floor's 0.5)
        pair = np.sqrt(mu * 0.5)
        assert r["final_twists"][0][0] == pytest.approx(v0 - pair * G * 0.05, abs=1e-9)
        assert r["max_residual"] <= slider().settings.lcp_tolerance
    meta = json.loads(table.schema.metadata[b"contactmech"])
    assert meta["bodies"] == ["box"] and meta["seed"] == 5


def test_two_workers_give_the_same_table_bit_for_bit(table, tmp_path) -> None:
    """A local cluster of 2 worker processes: the same table (all but run_time), rows in
    run order, and the streamed Parquet file reads back as the returned table."""
    out = tmp_path / "runs.parquet"
    other = cm.simulate_many(slider(), SWEEP, workers=2, out=out, progress=False)
    assert other.drop(["run_time"]).equals(table.drop(["run_time"]))
    import pyarrow.parquet as pq

    assert pq.read_table(out).equals(other)


def test_a_failing_run_is_a_row() -> None:
    t = cm.simulate_many(
        slider(), {"vary": {"box.mass": [1.0, -1.0]}}, scheduler="synchronous", progress=False
    )
    ok, bad = t.to_pylist()
    assert ok["status"] == "ok" and bad["status"] == "error"
    assert "mass" in bad["error"] and bad["final_poses"] is None and np.isnan(bad["max_residual"])


def ball() -> SpatialScene:
    """A ball launched sliding without spin on a plane, the exact friction cone."""
    body = SpatialBody(
        "ball", SpatialShape.sphere(0.05), 1.0, position=[0, 0, 0.05], velocity=[1, 0, 0], mu=0.5
    )
    plane = SpatialStatic.plane(mu=0.5)
    return SpatialScene((body,), (plane,), timestep=0.01, duration=0.05, friction_model="cone")


SWEEP_3D = {
    "vary": {
        "ball.mu": [0.2, 0.5],
        "ball.orientation": [[1, 0, 0, 0], [0, 0, 0, 1]],
        "ball.velocity[1]": {"uniform": [-0.2, 0.2]},
    },
}


def test_a_3d_sweep_has_3d_rows_with_the_closed_form(tmp_path) -> None:
    """Rows of a 3-D scene: (B, 7) poses and (B, 6) twists. A ball sliding without spin
    (Coulomb friction at the contact point, I = 2 m r^2 / 5) slows at mu g along its slip,
    whose direction stays the launch direction u, and spins up at 5 mu g / (2 r) about
    z x u, until it rolls at t* = 2 v0 / (7 mu g) (> 0.05 s here: mu <= 0.5, v0 >= 1)."""
    table = cm.simulate_many(ball(), SWEEP_3D, scheduler="synchronous", progress=False)
    assert table.num_rows == 4
    meta = json.loads(table.schema.metadata[b"contactmech"])
    assert meta["dimension"] == 3 and meta["bodies"] == ["ball"]
    g = -ball().gravity[2]
    for r in table.to_pylist():
        assert r["status"] == "ok" and r["steps"] == 5
        pose, twist = r["final_poses"][0], r["final_twists"][0]
        assert len(pose) == 7 and len(twist) == 6
        v0 = np.array([1.0, r["ball.velocity[1]"], 0.0])
        u = v0 / np.linalg.norm(v0)
        mu = np.sqrt(r["ball.mu"] * 0.5)  # the pair's mu: geometric mean
        assert twist[:3] == pytest.approx(v0 - mu * g * 0.05 * u, abs=1e-9)
        spin = 5 * mu * g * 0.05 / (2 * 0.05) * np.cross([0, 0, 1], u)
        assert twist[3:] == pytest.approx(spin, abs=1e-9)
    other = cm.simulate_many(
        ball(), SWEEP_3D, workers=2, out=tmp_path / "b.parquet", progress=False
    )
    assert other.drop(["run_time"]).equals(table.drop(["run_time"]))


@pytest.mark.parametrize(
    "scene, key, values, needle",
    [
        (ball, "ball.angle", [0.1], "not a field of a 3-D scene"),
        (ball, "ball.position", [[0, 0]], "vector of 3"),
        (ball, "ball.orientation[3]", {"uniform": [0, 1]}, None),
        (ball, "ball.torque", {"normal": [0, 1]}, "by component"),
        (slider, "box.orientation", [[1, 0, 0, 0]], "not a field of a 2-D scene"),
        (slider, "box.position[2]", [0.1], "no entry 2"),
        (slider, "box.angular_velocity", [[0, 0, 1]], "must be a number"),
    ],
)
def test_keys_are_checked_against_the_scenes_dimension(scene, key, values, needle) -> None:
    spec = sweep_spec({"vary": {key: values}})
    if needle is None:
        check_keys_against(scene(), spec)
        return
    with pytest.raises(InputError, match=needle) as err:
        check_keys_against(scene(), spec)
    assert err.value.field == f"vary.{key}"
