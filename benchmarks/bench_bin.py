"""A bin of mixed boxes and polygons, side by side with pymunk 7: ``examples/scene_bin_200.yaml``.

200 bodies (seeded: half boxes with sides of 3-8 cm, half convex polygons of 3-7 vertices
with bounding radii of 2-5 cm, 100 kg/m^2, mu = 0.5, random angles) on a grid of 12.5 cm
cells, 12 to a row, dropped into a static bin 1.5 m wide (floor and two walls), 2 s at
h = 1 ms; ``--quick`` drops the lowest 48 bodies for 0.5 s. pymunk runs the same bodies
(:class:`~benchmarks.peers.pymunk_engine.PymunkSceneSim`, 10 iterations) from the same
state over the same steps.

Speed: steps per second of the whole drop (one ``simulate`` call after a short warm-up
run, against ``space.step`` over as many steps). Fidelity, for both engines on the same run:
how many bodies leave the bin (a centroid outside ``0 <= x <= 1.5 m``, ``y >= 0`` at any
step), the deepest penetration (contactmech: ``Trajectory.max_penetration``; pymunk: the
deepest contact contactmech's detection finds in its poses every 10 steps), and for
contactmech the steps whose LCP residual misses the tolerance (``Trajectory.lcp_residuals``,
failures included) and the largest residual. Targets: >= 0.25x pymunk, nothing leaves,
penetration <= 1 mm, every step within tolerance.

``python -m benchmarks.bench_bin --write-example FILE`` writes the scene file (the shipped
example is this generator's output, ``tests/test_benchmarks_runner.py`` checks it).
"""

from __future__ import annotations

import argparse
import functools
import math
import time
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from benchmarks.peers.pymunk_engine import ITERATIONS, PymunkSceneSim
from benchmarks.workload import FidelityCheck, Measurement, Workload
from contactmech.dynamics import Scene, simulate
from contactmech.dynamics.bodies import Shape, polygon_mass_properties
from contactmech.dynamics.detection_kernels import detect_contacts_packed, pack_geometry
from contactmech.files.scene_file import load_scene

__all__ = ["bin_document", "bin_scene", "bin_text", "escaped", "fidelity", "main", "workloads"]

WIDTH = 1.5  # inner width of the bin (m)
CELL = 0.125  # drop grid (m): every body fits in a circle of CELL / 2 - 2.5 mm
PER_ROW = 12
DENSITY = 100.0  # kg/m^2
MU = 0.5
EXAMPLE = "scene_bin_200.yaml"
#: pymunk's penetration is sampled every this many steps.
SAMPLE = 10
#: NSGS sweeps allowed per step (the scene file's ``lcp_max_iterations``): once the pile is
#: one island of 300+ contacts, warm steps need 2,000-10,000 sweeps to reach the default
#: 1e-5 residual (the default cap of 2,000 left half the steps of the 2 s drop uncertified).
MAX_SWEEPS = 20000


def _shape(rng: np.random.Generator) -> dict[str, Any]:
    if rng.random() < 0.5:
        w, h = rng.uniform(0.03, 0.08, size=2)
        return {"type": "box", "size": [round(float(w), 4), round(float(h), 4)]}
    k = int(rng.integers(3, 8))
    angles = np.linspace(0, 2 * math.pi, k, endpoint=False) + rng.uniform(-0.25, 0.25, size=k)
    radius = rng.uniform(0.02, 0.05)
    vertices = np.column_stack([np.cos(angles), np.sin(angles)]) * radius
    return {"type": "polygon", "vertices": np.round(vertices, 4).tolist()}


def bin_document(n: int = 200, seed: int = 0, duration: float = 2.0) -> dict[str, Any]:
    """The scene file (as a dict) of ``n`` seeded bodies over the bin (module docstring),
    lowest row first."""
    rng = np.random.default_rng(seed)
    bodies = []
    for i in range(n):
        row, col = divmod(i, PER_ROW)
        shape = _shape(rng)
        built = (
            Shape.box(*shape["size"])
            if shape["type"] == "box"
            else Shape.polygon(shape["vertices"])
        )
        area = polygon_mass_properties(built.vertices)[0]
        bodies.append(
            {
                "name": f"b{i}",
                "shape": shape,
                "mass": round(DENSITY * area, 5),
                "position": [CELL / 2 + CELL * col, round(CELL / 2 + 0.005 + CELL * row, 4)],
                "angle": round(float(rng.uniform(-math.pi, math.pi)), 4),
                "mu": MU,
            }
        )
    return {
        "description": f"{n} boxes and convex polygons of mixed sizes (seed {seed}) dropped "
        f"into a bin {WIDTH:g} m wide: floor and two walls (benchmarks/bench_bin.py)",
        "timestep": 0.001,
        "duration": duration,
        "gravity": [0, -9.81],
        "lcp_max_iterations": MAX_SWEEPS,
        "static": [
            {"type": "halfplane", "point": [0, 0], "normal": [0, 1], "mu": MU},
            {"type": "halfplane", "point": [0, 0], "normal": [1, 0], "mu": MU},
            {"type": "halfplane", "point": [WIDTH, 0], "normal": [-1, 0], "mu": MU},
        ],
        "bodies": bodies,
    }


def bin_text(document: dict[str, Any]) -> str:
    """The scene file's YAML text: the settings as blocks, one line per static and body."""
    rows = {key: document.pop(key) for key in ("static", "bodies")}
    text = yaml.safe_dump(document, sort_keys=False, default_flow_style=None, width=100)
    for key, items in rows.items():
        text += f"{key}:\n" + "".join(
            "  - " + yaml.safe_dump(item, sort_keys=False, default_flow_style=True, width=10**4)
            for item in items
        )
    return text


def bin_scene(n: int = 200, duration: float = 2.0) -> Scene:
    """The shipped example with its lowest ``n`` bodies, run for ``duration`` s."""
    with resources.as_file(resources.files("contactmech") / "examples" / EXAMPLE) as path:
        scene = load_scene(path)
    assert isinstance(scene, Scene)
    return Scene(scene.bodies[:n], scene.static, duration=duration, settings=scene.settings)


def escaped(scene: Scene, poses: np.ndarray) -> int:
    """How many bodies have their centroid outside the bin (``x`` beyond a wall, ``y`` below
    the floor) at any of the states ``poses (T, B, 3)``."""
    wall = float(scene.static[2].point[0])
    out = (poses[..., 0] < 0.0) | (poses[..., 0] > wall) | (poses[..., 1] < 0.0)
    return int(np.count_nonzero(out.any(axis=0)))


@functools.cache
def _ours(n: int, duration: float) -> tuple[float, dict[str, float]]:
    scene = bin_scene(n, duration)
    simulate(scene, 0.002)  # compiles on a fresh cache
    start = time.perf_counter()
    traj = simulate(scene)
    rate = traj.steps / (time.perf_counter() - start)
    return rate, {
        "bodies out of the bin": escaped(scene, traj.poses),
        "max penetration [m]": traj.max_penetration,
        "steps over the LCP tolerance": traj.steps_over_tolerance,
        "LCP failures": traj.lcp_failures,
        "largest step residual": traj.residual,
    }


@functools.cache
def _pymunk(n: int, duration: float) -> tuple[float, dict[str, float]]:
    scene = bin_scene(n, duration)
    sim = PymunkSceneSim(scene)
    steps = round(duration / scene.timestep)
    poses = [sim.poses()]
    elapsed = 0.0
    for _ in range(0, steps, SAMPLE):  # timed in chunks: the sampling is not
        start = time.perf_counter()
        sim.run(SAMPLE)
        elapsed += time.perf_counter() - start
        poses.append(sim.poses())
    states = np.array(poses)
    g = pack_geometry(scene.bodies, scene.static)
    deepest = 0.0
    for pose in states:
        found = detect_contacts_packed(
            scene.bodies, scene.static, pose, np.zeros(n), scene.contact_distance, g
        )
        if len(found):
            deepest = max(deepest, -float(found.phi.min()))
    return steps / elapsed, {
        "bodies out of the bin": escaped(scene, states),
        "max penetration [m]": deepest,
        "steps over the LCP tolerance": math.nan,  # pymunk certifies nothing
        "LCP failures": math.nan,
        "largest step residual": math.nan,
    }


def _size(quick: bool) -> tuple[int, float]:
    return (48, 0.5) if quick else (200, 2.0)


def workloads(quick: bool) -> list[Workload]:
    """Steps per second of the drop, contactmech against pymunk in the same run."""
    n, duration = _size(quick)
    return [
        Workload(
            group="bin",
            name=f"simulate, {n} boxes and polygons dropped into a bin, {duration:g} s",
            unit="steps/s",
            ours=lambda: Measurement(_ours(n, duration)[0], _ours(n, duration)[1]),
            peer_name=f"pymunk ({ITERATIONS} iterations)",
            peer=lambda: Measurement(_pymunk(n, duration)[0], _pymunk(n, duration)[1]),
            higher_is_better=True,
            agree=lambda a, b: a["bodies out of the bin"] == b["bodies out of the bin"] == 0,  # type: ignore[index]
            target=0.25,
            note="bin: both keep every body in the bin; penetration and certificates in the "
            "fidelity table",
        )
    ]


def fidelity(quick: bool) -> list[FidelityCheck]:
    """Escapes, penetration and certificates of the same drop, both engines."""
    n, duration = _size(quick)
    scenario = f"bin of {n} boxes and polygons, {duration:g} s at h = 1 ms"
    return [
        FidelityCheck(scenario, "contactmech", lambda: _ours(n, duration)[1], group="bin"),
        FidelityCheck(scenario, "pymunk", lambda: _pymunk(n, duration)[1], group="bin"),
    ]


def main() -> None:
    """``--write-example FILE``: write the scene file; else print both engines' figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-example", type=Path, help="write the 200-body scene file")
    parser.add_argument("--quick", action="store_true", help="48 bodies for 0.5 s")
    args = parser.parse_args()
    if args.write_example is not None:
        args.write_example.write_text(bin_text(bin_document()), encoding="utf-8")
        return
    n, duration = _size(args.quick)
    for engine, run in (("contactmech", _ours), ("pymunk", _pymunk)):
        rate, metrics = run(n, duration)
        print(f"{engine}: {rate:.1f} steps/s, {metrics}")


if __name__ == "__main__":
    main()
