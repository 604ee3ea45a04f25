"""Physical constants used across contactmech (SI units).

>>> STANDARD_GRAVITY
9.81
"""

from __future__ import annotations

__all__ = ["SPEED_OF_LIGHT", "STANDARD_GRAVITY"]

STANDARD_GRAVITY = 9.81
"""Magnitude of gravity in m/s², the value the course notes use (the ISO value is 9.80665)."""

SPEED_OF_LIGHT = 299_792_458.0
"""m/s: no rigid body of a scene may move faster, nor gain that much speed in one step."""
