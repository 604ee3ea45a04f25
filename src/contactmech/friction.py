"""Friction cones: exact membership, polyhedral generators and facets, wrench cones (notes §2.2.3).

Every cone is written in contact-frame force coordinates (see :mod:`contactmech.contact`):

* ``frictionless``: ``{f_n >= 0}`` (a ray).
* ``hard``: ``{ |f_t| <= mu f_n }``, the Coulomb cone (planar: ``|f_t| <= mu f_n``).
* ``soft``: ``{ |f_t| / mu + |tau_n| / torsion <= f_n }``, the notes' linear coupling of
  tangential and torsional friction (pure torsion has capacity ``torsion * f_n``; with
  ``mu = 0`` the tangential force is zero).
* ``soft_elliptic``: ``{ f_t^2 / mu^2 + tau_n^2 / torsion^2 <= f_n^2 }``.

Each model is one object of :mod:`contactmech.cone_models` (the registry ``CONE_MODELS``);
the functions here dispatch to it.

Polyhedral approximations are *inscribed* (every generator lies on the exact cone), with
``edges`` generators in 3-D (notes: ``s_k = (1, mu cos(2 pi k / n_g), mu sin(2 pi k / n_g))``)
plus the two torsional generators ``(1, 0, 0, +-torsion)`` for soft contacts (soft elliptic:
rings of points on its ellipsoidal cross-section, see ``SoftElliptic``). In the plane
the two generators ``(1, +-mu)`` are exact. Facet matrices ``F`` satisfy ``F s >= 0`` for
every generator ``s``, each row is a unit vector, and each facet is tight on the
generators of its face.

>>> cone_generators(ContactModel.HARD, 0.5, dim=2)
array([[ 1. ,  1. ],
       [ 0.5, -0.5]])
>>> bool(in_cone(np.array([1.0, 0.4]), ContactModel.HARD, 0.5))
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from contactmech.cone_models import ContactModel, cone_model
from contactmech.tolerances import DEFAULT_TOLERANCES

if TYPE_CHECKING:
    from contactmech.contact import Contact

__all__ = [
    "DEFAULT_EDGES",
    "cone_facets",
    "cone_generators",
    "contact_cone_generators",
    "in_cone",
    "wrench_cone",
]

#: Default number of edges of a 3-D polyhedral friction cone.
DEFAULT_EDGES = 8


def cone_generators(
    model: ContactModel,
    mu: float,
    torsion: float = 0.0,
    dim: int = 3,
    edges: int = DEFAULT_EDGES,
) -> np.ndarray:
    """Generators of the inscribed polyhedral cone, one per column: shape ``(k, m)``.

    ``k`` is the number of force components (1, ``dim`` or 4); ``m`` is 1 (frictionless),
    2 (planar hard), ``edges`` (spatial hard), ``edges + 2`` (soft) or
    ``2 + edges (max(2, ceil(edges / 2)) - 1)`` (soft elliptic). Every generator has normal
    component 1, so generator weights add up to the normal force.

    >>> cone_generators(ContactModel.HARD, 1.0, edges=4).round(12) + 0.0
    array([[ 1.,  1.,  1.,  1.],
           [ 1.,  0., -1.,  0.],
           [ 0.,  1.,  0., -1.]])
    """
    return cone_model(model).generators(mu, torsion, dim, edges)


def cone_facets(
    model: ContactModel,
    mu: float,
    torsion: float = 0.0,
    dim: int = 3,
    edges: int = DEFAULT_EDGES,
) -> np.ndarray:
    """Facet matrix ``F`` of the polyhedral cone: ``F f >= 0`` iff ``f`` is in the cone.

    Rows are unit inward normals, shape ``(r, k)``. Planar hard:
    ``F = [[mu, 1], [mu, -1]] / sqrt(1 + mu^2)`` (notes §2.2.3, exact). Spatial hard: row ``j``
    is ``s_j x s_{j+1}`` normalised. Soft (both models): the facets of the convex hull of the
    generators' cross-section at ``f_n = 1``. Degenerate cones (``mu = 0``) are described by
    pairs of opposite rows (``f_t >= 0`` and ``-f_t >= 0``).

    >>> cone_facets(ContactModel.HARD, 1.0, dim=2).round(6)
    array([[ 0.707107,  0.707107],
           [ 0.707107, -0.707107]])
    """
    return cone_model(model).facets(mu, torsion, dim, edges)


def in_cone(
    f: np.ndarray,
    model: ContactModel,
    mu: float,
    torsion: float = 0.0,
    tol: float = DEFAULT_TOLERANCES.cone,
) -> bool:
    """Exact membership of a contact-frame force ``f`` (shape ``(k,)``) in the friction cone.

    The slack ``tol`` is relative to the size of ``f``.

    >>> in_cone(np.array([1.0, 0.3, 0.0, 0.2]), ContactModel.SOFT, 0.5, torsion=0.5)
    True
    >>> in_cone(np.array([1.0, 0.3, 0.0, 0.3]), ContactModel.SOFT, 0.5, torsion=0.5)
    False
    >>> in_cone(np.array([1.0, 0.3, 0.0, 0.3]), ContactModel.SOFT_ELLIPTIC, 0.5, torsion=0.5)
    True
    """
    f = np.asarray(f, dtype=float)
    slack = tol * max(1.0, float(np.linalg.norm(f)))
    return bool(cone_model(model).contains(f, mu, torsion, slack))


def contact_cone_generators(contact: Contact, edges: int = DEFAULT_EDGES) -> np.ndarray:
    """Generators of ``contact``'s polyhedral friction cone (contact frame), ``(k, m)``."""
    return cone_generators(contact.model, contact.mu, contact.torsion, contact.dim, edges)


def wrench_cone(
    contact: Contact, center: np.ndarray | None = None, edges: int = DEFAULT_EDGES
) -> np.ndarray:
    """Wrench-cone generators ``J S`` of one contact about ``center``: ``(3, m)`` or ``(6, m)``.

    >>> from contactmech import Contact
    >>> wrench_cone(Contact(point=[1.0, 0.0], normal=[-1.0, 0.0], mu=0.5))
    array([[-1. , -1. ],
           [-0.5,  0.5],
           [-0.5,  0.5]])
    """
    return contact.jacobian(center) @ contact_cone_generators(contact, edges)
