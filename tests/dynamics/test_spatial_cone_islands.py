"""Islands the exact cone's NSGS found hard (dynamics/spatial_cone.py), kept as data.

``tests/data/islands/pile_coincident_contacts.json``: the island of the step at t = 0.129 s
of the seeded 100-body pile of ``benchmarks/bench_spatial.py`` (``mixed_pile``, friction
``{model: cone}``, h = 1 ms), where the NSGS missed its tolerance (1.1e-4 against 1e-5): a
box on the floor (one contact, sliding) and a cylinder landing on it at 1.26 m/s, whose
manifold reports one touching point twice (2.1e-7 m apart, gaps 1.3e-7 m apart). The
arguments of :func:`~contactmech.dynamics.spatial_cone.solve_island_cone` as the step made
them. Source of the expected answer: Coulomb's law with the cone complementarity conditions
(Acary and Brogliato, *Numerical Methods for Nonsmooth Dynamical Systems*, §13.7): of two
contacts with the same rows, only the deeper can carry impulse (the shallower one's normal
velocity exceeds the deeper one's by the gap difference over h), and the natural map of every
contact is zero at the answer.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from contactmech.dynamics.delassus import delassus_blocks
from contactmech.dynamics.nsgs import natural_residual, solve_nsgs
from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.spatial_cone import (
    SWEEP_TARGET,
    coincident_contacts,
    cone_rows,
    solve_island_cone,
    warm_impulses,
)
from contactmech.dynamics.velocity_lcp import contact_bias

KEYS = ("rows", "slot", "frames", "w", "v_star", "twists", "phi", "mu", "restitution")
KEYS += ("points", "pairs")
DATA = Path(__file__).parents[1] / "data" / "islands" / "pile_coincident_contacts.json"


def _island() -> tuple[dict, StepSettings, dict]:
    doc = json.loads(DATA.read_text())
    arrays = {
        key: np.array(doc[key], dtype=np.int64 if key in ("slot", "pairs") else float)
        for key in KEYS
    }
    previous = {
        tuple(int(x) for x in key.split(",")): np.array(records)
        for key, records in doc["previous"].items()
    }
    return arrays, StepSettings(**doc["settings"]), previous


def _solve(a: dict, settings: StepSettings, previous: dict):
    return solve_island_cone(
        a["rows"], a["slot"], a["frames"], a["w"], a["v_star"], a["twists"], a["phi"],
        a["mu"], a["restitution"], settings, a["points"], a["pairs"], previous,
    )  # fmt: skip


def test_the_pile_island_with_a_point_reported_twice_is_certified_on_every_contact() -> None:
    a, settings, previous = _island()
    owner = coincident_contacts(
        a["rows"], a["slot"], a["points"], a["pairs"], a["phi"], settings.contact_distance
    )
    assert owner.tolist() == [0, 2, 2]  # contacts 1 and 2 coincide; 2 is the deeper
    answer, result = _solve(a, settings, previous)
    assert result.success and result.residual <= settings.lcp_tolerance * SWEEP_TARGET
    assert answer.failure == "" and result.iterations < 100
    r = answer.impulses
    assert r[1].tolist() == [0.0, 0.0, 0.0] and r[2, 0] > 0.0
    for c in (0, 2):  # inside the cone (closed)
        assert np.hypot(r[c, 1], r[c, 2]) <= a["mu"][c] * r[c, 0] * (1 + 1e-12)
    # the certificate recomputed here on all three contacts, from the world rows
    jac = cone_rows(a["rows"], a["slot"], a["frames"])
    vs = a["v_star"].copy()
    vs[:, 3:] = np.einsum("bji,bj->bi", a["frames"], vs[:, 3:])
    bias = contact_bias(
        a["phi"],
        a["rows"][:, 0] @ a["twists"].ravel(),
        a["restitution"],
        settings.timestep,
        settings.restitution_threshold,
        settings.contact_slop,
    )
    g = np.empty((3, 6))
    delassus_blocks(jac, a["slot"], a["w"], g)
    rho = natural_residual(jac, a["slot"], a["w"], vs, bias, a["mu"], r, g, np.empty_like(vs))
    assert rho == result.residual
    # the same sweeps on all three contacts from the same warm start pass the impulse from
    # the shallower point to the deeper by a sliver per sweep and miss (the defect)
    warm = warm_impulses(previous, a["points"], a["pairs"])
    tol = settings.lcp_tolerance * SWEEP_TARGET
    plain = solve_nsgs(jac, a["slot"], a["w"], vs, bias, a["mu"], warm, tol, 2000)
    assert plain.residual > settings.lcp_tolerance
