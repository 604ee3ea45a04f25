"""The primitives figure draws each sticking push as the slider moves under a constant body
twist: a straight line along the face normal for the straight push, and for a turn an arc
about its fixed centre of rotation (rigid-body kinematics: a constant twist with ω ≠ 0 is a
rotation about the point ``(−u_y/ω, u_x/ω)``)."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech.planning.push.primitives import push_primitives, slider_faces
from contactmech.pushing import box_support, limit_surface
from contactmech.viz.push_plan import plot_push_primitives

SPEED = 0.05
DURATION = 2.0


def test_lines_are_the_exact_paths_of_the_primitives() -> None:
    box = box_support(0.09, 0.09)
    ls = limit_surface(box, 0.35, 10.33, model="exact")
    prims = push_primitives(ls, slider_faces(box), 0.3, SPEED)
    fig = plot_push_primitives(prims, box, DURATION)
    lines = fig.axes[0].get_lines()[: len(prims)]
    assert [str(line.get_label()) for line in lines] == [p.label for p in prims]
    for prim, line in zip(prims, lines):
        path = np.column_stack([np.asarray(a, dtype=float) for a in line.get_data()])
        assert path[0] == pytest.approx([0.0, 0.0], abs=1e-15)
        if prim.kind == "straight":
            # a translation along the face's inward normal at the pusher speed
            assert path[-1] == pytest.approx(DURATION * SPEED * prim.face.normal, abs=1e-12)
        else:
            assert prim.cor is not None
            radius = np.linalg.norm(path - prim.cor, axis=1)
            assert np.ptp(radius) < 1e-12
            assert radius[0] == pytest.approx(np.hypot(*prim.twist[:2]) / abs(prim.omega))
