"""Pushing at any unit of length and load (bugs found by tests/cli/test_fuzz.py).

The moments of a support region are taken in lengths of :func:`binary_unit` (a power of
two), so a slider 1e-100 m or 1e140 m across has the same dimensionless limit surface as one
0.1 m across: ``c / size`` (closed forms of Lynch, Salisbury & Mason 1992 for the square,
``c = a (√2 + asinh 1) / 6``, and the disk, ``c = 2R/3``), the same unit twists and the same
load factors. The twist maps work in the scaled wrench ``S w`` without forming ``f_max²``, so
a load of 1e-147 N or 1e140 N gives the twist of a load of 1 N. Scaling by a power of two is
exact in binary floating point, which the tests use: at such scales the answers are equal,
not merely close.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contactmech.errors import InputError
from contactmech.files.push_file import contact_tolerance, parse_push
from contactmech.pushing import (
    box_support,
    disk_support,
    limit_surface,
    limit_surface_wrench,
    point_support,
    polygon_support,
    twist_from_wrench,
)
from contactmech.pushing.exact_surface import exact_load_kernel, exact_wrench, region_arrays
from contactmech.pushing.limit_surface import LimitSurfaceModel, limit_surface_distance, unit_twist
from contactmech.pushing.moments import polygon_polar_moments
from contactmech.pushing.report import analyze_push
from contactmech.pushing.support import SLIVER, binary_unit

SQUARE_C = (math.sqrt(2.0) + math.asinh(1.0)) / 6.0  # c / side of a square (Lynch et al.)
L_SHAPE = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [0, 2]]


def _shapes(scale: float) -> dict[str, object]:
    return {
        "box": box_support(0.09 * scale, 0.06 * scale),
        "l-polygon": polygon_support(np.array(L_SHAPE, float) * 0.03 * scale),
        "disk": disk_support(0.05 * scale),
        "points": point_support(np.array([[0, 0], [3, 1], [1, 4]]) * 0.01 * scale, [1, 2, 1]),
    }


def test_binary_unit_is_a_power_of_two_above_the_length():
    for length in (1e-300, 3e-100, 0.09, 1.0, 7.5, 1e140, 1e300):
        unit = binary_unit(length)
        assert length < unit <= 2 * length
        assert math.frexp(unit)[0] == 0.5  # an exact power of two
    assert binary_unit(0.0) == binary_unit(math.inf) == 1.0


@pytest.mark.parametrize("name", ["box", "l-polygon"])
def test_scaled_moments_are_bit_for_bit_the_unscaled_formula(name):
    """Dividing by a power of two is exact: the region's normalised moments are those of the
    closed form on the raw coordinates, to the last bit, for an ordinary slider."""
    region = _shapes(1.0)[name]
    for pole in ([0.013, -0.021], [0.2, 0.05], [-0.5, 3.0]):
        m_raw, r_raw = polygon_polar_moments(region.vertices, np.array(pole), ccw=True)
        m, r = region.polar_moments(np.array(pole))
        assert np.array_equal(m, m_raw / region.area) and r == r_raw / region.area


@pytest.mark.parametrize("exponent", [-100, -40, 0, 40, 100, 140])
def test_c_of_the_square_and_the_disk_at_any_scale(exponent):
    """Closed forms: square ``c = a (√2 + asinh 1)/6``, disk ``c = 2R/3`` (Lynch et al.
    1992), from a = 1e-100 m to 1e140 m (the disk's r³ used to overflow at R = 5e135)."""
    a = 10.0**exponent
    square = limit_surface(box_support(a, a), 0.4, 2.0)
    disk = limit_surface(disk_support(a), 0.4, 2.0)
    assert square.c / a == pytest.approx(SQUARE_C, rel=1e-13)
    assert disk.c / a == pytest.approx(2.0 / 3.0, rel=1e-13)


@pytest.mark.parametrize("model", list(LimitSurfaceModel))
@pytest.mark.parametrize("name", ["box", "l-polygon", "disk", "points"])
def test_twists_do_not_depend_on_the_unit_of_length(name, model):
    """A slider scaled by 2**k (exactly representable) has the same unit twists and load
    factors for the wrenches scaled alike (forces unchanged, torques times 2**k)."""
    ref = limit_surface(_shapes(1.0)[name], 0.4, 2.0, model)
    wrenches = [np.array([1.0, 0.2, 0.01]), np.array([0.0, 0.3, -0.02]), np.array([0, 0, 0.05])]
    for k in (-330, -150, 150, 460):
        ls = limit_surface(_shapes(2.0**k)[name], 0.4, 2.0, model)
        for w in wrenches:
            a = twist_from_wrench(ref, w)
            b = twist_from_wrench(ls, w * np.array([1.0, 1.0, 2.0**k]))
            assert b.status is a.status, (k, b.message)
            scaled = b.twist * np.array([1.0, 1.0, 2.0**k])  # ω in units of the size
            assert np.allclose(scaled, a.twist, rtol=1e-9, atol=1e-9), (k, w)
            assert b.load_factor == pytest.approx(a.load_factor, rel=1e-9)


@pytest.mark.parametrize("model", list(LimitSurfaceModel))
@pytest.mark.parametrize(
    ("mu", "normal_force"),
    [(1.0, 3.4e-147), (1e-150, 1e-130), (1e100, 9.81), (0.3, 1.4e141), (1e150, 1e150)],
)
def test_twists_do_not_depend_on_the_load(mu, normal_force, model):
    """``mu_ground: 1e100`` and ``mass: 1e140`` divided by zero, ``3.5e-148`` overflowed:
    the twist of a wrench is that of the same wrench on a surface of load 1, and the load
    factor scales as ``1 / f_max`` (f_max from 1e-280 N to 1e300 N)."""
    region = box_support(0.09, 0.09)
    ref = limit_surface(region, 1.0, 1.0, model)
    ls = limit_surface(region, mu, normal_force, model)
    for w in ([1.0, 0.0, 0.0], [0.3, 0.9, 0.01], [0.0, 0.0, 1.0]):
        a, b = twist_from_wrench(ref, w), twist_from_wrench(ls, w)
        assert b.status is a.status
        assert np.allclose(b.twist, a.twist, rtol=1e-9, atol=1e-12)
        assert b.load_factor * ls.f_max == pytest.approx(a.load_factor, rel=1e-9)
        assert np.all(np.isfinite(b.wrench)) and b.residual <= 1e-6


def test_loads_beyond_floating_point_are_refused_by_name():
    with pytest.raises(InputError, match="normal_force"):
        limit_surface(box_support(1e150, 1e150), 1e150, 1e150)
    with pytest.raises(InputError, match="normal_force"):
        limit_surface(box_support(0.1, 0.1), 1e-150, 1e-150)


def test_unit_twist_and_the_ellipsoid_wrench_are_safe_at_any_magnitude():
    ls = limit_surface(box_support(0.09, 0.09), 0.3, 9.81)
    for size in (1e-300, 1e-150, 1.0, 1e150, 1e300):
        u = unit_twist(ls, [3 * size, 4 * size, 0.0])
        assert np.allclose(u, [0.6, 0.8, 0.0], rtol=1e-15)
        w = limit_surface_wrench(ls, [3 * size, 4 * size, 0.0])
        assert np.allclose(w, [0.6 * ls.f_max, 0.8 * ls.f_max, 0.0], rtol=1e-15)


def test_the_ellipsoid_comparison_does_not_depend_on_the_load():
    region = box_support(0.09, 0.09)
    a = limit_surface_distance(limit_surface(region, 0.3, 1.0), 50)
    b = limit_surface_distance(limit_surface(region, 1e100, 1e100), 50)
    assert b.max_radial_error == pytest.approx(a.max_radial_error, rel=1e-12)
    assert b.max_normal_angle == pytest.approx(a.max_normal_angle, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(["box", "l-polygon", "disk"]),
    st.sampled_from([1e-120, 1e-30, 1e30, 1e120]),
    st.floats(-1, 1),
    st.floats(-1, 1),
    st.floats(-50, 50),
)
def test_compiled_load_matches_the_reference_at_extreme_scales(name, scale, vx, vy, omega):
    """The compiled kernel takes the region in its binary unit too (``region_arrays``)."""
    region = _shapes(scale)[name]
    region = region.shifted(-region.centroid)
    v = np.array([vx, vy, omega / scale])
    load = exact_load_kernel(region_arrays(region), *v)
    ref = exact_wrench(region, v) * np.array([1.0, 1.0, 1.0 / scale])
    got = np.array(load[:3]) * np.array([1.0, 1.0, 1.0 / scale])
    assert np.allclose(got, ref, rtol=1e-11, atol=1e-12)


def test_a_sliver_is_named_a_sliver_and_tiny_polygons_are_accepted():
    """``size: [1e100, 1e-100]`` has area 1 but is 1e200 times longer than wide: it is
    refused as a sliver (its moments would lose every digit), not as "zero area"; a
    1e-100 m square, refused before by an absolute area threshold, is a square."""
    with pytest.raises(InputError, match="sliver") as info:
        box_support(1e100, 1e-100)
    assert "zero area" not in str(info.value)
    with pytest.raises(InputError, match="zero area"):
        polygon_support([[0, 0], [1, 1], [2, 2]])
    assert polygon_support([[0, 0], [1, 0], [1, 1e-6]]).area == pytest.approx(5e-7)
    with pytest.raises(InputError, match="sliver"):
        polygon_support([[0, 0], [1, 0], [1, SLIVER / 2]])
    tiny = box_support(1e-100, 1e-100)
    assert tiny.area == pytest.approx(1e-200, rel=1e-14)


def test_contacts_are_placed_relative_to_tiny_and_huge_sliders():
    """The 1e-4 m contact distance made a 1e-100 m box all corner; now it is 1 % of a small
    slider's size and at least the rounding of a huge one's coordinates."""
    assert contact_tolerance(box_support(0.1, 0.1)) == 1e-4
    for size in (1e-100, 1e140):
        doc = {
            "slider": {
                "shape": {"type": "box", "size": [size, size]},
                "mass": 1.0,
                "mu_ground": 0.3,
            },
            "pusher": {"mu": 0.3, "contacts": [[-size / 2, 0.1 * size]], "velocity": [0.05, 0]},
        }
        setup = parse_push(doc).setup
        assert setup.limit_surface.c / size == pytest.approx(SQUARE_C, rel=1e-12)
    with pytest.raises(InputError, match="corner"):
        parse_push(
            {
                "slider": {
                    "shape": {"type": "box", "size": [1e-100, 1e-100]},
                    "mass": 1.0,
                    "mu_ground": 0.3,
                },
                "pusher": {"mu": 0.3, "contacts": [[-5e-101, 4.99e-101]], "velocity": [1, 0]},
            }
        )


@pytest.mark.parametrize("model", ["ellipsoid", "exact"])
@pytest.mark.parametrize("kind", ["box", "circle"])
def test_a_whole_push_does_not_depend_on_the_unit_of_length(kind, model):
    """Slider, contact and pusher velocity scaled by 2**k (1e-99 ... 3e138): the same mode,
    the same twist and the same trajectory in units of the slider."""
    a = math.radians(12.0)
    results = []
    for k in (-330, 0, 460):
        s = 2.0**k
        shape = (
            {"type": "box", "size": [0.09 * s, 0.06 * s]}
            if kind == "box"
            else {"type": "circle", "radius": 0.05 * s}
        )
        contact = (
            [-0.045 * s, 0.01 * s]
            if kind == "box"
            else [-0.05 * s * math.cos(a), 0.05 * s * math.sin(a)]
        )
        doc = {
            "slider": {"shape": shape, "mass": 1.0, "mu_ground": 0.3},
            "limit_surface": model,
            "pusher": {"mu": 0.3, "contacts": [contact], "velocity": [0.05 * s, 0.01 * s]},
            "duration": 0.5,
            "timestep": 0.05,
        }
        out = analyze_push(parse_push(doc).setup).to_dict()
        twist = np.array(out["twist"]) * np.array([1 / s, 1 / s, 1.0])
        poses = np.array(out["trajectory"]) * np.array([1.0, 1 / s, 1 / s, 1.0])
        results.append((out["mode"], twist, poses))
    for mode, twist, poses in results[::2]:
        assert mode == results[1][0]
        assert np.allclose(twist, results[1][1], rtol=1e-9, atol=1e-12)
        assert np.allclose(poses, results[1][2], rtol=1e-9, atol=1e-12)
