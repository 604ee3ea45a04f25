"""Shared fixtures of the whole suite, and its hypothesis profiles.

Degenerate inputs every package must meet with an :class:`~contactmech.errors.InputError`
naming the field, or with a defined value or status (never a wrong ``True``, a NaN or a
traceback), and a few well-posed textbook cases to compare them with. Each package's
``test_degenerate_*.py`` module uses them (the way shapely's ``tests/common.py`` shares its
empty and degenerate geometries).

Contact sets (:class:`ContactSet`; contact normals point into the object, as everywhere in
contactmech: README.md, "Conventions"):

* ``planar_pinch`` — two opposed planar contacts at ``(±1, 0)``, ``μ = 0.5``: force closure
  (``d* = 0.5``), not form closure (Lynch & Park, *Modern Robotics*, §12.1: two frictional
  point contacts whose connecting line lies inside both friction cones).
* ``spatial_tripod`` — three hard fingers at 120° on the unit circle of the ``z = 0`` plane,
  pointing at the centre, ``μ = 0.5``: force closure (``d* = 0.125``), not form closure.
* ``coincident_contacts`` — the pinch with both contacts at the origin: every wrench has zero
  torque about the origin, so ``rank G = 2 < 3``.
* ``parallel_normals`` — three contacts on the line ``x = -1``, all pushing ``+x``: ``rank G =
  3`` but no internal force squeezes the object.
* ``frictionless_pinch`` — the pinch with ``μ = 0``: ``rank G = 1``.
* ``frictionless_tripod`` — the tripod with ``μ = 0``: ``rank G = 2 < 6``.

The command line: ``run_cli`` calls :func:`contactmech.cli.main` with its arguments (any
objects, turned into strings) and returns ``(status, stdout, stderr)``; a test module that
needs fewer subcommands registered overrides it, requesting this one. ``run_cli_quiet`` is the
same and also fails when a Python warning escapes the command (the CLI reports its warnings
as lines on stderr).

Shapes: ``zero_area_polygons`` (collinear, repeated and sliver vertex lists) and
``zero_size_boxes`` (a side of zero or of ``1e-300`` against ``1``).

BLAS: one thread unless the caller set ``OPENBLAS_NUM_THREADS`` (or ``OMP_``, ``MKL_``).

Hypothesis profiles: ``ci`` (derandomised, no deadline, failing examples printed as blobs)
when the environment variable ``CI`` is set (CI runs with ``CI=true``), else ``dev``
(random examples, no deadline). Neither sets ``max_examples``: each test keeps its own.
tests/cli/test_fuzz.py registers its own profiles (``fuzz``, ``fuzz-long``) and applies
them per test, so they win over these.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass

# One BLAS thread, set before numpy loads its BLAS (and inherited by the notebooks' kernels):
# the tests' matrices are tiny, so a second thread only adds hand-offs (benchmarks/RESULTS.md:
# the 5-cube stack's 40 steps, 4.5 s against 1.6 s; tests/dynamics/test_spatial_step.py,
# 18.5 s of CPU against 15.5 s). A value set by the caller wins.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

from contactmech import Contact, Grasp  # noqa: E402

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", derandomize=False, deadline=None)
#: The profile this run uses: ``ci`` when ``CI`` is set (and not "0" or "false").
HYPOTHESIS_PROFILE = (
    "ci" if os.environ.get("CI", "").strip().lower() not in ("", "0", "false") else "dev"
)
settings.load_profile(HYPOTHESIS_PROFILE)


@dataclass(frozen=True)
class ContactSet:
    """``points`` ``(N, d)``, inward unit ``normals`` ``(N, d)`` and one friction ``mu``."""

    name: str
    points: np.ndarray
    normals: np.ndarray
    mu: float

    @property
    def dim(self) -> int:
        """2 (planar) or 3 (spatial)."""
        return int(self.points.shape[1])

    def contacts(self) -> list[Contact]:
        """The set as hard-finger :class:`Contact` s."""
        return [Contact(p, n, mu=self.mu) for p, n in zip(self.points, self.normals)]

    def grasp(self) -> Grasp:
        """The set as a :class:`Grasp` about the origin."""
        return Grasp(tuple(self.contacts()), name=self.name)


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "xdist_group(name): tests that share one worker")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Tests that share an expensive session resource run on one pytest-xdist worker
    (``--dist loadgroup``, pyproject's addopts): the demo run of ``tests/cli/conftest.py`` and
    the notebooks' shared kernel; the rest spread over the workers."""
    for item in items:
        if "demo_run" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("demo"))
        elif item.path.name == "test_notebooks.py":
            item.add_marker(pytest.mark.xdist_group("notebooks"))


def _set(name: str, points: list, normals: list, mu: float) -> ContactSet:
    return ContactSet(name, np.array(points, dtype=float), np.array(normals, dtype=float), mu)


_S = math.sqrt(3.0) / 2.0
TRIPOD_POINTS = [[1.0, 0.0, 0.0], [-0.5, _S, 0.0], [-0.5, -_S, 0.0]]
TRIPOD_NORMALS = [[-1.0, 0.0, 0.0], [0.5, -_S, 0.0], [0.5, _S, 0.0]]


@pytest.fixture
def planar_pinch() -> ContactSet:
    return _set("planar_pinch", [[-1, 0], [1, 0]], [[1, 0], [-1, 0]], 0.5)


@pytest.fixture
def spatial_tripod() -> ContactSet:
    return _set("spatial_tripod", TRIPOD_POINTS, TRIPOD_NORMALS, 0.5)


@pytest.fixture
def coincident_contacts() -> ContactSet:
    return _set("coincident_contacts", [[0, 0], [0, 0]], [[1, 0], [-1, 0]], 0.5)


@pytest.fixture
def parallel_normals() -> ContactSet:
    return _set("parallel_normals", [[-1, -1], [-1, 0], [-1, 1]], [[1, 0]] * 3, 0.5)


@pytest.fixture
def frictionless_pinch() -> ContactSet:
    return _set("frictionless_pinch", [[-1, 0], [1, 0]], [[1, 0], [-1, 0]], 0.0)


@pytest.fixture
def frictionless_tripod() -> ContactSet:
    return _set("frictionless_tripod", TRIPOD_POINTS, TRIPOD_NORMALS, 0.0)


#: Vertex lists of polygons with no area: collinear, one repeated point, a 1e-200 sliver.
ZERO_AREA_POLYGONS = {
    "collinear": [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
    "repeated": [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
    "sliver": [[0.0, 0.0], [1.0, 0.0], [0.5, 1e-200]],
}

#: ``(width, height)`` of boxes with no area.
ZERO_SIZE_BOXES = {"zero_width": (0.0, 0.1), "zero_both": (0.0, 0.0), "tiny_width": (1e-300, 1.0)}


@pytest.fixture(params=sorted(ZERO_AREA_POLYGONS))
def zero_area_polygon(request: pytest.FixtureRequest) -> list[list[float]]:
    """Each zero-area vertex list in turn."""
    return ZERO_AREA_POLYGONS[request.param]


@pytest.fixture(params=sorted(ZERO_SIZE_BOXES))
def zero_size_box(request: pytest.FixtureRequest) -> tuple[float, float]:
    """Each zero-area ``(width, height)`` in turn."""
    return ZERO_SIZE_BOXES[request.param]


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str, str]]:
    """``run_cli(*args) -> (status, stdout, stderr)`` of ``contactmech ARGS``."""
    from contactmech import cli

    def run(*args: object) -> tuple[int, str, str]:
        status = cli.main([str(a) for a in args])
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.fixture
def run_cli_quiet(
    run_cli: Callable[..., tuple[int, str, str]],
) -> Callable[..., tuple[int, str, str]]:
    """``run_cli``, failing if the command lets any Python warning escape."""

    def run(*args: object) -> tuple[int, str, str]:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = run_cli(*args)
        assert not caught, [str(w.message) for w in caught]
        return result

    return run
