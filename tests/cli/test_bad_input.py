"""Every bad input is one line on stderr and exit status 2.

The cases (a file that is not UTF-8, ``--plot`` to a path that cannot be written,
``--csv`` pointing at a directory, ``duration: 1e308``, values far outside physical ranges,
``demo --help`` showing markup) and the shared boundary that fixes them: the file reader of
``contactmech.schema`` (UTF-8, YAML aliases, nesting, magnitudes 1e-150..1e150 of
``contactmech.validation.MAX_MAGNITUDE``), the output helpers of ``contactmech.cli._common``
and the dispatcher ``contactmech.cli.main`` (output OS errors, arithmetic failures).

Bugs found by ``tests/cli/test_fuzz.py`` are fixed where they arise; the cases stay here, or
in the owning package's tests, as regression tests.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from contactmech import cli
from contactmech.errors import FileFormatError, InputError
from contactmech.schema import (
    MIN_MAGNITUDE,
    check_tiny,
    get_float,
    get_int,
    get_vector,
    read_document,
)
from contactmech.validation import MAX_MAGNITUDE

#: ``run(*args) -> (status, stdout, stderr)`` (the fixtures of tests/conftest.py).
Run = Callable[..., tuple[int, str, str]]

GRASP = """grasps:
  - name: pinch
    contacts:
      - {point: [-1, 0], normal: [1, 0], mu: 0.5}
      - {point: [1, 0], normal: [-1, 0], mu: 0.5}
"""
SCENE = """duration: 0.004
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.5}
bodies:
  - {name: box, shape: {type: box, size: [0.2, 0.1]}, mass: 1.0, position: [0, 0.05]}
"""
PUSH = """slider: {shape: {type: box, size: [0.1, 0.1]}, mass: 1.0, mu_ground: 0.3}
pusher: {mu: 0.3, contacts: [[-0.05, 0.0]], velocity: [0.05, 0.0]}
"""
LCP = "M: [[2, 1], [1, 2]]\nq: [-5, -6]\n"
DAT = "2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6\n"


def one_line_error(status: int, err: str, *needles: str) -> None:
    """Exit 2, a single stderr line ``contactmech CMD: error: ...`` holding every needle."""
    assert status == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and ": error: " in lines[0], err
    assert "Traceback" not in err and cli.NUMERICAL_FAILURE not in err, err
    for needle in needles:
        assert needle in err, (needle, err)


def write(folder: Path, name: str, text: str | bytes) -> str:
    path = folder / name
    path.write_bytes(text.encode() if isinstance(text, str) else text)
    return str(path)


COMMANDS = [  # (command, file name, valid text, extra arguments)
    ("grasp", "g.yaml", GRASP, []),
    ("simulate", "s.yaml", SCENE, []),
    ("push", "p.yaml", PUSH, []),
    ("lcp", "l.yaml", LCP, []),
    ("lcp", "l.dat", DAT, []),
]


@pytest.mark.parametrize(("command", "name", "text", "extra"), COMMANDS)
def test_valid_files_run(
    run_cli_quiet: Run, tmp_path: Path, command: str, name: str, text: str, extra: list
) -> None:
    """The base files of this module are valid, so each case below fails for its own reason."""
    status, _, err = run_cli_quiet(command, write(tmp_path, name, text), *extra)
    assert status == 0 and err == ""


# --- reading ---------------------------------------------------------------------------------


@pytest.mark.parametrize(("command", "name", "text", "extra"), COMMANDS)
def test_a_file_that_is_not_utf8(
    run_cli_quiet: Run, tmp_path: Path, command: str, name: str, text: str, extra: list
) -> None:
    raw = text.encode()
    path = write(tmp_path, name, raw[:10] + b"\xff\xfe" + raw[10:])
    status, _, err = run_cli_quiet(command, path, *extra)
    one_line_error(status, err, path, "not a UTF-8 text file", "0xff")


def test_a_directory_given_as_the_file(run_cli_quiet: Run, tmp_path: Path) -> None:
    folder = tmp_path / "scene.yaml"
    folder.mkdir()
    status, _, err = run_cli_quiet("simulate", str(folder))
    one_line_error(status, err, str(folder), "is a directory")


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("grasps: &g\n  - {name: a, contacts: *g}\n", "refers to its own anchor"),
        (
            "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
            + "".join(
                f"{k}: &{k} [{', '.join([f'*{p}'] * 10)}]\n" for p, k in zip("abcdef", "bcdefg")
            ),
            "more than 10,000,000 values",
        ),
        ("grasps: " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
        ("grasps: 1" + "0" * 5000 + "\n", "unreadable value"),
        ("- just\n- a list\n", "top level must be a mapping"),
    ],
    ids=["recursive-alias", "alias-bomb", "deep-nesting", "5000-digit-int", "list"],
)
def test_yaml_that_cannot_be_a_document(
    run_cli_quiet: Run, tmp_path: Path, text: str, needle: str
) -> None:
    path = write(tmp_path, "g.yaml", text)
    status, _, err = run_cli_quiet("grasp", path)
    one_line_error(status, err, path, needle)


def test_json_with_an_unpaired_surrogate(run_cli_quiet: Run, tmp_path: Path) -> None:
    path = write(tmp_path, "g.json", '{"grasps": [{"name": "\\ud800", "contacts": []}]}')
    status, _, err = run_cli_quiet("grasp", path)
    one_line_error(status, err, path, "surrogate")


# --- values far outside physical ranges ------------------------------------------------------


@pytest.mark.parametrize(
    ("command", "name", "text", "old", "new", "field"),
    [
        ("simulate", "s.yaml", SCENE, "duration: 0.004", "duration: 1e308", "'duration'"),
        ("simulate", "s.yaml", SCENE, "size: [0.2, 0.1]", "size: [1e308, 1e308]", "'size'"),
        ("simulate", "s.yaml", SCENE, "position: [0, 0.05]", "position: [1e200, 0]", "'position'"),
        ("simulate", "s.yaml", SCENE, "mass: 1.0", "mass: 1" + "0" * 400, "'mass'"),
        ("simulate", "s.yaml", SCENE, "size: [0.2, 0.1]", "size: [0.2, 1e-211]", "'size'"),
        ("grasp", "g.yaml", GRASP, "point: [1, 0]", "point: [1e300, 0]", "'point'"),
        ("grasp", "g.yaml", GRASP, "mu: 0.5}\n", "mu: 5e-324}\n", "'mu'"),
        ("push", "p.yaml", PUSH, "mass: 1.0", "mass: 1e200", "'mass'"),
        ("push", "p.yaml", PUSH, "size: [0.1, 0.1]", "size: [1e151, 0.1]", "'size'"),
        ("lcp", "l.yaml", LCP, "[2, 1]", "[2e200, 1]", "'M'"),
        ("lcp", "l.yaml", LCP, "[2, 1]", "[1e-200, 1]", "'M'"),
        ("lcp", "l.dat", DAT, "-5 -6", "-5 -6e200", "entry of q is outside"),
        ("lcp", "l.dat", DAT, "2 1\n", "1e-300 1\n", "entry of M is outside"),
    ],
)
def test_magnitudes_outside_1e_150_to_1e150(
    run_cli_quiet: Run,
    tmp_path: Path,
    command: str,
    name: str,
    text: str,
    old: str,
    new: str,
    field: str,
) -> None:
    assert old in text
    path = write(tmp_path, name, text.replace(old, new, 1))
    status, out, err = run_cli_quiet(command, path)
    one_line_error(status, err, field)
    assert "nan" not in out.lower()


def test_schema_magnitude_bounds() -> None:
    """1e150 and 1e-150 are accepted, just beyond them is not; zero always is."""
    assert MIN_MAGNITUDE == 1.0 / MAX_MAGNITUDE == 1e-150
    data = {"a": 1e150, "b": -1e-150, "c": 0.0, "d": 1.01e150, "e": 0.99e-150, "v": [0, 1e-151]}
    assert get_float(data, "a", "f") == 1e150 and get_float(data, "b", "f") == -1e-150
    assert get_float(data, "c", "f") == 0.0
    for key, reason in (("d", "beyond"), ("e", "below")):
        with pytest.raises(InputError, match=f"field '{key}': is {reason} the accepted"):
            get_float(data, key, "f")
    with pytest.raises(InputError, match="field 'v': is below"):
        get_vector(data, "v", "f", dims=(2,))
    check_tiny(np.zeros((2, 2)), "M", "f")  # zeros are fine


def test_get_int_maximum() -> None:
    assert get_int({"n": 8}, "n", "f", default=3, minimum=3, maximum=64) == 8
    with pytest.raises(InputError, match="field 'n': must be <= 64"):
        get_int({"n": 65}, "n", "f", default=3, maximum=64)


def test_read_document_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "x.yaml"
    path.write_bytes(b"a: 1\nb: \xc3\n")
    with pytest.raises(FileFormatError, match=r"x\.yaml: not a UTF-8 text file .* line 2"):
        read_document(path)


# --- outputs ---------------------------------------------------------------------------------


@pytest.fixture
def afile(tmp_path: Path) -> Path:
    """A regular file, to stand in the way of an output folder."""
    path = tmp_path / "afile"
    path.write_text("x")
    return path


def test_csv_pointing_at_a_directory(run_cli_quiet: Run, tmp_path: Path) -> None:
    scene = write(tmp_path, "s.yaml", SCENE)
    status, _, err = run_cli_quiet("simulate", scene, "--csv", str(tmp_path))
    one_line_error(status, err, str(tmp_path), "is a directory")


@pytest.mark.parametrize(
    ("command", "name", "text", "option", "target"),
    [
        ("simulate", "s.yaml", SCENE, "--plot", "{afile}/run.png"),
        ("simulate", "s.yaml", SCENE, "--animate", "{afile}/sub/run.gif"),
        ("simulate", "s.yaml", SCENE, "--csv", "{afile}/run.csv"),
        ("push", "p.yaml", PUSH, "--plot", "{afile}/push.png"),
        ("grasp", "g.yaml", GRASP, "--plot", "{afile}"),
        ("grasp", "g.yaml", GRASP, "--plot", "{afile}/figures"),
    ],
)
def test_outputs_that_cannot_be_written(
    run_cli_quiet: Run,
    tmp_path: Path,
    afile: Path,
    command: str,
    name: str,
    text: str,
    option: str,
    target: str,
) -> None:
    path = write(tmp_path, name, text)
    status, _, err = run_cli_quiet(command, path, option, target.format(afile=afile))
    one_line_error(status, err, str(afile), "cannot")


def test_plot_to_a_directory_named_like_a_png(run_cli_quiet: Run, tmp_path: Path) -> None:
    (tmp_path / "fig.png").mkdir()
    path = write(tmp_path, "p.yaml", PUSH)
    status, _, err = run_cli_quiet("push", path, "--plot", str(tmp_path / "fig.png"))
    one_line_error(status, err, "fig.png", "is a directory")


def test_demo_out_is_a_file(run_cli_quiet: Run, afile: Path) -> None:
    status, out, err = run_cli_quiet("demo", "--out", str(afile))
    one_line_error(status, err, str(afile))
    assert out == ""  # refused before any work


def _patched_run(monkeypatch: pytest.MonkeyPatch, effect: Any) -> None:
    """Make ``contactmech lcp`` run ``effect()`` instead of solving."""
    import contactmech.cli.lcp as lcp_cli

    def fake(args: argparse.Namespace) -> int:
        effect()
        return 0

    monkeypatch.setattr(lcp_cli, "run", fake)


@pytest.mark.parametrize(
    ("error", "needle"),
    [
        (PermissionError(13, "Permission denied", "/out/fig.png"), "cannot write /out/fig.png"),
        (OSError(28, "No space left on device"), "cannot write output (No space left"),
    ],
)
def test_os_errors_while_writing_are_one_line(
    run_cli_quiet: Run, monkeypatch: pytest.MonkeyPatch, error: OSError, needle: str
) -> None:
    def effect() -> None:
        raise error

    _patched_run(monkeypatch, effect)
    status, _, err = run_cli_quiet("lcp", "unused.yaml")
    one_line_error(status, err, needle)


@pytest.mark.parametrize(
    "effect",
    [
        lambda: np.float64(1e300) * np.float64(1e300),  # numpy: a RuntimeWarning
        lambda: np.log(np.zeros(1)),
        lambda: math.exp(1000.0),  # Python: OverflowError
        lambda: 1.0 / (1e-300 * 1e-300),  # ZeroDivisionError
    ],
    ids=["numpy-overflow", "numpy-log0", "math-overflow", "zero-division"],
)
def test_arithmetic_failures_are_one_line_and_no_warning(
    run_cli_quiet: Run, monkeypatch: pytest.MonkeyPatch, effect: Any
) -> None:
    """The dispatcher's last line of defence: no RuntimeWarning reaches a user."""
    _patched_run(monkeypatch, effect)
    status, _, err = run_cli_quiet("lcp", "unused.yaml")
    assert status == 2 and len(err.splitlines()) == 1
    assert err.startswith(f"contactmech lcp: error: {cli.NUMERICAL_FAILURE} (")


def test_other_exceptions_are_internal_errors(
    run_cli_quiet: Run, monkeypatch: pytest.MonkeyPatch
) -> None:
    def effect() -> None:
        raise KeyError("bug")

    _patched_run(monkeypatch, effect)
    status, _, err = run_cli_quiet("lcp", "unused.yaml")
    assert status == 1 and "internal error (KeyError" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["simulate", "s.yaml", "--duration", "abc"], "invalid float value: 'abc'"),
        (["push"], "the following arguments are required: file"),
        (["push", "p.yaml", "--colour"], "unrecognized arguments: --colour"),
        (["nosuchcommand"], "invalid choice: 'nosuchcommand'"),
    ],
)
def test_command_line_errors_are_one_line(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err.splitlines()) == 1, err
    assert err.startswith("contactmech") and ": error: " in err and needle in err, err


# --- help ------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", cli.SUBCOMMANDS)
def test_help_is_plain_text(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        cli.main([command, "--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    assert f"usage: contactmech {command}" in text
    for markup in ("``", ":func:", ":class:", ":mod:", ".. "):
        assert markup not in text, (markup, text)


@pytest.mark.parametrize("command", cli.SUBCOMMANDS)
def test_a_subcommand_alone_parses_as_in_the_whole_parser(command: str) -> None:
    """``main`` registers only the subcommand it is given: the same help and the same usage
    error as the parser with every subcommand."""
    whole, alone = cli.build_parser(), cli.build_parser([command])

    def said(parser: argparse.ArgumentParser, *argv: str) -> tuple[object, str, str]:
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            with pytest.raises(SystemExit) as stop:
                parser.parse_args([command, *argv])
        return stop.value.code, out.getvalue(), err.getvalue()

    for argv in (["--help"], ["--no-such-option"]):
        assert said(alone, *argv) == said(whole, *argv)


# --- found by the fuzz test in modules outside this boundary (see the module docstring) ------


def _replace(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


OTHERS = [
    pytest.param(
        "grasp",
        "g.yaml",
        "grasps:\n  - name: spatial\n    friction_edges: 1000000000000000\n    contacts:\n"
        "      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.3}\n"
        "      - {point: [-0.5, 0.866, 0], normal: [0.5, -0.866, 0], mu: 0.3}\n"
        "      - {point: [-0.5, -0.866, 0], normal: [0.5, 0.866, 0], mu: 0.3}\n",
        [],
        "'friction_edges'",
        id="grasp-friction-edges-1e15",  # fixed: at most friction.MAX_EDGES (1024)
    ),
    pytest.param(
        "grasp",
        "g.yaml",
        "grasps:\n  - name: spatial\n    friction_edges: 256\n    contacts:\n"
        "      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.3, model: soft_elliptic, "
        "torsion: 0.05}\n"
        "      - {point: [-1, 0, 0], normal: [1, 0, 0], mu: 0.3}\n",
        [],
        "'friction_edges'",
        id="grasp-soft-elliptic-256-edges",  # was a 70 GiB MemoryError: 32,514 generators
    ),
    pytest.param(
        "grasp",
        "g.yaml",
        'grasps:\n  - name: "a\\x1Eb"\n    contacts:\n'
        "      - {point: [-1, 0], normal: [1, 0], mu: 0.5}\n"
        "      - {point: [1, 0], normal: [-1, 0], mu: 0.5, model: .nan}\n",
        [],
        "'model'",
        id="grasp-name-with-a-line-break",  # "\x1e" split the error line (str.splitlines)
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        SCENE,
        ["--duration", "1e200"],
        "'--duration'",
        id="simulate-option-duration-1e200",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        SCENE,
        ["--duration", "1e308"],
        "'--duration'",
        id="simulate-option-duration-1e308",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        _replace(SCENE, "duration: 0.004", "duration: 1e100"),
        [],
        "'duration'",
        id="scene-duration-1e100",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        _replace(SCENE, "size: [0.2, 0.1]", "size: [2e120, 0.1]"),
        [],
        "'size'",  # fixed: Shape.box applies the polygon's relative zero-area test
        id="scene-box-2e120",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        _replace(SCENE, "position: [0, 0.05]", "position: [0, 0.05], angular_velocity: 1e149"),
        [],
        "'angular_velocity'",
        id="scene-angular-velocity-1e149",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        _replace(SCENE, "position: [0, 0.05]", "position: [0, 0.05], torque: 1e149"),
        [],
        "'torque'",
        id="scene-torque-1e149",
    ),
    pytest.param(
        "push",
        "p.yaml",
        "slider: {shape: {type: circle, radius: 5e135}, mass: 0.5, mu_ground: 0.4}\n"
        "pusher: {mu: 0.5, contacts: [[-5e135, 0]], velocity: [0.04, 0.02]}\n",
        [],
        None,
        id="push-disk-radius-5e135",  # fixed: moments in units of the region's size
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "size: [0.1, 0.1]", "size: [1e140, 1e140]").replace(
            "[-0.05, 0.0]", "[-5e139, 0.0]"
        ),
        [],
        None,
        id="push-box-1e140",  # fixed: moments in units of the region's size
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "size: [0.1, 0.1]", "size: [1e-100, 1e-100]").replace(
            "[-0.05, 0.0]", "[-5e-101, 0.0]"
        ),
        [],
        None,
        id="push-box-1e-100",  # was refused as "zero area" (an absolute area threshold)
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "size: [0.1, 0.1]", "size: [1e100, 1e-100]").replace(
            "[-0.05, 0.0]", "[-5e99, 0.0]"
        ),
        [],
        "'size'",
        id="push-box-sliver",  # area 1 but aspect 1e200: refused as a sliver, not "zero area"
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "mu_ground: 0.3", "mu_ground: 1e100"),
        [],
        None,
        id="push-mu-ground-1e100",  # fixed: twist_from_wrench works in S w, no f_max²
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "mass: 1.0", "mass: 1e140"),
        [],
        None,
        id="push-mass-1e140",
    ),
    pytest.param(
        "push",
        "p.yaml",
        _replace(PUSH, "mu_ground: 0.3", "mu_ground: 3.5e-148"),
        [],
        None,
        id="push-mu-ground-3.5e-148",  # fixed: unit_twist's norm is math.hypot
    ),
    pytest.param(
        "push",
        "p.yaml",
        "slider: {shape: {type: box, size: [1e138, 1e138]}, mass: 1e112, mu_ground: 0.3}\n"
        "pusher: {mu: 0.3, contacts: [[-5e137, 1e137]], force: [1e113, 1e112]}\n",
        [],
        None,
        id="push-force-torque-1e250",  # r × f of in-range inputs was refused as 'wrench'
    ),
    pytest.param(
        "grasp",
        "g.yaml",
        "grasps:\n  - name: soft\n    contacts:\n"
        "      - {point: [-1, 0, 0], normal: [1, 0, 0], mu: 0.5, model: soft, torsion: 0.05}\n"
        "      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.5, model: soft, torsion: 5e-77}\n",
        [],
        None,
        id="grasp-soft-torsion-5e-77",
    ),
    pytest.param(
        "simulate",
        "s.yaml",
        _replace(
            SCENE,
            "position: [0, 0.05]}\n",
            "position: [0, 0.05]}\n  - {name: disk, shape: {type: circle, radius: 1.7e16}, "
            "mass: 0.5, position: [-0.3, -0.05]}\n",
        ),
        [],
        "'shape'",  # 1.7e17 times the box: their contacts are below float64's resolution
        id="scene-overlapping-disk-1.7e16",
    ),
]


@pytest.mark.parametrize(("command", "name", "text", "extra", "field"), OTHERS)
def test_found_by_fuzzing_elsewhere(
    run_cli_quiet: Run,
    tmp_path: Path,
    command: str,
    name: str,
    text: str,
    extra: list,
    field: str | None,
) -> None:
    """Exit 0 with a finite answer, or one line naming ``field`` (``None``: must run)."""
    status, out, err = run_cli_quiet(command, write(tmp_path, name, text), *extra)
    if field is None:
        assert status == 0 and err == "" and "nan" not in out.lower(), err
    else:
        one_line_error(status, err, field)


def _overlapping_scene(tmp_path: Path) -> Path:
    path = tmp_path / "overlap.yaml"
    path.write_text(
        "timestep: 0.01\nduration: 0.05\n"
        "static: [{type: halfplane, point: [0, 0], normal: [0, 1]}]\n"
        "bodies:\n"
        "  - {name: a, shape: {type: box, size: [0.2, 0.1]}, mass: 1, position: [0, 0.05]}\n"
        "  - {name: b, shape: {type: box, size: [0.2, 0.1]}, mass: 1, position: [0, 0.05]}\n"
    )
    return path


def test_warnings_print_once_the_command_succeeds(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The overlap warning is one line on stderr after a successful run."""
    assert cli.main(["simulate", str(_overlapping_scene(tmp_path))]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("contactmech simulate: warning: ")
    assert "'a' and 'b'" in err[0]


def test_a_command_that_warns_then_fails_writes_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bad input is exactly one line on stderr even after a warning (the error alone)."""
    blocker = tmp_path / "file"
    blocker.write_text("")  # --plot's parent folder is a file: fails after simulating
    argv = ["simulate", str(_overlapping_scene(tmp_path)), "--plot", str(blocker / "x.png")]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("contactmech simulate: error: "), err
