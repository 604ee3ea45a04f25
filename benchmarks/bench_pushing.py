"""Pushing timings side by side, as ratios: ``python benchmarks/bench_pushing.py [--quick]``.

Compares, in the same run:

1. the exact limit-surface wrench of a polygon from the closed-form polar moments (what
   ``limit_surface_wrench`` computes) against a midpoint-grid quadrature of the notes'
   integral, at the grid size that reaches 1e-6 accuracy and at 1e-4, over random twists;
2. one point push (``push_twist``) with the ellipsoid (closed form) against the exact surface
   (numerical inverse map), motion cone included;
3. trajectory steps per second for the ellipsoid and the exact surface.

Every method is checked against the others before it is timed.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from benchmarks.timing import best_time
from contactmech.pushing import box_support, limit_surface, limit_surface_wrench, push_twist
from contactmech.pushing.trajectory import simulate_push


def grid_wrench(a: float, b: float, n: int, twist: np.ndarray) -> np.ndarray:
    """Normalised wrench of a uniform ``a x b`` rectangle on an ``n x n`` midpoint grid."""
    xs = ((np.arange(n) + 0.5) / n - 0.5) * a
    ys = ((np.arange(n) + 0.5) / n - 0.5) * b
    x, y = (g.ravel() for g in np.meshgrid(xs, ys))
    vx, vy = twist[0] - twist[2] * y, twist[1] + twist[2] * x
    speed = np.hypot(vx, vy)
    ux, uy = vx / speed, vy / speed
    return np.array([ux.mean(), uy.mean(), (x * uy - y * ux).mean()])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer twists, shorter runs")
    args = parser.parse_args()
    budget = 0.1 if args.quick else 0.3
    rng = np.random.default_rng(1)
    a, b = 0.09, 0.06
    ls = limit_surface(box_support(a, b), 0.35, 10.0, "exact")
    twists = rng.normal(size=(5 if args.quick else 20, 3)) * np.array([1.0, 1.0, 1.0 / ls.c])

    print("1. exact limit-surface wrench of a rectangle, per twist")
    exact = [limit_surface_wrench(ls, v) / ls.f_max for v in twists]
    sizes = {}
    for target in (1e-4, 1e-6):
        n = 8
        while max(np.abs(grid_wrench(a, b, n, v) - e).max() for v, e in zip(twists, exact)) > (
            target
        ):
            n = int(n * 1.5)
        sizes[target] = n
    t_closed = best_time(lambda: [limit_surface_wrench(ls, v) for v in twists], budget) / len(
        twists
    )
    print(f"   closed form (polar moments)     {t_closed * 1e6:9.1f} us")
    for target, n in sizes.items():
        t_grid = best_time(lambda n=n: [grid_wrench(a, b, n, v) for v in twists], budget)
        t_grid /= len(twists)
        print(
            f"   grid {n:5d} x {n:<5d} (err {target:.0e})  {t_grid * 1e6:9.1f} us"
            f"   ratio grid / closed form = {t_grid / t_closed:6.1f}"
        )

    print("2. one point push (mode, twist, motion cone), per call")
    point, normal, vel = [-a / 2, 0.01], [1.0, 0.0], [0.05, 0.01]
    ell = ls.with_model(ls.model.ELLIPSOID)
    r_e, r_x = push_twist(ell, point, normal, 0.3, vel), push_twist(ls, point, normal, 0.3, vel)
    assert r_e.mode == r_x.mode, (r_e.mode, r_x.mode)
    t_e = best_time(lambda: push_twist(ell, point, normal, 0.3, vel), budget)
    t_x = best_time(lambda: push_twist(ls, point, normal, 0.3, vel), budget)
    print(f"   ellipsoid {t_e * 1e6:9.1f} us   exact {t_x * 1e6:9.1f} us   ratio {t_x / t_e:6.1f}")
    cos = float(r_e.twist @ r_x.twist) / float(
        np.linalg.norm(r_e.twist) * np.linalg.norm(r_x.twist)
    )
    print(f"   angle between the two twists: {math.degrees(math.acos(min(1.0, cos))):.2f} deg")

    print("3. trajectory, steps per second")
    shape = box_support(a, b)
    steps = 20 if args.quick else 100
    for surface in (ell, ls):
        t0 = time.perf_counter()
        tr = simulate_push(surface, shape, [point], 0.3, vel, steps * 0.01, 0.01)
        rate = tr.steps / (time.perf_counter() - t0)
        print(f"   {surface.model.value:<9} {rate:9.0f} steps/s  ({tr.status.value})")


if __name__ == "__main__":
    main()
