"""Shared fixtures of the CLI tests: one run of ``contactmech demo`` for the whole session."""

from __future__ import annotations

import contextlib
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from contactmech import cli


@dataclass(frozen=True)
class DemoRun:
    """What one ``contactmech demo --out FOLDER`` run left behind."""

    status: int
    stdout: str
    stderr: str
    folder: Path
    summary: dict[str, Any]


@pytest.fixture(scope="session")
def demo_run(tmp_path_factory: pytest.TempPathFactory) -> DemoRun:
    """Run the demo once per session (it takes several seconds) into a temporary folder."""
    folder = tmp_path_factory.mktemp("demo")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.main(["demo", "--out", str(folder)])
    summary = json.loads((folder / "summary.json").read_text())
    return DemoRun(status, out.getvalue(), err.getvalue(), folder, summary)
