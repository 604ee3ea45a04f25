"""The mixed-integer pushing MPC (control/push_miqp.py), when casadi's bonmin is installed.

References: with a horizon of one step the family of modes is exhaustive (three mode
sequences), so the MIQP must find the same optimum; with longer horizons the MIQP searches a
superset of the family's sequences, so its optimum can only be lower (Hogan & Rodriguez,
WAFR 2016, compare the two). Without bonmin the controller refuses with a clear message.
"""

from __future__ import annotations

import numpy as np
import pytest
from contactmech.control.push_miqp import MixedIntegerMPC, miqp_available
from contactmech.control.push_mpc import FamilyOfModesMPC, MPCMethod, MPCSettings, MPCStatus
from contactmech.control.push_reference import LineReference

from contactmech.control import push_loop, push_miqp
from contactmech.errors import InputError
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import pusher_slider

BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 1.053 * 9.81)
MODEL = pusher_slider(LS, BOX, "left", 0.3)
REF = LineReference(MODEL, 0.05, 0.0)
needs_bonmin = pytest.mark.skipif(not miqp_available(), reason="casadi with bonmin not installed")


@needs_bonmin
@pytest.mark.parametrize("offset", [[0, 0, 0.2618, 0], [0.003, -0.004, 0.05, 0.01]])
def test_one_step_horizon_equals_the_family_of_modes(offset):
    settings = MPCSettings(horizon=1)
    state = REF.at([0.3])[0][0] + offset
    fom = FamilyOfModesMPC(MODEL, REF, settings).control(0.3, state)
    miqp = MixedIntegerMPC(MODEL, REF, settings).control(0.3, state)
    assert miqp.status is MPCStatus.SOLVED and miqp.method is MPCMethod.MIQP
    assert miqp.mode is fom.mode
    assert np.min(miqp.costs) == pytest.approx(np.min(fom.costs), rel=1e-3, abs=1e-8)
    np.testing.assert_allclose(miqp.u, fom.u, atol=1e-3)


@needs_bonmin
def test_longer_horizon_is_no_worse_than_the_family():
    settings = MPCSettings(horizon=3)
    state = REF.at([0.3])[0][0] + [0.003, -0.004, 0.05, 0.01]
    fom = FamilyOfModesMPC(MODEL, REF, settings).control(0.3, state)
    miqp = MixedIntegerMPC(MODEL, REF, settings).control(0.3, state)
    assert miqp.status is MPCStatus.SOLVED and miqp.residual <= miqp.tolerance
    assert np.min(miqp.costs) <= np.min(fom.costs) * (1 + 1e-3)


def test_without_bonmin_the_method_is_refused_clearly(monkeypatch):
    monkeypatch.setattr(push_miqp, "miqp_available", lambda: False)
    with pytest.raises(InputError, match="bonmin"):
        MixedIntegerMPC(MODEL, REF, MPCSettings(horizon=2))
    with pytest.raises(InputError, match="method: fom"):
        push_loop.track_push(MODEL, LS, BOX, REF, duration=0.1, settings=MPCSettings(method="miqp"))


@needs_bonmin
def test_a_push_mpc_file_runs_the_mixed_integer_method():
    import importlib.resources

    import yaml

    from contactmech.files.push_mpc_file import parse_push_mpc, run_push_mpc

    text = (
        importlib.resources.files("contactmech") / "examples" / "push_mpc_line.yaml"
    ).read_text()
    doc = yaml.safe_load(text)
    doc.update(duration=0.09, mpc={"method": "miqp", "horizon": 2})
    _, run = run_push_mpc(parse_push_mpc(doc))
    assert run.method is MPCMethod.MIQP and run.fallbacks == 0
    assert len(run.modes) == 3 and run.status.value == "completed"
