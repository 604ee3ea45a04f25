"""Contacts, contact frames and contact Jacobians (notes §2.1).

Conventions
-----------
* A contact's ``normal`` points *into* the body it acts on: the direction in which the
  contact can push that body.
* Contact frame, planar: columns ``(n, t)`` with ``t = z x n = (-n_y, n_x)``, so the frame is
  right-handed. Spatial: ``(n, t1, t2)`` right-handed, tangents from
  :func:`contactmech.spatial.spatial_tangents` unless the contact gives its own ``tangent``.
* Contact-frame force components, in this order (the columns of the contact Jacobian):

  =================  ==============  ==============================
  model              planar          spatial
  =================  ==============  ==============================
  ``frictionless``   ``(f_n,)``      ``(f_n,)``
  ``hard``           ``(f_n, f_t)``  ``(f_n, f_t1, f_t2)``
  ``soft``           --              ``(f_n, f_t1, f_t2, tau_n)``
  ``soft_elliptic``  --              ``(f_n, f_t1, f_t2, tau_n)``
  =================  ==============  ==============================

  Each model's components, parameters and cones are one object of
  :mod:`contactmech.cone_models`.

  (the notes print the tangent column first; see the errata -- we keep the normal first.)

Contact Jacobian
----------------
For a contact at ``p`` and a reference point ``c`` (``r = p - c``), a unit force along a
frame axis ``a`` produces the object wrench ``(a, r x a)``; a unit torsional moment about
``n`` produces ``(0, n)``. Stacking these columns gives ``J`` (planar ``3 x k``, spatial
``6 x k``) with ``w = J f_c``. Its transpose maps the object twist about ``c`` to the
velocity of the object's material point at the contact in the contact frame (and, for soft
contacts, the spin about ``n``): ``v_c = J^T v``. Power is preserved: ``w^T v = f_c^T v_c``.

Dimension: :func:`contact_frame` and :func:`jacobian_from_frame` take planar and spatial
contacts alike, and the cones of :mod:`contactmech.cone_models` take ``dim``; the planar
step (:mod:`contactmech.dynamics.stewart_trinkle`) reads its rows off them, and a 3-D step
is meant to read its normal and friction rows off the same two functions.

>>> c = Contact(point=[1.0, 0.0], normal=[-1.0, 0.0], mu=0.5)
>>> c.jacobian()
array([[-1.,  0.],
       [ 0., -1.],
       [ 0., -1.]])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contactmech.cone_models import ContactModel, cone_model
from contactmech.errors import InputError
from contactmech.spatial import cross2, perp, spatial_tangents
from contactmech.tolerances import DEFAULT_TOLERANCES
from contactmech.validation import finite_array, vector

__all__ = [
    "Contact",
    "ContactModel",
    "contact_frame",
    "force_components",
    "jacobian_from_frame",
    "planar_jacobian",
]


def force_components(model: ContactModel, dim: int) -> int:
    """Number of contact-frame force components of ``model`` in ``dim`` dimensions.

    >>> force_components(ContactModel.SOFT, 3), force_components(ContactModel.HARD, 2)
    (4, 2)
    """
    return cone_model(model).components(dim)


def contact_frame(normal: np.ndarray, tangent: np.ndarray | None = None) -> np.ndarray:
    """Contact frame with columns ``(n, t)`` (planar) or ``(n, t1, t2)`` (spatial).

    ``normal`` must be a unit vector of shape ``(2,)`` or ``(3,)``; ``tangent`` (spatial only)
    a unit vector orthogonal to it. Returns a rotation matrix of shape ``(d, d)``.

    >>> contact_frame(np.array([0.0, 1.0]))
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    n = np.asarray(normal, dtype=float)
    if n.shape == (2,):
        return np.column_stack([n, perp(n)])
    if tangent is None:
        t1, t2 = spatial_tangents(n)
    else:
        t1 = np.asarray(tangent, dtype=float)
        t2 = np.cross(n, t1)
    return np.column_stack([n, t1, t2])


def jacobian_from_frame(r: np.ndarray, frame: np.ndarray, model: ContactModel) -> np.ndarray:
    """Contact Jacobian from the lever arm ``r = p - c`` and the contact ``frame``.

    Pure kernel, no validation. ``r``: ``(d,)``; ``frame``: ``(d, d)`` from
    :func:`contact_frame`. Returns ``(3, k)`` planar or ``(6, k)`` spatial, ``k`` from
    :func:`force_components`.
    """
    dim = r.shape[0]
    spec = cone_model(model)
    axes = frame[:, : 1 + spec.tangential(dim)]
    if dim == 2:
        return np.vstack([axes, cross2(r, axes.T)[None, :]]) + 0.0
    moments = np.cross(r, axes.T).T
    if spec.torsional:  # a unit torsional moment about n: wrench (0, n)
        axes = np.hstack([axes, np.zeros((3, 1))])
        moments = np.hstack([moments, frame[:, :1]])
    return np.vstack([axes, moments]) + 0.0


def planar_jacobian(point: np.ndarray, normal: np.ndarray, center: np.ndarray) -> np.ndarray:
    """Planar hard-contact Jacobian ``J`` (3 x 2), columns ``(n, t)``, about ``center``.

    ``J = [[n_x, -n_y], [n_y, n_x], [r x n, r x t]]`` with ``r = point - center`` and
    ``t = (-n_y, n_x)`` (notes §2.1, with the errata's column order fixed to normal first).

    >>> planar_jacobian(np.array([0.0, 1.0]), np.array([0.0, -1.0]), np.zeros(2))
    array([[ 0.,  1.],
           [-1.,  0.],
           [ 0., -1.]])
    """
    r = np.asarray(point, dtype=float) - np.asarray(center, dtype=float)
    return jacobian_from_frame(r, contact_frame(np.asarray(normal, dtype=float)), ContactModel.HARD)


def _vector(value: Any, name: str, where: str, dim: int | None = None) -> np.ndarray:
    """A finite vector of 2 or 3 entries (``dim`` of them if given), via the validators."""
    if dim is not None:
        return vector(value, name, dim, where).copy()
    arr = finite_array(value, name, where, shape=(None,)).copy()
    if arr.shape not in ((2,), (3,)):
        raise InputError(name, value, "must have 2 (planar) or 3 (spatial) entries", where)
    return arr


@dataclass(frozen=True, eq=False)
class Contact:
    """A point contact on an object.

    Parameters
    ----------
    point:
        Contact location, shape ``(2,)`` or ``(3,)``.
    normal:
        Direction into the object, same shape. Any nonzero normal is normalised (its length
        before normalisation is kept in ``normal_length``); a zero normal is an error.
    mu:
        Coulomb coefficient, ``>= 0`` (ignored for ``frictionless``).
    model:
        ``"frictionless"``, ``"hard"`` (default), ``"soft"`` or ``"soft_elliptic"`` (both
        spatial only).
    torsion:
        Soft contacts: torsional capacity is ``torsion * f_n`` (a length, like MuJoCo's
        torsional coefficient); must be ``> 0`` for ``soft`` and ``soft_elliptic``, and
        ``0`` (not given) for the others: a torsion on a hard contact is an error.
    tangent:
        Spatial only, optional: the first tangent ``t1`` (projected orthogonal to ``n`` and
        normalised). Rotating it with the grasp makes polyhedral cones rotate too.
    where:
        Location used in error messages (e.g. ``"grasp 'pinch', contact 1"``).

    >>> Contact(point=[0, 0, 1], normal=[0, 0, -2], mu=0.5).normal
    array([ 0.,  0., -1.])
    >>> Contact(point=[0, 0], normal=[0, 0], mu=0.5)
    Traceback (most recent call last):
    ...
    contactmech.errors.InputError: field 'normal': must be nonzero (got [0, 0])
    >>> Contact(point=[0, 0, 1], normal=[0, 0, -1], mu=0.5, torsion=0.01)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    contactmech.errors.InputError: field 'torsion': is only for soft and ... contacts: ...
    """

    point: np.ndarray
    normal: np.ndarray
    mu: float = 0.0
    model: ContactModel = ContactModel.HARD
    torsion: float = 0.0
    tangent: np.ndarray | None = None
    where: str = field(default="", repr=False)
    normal_length: float = field(default=1.0, init=False, repr=False)

    def __post_init__(self) -> None:
        where = self.where
        point = _vector(self.point, "point", where)
        normal = _vector(self.normal, "normal", where, dim=point.shape[0])
        length = float(np.linalg.norm(normal))
        if length <= DEFAULT_TOLERANCES.zero_length:
            raise InputError("normal", self.normal, "must be nonzero", where)
        normal = normal / length
        model = ContactModel.parse(self.model, where)
        mu, torsion = cone_model(model).validate(self.mu, self.torsion, point.shape[0], where)
        tangent = None
        if self.tangent is not None:
            if point.shape == (2,):
                raise InputError("tangent", self.tangent, "is for spatial contacts only", where)
            t = _vector(self.tangent, "tangent", where, dim=3)
            t = t - normal * float(t @ normal)
            t_len = float(np.linalg.norm(t))
            if t_len <= 1e-9 * max(1.0, float(np.linalg.norm(self.tangent))):
                raise InputError(
                    "tangent", self.tangent, "must not be parallel to the normal", where
                )
            tangent = t / t_len
        object.__setattr__(self, "point", point)
        object.__setattr__(self, "normal", normal)
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "torsion", torsion)
        object.__setattr__(self, "tangent", tangent)
        object.__setattr__(self, "normal_length", length)
        point.setflags(write=False)
        normal.setflags(write=False)

    @property
    def dim(self) -> int:
        """2 for a planar contact, 3 for a spatial one."""
        return int(self.point.shape[0])

    @property
    def num_components(self) -> int:
        """Number of contact-frame force components (columns of the Jacobian)."""
        return force_components(self.model, self.dim)

    def frame(self) -> np.ndarray:
        """Contact frame, columns ``(n, t)`` or ``(n, t1, t2)``; shape ``(d, d)``."""
        return contact_frame(self.normal, self.tangent)

    def jacobian(self, center: Any = None) -> np.ndarray:
        """Contact Jacobian about ``center`` (default origin): ``(3, k)`` or ``(6, k)``."""
        c = np.zeros(self.dim) if center is None else np.asarray(center, dtype=float)
        return jacobian_from_frame(self.point - c, self.frame(), self.model)

    def contact_velocity(self, twist: Any, center: Any = None) -> np.ndarray:
        """Contact-frame velocity ``J^T v`` of the object point at the contact, shape ``(k,)``.

        ``twist``: planar ``(v_x, v_y, omega)`` or spatial ``(v, omega)`` about ``center``.
        """
        return self.jacobian(center).T @ np.asarray(twist, dtype=float)

    def moved(self, rotation: np.ndarray, translation: np.ndarray) -> Contact:
        """The same contact after the rigid motion ``x -> R x + p`` (tangent rotates too)."""
        rot = np.asarray(rotation, dtype=float)
        tangent = None
        if self.dim == 3:
            tangent = rot @ self.frame()[:, 1]
        return Contact(
            point=rot @ self.point + np.asarray(translation, dtype=float),
            normal=rot @ self.normal,
            mu=self.mu,
            model=self.model,
            torsion=self.torsion,
            tangent=tangent,
            where=self.where,
        )
