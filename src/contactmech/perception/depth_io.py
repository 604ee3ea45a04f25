"""Depth images on disk: 16-bit PNG in millimetres (the format of Kinect, RealSense and most
RGB-D datasets such as TUM RGB-D or YCB-Video, with their scale factor) and ``.npy`` in metres.

``read_depth(path, scale=None)`` returns metres as float64 ``(H, W)``, 0 where the sensor had no
return. A PNG holds integers ``d`` with ``z = d / scale`` (``scale = 1000``: millimetres, the
default; TUM RGB-D uses 5000); a ``.npy`` holds metres (``scale = 1``) unless told otherwise.
:func:`write_depth_png` rounds to the nearest unit and refuses depths that do not fit in
16 bits (65.535 m at the default scale).

>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "d.png"
>>> _ = write_depth_png(path, np.array([[0.0, 1.2345], [0.5, 2.0]]))
>>> read_depth(path).tolist()
[[0.0, 1.234], [0.5, 2.0]]
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from contactmech.errors import FileFormatError, InputError
from contactmech.validation import finite_array, positive_float

__all__ = ["DEPTH_SUFFIXES", "read_depth", "write_depth_png"]

#: Depth files :func:`read_depth` reads.
DEPTH_SUFFIXES = (".png", ".npy")

#: Integer units per metre of a 16-bit PNG depth image (millimetres).
PNG_SCALE = 1000.0


def read_depth(path: str | Path, scale: float | None = None) -> np.ndarray:
    """A depth image in metres ``(H, W)`` from a 16-bit PNG (``/ scale``, default 1000) or a
    ``.npy`` (``/ scale``, default 1); NaN and negative entries of a ``.npy`` are an error."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in DEPTH_SUFFIXES:
        raise FileFormatError(f"{p}: a depth image must be a .png or a .npy file")
    if not p.is_file():
        raise FileFormatError(f"{p}: no such file")
    if suffix == ".png":
        from PIL import Image, UnidentifiedImageError

        try:
            with Image.open(p) as image:
                mode = image.mode
                data = np.array(image)
        except (UnidentifiedImageError, OSError, ValueError) as exc:
            raise FileFormatError(f"{p}: not a readable PNG ({exc})") from None
        if data.ndim != 2 or mode not in ("I;16", "I;16B", "I;16L", "I"):
            raise FileFormatError(f"{p}: a depth PNG must be one 16-bit channel (is {mode})")
        if data.min() < 0 or data.max() > 65535:
            raise FileFormatError(f"{p}: depth values outside 16 bits")
        return data.astype(float) / positive_float(PNG_SCALE if scale is None else scale, "scale")
    try:
        data = np.load(p, allow_pickle=False)
    except (ValueError, OSError) as exc:
        raise FileFormatError(f"{p}: not a readable .npy file ({exc})") from None
    if data.ndim != 2 or not np.issubdtype(data.dtype, np.number):
        raise FileFormatError(f"{p}: a depth .npy must be a 2-D array of numbers")
    depth = finite_array(data, "depth", str(p)) / positive_float(
        1.0 if scale is None else scale, "scale"
    )
    if np.any(depth < 0):
        raise InputError("depth", float(depth.min()), "must be >= 0 (0 = no return)", str(p))
    return depth


def write_depth_png(path: str | Path, depth: Any, scale: float = PNG_SCALE) -> Path:
    """Write ``depth`` ``(H, W)`` metres as a 16-bit PNG of ``round(depth * scale)``."""
    from PIL import Image

    d = finite_array(depth, "depth")
    if d.ndim != 2:
        raise InputError("depth", d.shape, "must be an (H, W) image")
    units = np.rint(d * positive_float(scale, "scale"))
    if units.size and (units.min() < 0 or units.max() > 65535):
        raise InputError("depth", float(d.max()), f"does not fit 16 bits at scale {scale:g}")
    p = Path(path)
    Image.fromarray(units.astype(np.uint16)).save(p)
    return p
