"""The shape table ``dynamics.bodies.SHAPES`` is the one list of shape types: every place that
dispatches on a shape (placement, narrow phase, compiled kinds, scene-file readers, drawers)
covers exactly its rows, so a new type that is missing somewhere fails here instead of
being misdrawn or mis-collided. (The compiled narrow-phase dispatch is checked against
``NARROW_PHASE`` in ``test_narrow_phase_kernels.py``.)
"""

from __future__ import annotations

import itertools

import numpy as np

from contactmech.dynamics.bodies import SHAPES, Body, Shape, ShapeType, StaticGeometry
from contactmech.dynamics.collision import NARROW_PHASE, PLACE, PLACERS, place
from contactmech.dynamics.collision_kernels import KIND_OF
from contactmech.dynamics.detection_kernels import pack_geometry
from contactmech.files import scene_file
from contactmech.viz.trajectory import GEOMETRY_OUTLINES, OUTLINES

SAMPLES = {
    ShapeType.CIRCLE: Shape.circle(0.05),
    ShapeType.BOX: Shape.box(0.2, 0.1),
    ShapeType.POLYGON: Shape.polygon([[0.0, 0.0], [0.12, 0.0], [0.03, 0.09]]),
}


def test_every_shape_type_has_one_row_and_every_dispatcher_covers_the_table() -> None:
    assert set(SHAPES) == set(ShapeType)
    bodies = {t for t, row in SHAPES.items() if row.body}
    statics = {t for t, row in SHAPES.items() if row.static}
    geometries = {row.geometry for row in SHAPES.values()}
    body_geometries = {SHAPES[t].geometry for t in bodies}
    static_geometries = {SHAPES[t].geometry for t in statics}
    assert set(SAMPLES) == bodies and set(PLACE) == bodies
    assert set(PLACERS) == body_geometries and set(OUTLINES) == bodies
    assert set(GEOMETRY_OUTLINES) == body_geometries
    assert set(KIND_OF) == geometries
    assert set(scene_file._SHAPES) == {t.value for t in bodies}
    pairs = set(itertools.product(body_geometries, body_geometries | static_geometries))
    assert set(NARROW_PHASE) == pairs


def test_placement_and_packing_follow_the_geometry_column() -> None:
    """A body is placed as its row's geometry and packed with that geometry's compiled kind."""
    bodies = [Body(t.value, shape, 1.0) for t, shape in SAMPLES.items()]
    packed = pack_geometry(bodies, [StaticGeometry.halfplane([0, 0], [0, 1])])
    for i, (t, shape) in enumerate(SAMPLES.items()):
        assert place(shape, np.zeros(3)).type is SHAPES[t].geometry
        assert packed.body_i[i, 0] == KIND_OF[SHAPES[t].geometry]
    assert packed.static_i[0, 0] == KIND_OF[SHAPES[ShapeType.HALFPLANE].geometry]
