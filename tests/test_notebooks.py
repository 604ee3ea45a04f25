"""Every notebook in ``notebooks/`` runs from top to bottom without an error (notebooks/README).

Each notebook is a jupytext percent-format ``.py`` file. It is converted with jupytext and
executed with nbclient in a Python kernel that imports the same ``contactmech`` as this test
(the kernel inherits ``PYTHONPATH`` with this package's parent directory prepended), with
matplotlib on the non-interactive Agg backend. The notebooks share one kernel (starting one and
importing the library costs about 2.7 s of CPU, a fifth of the slowest notebook): before each,
:data:`FRESH` closes every figure, restores the warning filters, matplotlib's rcParams and
NumPy's print and error settings the kernel started with and empties the user namespace
(``%reset -f``), so a notebook that forgets an import still fails and none sees another's
state. A cell that raises -- including the exercise
solutions, whose answers are checked with asserts against closed forms -- fails the test, and
so does a warning printed by any cell (no RuntimeWarning may reach a user).
The notebooks' own asserts name their sources (the course notes and the closed forms derived
in the notebook).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import contactmech

jupytext = pytest.importorskip("jupytext", reason="needs the 'notebooks' extra (jupytext)")
nbclient = pytest.importorskip("nbclient", reason="needs the 'notebooks' extra (nbclient)")
pytest.importorskip("ipykernel", reason="needs the 'notebooks' extra (ipykernel)")
nbformat = pytest.importorskip("nbformat", reason="needs the 'notebooks' extra (nbformat)")

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
PATHS = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))
#: Seconds a single cell may take before nbclient gives up (a hang, not a speed test).
CELL_TIMEOUT = 600
#: The cell run before each notebook in the shared kernel: the state a fresh kernel has.
FRESH = """\
import sys, types, warnings
import matplotlib, matplotlib.pyplot, numpy
state = sys.modules.get("_fresh_kernel_state")
if state is None:
    state = sys.modules["_fresh_kernel_state"] = types.SimpleNamespace(
        filters=list(warnings.filters),
        rc={k: v for k, v in matplotlib.rcParams.items() if k != "backend"},
        printoptions=numpy.get_printoptions(),
        errors=numpy.geterr(),
    )
matplotlib.pyplot.close("all")
warnings.resetwarnings()
for action, message, category, module, lineno in reversed(state.filters):
    warnings.filterwarnings(
        action, getattr(message, "pattern", message or ""), category,
        getattr(module, "pattern", module or ""), lineno,
    )
matplotlib.rcParams.update(state.rc)
numpy.set_printoptions(**state.printoptions)
numpy.seterr(**state.errors)
get_ipython().run_line_magic("reset", "-f")
"""


def _kernel_env() -> dict[str, str]:
    env = dict(os.environ)
    package_root = str(Path(contactmech.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
    env["MPLBACKEND"] = "Agg"
    return env


def test_notebooks_exist_in_the_order_of_the_notes() -> None:
    names = [p.stem for p in PATHS]
    assert names == [
        "01_contacts_and_cones",
        "02_grasp_closure",
        "03_pushing",
        "04_lcp_and_time_stepping",
        "05_grasp_planning",
        "06_planning_through_contact",
        "07_pushing_planning_and_mpc",
        "08_control_through_contact",
        "09_perception",
        "10_sensing_and_estimation",
        "11_learning_and_task_planning",
        "12_push_grasp_task_planning",
    ]


@pytest.fixture(scope="module")
def kernel() -> Iterator[dict[str, Any]]:
    """The kernel manager the notebooks share (``"km"``: None until the first one starts it)."""
    shared: dict[str, Any] = {"km": None}
    yield shared
    if shared["km"] is not None:
        nbclient.util.run_sync(shared["km"].shutdown_kernel)(now=True)


def _execute(nb: Any, kernel: dict[str, Any]) -> None:
    """Run ``nb`` in the shared kernel, after :data:`FRESH`."""
    nb.cells.insert(0, nbformat.v4.new_code_cell(FRESH))
    client = nbclient.NotebookClient(
        nb,
        km=kernel["km"],
        kernel_name="python3",
        timeout=CELL_TIMEOUT,
        resources={"metadata": {"path": str(NOTEBOOKS)}},
    )
    try:
        client.execute(env=_kernel_env(), cleanup_kc=False)
    finally:
        if client.kc is not None:
            client.kc.stop_channels()
        alive = client.km is not None and nbclient.util.run_sync(client.km.is_alive)()
        kernel["km"] = client.km if alive else None  # a kernel that died is not reused


def test_a_notebook_sees_nothing_of_the_one_before(kernel: dict[str, Any]) -> None:
    """The shared kernel forgets names, print options and warning filters between notebooks."""
    cell = nbformat.v4.new_code_cell
    first = nbformat.v4.new_notebook(
        cells=[cell("import warnings, numpy as np\nx = 1\nnp.set_printoptions(precision=2)\n"
                    "warnings.simplefilter('ignore')")]
    )  # fmt: skip
    second = nbformat.v4.new_notebook(
        cells=[cell("import warnings, numpy as np\nassert 'x' not in globals()\n"
                    "assert np.get_printoptions()['precision'] == 8\nwarnings.warn('shown')")]
    )  # fmt: skip
    _execute(first, kernel)
    _execute(second, kernel)
    streams = [o.get("text", "") for o in second.cells[-1].get("outputs", [])]
    assert any("UserWarning: shown" in text for text in streams), streams


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_notebook_runs(path: Path, kernel: dict[str, Any]) -> None:
    nb = jupytext.read(path)
    assert any(c.cell_type == "markdown" for c in nb.cells)
    solutions = [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
    assert solutions, f"{path.name} has no exercise cell tagged 'solution'"
    assert all("assert" in c.source for c in solutions)
    _execute(nb, kernel)
    errors = [
        out
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out.get("output_type") == "error"
    ]
    assert not errors
    warnings = [
        out["text"]
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out.get("output_type") == "stream"
        and out.get("name") == "stderr"
        and "Warning" in out["text"]
    ]
    assert not warnings, f"{path.name} printed warnings: {warnings}"
    text = "".join(
        out.get("text", "")
        for cell in solutions
        for out in cell.get("outputs", [])
        if out.get("output_type") == "stream"
    )
    assert "all exercise checks passed" in text
