"""Grasps without a model: parallel-jaw pairs straight from a point cloud and its normals.

As GPD (ten Pas et al. 2017) and Dex-Net (Mahler et al. 2016) do, the candidates come from
the observed surface itself, not from a fitted model:

1. ``samples`` seed points are drawn from the cloud (seeded); every other point within the
   jaw's opening ``max_width`` of a seed (a KD-tree ball) is a partner candidate;
2. a pair is kept when it is antipodal for the friction coefficient ``mu``
   (:func:`~contactmech.grasp.synthesis.antipodal_mask`: the chord inside both friction
   cones about the inward normals, the estimated outward normals turned round), at most
   :data:`SCORED` of them (seeded);
3. with a ``table`` plane, pairs whose fingers would go through it are dropped
   (:func:`clear_of_plane`);
4. the rest are scored with the grasp package's metrics
   (:func:`~contactmech.grasp.synthesis.score_grasps`: force closure with soft pads and the
   Ferrari–Canny epsilon), about the cloud's centroid (the object's is unknown), and the
   force-closure ones ranked by epsilon.

Only surface the sensor saw can be a contact, so a convex object seen from one side (a box:
no two opposite faces face the camera at once) may offer no pair at all; a rounded one (a can
seen from above and in front) offers pairs across its silhouette. Whether the best grasp holds
the real object is checked on the true object where the truth is known
(:func:`~.pipeline.true_force_closure`).

>>> phi = np.linspace(0, np.pi, 60)   # the near half of a 4 cm can, normals outward
>>> ring = np.column_stack([0.02 * np.cos(phi), -0.02 * np.sin(phi), np.zeros(60)])
>>> pts = np.concatenate([ring + [0, 0, z] for z in (0.0, 0.01, 0.02)])
>>> out = cloud_grasps(pts, pts * [1, 1, 0] / 0.02, max_width=0.05, samples=100, seed=0)
>>> len(out) > 0, round(out[0].width, 3)
(True, 0.04)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from contactmech.grasp.synthesis import (
    METRICS,
    PAD_RADIUS,
    PAD_TORSION,
    PlannedGrasp,
    antipodal_mask,
    score_grasps,
)
from contactmech.validation import finite_array, finite_float, positive_float, positive_int

__all__ = ["FINGER_DEPTH", "clear_of_plane", "cloud_grasps"]

#: How far (m) a finger reaches beyond its contact, away from the object along the chord.
FINGER_DEPTH = 0.01
#: Shortest chord (m) of a pair: closer points are one contact, not two.
MIN_WIDTH = 0.005
#: Antipodal pairs scored (a seeded draw of them): force closure and epsilon cost an LP each.
SCORED = 32


def clear_of_plane(
    points: Any, normal: Any, offset: float, clearance: float = PAD_RADIUS
) -> np.ndarray:
    """Which parallel-jaw grasps ``(B, 2, 3)`` keep their fingers above the plane
    ``normal . x + offset = 0`` (``normal`` ``(3,)`` pointing to the free side), ``(B,)``.

    Each finger is a pad of radius ``clearance`` centred on its contact, with the finger
    behind it reaching :data:`FINGER_DEPTH` farther out along the chord; the pad's lowest
    point on each of those two discs must stay above the plane. A disc of radius ``r`` about
    ``c`` with axis ``u`` reaches down to ``h(c) - r sqrt(1 - (u . n)^2)``.

    >>> g = np.array([[[0.0, 0, 0.02], [0.05, 0, 0.02]], [[0.0, 0, 0.003], [0.05, 0, 0.003]]])
    >>> clear_of_plane(g, [0, 0, 1.0], 0.0).tolist()
    [True, False]
    """
    p = finite_array(points, "points", shape=(None, 2, 3))
    n = finite_array(normal, "normal", shape=(3,))
    n = n / np.linalg.norm(n)
    c = finite_float(offset, "offset")
    r = positive_float(clearance, "clearance")
    chord = p[:, 1] - p[:, 0]
    u = chord / np.maximum(np.linalg.norm(chord, axis=1, keepdims=True), 1e-300)
    reach = r * np.sqrt(np.maximum(1.0 - (u @ n) ** 2, 0.0))
    ok = np.ones(len(p), dtype=bool)
    for k, outward in ((0, -u), (1, u)):
        for depth in (0.0, FINGER_DEPTH):
            centre = p[:, k] + depth * outward
            ok &= centre @ n + c - reach > 0
    return ok


def cloud_grasps(
    points: Any,
    normals: Any,
    mu: float = 0.5,
    max_width: float = 0.1,
    samples: int = 200,
    top: int = 3,
    seed: int = 0,
    table: tuple[Any, float] | None = None,
) -> tuple[PlannedGrasp, ...]:
    """The ``top`` best force-closure parallel-jaw grasps of the cloud ``points`` ``(N, 3)``
    with outward ``normals`` ``(N, 3)`` (facing the sensor), best first, from ``samples``
    seed points (module docstring).
    ``table``: ``(normal (3,), offset)`` of the support plane, normal to the free side.
    Contacts are given with inward normals, as the grasp planner's."""
    p = finite_array(points, "points", shape=(None, 3))
    n = finite_array(normals, "normals", shape=p.shape)
    mu = finite_float(mu, "mu", low=0.0)
    width = positive_float(max_width, "max_width")
    count = positive_int(samples, "samples")
    best = positive_int(top, "top")
    rng = np.random.default_rng(positive_int(seed, "seed", low=0))
    if len(p) < 2:
        return ()
    seeds = rng.choice(len(p), min(count, len(p)), replace=False)
    near = cKDTree(p).query_ball_point(p[seeds], width)
    first = np.repeat(seeds, [len(b) for b in near])
    second = np.concatenate([np.asarray(b, dtype=np.intp) for b in near])
    # antipodal normals are at least 180 deg - 2 atan(mu) apart: a cheap first cut
    opposed = np.einsum("ij,ij->i", n[first], n[second]) < -np.cos(2 * np.arctan(mu))
    first, second = first[opposed], second[opposed]
    keep = np.linalg.norm(p[second] - p[first], axis=1) >= MIN_WIDTH
    first, second = first[keep], second[keep]
    pairs = np.stack([p[first], p[second]], axis=1)
    inward = -np.stack([n[first], n[second]], axis=1)
    good = np.flatnonzero(antipodal_mask(pairs, inward, mu))
    if table is not None:
        good = good[clear_of_plane(pairs[good], table[0], table[1])]
    if len(good) > SCORED:
        good = np.sort(rng.choice(good, SCORED, replace=False))
    pairs, inward = pairs[good], inward[good]
    torsion = PAD_TORSION * mu * PAD_RADIUS if mu > 0 else None
    scores = score_grasps(pairs, inward, mu, p.mean(axis=0), torsion)
    closed = np.flatnonzero(scores["force_closure"])
    order = closed[np.argsort(-scores["ferrari_canny"][closed], kind="stable")][:best]
    return tuple(
        PlannedGrasp(
            rank=r + 1,
            points=pairs[i],
            normals=inward[i],
            width=float(np.linalg.norm(pairs[i, 1] - pairs[i, 0])),
            quality={m: float(scores[m][i]) for m in METRICS},
            force_closure=True,
            antipodal=True,
        )
        for r, i in enumerate(order)
    )
