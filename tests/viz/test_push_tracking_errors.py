"""The tracking-error figure draws each run's position error, the distance between the slider
and its reference (the definition in ``contactmech.control.push.loop.TrackingErrors``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech.control.push.loop import track_push
from contactmech.control.push.reference import LineReference
from contactmech.pushing import box_support, limit_surface
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.viz.push_mpc import plot_tracking_errors


@pytest.fixture(scope="module")
def runs():
    box = box_support(0.09, 0.09)
    ellipsoid = limit_surface(box, 0.35, 10.33)
    exact = limit_surface(box, 0.35, 10.33, model="exact")
    model = pusher_slider(ellipsoid, box, "left", 0.3)
    line = LineReference(model, 0.05, 0.0)
    offset = [0.0, 0.005, math.radians(5.0), 0.0]
    return {
        "ellipsoid": track_push(model, ellipsoid, box, line, duration=0.3, initial_offset=offset),
        "exact": track_push(model, exact, box, line, duration=0.3, initial_offset=offset),
    }


def test_each_line_is_the_position_error_of_its_run(runs, tmp_path) -> None:
    path = tmp_path / "errors.png"
    fig = plot_tracking_errors(runs, "two plants", path)
    lines = fig.axes[0].get_lines()
    assert len(lines) == len(runs)
    for line, (label, run) in zip(lines, runs.items()):
        t, err_mm = (np.asarray(a, dtype=float) for a in line.get_data())
        assert np.array_equal(t, run.times)
        # a 5 mm sideways start: the first sample is the offset itself
        assert err_mm[0] == pytest.approx(5.0)
        rms = math.sqrt(float(np.mean((err_mm / 1e3) ** 2)))
        assert rms == pytest.approx(run.tracking.rms_position, rel=1e-12)
        assert str(line.get_label()).startswith(label)
    assert path.stat().st_size > 0
