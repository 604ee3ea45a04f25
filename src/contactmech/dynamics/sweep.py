"""Sweeps over a scene: which keys vary, how, and the scene of each run.

A sweep names the keys to vary and, for each, a **list** of values, a **range** or a
**distribution**; ``samples`` and ``seed`` say how many draws and from which generator::

    samples: 20             # draws of the distributions per grid point (default 1)
    seed: 0                 # master seed (default: simulate_many's seed argument)
    vary:
      box.mu: {uniform: [0.2, 0.8]}          # low, high
      box.position[0]: {normal: [0.0, 0.01]} # mean, standard deviation
      box.angle: {range: [0.0, 0.3, 4]}      # start, stop, count: 4 values, both ends
      timestep: [0.001, 0.002]               # a list of values

The runs are the grid of the list and range keys (their product, in the order written,
the last key fastest) times ``samples`` draws of the distribution keys: run ``r`` is grid
point ``r // samples``, and its draws come from its own generator
``default_rng(SeedSequence(seed, spawn_key=(r,)))`` in the order the keys are written. A
run is therefore a function of the sweep and ``r`` only, whoever computes it.

Keys: the settings ``timestep``, ``duration``, ``gravity``, ``restitution_threshold``,
``contact_distance``, ``baumgarte``, ``lcp_tolerance``, ``lcp_max_iterations``; and
``<body>.<field>`` for a body's ``mass``, ``mu``, ``restitution``, ``position``, ``angle``,
``velocity``, ``angular_velocity``, ``force``, ``torque``. A vector (``gravity``,
``position``, ``velocity``, ``force``) varies whole (a list of vectors) or by component,
``box.position[1]``. Every key is checked against the scene before anything runs.

>>> spec = sweep_spec({"samples": 2, "vary": {"b.mu": [0.1, 0.2], "b.angle": {"normal": [0, 1]}}})
>>> spec.runs, [run_parameters(spec, r)["b.mu"] for r in range(spec.runs)]
(4, [0.1, 0.1, 0.2, 0.2])
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from contactmech.dynamics.simulate import Scene
from contactmech.errors import InputError
from contactmech.validation import finite_float, positive_int

__all__ = [
    "BODY_FIELDS",
    "DISTRIBUTIONS",
    "SETTING_KEYS",
    "SweepSpec",
    "apply_parameters",
    "check_keys_against",
    "run_parameters",
    "run_seed",
    "sweep_spec",
]

#: Scene-level keys a sweep may vary (``duration`` and the ``StepSettings`` fields).
SETTING_KEYS = (
    "timestep",
    "duration",
    "gravity",
    "restitution_threshold",
    "contact_distance",
    "baumgarte",
    "lcp_tolerance",
    "lcp_max_iterations",
)
#: Body fields a sweep may vary (``<body>.<field>``).
BODY_FIELDS = (
    "mass",
    "mu",
    "restitution",
    "position",
    "angle",
    "velocity",
    "angular_velocity",
    "force",
    "torque",
)
_VECTORS = ("gravity", "position", "velocity", "force")
#: Distribution names and their two parameters.
DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std")}
_KEY = re.compile(r"^(?:(?P<body>.+)\.)?(?P<field>[a-z_]+)(?:\[(?P<index>[01])\])?$")
_WHERE = "sweep"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: ``grid`` the ``(key, values)`` of the list and range keys,
    ``draws`` the ``(key, distribution, (a, b))`` of the distribution keys, ``samples``,
    ``seed``; ``runs`` their number (``len(grid product) * samples``)."""

    grid: tuple[tuple[str, tuple[Any, ...]], ...]
    draws: tuple[tuple[str, str, tuple[float, float]], ...]
    samples: int
    seed: int

    @property
    def keys(self) -> tuple[str, ...]:
        """Every varied key, in the order written (grid keys first)."""
        return tuple(k for k, _ in self.grid) + tuple(k for k, _, _ in self.draws)

    @property
    def runs(self) -> int:
        """The number of runs."""
        return int(np.prod([len(v) for _, v in self.grid], dtype=np.int64)) * self.samples


def _parse_key(key: Any) -> tuple[str | None, str, int | None]:
    m = _KEY.match(key) if isinstance(key, str) else None
    if m is None:
        raise InputError(f"vary.{key}", key, "is not a key (<setting> or <body>.<field>)", _WHERE)
    body, fld, index = m.group("body"), m.group("field"), m.group("index")
    known = BODY_FIELDS if body is not None else SETTING_KEYS
    if fld not in known:
        raise InputError(
            f"vary.{key}",
            key,
            "must be a setting or <body>.<field> "
            f"(settings: {', '.join(SETTING_KEYS)}; fields: {', '.join(BODY_FIELDS)})",
            _WHERE,
        )
    if index is not None and fld not in _VECTORS:
        raise InputError(f"vary.{key}", key, f"{fld} is not a vector", _WHERE)
    return body, fld, None if index is None else int(index)


def _values(key: str, rule: Any, vector: bool) -> tuple[Any, ...] | tuple[str, tuple]:
    field = f"vary.{key}"
    if isinstance(rule, list):
        if not rule:
            raise InputError(field, rule, "must list at least one value", _WHERE)
        if vector:
            return tuple(
                tuple(finite_float(x, field, _WHERE) for x in _pair(v, field)) for v in rule
            )
        return tuple(finite_float(v, field, _WHERE) for v in rule)
    if not isinstance(rule, Mapping) or len(rule) != 1:
        raise InputError(
            field, rule, "must be a list, {range: [start, stop, count]} or a distribution", _WHERE
        )
    ((name, args),) = rule.items()
    if vector:
        raise InputError(field, rule, "vary a vector by component ([0], [1]) or list", _WHERE)
    if name == "range":
        if not isinstance(args, list) or len(args) != 3:
            raise InputError(field, args, "range must be [start, stop, count]", _WHERE)
        a, b = (finite_float(x, field, _WHERE) for x in args[:2])
        n = positive_int(args[2], f"{field}.range count", _WHERE)
        return tuple(float(x) for x in np.linspace(a, b, n))
    if name not in DISTRIBUTIONS:
        raise InputError(field, name, f"must be range, {' or '.join(DISTRIBUTIONS)}", _WHERE)
    if not isinstance(args, list) or len(args) != 2:
        names = ", ".join(DISTRIBUTIONS[name])
        raise InputError(field, args, f"{name} takes [{names}]", _WHERE)
    a, b = (finite_float(x, field, _WHERE) for x in args)
    if name == "uniform" and not a <= b:
        raise InputError(field, args, "uniform needs low <= high", _WHERE)
    if name == "normal" and b < 0:
        raise InputError(field, args, "normal needs std >= 0", _WHERE)
    return ("draw", (name, (a, b)))


def _pair(v: Any, field: str) -> list[Any]:
    if not isinstance(v, list | tuple) or len(v) != 2:
        raise InputError(field, v, "each value must be a vector [x, y]", _WHERE)
    return list(v)


def sweep_spec(data: Mapping[str, Any], seed: int = 0) -> SweepSpec:
    """Validate a sweep mapping (module docstring); ``seed`` unless it names its own."""
    if not isinstance(data, Mapping):
        raise InputError("sweep", data, "must be a mapping with 'vary'", _WHERE)
    for key in data:
        if key not in ("vary", "samples", "seed"):
            raise InputError(key, data[key], "unknown key (allowed: vary, samples, seed)", _WHERE)
    vary = data.get("vary")
    if not isinstance(vary, Mapping) or not vary:
        raise InputError("vary", vary, "must map at least one key to its values", _WHERE)
    grid: list[tuple[str, tuple[Any, ...]]] = []
    draws: list[tuple[str, str, tuple[float, float]]] = []
    for key, rule in vary.items():
        _, fld, index = _parse_key(key)
        out = _values(key, rule, fld in _VECTORS and index is None)
        if len(out) == 2 and out[0] == "draw":
            name, params = out[1]
            draws.append((key, name, params))
        else:
            grid.append((key, out))
    samples = positive_int(data.get("samples", 1), "samples", _WHERE)
    master = positive_int(data.get("seed", seed), "seed", _WHERE, low=0)
    return SweepSpec(tuple(grid), tuple(draws), samples, master)


def run_seed(seed: int, run: int) -> np.random.SeedSequence:
    """The seed sequence of run ``run``: the child of ``SeedSequence(seed)`` with spawn key
    ``(run,)``."""
    return np.random.SeedSequence(seed, spawn_key=(run,))


def run_parameters(spec: SweepSpec, run: int) -> dict[str, Any]:
    """The value of every varied key in run ``run`` (floats, or ``(x, y)`` tuples)."""
    point, _ = divmod(run, spec.samples)
    sizes = [len(v) for _, v in spec.grid]
    chosen: dict[str, Any] = {}
    for (key, values), i in zip(spec.grid, np.unravel_index(point, sizes) if sizes else ()):
        chosen[key] = values[int(i)]
    rng = np.random.default_rng(run_seed(spec.seed, run))
    for key, name, (a, b) in spec.draws:
        chosen[key] = float(rng.uniform(a, b) if name == "uniform" else rng.normal(a, b))
    return chosen


def check_keys_against(scene: Scene, spec: SweepSpec) -> None:
    """Every ``<body>.`` key names a body of ``scene`` (InputError otherwise)."""
    names = {b.name for b in scene.bodies}
    for key in spec.keys:
        body, _, _ = _parse_key(key)
        if body is not None and body not in names:
            raise InputError(f"vary.{key}", body, "is not a body of the scene", _WHERE)


def apply_parameters(scene: Scene, params: Mapping[str, Any]) -> Scene:
    """``scene`` with the values of ``params`` (keys as :func:`sweep_spec` checks them);
    every value is validated by the scene's own checks (an InputError names it)."""
    settings: dict[str, Any] = {}
    bodies: dict[str, dict[str, Any]] = {}
    base = {b.name: b for b in scene.bodies}
    for key, value in params.items():
        body, fld, index = _parse_key(key)
        if body is None:
            target = settings
            current = scene.duration if fld == "duration" else getattr(scene.settings, fld)
        else:
            target = bodies.setdefault(body, {})
            current = getattr(base[body], fld)
        if index is not None:
            vec = list(target.get(fld, current))
            vec[index] = value
            value = tuple(vec)
        if fld == "lcp_max_iterations":
            value = positive_int(value, key, _WHERE)
        target[fld] = value
    duration = settings.pop("duration", scene.duration)
    new_bodies = tuple(
        replace(b, **bodies[b.name]) if b.name in bodies else b for b in scene.bodies
    )
    return Scene(
        new_bodies,
        scene.static,
        duration=duration,
        settings=replace(scene.settings, **settings),
        robots=scene.robots,
    )
