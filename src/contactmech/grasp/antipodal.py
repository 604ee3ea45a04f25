"""Antipodal test for two contacts (notes §2.2.4).

Two contacts are antipodal when the line between them lies strictly inside both friction
cones: with ``u = (p_2 - p_1) / |p_2 - p_1|``, ``u`` is inside the cone at contact 1 and
``-u`` inside the cone at contact 2 (normals point into the object). "Strictly" keeps the test
consistent with force closure, which needs an internal force in the cones' interior: a line on
the cone boundary is not antipodal. For frictionless contacts (a ray, no interior) the line
must lie along both normals, within the cone tolerance. Only the tangential friction ``mu``
matters; torsion plays no part.

>>> from contactmech import Contact
>>> is_antipodal(Contact([-1, 0], [1, 0], mu=0.1), Contact([1, 0.15], [-1, 0], mu=0.1))
True
>>> is_antipodal(Contact([-1, 0], [1, 0], mu=0.1), Contact([1, 0.25], [-1, 0], mu=0.1))
False
"""

from __future__ import annotations

import numpy as np

from contactmech.cone_models import cone_model
from contactmech.contact import Contact
from contactmech.errors import InputError
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["antipodal_margin", "is_antipodal"]


def _contact_margins(c1: Contact, c2: Contact) -> tuple[float, float] | None:
    """``mu_i cos(a_i) - sin(a_i)`` for both contacts, or ``None`` if the points coincide."""
    if c1.dim != c2.dim:
        raise InputError("point", c2.point.tolist(), "both contacts must be planar or both spatial")
    chord = c2.point - c1.point
    top = float(np.abs(chord).max())
    scale = float(np.abs(np.concatenate([c1.point, c2.point])).max())
    if top == 0.0 or top <= DEFAULT_TOLERANCES.zero_length * scale:  # relative: any unit
        return None
    u = chord / top
    u = u / np.linalg.norm(u)
    margins = []
    for contact, direction in ((c1, u), (c2, -u)):
        cos_a = float(direction @ contact.normal)
        sin_a = float(np.linalg.norm(direction - cos_a * contact.normal))
        margins.append(_mu(contact) * cos_a - sin_a if cos_a > 0 else -1.0 - sin_a)
    return margins[0], margins[1]


def _mu(contact: Contact) -> float:
    return contact.mu if cone_model(contact.model).friction else 0.0


def antipodal_margin(c1: Contact, c2: Contact) -> float:
    """``min_i (mu_i cos(a_i) - sin(a_i))``: positive iff the pair is strictly antipodal.

    ``a_i`` is the angle between the line and normal ``i`` (a frictionless contact counts as
    ``mu = 0``). Coincident points have no line between them: the margin is ``-inf``.
    """
    margins = _contact_margins(c1, c2)
    return -np.inf if margins is None else min(margins)


def is_antipodal(c1: Contact, c2: Contact, tolerances: Tolerances = DEFAULT_TOLERANCES) -> bool:
    """True iff the segment between the contacts lies strictly inside both friction cones.

    Each contact needs the line strictly inside its cone (margin above ``tolerances.cone``);
    a contact with ``mu <= tolerances.friction`` (or frictionless) has a cone without
    interior, so the pair is not antipodal. Coincident points are never antipodal.

    >>> from contactmech import Contact
    >>> is_antipodal(Contact([-1, 0], [1, 0], mu=1.0), Contact([1, 0], [-1, 0], mu=0.0))
    False
    """
    margins = _contact_margins(c1, c2)
    if margins is None:
        return False
    for contact, margin in zip((c1, c2), margins):
        if _mu(contact) <= tolerances.friction or margin <= tolerances.cone:
            return False
    return True
