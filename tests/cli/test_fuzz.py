"""Fuzzing the CLI boundary: no file a user gives ends in a traceback, a warning or exit 1.

Grasp, scene, push and LCP files are generated from their schemas (the shipped
examples and a few extra documents that use every key of ``contactmech.files``), then broken:
a value replaced by a wrong type, NaN, ±inf, a huge or tiny number (also a valid number scaled
by ``10**k``), an empty list or a list of the wrong length; a key deleted or an unknown one
added; the whole document replaced; the text written as YAML or JSON, then possibly truncated
or spliced with bytes that are not UTF-8. Every command (``grasp``, ``simulate`` with a tiny
``--duration``, ``push`` with a short trajectory, ``lcp``) runs on each file in-process via
:func:`contactmech.cli.main` with captured stdout and stderr. The contract checked on every
run (docs/file-formats.md: bad input is "one line on stderr and exits with status 2"):

- the exit status is 0 or 2 (1 is an internal error, i.e. a bug);
- on exit 2, stderr is exactly one line ``contactmech <command>: error: ...``;
- no traceback on stderr and no Python warning raised (any category).

Profiles (environment variable ``CONTACTMECH_FUZZ``):

- unset: the suite profile ``fuzz``, derandomised (the same examples every run, so the
  suite is reproducible) with ``SUITE_EXAMPLES`` examples per command, 2,100 files in all,
  sized to run in well under a minute (about 25 s of CPU);
- ``long``: the profile ``fuzz-long``, random examples, ``LONG_EXAMPLES`` per command, for a
  run by hand (roughly half an hour on one core):
  ``CONTACTMECH_FUZZ=long PYTHONPATH=src python -m pytest -q tests/cli/test_fuzz.py``.

``CONTACTMECH_FUZZ_EXAMPLES=N`` sets the examples per command of either profile.

With ``CONTACTMECH_FUZZ_STRICT=1`` the runs also fail when the dispatcher's last line of
defence (a ``RuntimeWarning`` or overflow turned into "numerical failure") answered instead of
a check naming the field: such a case is a cause left to fix, not a contract violation.

Scenes whose timestep is below ``MIN_TIMESTEP``, push files asking for more than
``MAX_FUZZ_STEPS`` steps and grasps with more than 64 ``friction_edges`` are not run
(``assume``): they are valid but slow (a step cap for ``simulate`` is tested in
tests/cli/test_simulate_cli.py; the missing bound on ``friction_edges`` is a regression test in
``test_bad_input.py``), which would make the run long, not wrong.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import re
import warnings
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from contactmech import cli

#: Examples per command in the suite (2,100 files; ~25 s of CPU), and by hand.
SUITE_EXAMPLES = {"grasp": 600, "simulate": 500, "push": 400, "lcp": 600}
LONG_EXAMPLES = 20_000
MIN_TIMESTEP = 1e-4
MAX_FUZZ_STEPS = 300
SIM_DURATION = "0.004"

settings.register_profile(
    "fuzz",
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile(
    "fuzz-long",
    max_examples=LONG_EXAMPLES,
    derandomize=False,  # random even when tests/conftest.py loaded the derandomised "ci"
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
LONG = os.environ.get("CONTACTMECH_FUZZ") == "long"
STRICT = os.environ.get("CONTACTMECH_FUZZ_STRICT") == "1"


def profile(command: str) -> settings:
    """The settings of the fuzz test of ``command`` (``CONTACTMECH_FUZZ_EXAMPLES`` overrides)."""
    count = os.environ.get("CONTACTMECH_FUZZ_EXAMPLES")
    default = LONG_EXAMPLES if LONG else SUITE_EXAMPLES[command]
    base = settings.get_profile("fuzz-long" if LONG else "fuzz")
    return settings(base, max_examples=int(count) if count else default)


EXAMPLES = resources.files("contactmech") / "examples"


def _example(name: str) -> dict[str, Any]:
    return yaml.safe_load((EXAMPLES / name).read_text(encoding="utf-8"))


# --- documents that are valid before they are broken ---------------------------------------

GRASP_DOCS = [{"grasps": [g]} for g in _example("grasps.yaml")["grasps"]] + [
    {
        "grasps": [
            {
                "name": "spatial-tangent",
                "center": [0, 0, 0.1],
                "friction_edges": 4,
                "contacts": [
                    {"point": [-1, 0, 0], "normal": [1, 0, 0], "mu": 0.5, "tangent": [0, 1, 0]},
                    {
                        "point": [1, 0, 0],
                        "normal": [-1, 0, 0],
                        "mu": 0.5,
                        "model": "soft",
                        "torsion": 0.1,
                    },
                ],
            }
        ]
    }
]


def _short_scene(doc: dict[str, Any]) -> dict[str, Any]:
    doc = dict(doc)
    doc["duration"] = 0.004
    doc["timestep"] = min(doc.get("timestep", 0.002), 0.002)  # two steps: --explain 0.002 fits
    return doc


SCENE_DOCS = [
    _short_scene(_example(name))
    for name in (
        "scene_slide_bounce.yaml",
        "scene_stack.yaml",
        "scene_incline.yaml",
        "scene_pendulum.yaml",
        "scene_arm_floor.yaml",
        "scene_impedance_wall.yaml",
        "scene_hybrid_wall.yaml",
        "scene_mode_schedule.yaml",
        "scene_dmp_wipe.yaml",
    )
] + [
    {
        "timestep": 0.002,
        "duration": 0.004,
        "gravity": [0, -9.81],
        "restitution_threshold": 0.05,
        "contact_distance": 0.0001,
        "baumgarte": 0.2,
        "lcp_method": "lemke",
        "static": [
            {"type": "halfplane", "point": [0, 0], "normal": [0, 1], "mu": 0.5, "restitution": 0.1}
        ],
        "bodies": [
            {
                "name": "tri",
                "shape": {"type": "polygon", "vertices": [[0, 0], [0.1, 0], [0, 0.1]]},
                "mass": 0.5,
                "position": [0, 0.04],
                "angle": 0.1,
                "velocity": [0.1, -0.2],
                "angular_velocity": 1.0,
                "mu": 0.3,
                "restitution": 0.2,
                "force": [1.0, 0.0],
                "force_point": [0.01, 0.0],
                "torque": 0.01,
            }
        ],
    }
]


def _short_push(doc: dict[str, Any]) -> dict[str, Any]:
    doc = dict(doc)
    if "duration" in doc:
        doc["duration"] = 0.1
    return doc


PUSH_DOCS = [
    _short_push(_example(name)) for name in ("push_square.yaml", "push_line.yaml", "push_disk.yaml")
] + [
    {
        "slider": {
            "shape": {"type": "polygon", "vertices": [[-0.05, -0.04], [0.05, -0.04], [0, 0.06]]},
            "mass": 0.4,
            "mu_ground": 0.3,
            "pressure": {
                "points": [[-0.02, -0.02], [0.02, -0.02], [0, 0.02]],
                "weights": [1, 1, 2],
            },
        },
        "limit_surface": "exact",
        "pusher": {
            "mu": 0.2,
            "contacts": [[0.0, -0.04]],
            "frame": "world",
            "path": [[0, 0, 0], [0.05, 0.0, 0.002], [0.1, 0.001, 0.004]],
        },
        "timestep": 0.01,
    }
]

LCP_DOCS = [
    {"name": "deudeu", "M": [[2, 1], [1, 2]], "q": [-5, -6], "comment": "2x2"},
    {"M": [[1, 0, 0], [2, 1, 0], [2, 2, 1]], "q": [-14, -12, -8]},
    {"M": [[0, -1, 2], [2, 0, -2], [-1, 1, 0]], "q": [-3, 6, -1]},
]

# --- how a document is broken --------------------------------------------------------------

NASTY = [
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1e308,
    1e200,
    1e151,
    1e150,
    -1e150,
    1e-300,
    5e-324,
    -5e-324,
    0,
    0.0,
    -0.0,
    -1,
    1,
    2**63,
    10**200,
    10**400,
    True,
    False,
    None,
    "",
    "x",
    "1e-3",
    "nan",
    [],
    {},
    [[]],
    [0],
    [1, 2, 3],
    [1, 2, 3, 4],
    [[1, 2], [3]],
    [math.nan, 0],
    [1e308, 1e308],
    [1e-320, 1e-320],
    [0, 0],
    [0, 0, 0],
    {"a": 1},
    [[0, 0], [0, 0], [0, 0]],
    [[0, 0], [1, 0], [2, 0]],
    [[0, 0], [1, 0], [1, 1], [0.5, -1]],
]

YAML_TAILS = [
    b"\nextra: !!binary aGk=\n",
    b"\nx: &x [*x]\n",
    b"\n? [a, b]\n: 1\n",
    b"\nwhen: 2001-12-14\n",
    b"\nobj: !!python/object:os.system ls\n",
    b"\nset: !!set {a, b}\n",
    b"\n--- second document\n",
    b"\n<<: {timestep: 0.5}\n",
    b"\nbig: 1" + b"0" * 5000 + b"\n",
    b"\ndeep: " + b"[" * 5000 + b"]" * 5000 + b"\n",
]

values = st.deferred(lambda: _values).map(copy.deepcopy)  # never share NASTY's lists
_values = st.one_of(
    st.sampled_from(NASTY),
    st.floats(),
    st.integers(),
    st.text(max_size=4),
    st.lists(st.floats(), max_size=4),
    st.lists(st.lists(st.floats(-10, 10), min_size=2, max_size=3), max_size=4),
    st.lists(
        st.lists(st.sampled_from([0.0, 1.0, -1.0, 1e200, 1e-200]), min_size=2, max_size=2),
        min_size=3,
        max_size=4,
    ),
)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every position in a document (the root is ``()``)."""
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        doc = doc[key]
    return doc


def _set(doc: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    _get(doc, path[:-1])[path[-1]] = value
    return doc


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


@st.composite
def broken_document(draw: st.DrawFn, bases: list[dict[str, Any]]) -> Any:
    """A base document with zero to three changes (see the module docstring)."""
    doc: Any = copy.deepcopy(draw(st.sampled_from(bases)))
    for _ in range(draw(st.integers(0, 3))):
        paths = _paths(doc)[::-1]  # the root last: hypothesis favours early choices
        op = draw(st.sampled_from(["scale", "replace", "delete", "add_key", "replace"]))
        numeric = [p for p in paths if _is_number(_get(doc, p))]
        if op == "scale" and numeric:
            path = draw(st.sampled_from(numeric))
            factor = 10.0 ** draw(st.integers(-320, 308))
            base = _number(_get(doc, path))  # None: an int past float's range (10**400)
            if base is not None:
                with np.errstate(all="ignore"):
                    doc = _set(doc, path, float(np.float64(base) * factor))
            continue
        path = draw(st.sampled_from(paths))
        target = _get(doc, path)
        if op == "delete" and path:
            del _get(doc, path[:-1])[path[-1]]
        elif op == "add_key" and isinstance(target, dict):
            target[draw(st.sampled_from(["colour", "extra", "Mass", "1"]))] = draw(values)
        else:
            doc = _set(doc, path, draw(values))
    return doc


def _serialise(draw: st.DrawFn, doc: Any) -> tuple[str, bytes]:
    """(suffix, bytes): YAML or JSON text, sometimes truncated or spliced with bad bytes."""
    suffix = draw(st.sampled_from([".yaml", ".json"]))
    if suffix == ".json":
        text = json.dumps(doc)
    else:
        text = yaml.safe_dump(doc, default_flow_style=draw(st.booleans()))
    raw = text.encode("utf-8")
    damage = draw(st.sampled_from(["none"] * 6 + ["truncate", "splice", "garbage", "append"]))
    if damage == "truncate":
        raw = raw[: draw(st.integers(0, max(len(raw) - 1, 0)))]
    elif damage == "splice":
        at = draw(st.integers(0, len(raw)))
        raw = (
            raw[:at]
            + draw(
                st.sampled_from(
                    [b"\xff", b"\xc3", b"\x00", b"\xed\xa0\x80", b"\t", b"\r", b"{", b"&a *a"]
                )
            )
            + raw[at:]
        )
    elif damage == "garbage":
        raw = draw(st.binary(max_size=40))
    elif damage == "append":  # YAML's own features: tags, aliases, complex keys, dates
        raw += draw(st.sampled_from(YAML_TAILS))
    return suffix, raw


@st.composite
def broken_file(draw: st.DrawFn, bases: list[dict[str, Any]]) -> tuple[str, bytes, Any]:
    doc = draw(broken_document(bases))
    suffix, raw = _serialise(draw, doc)
    return suffix, raw, doc


@st.composite
def broken_dat(draw: st.DrawFn) -> bytes:
    """A Siconos ``.dat`` LCP file (dense, column-major M) with broken tokens."""
    doc = draw(st.sampled_from(LCP_DOCS))
    M = np.array(doc["M"], dtype=float)
    n = len(M)
    tokens = [str(n), "0", str(n), str(n), str(n), str(n)]
    tokens += [repr(float(x)) for x in M.T.ravel()] + [repr(float(x)) for x in doc["q"]]
    for _ in range(draw(st.integers(0, 3))):
        i = draw(st.integers(0, len(tokens) - 1))
        op = draw(st.sampled_from(["replace", "delete", "scale"]))
        if op == "delete":
            del tokens[i]
        elif op == "scale":
            tokens[i] = f"{tokens[i]}e{draw(st.integers(-330, 330))}"
        else:
            tokens[i] = draw(
                st.sampled_from(
                    ["nan", "inf", "-inf", "1e999", "1e200", "x", "-1", "0", "3", "1" * 5000, "1.5"]
                )
            )
        if not tokens:
            break
    raw = " ".join(tokens).encode()
    if draw(st.booleans()) and raw:
        raw = raw[: draw(st.integers(0, len(raw) - 1))] + draw(
            st.sampled_from([b"", b"", b"", b"\xff"])
        )
    return raw


# --- running a command ---------------------------------------------------------------------

ERROR_LINE = re.compile(r"^contactmech (grasp|simulate|push|lcp): error: \S")


def run_cli(argv: list[str]) -> tuple[int, str, str, list[str]]:
    """``contactmech.cli.main(argv)`` with captured streams: (status, out, err, warnings)."""
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = cli.main(argv)
    return status, out.getvalue(), err.getvalue(), [str(w.message) for w in caught]


def check_contract(argv: list[str]) -> None:
    """The contract of the module docstring for one run."""
    status, _, err, caught = run_cli(argv)
    assert status in (0, 2), (argv, status, err)
    assert "Traceback" not in err, err
    assert not caught, caught
    assert not re.search(r"\w+Warning:", err), err
    if status == 2:
        lines = err.splitlines()
        assert len(lines) == 1 and ERROR_LINE.match(lines[0]), err
        if STRICT:
            assert cli.NUMERICAL_FAILURE not in err, err


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def _write(folder: Path, stem: str, suffix: str, raw: bytes) -> str:
    path = folder / f"{stem}{suffix}"
    path.write_bytes(raw)
    return str(path)


def _number(x: Any) -> float | None:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return None
    try:
        return float(x)
    except OverflowError:
        return None


def _max_edges(doc: Any) -> int:
    """The largest integer ``friction_edges`` of a grasp document (0 if none)."""
    edges = [0]
    with contextlib.suppress(Exception):
        edges += [g["friction_edges"] for g in doc["grasps"] if "friction_edges" in g]
    return max((e for e in edges if isinstance(e, int)), default=0)


@profile("grasp")
@given(case=broken_file(GRASP_DOCS), as_json=st.booleans())
def test_grasp_files(folder: Path, case: tuple[str, bytes, Any], as_json: bool) -> None:
    suffix, raw, doc = case
    assume(_max_edges(doc) <= 64)  # finer cone discretisations are valid but slow
    path = _write(folder, "grasp", suffix, raw)
    check_contract(["grasp", path, *(["--json"] if as_json else [])])


@profile("simulate")
@given(
    case=broken_file(SCENE_DOCS),
    options=st.sampled_from(
        [[], ["--json"], ["--csv", "{folder}/run.csv"], ["--explain", "0.002"], ["--explain", "0"]]
    ),
)
def test_scene_files(folder: Path, case: tuple[str, bytes, Any], options: list[str]) -> None:
    suffix, raw, doc = case
    timestep = _number(doc.get("timestep", 0.001)) if isinstance(doc, dict) else None
    assume(timestep is None or not 0 < timestep < MIN_TIMESTEP)
    path = _write(folder, "scene", suffix, raw)
    extra = [o.format(folder=folder) for o in options]
    check_contract(["simulate", path, "--duration", SIM_DURATION, *extra])


def _push_steps(doc: Any) -> float:
    """Trajectory steps a push document asks for (0 when unknown or none)."""
    if not isinstance(doc, dict):
        return 0.0
    duration = _number(doc.get("duration"))
    with contextlib.suppress(Exception):
        if duration is None and doc["pusher"].get("path") is not None:
            duration = _number(doc["pusher"]["path"][-1][0])
    timestep = _number(doc.get("timestep", 0.01))
    if duration is None or timestep is None or not timestep > 0:
        return 0.0
    with np.errstate(all="ignore"):
        return float(np.float64(duration) / np.float64(timestep))


@profile("push")
@given(case=broken_file(PUSH_DOCS), as_json=st.booleans())
def test_push_files(folder: Path, case: tuple[str, bytes, Any], as_json: bool) -> None:
    suffix, raw, doc = case
    assume(not _push_steps(doc) > MAX_FUZZ_STEPS)
    path = _write(folder, "push", suffix, raw)
    check_contract(["push", path, *(["--json"] if as_json else [])])


@profile("lcp")
@given(
    case=st.one_of(
        broken_file(LCP_DOCS),
        broken_dat().map(lambda raw: (".dat", raw, None)),
    ),
    method=st.sampled_from(["auto", "lemke", "pgs", "enumerate"]),
    as_json=st.booleans(),
)
def test_lcp_files(folder: Path, case: tuple[str, bytes, Any], method: str, as_json: bool) -> None:
    suffix, raw, _ = case
    path = _write(folder, "lcp", suffix, raw)
    check_contract(["lcp", path, "--method", method, *(["--json"] if as_json else [])])
