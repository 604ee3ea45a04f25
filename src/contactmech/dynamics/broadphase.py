"""Broad phase: which pairs of bodies might touch, without testing every pair.

Each body gets an axis-aligned bounding box ``(xmin, ymin, xmax, ymax)`` of its bounding
circle, inflated by its margin. *Sort and sweep* (Baraff 1992; Ericson, *Real-Time Collision
Detection*, §7.5): sort the boxes by ``xmin`` and sweep; a box is compared only with the boxes
whose ``xmin`` lies before its ``xmax``, so a scene of ``n`` spread-out bodies costs
``O(n log n + pairs)`` instead of ``n (n - 1) / 2`` narrow-phase tests.

The sweep is written once, as the numba kernel :func:`sweep_and_prune_kernel`, which the
reference detection (through :func:`sweep_and_prune`) and the compiled detection both call;
:func:`brute_force_pairs` is the reference it is tested against.

>>> boxes = np.array([[0, 0, 1, 1], [0.5, 0.5, 2, 2], [3, 0, 4, 1.0]])
>>> sweep_and_prune(boxes)
[(0, 1)]
>>> brute_force_pairs(boxes)
[(0, 1)]
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["aabbs", "brute_force_pairs", "overlaps", "sweep_and_prune", "sweep_and_prune_kernel"]


def aabbs(centers: np.ndarray, radii: np.ndarray, margins: np.ndarray) -> np.ndarray:
    """Boxes ``(B, 4)`` of circles ``centers (B, 2)``, ``radii (B,)``, grown by ``margins (B,)``."""
    grow = (radii + margins)[:, None]
    return np.hstack([centers - grow, centers + grow])


def overlaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether boxes ``a (..., 4)`` and ``b (..., 4)`` overlap (touching counts)."""
    return (
        (a[..., 0] <= b[..., 2])
        & (b[..., 0] <= a[..., 2])
        & (a[..., 1] <= b[..., 3])
        & (b[..., 1] <= a[..., 3])
    )


@njit(cache=True)
def _argsort(keys: np.ndarray) -> np.ndarray:
    """Stable ascending order of ``keys (n,)`` (bottom-up merge sort; a few loops compile
    much faster than numba's ``np.argsort``)."""
    n = keys.shape[0]
    a = np.empty(n, dtype=np.int64)
    for i in range(n):
        a[i] = i
    b = np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = min(lo + width, n)
            hi = min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                if keys[a[j]] < keys[a[i]]:
                    b[k] = a[j]
                    j += 1
                else:
                    b[k] = a[i]
                    i += 1
                k += 1
            while i < mid:
                b[k] = a[i]
                i += 1
                k += 1
            while j < hi:
                b[k] = a[j]
                j += 1
                k += 1
        a, b = b, a
        width *= 2
    return a


@njit(cache=True)
def sweep_and_prune_kernel(boxes: np.ndarray) -> np.ndarray:
    """Sorted codes ``i * B + j`` (``i < j``) of the overlapping pairs of ``boxes (B, 4)``.

    The boxes are visited in stable ascending order of ``xmin``; box ``i`` is compared with
    the following boxes until one starts beyond its ``xmax`` (those overlap in ``x``), and a
    pair is kept when the ``y`` extents overlap too (touching counts)."""
    n = boxes.shape[0]
    order = _argsort(boxes[:, 0].copy())
    codes = np.empty(max(4 * n, 16), dtype=np.int64)
    m = 0
    for u in range(n):
        i = order[u]
        for w in range(u + 1, n):
            j = order[w]
            if boxes[j, 0] > boxes[i, 2]:
                break
            if boxes[i, 1] <= boxes[j, 3] and boxes[j, 1] <= boxes[i, 3]:
                if m == codes.shape[0]:
                    bigger = np.empty(2 * m, dtype=np.int64)
                    bigger[:m] = codes
                    codes = bigger
                codes[m] = min(i, j) * n + max(i, j)
                m += 1
    keys = np.empty(m)
    for u in range(m):
        keys[u] = codes[u]  # codes < B^2 are exact in float64
    rank = _argsort(keys)
    pairs = np.empty(m, dtype=np.int64)
    for u in range(m):
        pairs[u] = codes[rank[u]]
    return pairs


def sweep_and_prune(boxes: np.ndarray) -> list[tuple[int, int]]:
    """Overlapping pairs ``(i, j)``, ``i < j``, sorted, of boxes ``(B, 4)`` by sort and sweep
    (:func:`sweep_and_prune_kernel`)."""
    n = len(boxes)
    codes = sweep_and_prune_kernel(np.ascontiguousarray(boxes, dtype=float))
    return [(int(c) // n, int(c) % n) for c in codes]


def brute_force_pairs(boxes: np.ndarray) -> list[tuple[int, int]]:
    """Every overlapping pair by testing all ``B (B - 1) / 2`` pairs (the reference)."""
    i, j = np.triu_indices(len(boxes), k=1)
    hit = overlaps(boxes[i], boxes[j])
    return sorted(zip(i[hit].tolist(), j[hit].tolist(), strict=True))
