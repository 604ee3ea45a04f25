"""Depth-sensor noise models, all drawn from one seeded generator.

:class:`DepthNoise` names each model; :func:`apply_noise` applies them in this order to a
noiseless :class:`~contactmech.perception.render.Rendering`:

1. **grazing-angle dropout**: pixels whose ray meets the surface at more than
   ``grazing_angle`` (rad) from its normal return nothing (structured light and time of flight
   lose the pattern or the echo there);
2. **edge dropout**: each pixel next to a depth discontinuity (a 4-neighbour whose depth
   differs by more than ``edge_jump`` m, or has no return) is dropped with probability
   ``edge_dropout`` (the "flying pixels" and shadows along silhouettes);
3. **random dropout**: each remaining pixel is dropped with probability ``dropout``;
4. **axial Gaussian noise** ``σ(z) = k z²`` with ``k = gaussian`` (1/m): the error of a
   triangulating sensor grows with the square of the distance (Khoshelham & Elberink 2012,
   Kinect: ``σ ≈ 1.4 mm`` at 1 m; Nguyen et al. 2012 fit ``σ(z) = 0.0012 + 0.0019 (z - 0.4)²``);
5. **quantisation** to multiples of ``quantum`` m (a sensor reporting millimetres:
   ``quantum = 0.001``).

>>> import numpy as np
>>> DepthNoise(gaussian=0.0015).sigma(np.array([1.0, 2.0])).tolist()
[0.0015, 0.006]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from contactmech.validation import finite_float, nonnegative_float, positive_int

if TYPE_CHECKING:
    from contactmech.perception.render import Rendering

__all__ = ["DepthNoise", "apply_noise"]


@dataclass(frozen=True)
class DepthNoise:
    """The noise of a depth sensor (module docstring); every default is "none"."""

    gaussian: float = 0.0
    quantum: float = 0.0
    grazing_angle: float = math.pi / 2
    edge_jump: float = 0.0
    edge_dropout: float = 0.0
    dropout: float = 0.0

    def __post_init__(self) -> None:
        for name in ("gaussian", "quantum", "edge_jump"):
            object.__setattr__(self, name, nonnegative_float(getattr(self, name), name))
        angle = finite_float(self.grazing_angle, "grazing_angle", low=0.0, high=math.pi / 2)
        object.__setattr__(self, "grazing_angle", angle)
        for name in ("edge_dropout", "dropout"):
            p = finite_float(getattr(self, name), name, low=0.0, high=1.0)
            object.__setattr__(self, name, p)

    def sigma(self, z: np.ndarray) -> np.ndarray:
        """``σ(z) = k z²`` (m) of the axial Gaussian noise at depths ``z``."""
        return np.asarray(self.gaussian * np.asarray(z) ** 2)

    def to_dict(self) -> dict[str, Any]:
        return {
            "gaussian": self.gaussian,
            "quantum": self.quantum,
            "grazing_angle": self.grazing_angle,
            "edge_jump": self.edge_jump,
            "edge_dropout": self.edge_dropout,
            "dropout": self.dropout,
        }


def _edges(depth: np.ndarray, jump: float) -> np.ndarray:
    """Pixels with a 4-neighbour more than ``jump`` away in depth (or without a return)."""
    edge = np.zeros(depth.shape, dtype=bool)
    for axis in (0, 1):
        diff = np.abs(np.diff(depth, axis=axis)) > jump
        diff |= (np.diff(depth > 0, axis=axis)) != 0
        if axis == 0:
            edge[1:] |= diff
            edge[:-1] |= diff
        else:
            edge[:, 1:] |= diff
            edge[:, :-1] |= diff
    return edge & (depth > 0)


def apply_noise(frame: Rendering, noise: DepthNoise, seed: int = 0) -> np.ndarray:
    """The noisy depth image ``(H, W)`` of a noiseless ``frame`` (module docstring).

    >>> import trimesh
    >>> from contactmech.perception.camera import Camera
    >>> from contactmech.perception.render import render
    >>> cam = Camera.look_at([0, 0, 1], [0, 0, 0], up=[0, 1, 0], width=32, height=24, fx=30.0)
    >>> plane = trimesh.creation.box([4.0, 4.0, 0.01])
    >>> d = apply_noise(render(plane, cam), DepthNoise(gaussian=0.002, quantum=0.001), seed=3)
    >>> bool(np.all(np.abs(d - 0.995) <= 0.0105)), bool(np.allclose(d * 1000, np.rint(d * 1000)))
    (True, True)
    """
    if not isinstance(noise, DepthNoise):
        from contactmech.errors import InputError

        raise InputError("noise", type(noise).__name__, "must be a DepthNoise")
    rng = np.random.default_rng(positive_int(seed, "seed", low=0))
    depth = np.array(frame.depth, dtype=float)
    hit = depth > 0
    keep = hit & (frame.cos_incidence >= math.cos(noise.grazing_angle))
    if noise.edge_dropout > 0:
        edge = _edges(depth, noise.edge_jump)
        keep &= ~(edge & (rng.random(depth.shape) < noise.edge_dropout))
    if noise.dropout > 0:
        keep &= rng.random(depth.shape) >= noise.dropout
    if noise.gaussian > 0:
        depth = depth + noise.sigma(depth) * rng.standard_normal(depth.shape)
    if noise.quantum > 0:
        depth = np.rint(depth / noise.quantum) * noise.quantum
    return np.where(keep & (depth > 0), depth, 0.0)
