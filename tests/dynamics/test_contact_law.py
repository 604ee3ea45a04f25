"""The per-contact laws both steps call (contactmech.dynamics.contact_law) against their
closed forms (notes §2.4.2 and errata; Box2D's material rules)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from contactmech.dynamics.contact_law import (
    CONTACT_SLOP,
    ENERGY_SLACK,
    SLOP_FRACTION,
    combine_friction,
    combine_restitution,
    contact_slop,
    energy_grew,
    normal_bias,
    normal_biases,
    z_zero_solves,
)
from contactmech.dynamics.settings import StepSettings
from contactmech.tolerances import DEFAULT_TOLERANCES

_finite = st.floats(-10.0, 10.0, allow_nan=False)


@given(
    _finite,
    _finite,
    st.floats(0.0, 1.0),
    st.floats(1e-4, 0.1),
    st.floats(0.0, 1.0),
    st.floats(0.0, 1e-3),
)
def test_bias_is_the_closed_form(
    phi: float, vn: float, e: float, h: float, thr: float, slop: float
) -> None:
    approach = -vn
    impact = e > 0.0 and approach > thr and phi <= approach * h
    ramp = 2.0 * (phi - slop) / h if phi > slop else 0.0
    expected = -e * approach if impact else (phi / h if phi > 2.0 * slop else ramp)
    assert normal_bias(phi, vn, e, h, thr, slop) == expected + 0.0
    out = np.empty(1)
    normal_biases(np.array([phi]), np.array([vn]), np.array([e]), h, thr, slop, out)
    assert out[0] == expected + 0.0


def test_a_gap_within_the_slop_is_touching() -> None:
    # Box2D's linear slop (Catto 2005): no closing speed for a gap of at most CONTACT_SLOP,
    # the full phi / h beyond twice the slop and a ramp between (the bias is continuous in
    # phi: no jump where a gap drifts past the slop); a penetration is left to the position
    # correction
    h, s = 1e-3, CONTACT_SLOP
    assert normal_bias(0.5 * s, 0.0, 0.0, h, 0.05, s) == 0.0
    assert normal_bias(s, 0.0, 0.0, h, 0.05, s) == 0.0
    assert normal_bias(1.5 * s, 0.0, 0.0, h, 0.05, s) == 2.0 * (1.5 * s - s) / h
    assert normal_bias(2.0 * s, 0.0, 0.0, h, 0.05, s) == 2.0 * s / h
    assert normal_bias(3.0 * s, 0.0, 0.0, h, 0.05, s) == 3.0 * s / h
    assert normal_bias(-1e-3, 0.0, 0.0, h, 0.05, s) == 0.0


def test_the_slop_is_a_fraction_of_the_contact_distance() -> None:
    # 1 nm at the default contact distance (0.1 mm), and it scales with the scene's lengths
    assert contact_slop(DEFAULT_TOLERANCES.contact_distance) == CONTACT_SLOP
    assert StepSettings(1e-3).contact_slop == CONTACT_SLOP
    assert StepSettings(1e-3, contact_distance=1e-13).contact_slop == 1e-13 * SLOP_FRACTION


@given(st.floats(0.0, 2.0), st.floats(0.0, 2.0))
def test_materials_are_symmetric_and_exact_on_equal_surfaces(a: float, b: float) -> None:
    assert combine_friction(a, b) == combine_friction(b, a)
    assert combine_friction(a, a) == a
    assert math.isclose(combine_friction(a, b), math.sqrt(a * b), rel_tol=1e-15) or a == b
    assert combine_restitution(a, b) == max(a, b)


def test_rounding_rule_and_energy_guard() -> None:
    assert z_zero_solves(np.zeros(0))
    assert z_zero_solves(np.array([100.0, -100.0 * 1e-15]))  # relative to |q|_inf
    assert not z_zero_solves(np.array([1.0, -1e-12]))
    assert not energy_grew(1.0 + 0.5 * ENERGY_SLACK, 1.0, ENERGY_SLACK)
    assert energy_grew(1.0 + 3.0 * ENERGY_SLACK, 1.0, ENERGY_SLACK)
