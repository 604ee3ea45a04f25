"""Control for manipulation (issue 14): Dynamic Movement Primitives.

>>> from contactmech.control import DMP
>>> DMP(2).n_basis
30
"""

from __future__ import annotations

from contactmech.control.dmp import DMP

__all__ = ["DMP"]
