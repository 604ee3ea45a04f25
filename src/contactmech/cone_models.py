"""Friction-cone models as one table: one object per :class:`ContactModel` (notes §2.2.3).

Each model is one :class:`ConeModel` object that knows everything the rest of the library
asks of a contact model: its contact-frame force components, the validation of its
parameters (``mu``, ``torsion``), the generators and facets of its inscribed polyhedral
cone, exact membership, and the conic constraints of its exact cone for the
second-order-cone program of the exact force-closure test, how many generators its
polyhedral cone has, and its code in the compiled batch kernels (if it has one).
:data:`CONE_MODELS` maps every :class:`ContactModel` to its object; adding a model means one
class here and one row there, and nothing else branches on the model (``friction``,
``grasp/batch.py``, ``quality_batch.py`` and ``robust.py`` ask the object). Dimension:
every method takes ``dim`` (2 or 3), so a 3-D step reads the same cones as the grasp code.

Force components (in this order, the columns of the contact Jacobian):
``f_n``, then the tangential forces if the model has friction (``f_t`` planar, ``f_t1, f_t2``
spatial), then ``tau_n`` if the model transmits a torsional moment.

Models:

* ``frictionless``: ``{f_n >= 0}`` (a ray).
* ``hard``: ``|f_t| <= mu f_n``, the Coulomb cone.
* ``soft``: ``|f_t| / mu + |tau_n| / torsion <= f_n``, the notes' linear coupling of
  tangential and torsional friction.
* ``soft_elliptic``: ``f_t^2 / mu^2 + tau_n^2 / torsion^2 <= f_n^2``, the elliptic
  approximation of the soft-finger limit surface (Howe & Cutkosky 1996, "Practical
  force-motion models for sliding manipulation"; the soft-finger model of Prattichizzo &
  Trinkle's "Grasping" chapter, Springer Handbook of Robotics, with eccentricity
  ``torsion``). It contains the linear cone.

``torsion`` is a length (torsional capacity ``torsion * f_n``, as MuJoCo's torsional
coefficient). A degenerate coefficient (``mu = 0`` or ``torsion = 0``) removes the matching
components from the cone: each model handles it explicitly.

>>> cone_model(ContactModel.SOFT).components(3), cone_model("hard").components(2)
(4, 2)
"""

from __future__ import annotations

import abc
import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from contactmech.errors import InputError
from contactmech.validation import nonnegative_float

__all__ = [
    "CONE_MODELS",
    "ConeModel",
    "ConicBlock",
    "ContactModel",
    "batch_models",
    "cone_model",
]


class ContactModel(enum.Enum):
    """Point-contact friction models (notes §2.2.3); each has one :class:`ConeModel`."""

    FRICTIONLESS = "frictionless"
    HARD = "hard"
    SOFT = "soft"
    SOFT_ELLIPTIC = "soft_elliptic"

    @classmethod
    def parse(cls, value: ContactModel | str, where: str = "") -> ContactModel:
        """Accept an enum member or its name (``"hard"``), else raise :class:`InputError`."""
        if isinstance(value, ContactModel):
            return value
        try:
            return cls(str(value).lower())
        except ValueError:
            names = ", ".join(m.value for m in cls)
            raise InputError(
                "model", value, f"unknown contact model (use {names})", where
            ) from None


@dataclass(frozen=True)
class ConicBlock:
    """The exact cone of one contact as conic constraints on ``z = (g, a)``.

    ``g`` (``(k,)``) are the contact's force components with the margin taken off the
    normal one (``g = f - d e_n``), ``a`` (``(aux,)``) auxiliary variables of the model.
    ``zero``: rows ``M z = 0``; ``nonneg``: rows ``M z >= 0``; each of ``socs``: ``M z`` in
    the second-order cone ``{(t, x): t >= |x|}``. Every matrix has ``k + aux`` columns.
    """

    aux: int
    zero: np.ndarray
    nonneg: np.ndarray
    socs: tuple[np.ndarray, ...] = ()


def _rows(rows: list[list[float]], width: int) -> np.ndarray:
    return np.array(rows, dtype=float).reshape(len(rows), width)


class ConeModel(abc.ABC):
    """One contact model: components, parameters, polyhedral and exact cones.

    Class attributes say which components the model has: ``friction`` (tangential forces,
    coefficient ``mu``), ``torsional`` (a torsional moment ``tau_n``, coefficient
    ``torsion > 0`` required), ``spatial_only``; ``batch_code`` is the model's code in the
    compiled batch kernels of ``grasp/batch_kernels.py`` (``None``: the batch paths do not
    take it, the per-grasp functions do).
    """

    model: ClassVar[ContactModel]
    friction: ClassVar[bool] = True
    torsional: ClassVar[bool] = False
    spatial_only: ClassVar[bool] = False
    batch_code: ClassVar[int | None] = None

    def tangential(self, dim: int) -> int:
        """Number of tangential force components (0, 1 or 2)."""
        return dim - 1 if self.friction else 0

    def components(self, dim: int) -> int:
        """Number of contact-frame force components ``k`` in ``dim`` dimensions."""
        return 1 + self.tangential(dim) + int(self.torsional)

    def validate(self, mu: Any, torsion: Any, dim: int, where: str = "") -> tuple[float, float]:
        """Checked ``(mu, torsion)`` for a ``dim``-D contact, else :class:`InputError`.

        ``mu >= 0`` always (ignored without friction); ``torsion > 0`` for torsional
        models and ``0`` (not given) for the others.
        """
        name = self.model.value
        mu_value = nonnegative_float(mu, "mu", where)
        if self.spatial_only and dim != 3:
            raise InputError(
                "model", name, f"{name} contacts are spatial only (use 3-D vectors)", where
            )
        torsion_value = nonnegative_float(torsion, "torsion", where)
        if self.torsional and torsion_value <= 0.0:
            raise InputError("torsion", torsion, f"must be > 0 for a {name} contact", where)
        if not self.torsional and torsion_value != 0.0:
            raise self.torsion_error(torsion, where)
        return mu_value, torsion_value

    def torsion_error(self, torsion: Any, where: str = "") -> InputError:
        """The error for a ``torsion`` given to a model without torsional friction."""
        soft = " and ".join(m.value for m, c in CONE_MODELS.items() if c.torsional)
        return InputError(
            "torsion",
            torsion,
            f"is only for {soft} contacts: a {self.model.value} contact has none",
            where,
        )

    @abc.abstractmethod
    def generator_count(self, dim: int, edges: int) -> int:
        """Number of columns of :meth:`generators` (without building them)."""

    @abc.abstractmethod
    def generators(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        """Inscribed polyhedral cone, one generator per column, ``(k, m)``, each ``f_n = 1``."""

    @abc.abstractmethod
    def facets(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        """Unit inward facet normals ``F`` (``(r, k)``): ``F f >= 0`` iff ``f`` in the cone."""

    @abc.abstractmethod
    def contains(self, f: np.ndarray, mu: float, torsion: float, slack: float) -> bool:
        """Exact membership of ``f`` (``(k,)``), boundary widened by ``slack`` (absolute)."""

    @abc.abstractmethod
    def conic_block(self, mu: float, torsion: float, dim: int) -> ConicBlock:
        """The exact cone as conic constraints (see :class:`ConicBlock`)."""


def _ring(mu: float, edges: int) -> np.ndarray:
    """``(1, mu cos(2 pi j / edges), mu sin(2 pi j / edges))`` for ``j < edges``: ``(3, edges)``."""
    angles = 2.0 * np.pi * np.arange(edges) / edges
    return np.vstack([np.ones(edges), mu * np.cos(angles), mu * np.sin(angles)])


def _hull_facets(gens: np.ndarray) -> np.ndarray:
    """Facets of the cone spanned by ``gens`` (all with first component 1), via Qhull."""
    section = gens[1:, :].T  # points (m, k-1) of the cross-section f_n = 1
    try:
        hull = ConvexHull(section)
    except QhullError as exc:  # pragma: no cover - only for degenerate sections
        raise ValueError(f"degenerate friction-cone cross-section: {exc}") from None
    rows = []
    seen: set[tuple[float, ...]] = set()
    for equation in hull.equations:  # Qhull splits facets into triangles: merge duplicates
        key = tuple(np.round(equation, 9))
        if key in seen:
            continue
        seen.add(key)
        a, b = equation[:-1], equation[-1]  # a . x + b <= 0 inside
        row = np.concatenate([[-b], -a])  # (-b) f_n - a . f_rest >= 0
        rows.append(row / np.linalg.norm(row))
    return np.array(rows)


def _sticking_facets(k: int, tangential: int, torsion: float | None) -> np.ndarray:
    """Facets of a cone with ``mu = 0``: ``f_n >= 0``, ``+-f_t >= 0`` and, if ``torsion`` is
    given, ``torsion f_n +- tau >= 0`` (normalised)."""
    eye = np.eye(k)
    rows = [eye[0]]
    for axis in range(1, 1 + tangential):
        rows += [eye[axis], -eye[axis]]
    if torsion is not None:
        rows += [
            np.array([torsion, 0.0, 0.0, 1.0]) / np.hypot(torsion, 1.0),
            np.array([torsion, 0.0, 0.0, -1.0]) / np.hypot(torsion, 1.0),
        ]
    return np.array(rows)


class Frictionless(ConeModel):
    """``{f_n >= 0}``: one component, no parameters (``mu`` is accepted and ignored)."""

    model = ContactModel.FRICTIONLESS
    friction = False
    batch_code = 0

    def generator_count(self, dim: int, edges: int) -> int:
        return 1

    def generators(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        return np.ones((1, 1))

    def facets(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        return np.ones((1, 1))

    def contains(self, f: np.ndarray, mu: float, torsion: float, slack: float) -> bool:
        return bool(f[0] >= -slack and np.all(np.abs(f[1:]) <= slack))

    def conic_block(self, mu: float, torsion: float, dim: int) -> ConicBlock:
        return ConicBlock(aux=0, zero=np.zeros((0, 1)), nonneg=np.ones((1, 1)))


class Hard(ConeModel):
    """Coulomb cone ``|f_t| <= mu f_n``; generators ``(1, +-mu)`` planar (exact), the ring
    ``(1, mu cos(2 pi j / n), mu sin(2 pi j / n))`` spatial (notes' ``S_i``)."""

    model = ContactModel.HARD
    batch_code = 1

    def generator_count(self, dim: int, edges: int) -> int:
        return 2 if dim == 2 else edges

    def generators(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        if dim == 2:
            return np.array([[1.0, 1.0], [mu, -mu]])
        return _ring(mu, edges)

    def facets(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        if mu == 0.0:
            return _sticking_facets(dim, dim - 1, None)
        if dim == 2:
            return np.array([[mu, 1.0], [mu, -1.0]]) / np.hypot(mu, 1.0)
        gens = _ring(mu, edges)
        normals = np.cross(gens.T, np.roll(gens, -1, axis=1).T)  # s_j x s_{j+1}
        return normals / np.linalg.norm(normals, axis=1, keepdims=True)

    def contains(self, f: np.ndarray, mu: float, torsion: float, slack: float) -> bool:
        if f[0] < -slack:
            return False
        return bool(float(np.linalg.norm(f[1:])) <= mu * float(f[0]) + slack)

    def conic_block(self, mu: float, torsion: float, dim: int) -> ConicBlock:
        k = dim
        if mu == 0.0:  # a ray: f_n - d >= 0, no tangential force
            zero = np.eye(k)[1:]
            return ConicBlock(aux=0, zero=zero, nonneg=np.eye(k)[:1])
        soc = np.eye(k)
        soc[0, 0] = mu  # mu (f_n - d) >= |f_t|
        return ConicBlock(aux=0, zero=np.zeros((0, k)), nonneg=np.zeros((0, k)), socs=(soc,))


class _TorsionalCone(ConeModel):
    """What the soft finger models share: spatial only, a torsion parameter, and facets from
    the hull of their generators (at ``mu = 0`` the torsion interval ``|tau_n| <= torsion
    f_n`` with ``f_t = 0``)."""

    torsional = True
    spatial_only = True

    def facets(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        if mu == 0.0:
            return _sticking_facets(4, 2, torsion)
        return _hull_facets(self.generators(mu, torsion, dim, edges))


class Soft(_TorsionalCone):
    """Linear soft finger ``|f_t| / mu + |tau_n| / torsion <= f_n`` (spatial only).

    Generators: the hard ring plus ``(1, 0, 0, +-torsion)`` (a bipyramid, inscribed: its
    vertices are the cone's extreme rays but for the ring's chords). Exact cone with one
    auxiliary ``u``: ``|f_t| <= mu u`` and ``|tau_n| <= torsion (f_n - u)``, ``0 <= u <= f_n``.
    """

    model = ContactModel.SOFT
    batch_code = 2

    def generator_count(self, dim: int, edges: int) -> int:
        return 2 if dim == 2 else edges + 2

    def generators(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        ring = np.vstack([_ring(mu, edges), np.zeros((1, edges))])
        apexes = np.array([[1.0, 1.0], [0.0, 0.0], [0.0, 0.0], [torsion, -torsion]])
        return np.hstack([ring, apexes])

    def contains(self, f: np.ndarray, mu: float, torsion: float, slack: float) -> bool:
        fn = float(f[0])
        if fn < -slack:
            return False
        ft = float(np.hypot(f[1], f[2]))
        tau = abs(float(f[3]))
        if mu == 0.0:
            return ft <= slack and tau <= torsion * fn + slack
        if torsion == 0.0:  # no torsional capacity: the hard cone
            return tau <= slack and ft <= mu * fn + slack
        return ft / mu + tau / torsion <= fn + slack * (1.0 / mu + 1.0 / torsion)

    def conic_block(self, mu: float, torsion: float, dim: int) -> ConicBlock:
        if mu == 0.0:  # no tangential force; |tau| <= torsion (f_n - d)
            zero = np.eye(4)[1:3]
            nonneg = _rows([[1, 0, 0, 0], [torsion, 0, 0, 1], [torsion, 0, 0, -1]], 4)
            return ConicBlock(aux=0, zero=zero, nonneg=nonneg)
        # z = (g_n, g_t1, g_t2, g_tau, u)
        nonneg = _rows(
            [
                [0, 0, 0, 0, 1],  # u >= 0
                [1, 0, 0, 0, -1],  # g_n - u >= 0 (implied when torsion > 0)
                [torsion, 0, 0, 1, -torsion],  # torsion (g_n - u) + tau >= 0
                [torsion, 0, 0, -1, -torsion],  # torsion (g_n - u) - tau >= 0
            ],
            5,
        )
        soc = _rows([[0, 0, 0, 0, mu], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0]], 5)  # mu u >= |f_t|
        return ConicBlock(aux=1, zero=np.zeros((0, 5)), nonneg=nonneg, socs=(soc,))


class SoftElliptic(_TorsionalCone):
    """Elliptic soft finger ``f_t^2 / mu^2 + tau_n^2 / torsion^2 <= f_n^2`` (spatial only).

    The cross-section at ``f_n = 1`` is the ellipsoid of revolution with semi-axes
    ``(mu, mu, torsion)``. Its polyhedral approximation takes points on it: the poles
    ``(0, 0, +-torsion)`` and ``m - 1`` rings of ``edges`` points at polar angles
    ``pi i / m`` (``m = max(2, ceil(edges / 2))``), azimuths ``2 pi j / edges`` as the hard
    ring: ``2 + edges (m - 1)`` generators, all on the exact cone (inscribed). With 3 or 4
    edges it is the linear soft cone's bipyramid; doubling ``edges`` keeps every generator,
    so the approximations are nested and grow toward the exact cone. The exact cone is one
    second-order cone ``(min(mu, T) f_n, (T / s) f_t, (mu / s) tau)`` with ``s = max(mu, T)``.

    >>> S = SoftElliptic().generators(0.5, 0.1, 3, 8)
    >>> S.shape, bool(np.allclose((S[1] ** 2 + S[2] ** 2) / 0.5**2 + S[3] ** 2 / 0.1**2, 1.0))
    ((4, 26), True)
    """

    model = ContactModel.SOFT_ELLIPTIC

    def generator_count(self, dim: int, edges: int) -> int:
        return 2 if dim == 2 else 2 + edges * (max(2, math.ceil(edges / 2)) - 1)

    def generators(self, mu: float, torsion: float, dim: int, edges: int) -> np.ndarray:
        m = max(2, math.ceil(edges / 2))
        polar = np.pi * np.arange(1, m) / m
        azimuth = 2.0 * np.pi * np.arange(edges) / edges
        sin_p = np.repeat(np.sin(polar), edges)
        cos_p = np.repeat(np.cos(polar), edges)
        az = np.tile(azimuth, m - 1)
        rings = np.vstack(
            [np.ones(az.size), mu * sin_p * np.cos(az), mu * sin_p * np.sin(az), torsion * cos_p]
        )
        apexes = np.array([[1.0, 1.0], [0.0, 0.0], [0.0, 0.0], [torsion, -torsion]])
        return np.hstack([rings, apexes]) + 0.0

    def contains(self, f: np.ndarray, mu: float, torsion: float, slack: float) -> bool:
        fn = float(f[0])
        if fn < -slack:
            return False
        ft = float(np.hypot(f[1], f[2]))
        tau = abs(float(f[3]))
        if mu == 0.0 or torsion == 0.0:
            ok_t = ft <= slack if mu == 0.0 else ft <= mu * fn + slack
            ok_tau = tau <= slack if torsion == 0.0 else tau <= torsion * fn + slack
            return ok_t and ok_tau
        return float(np.hypot(ft / mu, tau / torsion)) <= fn + slack * max(1.0 / mu, 1.0 / torsion)

    def conic_block(self, mu: float, torsion: float, dim: int) -> ConicBlock:
        eye = np.eye(4)
        if mu == 0.0 and torsion == 0.0:
            return ConicBlock(aux=0, zero=eye[1:], nonneg=eye[:1])
        if mu == 0.0:  # |tau| <= torsion (f_n - d), no tangential force
            nonneg = _rows([[torsion, 0, 0, 1], [torsion, 0, 0, -1]], 4)
            return ConicBlock(aux=0, zero=eye[1:3], nonneg=nonneg)
        if torsion == 0.0:  # the hard cone, no torsion
            soc = eye[:3].copy()
            soc[0, 0] = mu
            return ConicBlock(aux=0, zero=eye[3:], nonneg=np.zeros((0, 4)), socs=(soc,))
        s = max(mu, torsion)
        soc = np.diag([min(mu, torsion), torsion / s, torsion / s, mu / s])
        return ConicBlock(aux=0, zero=np.zeros((0, 4)), nonneg=np.zeros((0, 4)), socs=(soc,))


CONE_MODELS: Mapping[ContactModel, ConeModel] = MappingProxyType(
    {
        ContactModel.FRICTIONLESS: Frictionless(),
        ContactModel.HARD: Hard(),
        ContactModel.SOFT: Soft(),
        ContactModel.SOFT_ELLIPTIC: SoftElliptic(),
    }
)
"""The registry: every :class:`ContactModel` and its :class:`ConeModel`."""


def cone_model(model: ContactModel | str) -> ConeModel:
    """The :class:`ConeModel` of ``model`` (an enum member or its name).

    >>> cone_model("soft_elliptic").torsional
    True
    """
    kind = ContactModel.parse(model)
    try:
        return CONE_MODELS[kind]
    except KeyError:
        raise InputError("model", kind.value, "has no cone model (no row in CONE_MODELS)") from None


def batch_models() -> tuple[ContactModel, ...]:
    """The models the compiled batch paths take (a ``batch_code``), in registry order.

    >>> [m.value for m in batch_models()]
    ['frictionless', 'hard', 'soft']
    """
    return tuple(m for m, c in CONE_MODELS.items() if c.batch_code is not None)
