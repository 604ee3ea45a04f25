"""The number of polyhedral-cone edges is bounded (found by tests/cli/test_fuzz.py).

``friction_edges: 1000000000000000`` ended in a MemoryError and 1e8 hung; a soft elliptic cone
with 256 edges has 32,514 generators per contact and the LP asked for 70 GiB. Every path that
allocates generators (a grasp file, :class:`Grasp`, the ``edges`` arguments of the closure
tests and of :func:`~contactmech.friction.cone_generators`) checks ``edges`` first against
:data:`~contactmech.friction.MAX_EDGES` and :data:`~contactmech.friction.MAX_GENERATORS`.
"""

from __future__ import annotations

import ast
from importlib import resources

import numpy as np
import pytest

from contactmech import Contact, Grasp
from contactmech.cone_models import ContactModel
from contactmech.errors import InputError
from contactmech.files.grasp_file import grasps_from_data
from contactmech.friction import (
    MAX_EDGES,
    MAX_GENERATORS,
    check_edges,
    cone_facets,
    cone_generators,
    generator_count,
)
from contactmech.grasp.batch import force_closure_batch
from contactmech.grasp.closure import force_closure

TRIPOD = [
    {"point": [1, 0, 0], "normal": [-1, 0, 0]},
    {"point": [-0.5, 0.866, 0], "normal": [0.5, -0.866, 0]},
    {"point": [-0.5, -0.866, 0], "normal": [0.5, 0.866, 0]},
]


def _doc(edges: int, **contact: object) -> dict:
    contacts = [{**c, "mu": 0.3, **contact} for c in TRIPOD]
    return {"grasps": [{"name": "tripod", "friction_edges": edges, "contacts": contacts}]}


@pytest.mark.parametrize("model", list(ContactModel))
@pytest.mark.parametrize("edges", [3, 4, 5, 8, 17, 46])
def test_generator_count_is_the_number_of_columns(model, edges):
    """The count used to refuse a cone before building it is the count built."""
    for dim in (2, 3) if model in (ContactModel.FRICTIONLESS, ContactModel.HARD) else (3,):
        gens = cone_generators(model, 0.5, 0.1, dim, edges)
        assert gens.shape[1] == generator_count(model, dim, edges)


def test_friction_edges_in_a_file_is_bounded_by_name():
    assert grasps_from_data(_doc(MAX_EDGES))[0].friction_edges == MAX_EDGES
    for edges in (MAX_EDGES + 1, 10**8, 10**15):
        with pytest.raises(InputError, match="'friction_edges': must be <= 1024") as info:
            grasps_from_data(_doc(edges), source="g.yaml")
        assert "grasp 'tripod'" in str(info.value)


def test_soft_elliptic_cones_are_bounded_by_their_generators():
    """``2 + e (ceil(e/2) - 1)`` generators: 46 edges give 1,014 (accepted), 47 give 1,083."""
    soft = {"model": "soft_elliptic", "torsion": 0.05}
    assert generator_count(ContactModel.SOFT_ELLIPTIC, 3, 46) <= MAX_GENERATORS
    assert grasps_from_data(_doc(46, **soft))[0].friction_edges == 46
    with pytest.raises(InputError, match=r"'friction_edges'.*use at most 46 edges"):
        grasps_from_data(_doc(47, **soft))
    assert grasps_from_data(_doc(MAX_EDGES, model="soft", torsion=0.05))  # edges + 2


def test_the_python_edges_arguments_are_bounded_by_name():
    contacts = [Contact(c["point"], c["normal"], mu=0.3) for c in TRIPOD]
    with pytest.raises(InputError, match="'friction_edges'"):
        Grasp(contacts, friction_edges=10**15)
    with pytest.raises(InputError, match="'edges'"):
        force_closure(Grasp(contacts), edges=10**8)
    points = np.array([[c["point"] for c in TRIPOD]], dtype=float)
    normals = np.array([[c["normal"] for c in TRIPOD]], dtype=float)
    with pytest.raises(InputError, match="'edges'"):
        force_closure_batch(points, normals, 0.3, edges=MAX_EDGES + 1)
    for build in (cone_generators, cone_facets):
        with pytest.raises(InputError, match="'edges'"):
            build(ContactModel.HARD, 0.3, 0.0, 3, 10**15)
    with pytest.raises(InputError, match="'edges'"):
        cone_generators(ContactModel.SOFT_ELLIPTIC, 0.3, 0.1, 3, 256)
    for bad in (2, 8.0, True, "8"):
        with pytest.raises(InputError, match="'edges'"):
            check_edges(bad)


def test_the_core_never_imports_the_command_line():
    """Layering: the progress bar lives in ``contactmech.progress``; no module outside
    ``contactmech.cli`` imports ``contactmech.cli`` (the CLI keeps re-exporting it), but
    ``python -m contactmech`` (``contactmech/__main__.py``)."""
    from contactmech.cli._common import Progress as FromCli
    from contactmech.progress import Progress

    assert FromCli is Progress
    root = resources.files("contactmech")
    offenders = []
    stack = [root]
    while stack:
        folder = stack.pop()
        for entry in folder.iterdir():
            if entry.is_dir() and entry.name not in ("cli", "__pycache__"):
                stack.append(entry)
            elif entry.name.endswith(".py") and (folder, entry.name) != (root, "__main__.py"):
                tree = ast.parse(entry.read_text(encoding="utf-8"))
                for node in ast.walk(tree):
                    names = []
                    if isinstance(node, ast.ImportFrom) and node.module:
                        names = [node.module]
                    elif isinstance(node, ast.Import):
                        names = [a.name for a in node.names]
                    if any(
                        n == "contactmech.cli" or n.startswith("contactmech.cli.") for n in names
                    ):
                        offenders.append(f"{entry.name}: {names}")
    assert not offenders, offenders
