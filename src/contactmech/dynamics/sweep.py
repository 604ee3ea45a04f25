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
``<body>.<field>`` for a body's ``mass``, ``mu``, ``restitution``, ``position``, ``angle``
(planar), ``orientation`` (3-D: a quaternion ``w, x, y, z``, normalised by the body),
``velocity``, ``angular_velocity``, ``force``, ``torque``. A vector varies whole (a list of
vectors) or by component, ``box.position[1]``: in the plane ``gravity``, ``position``,
``velocity`` and ``force`` (2 entries); in a ``dimension: 3`` scene also ``angular_velocity``
and ``torque`` (3 entries each, as ``gravity``, ``position``, ``velocity`` and ``force``) and
``orientation`` (4). One sweep path serves both dimensions: every key is checked against the
scene (its dimension, its bodies) before anything runs, and a run's scene is rebuilt by the
scene's own ``replaced``.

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
from contactmech.dynamics.spatial_simulate import SpatialScene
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
    "orientation",
    "velocity",
    "angular_velocity",
    "force",
    "torque",
)
#: The vector keys of each dimension and their sizes (the others are scalars).
_VECTORS = {
    2: {"gravity": 2, "position": 2, "velocity": 2, "force": 2},
    3: {
        "gravity": 3,
        "position": 3,
        "velocity": 3,
        "angular_velocity": 3,
        "force": 3,
        "torque": 3,
        "orientation": 4,
    },
}
#: The keys of one dimension only.
_ONLY = {2: ("orientation",), 3: ("angle",)}
_INDEXED = set(_VECTORS[2]) | set(_VECTORS[3])
#: Distribution names and their two parameters.
DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std")}
_KEY = re.compile(r"^(?:(?P<body>.+)\.)?(?P<field>[a-z_]+)(?:\[(?P<index>[0-3])\])?$")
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
    if index is not None and fld not in _INDEXED:
        raise InputError(f"vary.{key}", key, f"{fld} is not a vector", _WHERE)
    return body, fld, None if index is None else int(index)


def _values(key: str, rule: Any) -> tuple[Any, ...] | tuple[str, tuple]:
    """A key's values (numbers, or vectors as tuples: their sizes are checked against the
    scene, :func:`check_keys_against`) or ``("draw", (name, (a, b)))``."""
    field = f"vary.{key}"
    if isinstance(rule, list):
        if not rule:
            raise InputError(field, rule, "must list at least one value", _WHERE)
        return tuple(
            tuple(finite_float(x, field, _WHERE) for x in v)
            if isinstance(v, list | tuple)
            else finite_float(v, field, _WHERE)
            for v in rule
        )
    if not isinstance(rule, Mapping) or len(rule) != 1:
        raise InputError(
            field, rule, "must be a list, {range: [start, stop, count]} or a distribution", _WHERE
        )
    ((name, args),) = rule.items()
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
        _parse_key(key)
        out = _values(key, rule)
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


def check_keys_against(scene: Scene | SpatialScene, spec: SweepSpec) -> None:
    """Every key fits ``scene`` (InputError otherwise): a ``<body>.`` key names one of its
    bodies and a field of its dimension; a vector key varied whole lists vectors of the
    dimension's size, by component an index within it; a scalar key lists numbers."""
    names = {b.name for b in scene.bodies}
    dim = scene.dimension
    rules = [(k, v) for k, v in spec.grid] + [(k, None) for k, _, _ in spec.draws]
    for key, values in rules:
        field = f"vary.{key}"
        body, fld, index = _parse_key(key)
        if body is not None and body not in names:
            raise InputError(field, body, "is not a body of the scene", _WHERE)
        if fld in _ONLY[dim]:
            raise InputError(field, key, f"{fld} is not a field of a {dim}-D scene", _WHERE)
        size = _VECTORS[dim].get(fld)
        if index is not None:
            if size is None or index >= size:
                raise InputError(field, key, f"{fld} has no entry {index} in {dim}-D", _WHERE)
            size = None  # a component is a number
        if values is None:  # a distribution draws numbers
            if size is not None:
                raise InputError(field, key, "vary a vector by component ([0]) or list", _WHERE)
            continue
        for v in values:
            if size is None and isinstance(v, tuple):
                raise InputError(field, list(v), "must be a number", _WHERE)
            if size is not None and not (isinstance(v, tuple) and len(v) == size):
                raise InputError(field, v, f"each value must be a vector of {size}", _WHERE)


def apply_parameters(
    scene: Scene | SpatialScene, params: Mapping[str, Any]
) -> Scene | SpatialScene:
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
    return scene.replaced(new_bodies, duration, replace(scene.settings, **settings))
