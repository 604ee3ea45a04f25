"""Physical constants used across contactmech (SI units).

>>> STANDARD_GRAVITY
9.81
"""

from __future__ import annotations

__all__ = ["STANDARD_GRAVITY"]

STANDARD_GRAVITY = 9.81
"""Magnitude of gravity in m/s², the value the course notes use (the ISO value is 9.80665)."""
