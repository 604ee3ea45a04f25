"""The :class:`Grasp`: contacts on one object, a reference point and a cone resolution."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.friction import DEFAULT_EDGES, check_edges
from contactmech.validation import vector

__all__ = ["Grasp", "cone_edges"]


def cone_edges(value: Any, field: str = "edges", where: str = "") -> int:
    """A number of polyhedral-cone edges: an ``int`` in ``[3, MAX_EDGES]`` (not a float such
    as ``4.0``); :func:`~contactmech.friction.check_edges`."""
    return check_edges(value, field=field, where=where)


@dataclass(frozen=True, eq=False)
class Grasp:
    """A grasp: ``N >= 1`` contacts on an object, all planar or all spatial.

    Parameters
    ----------
    contacts:
        The contacts (normals into the object).
    center:
        Reference point for torques, shape ``(d,)``; default the origin.
    friction_edges:
        Edges of the polyhedral friction cones in 3-D (default 8, at most
        :data:`~contactmech.friction.MAX_EDGES` and
        :data:`~contactmech.friction.MAX_GENERATORS` generators per cone; ignored in the
        plane, where the two-edge cone is exact).
    name:
        Used in reports and error messages.

    >>> g = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> g.dim, g.wrench_dim, g.num_contacts
    (2, 3, 2)
    """

    contacts: tuple[Contact, ...]
    center: np.ndarray | None = None
    friction_edges: int = DEFAULT_EDGES
    name: str = "grasp"
    where: str = field(default="", repr=False)

    def __post_init__(self) -> None:
        where = self.where or f"grasp '{self.name}'"
        contacts = tuple(self.contacts)
        if not contacts:
            raise InputError("contacts", [], "needs at least one contact", where)
        for i, c in enumerate(contacts):
            if not isinstance(c, Contact):
                raise InputError(f"contacts[{i}]", c, "must be a Contact", where)
        dim = contacts[0].dim
        for i, c in enumerate(contacts):
            if c.dim != dim:
                raise InputError(
                    "point",
                    c.point,
                    f"contact {i} is {c.dim}-D but contact 0 is {dim}-D (do not mix planar "
                    "and spatial contacts)",
                    where,
                )
        center = (
            np.zeros(dim)
            if self.center is None
            else vector(self.center, "center", dim, where).copy()
        )
        models = tuple(dict.fromkeys(c.model for c in contacts))
        edges = check_edges(self.friction_edges, models, dim, "friction_edges", where)
        center.setflags(write=False)
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "friction_edges", int(edges))

    @property
    def dim(self) -> int:
        """2 (planar) or 3 (spatial)."""
        return self.contacts[0].dim

    @property
    def wrench_dim(self) -> int:
        """3 (planar wrench ``(f_x, f_y, tau)``) or 6 (spatial ``(f, tau)``)."""
        return 3 if self.dim == 2 else 6

    @property
    def num_contacts(self) -> int:
        return len(self.contacts)

    @property
    def points(self) -> np.ndarray:
        """Contact points, shape ``(N, d)``."""
        return np.array([c.point for c in self.contacts])

    @property
    def normals(self) -> np.ndarray:
        """Unit contact normals (into the object), shape ``(N, d)``."""
        return np.array([c.normal for c in self.contacts])

    def characteristic_length(self) -> float:
        """Largest distance from the reference point to a contact (1 if all coincide).

        Torque rows are divided by it in rank tests and LPs so that verdicts do not depend
        on the unit of length.
        """
        assert self.center is not None
        lengths = np.linalg.norm(self.points - self.center, axis=1)
        longest = float(lengths.max())
        return longest if longest > 0 else 1.0

    def with_contacts(self, contacts: Sequence[Contact], **changes: Any) -> Grasp:
        """A copy with other contacts (and optionally other fields, e.g. ``center=``)."""
        return dataclasses.replace(self, contacts=tuple(contacts), **changes)
