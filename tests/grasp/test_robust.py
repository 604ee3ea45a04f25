"""Robust quality (Dex-Net's robust metrics): sampled perturbations of positions, normals and mu.

Invariants: zero noise gives every sample the nominal value; the same seed the same numbers;
the nominal is the metric of the unperturbed grasp (:func:`ferrari_canny` with the same
torque scale, closure's ``d_star``); perturbed normals stay unit and rotate by the sampled
angle; mu is clipped at 0. A pinch near the force-closure boundary (mu = 0.2: the normals
may tilt by only atan 0.2 = 11 degrees) loses quality on average as the noise grows; a grasp
just OUTSIDE closure gains on average (epsilon = max(0, .) clips the losses: Jensen).
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import contactmech.cli as cli
from contactmech import Contact, Grasp, force_closure
from contactmech.errors import InputError
from contactmech.grasp.quality import ferrari_canny
from contactmech.grasp.robust import perturbed_contacts, robust_quality

S3 = math.sqrt(3) / 2


def _pinch(mu: float = 0.5) -> Grasp:
    return Grasp([Contact([-1, 0], [1, 0], mu=mu), Contact([1, 0], [-1, 0], mu=mu)])


TRIPOD = Grasp(
    [
        Contact([1, 0, 0], [-1, 0, 0], mu=0.5),
        Contact([-0.5, S3, 0], [0.5, -S3, 0], mu=0.5),
        Contact([-0.5, -S3, 0], [0.5, S3, 0], mu=0.5),
    ]
)
SOFT = Grasp(
    [
        Contact([-1, 0, 0], [1, 0, 0], mu=0.5, model="soft", torsion=0.05),
        Contact([1, 0, 0], [-1, 0, 0], mu=0.5, model="soft", torsion=0.05),
    ]
)
MIXED = Grasp(
    [
        Contact([-1, 0], [1, 0], mu=0.5),
        Contact([1, 0.5], [-1, 0], model="frictionless"),
        Contact([1, -0.5], [-1, 0], model="frictionless"),
    ]
)
CASES = {"pinch": _pinch(), "tripod": TRIPOD, "soft": SOFT, "mixed": MIXED}


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("metric", ["ferrari_canny", "d_star", "min_singular"])
def test_zero_noise_gives_the_nominal_everywhere(name, metric):
    grasp = CASES[name]
    r = robust_quality(grasp, metric, samples=6, sigma_position=0, sigma_normal=0, sigma_mu=0)
    assert r.success and r.failed == 0
    assert np.all(r.values == r.nominal) and r.mean == r.nominal == r.quantile
    assert r.std == 0.0
    if metric == "ferrari_canny":
        lam = 1.0 / grasp.characteristic_length()
        assert r.nominal == pytest.approx(ferrari_canny(grasp, torque_scale=lam).epsilon, abs=1e-9)
    if metric == "d_star":
        assert r.nominal == pytest.approx(force_closure(grasp).d_star, abs=1e-9)


def test_frictionless_contacts_keep_mu_zero():
    _, _, mu = perturbed_contacts(MIXED, 100, 0.0, 0.0, 0.3, np.random.default_rng(1))
    assert np.all(mu[:, 1:] == 0.0) and np.unique(mu[:, 0]).size > 50


def test_methods_batch_and_loop():
    assert robust_quality(TRIPOD, samples=3).method.value == "batch"
    assert robust_quality(MIXED, samples=3).method.value == "loop"  # two models
    assert robust_quality(TRIPOD, "min_singular", samples=3).method.value == "loop"


@pytest.mark.parametrize("name", ["pinch", "tripod"])
def test_same_seed_same_numbers_and_quantile_below_mean(name):
    a = robust_quality(CASES[name], samples=200, seed=7)
    b = robust_quality(CASES[name], samples=200, seed=7)
    c = robust_quality(CASES[name], samples=200, seed=8)
    assert np.array_equal(a.values, b.values) and a.mean == b.mean and a.quantile == b.quantile
    assert not np.array_equal(a.values, c.values)
    assert a.quantile <= a.mean <= a.nominal  # the nominal pinch / tripod is a local optimum
    # the lower quantile is a sample value: the smallest x with F(x) >= 0.05
    ranked = np.sort(a.values)
    assert a.quantile == ranked[math.ceil(0.05 * a.samples) - 1]


def test_mean_decreases_as_the_noise_grows_near_the_boundary():
    pinch = _pinch(0.2)
    sigmas = [0.0, 0.02, 0.05, 0.1, 0.2, 0.3]
    means, lows = [], []
    for s in sigmas:
        r = robust_quality(pinch, samples=600, sigma_position=s / 4, sigma_normal=s, sigma_mu=0.0)
        means.append(r.mean)
        lows.append(r.quantile)
        assert r.quantile <= r.mean
    assert all(a >= b for a, b in itertools.pairwise(means)), means
    assert all(a >= b for a, b in itertools.pairwise(lows)), lows
    assert lows[-1] == 0.0 < means[-1]  # some samples leave force closure altogether


def test_just_outside_closure_the_mean_grows_jensen():
    """Unit disk at 0 and 150 degrees needs mu > tan 15 deg; with mu = 0.267 epsilon = 0,
    and tilted normals close the grasp as often as they open it further: the mean grows."""
    grasp = Grasp(
        [
            Contact([1, 0], [-1, 0], mu=0.267),
            Contact([-S3, 0.5], [S3, -0.5], mu=0.267),
        ]
    )
    means = [
        robust_quality(grasp, samples=400, sigma_position=0, sigma_normal=s, sigma_mu=0).mean
        for s in (0.0, 0.05, 0.1)
    ]
    assert means[0] == 0.0 < means[1] < means[2]


@settings(max_examples=25)
@given(st.floats(0.0, 0.5), st.integers(0, 2**31 - 1))
def test_perturbed_normals_rotate_by_the_sampled_angle(sigma, seed):
    grasp = _pinch()
    rng = np.random.default_rng(seed)
    _, normals, mu = perturbed_contacts(grasp, 50, 0.0, sigma, 10.0, rng)
    assert np.allclose(np.linalg.norm(normals, axis=2), 1.0)
    z = np.random.default_rng(seed)
    z.standard_normal((50, 2, 2))  # the positions' draws come first
    angles = sigma * z.standard_normal((50, 2, 1))[..., 0]
    cross = (
        grasp.normals[None, :, 0] * normals[..., 1] - grasp.normals[None, :, 1] * normals[..., 0]
    )
    dot = (grasp.normals[None] * normals).sum(axis=2)
    assert np.allclose(np.arctan2(cross, dot), np.angle(np.exp(1j * angles)), atol=1e-12)
    assert np.all(mu >= 0.0) and np.any(mu == 0.0) == bool(
        np.any(0.5 + 10 * z.standard_normal((50, 2)) < 0)
    )


def test_spatial_normals_tilt_in_the_tangent_plane():
    rng = np.random.default_rng(0)
    _, normals, _ = perturbed_contacts(TRIPOD, 4000, 0.0, 0.05, 0.0, rng)
    tilt = np.arccos(np.clip((normals * TRIPOD.normals[None]).sum(axis=2), -1, 1))
    # |v| with v ~ N(0, s^2 I_2) is Rayleigh: mean s sqrt(pi / 2)
    assert tilt.mean() == pytest.approx(0.05 * math.sqrt(math.pi / 2), rel=0.03)


def test_bad_input():
    for kwargs, field in [
        ({"metric": "volume"}, "metric"),
        ({"quantile": 0.0}, "quantile"),
        ({"quantile": 1.0}, "quantile"),
        ({"sigma_normal": -0.1}, "sigma_normal"),
        ({"sigma_position": math.nan}, "sigma_position"),
        ({"samples": 0}, "samples"),
        ({"seed": -1}, "seed"),
    ]:
        with pytest.raises(InputError, match=field):
            robust_quality(_pinch(), **kwargs)


def test_cli_grasp_robust(capsys):
    from importlib import resources

    path = resources.files("contactmech") / "examples" / "grasp_object.yaml"
    assert cli.main(["grasp", str(path), "--json", "--robust", "--robust-samples", "20"]) == 0
    data = json.loads(capsys.readouterr().out)
    box = data["grasps"][0]["robust"]
    assert {"mean", "quantile", "q", "samples", "nominal", "std"} <= set(box)
    assert box["samples"] == 20 and box["q"] == 0.05 and box["quantile"] <= box["mean"]
    assert cli.main(["grasp", str(path), "--sigma-mu", "0.1"]) == 2
    assert "needs --robust" in capsys.readouterr().err


def test_cli_plan_grasp_robust(capsys, tmp_path):
    box = tmp_path / "box.yaml"
    box.write_text("shape: box\nsize: [0.1, 0.06]\n")
    args = ["plan-grasp", str(box), "--samples", "200", "--top", "3", "--robust", "--json"]
    assert cli.main(args) == 0
    first = capsys.readouterr().out
    assert cli.main(args) == 0
    assert capsys.readouterr().out == first  # byte-identical for the same seed
    data = json.loads(first)
    lows = [g["robust"]["quantile"] for g in data["grasps"]]
    assert len(lows) == 3 and lows == sorted(lows, reverse=True)
    assert [g["rank"] for g in data["grasps"]] == [1, 2, 3]
    assert {"mean", "quantile", "q", "samples"} <= set(data["grasps"][0]["robust"])
    assert data["robust_settings"]["pool"] == 12
    assert cli.main(args[:-1]) == 0
    assert "robust mean  q0.05" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("flags", "field"),
    [
        (["--robust-samples", "0"], "samples"),
        (["--quantile", "2"], "quantile"),
        (["--sigma-normal", "nan"], "sigma_normal"),
        (["--sigma-position", "-1"], "sigma_position"),
    ],
)
def test_cli_bad_robust_flags_one_line_exit_2(capsys, flags, field):
    from importlib import resources

    path = resources.files("contactmech") / "examples" / "grasp_object.yaml"
    assert cli.main(["grasp", str(path), "--robust", *flags]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and f"'{field}'" in err
