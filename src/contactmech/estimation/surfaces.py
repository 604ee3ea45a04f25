"""Fingertip surfaces of intrinsic contact sensing, in the sensor frame: sphere, plane, ellipsoid.

A sphere and an axis-aligned ellipsoid are the quadric ``S(r) = (r - c)ᵀ A (r - c) - 1 = 0``
with ``A = diag(1 / a_i²)`` (a sphere has ``a_i = R``); its outward normal is
``∇S / |∇S| ∝ A (r - c)``. A plane is ``(r - p₀) · n = 0`` with ``n`` its outward unit normal
(out of the fingertip, towards what it touches). ``size`` is the length every relative
tolerance of contact sensing is taken against (the radius, the largest semi-axis, or a length
given with the plane).

>>> s = Sphere([0.0, 0.0, 0.01], 0.01)
>>> s.outward_normal(np.array([0.0, 0.0, 0.02])).tolist(), s.size
([0.0, 0.0, 1.0], 0.01)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.validation import positive_float, vector

__all__ = ["Ellipsoid", "Plane", "Sphere", "Surface"]


@dataclass(frozen=True, eq=False)
class Ellipsoid:
    """An axis-aligned ellipsoid fingertip: ``center`` ``(3,)``, semi-axes ``radii`` ``(3,)``."""

    center: np.ndarray
    radii: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", vector(self.center, "center", 3).copy())
        radii = vector(self.radii, "radii", 3).copy()
        if np.any(radii <= 0):
            raise InputError("radii", self.radii, "must all be > 0")
        object.__setattr__(self, "radii", radii)

    @property
    def size(self) -> float:
        """The largest semi-axis (m)."""
        return float(self.radii.max())

    @property
    def shape_matrix(self) -> np.ndarray:
        """``A = diag(1 / a_i²)`` ``(3, 3)``."""
        return np.diag(1.0 / self.radii**2)

    def outward_normal(self, point: np.ndarray) -> np.ndarray:
        """Unit outward normal ``A (r - c) / |A (r - c)|`` at ``point`` ``(3,)``."""
        g = (point - self.center) / self.radii**2
        return np.asarray(g / np.linalg.norm(g))

    def project(self, point: np.ndarray) -> np.ndarray:
        """The surface point on the ray from the centre through ``point`` ``(3,)``."""
        d = point - self.center
        scale = float(np.sqrt(d @ self.shape_matrix @ d))
        return np.asarray(self.center + d / scale) if scale > 0 else self.center.copy()


def Sphere(center: Any, radius: Any) -> Ellipsoid:
    """A spherical fingertip: the :class:`Ellipsoid` with three equal semi-axes ``radius``.

    >>> Sphere([0, 0, 0], 0.02).radii.tolist()
    [0.02, 0.02, 0.02]
    """
    r = positive_float(radius, "radius")
    return Ellipsoid(center, np.full(3, r))


@dataclass(frozen=True, eq=False)
class Plane:
    """A flat fingertip face through ``point`` ``(3,)`` with outward ``normal`` ``(3,)``.

    ``size`` (m) is the length relative tolerances use (the face's extent), default 1 cm.
    """

    point: np.ndarray
    normal: np.ndarray
    size: float = 0.01

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", vector(self.point, "point", 3).copy())
        n = vector(self.normal, "normal", 3)
        norm = float(np.linalg.norm(n))
        if not norm > 1e-12:
            raise InputError("normal", self.normal, "must not be zero")
        object.__setattr__(self, "normal", n / norm)
        object.__setattr__(self, "size", positive_float(self.size, "size"))

    def outward_normal(self, point: np.ndarray) -> np.ndarray:
        """The plane's unit normal (the same at every point)."""
        return np.asarray(self.normal.copy())


Surface = Ellipsoid | Plane
"""A fingertip surface: an :class:`Ellipsoid` (a :func:`Sphere` is one) or a :class:`Plane`."""
