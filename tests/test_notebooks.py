"""Every notebook in ``notebooks/`` runs from top to bottom without an error (notebooks/README).

Each notebook is a jupytext percent-format ``.py`` file. It is converted with jupytext and
executed with nbclient in a fresh Python kernel that imports the same ``contactmech`` as this
test (the kernel inherits ``PYTHONPATH`` with this package's parent directory prepended), with
matplotlib on the non-interactive Agg backend. A cell that raises -- including the exercise
solutions, whose answers are checked with asserts against closed forms -- fails the test, and
so does a warning printed by any cell (no RuntimeWarning may reach a user).
The notebooks' own asserts name their sources (the course notes and the closed forms derived
in the notebook).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import contactmech

jupytext = pytest.importorskip("jupytext", reason="needs the 'notebooks' extra (jupytext)")
nbclient = pytest.importorskip("nbclient", reason="needs the 'notebooks' extra (nbclient)")
pytest.importorskip("ipykernel", reason="needs the 'notebooks' extra (ipykernel)")

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
PATHS = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))
#: Seconds a single cell may take before nbclient gives up (a hang, not a speed test).
CELL_TIMEOUT = 600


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
        "10_sensing_and_estimation",
        "11_learning_and_task_planning",
        "12_push_grasp_task_planning",
    ]


@pytest.mark.parametrize("path", PATHS, ids=[p.stem for p in PATHS])
def test_notebook_runs(path: Path) -> None:
    nb = jupytext.read(path)
    assert any(c.cell_type == "markdown" for c in nb.cells)
    solutions = [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
    assert solutions, f"{path.name} has no exercise cell tagged 'solution'"
    assert all("assert" in c.source for c in solutions)
    client = nbclient.NotebookClient(
        nb,
        kernel_name="python3",
        timeout=CELL_TIMEOUT,
        resources={"metadata": {"path": str(NOTEBOOKS)}},
    )
    client.execute(env=_kernel_env())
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
