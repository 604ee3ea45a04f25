"""The control families and push planning have their own subpackages (control/arm, control/push,
planning/push); the module names of contactmech 0.1 import the very same modules
(``contactmech.control.MOVED``, ``contactmech.planning.MOVED``), so old code keeps working; so
do the ``*_compiled`` function names of 0.1 (docs/index.md, "Names of compiled code")."""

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


#: ``(module under contactmech, name of 0.1, name now)`` of the compiled code's renamed functions.
RENAMED = [
    ("lcp", "lemke_compiled", "lemke_warm_kernel"),
    ("lcp.lemke_kernels", "lemke_compiled", "lemke_warm_kernel"),
    ("lcp.certificate", "certificate_compiled", "certificate_kernel"),
    ("pushing.exact_surface", "exact_load_compiled", "exact_load_kernel"),
    ("pushing.exact_surface", "min_dissipation_compiled", "min_dissipation_kernel"),
    ("pushing.support", "polygon_projection_compiled", "polygon_projection_kernel"),
    ("pushing.moments", "polygon_polar_moments_compiled", "polygon_polar_moments_kernel"),
    ("pushing.moments", "disk_polar_moments_compiled", "disk_polar_moments_kernel"),
    ("pushing.pusher_slider_kernels", "pusher_slider_step_compiled", "pusher_slider_step_kernel"),
    ("control.dmp_kernels", "dmp_rollout_compiled", "dmp_rollout_kernel"),
    ("dynamics.detection_kernels", "detect_contacts_compiled", "detect_contacts_packed"),
    ("dynamics.simulate_kernels", "simulate_compiled", "simulate_packed"),
    ("dynamics.simulate_kernels", "run_compiled", "run_packed"),
    ("dynamics.simulate_kernels", "supports_compiled", "is_packable"),
]  # fmt: skip


@pytest.mark.parametrize(("module", "old", "new"), RENAMED)
def test_an_old_function_name_is_the_new_function(module: str, old: str, new: str) -> None:
    m = importlib.import_module(f"contactmech.{module}")
    assert getattr(m, old) is getattr(m, new)
    assert new in m.__all__ and old not in m.__all__


def test_no_public_function_is_named_compiled() -> None:
    """The naming rule of docs/index.md: nothing public ends in ``_compiled`` any more."""
    import pkgutil

    import contactmech

    found = []
    for info in pkgutil.walk_packages(contactmech.__path__, "contactmech."):
        if info.name.rsplit(".", 1)[-1].startswith("_") or ".report" in info.name:
            continue
        m = importlib.import_module(info.name)
        found += [f"{info.name}.{n}" for n in getattr(m, "__all__", ()) if n.endswith("_compiled")]
    assert found == []
