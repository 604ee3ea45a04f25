"""The compiled pusher-slider step (pushing/pusher_slider_kernels.py) against its reference.

The reference composes PusherSlider.dynamics (Hogan & Rodriguez, WAFR 2016, eqs. 4-7), itself
tested in test_pusher_slider.py; here the compiled twin must agree with it on every mode, and
both must be invariant to rigid motions of the world (the dynamics are written in the slider
frame).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.pushing.pusher_slider_kernels import (
    kernel_params,
    pusher_slider_step,
    pusher_slider_step_kernel,
)

BOX = box_support(0.09, 0.09)
MODEL = pusher_slider(limit_surface(BOX, 0.35, 1.053 * 9.81), BOX, "left", 0.3)
PARAMS = kernel_params(MODEL)


def test_compiled_matches_reference_on_every_mode() -> None:
    rng = np.random.default_rng(3)
    states = np.column_stack(
        [rng.uniform(-0.2, 0.2, (300, 2)), rng.uniform(-3, 3, 300), rng.uniform(-0.04, 0.04, 300)]
    )
    inputs = np.column_stack([rng.uniform(0.0, 0.1, 300), rng.uniform(-0.1, 0.1, 300)])
    modes = {MODEL.mode_of(s, u).value for s, u in zip(states, inputs)}
    assert modes == {"sticking", "sliding_up", "sliding_down"}
    ref = pusher_slider_step(MODEL, states, inputs, 0.03, 3)
    out = pusher_slider_step_kernel(PARAMS, states, inputs, 0.03, 3)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-15)


def test_centred_push_translates_exactly() -> None:
    """A push through the centre of friction at p_y = 0 translates the slider along n."""
    out = pusher_slider_step_kernel(PARAMS, np.zeros((1, 4)), np.array([[0.07, 0.0]]), 0.5, 7)
    np.testing.assert_allclose(out[0], [0.035, 0.0, 0.0, 0.0], atol=1e-16)


@settings(max_examples=40)
@given(
    st.floats(-1.0, 1.0),
    st.floats(-1.0, 1.0),
    st.floats(-math.pi, math.pi),
    st.floats(-0.04, 0.04),
    st.floats(0.0, 0.1),
    st.floats(-0.1, 0.1),
)
def test_step_is_invariant_to_rigid_motions(x, y, th, p, vn, vt) -> None:
    start = np.array([[0.0, 0.0, 0.0, p]])
    moved = np.array([[x, y, th, p]])
    u = np.array([[vn, vt]])
    a = pusher_slider_step_kernel(PARAMS, start, u, 0.03, 3)[0]
    b = pusher_slider_step_kernel(PARAMS, moved, u, 0.03, 3)[0]
    c, s = math.cos(th), math.sin(th)
    expected = [x + c * a[0] - s * a[1], y + s * a[0] + c * a[1], th + a[2], a[3]]
    np.testing.assert_allclose(b, expected, rtol=0, atol=1e-13)
