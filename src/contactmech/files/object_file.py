"""Grasp-object files (YAML or JSON): the object ``contactmech plan-grasp`` grasps.

```yaml
problem: grasp                 # optional: lets `contactmech plan` read the file
name: l_shape                  # optional, default the shape
shape: polygon                 # polygon, box or disk
vertices: [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]]
# shape: box                   # the rectangle [-w/2, w/2] x [-h/2, h/2]
# size: [0.1, 0.06]
# shape: disk
# radius: 0.04
# center: [0, 0]               # optional, default the origin
# shape: box                   # a solid box: size with three entries, centred
# size: [0.1, 0.06, 0.04]
# shape: sphere                # radius; centred on the origin
# shape: cylinder              # radius and height, axis z, centred
# shape: mug                   # a cup mesh made in code: radius (0.04), height (0.1), wall
#                              # (0.005), all optional; handle: true adds a handle on +x
# shape: mesh                  # path: an STL, OBJ or PLY file, relative to this file
```

Lengths are in metres, in the object frame (polygon, 2-entry box and disk are planar; 3-entry
box, sphere and cylinder are solids, :mod:`contactmech.grasp.solids`); polygons may be
convex or not, in either orientation, but must be simple (no crossing edges). Unknown keys,
missing keys, NaN and non-positive sizes are :class:`~contactmech.errors.InputError` s
naming the field.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from contactmech.grasp.mesh import MeshSolid
from contactmech.grasp.object_spec import SHAPES, load_object, parse_object
from contactmech.grasp.objects import GraspObject
from contactmech.grasp.solids import Solid

__all__ = ["SHAPES", "GraspPlanProblem", "load_object", "parse_object", "read_problem"]


@dataclass(frozen=True)
class GraspPlanProblem:
    """A plan file with ``problem: grasp``: the object to grasp (the file's other keys are an
    object file's) and its ``name``."""

    object: GraspObject | Solid | MeshSolid
    name: str
    problem: ClassVar[str] = "grasp"


def read_problem(data: Any, source: str) -> GraspPlanProblem:
    """Read a ``problem: grasp`` plan file (the plan_file reader protocol): a grasp-object
    document with ``problem: grasp``; a mesh ``path`` is relative to the file's folder.

    >>> read_problem({"problem": "grasp", "shape": "disk", "radius": 0.04}, "d.yaml").name
    'disk'
    """
    obj = parse_object(data, source, Path(source).parent)
    return GraspPlanProblem(obj, obj.name)
