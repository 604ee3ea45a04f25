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

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.cone_models import ContactModel, cone_model
from contactmech.errors import InputError
from contactmech.tolerances import DEFAULT_TOLERANCES

if TYPE_CHECKING:
    from contactmech.contact import Contact

__all__ = [
    "DEFAULT_EDGES",
    "MAX_EDGES",
    "MAX_GENERATORS",
    "check_edges",
    "cone_facets",
    "cone_generators",
    "contact_cone_generators",
    "generator_count",
    "in_cone",
    "wrench_cone",
]

#: Default number of edges of a 3-D polyhedral friction cone.
DEFAULT_EDGES = 8
#: Largest number of edges of a 3-D polyhedral cone. A 1024-gon inscribed in the circular
#: cone reaches ``cos(pi / 1024) = 1 - 4.7e-6`` of its radius; more edges buy nothing and
#: make the grasp LPs (one column per generator) take minutes and gigabytes.
MAX_EDGES = 1024
#: Largest number of generators of one contact's polyhedral cone: hard and linear soft
#: cones stay below it up to :data:`MAX_EDGES`; the soft elliptic cone, whose count grows
#: like ``edges² / 2``, exceeds it from 47 edges.
MAX_GENERATORS = MAX_EDGES + 2


def generator_count(model: ContactModel | str, dim: int, edges: int) -> int:
    """Number of generators (columns) of :func:`cone_generators`, without building them
    (:meth:`~contactmech.cone_models.ConeModel.generator_count` of the model's object; a model
    without one is an :class:`InputError`).

    >>> [generator_count(m, 3, 8) for m in ContactModel]
    [1, 8, 10, 26]
    """
    return cone_model(model).generator_count(dim, edges)


def check_edges(
    edges: Any,
    models: Iterable[ContactModel] = (ContactModel.HARD,),
    dim: int = 3,
    field: str = "edges",
    where: str = "",
) -> int:
    """``edges`` as an int in ``[3, MAX_EDGES]`` whose cones for ``models`` in ``dim``-D have
    at most :data:`MAX_GENERATORS` generators each; :class:`InputError` naming ``field``.

    >>> check_edges(16)
    16
    >>> check_edges(10**15)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    contactmech.errors.InputError: field 'edges': must be <= 1024 (polyhedral cone edges) ...
    """
    if isinstance(edges, bool) or not isinstance(edges, int | np.integer):
        raise InputError(field, edges, "must be an integer >= 3", where)
    if edges < 3:
        raise InputError(field, edges, "must be >= 3", where)
    if edges > MAX_EDGES:
        raise InputError(field, edges, f"must be <= {MAX_EDGES} (polyhedral cone edges)", where)
    for model in models:
        count = generator_count(model, dim, int(edges))
        if count > MAX_GENERATORS:
            raise InputError(
                field,
                edges,
                f"gives {count} generators per {model.value} cone, more than "
                f"{MAX_GENERATORS}; use at most {_largest_edges(model, dim)} edges",
                where,
            )
    return int(edges)


def _largest_edges(model: ContactModel, dim: int) -> int:
    """The largest ``edges`` whose cone has at most :data:`MAX_GENERATORS` generators."""
    n = MAX_EDGES
    while n > 3 and generator_count(model, dim, n) > MAX_GENERATORS:
        n -= 1
    return n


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
    ``2 + edges (max(2, ceil(edges / 2)) - 1)`` (soft elliptic; :func:`generator_count`).
    Every generator has normal component 1, so generator weights add up to the normal force.
    ``edges`` is checked by :func:`check_edges` (at most :data:`MAX_EDGES`, and
    :data:`MAX_GENERATORS` generators) before anything is allocated.

    >>> cone_generators(ContactModel.HARD, 1.0, edges=4).round(12) + 0.0
    array([[ 1.,  1.,  1.,  1.],
           [ 1.,  0., -1.,  0.],
           [ 0.,  1.,  0., -1.]])
    """
    check_edges(edges, (model,), dim)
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
    check_edges(edges, (model,), dim)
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
