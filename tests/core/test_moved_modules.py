"""The control families and push planning have their own subpackages (control/arm, control/push,
planning/push); the module names of contactmech 0.1 import the very same modules
(``contactmech.control.MOVED``, ``contactmech.planning.MOVED``), so old code keeps working."""

from __future__ import annotations

import importlib
import importlib.resources

import pytest

import contactmech.control as control
import contactmech.planning as planning

PAIRS = [
    (f"{package.__name__}.{old}", f"{package.__name__}.{new}")
    for package in (control, planning)
    for old, new in package.MOVED.items()
]


@pytest.mark.parametrize(("old", "new"), PAIRS)
def test_an_old_module_name_is_the_new_module(old: str, new: str) -> None:
    assert importlib.import_module(old) is importlib.import_module(new)


def test_every_controller_module_is_in_a_family() -> None:
    """Nothing but the package, the DMPs (with their compiled rollout) and the family folders
    is left at control/'s top."""
    top = {p.stem for p in importlib.resources.files(control).iterdir() if p.name.endswith(".py")}
    assert top == {"__init__", "dmp", "dmp_kernels"}
    assert len(PAIRS) == 19
