"""The pusher-slider control model (pushing/pusher_slider.py).

References: ``contactmech.pushing.push_twist`` on the same slider with the ellipsoidal surface
(Lynch, Salisbury & Mason 1992), which must give the same twist to 1e-9 in every mode; Hogan &
Rodriguez (WAFR 2016) eq. 6 for the motion-cone slope written out here; and central finite
differences for the Jacobians of each mode.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.pushing import box_support, limit_surface, polygon_support, push_twist
from contactmech.pushing.pusher_slider import PusherSliderMode, face_of, pusher_slider

BOX = box_support(0.09, 0.09)
LS = limit_surface(BOX, 0.35, 1.053 * 9.81)
MODES = list(PusherSliderMode)
PART3 = {"sticking": "sticking", "sliding_up": "sliding_left", "sliding_down": "sliding_right"}


def _input_in(model, p_y, mode, v_n=0.05):
    up, down = model.cone(p_y)
    v_t = {"sticking": 0.5 * (up + down), "sliding_up": up + 0.7, "sliding_down": down - 0.7}
    return np.array([v_n, v_t[mode.value] * v_n])


@pytest.mark.parametrize("face", ["left", "right", "top", "bottom"])
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("p_y", [-0.03, 0.0, 0.017])
def test_same_twist_as_push_twist(face, mode, p_y):
    model = pusher_slider(LS, BOX, face, 0.3)
    state = np.array([0.1, -0.2, 0.7, p_y])
    u = _input_in(model, p_y, mode)
    assert model.mode_of(state, u) is mode
    vp = u[0] * model.face.normal + u[1] * model.face.tangent
    ref = push_twist(LS, model.face.point(p_y), model.face.normal, 0.3, vp)
    assert ref.mode.value == PART3[mode.value]
    np.testing.assert_allclose(model.body_twist(state, u, mode), ref.twist, rtol=0, atol=1e-9)
    # the contact slides over the face with the tangential slip
    f = model.dynamics(state, u, mode)
    assert f[3] == pytest.approx(float(ref.slip @ model.face.tangent), abs=1e-9)


def test_cone_slope_hogan_rodriguez_eq6():
    c, xi, mu = LS.c, -0.045, 0.3
    model = pusher_slider(LS, BOX, "left", mu)
    for eta in (-0.03, 0.0, 0.02):
        up = (mu * c**2 - xi * eta + mu * xi**2) / (c**2 + eta**2 - mu * xi * eta)
        down = (-mu * c**2 - xi * eta - mu * xi**2) / (c**2 + eta**2 + mu * xi * eta)
        assert model.cone(eta) == pytest.approx((up, down), rel=1e-12)


@given(
    state=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-4, 4), st.floats(-0.04, 0.04)),
    u=st.tuples(st.floats(0.0, 0.1), st.floats(-0.1, 0.1)),
    face=st.sampled_from(["left", "top"]),
)
@settings(max_examples=40, deadline=None)
def test_jacobians_match_finite_differences(state, u, face):
    model = pusher_slider(LS, BOX, face, 0.3)
    x, v = np.array(state), np.array(u)
    for mode in MODES:
        a, b = model.linearize(x, v, mode)
        h = 1e-6
        a_fd = np.column_stack(
            [
                (model.dynamics(x + h * e, v, mode) - model.dynamics(x - h * e, v, mode)) / (2 * h)
                for e in np.eye(4)
            ]
        )
        b_fd = np.column_stack(
            [
                (model.dynamics(x, v + h * e, mode) - model.dynamics(x, v - h * e, mode)) / (2 * h)
                for e in np.eye(2)
            ]
        )
        np.testing.assert_allclose(a, a_fd, atol=1e-7)
        np.testing.assert_allclose(b, b_fd, atol=1e-7)
        # linear in u: f = B u exactly
        np.testing.assert_allclose(model.dynamics(x, v, mode), b @ v, atol=1e-15)


def test_batched_linearisation_equals_single():
    model = pusher_slider(LS, BOX, "left", 0.3)
    xs = np.array([[0, 0, 0.1, 0.01], [0.2, 0.1, -1.0, -0.02]])
    us = np.array([[0.05, 0.01], [0.03, -0.02]])
    a, b = model.linearize(xs, us, "sliding_up")
    for k in range(2):
        a1, b1 = model.linearize(xs[k], us[k], "sliding_up")
        np.testing.assert_array_equal(a[k], a1)
        np.testing.assert_array_equal(b[k], b1)


def test_centred_push_translates_and_rotation_sign():
    model = pusher_slider(LS, BOX, "left", 0.3)
    f = model.dynamics([0, 0, math.pi / 2, 0], [0.05, 0.0], "sticking")
    np.testing.assert_allclose(f, [0.0, 0.05, 0.0, 0.0], atol=1e-15)
    # pusher moving along +t at the back face turns the slider clockwise (ω < 0)
    assert model.dynamics([0, 0, 0, 0], [0.05, 0.01], "sticking")[2] < 0


def test_off_centre_polygon_face_and_errors():
    tri = polygon_support([[0, 0], [0.1, 0], [0.02, 0.08]])
    face = face_of(tri, tri.centroid, "bottom")
    assert face.low < 0 < face.high
    np.testing.assert_allclose(face.origin, [tri.centroid[0], 0.0], atol=1e-15)
    with pytest.raises(InputError, match="face"):
        face_of(tri, tri.centroid, "left")
    with pytest.raises(InputError, match="face"):
        face_of(BOX, [0, 0], "front")
    with pytest.raises(InputError, match="boundary"):
        face_of(BOX, [0, 0], [0.0, 0.0])
    assert face_of(BOX, [0, 0], [-0.045, 0.01]).normal.tolist() == [1.0, 0.0]
    with pytest.raises(InputError, match="state"):
        pusher_slider(LS, BOX, "left", 0.3).dynamics([0, 0, 0], [0.05, 0.0], "sticking")
    with pytest.raises(InputError, match="mode"):
        pusher_slider(LS, BOX, "left", 0.3).dynamics([0, 0, 0, 0], [0.05, 0.0], "rolling")
    with pytest.raises(InputError, match="state"):
        pusher_slider(LS, BOX, "left", 0.3).dynamics([0, 0, math.nan, 0], [0.05, 0.0], "sticking")
